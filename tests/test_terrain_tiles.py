"""The terrain drawn in tiles (meshes.TILE_CELLS): levels that meet without cracks, only the tiles a
pass can see, each at the level its screen-space error allows, coarser where only the water shows
it, and the pictures that follow."""

from __future__ import annotations

import collections
import numpy as np
import pytest

from wgpu_ocean.bench.sweeps import image_error
from wgpu_ocean.gpu import create_context
from wgpu_ocean.meshes import TILE_CELLS, heightfield_geometry, terrain_geometry
from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

SIZE = 192


@pytest.fixture(scope="module")
def renderer():
    return Renderer(SIZE, SIZE, ctx=create_context("cpu"))


def edge_counts(triangles: np.ndarray) -> collections.Counter:
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    return collections.Counter(map(tuple, edges))


def test_levels_are_exact_on_a_plane_and_err_more_with_the_step():
    c = np.linspace(0.0, 1.0, 65)
    plane = heightfield_geometry(c[None, :] + 2.0 * c[:, None])
    assert [level.step for level in plane.levels] == [1, 2, 4, 8]
    assert max(level.errors.max() for level in plane.levels) < 1e-12
    levels = terrain_geometry(7, 257).levels
    assert len(levels[0].runs) == (256 // TILE_CELLS) ** 2
    worst = [level.errors.max() for level in levels]
    assert worst[0] == 0.0 and worst == sorted(worst) and worst[1] > 0.0
    assert [len(level.indices) for level in levels] == sorted((len(level.indices) for level in levels), reverse=True)
    assert len(levels[0].indices) == 6 * 256**2


@pytest.mark.parametrize("resolution", [257, 129, 100])
def test_tiles_at_any_mix_of_levels_meet_without_cracks(resolution):
    """Every tile at a different level than its neighbours: each edge inside the heightfield is
    shared by exactly two triangles, all face up, and they cover the unit square once."""
    rng = np.random.default_rng(resolution)
    heights = rng.random((resolution, resolution))
    geometry = heightfield_geometry(heights)
    levels = geometry.levels
    choice = rng.integers(0, len(levels), len(levels[0].runs))
    triangles = np.concatenate([levels[k].indices[first:first + count] for k, (first, count) in
                                zip(choice, (levels[k].runs[t] for t, k in enumerate(choice)))]).reshape(-1, 3)
    p = geometry.positions
    normal = np.cross(p[triangles[:, 1]] - p[triangles[:, 0]], p[triangles[:, 2]] - p[triangles[:, 0]])
    assert (normal[:, 1] > 0).all()
    assert abs(0.5 * normal[:, 1].sum() - 1.0) < 1e-9
    counts = edge_counts(triangles)
    on_border = lambda i: np.isclose(np.abs(p[i, [0, 2]]), 0.5).any()  # noqa: E731
    for (i, j), n in counts.items():
        assert n == 2 or (n == 1 and on_border(i) and on_border(j)), ((i, j), n)


def test_passes_draw_only_the_tiles_they_can_see(renderer):
    scene = default_scene()
    renderer.render(scene)
    drawn = dict(renderer.objects.triangles)
    geometry = terrain_geometry(scene.terrain.seed, scene.terrain.resolution)
    tiles = geometry.tiles * np.array([scene.terrain.size, scene.terrain.height, scene.terrain.size])
    all_finest = len(geometry.levels[0].indices) // 3
    per_tile = all_finest // len(tiles)
    # The mirror keeps only tiles rising above the water, the refraction only those reaching below.
    assert drawn["reflection"] <= per_tile * int((tiles[:, 1, 1] > 0).sum())
    assert 0 < drawn["refraction"] < drawn["main"] <= all_finest
    # Looking away from the island, nothing of it is drawn (the local passes do not even run).
    renderer.render(apply_overrides(default_scene(), ["camera.yaw=90"]))
    assert renderer.objects.triangles["main"] == 0


def test_through_water_levels_cost_little_error_and_not_under_water(renderer):
    """Where only the water shows the terrain it is drawn coarser, at a small image error; with
    the eye under the water the seabed is seen directly, so nothing is coarsened there."""
    fine_scene = apply_overrides(default_scene(), ["terrain.through_water_error=0.5"])
    fine = renderer.render(fine_scene)[..., :3]
    fine_drawn = dict(renderer.objects.triangles)
    coarse = renderer.render(default_scene())[..., :3]
    coarse_drawn = dict(renderer.objects.triangles)
    assert coarse_drawn["refraction"] < 0.7 * fine_drawn["refraction"]
    assert coarse_drawn["main"] < fine_drawn["main"]
    assert coarse_drawn["reflection"] == fine_drawn["reflection"]
    assert 0.0 < image_error(coarse, fine)["rmse"] < 0.5 / 255
    below = ["camera.position=0,-2,70", "camera.pitch=-10"]
    renderer.render(apply_overrides(fine_scene, below))
    seen = dict(renderer.objects.triangles)
    renderer.render(apply_overrides(default_scene(), below))
    assert renderer.objects.triangles == seen


def test_far_terrain_takes_coarser_levels_within_the_screen_space_error(renderer):
    """From 350 units away the tiles take coarser levels, more so in the half-size local targets,
    at an image error under 1/255 (with the error a 1024 frame allows, at this test's size)."""
    far = apply_overrides(default_scene(), ["camera.position=0,15,400", "camera.pitch=-3",
                                            "terrain.through_water_error=0.5"])
    finest = len(terrain_geometry(7, 257).levels[0].indices) // 3

    def frame(error_px):
        scene = apply_overrides(far, [f"terrain.detail_error={error_px}"])
        return renderer.render(scene)[..., :3], dict(renderer.objects.triangles)

    image, drawn = frame(default_scene().terrain.detail_error * SIZE / 1024)
    assert drawn["reflection"] < drawn["main"] < finest
    exact, exact_drawn = frame(0.0)
    assert exact_drawn["main"] > drawn["main"]
    assert image_error(image, exact)["rmse"] < 1.0 / 255


def test_the_reflection_takes_its_own_error_and_only_the_reflection(renderer):
    """terrain.reflection_error sets the mirror's levels alone: at the angle the default allows at
    1024x1024 (4 px of its target) the reflection draws far fewer triangles than with every vertex,
    the main pass and the refraction as many, at an image error under 1/255; at 0 the mirror draws
    every vertex whatever terrain.detail_error allows the main pass."""
    scale = SIZE / 1024

    def frame(*overrides):
        image = renderer.render(apply_overrides(default_scene(), list(overrides)))[..., :3]
        return image, dict(renderer.objects.triangles)

    exact, exact_drawn = frame("terrain.detail_error=0", "terrain.reflection_error=0")
    image, drawn = frame("terrain.detail_error=0", f"terrain.reflection_error={4 * scale}")
    assert drawn["reflection"] < 0.5 * exact_drawn["reflection"]
    assert (drawn["main"], drawn["refraction"]) == (exact_drawn["main"], exact_drawn["refraction"])
    assert 0.0 < image_error(image, exact)["rmse"] < 1.0 / 255
    _, finest_mirror = frame("terrain.detail_error=4", "terrain.reflection_error=0")
    assert finest_mirror["reflection"] == exact_drawn["reflection"] and finest_mirror["main"] < exact_drawn["main"]


def test_each_pass_keeps_exactly_the_tiles_on_its_side_of_the_water(renderer):
    """Seen from high above, every tile is in view: the main pass keeps them all, the mirror those
    rising above the water, the refraction those reaching below it (finest level: ``pixel`` None)."""
    scene = apply_overrides(default_scene(), ["camera.position=0,200,20", "camera.pitch=-89"])
    renderer.render(scene)
    objects = renderer.objects
    (placement, mesh, _, _), corners = objects.slots[0], objects.tile_corners[0]
    tiles = {variant: sum(count for _, _, count in objects.runs(placement, mesh, corners, variant, None))
             // mesh.levels[0].runs[0, 1] for variant in ("main", "reflection", "refraction")}
    top, bottom = corners[..., 1].max(axis=1), corners[..., 1].min(axis=1)
    assert tiles == {"main": len(corners), "reflection": int((top > 0).sum()), "refraction": int((bottom < 0).sum())}
    assert 0 < tiles["reflection"] < len(corners) and 0 < tiles["refraction"] < len(corners)


def test_tiles_are_drawn_nearest_first(renderer):
    """The depth test can only spare the shading of hidden fragments if what hides them came first:
    the main pass's first draw starts at a nearer tile than its last (finest level: one draw a tile
    but where neighbours merge)."""
    renderer.render(default_scene())
    objects = renderer.objects
    (placement, mesh, _, _), corners = objects.slots[0], objects.tile_corners[0]
    distance = np.linalg.norm(corners.mean(axis=1) - objects.eye, axis=1)
    runs = objects.runs(placement, mesh, corners, "main", None)
    starts = [next(t for t, (f, _) in enumerate(mesh.levels[level].runs) if f == first) for level, first, _ in runs]
    assert distance[starts[0]] < np.median(distance) < distance[starts[-1]]


@pytest.mark.parametrize("pose", [[], ["camera.position=0,0.5,55"], ["camera.position=60,3,20", "camera.yaw=180"],
                                  ["camera.position=45,2,60", "camera.yaw=-135"], ["camera.position=0,-2,70"]])
def test_tiles_the_terrain_hides_are_left_out_without_changing_the_picture(renderer, monkeypatch, pose):
    """The tiles the heightfield hides from the eye (occlusion.py) are not drawn, and the frame and
    its depth are byte for byte those with every tile drawn, from the default view, grazing the
    water, from the side, from a corner and from under the water."""
    from wgpu_ocean.passes import objects

    scene = apply_overrides(default_scene(), pose)
    culled = renderer.render(scene)
    culled_depth, hidden, drawn = renderer.read_depth(), renderer.objects.tile_hidden[0].sum(), renderer.objects.triangles["main"]
    monkeypatch.setattr(objects.SceneObjects, "hidden", lambda self, placement, mesh, origin: np.zeros(len(mesh.tiles), dtype=bool))
    full = renderer.render(scene)
    assert hidden > 0 and drawn < renderer.objects.triangles["main"]
    assert np.array_equal(culled, full) and np.array_equal(culled_depth, renderer.read_depth())


def test_every_line_of_sight_to_a_hidden_tile_passes_under_the_field_first():
    """occlusion.hidden_tiles against brute force: on a random field, seen from several eyes, each
    segment from the eye to a point on a hidden tile's top passes below some block's lowest vertex
    on the way (so the surface hides it), and some tiles are hidden."""
    from wgpu_ocean.meshes import BLOCK_CELLS
    from wgpu_ocean.occlusion import hidden_tiles

    rng = np.random.default_rng(5)
    c = np.linspace(-1.0, 1.0, 257)
    x, z = np.meshgrid(c, c)
    bumps = np.kron(rng.random((9, 9)), np.ones((32, 32)))[:257, :257]
    geometry = heightfield_geometry(np.exp(-4.0 * (x ** 2 + z ** 2)) * (0.7 + 0.3 * bumps) + 0.05 * rng.random((257, 257)) - 0.35)
    size, height = np.array([60.0, 12.0, 60.0]), 12.0
    tiles = geometry.tiles * size
    blocks = geometry.blocks * size
    block_side = size[0] * BLOCK_CELLS / 256
    per_side = int(round(size[0] / block_side))
    found = 0
    for eye in ([0.0, 2.0, 45.0], [35.0, 1.0, 35.0], [-40.0, 3.0, 10.0], [5.0, 4.0, -60.0]):
        eye = np.array(eye)
        hidden = hidden_tiles(tiles, blocks, geometry.rim * height, eye, 0.1)
        found += hidden.sum()
        for lo, hi in tiles[hidden]:
            u, v = np.meshgrid(np.linspace(0.0, 1.0, 7), np.linspace(0.0, 1.0, 7))
            tops = np.stack([lo[0] + u.ravel() * (hi[0] - lo[0]), np.full(u.size, hi[1]), lo[2] + v.ravel() * (hi[2] - lo[2])], axis=1)
            s = np.linspace(0.0, 1.0, 2000)[1:-1, None, None]
            points = eye + s * (tops - eye)  # (samples, targets, 3)
            ix = np.floor((points[..., 0] + size[0] / 2) / block_side).astype(int)
            iz = np.floor((points[..., 2] + size[2] / 2) / block_side).astype(int)
            inside = (ix >= 0) & (ix < per_side) & (iz >= 0) & (iz < per_side)
            lowest = blocks[np.clip(iz, 0, per_side - 1) * per_side + np.clip(ix, 0, per_side - 1), 0, 1]
            assert (inside & (points[..., 1] < lowest)).any(axis=0).all()
    assert found > 0
