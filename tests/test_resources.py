"""Shipped data is found both in a checkout (beside the package) and in an installed wheel (inside it)."""

from pathlib import Path

from wgpu_ocean import resources
from wgpu_ocean.io import tomllib


def test_installed_layout(tmp_path, monkeypatch):
    package = tmp_path / "site-packages" / "wgpu_ocean"
    (package / "wgsl").mkdir(parents=True)
    (package / "assets_data").mkdir()
    monkeypatch.setattr(resources, "_PACKAGE", package)
    assert resources.data_file("wgsl", "common.wgsl") == package / "wgsl" / "common.wgsl"
    assert resources.data_dir("assets") == package / "assets_data"


def test_checkout_layout_wins(tmp_path, monkeypatch):
    package = tmp_path / "repo" / "wgpu_ocean"
    (package / "wgsl").mkdir(parents=True)
    (tmp_path / "repo" / "wgsl").mkdir()
    monkeypatch.setattr(resources, "_PACKAGE", package)
    assert resources.data_dir("wgsl") == tmp_path / "repo" / "wgsl"


def test_this_checkout_has_every_shader():
    assert resources.data_file("wgsl", "common.wgsl").is_file()
    assert resources.data_file("scenes", "default.toml").is_file()
    assert resources.data_file("assets", "sky_gradient.toml").is_file()


def test_the_wheel_lists_every_package():
    """setuptools installs only the packages pyproject.toml names: a subpackage left out would be
    missing from a wheel install while every test of the checkout still passed."""
    root = Path(__file__).resolve().parent.parent
    listed = set(tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(init.parent.relative_to(root).parts) for init in (root / "wgpu_ocean").rglob("__init__.py")}
    assert found and found <= listed, sorted(found - listed)
    # The data folders install as packages of their own beside the code: wgpu_ocean.assets is
    # code, wgpu_ocean.assets_data the repository's assets/ folder.
    assert {"wgpu_ocean.wgsl", "wgpu_ocean.assets_data", "wgpu_ocean.scenes"} <= listed


def test_the_wheel_carries_every_data_file():
    """Each file of the data folders (wgsl/, assets/, scenes/) matches a package-data pattern, so a
    shader in a subfolder (wgsl/layers/) is not silently left out of a wheel."""
    from fnmatch import fnmatch

    root = Path(__file__).resolve().parent.parent
    setuptools = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {folder: package for package, folder in setuptools["package-dir"].items() if folder != "wgpu_ocean"}
    for folder, package in folders.items():
        patterns = setuptools["package-data"][package]
        for path in (root / folder).rglob("*"):
            if path.is_file() and not path.name.startswith(".") and path.name != "__init__.py":
                relative = path.relative_to(root / folder).as_posix()
                assert any(fnmatch(relative, p) and relative.count("/") == p.count("/") for p in patterns), (
                    f"{folder}/{relative} is in no package-data pattern of {package}: {patterns}")
