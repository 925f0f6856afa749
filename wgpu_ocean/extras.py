"""The optional parts of the package and the ``pip install`` extra that brings each.

The core install renders PNGs (``render``, the Python API); everything else imports its modules
through :func:`require` when it is used, so a missing one is one line naming the extra, not a
traceback. pyproject.toml's ``[project.optional-dependencies]`` holds the same groups.
"""

from __future__ import annotations

import importlib

# extra -> what it is for (the text of the error); its modules are named where they are required.
EXTRAS = {
    "viewer": "the interactive viewer (wgpu-ocean view)",
    "video": "clips (wgpu-ocean animate, sweep)",
    "meshes": "mesh objects (OBJ, glTF/GLB)",
    "distributed": "rendering on a Dask cluster (--workers, --scheduler)",
    "notebook": "the viewer in Jupyter",
    "bench": "the bench (wgpu-ocean bench)",
    "pygfx": "pygfx scenes in the ocean (wgpu_ocean.pygfx_scene)",
}


class MissingExtra(ImportError):
    """An optional module is not installed; its str is one line with the pip command that brings it."""


def install_line(extra: str) -> str:
    return f"pip install 'wgpu-ocean[{extra}]'"


def require(extra: str, *modules: str):
    """Import ``modules`` (the first is returned), or raise MissingExtra naming ``extra``."""
    loaded = []
    for name in modules:
        try:
            loaded.append(importlib.import_module(name))
        except ImportError:
            raise MissingExtra(f"{EXTRAS[extra]} needs {name.split('.')[0].replace('_', '-')}, which is not "
                               f"installed: {install_line(extra)}") from None
    return loaded[0]
