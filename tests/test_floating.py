"""Floating objects and the public float64 queries: the oscillator's response, an object that
stays on the water of either surface model, a pose that is a pure function of time (an
animation's frame equals a render of its time), and wgpu_ocean.waves' heights and normals."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from wgpu_ocean import surface, waves
from wgpu_ocean.floating import float_pose, natural_frequency, tilt, transfer
from wgpu_ocean.meshes import GeometryCache, scene_placements
from wgpu_ocean.params import ObjectParams, apply_overrides, default_scene
from wgpu_ocean.params.toml_io import load_scene
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.surface import WORLD_CAMERA

SCENES = Path(__file__).resolve().parent.parent / "scenes"
BUOY = str(SCENES / "buoy.obj")
BUOY_HALF = 0.55  # buoy.obj's half width in x and z
# A small spectrum sea: one cascade of 64^2 keeps the exact Fourier sums quick.
SMALL_SEA = ["water.surface=spectrum", "spectrum.cascades=2", "spectrum.resolution=64",
             "spectrum.patch_lengths=[80, 12, 2, 0.5]", "spectrum.wind_speed=9", "terrain.enabled=false"]
STEEP_GERSTNER = ["waves.0.amplitude=0.5", "waves.0.frequency=0.6", "waves.0.steepness=1", "waves.0.speed=1.2",
                  "waves.1.amplitude=0.3", "waves.1.frequency=0.9", "waves.1.steepness=1",
                  "waves.1.direction=-0.4,1", "terrain.enabled=false"]
MODELS = {"gerstner": STEEP_GERSTNER, "spectrum": SMALL_SEA}


def sea(model: str, extra=(), objects=()):
    scene = apply_overrides(default_scene(), [*MODELS[model], *extra])
    return dataclasses.replace(scene, objects=list(objects))


def buoy(mass: float, position=(3.0, 0.0, -2.0), scale=(1.0, 1.0, 1.0)) -> ObjectParams:
    return ObjectParams(path=BUOY, position=position, scale=scale, color=(0.8, 0.2, 0.1), float=True,
                        mass=mass, damping=0.4)


def placements_at(scene, t: float, cache=None):
    scene = dataclasses.replace(scene, time=t)
    return scene_placements(scene, cache or GeometryCache(), surface.twin(scene), WORLD_CAMERA.origin)


def test_transfer_is_the_damped_oscillators_steady_state():
    """m y'' + c y' + k y = c h' + k h driven by h = cos(nu t), integrated (RK4) until the start has
    died away, ends where Re(H(nu) e^{i nu t}) says, at periods shorter, near and longer than its own."""
    omega_n, damping = 2.0, 0.3
    for nu in (0.5, 2.0, 6.0):
        def rates(t, y):
            h, dh = math.cos(nu * t), -nu * math.sin(nu * t)
            return np.array([y[1], 2 * damping * omega_n * (dh - y[1]) + omega_n ** 2 * (h - y[0])])

        y, t, dt = np.zeros(2), 0.0, 2e-3
        while t < 40.0:
            k1 = rates(t, y)
            k2 = rates(t + dt / 2, y + dt / 2 * k1)
            k3 = rates(t + dt / 2, y + dt / 2 * k2)
            k4 = rates(t + dt, y + dt * k3)
            y, t = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
        expected = (transfer(np.array([nu]), omega_n, damping)[0] * np.exp(1j * nu * t)).real
        assert abs(y[0] - expected) < 1e-6
    assert transfer(np.array([0.0, 9.0]), math.inf, 0.5).tolist() == [1.0, 1.0]  # no mass: the surface itself
    assert natural_frequency(0.0, 1.0) == math.inf
    assert natural_frequency(1025.0 * 9.81, 1.0) == pytest.approx(1.0, rel=2e-3)


def test_tilt_turns_up_onto_the_normal():
    for normal in ([0.0, 1.0, 0.0], [0.3, 0.9, -0.2], [-0.5, 0.6, 0.4]):
        n = np.array(normal) / np.linalg.norm(normal)
        r = tilt(n)
        assert np.allclose(r @ [0.0, 1.0, 0.0], n, atol=1e-12)
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-12) and np.linalg.det(r) == pytest.approx(1.0)


@pytest.mark.parametrize("model", MODELS)
def test_a_massless_point_float_sits_on_the_surface_and_tilts_with_it(model):
    """Mass 0 and a tiny footprint: the object's anchor is a point of the water (height_at over it,
    within the rest-position inversion's precision) and its up the water's normal there."""
    obj = buoy(0.0, scale=(1e-4, 1.0, 1e-4))
    scene = sea(model, objects=[obj])
    for t in (0.0, 3.7, 11.2):
        p = placements_at(scene, t)[-1]
        anchor = np.array(p.anchor)
        assert abs(anchor[1] - waves.height_at(scene, [anchor[[0, 2]]], t)[0]) < 2e-4
        up = np.array(p.rotation) @ [0.0, 1.0, 0.0]
        assert np.allclose(up, waves.normal_at(scene, [anchor[[0, 2]]], t)[0], atol=2e-3)


@pytest.mark.parametrize("model", MODELS)
def test_a_floating_buoy_stays_on_the_surface_and_a_heavy_one_moves_less(model):
    """Over 40 times the buoy's waterline stays near the water under it, never drowned or flying;
    a heavier one (slower than the waves) heaves less than the water does."""
    scene = sea(model, objects=[buoy(300.0), buoy(3e6)])
    times = np.linspace(0.0, 40.0, 40)
    gaps, light, heavy, water = [], [], [], []
    for t in times:
        light_p, heavy_p = placements_at(scene, t)[-2:]
        anchor = np.array(light_p.anchor)
        gaps.append(anchor[1] - waves.height_at(scene, [anchor[[0, 2]]], t)[0])
        light.append(anchor[1])
        heavy.append(heavy_p.anchor[1])
        water.append(waves.height_at(scene, [[3.0, -2.0]], t)[0])
    swing = np.ptp(water)
    assert swing > 0.3
    assert np.max(np.abs(gaps)) < 0.2 * swing
    assert np.std(heavy) < 0.5 * np.std(light)


# A box 2 m long in x and 1 m wide in z, centred on its anchor: a water plane of 2 m^2.
BOX_HALF = (1.0, 0.5)
BOX_OBJ = ("v -1 -0.5 -0.5\nv 1 -0.5 -0.5\nv 1 0.5 -0.5\nv -1 0.5 -0.5\n"
           "v -1 -0.5 0.5\nv 1 -0.5 0.5\nv 1 0.5 0.5\nv -1 0.5 0.5\n"
           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\n"
           "f 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n")
# One sine wave (steepness 0: no sideways shift), nothing else moving the water.
ONE_SINE = ["waves.0.amplitude=0.4", "waves.0.frequency=1.0", "waves.0.speed=1.0", "waves.0.steepness=0",
            "waves.0.direction=1,0", "waves.1.amplitude=0", "water.bump_height=0", "water.bounce_amplitude=0",
            "terrain.enabled=false"]


@pytest.mark.parametrize("ratio", [0.5, 1.0, 2.0], ids=["light", "at resonance", "heavy"])
def test_heave_is_the_linear_response_to_the_mean_water_under_the_footprint(tmp_path, ratio):
    """A box of mass m on a sine wave y = A sin(k x + nu t) heaves as a base-excited linear
    oscillator: buoyancy stiffness K = rho g A_wp with A_wp its 2 m x 1 m water plane, damper
    c = 2 zeta sqrt(K m), driven by the wave's mean height over its footprint, A sin(k a) / (k a)
    (a = 1 m, its half length along the wave). The steady state of m y'' + c y' + K y = c h' + K h
    for h = Y sin(nu t) is y = X sin(nu t - phi) with (Rao, Mechanical Vibrations, 5th ed., 3.6.2)
        X / Y = sqrt((K^2 + (c nu)^2) / ((K - m nu^2)^2 + (c nu)^2)),
        tan phi = m c nu^3 / (K (K - m nu^2) + (c nu)^2).
    ``ratio`` is nu / omega_n: the mass follows from omega_n = sqrt(K / m). A quarter of the
    buoyancy (omega_n halved) leaves the resonant box about a third of its heave."""
    amplitude, k, nu, zeta = 0.4, 1.0, 1.0, 0.4
    stiffness = 1025.0 * 9.81 * (2 * BOX_HALF[0]) * (2 * BOX_HALF[1])
    mass = stiffness / (nu / ratio) ** 2
    damper = 2.0 * zeta * math.sqrt(stiffness * mass)
    drive = amplitude * math.sin(k * BOX_HALF[0]) / (k * BOX_HALF[0])
    gain = math.sqrt((stiffness ** 2 + (damper * nu) ** 2) / ((stiffness - mass * nu ** 2) ** 2 + (damper * nu) ** 2))
    lag = math.atan2(mass * damper * nu ** 3, stiffness * (stiffness - mass * nu ** 2) + (damper * nu) ** 2)

    path = tmp_path / "box.obj"
    path.write_text(BOX_OBJ)
    x0, y0, z0 = 3.0, 0.2, -2.0
    box = ObjectParams(path=str(path), position=(x0, y0, z0), color=(0.8, 0.2, 0.1), float=True, mass=mass,
                       damping=zeta)
    scene = sea("gerstner", ONE_SINE, objects=[box])
    times = np.linspace(0.0, 30.0, 23)
    heave = np.array([placements_at(scene, t)[-1].anchor[1] - y0 for t in times])
    expected = drive * gain * np.sin(k * x0 + nu * times - lag)
    assert np.max(np.abs(heave - expected)) < 1e-9 * amplitude, np.max(np.abs(heave - expected))


def test_a_fixed_object_stands_where_it_is_placed():
    obj = dataclasses.replace(buoy(300.0), float=False)
    p = placements_at(sea("spectrum", objects=[obj]), 5.0)[-1]
    assert p.anchor == (3.0, 0.0, -2.0) and np.array_equal(p.rotation, np.eye(3))


def test_the_pose_repeats_with_the_spectrum_loop_and_is_the_same_from_any_camera():
    scene = sea("spectrum", objects=[buoy(300.0)])
    state = surface.twin(dataclasses.replace(scene, time=7.25))
    later = surface.twin(dataclasses.replace(scene, time=7.25 + 1e7 - 1e7 % scene.spectrum.loop_period
                                             + scene.spectrum.loop_period))
    half = np.array([BUOY_HALF, BUOY_HALF])
    a = float_pose(state, np.array([3.0, -2.0]), half, 300.0, 0.4)
    b = float_pose(later, np.array([3.0, -2.0]), half, 300.0, 0.4)
    assert np.array_equal(a.offset, b.offset) and np.array_equal(a.rotation, b.rotation)
    moved = dataclasses.replace(WORLD_CAMERA, position=(40.0, 5.0, -30.0))
    shifted = surface.twin(dataclasses.replace(scene, time=7.25), moved)
    c = float_pose(shifted, np.array([3.0, -2.0]) - shifted.origin[[0, 2]], half, 300.0, 0.4)
    assert np.allclose(c.offset, a.offset, atol=1e-9) and np.allclose(c.rotation, a.rotation, atol=1e-9)


@pytest.mark.parametrize("model", MODELS)
def test_height_and_normal_at_are_the_twins_surface(model):
    """height_at over a displaced point is that point's height; normal_at is the unit normal of
    height_at's slope (central differences); both in world coordinates, at the time asked."""
    scene = sea(model)
    t = 6.5
    twin = surface.twin(dataclasses.replace(scene, time=t))
    rest = np.array([[0.0, 0.0], [4.3, -7.1], [-12.0, 3.3]])
    points = twin.positions(rest)
    assert np.allclose(waves.height_at(scene, points[:, [0, 2]], t), points[:, 1], atol=1e-6)
    assert not np.allclose(waves.height_at(scene, points[:, [0, 2]], t + 1.0), points[:, 1], atol=1e-3)
    h = 1e-4
    xz = points[:, [0, 2]]
    dx = (waves.height_at(scene, xz + [h, 0.0], t) - waves.height_at(scene, xz - [h, 0.0], t)) / (2 * h)
    dz = (waves.height_at(scene, xz + [0.0, h], t) - waves.height_at(scene, xz - [0.0, h], t)) / (2 * h)
    expected = np.stack([-dx, np.ones_like(dx), -dz], 1)
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    assert np.allclose(waves.normal_at(scene, xz, t), expected, atol=1e-4)


def test_an_animation_frame_equals_a_fresh_render_of_its_time(gpu):
    """Floating buoys and whitecap trails are functions of the scene's time, not of the frames
    before: frames rendered in order end with the same bytes as a new renderer's single frame."""
    scene = load_scene(SCENES / "breeze.toml")
    scene = apply_overrides(scene, ["spectrum.resolution=64", "sky.cubemap_size=128", "water.grid=129",
                                    "camera.position=[-12, 2, 74]", "camera.pitch=-8"])
    in_order = Renderer(96, 64, ctx=gpu)
    for t in (30.0, 30.4, 31.0):
        last = in_order.render(dataclasses.replace(scene, time=t))
    fresh = Renderer(96, 64, ctx=gpu).render(dataclasses.replace(scene, time=31.0))
    assert np.array_equal(last, fresh)
    assert not np.array_equal(fresh, in_order.render(dataclasses.replace(scene, time=31.5)))


def test_a_floating_object_is_drawn_tilted_with_the_water(gpu):
    """The drawn buoy takes its pose's rotation: the same buoy fixed upright at the floating one's
    anchor has another shape in the depth pre-pass."""
    scene = sea("gerstner", ["camera.position=[3, 0.8, 0.5]", "camera.pitch=-8", "sky.cubemap_size=128", "water.grid=129",
                             "time=2.0"], objects=[buoy(0.0)])
    renderer = Renderer(96, 64, ctx=gpu)
    renderer.view_mode = "depth"  # the objects' shape alone, not their shading
    floating = renderer.render(scene)
    pose = placements_at(scene, scene.time)[-1]
    assert np.degrees(np.arccos(np.array(pose.rotation)[1, 1])) > 5.0  # the water under it is tilted
    upright = dataclasses.replace(scene, objects=[dataclasses.replace(buoy(0.0), float=False, position=pose.anchor)])
    fixed = renderer.render(upright)
    assert np.mean(fixed[..., 0] > 0) > 0.05  # the buoy is in view
    assert np.mean(np.any(floating != fixed, axis=-1)) > 0.01
