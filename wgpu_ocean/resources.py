"""Where the shipped data folders live: wgsl/, assets/ and scenes/.

In a source checkout (and an editable install) they sit beside the package, at the repository
root, which is the layout the project keeps. A wheel installs them inside the package as
``wgpu_ocean/wgsl``, ``wgpu_ocean/assets_data`` and ``wgpu_ocean/scenes`` (see pyproject.toml),
so both places are looked up, checkout first.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_INSTALLED_NAMES = {"wgsl": "wgsl", "assets": "assets_data", "scenes": "scenes"}


def data_dir(name: str) -> Path:
    """The folder holding the shipped ``name`` data ("wgsl", "assets" or "scenes")."""
    checkout = _PACKAGE.parent / name
    if checkout.is_dir():
        return checkout
    return _PACKAGE / _INSTALLED_NAMES[name]


def data_file(name: str, filename: str) -> Path:
    return data_dir(name) / filename
