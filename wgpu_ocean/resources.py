"""Where the shipped data folders live: wgsl/, assets/ and scenes/.

In a source checkout (and an editable install) they sit beside the package, at the
repository root, which is the layout the project keeps. A wheel installs them as the
package-data packages ``wgpu_ocean.wgsl``, ``wgpu_ocean.assets_data`` and
``wgpu_ocean.scenes`` (see pyproject.toml), so both places are looked up, checkout first.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

_PACKAGE_NAMES = {"wgsl": "wgpu_ocean.wgsl", "assets": "wgpu_ocean.assets_data", "scenes": "wgpu_ocean.scenes"}


def data_dir(name: str) -> Path:
    """The folder holding the shipped ``name`` data ("wgsl", "assets" or "scenes")."""
    checkout = Path(__file__).resolve().parent.parent / name
    if checkout.is_dir():
        return checkout
    return Path(str(importlib.resources.files(_PACKAGE_NAMES[name])))


def data_file(name: str, filename: str) -> Path:
    return data_dir(name) / filename
