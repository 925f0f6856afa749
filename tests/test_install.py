"""Install by need: the core install (no optional module) renders a PNG, and each feature whose extra
is missing says, in one line, the pip command that brings it. An optional module is hidden by a
``sys.modules[name] = None`` entry (its import then fails as if it were not installed) in a fresh
interpreter."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import pytest

ROOT = Path(__file__).resolve().parents[1]
# Every module an extra brings (pyproject.toml's optional dependencies).
OPTIONAL = ["glfw", "rendercanvas", "imgui_bundle", "imageio_ffmpeg", "tqdm", "trimesh", "scipy", "charset_normalizer",
            "dask", "distributed", "jupyter_rfb", "matplotlib", "pygfx"]


def run_without(modules, code: str, cwd: Path = ROOT):
    hide = "".join(f"sys.modules[{name!r}] = None; " for name in modules)
    return subprocess.run([sys.executable, "-c", f"import sys; {hide}{code}"], cwd=cwd, capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=120)


def cli_without(modules, args, cwd: Path = ROOT):
    return run_without(modules, f"from wgpu_ocean.cli import main; sys.exit(main({args!r}))", cwd)


def test_the_core_install_renders_a_png(tmp_path):
    out = tmp_path / "core.png"
    result = cli_without(OPTIONAL, ["render", "--size", "16x16", "--out", str(out)])
    assert result.returncode == 0, result.stderr
    assert iio.imread(out).shape == (16, 16, 3)


@pytest.mark.parametrize("hidden, args, extra", [
    (["imageio_ffmpeg"], ["animate", "--frames", "1", "--out", "{tmp}/clip.mp4"], "video"),
    (["tqdm"], ["animate", "--frames", "1", "--out", "{tmp}/f_%03d.png"], "video"),
    (["tqdm"], ["sweep", "--vary", "sky.time_of_day=9,12", "--out", "{tmp}/s_%03d.png"], "video"),
    (["distributed"], ["animate", "--frames", "1", "--workers", "2", "--out", "{tmp}/f_%03d.png"], "distributed"),
    (["tqdm"], ["bench", "--frames", "1"], "bench"),
    (["matplotlib"], ["bench", "--sweep", "cubemap", "--frames", "1"], "bench"),
    (["rendercanvas"], ["view", "--frames", "1"], "viewer"),
    (["glfw"], ["view", "--frames", "1"], "viewer"),
])
def test_a_feature_without_its_extra_names_the_pip_line(tmp_path, hidden, args, extra):
    result = cli_without(hidden, [arg.format(tmp=tmp_path) for arg in args])
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1, result.stderr
    assert f"pip install 'wgpu-ocean[{extra}]'" in result.stderr
    assert list(tmp_path.iterdir()) == []  # nothing rendered, nothing written


@pytest.mark.parametrize("hidden", ["trimesh", "scipy"])
def test_a_mesh_without_the_meshes_extra_names_the_pip_line(hidden):
    result = run_without([hidden], "from wgpu_ocean.meshes import load_obj; load_obj('scenes/buoy.obj')")
    assert result.returncode == 1
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("wgpu_ocean.extras.MissingExtra: mesh objects (OBJ, glTF/GLB) needs ")
    assert last.endswith("pip install 'wgpu-ocean[meshes]'")


def test_the_notebook_view_without_its_extra_names_the_pip_line():
    result = run_without(["jupyter_rfb"], "from wgpu_ocean.viewer import notebook; notebook.view('default')")
    assert result.returncode == 1
    assert result.stderr.strip().splitlines()[-1].endswith("pip install 'wgpu-ocean[notebook]'")


def test_pygfx_in_the_ocean_without_its_extra_names_the_pip_line():
    result = run_without(["pygfx"], "from wgpu_ocean.pygfx_scene import PygfxOcean; PygfxOcean(8, 8)")
    assert result.returncode == 1
    assert result.stderr.strip().splitlines()[-1].endswith("pip install 'wgpu-ocean[pygfx]'")


def test_the_pygfx_example_without_its_extra_is_one_line(tmp_path):
    result = run_without(["pygfx"], f"sys.argv[1:] = ['--out', {str(tmp_path / 'buoy.png')!r}]; "
                                    "import runpy; runpy.run_path('examples/pygfx_buoy.py', run_name='__main__')")
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1, result.stderr
    assert result.stderr.endswith("pip install 'wgpu-ocean[pygfx]' (see pygfx_buoy.py --help)\n")
    assert list(tmp_path.iterdir()) == []
