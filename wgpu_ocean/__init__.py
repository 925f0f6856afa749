"""wgpu-ocean: a real-time ocean renderer (Gerstner waves or an FFT spectrum sea under a dynamic sky)
as WGSL passes on wgpu-py.

A frame as a numpy array::

    import wgpu_ocean

    image = wgpu_ocean.render_array("storm", size=(320, 180))   # (180, 320, 3) uint8, display values

    scene = wgpu_ocean.load_scene("calm")                       # a shipped scene's name, or a TOML file
    scene = wgpu_ocean.apply_overrides(scene, ["sky.time_of_day=18"])
    renderer = wgpu_ocean.Renderer(320, 180)                    # one device; reuse it for many frames
    rgba = renderer.render(scene)                               # (180, 320, 4) uint8

The names are imported when first used, so ``import wgpu_ocean`` (and the command line's start)
stays light.
"""

from __future__ import annotations

import importlib
import time

IMPORTED_AT = time.perf_counter()  # the CLI's start-up figure counts its imports from here
__version__ = "0.1.0"  # the one place the version is written: pyproject.toml reads it from here

# Public name -> the module it lives in.
_EXPORTS = {
    "Renderer": "renderer", "render_array": "renderer",
    "Scene": "params", "ParamError": "params", "load_scene": "params", "default_scene": "params",
    "apply_overrides": "params", "set_param": "params", "shipped_scenes": "params", "scene_to_toml": "params",
    "height_at": "waves", "normal_at": "waves",
}
__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'wgpu_ocean' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
