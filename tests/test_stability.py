"""Hard cases (issue 5, item 4): huge times, extreme cameras, degenerate parameters, odd viewports.

Each case must render without an exception and leave no NaN or Inf anywhere we can look: the
CPU-side uniforms and grid corners, a float (rgba16float) colour target, which keeps NaN where an
8-bit image cannot, and the depth target. Where water is in view the projected grid must cover
it up to the horizon:

- on the CPU, every sampled view ray (image borders and interior) that meets the slab |y| <= bound
  well below the horizon must meet it inside the grid's quad, at y = 0 and y = +-bound alike;
- on the GPU, every pixel whose ray crosses the whole slab before the grid's far distance must
  have water depth, so no gap shows at the screen edges.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wgpu_ocean import waves as wavemath
from wgpu_ocean.camera import Camera
from wgpu_ocean.constants import RAY_FAR
from wgpu_ocean.frame import frame_uniforms
from wgpu_ocean.params import WaveParams, apply_overrides, default_scene, param_specs
from wgpu_ocean.passes.composite import shading_uniforms
from wgpu_ocean.passes.water_grid import grid_uniforms
from wgpu_ocean.projected_grid import grid_far, plane_uv
from wgpu_ocean.surface import twin
from wgpu_ocean.readback import SurfaceReadback
from wgpu_ocean.reference import pixel_rays
from wgpu_ocean.renderer import Renderer

SIZE = 64
FLOAT_FORMAT = "rgba16float"
# Small grid and cube keep the whole file fast; coverage does not depend on the grid's density
# (the grid's outline is the quad's edges whatever the vertex count).
FAST = ["water.grid=65", "sky.cubemap_size=64"]
# GPU float32 positions ~100 units out and sin/cos of phases in [0, 2 pi) plus w (D . xz).
POSITION_TOLERANCE = 5e-4
# (u, v) slack for "inside the unit square": float64 round-off of the homography inverse.
UV_SLACK = 1e-9
# Rays this many times closer than the grid's far distance are "well below the horizon"
# (the grid ends where the strip left below the horizon is a quarter pixel: this is ~2 px).
BELOW_HORIZON = 8.0


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu, color_format=FLOAT_FORMAT)


def fast(scene, *overrides):
    return apply_overrides(scene, [*FAST, *overrides])


# -- checks ---------------------------------------------------------------------------------


def render_float(renderer, scene) -> np.ndarray:
    """One frame into the rgba16float target, read back as float32 (height, width, 4)."""
    # encode() may rebuild the targets (water.local_scale): let it pick the colour target it renders.
    renderer.device.queue.submit([renderer.encode(scene)])
    w, h = renderer.width, renderer.height
    data = renderer.device.queue.read_texture({"texture": renderer.color_target},
                                              {"bytes_per_row": w * 8, "rows_per_image": h}, (w, h, 1))
    return np.frombuffer(data, dtype=np.float16).reshape(h, w, 4).astype(np.float32)


def uv_of(corners: np.ndarray, xz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = corners[:, [0, 2, 3]]
    assert np.allclose(c[3], c[1] + c[2] - c[0], rtol=1e-9, atol=1e-9 * np.abs(c).max()), "not a homography"
    return plane_uv(corners, xz)


def check_finite_uniforms(frame) -> None:
    corners = frame.corners
    for block in (frame_uniforms(frame), frame.surface.uniforms(), shading_uniforms(frame), grid_uniforms(frame, 80)):
        for name in block.dtype.names:
            value = np.asarray(block[name], dtype=np.float64)
            assert np.all(np.isfinite(value)), f"uniform {name} = {value}"
    if corners is not None:
        assert np.all(np.isfinite(corners))
        # Every corner in front of the projector: the quad does not fold through infinity.
        assert np.all(corners[:, 3] > 0.0), corners


def sample_pixels(width: int, height: int, n: int = 24) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centres along the four image borders (the outermost pixels) and an interior lattice."""
    xs = (np.linspace(0, width - 1, min(n, width)) + 0.5)
    ys = (np.linspace(0, height - 1, min(n, height)) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    px = np.r_[xs, xs, np.full(len(ys), 0.5), np.full(len(ys), width - 0.5), gx.ravel()]
    py = np.r_[np.full(len(xs), 0.5), np.full(len(xs), height - 0.5), ys, ys, gy.ravel()]
    return px, py


def check_grid_coverage(frame) -> int:
    """Rays meeting the slab well below the horizon meet it inside the grid, and so does every rest
    point the waves can move there (a disc of the horizontal reach); returns how many rays were checked."""
    camera, corners, width, height = frame.camera, frame.corners, frame.width, frame.height
    bound, reach = frame.surface.vertical, frame.surface.horizontal
    around = reach * np.array([[math.cos(a), math.sin(a)] for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)])
    limit = grid_far(camera, bound, height) / BELOW_HORIZON
    px, py = sample_pixels(width, height)
    dirs = pixel_rays(camera, width, height, px, py)
    eye = camera.local_position
    checked = 0
    for plane in (0.0, bound, -bound):
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (plane - eye[1]) / dirs[:, 1]
        # In front of the near plane (a view depth) and well short of the horizon.
        seen = (np.isfinite(t) & (t * (dirs @ camera.forward) > camera.near)
                & (t * np.linalg.norm(dirs[:, [0, 2]], axis=1) < limit))
        if not np.any(seen):
            continue
        assert corners is not None, f"water in view at y = {plane} but the grid was dropped"
        points = (eye[None] + t[seen, None] * dirs[seen])[:, [0, 2]]
        uv, w = uv_of(corners, (points[:, None, :] + around[None]).reshape(-1, 2))
        inside = np.all((uv >= -UV_SLACK) & (uv <= 1 + UV_SLACK), axis=1) & (w > 0)
        assert np.all(inside), f"plane y = {plane}: rays outside the grid at uv {uv[~inside][:4]}"
        checked += int(seen.sum())
    return checked


def check_depth_coverage(frame, depth) -> int:
    """Pixels whose ray crosses the whole slab (from outside it) before the grid ends (the per-pixel
    solve: also before RAY_FAR along the ray) show water."""
    camera, bound = frame.camera, frame.surface.vertical
    eye = camera.local_position
    if abs(eye[1]) <= bound + camera.near:
        return 0  # inside the band the surface may be nearer than the near plane
    h, w = depth.shape
    py, px = np.mgrid[0:h, 0:w] + 0.5
    dirs = pixel_rays(camera, w, h, px.ravel(), py.ravel())
    exit_plane = -bound if eye[1] > 0 else bound
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (exit_plane - eye[1]) / dirs[:, 1]
    limit = grid_far(camera, bound, h) / BELOW_HORIZON
    crosses = np.isfinite(t) & (t > 0) & (t * np.linalg.norm(dirs[:, [0, 2]], axis=1) < limit)
    if frame.geometry == "pixel":
        crosses &= t < RAY_FAR  # where the solve's search ends
    drawn = depth.ravel() > 0.0
    assert np.all(drawn[crosses]), f"{np.sum(crosses & ~drawn)} of {crosses.sum()} water pixels have no water"
    return int(crosses.sum())


def render_checked(renderer, scene) -> tuple:
    """The frame, its float colour (finite) and its depth (finite, >= 0) for ``scene``."""
    frame = renderer.frame(scene)
    check_finite_uniforms(frame)
    image = render_float(renderer, scene)
    assert np.all(np.isfinite(image)), f"{np.sum(~np.isfinite(image))} non-finite colour values ({frame.geometry})"
    depth = renderer.read_depth()
    assert np.all(np.isfinite(depth)) and np.all(depth >= 0.0), frame.geometry
    return frame, image, depth


def check_case(renderer, scene, width=SIZE, height=SIZE) -> dict:
    """Both water geometries: the projected grid covering what it must, the per-pixel solve
    showing water wherever a ray crosses the whole slab."""
    renderer.resize(width, height)
    frame, image, depth = render_checked(renderer, apply_overrides(scene, ["water.geometry=grid"]))
    pixel_frame, pixel_image, pixel_depth = render_checked(renderer, apply_overrides(scene, ["water.geometry=pixel"]))
    return {"corners": frame.corners, "image": image, "depth": depth, "rays": check_grid_coverage(frame),
            "pixels": check_depth_coverage(frame, depth), "pixel_depth": pixel_depth,
            "pixel_pixels": check_depth_coverage(pixel_frame, pixel_depth)}


# -- huge animation times --------------------------------------------------------------------


def flat(scene):
    return apply_overrides(scene, ["water.bump_height=0", "water.bounce_amplitude=0"])


@pytest.mark.parametrize("t", [1e5, 1e6, 1e7, 1e9])
def test_phases_uploaded_reduced(t):
    """The shader never sees a large argument: phases are in [0, 2 pi) whatever the time."""
    scene = apply_overrides(default_scene(), [f"time={t}", "camera.position=1000000,4,-300000"])
    camera = Camera.from_params(scene.camera, 1.0)
    phases = twin(scene, camera).uniforms()["wave_b"][:, 1]
    assert np.all((phases >= 0.0) & (phases < 2 * math.pi + 1e-6))


@pytest.mark.parametrize("t", [1e5, 1e6, 1e7])
def test_surface_at_huge_times_matches_float64(renderer, t):
    scene = flat(apply_overrides(default_scene(), [f"time={t}"]))
    xz = np.array([0.0, 70.0]) + np.random.default_rng(3).uniform(-80, 80, size=(400, 2))
    gpu_points = SurfaceReadback(renderer).positions(scene, xz)
    assert np.max(np.abs(gpu_points - wavemath.displace(scene.waves, xz, t))) < POSITION_TOLERANCE


COMMENSURATE = [WaveParams(0.3, 0.7, 1.5, 1.0, (1.0, 0.3)), WaveParams(0.2, 1.0, 0.5, 0.5, (-0.4, 1.0)),
                WaveParams(0.1, 0.9, 2.5, 0.8, (0.7, -0.7)), WaveParams(0.0, 0.0, 9.0, 0.0, (1.0, 0.0))]


@pytest.mark.parametrize("waves", [default_scene().waves, COMMENSURATE], ids=["default", "three commensurate"])
def test_common_period_at_1e7_seconds(renderer, waves):
    """At t near 1e7 and t + one common period the GPU surface equals the float64 surface at t."""
    period = wavemath.common_period(waves)
    assert period is not None
    t = period * math.floor(1e7 / period)
    xz = np.array([0.0, 70.0]) + np.random.default_rng(4).uniform(-60, 60, size=(300, 2))
    reference = wavemath.displace(waves, xz, t)
    assert np.max(np.abs(wavemath.displace(waves, xz, t + period) - reference)) < 1e-6
    readback = SurfaceReadback(renderer)
    for when in (t, t + period, t + 7 * period):
        scene = flat(default_scene())
        scene.waves, scene.time = list(waves), when
        assert np.max(np.abs(readback.positions(scene, xz) - reference)) < POSITION_TOLERANCE
    assert np.max(np.abs(reference[:, 1])) > 0.05


# -- cameras ---------------------------------------------------------------------------------

CAMERAS = {
    "pitch -89": ["camera.pitch=-89"],
    "pitch 0": ["camera.pitch=0"],
    "pitch +1e-6": ["camera.pitch=1e-6"],
    "pitch -1e-6": ["camera.pitch=-1e-6"],
    "pitch +89 (misses the water)": ["camera.pitch=89"],
    "at y = 0": ["camera.position=0,0,70"],
    "at y = 0 looking down": ["camera.position=0,0,70", "camera.pitch=-30"],
    "under water": ["camera.position=0,-3,70", "camera.pitch=10"],
    "under water, level-ish": ["camera.position=0,-3,70", "camera.pitch=-20"],
    "inside the band": ["camera.position=0,0.12,70", "camera.pitch=-5"],
    "y = 1e4": ["camera.position=0,10000,70", "camera.pitch=-30"],
    "y = 1e4 level": ["camera.position=0,10000,70"],
    "y = 1e4 looking up (misses)": ["camera.position=0,10000,70", "camera.pitch=40"],
    "x = 1e6": ["camera.position=1000000,4,70", "camera.yaw=33"],
    "x = 1e6, z = -1e6, time 1e7": ["camera.position=1000000,4,-1000000", "time=1e7", "camera.pitch=-20"],
    "wide fov, rolled yaw": ["camera.fov=105", "camera.yaw=170", "camera.pitch=-60"],
    "narrow fov grazing": ["camera.fov=15", "camera.pitch=-0.5"],
}
MISSES = {"pitch +89 (misses the water)", "y = 1e4 looking up (misses)"}


@pytest.mark.parametrize("case", CAMERAS)
def test_camera(renderer, case):
    result = check_case(renderer, fast(default_scene(), *CAMERAS[case]))
    if case in MISSES:
        # The padded frustum may still reach the slab, but no pixel may show water.
        assert result["rays"] == 0 and not np.any(result["depth"] > 0.0) and not np.any(result["pixel_depth"] > 0.0)
    else:
        assert result["rays"] > 0
        assert np.any(result["depth"] > 0.0) and np.any(result["pixel_depth"] > 0.0)


def test_depth_coverage_is_checked_for_ordinary_views(renderer):
    """The GPU coverage check really ran for a camera above the band, over most of the water."""
    result = check_case(renderer, fast(default_scene(), "camera.pitch=-20"))
    assert result["pixels"] > SIZE * SIZE // 2 and result["pixel_pixels"] > SIZE * SIZE // 2


# -- degenerate parameters -------------------------------------------------------------------

STEEP = ["waves.{i}.steepness=1", "waves.{i}.amplitude=0.25", "waves.{i}.frequency=1", "waves.{i}.speed=1"]
DEGENERATE = {
    "steepness 1 on four aligned waves (cusps)": [s.format(i=i) for i in range(4) for s in STEEP],
    "steepness 1 on four crossing waves": [s.format(i=i) for i in range(4) for s in STEEP]
    + ["waves.1.direction=0,1", "waves.2.direction=-1,0.2", "waves.3.direction=0.5,-1"],
    "zero frequency": ["waves.0.frequency=0", "waves.1.frequency=0", "waves.0.steepness=1"],
    "zero amplitude, no bumps, no bounce": ["waves.0.amplitude=0", "waves.1.amplitude=0", "water.bump_height=0",
                                            "water.bounce_amplitude=0"],
    "zero amplitude, camera on the plane": ["waves.0.amplitude=0", "waves.1.amplitude=0", "water.bump_height=0",
                                      "water.bounce_amplitude=0", "camera.position=0,0,70"],
    "fog near == far == 0.5": ["fog.near=0.5", "fog.far=0.5"],
    "fog near == far == 0": ["fog.near=0", "fog.far=0", "fog.color=1,1,1,1"],
    "fog near == far == 1": ["fog.near=1", "fog.far=1"],
}


EDGE_ON = {"zero amplitude, camera on the plane"}  # the flat water is seen edge-on: a line, no area


@pytest.mark.parametrize("case", DEGENERATE)
def test_degenerate_parameters(renderer, case):
    result = check_case(renderer, fast(default_scene(), *DEGENERATE[case]))
    assert (result["rays"] == 0) if case in EDGE_ON else (result["rays"] > 0)


def range_ends():
    """Overrides putting each parameter at each end of its range (vectors: every component at once)."""
    base = default_scene()
    for spec in param_specs(base):
        # The renderer does not draw the spectrum sea yet: tests/test_spectrum.py puts its
        # parameters at their ends (spectrum_range_ends) and checks the fields it makes.
        if spec.key.startswith("spectrum."):
            continue
        if spec.type is bool:
            yield [f"{spec.key}={str(not spec.default).lower()}"]
            continue
        for end in (spec.lo, spec.hi):
            if end is None:
                continue
            value = str(spec.type(end)) if spec.length is None else ",".join([str(float(end))] * spec.length)
            # fog.near <= fog.far: move the other end along where needed.
            if spec.key == "fog.near":
                yield [f"fog.near={end}", f"fog.far={max(end, base.fog.far)}"]
            elif spec.key == "fog.far":
                yield [f"fog.far={end}", f"fog.near={min(end, base.fog.near)}"]
            else:
                yield [f"{spec.key}={value}"]


def test_every_parameter_at_both_ends_of_its_range(renderer):
    tried = 0
    for overrides in range_ends():
        try:
            check_case(renderer, fast(default_scene(), *overrides))
        except AssertionError as error:
            raise AssertionError(f"{overrides}: {error}") from None
        tried += 1
    assert tried > 60


# -- viewports -------------------------------------------------------------------------------


@pytest.mark.parametrize("width, height", [(1, 1), (4096, 256), (256, 4096)])
@pytest.mark.parametrize("pitch", [0.0, -25.0])
def test_viewport(renderer, width, height, pitch):
    result = check_case(renderer, fast(default_scene(), f"camera.pitch={pitch}"), width, height)
    if width > 1:
        assert result["rays"] > 0 and result["pixels"] > 0 and result["pixel_pixels"] > 0
    renderer.resize(SIZE, SIZE)


def test_viewports_on_the_default_srgb_target(gpu):
    """The shipped 8-bit target at the same shapes: renders, right shape, water below the horizon."""
    r = Renderer(1, 1, ctx=gpu)
    scene = fast(default_scene(), "camera.pitch=-25")
    for width, height in [(1, 1), (4096, 256), (256, 4096)]:
        r.resize(width, height)
        image = r.render(scene)
        assert image.shape == (height, width, 4)
        assert (r.read_depth() > 0).any()
