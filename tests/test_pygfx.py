"""A pygfx mesh in the ocean's frame (wgpu_ocean.pygfx_scene, examples/pygfx_buoy.py) on lavapipe: the
red box shows where wgpu-ocean's own camera projects it, and its part under the water is hidden by
the water (the depths of the two renderers agree)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

pytest.importorskip("pygfx", reason="the pygfx extra is not installed (pip install 'wgpu-ocean[pygfx]')")

from wgpu_ocean import height_at, load_scene  # noqa: E402
from wgpu_ocean.camera import Camera  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 96, 64


def example():
    spec = importlib.util.spec_from_file_location("pygfx_buoy", ROOT / "examples" / "pygfx_buoy.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def pixels(camera: Camera, points: np.ndarray) -> np.ndarray:
    """(N, 2) (column, row) of world ``points`` (N, 3) in a WIDTH x HEIGHT frame, by wgpu-ocean's camera."""
    local = np.c_[points - camera.origin, np.ones(len(points))]
    clip = local @ camera.view_projection().T
    ndc = clip[:, :2] / clip[:, 3:]
    return np.c_[(ndc[:, 0] + 1.0) / 2.0 * WIDTH, (1.0 - ndc[:, 1]) / 2.0 * HEIGHT]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The example run at WIDTH x HEIGHT: its PNG, and the PygfxOcean it made."""
    module, made = example(), []

    class Recorded(module.PygfxOcean):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            made.append(self)

    module.PygfxOcean = Recorded
    out = tmp_path_factory.mktemp("pygfx") / "buoy.png"
    module.main(["--size", f"{WIDTH}x{HEIGHT}", "--out", str(out)])
    return iio.imread(out), made[0]


def test_pygfx_and_the_ocean_render_on_one_device(run):
    import pygfx

    _, ocean = run
    assert ocean.device is pygfx.renderers.wgpu.get_shared().device


def test_the_pygfx_camera_is_the_ocean_camera(run):
    _, ocean = run
    camera = Camera.from_params(load_scene("default").camera, WIDTH / HEIGHT)
    # pygfx's projection against wgpu-ocean's on x and y (their depth conventions differ: standard
    # [0, 1] against reversed-Z), and the same view.
    np.testing.assert_allclose(np.asarray(ocean.camera.projection_matrix)[:2, :2], camera.projection()[:2, :2],
                               rtol=1e-6)
    np.testing.assert_allclose(ocean.camera.world.position, camera.position, atol=1e-5)
    np.testing.assert_allclose(ocean.camera.world.forward, camera.forward, atol=1e-6)


def test_the_box_is_where_the_ocean_camera_projects_it_and_its_underwater_part_is_hidden(run):
    frame, _ = run
    buoy = example()
    scene = load_scene("default")
    camera = Camera.from_params(scene.camera, WIDTH / HEIGHT)
    x, z = buoy.where(scene)
    water = height_at(scene, [(x, z)], scene.time)[0]
    half = buoy.SIZE / 2.0
    corners = np.array([[x + sx * half, water + sy * half, z + sz * half]
                        for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    box = pixels(camera, corners)
    red = (frame[..., 0] > 200) & (frame[..., 1] < 80) & (frame[..., 2] < 80)
    rows, columns = np.nonzero(red)
    assert rows.size, "no pixel of the box in the frame"
    # Its top and its sides where the projection puts them: a pixel is the box's where its centre is
    # inside, so its first and last rows and columns are within half a pixel of the edges.
    assert abs(rows.min() - box[:, 1].min()) <= 0.55
    assert abs(columns.min() - box[:, 0].min()) <= 0.55 and abs(columns.max() + 1 - box[:, 0].max()) <= 0.55
    # Below the waterline of its near face the water hides it: red stops there, not at its bottom.
    waterline = pixels(camera, np.array([[x, water, z + half]]))[0, 1]
    bottom = box[:, 1].max()
    assert bottom - waterline > 4.0  # the hidden part is several rows high
    assert rows.max() <= waterline + 1.5
    # The rows whose pixel centres lie between the waterline (and a row and a half for the waves
    # along the face) and the box's bottom: without the depth test, red.
    hidden = frame[int(np.ceil(waterline + 1.5)):int(np.ceil(bottom - 0.5)), columns.min():columns.max() + 1]
    assert hidden.shape[0] >= 3 and not ((hidden[..., 0] > 200) & (hidden[..., 1] < 80)).any()
    assert hidden[..., :3].max(axis=-1).min() > 40  # water there, not an empty frame
