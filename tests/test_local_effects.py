"""Scene objects and local effects: mirrored/squashed local targets where the projection puts
them, clipping at the water plane (hardware and discard paths alike), soft edges and tint at the
shore, which passes run, the timestamp unit, and OBJ errors."""

from __future__ import annotations

import dataclasses
import json
import math
import time

import numpy as np
import pytest

from wgpu_ocean import cli
from wgpu_ocean.gpu import create_context
from wgpu_ocean.params import ObjectParams, apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

SIZE = 192
BOX_DISTANCE = 9.0  # camera at z = 70, the box's front face at z = 61


@pytest.fixture(scope="module")
def ctx():
    return create_context("cpu")


@pytest.fixture(scope="module")
def renderer(ctx):
    return Renderer(SIZE, SIZE, ctx=ctx)


def box_obj_text() -> str:
    """A unit cube at the origin: six quads, counter-clockwise from outside, each with its face normal."""
    vertices, normals, faces = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            normal = sign * np.eye(3)[axis]
            u, v = np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]
            if np.dot(np.cross(u, v), normal) < 0:
                u, v = v, u
            first = len(vertices) + 1
            vertices += [0.5 * (normal + a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            normals.append(normal)
            faces.append(" ".join(f"{first + k}//{len(normals)}" for k in range(4)))
    return "".join([*("v %g %g %g\n" % tuple(p) for p in vertices), *("vn %g %g %g\n" % tuple(n) for n in normals),
                    *(f"f {f}\n" for f in faces)])


@pytest.fixture(scope="module")
def box_obj(tmp_path_factory):
    path = tmp_path_factory.mktemp("obj") / "box.obj"
    path.write_text(box_obj_text())
    return str(path)


def box_scene(path, y_centre, eye_height=0.0):
    """Terrain off, one 2 x 6 x 2 box at z = 60; the eye on the water plane, so y = 0 is the middle row."""
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", f"camera.position=[0, {eye_height}, 70]"])
    scene.objects = [ObjectParams(path=path, position=(0.0, y_centre, 60.0), scale=(2.0, 6.0, 2.0),
                                  color=(0.9, 0.2, 0.1))]
    return scene


def covered(renderer, scene, view):
    renderer.view_mode = view
    try:
        image = renderer.render(scene)
    finally:
        renderer.view_mode = "final"
    return image[..., 3] > 0


def expected_rect(y_low, y_high, fov=72.0):
    """Pixel rows and columns whose centres the front face (x = +-1 at BOX_DISTANCE) covers."""
    t = math.tan(math.radians(fov) / 2.0)
    col = lambda x: (x / (BOX_DISTANCE * t) + 1.0) / 2.0 * SIZE
    row = lambda y: (1.0 - y / (BOX_DISTANCE * t)) / 2.0 * SIZE
    first = lambda edge: math.ceil(edge - 0.5)
    last = lambda edge: math.floor(edge - 0.5)
    return (first(row(y_high)), last(row(y_low))), (first(col(-1.0)), last(col(1.0)))


def assert_rect(mask, rows, cols):
    ys, xs = np.nonzero(mask)
    assert len(ys), "the target is empty"
    got = (ys.min(), ys.max()), (xs.min(), xs.max())
    assert np.allclose(got, (rows, cols), atol=1), (got, (rows, cols))
    r0, r1 = rows
    c0, c1 = cols
    assert mask[r0 + 1:r1, c0 + 1:c1].all(), "the face is covered in full"


def test_box_above_water_is_mirrored_in_the_reflection_target_and_clipped_at_the_plane(renderer, box_obj):
    scene = box_scene(box_obj, 2.5)  # y from -0.5 to 5.5
    mask = covered(renderer, scene, "reflection")
    # The part above the water mirrored to -5.5..0; the part below would mirror above the horizon.
    assert_rect(mask, *expected_rect(-5.5, 0.0))
    assert not mask[: SIZE // 2 - 1].any(), "nothing from below y = 0 is mirrored"


def test_box_below_water_is_squashed_in_the_refraction_target_and_clipped_at_the_plane(renderer, box_obj):
    scene = box_scene(box_obj, -2.5)  # y from -5.5 to 0.5
    mask = covered(renderer, scene, "refraction")
    assert_rect(mask, *expected_rect(-5.5 * 0.75, 0.0))
    assert not mask[: SIZE // 2 - 1].any(), "nothing from above y = 0 is refracted"


def test_discard_fallback_matches_hardware_clip_distances(ctx, renderer):
    if not ctx.has("clip-distances"):
        pytest.skip("adapter lacks clip-distances: only the discard path exists here")
    fallback = Renderer(SIZE, SIZE, ctx=dataclasses.replace(ctx, features=ctx.features - {"clip-distances"}))
    assert renderer.objects.hardware_clip and not fallback.objects.hardware_clip
    scene = default_scene()
    for view in ("reflection", "refraction", "final"):
        renderer.view_mode = fallback.view_mode = view
        a = renderer.render(scene).astype(int)
        b = fallback.render(scene).astype(int)
        assert np.abs(a - b).max() <= 1, view
    renderer.view_mode = "final"


@pytest.fixture(scope="module")
def shore(renderer):
    """The default scene's soft-edge alpha view, and per column the first water row below the
    terrain (in the alpha view water pixels are grey, the terrain is not)."""
    renderer.view_mode = "alpha"
    alpha_view = renderer.render(default_scene())[..., :3].astype(int)
    renderer.view_mode = "final"
    grey = np.ptp(alpha_view, axis=2) <= 2
    shore_rows = {c: SIZE - np.argmin(grey[::-1, c]) for c in range(SIZE) if not grey[SIZE // 2:, c].all()}
    assert len(shore_rows) > SIZE // 3, "the terrain meets the water across much of the view"
    return alpha_view[..., 0] / 255.0, shore_rows


def test_soft_edges_fade_to_zero_at_the_terrain_and_are_opaque_in_open_water(shore):
    alpha, shore_rows = shore
    at_shore = np.array([alpha[r, c] for c, r in shore_rows.items()])
    off_shore = np.array([alpha[min(r + 6, SIZE - 1), c] for c, r in shore_rows.items()])
    assert at_shore.min() <= 0.02 and np.median(at_shore) < 0.4, np.percentile(at_shore, [0, 50, 100])
    assert np.median(off_shore) > np.median(at_shore) + 0.3
    assert (alpha[-10:] == 1.0).all(), "open water near the camera is opaque"


def test_tint_is_shallow_at_the_shore_and_deep_in_open_water(renderer, shore):
    """With clarity 0 the water shows only tint and reflections; the same view without the terrain
    is all deep water, so the difference at a pixel is the tint the terrain's depth delta gave it."""
    alpha, shore_rows = shore
    with_terrain = renderer.render(apply_overrides(default_scene(), ["water.clarity=0"]))[..., :3].astype(float)
    open_sea = renderer.render(apply_overrides(default_scene(), ["water.clarity=0", "terrain.enabled=false"]))
    open_sea = open_sea[..., :3].astype(float)
    green = lambda image, r, c: image[r, c, 1] - image[r, c, 2]  # shallow: green >= blue; deep: green << blue
    shallower = []
    for c, r in shore_rows.items():
        opaque = [row for row in range(r, SIZE) if alpha[row, c] == 1.0]  # nearest pixel the terrain does not show through
        if opaque:
            shallower.append(green(with_terrain, opaque[0], c) - green(open_sea, opaque[0], c))
    assert len(shallower) > len(shore_rows) // 2 and np.median(shallower) > 10, np.percentile(shallower, [10, 50, 90])
    assert np.abs(with_terrain[-8:] - open_sea[-8:]).max() <= 2, "open water far from the shore is deep"


@pytest.mark.parametrize("case, present, absent", [
    ("default", {"reflection", "refraction", "depth_prepass"}, set()),
    ("empty", set(), {"reflection", "refraction", "depth_prepass"}),
    ("above", {"reflection", "depth_prepass"}, {"refraction"}),
    ("below", {"refraction", "depth_prepass"}, {"reflection"}),
])
@pytest.mark.parametrize("geometry", ["grid", "pixel"])
def test_passes_run_only_when_the_scene_needs_them(renderer, box_obj, case, present, absent, geometry):
    """The depth pre-pass runs only where the grid draws the water: the per-pixel solve reads the
    main pass's depth instead."""
    if geometry == "pixel":
        present, absent = present - {"depth_prepass"}, absent | {"depth_prepass"}
    scene = {
        "default": default_scene(),
        "empty": apply_overrides(default_scene(), ["terrain.enabled=false"]),
        "above": box_scene(box_obj, 3.5, 4.0),  # y 0.5 .. 6.5
        "below": box_scene(box_obj, -3.5, 4.0),  # y -6.5 .. -0.5
    }[case]
    renderer.render(apply_overrides(scene, [f"water.geometry={geometry}"]))
    drawn = set(renderer.stats.passes)
    passes = drawn | set(renderer.stats.kept)  # kept: drawn in an earlier frame, unchanged since
    assert present <= passes and not (absent & passes) and "main" in passes, renderer.stats
    assert set(renderer.stats.pass_ms) <= drawn | {"frame"}


def test_render_stats_file_lists_passes_and_times(tmp_path, capsys):
    stats = tmp_path / "stats.json"
    rc = cli.main(["render", "--adapter", "cpu", "--width", "96", "--height", "96", "--out", str(tmp_path / "o.png"),
                   "--stats", str(stats), "--set", "terrain.enabled=false"])
    assert rc == 0
    report = json.loads(stats.read_text())
    # What made the image written: every pass it needed drew in it, none kept from before.
    assert {"sky_cubemap", "main", "composite"} <= set(report["passes"]) and report["kept"] == [], report
    # The timed frame, a still one again: the sky cube and the objects (none, a still camera) kept,
    # the cone pre-pass and the composite drawn (the surface at the frame's time).
    timed = report["timed_frame"]
    assert timed["passes"] == ["cone", "composite"] and timed["kept"] == ["sky_cubemap", "main"], report
    assert report["timing"] in ("gpu-timestamps", "cpu")
    for times in (report["pass_ms"], timed["pass_ms"]):
        assert all(ms > 0 for ms in times.values()) and times
    if report["timing"] == "gpu-timestamps":
        assert "sky_cubemap" in report["pass_ms"] and set(timed["pass_ms"]) == {"cone", "composite"}, report


def test_timestamp_ticks_are_nanoseconds(renderer):
    if not renderer.timer.enabled:
        pytest.skip("no timestamp-query: the stats hold CPU times")
    scene = default_scene()
    renderer.render(scene)
    command = renderer.encode(scene, renderer.color_view)
    start = time.perf_counter()
    renderer.device.queue.submit([command])
    gpu_ms = sum(renderer.collect_stats().pass_ms.values())
    cpu_ms = (time.perf_counter() - start) * 1000.0
    # The GPU passes run inside the CPU interval around submit and read-back, and fill most of it.
    assert 0.3 * cpu_ms < gpu_ms <= cpu_ms * 1.05 + 0.5, (gpu_ms, cpu_ms)


def _scene_with_object(tmp_path, obj_path):
    scene = tmp_path / "scene.toml"
    scene.write_text(f'[[objects]]\npath = "{obj_path}"\n')
    return scene


@pytest.mark.parametrize("content, message", [
    (None, "cannot read mesh file"), ("v 1 2\nf 1 2 9\n", "malformed OBJ"), ("not an obj at all\n", "malformed OBJ"),
    ("v 0 0 0\nv 1 0 0\nv 0 0 1\nf 0 1 2\n", "index 0 is not allowed"),
    ("v 0 0 0\nv 1e39 0 0\nv 0 0 1\nf 1 2 3\n", "float32"),
])
def test_bad_obj_fails_with_one_line_and_exit_2(tmp_path, capsys, content, message):
    obj = tmp_path / "mesh.obj"
    if content is not None:
        obj.write_text(content)
    out = tmp_path / "out.png"
    rc = cli.main(["render", "--adapter", "cpu", "--width", "32", "--height", "32",
                   "--scene", str(_scene_with_object(tmp_path, obj)), "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and not out.exists()
    assert len(err) == 1 and "objects.0.path" in err[0] and message in err[0], err


def test_a_steady_frame_creates_no_gpu_objects(renderer, monkeypatch):
    scene = default_scene()
    renderer.render(scene)
    made = []
    for name in ("create_buffer", "create_buffer_with_data", "create_bind_group", "create_render_pipeline",
                 "create_texture", "create_shader_module"):
        original = getattr(renderer.device, name)
        monkeypatch.setattr(renderer.device, name, lambda *a, _f=original, _n=name, **k: made.append(_n) or _f(*a, **k))
    renderer.render(scene)
    assert made == []


def test_a_flattened_object_is_lit_like_a_nearly_flat_one(renderer, box_obj):
    """A zero scale component: the normal is the flattened surface's, not 0 / 0 (a black object)."""
    def looking_down(scale_y):
        scene = apply_overrides(default_scene(), ["terrain.enabled=false", "camera.position=0,6,66", "camera.pitch=-45"])
        scene.objects = [ObjectParams(path=box_obj, position=(0.0, 1.0, 60.0), scale=(4.0, scale_y, 4.0),
                                      color=(0.9, 0.2, 0.1))]
        return renderer.render(scene)[..., :3].astype(int)

    flat, thin = looking_down(0.0), looking_down(1e-3)
    red = lambda image: image[..., 0] > image[..., 1] + 80  # noqa: E731  (the box's lit top)
    both = red(flat) & red(thin)
    assert both.sum() > 1000 and (red(flat) ^ red(thin)).sum() < 2 * SIZE  # the same square, to an edge row
    assert np.abs(flat - thin)[both].max() <= 2


GRAZING_ROWS = 16  # rows below the horizon where rays graze the crests at this size


def objects_depth(renderer):
    """The main pass's depth of the last pixel-geometry frame: the objects alone (reversed-Z, 0: none)."""
    import wgpu

    return renderer._read(renderer.targets.textures["depth"], np.float32, 1, wgpu.TextureAspect.depth_only)


def test_pixel_and_grid_geometry_put_the_same_things_in_front(renderer, box_obj):
    """The terrain and two boxes, one through the water: where the float64 water and an object are
    more than DEPTH_MARGIN apart in depth, both geometries keep the nearer one (the grid by the
    depth test, the solve by comparing its hit with the objects' depth), and the shading that the
    depth behind the water steers (tint, clarity, soft edges) agrees."""
    from wgpu_ocean.reference import first_crossing, pixel_rays

    depth_margin = 0.01  # relative: the 513 grid's geometric error is far below this but for the horizon
    scene = apply_overrides(default_scene(), ["camera.position=0,3,72", "camera.pitch=-8"])
    scene.objects = [ObjectParams(path=box_obj, position=(-3.0, 0.5, 62.0), scale=(2.0, 5.0, 2.0), color=(0.8, 0.3, 0.2)),
                     ObjectParams(path=box_obj, position=(3.0, -2.0, 62.0), scale=(3.0, 3.0, 3.0), color=(0.9, 0.8, 0.2))]
    shown = {}
    for geometry in ("grid", "pixel"):
        shown[geometry] = renderer.render(apply_overrides(scene, [f"water.geometry={geometry}"]))[..., :3].astype(int)
        shown[geometry + " depth"] = renderer.read_depth()
    objects = objects_depth(renderer)
    camera = renderer.camera(scene)
    ys, xs = np.nonzero(objects > 0.0)
    dirs = pixel_rays(camera, SIZE, SIZE, xs + 0.5, ys + 0.5)
    along = dirs @ camera.forward
    exact, _ = first_crossing(renderer.surface_for(scene).prepare(scene, camera), camera.local_position, dirs,
                              camera.near / along)
    water = np.where(np.isfinite(exact), camera.near / (exact * along), 0.0)  # reversed-Z
    behind = objects[ys, xs]
    clear = np.abs(water - behind) > depth_margin * behind
    exact_front = water > behind
    front = {g: shown[g + " depth"][ys, xs] > behind * (1 + 1e-6) for g in ("grid", "pixel")}
    assert clear.sum() > 2000 and exact_front[clear].any() and (~exact_front[clear]).any()
    # Exactly, but for rays that graze a crest near the horizon (measured: 3 pixels 9 to 10 rows
    # below it for the solve, 1 pixel 13 rows below for the grid, of 11315).
    near_horizon = ys < camera.horizon_row(SIZE) + GRAZING_ROWS
    for geometry in ("grid", "pixel"):
        wrong = clear & (front[geometry] != exact_front)
        assert not (wrong & ~near_horizon).any() and wrong.sum() <= 8, (geometry, wrong.sum())
    difference = np.abs(shown["grid"] - shown["pixel"]).max(axis=2)
    assert difference.mean() < 0.5 and np.mean(difference > 16) < 0.005, (difference.mean(), np.mean(difference > 16))



@pytest.mark.parametrize("side", [1.0, -1.0])
def test_the_water_is_continuous_across_the_terrain_border(renderer, side):
    """Straight down from 40 m over the heightfield's border (x = +-30 of the terrain centred at
    (0, 20), 60 wide), whose shelf ends 4 m under the water: the water's colour has no step there
    (at most 4 levels between neighbouring columns, the mean over the rows that cross the shelf),
    where the shelf's outer ring sinking away is all that hides it (unsunk it stepped by 36)."""
    x = side * 30.0
    scene = apply_overrides(default_scene(), [f"camera.position=[{x}, 40, 20]", "camera.pitch=-89", "camera.yaw=-90",
                                              "water.bump_height=0", "waves.0.amplitude=0", "waves.1.amplitude=0"])
    image = renderer.render(scene)[..., :3].astype(float)
    # The camera looks straight down with -Z up the image: the border runs down the middle column.
    profile = image[SIZE // 4: 3 * SIZE // 4].mean(axis=0)
    centre = SIZE // 2
    around = profile[centre - SIZE // 16: centre + SIZE // 16]  # 3.6 m either side
    steps = np.abs(np.diff(around, axis=0)).max(axis=1)
    assert steps.max() <= 4.0, steps.round(1)
    open_sea = profile[centre + int(side) * (SIZE // 4)]
    assert np.abs(around[-1 if side > 0 else 0] - open_sea).max() <= 2.0, "the border's outer side is the open sea"
