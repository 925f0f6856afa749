"""The per-pixel water solve (wgsl/ray_surface.wgsl) against the float64 first crossings.

Each pose casts the view rays of a 1024-pixel-high view (the readback needs no target of that
size) through the GPU's surface_hit() and through reference.first_crossing, and scores the GPU's
distance in pixels as the bench's geometric error does (reference.pixel_error). The figures each
bound is set from are in the comments (lavapipe, the solver's default pipeline constants).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wgpu_ocean import waves as wavemath
from wgpu_ocean.bench.memory import resident_mb
from wgpu_ocean.camera import Camera
from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.params.toml_io import load_scene
from wgpu_ocean.readback import RayReadback
from wgpu_ocean.reference import first_crossing, pixel_angle, pixel_error, pixel_rays
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.surface import twin

HEIGHT = 1024  # the view the pixel errors are measured in
SCENES = Path(__file__).resolve().parent.parent / "scenes"
LATTICE = 24  # rays per side of a pose's pixel lattice
P90_PX = 0.25  # the bound
# Where a ray grazes the waves, its first crossing may be a crest tip it passes a hair's breadth
# inside, and where it comes down at less than a bump's slope, a bump's crest: the march can step
# over either and hit the water behind, which the pixel measure counts as the whole distance
# between them. So the largest errors are bounded far looser than the p90 (each pose states its
# figures), and closely only in the default view's rows at least NEAR_ROWS below the horizon
# (max 0.12 px there).
NEAR_ROWS = 128
NEAR_MAX_PX = 0.5
# All four waves at steepness 1: the horizontal gain sum Q / N is 1, the looping limit.
LOOPING = [
    "waves.0.steepness=1", "waves.1.steepness=1",
    "waves.2.amplitude=0.04", "waves.2.frequency=0.8", "waves.2.speed=1.1", "waves.2.steepness=1", "waves.2.direction=-0.3,1",
    "waves.3.amplitude=0.05", "waves.3.frequency=0.9", "waves.3.speed=3", "waves.3.steepness=1", "waves.3.direction=0.6,-0.8",
]
# One long smooth wave whose crests reach the top of the slab, seen from just above it at a
# grazing angle: rays pass through a crest, come out behind it and meet the next.
CREST = ["waves.0.amplitude=0.5", "waves.0.frequency=0.5", "waves.0.steepness=0.5", "waves.0.speed=0",
         "waves.0.direction=0,1", "waves.1.amplitude=0", "water.bump_height=0", "water.bounce_amplitude=0",
         "camera.position=0,0.8,70", "camera.pitch=-2"]


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(64, 64, ctx=gpu)


@pytest.fixture(scope="module")
def readback(renderer):
    return RayReadback(renderer)


def lattice(n: int = LATTICE):
    centres = (np.arange(n) + 0.5) * HEIGHT / n
    x, y = np.meshgrid(centres, centres)
    return x.ravel(), y.ravel()


def below_horizon(camera, rows, n: int = 32):
    """Pixel centres ``rows`` pixels below the horizon, n across."""
    x = (np.arange(n) + 0.5) * HEIGHT / n
    return np.tile(x, len(rows)), np.repeat(camera.horizon_row(HEIGHT) + np.asarray(rows, float), n)


def surface_height_at_camera(renderer, scene) -> float:
    camera = Camera.from_params(scene.camera, 1.0)
    return float(renderer.surface_for(scene).prepare(scene, camera).height_above(np.zeros((1, 2)))[0])


class Solve:
    """The GPU's hits and the float64 first crossings for the view rays through pixels (x, y)."""

    def __init__(self, renderer, readback, scene, pixels, constants=None):
        self.camera = camera = Camera.from_params(scene.camera, 1.0)
        self.x, self.y = pixels
        self.dirs = pixel_rays(camera, HEIGHT, HEIGHT, self.x, self.y)
        self.t_near = camera.near / (self.dirs @ camera.forward)
        self.eye = camera.local_position
        self.reference = renderer.surface_for(scene).prepare(scene, camera)
        self.exact, self.exact_rest = first_crossing(self.reference, self.eye, self.dirs, self.t_near)
        self.hit, self.t, self.rest, self.normal = readback.hits(scene, self.eye, self.dirs, self.t_near, constants, HEIGHT)
        self.water = np.isfinite(self.exact)
        both = self.water & self.hit
        self.pixels = pixel_error(self.reference, self.eye, self.dirs[both], self.exact[both], self.t[both],
                                  pixel_angle(camera, HEIGHT))
        self.rows_below = (self.y - camera.horizon_row(HEIGHT))[both]

    def check(self, max_px: float, agree: float = 1.0) -> None:
        """No NaN or Inf, hit or miss as the reference on at least ``agree`` of the rays, p90 under
        P90_PX and max under ``max_px``."""
        assert np.isfinite(self.t).all() and np.isfinite(self.rest).all(), "NaN or Inf in the solve"
        assert np.mean(self.hit == self.water) >= agree, \
            f"hit or miss differs from the reference on {np.mean(self.hit != self.water):.1%} of the rays"
        if not len(self.pixels):
            return
        p90 = np.percentile(self.pixels, 90)
        assert p90 < P90_PX, f"p90 {p90:.3f} px (median {np.median(self.pixels):.4f}, max {self.pixels.max():.2f})"
        assert self.pixels.max() < max_px, f"max {self.pixels.max():.2f} px"

    def near_max(self) -> float:
        """The largest error at least NEAR_ROWS below the horizon."""
        return float(self.pixels[self.rows_below >= NEAR_ROWS].max())


def test_default_view(renderer, readback):
    """Default waves with their bumps: p90 0.006 px, max 19 px (a crest tip near the horizon)."""
    solve = Solve(renderer, readback, default_scene(), lattice(32))
    solve.check(max_px=30.0)
    assert solve.near_max() < NEAR_MAX_PX
    # The rest position is where the surface meets the ray: what the composite shades.
    both = solve.water & solve.hit
    points = solve.eye + solve.t[both, None] * solve.dirs[both]
    footprint = solve.t[both] * pixel_angle(solve.camera, HEIGHT)
    miss = np.linalg.norm(solve.reference.positions(solve.rest[both]) - points, axis=1) / footprint
    assert np.percentile(miss, 90) < P90_PX
    # The normal is the exact one within a Newton step (a probe across a texel edge sees the
    # bilinear bump's next slope): median 0.02 degrees; 128+ rows below the horizon p90 0.09, max 3.1.
    exact = solve.reference.normals(solve.exact_rest[both])
    angle = np.degrees(np.arccos(np.clip(np.sum(exact * solve.normal[both], axis=1), -1.0, 1.0)))
    near = solve.rows_below >= NEAR_ROWS
    assert np.median(angle) < 0.1 and np.percentile(angle[near], 90) < 0.5 and angle[near].max() < 10.0


def test_rows_below_the_horizon(renderer, readback):
    """Level camera, 32 to 96 rows below the horizon (rays 40 to 130 units long): p90 0.014 px, max 6.2 px."""
    scene = default_scene()
    solve = Solve(renderer, readback, scene, below_horizon(Camera.from_params(scene.camera, 1.0), [32, 48, 64, 96]))
    solve.check(max_px=12.0)


# Nearer the horizon rays graze the waves for hundreds of units and meet them first at crest tips
# the march steps over: 1 to 16 rows below it, median 0.62 px, p90 10.1 px, max 29 px (64 probes;
# 32: median 2.8, p90 13.9; 16: median 6.5, p90 26). This misses the 0.25 px; the 513
# projected grid has p90 21 px there.
HORIZON_MEDIAN_PX = 1.0
HORIZON_P90_PX = 13.0


def test_horizon(renderer, readback):
    scene = default_scene()
    solve = Solve(renderer, readback, scene, below_horizon(Camera.from_params(scene.camera, 1.0), [1, 2, 4, 8, 16]))
    assert np.isfinite(solve.t).all() and (solve.hit == solve.water).all()
    assert np.median(solve.pixels) < HORIZON_MEDIAN_PX
    assert np.percentile(solve.pixels, 90) < HORIZON_P90_PX


@pytest.mark.parametrize("pitch", [-89.0, 89.0])
def test_straight_down_and_up(renderer, readback, pitch):
    """Straight down every ray meets the water (max 0.11 px); straight up none does."""
    scene = apply_overrides(default_scene(), [f"camera.pitch={pitch}"])
    solve = Solve(renderer, readback, scene, lattice())
    solve.check(max_px=NEAR_MAX_PX)
    assert solve.water.all() and solve.hit.all() if pitch < 0 else not (solve.water.any() or solve.hit.any())


@pytest.mark.parametrize("offset", [0.01, -0.01])
def test_eye_a_hair_above_and_below_the_surface(renderer, readback, offset):
    """The eye inside the slab, 0.01 above or below the surface: p90 0.002 and 0.002 px, max 91 and 16 px.
    0.6 and 0.4 % of the rays, rising slowly from the eye, pass through a crest tip the march steps over."""
    scene = default_scene()
    height = surface_height_at_camera(renderer, scene) + offset
    scene = apply_overrides(scene, [f"camera.position=0,{height},70"])
    solve = Solve(renderer, readback, scene, lattice(32))
    solve.check(max_px=150.0, agree=0.98)
    assert solve.water.any() and (~solve.water).any()


@pytest.mark.parametrize("overrides", [
    ["camera.position=0,10000,70", "camera.pitch=-30"],
    ["camera.position=1000000,4,70"],
    ["time=10000000"],
], ids=["eye at y 1e4", "x 1e6", "t 1e7"])
def test_far_eye_far_position_late_time(renderer, readback, overrides):
    """p90 0.009, 0.004 and 0.006 px; max 0.02, 0.16 and 4.1 px."""
    solve = Solve(renderer, readback, apply_overrides(default_scene(), overrides), lattice())
    solve.check(max_px=10.0)


def test_high_eye_at_the_horizon(renderer, readback):
    """From y = 1e4 rows just below the horizon meet the water 1e6 to 1e7 units away: p90 0.011 px, max 0.02."""
    scene = apply_overrides(default_scene(), ["camera.position=0,10000,70"])
    solve = Solve(renderer, readback, scene, below_horizon(Camera.from_params(scene.camera, 1.0), [1, 4, 16, 64]))
    solve.check(max_px=NEAR_MAX_PX)


def test_waves_at_the_looping_limit(renderer, readback):
    """Four waves at steepness 1 (sum Q / N = 1: cusps), looking 60 degrees down: p90 0.0000 px,
    max 0.06 px, bounded at 10 (near the cusps Newton's inversion of the horizontal shift is poor:
    at 32 probes and a bolder march, 4.5 px)."""
    assert sum(w.q * w.amplitude * w.frequency for w in wavemath.prepare(apply_overrides(default_scene(), LOOPING).waves)) \
        == pytest.approx(1.0)
    scene = apply_overrides(default_scene(), LOOPING + ["camera.pitch=-60"])
    solve = Solve(renderer, readback, scene, lattice(16))
    solve.check(max_px=10.0)


def test_first_hit_where_a_crest_hides_the_water_behind_it(renderer, readback):
    """Rays that cross a crest, come out behind it and meet the water again: the GPU hit is the
    crest's front (median 0.0000 px, max 0.99 px), before the ray comes out."""
    scene = apply_overrides(default_scene(), CREST)
    rows = np.arange(512, 700, 2) + 0.5
    solve = Solve(renderer, readback, scene, (np.full_like(rows, 512.5), rows))
    out, _ = first_crossing(solve.reference, solve.eye, solve.dirs, solve.exact * (1 + 1e-9))
    behind, _ = first_crossing(solve.reference, solve.eye, solve.dirs, out * (1 + 1e-9))
    hidden = np.isfinite(behind)
    assert hidden.sum() >= 20
    assert (solve.hit[hidden] & (solve.t[hidden] < out[hidden])).all()
    solve.check(max_px=1.5)


def test_the_march_steps_onto_a_near_crossing(renderer, readback):
    """Calm's eye is 0.19 m over its slab, so the march's least step is 3.4 % of the distance: in
    its near water the least step overshot the crossing the tangent plane predicted (by a median
    33 tolerances) and the refine came back in 2 or 3 probes. Stepping onto that crossing
    (ray_newton_near) took the rays 64 or more rows under the horizon from 6.63 probes to 5.83
    (a 32-ray lattice every 16 rows), each within 0.16 px of the crossing met without it."""
    scene = apply_overrides(load_scene(SCENES / "calm.toml"), ["terrain.enabled=false"])
    renderer.render(scene)  # the spectrum's textures at the scene's time
    camera = Camera.from_params(scene.camera, 1.0)
    x, y = below_horizon(camera, np.arange(64.0, HEIGHT - camera.horizon_row(HEIGHT), 16.0))
    dirs = pixel_rays(camera, HEIGHT, HEIGHT, x, y)
    t_near = camera.near / (dirs @ camera.forward)
    solves = {}
    for onto in (True, False):
        constants = {"ray_newton_near": onto}
        hit, t, _, normal = readback.hits(scene, camera.local_position, dirs, t_near, constants, HEIGHT)
        solves[onto] = hit, t, normal, readback.probes(scene, camera.local_position, dirs, t_near, constants, HEIGHT)
    assert solves[True][0].all() and solves[False][0].all()
    assert solves[True][3].mean() < 0.93 * solves[False][3].mean(), \
        f"probes a ray {solves[True][3].mean():.2f}, {solves[False][3].mean():.2f} without stepping onto the crossing"
    # The distance between the two crossings on screen (reference.pixel_error's measure).
    t_off, normal = solves[False][1], solves[False][2]
    cos = np.abs(np.sum(normal * dirs, axis=1))
    moved = np.abs(solves[True][1] - t_off) * cos * np.sqrt(1.0 - cos ** 2) / (t_off * pixel_angle(camera, HEIGHT))
    assert moved.max() < 0.5, f"moved up to {moved.max():.2f} px"


def test_reference_first_crossing_is_exact():
    """Flat water: the plane's intersection; one wave: no crossing closer than found, by a dense march."""
    scene = apply_overrides(default_scene(), ["waves.0.amplitude=0", "waves.1.amplitude=0", "water.bump_height=0",
                                              "water.bounce_amplitude=0.5", "water.bounce_phase=0.25"])
    camera = Camera.from_params(scene.camera, 1.0)
    dirs = pixel_rays(camera, HEIGHT, HEIGHT, np.full(5, 512.5), np.array([520.5, 600.5, 800.5, 1000.5, 100.5]))
    t, rest = first_crossing(twin(scene, camera), camera.local_position, dirs)
    plane = (0.5 - camera.local_position[1]) / dirs[:, 1]
    assert np.allclose(t[:4], plane[:4], rtol=1e-12) and np.isinf(t[4]) and np.isnan(rest[4]).all()

    scene = apply_overrides(default_scene(), CREST)
    camera = Camera.from_params(scene.camera, 1.0)
    reference = twin(scene, camera)
    dirs = pixel_rays(camera, HEIGHT, HEIGHT, np.full(8, 512.5), np.linspace(530.5, 700.5, 8))
    t, _ = first_crossing(reference, camera.local_position, dirs)
    for d, hit in zip(dirs, t):
        samples = np.linspace(0.0, hit, 20000)[:-1]
        points = camera.local_position + samples[:, None] * d
        assert (points[:, 1] > reference.height_above(points[:, [0, 2]])).all()


def test_the_composite_solves_as_the_readback_does(renderer, readback):
    """The composite's water draw (view rays from the frame's matrices, scissored to the rows that
    can see the water) finds the hits the readback finds: read_depth runs its very solve."""
    size = renderer.height
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "water.geometry=pixel"])
    renderer.render(scene)
    depth = renderer.read_depth()
    camera = renderer.camera(scene)
    y, x = np.mgrid[0:size, 0:size]
    dirs = pixel_rays(camera, size, size, x.ravel() + 0.5, y.ravel() + 0.5)
    hit, t, _, _ = readback.hits(scene, camera.local_position, dirs, camera.near / (dirs @ camera.forward))
    assert ((depth.ravel() > 0) == hit).all()
    solved = camera.near / np.where(hit, depth.ravel(), 1.0) / (dirs @ camera.forward)
    # Float32 rays from the matrices and from the CPU differ in the last bits, which can change
    # which crest tip a grazing ray meets: compare the rows well below the horizon.
    near = hit & (y.ravel() >= camera.horizon_row(size) + 8)
    assert near.sum() > size * 8
    assert np.allclose(solved[near], t[near], rtol=1e-3)


@pytest.mark.parametrize("position, pitch", [((0, 4, 70), 0.0), ((0, 4, 70), -30.0), ((0, -3, 70), 10.0),
                                             ((0, 0.2, 70), 0.0), ((0, 40, 70), -89.0)])
def test_rows_meeting_slab_hold_every_water_pixel(position, pitch):
    """Camera.rows_meeting_slab, the rows a renderer scissors the solve to, holds every row whose rays meet the slab."""
    scene = apply_overrides(default_scene(), [f"camera.position={','.join(map(str, position))}", f"camera.pitch={pitch}"])
    camera = Camera.from_params(scene.camera, 1.0)
    low, high = twin(scene, camera).height_range
    first, end = camera.rows_meeting_slab(HEIGHT, low, high)
    y, x = np.mgrid[0:HEIGHT:4, 0:HEIGHT:64]
    dirs = pixel_rays(camera, HEIGHT, HEIGHT, x.ravel() + 0.5, y.ravel() + 0.5)
    eye = camera.position[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = np.where(eye > high, dirs[:, 1] < 0, np.where(eye < low, dirs[:, 1] > 0, True))
    rows = y.ravel()[reach]
    # Every row that can see the slab is inside, and little more (rows sampled 4 apart, 1 of margin).
    assert first <= rows.min() <= first + 6 and end - 6 <= rows.max() < end


def test_solves_hold_resident_memory_flat(renderer):
    """Pixel frames with the eye, the time and the waves changing every frame create no shader
    variants (lavapipe compiles one per uniform value that steers a loop or branch: about 0.3 MB each)."""
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "water.geometry=pixel"])
    rss = []
    for i in range(300):
        moved = apply_overrides(scene, [f"camera.position=0,{4 - 0.05 * (i % 97)},70", f"time={0.37 * i}",
                                        f"waves.0.amplitude={0.02 + 0.001 * (i % 50)}"])
        renderer.render(moved)
        rss.append(resident_mb())
    growth = float(np.median(rss[-50:]) - np.median(rss[20:70]))
    assert growth < 15.0, f"RSS grew {growth:.1f} MB over 300 frames"


def test_an_object_in_front_ends_the_search(renderer, readback):
    """t_far (an object's distance along the ray, inside the slab): a crossing before it is found as
    without one (no forced bracket at t_far), none is found where the object comes first."""
    scene = default_scene()
    camera = Camera.from_params(scene.camera, 1.0)
    x, y = below_horizon(camera, [64, 160, 320])  # clear of the horizon's grazing rays
    dirs = pixel_rays(camera, HEIGHT, HEIGHT, x, y)
    t_near = camera.near / (dirs @ camera.forward)
    exact, _ = first_crossing(twin(scene, camera), camera.local_position, dirs, t_near)
    assert np.isfinite(exact).all()
    free = readback.hits(scene, camera.local_position, dirs, t_near, height=HEIGHT)
    beyond = readback.hits(scene, camera.local_position, dirs, t_near, height=HEIGHT, t_far=np.maximum(exact, free[1]) * 1.05)
    short = readback.hits(scene, camera.local_position, dirs, t_near, height=HEIGHT, t_far=np.minimum(exact, free[1]) * 0.95)
    # The solve stops within ray_tolerance (0.8) pixel footprints: 1.1e-3 of the distance at 1024.
    assert free[0].all() and beyond[0].all() and np.allclose(beyond[1], exact, rtol=1.5e-3)
    assert not short[0].any()
