"""The Gerstner shading normal for a pixel's footprint (gerstner_surface.wgsl's surface_normal):
each wave's slope and the bumps' faded by how well the pixel resolves them, and the work of a part
faded to nothing skipped. Against a float64 oracle of the same fades, at footprints from full
detail through the fades to where nothing is left but the level water."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wgpu_ocean import waves as wavemath
from wgpu_ocean.params import default_scene
from wgpu_ocean.readback import NormalReadback
from wgpu_ocean.renderer import Renderer

# GPU against the oracle, normal components: at most 4e-6 over these footprints (lavapipe).
TOLERANCE = 2e-5


def resolvable(wavelength: float, footprint: float) -> float:
    """The chunk's resolvable(): 1 under a quarter wavelength, 0 from a whole one, smoothstep between."""
    x = np.clip((footprint - 0.25 * wavelength) / (0.75 * wavelength), 0.0, 1.0)
    return float(1.0 - x * x * (3.0 - 2.0 * x))


def faded_normals(state, rest, footprint: float, texel: float) -> np.ndarray:
    """What surface_normal(rest, footprint) should be, in float64: the waves' exact tangents each
    scaled by its fade, plus the bumps' one-texel differences scaled by theirs."""
    waves = [dataclasses.replace(w, amplitude=w.amplitude * resolvable(2.0 * np.pi / w.frequency, footprint))
             if w.active else w for w in state.waves]
    jacobian = wavemath.gerstner(waves, state.phases, rest)[1]
    fade = resolvable(4.0 * texel, footprint)
    h0 = state.bump(rest)
    jacobian[:, 1, 0] += fade * (state.bump(rest + [texel, 0.0]) - h0) / texel
    jacobian[:, 1, 1] += fade * (state.bump(rest + [0.0, texel]) - h0) / texel
    n = np.cross(jacobian[:, :, 1], jacobian[:, :, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


@pytest.fixture(scope="module")
def setting(gpu):
    renderer = Renderer(64, 64, ctx=gpu)
    scene = default_scene()
    camera = renderer.camera(scene)
    state = renderer.surface_for(scene).prepare(scene, camera)
    texel = 1.0 / (state.heights.shape[1] * scene.water.bump_scale)
    return renderer, scene, camera.origin[[0, 2]], state, texel


# Footprints in m: full detail; the bumps (texel 0.098 m) half and nearly faded; gone, the waves
# (6.28 m) whole; the waves a third and nearly faded; everything gone.
@pytest.mark.parametrize("footprint", [0.0, 0.2, 0.34, 0.5, 4.0, 5.6, 8.0])
def test_the_shading_normal_fades_what_the_pixel_cannot_resolve(setting, footprint):
    renderer, scene, origin, state, texel = setting
    rest = np.random.default_rng(7).uniform(-40.0, 40.0, (512, 2))
    gpu = NormalReadback(renderer).normals(scene, rest + origin, footprint)
    expected = faded_normals(state, rest, footprint, texel)
    assert np.abs(gpu - expected).max() < TOLERANCE
    if footprint >= 6.28:
        assert np.abs(gpu - [0.0, 1.0, 0.0]).max() < TOLERANCE, "past every fade the water shades level"


def test_the_nearly_faded_parts_are_still_there(setting):
    """The oracle sees the small last part of each fade the test checks (else skipping it early
    would pass): the bumps at 0.34 m against 0.5 (gone), the waves at 5.6 m against 8 (gone), each
    well past the tolerance."""
    _, _, _, state, texel = setting
    rest = np.random.default_rng(7).uniform(-40.0, 40.0, (512, 2))
    for footprint, gone in ((0.34, 0.5), (5.6, 8.0)):
        last = faded_normals(state, rest, footprint, texel) - faded_normals(state, rest, gone, texel)
        assert np.abs(last).max() > 50.0 * TOLERANCE
