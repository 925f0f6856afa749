"""Start-up: what a renderer builds before and during its first frame, and wgpu-py's C types parsed in
one batch from the list the last run used (wgpu_ocean/cffi_types.py)."""

import contextlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wgpu_ocean.assets.cache import cache_dir
from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

BUILDERS = ("create_shader_module", "create_render_pipeline", "create_compute_pipeline")
ROOT = Path(__file__).resolve().parent.parent


@contextlib.contextmanager
def built_labels(device):
    """The labels of the shader modules and pipelines ``device`` makes inside the block, in order."""
    labels = []
    for name in BUILDERS:
        original = getattr(device, name)

        def record(*args, _original=original, **kwargs):
            labels.append(kwargs.get("label", ""))
            return _original(*args, **kwargs)

        setattr(device, name, record)
    try:
        yield labels
    finally:
        for name in BUILDERS:
            delattr(device, name)  # the class's method again


def test_a_renderer_builds_only_what_its_frames_draw(gpu):
    with built_labels(gpu.device) as labels:
        renderer = Renderer(16, 16, ctx=gpu)
        assert labels == []  # no shader or pipeline before a frame needs it
        renderer.render(default_scene())
        first = list(labels)
        renderer.render(default_scene())
        assert labels == first  # a second frame builds nothing
        # The default scene: Gerstner waves solved per pixel, so no spectrum, water grid or target view;
        # the island above the water, so the water draw depth-tested (composite.skips_hidden_water).
        assert not [label for label in first if label.startswith(("spectrum", "water", "debug"))]
        assert {"sky cube", "objects main", "composite fs_water (pixel, depth-tested)"} <= set(first)
        renderer.render(apply_overrides(default_scene(), ["water.geometry=grid"]))
        grid = labels[len(first):]
        assert "water" in grid and not [label for label in grid if label.startswith(("spectrum", "debug"))]
        renderer.view_mode = "depth"
        renderer.render(default_scene())
        depth_view = labels[len(first) + len(grid):]
        assert "debug fs_depth" in depth_view and "debug fs_color" not in depth_view  # the one target view drawn


def _run(code: str, cache: Path, *args: str) -> str:
    env = {**os.environ, "WGPU_OCEAN_CACHE": str(cache)}
    done = subprocess.run([sys.executable, "-c", code, *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def _cache_with_assets(folder: Path) -> Path:
    """A cache folder holding this run's built assets (linked) and no list of types."""
    folder.mkdir()
    for asset in cache_dir().glob("*.npy"):
        (folder / asset.name).symlink_to(asset)
    return folder


# Counts cffi's one-type-at-a-time parses while rendering a 16x16 frame, after the batch.
RENDER_COUNTING_PARSES = """
import cffi.cparser, json
from wgpu_ocean.gpu import create_context
from wgpu_ocean.params import default_scene
from wgpu_ocean.renderer import Renderer
ctx = create_context()
one_by_one = []
original = cffi.cparser.Parser.parse_type_and_quals
cffi.cparser.Parser.parse_type_and_quals = lambda self, cdecl: one_by_one.append(cdecl) or original(self, cdecl)
Renderer(16, 16, ctx=ctx).render(default_scene())
print(json.dumps(one_by_one))
"""


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A cache folder after one render from an empty list, the types that render parsed one by one,
    and the list it wrote."""
    cache = _cache_with_assets(tmp_path_factory.mktemp("startup") / "cache")
    one_by_one = json.loads(_run(RENDER_COUNTING_PARSES, cache))
    path = next(cache.glob("cffi-types-*.json"))
    return cache, one_by_one, json.loads(path.read_text())


def test_the_types_a_run_met_are_parsed_at_once_by_the_next(recorded, tmp_path):
    cache, first, names = recorded
    assert len(first) > 30 and set(first) <= set(names)  # no list yet: cffi parsed each type alone
    assert json.loads(_run(RENDER_COUNTING_PARSES, cache)) == []  # all of them in the batch
    # A stale list (a type this wgpu does not have) leaves each to cffi, and is written again at exit.
    stale = _cache_with_assets(tmp_path / "stale")
    path = stale / next(cache.glob("cffi-types-*.json")).name
    path.write_text(json.dumps([*names, "WGPUNoSuchType *"]))
    assert len(json.loads(_run(RENDER_COUNTING_PARSES, stale))) > 30
    assert json.loads(path.read_text()) == names


# Each type as cffi made it (batch: after parse_together): its C name, kind and size where it has one.
DESCRIBE_TYPES = """
import json, sys
from wgpu_ocean import cffi_types
ffi = cffi_types._ffi()
names = json.loads(sys.argv[1])
if sys.argv[2] == "batch":
    cffi_types.parse_together(ffi, names)
types = {name: ffi._typeof(name, consider_function_as_funcptr=True) for name in names}
print(json.dumps({name: [ffi.getctype(t), t.kind, ffi.sizeof(t) if t.kind in ("primitive", "pointer", "struct") else None]
                  for name, t in types.items()}))
"""


def test_the_batch_makes_each_type_as_cffi_parses_it_alone(recorded, tmp_path):
    names = recorded[2]
    batch, alone = (json.loads(_run(DESCRIBE_TYPES, tmp_path, json.dumps(names), how)) for how in ("batch", "alone"))
    assert len(batch) == len(names) and batch == alone


class _FakeAdapter:
    def __init__(self, backend: str, kind: str):
        self.info = {"backend_type": backend, "adapter_type": kind}


def test_an_opengl_adapter_alone_is_refused_with_the_install_hint(monkeypatch):
    import wgpu

    from wgpu_ocean import gpu

    monkeypatch.setattr(wgpu.gpu, "enumerate_adapters_sync", lambda: [_FakeAdapter("OpenGL", "CPU")])
    with pytest.raises(gpu.AdapterError, match=r"only OpenGL, which cannot run the renderer's shaders.*install"):
        gpu.choose_adapter("auto")


def test_the_command_lines_instance_opens_only_the_native_backends(tmp_path):
    code = """
import wgpu
from wgpu_ocean import gpu
gpu.own_the_instance()
ctx = gpu.create_context()
print(sorted({a.info["backend_type"] for a in wgpu.gpu.enumerate_adapters_sync()}))
"""
    found = _run(code, cache_dir()).strip()
    assert "OpenGL" not in found and found != "[]", found


def test_the_list_keeps_what_it_held_and_adds_what_a_run_met(tmp_path, monkeypatch):
    from types import SimpleNamespace

    from wgpu_ocean import cffi_types

    path = tmp_path / "types.json"
    monkeypatch.setattr(cffi_types, "_loaded", {"WGPUBufferDescriptor *"})
    met = SimpleNamespace(_parsed_types={"__name__": "", "WGPUTextureDescriptor *": None})
    cffi_types._remember(met, path)
    assert cffi_types.read_types(path) == ["WGPUBufferDescriptor *", "WGPUTextureDescriptor *"]
    path.unlink()
    cffi_types._remember(SimpleNamespace(_parsed_types={"WGPUBufferDescriptor *": None}), path)
    assert not path.exists()  # nothing new: not written
