"""The Python API: the names at the package's top, a frame as a numpy array, the version, python -m,
and no driver noise in library use."""

from __future__ import annotations

import importlib.metadata
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import wgpu_ocean
from wgpu_ocean import Renderer, __version__, load_scene

ROOT = Path(__file__).resolve().parents[1]


def python(code: str, env=None):
    env = dict(os.environ if env is None else env, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)


def test_the_version_is_the_installed_one_and_the_cli_says_it():
    assert __version__ == importlib.metadata.version("wgpu-ocean")
    result = subprocess.run([sys.executable, "-m", "wgpu_ocean", "--version"], capture_output=True, text=True,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=60)
    assert (result.returncode, result.stdout) == (0, f"wgpu-ocean {__version__}\n")


def test_importing_the_package_loads_no_gpu_code():
    result = python("import sys, wgpu_ocean; print(sorted(m for m in ('wgpu', 'numpy') if m in sys.modules))")
    assert result.stdout.strip() == "[]"


def test_render_array_is_the_renderers_frame(gpu):
    image = wgpu_ocean.render_array("default", size=(40, 24))
    assert image.shape == (24, 40, 3) and image.dtype == np.uint8
    expected = Renderer(40, 24, ctx=gpu).render(load_scene("default"))[..., :3]
    assert np.array_equal(image, expected)
    # A Scene gives the frame its shipped name gives (on the one shared renderer).
    assert np.array_equal(wgpu_ocean.render_array(wgpu_ocean.default_scene(), size=(40, 24)), image)


def test_library_use_prints_no_driver_warnings():
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    result = python("import wgpu_ocean; print(wgpu_ocean.render_array('default', size=(8, 8)).shape)", env)
    assert result.returncode == 0, result.stderr
    assert (result.stdout, result.stderr) == ("(8, 8, 3)\n", "")


def test_unknown_names_are_attribute_errors():
    with pytest.raises(AttributeError, match="has no attribute 'render_png'"):
        wgpu_ocean.render_png  # noqa: B018
    assert {"Renderer", "render_array", "load_scene", "__version__"} <= set(dir(wgpu_ocean))
