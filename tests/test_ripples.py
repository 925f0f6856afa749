"""The ripples, an added surface component: the GPU's surface against its float64 twin, the rings'
physics against an independent reference (group velocity, phase, viscous damping), its bounds, its
time contract (frames the same in any order, on any renderer), off costing nothing, bad values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from wgpu_ocean.camera import Camera
from wgpu_ocean.io import png_bytes
from wgpu_ocean.params import ObjectParams, ParamError, apply_overrides, default_scene, load_scene
from wgpu_ocean.readback import NormalReadback, RayReadback, SurfaceReadback
from wgpu_ocean.reference import first_crossing
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.surface import COMPONENTS, WORLD_CAMERA, twin
from wgpu_ocean.surface.ripples import History, RippleState
from wgpu_ocean.surface.sum import SummedState

SCENES = Path(__file__).resolve().parent.parent / "scenes"
SIZE = 96
BUOY = (4.0, 0.0, 60.0)
# The default Gerstner waves without bumps or bounce (their normals faded by nothing a near pixel
# resolves), a buoy heaving against them and the eye 3 m above the water beside it.
RIPPLED = ["water.bump_height=0", "water.bounce_amplitude=0", "ripples.strength=0.3", "ripples.wavelength=0.5",
           "camera.position=0,3,66", "camera.yaw=-60", "camera.pitch=-35", "time=9.3"]


def rippled(*overrides):
    scene = apply_overrides(default_scene(), RIPPLED + list(overrides))
    scene.objects = [ObjectParams(path=str(SCENES / "buoy.obj"), position=BUOY, float=True, mass=400.0, damping=0.35)]
    return scene


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def reference_dispersion(k, tension, density=1025.0, g=9.81):
    """omega(k) of capillary-gravity waves, and c_g by a central difference (not the package's formula)."""
    omega = lambda q: np.sqrt(g * q + tension / density * q ** 3)  # noqa: E731
    return omega(k), (omega(k * (1 + 1e-6)) - omega(k * (1 - 1e-6))) / (2e-6 * k)


def ring_state(t: float, *overrides) -> RippleState:
    """The rings of the rippled scene at time ``t``, the buoy's alone (the eye stands 3 m up)."""
    scene = rippled(f"time={t}", *overrides)
    return twin(scene, Camera.from_params(scene.camera, 1.0)).added["ripples"]


def envelope_radius(state: RippleState, index: int) -> float:
    """The radius where the ring ``index`` alone is highest (|h| over a wavelength)."""
    alone = RippleState.__new__(RippleState)
    alone.__dict__.update(state.__dict__)
    alone.amplitudes = np.where(np.arange(state.ring_count) == index, state.amplitudes, 0.0)
    r = np.linspace(0.0, 20.0, 20001)
    h = alone.height(state.centres[index] + np.column_stack([r, np.zeros_like(r)]))[0]
    half = int(round(math.pi / state.k / (r[1] - r[0])))
    smooth = np.array([np.abs(h[max(0, i - half):i + half + 1]).max() for i in range(len(h))])
    # Distances are taken as sqrt(d^2 + core^2), smooth inside the source (the model's r).
    return float(np.hypot(r[np.argmax(smooth)], state.cores[index]))


@pytest.mark.parametrize("wavelength, tension", [(0.5, 0.074), (0.012, 0.074), (1.5, 0.0)])
def test_a_ring_grows_at_the_group_velocity_and_its_crests_at_the_phase(wavelength, tension):
    k = 2.0 * math.pi / wavelength
    omega, c_g = reference_dispersion(k, tension)
    overrides = (f"ripples.wavelength={wavelength}", f"ripples.surface_tension={tension}", "ripples.lifetime=20")
    first = ring_state(9.3, *overrides)
    later = ring_state(9.3 + 3.0 * first.interval, *overrides)
    # The loudest of the middle-aged packets; three intervals later it is three places on.
    index = 2 + int(np.argmax(np.abs(first.amplitudes[2:first.ring_count // 2])))
    grown = envelope_radius(later, index + 3) - envelope_radius(first, index)
    assert grown == pytest.approx(c_g * 3.0 * first.interval, rel=0.03, abs=0.5 / k)
    assert first.phase == pytest.approx(math.fmod(omega * 9.3, 2.0 * math.pi), abs=1e-9)


def test_rings_die_away_at_twice_the_viscosity_times_k_squared():
    nu = 2e-3
    still, damped = ring_state(9.3, "ripples.viscosity=0"), ring_state(9.3, f"ripples.viscosity={nu}")
    k = 2.0 * math.pi / 0.5
    ages = (still.radii - still.cores) / reference_dispersion(k, 0.074)[1]
    heard = np.abs(still.amplitudes) > 1e-6
    assert ages[heard].max() > 5.0
    assert np.allclose(damped.amplitudes[heard] / still.amplitudes[heard], np.exp(-2.0 * nu * k * k * ages[heard]),
                       rtol=1e-9)


def test_the_bounds_hold_over_the_rings():
    state = ring_state(9.3)
    centre = state.centres[0]
    rng = np.random.default_rng(3)
    xz = centre + rng.uniform(-5.0, 5.0, size=(20000, 2))
    h, slope = state.height(xz)
    assert np.abs(h).max() <= state.reach and np.linalg.norm(slope, axis=1).max() <= state.slope
    assert np.abs(h).max() > 0.2 * state.reach  # the bound is not far above the rings


def test_the_twin_sums_the_rings_onto_the_sea_beneath():
    scene = rippled()
    summed, beneath = twin(scene), twin(apply_overrides(scene, ["ripples.strength=0"]))
    assert isinstance(summed, SummedState) and not isinstance(beneath, SummedState)
    rest = np.array(BUOY)[[0, 2]] + np.random.default_rng(4).uniform(-3.0, 3.0, size=(200, 2))
    lifted = summed.positions(rest) - beneath.positions(rest)
    assert np.allclose(lifted[:, [0, 2]], 0.0) and np.abs(lifted[:, 1]).max() > 1e-3
    # The normal is the one of the summed heights: finite differences of height_above.
    xz = summed.positions(rest)[:, [0, 2]]
    e = 1e-5
    dx = (summed.height_above(xz + [e, 0.0]) - summed.height_above(xz - [e, 0.0])) / (2 * e)
    dz = (summed.height_above(xz + [0.0, e]) - summed.height_above(xz - [0.0, e])) / (2 * e)
    n = np.column_stack([-dx, np.ones_like(dx), -dz])
    assert np.allclose(summed.normals(rest), n / np.linalg.norm(n, axis=1, keepdims=True), atol=1e-6)


def test_the_gpu_surface_matches_the_twin(renderer):
    scene = rippled()
    camera = renderer.camera(scene)
    origin = camera.origin[[0, 2]]
    xz = np.array(BUOY)[[0, 2]] + np.random.default_rng(5).uniform(-4.0, 4.0, size=(600, 2))
    gpu = SurfaceReadback(renderer).positions(scene, xz)
    state = renderer.surface_for(scene).prepare(scene, camera)
    reference = state.positions(xz - origin)
    reference[:, [0, 2]] += origin
    assert np.max(np.abs(gpu - reference)) < 5e-4
    rings = state.added["ripples"].height(reference[:, [0, 2]] - origin)[0]
    assert np.abs(rings).max() > 10 * 5e-4  # the rings moved the points, well beyond the tolerance


def test_the_gpu_normals_match_the_twin(renderer):
    scene = rippled()
    camera = renderer.camera(scene)
    origin = camera.origin[[0, 2]]
    xz = np.array(BUOY)[[0, 2]] + np.random.default_rng(6).uniform(-4.0, 4.0, size=(600, 2))
    xz = xz[np.linalg.norm(xz - np.array(BUOY)[[0, 2]], axis=1) > 1.0]  # outside the buoy's own footprint
    gpu = NormalReadback(renderer).normals(scene, xz)
    state = renderer.surface_for(scene).prepare(scene, camera)
    exact, beneath = state.normals(xz - origin), state.beneath.normals(xz - origin)
    angle = lambda a, b: np.degrees(np.arccos(np.clip(np.sum(a * b, axis=1), -1.0, 1.0)))  # noqa: E731
    assert angle(gpu, exact).max() < 0.05
    assert angle(beneath, exact).max() > 2.0  # the rings tilt the normals, far beyond the tolerance


def test_the_per_pixel_solve_meets_the_rings_where_the_twin_does(renderer):
    """View rays onto the rings round the buoy: the GPU's solve (its Newton steps use the summed
    probe's tangents) against the float64 first crossing of the summed twin."""
    scene = rippled()
    camera = renderer.camera(scene)
    eye = camera.local_position
    buoy = np.array(BUOY) - camera.origin
    rng = np.random.default_rng(7)
    targets = buoy + np.column_stack([rng.uniform(-3.0, 3.0, 300), np.zeros(300), rng.uniform(-3.0, 3.0, 300)])
    dirs = (targets - eye) / np.linalg.norm(targets - eye, axis=1, keepdims=True)
    state = renderer.surface_for(scene).prepare(scene, camera)
    exact, _ = first_crossing(state, eye, dirs, 0.1)
    hit, t, _, _ = RayReadback(renderer).hits(scene, eye, dirs, 0.1, height=2048)
    assert hit.all() and np.isfinite(exact).all()
    assert np.abs(t - exact).max() < 2e-3
    flat, _ = first_crossing(state.beneath, eye, dirs, 0.1)
    assert np.abs(flat - exact).max() > 10 * 2e-3  # the rings moved the crossings


def test_the_eye_at_the_surface_sends_out_rings_and_above_it_none():
    scene = apply_overrides(default_scene(), ["ripples.strength=0.3", "camera.position=0,0.05,70", "time=4.1"])
    near = twin(scene, Camera.from_params(scene.camera, 1.0)).added["ripples"]
    assert near.ring_count > 0 and np.abs(near.amplitudes).max() > 1e-3
    assert np.allclose(near.centres, 0.0)  # at the eye, camera-relative
    high = apply_overrides(scene, ["camera.position=0,5,70"])
    assert twin(high, Camera.from_params(high.camera, 1.0)).added["ripples"].ring_count == 0


def test_the_rings_are_the_same_whatever_frames_came_before():
    """The renderer's History keeps the last frame's emissions: forwards, backwards or from nothing,
    a frame's rings are the same bytes (the time contract, "pure")."""
    scenes = [rippled(f"time={9.3 + 0.07 * i}") for i in range(12)]
    history = History(keep=True)

    def rings(scene, history):
        beneath = COMPONENTS["gerstner"].twin(scene, WORLD_CAMERA)
        return RippleState(scene, WORLD_CAMERA, beneath, COMPONENTS["gerstner"], history).uniforms().tobytes()

    forwards = [rings(s, history) for s in scenes]
    backwards = [rings(s, history) for s in reversed(scenes)][::-1]
    alone = [rings(s, None) for s in scenes]
    assert forwards == backwards == alone
    assert len(set(forwards)) == len(forwards)  # and they move
    # Another sea beneath: what was kept of the old one is not used.
    rougher = apply_overrides(scenes[-1], ["waves.0.amplitude=0.2"])
    assert rings(rougher, history) == rings(rougher, None) != forwards[-1]


def test_frames_are_the_same_in_any_order_on_any_renderer(gpu):
    scenes = [rippled(f"time={9.3 + 0.2 * i}") for i in range(4)]
    serial = Renderer(48, 32, ctx=gpu)
    in_order = [png_bytes(serial.render(s)[..., :3]) for s in scenes]
    reversed_order = [png_bytes(serial.render(s)[..., :3]) for s in reversed(scenes)][::-1]
    fresh = png_bytes(Renderer(48, 32, ctx=gpu).render(scenes[-1])[..., :3])
    assert in_order == reversed_order and fresh == in_order[-1]
    assert len(set(in_order)) == len(in_order)


def test_off_it_costs_nothing(renderer):
    scene = apply_overrides(rippled(), ["ripples.strength=0"])
    frame = renderer.frame(scene)
    assert frame.surface_model is renderer.shared.surfaces["gerstner"] and not isinstance(frame.surface, SummedState)
    assert not isinstance(twin(load_scene("default")), SummedState)
    assert isinstance(renderer.frame(load_scene(SCENES / "breeze.toml")).surface, SummedState)  # the breeze turns it on


@pytest.mark.parametrize("key, value", [("ripples.wavelength", "0"), ("ripples.strength", "-1"),
                                        ("ripples.lifetime", "nan"), ("ripples.viscosity", "1"),
                                        ("ripples.camera_radius", "x")])
def test_bad_ripple_values_are_one_line_errors(key, value):
    with pytest.raises(ParamError) as error:
        apply_overrides(default_scene(), [f"{key}={value}"])
    message = str(error.value)
    assert "\n" not in message and key in message and "allowed" in message
