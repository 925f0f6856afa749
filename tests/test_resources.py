"""Shipped data is found both in a checkout (beside the package) and in an installed wheel (inside it)."""

from wgpu_ocean import resources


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
