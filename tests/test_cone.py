"""The cone pre-pass (passes/cone.py, wgsl/cone.wgsl) against the float64 first crossings.

A tile's distance is where the per-pixel solve starts, so it must never pass the first crossing of
any pixel ray of the tile (reference.first_crossing), and the solve started there must still meet
the crossings as the solve alone does (tests/test_ray_surface.py's bounds). Each view renders a
SIZE x SIZE frame, reads the tile distances back and checks the corner pixels and the middle of the
bottom row (the tile's nearest water) of a sample of the tiles in the rows that see the water.
The spectrum sea (calm) is held to the solve alone instead of the float64 crossings: the
reference's conservative march over its twin takes minutes a hundred rays.
"""

from __future__ import annotations

import numpy as np
import pytest

from wgpu_ocean.params import apply_overrides, default_scene, load_scene
from wgpu_ocean.passes import cone
from wgpu_ocean.readback import RayReadback
from wgpu_ocean.reference import first_crossing, pixel_angle, pixel_error, pixel_rays
from wgpu_ocean.renderer import Renderer

SIZE = 256
TILES = 24  # tiles sampled a view (five pixels each)
VIEWS = {
    "default": [],
    "grazing": ["camera.pitch=0", "camera.position=0,1.2,0"],  # level, a little over the crests
    "straight down": ["camera.pitch=-89"],
}


def view_scene(name):
    return apply_overrides(default_scene(), VIEWS[name])


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def cone_distances(renderer) -> np.ndarray:
    """The last frame's tile distances, (tile rows, tile columns) float32."""
    texture = renderer.targets.textures["cone_distance"]
    w, h = texture.size[:2]
    data = renderer.device.queue.read_texture({"texture": texture}, {"bytes_per_row": w * 4, "rows_per_image": h},
                                              (w, h, 1))
    return np.frombuffer(data, dtype=np.float32).reshape(h, w)


class Tiles:
    """A frame's tile distances and the float64 first crossings of a sample of its tiles' pixels."""

    def __init__(self, renderer, scene, seed: int = 0, exact: bool = True):
        renderer.render(scene)
        assert "cone" in renderer.stats.passes
        distances = cone_distances(renderer)
        tile = cone.CONE_TILE
        first, end = renderer.frame(scene).water_rows
        rows = np.arange(first // tile, -(-end // tile))
        rng = np.random.default_rng(seed)
        ty = rng.choice(rows, TILES)
        tx = rng.integers(0, distances.shape[1], TILES)
        corners = np.array([(0, 0), (tile - 1, 0), (0, tile - 1), (tile - 1, tile - 1), (tile // 2, tile - 1)])
        self.x = np.minimum((tx[:, None] * tile + corners[None, :, 0]).ravel(), SIZE - 1) + 0.5
        self.y = np.minimum((ty[:, None] * tile + corners[None, :, 1]).ravel(), SIZE - 1) + 0.5
        self.start = np.repeat(distances[ty, tx], len(corners)).astype(np.float64)
        self.camera = camera = renderer.camera(scene)
        self.eye = camera.local_position
        self.dirs = pixel_rays(camera, SIZE, SIZE, self.x, self.y)
        self.t_near = camera.near / (self.dirs @ camera.forward)
        self.reference = renderer.surface_for(scene).prepare(scene, camera)
        if exact:
            self.exact, _ = first_crossing(self.reference, self.eye, self.dirs, self.t_near)


@pytest.mark.parametrize("name", list(VIEWS))
def test_no_tile_starts_past_a_pixels_first_crossing(renderer, name):
    """Every sampled pixel's first crossing lies beyond its tile's distance, and the tiles start
    past the slab's entry on some of the water (the pass does something)."""
    tiles = Tiles(renderer, view_scene(name))
    water = np.isfinite(tiles.exact)
    assert water.any()
    past = water & (tiles.start > tiles.exact)
    assert not past.any(), (f"{past.sum()} of {water.sum()} pixels start past their first crossing, by up to "
                            f"{np.max((tiles.start - tiles.exact)[past]):.4g}")
    low, high = tiles.reference.height_range
    entry = (high - tiles.eye[1]) / tiles.dirs[water, 1]
    assert np.mean(tiles.start[water] > entry) > 0.5


def test_the_solve_started_at_the_tiles_meets_the_first_crossings(renderer):
    """The solve (read back) from the tiles' distances, default view: hit or miss as the reference
    everywhere, p90 under test_ray_surface's 0.25 px, max under its default view's 30 px."""
    scene = view_scene("default")
    tiles = Tiles(renderer, scene, seed=1)
    hit, t, _, _ = RayReadback(renderer).hits(scene, tiles.eye, tiles.dirs, np.maximum(tiles.t_near, tiles.start),
                                              height=SIZE)
    water = np.isfinite(tiles.exact)
    assert (hit == water).all()
    pixels = pixel_error(tiles.reference, tiles.eye, tiles.dirs[water], tiles.exact[water], t[water],
                         pixel_angle(tiles.camera, SIZE))
    assert np.percentile(pixels, 90) < 0.25 and pixels.max() < 30.0


def test_the_spectrum_sea_solve_started_at_the_tiles_meets_what_the_solve_alone_does(renderer):
    """Calm (the spectrum sea, unfolded): every sampled pixel's solve from its tile's distance hits
    where the solve from the slab does (within the solve's tolerance: a pixel's footprint at the
    hit, along the ray), and its tile starts short of that hit."""
    scene = load_scene("calm")
    tiles = Tiles(renderer, scene, seed=2, exact=False)
    readback = RayReadback(renderer)
    alone = readback.hits(scene, tiles.eye, tiles.dirs, tiles.t_near, height=SIZE)
    started = readback.hits(scene, tiles.eye, tiles.dirs, np.maximum(tiles.t_near, tiles.start), height=SIZE)
    assert (alone[0] == started[0]).all() and alone[0].any()
    assert (tiles.start[alone[0]] < alone[1][alone[0]]).all()
    hit = alone[0]
    apart = np.abs(started[1][hit] - alone[1][hit]) / (alone[1][hit] * pixel_angle(tiles.camera, SIZE))
    assert apart.max() < 1.0, \
        f"{np.sum(apart >= 1.0)} of {hit.sum()} hits apart by up to {apart.max():.2f} px footprints"


@pytest.mark.parametrize("overrides", [
    ["camera.position=0,0.3,0"],  # the eye inside the slab (the default's crests reach 0.79)
    ["water.geometry=grid"],
])
def test_the_pass_runs_only_from_above_the_slab_where_pixels_solve(renderer, overrides):
    renderer.render(apply_overrides(default_scene(), overrides))
    assert "cone" not in renderer.stats.passes and "composite" in renderer.stats.passes


def test_the_pass_does_not_run_where_the_sea_folds(renderer):
    """The breeze's sea folds (horizontal gain over 1): no slope over horizontal positions bounds it."""
    renderer.render(load_scene("breeze"))
    assert "cone" not in renderer.stats.passes
