"""The spectrum sea's crest-trough asymmetry against second-order theory, with reference code of its own.

The relations, coded here from the papers (not from wgpu_ocean.spectrum.bound):
- skewness of a second-order sea (Fedele & Tayfun 2009, J. Fluid Mech. 620): lambda3 = 3 mu
  (1 - nu + nu^2), mu = k_m sigma the steepness, k_m = omega_m^2 / g, omega_m = m1 / m0, and
  nu = sqrt(m0 m2 / m1^2 - 1) the bandwidth, m_j the moments of the frequency spectrum over the
  band the cascades draw; narrow-band, 3 k_m sigma (Tayfun 1980, J. Geophys. Res. 85(C3));
- crest heights (Tayfun 1980): the crest over sigma exceeded with probability p is
  x0 + mu x0^2 / 2, x0 = sqrt(-2 ln p) (Rayleigh's).
What is measured is what is drawn: heights over fixed horizontal points (where a view ray meets
the choppy surface), from the float64 twin's grid sampled as the GPU samples it and from the
GPU's own sampling code.
"""

import dataclasses
import math

import numpy as np
import pytest

from fold_reference import GridSea
from test_spectrum import update
from wgpu_ocean.params import load_scene
from wgpu_ocean.spectrum import SpectrumModel, physics, surface_normals
from wgpu_ocean.surface.spectrum_fft import SpectrumFFT
from wgpu_ocean.surface.spectrum_readback import SpectrumReadback

G = 9.81
T = 40.0


def second_order_skewness(params, top_wavenumber: float) -> tuple[float, float]:
    """(lambda3, mu) of Fedele & Tayfun for the sea of ``params`` drawn up to ``top_wavenumber`` (deep water)."""
    w = np.linspace(1e-3, math.sqrt(G * top_wavenumber), 200001)
    s = physics.SeaState(params).frequency_spectrum(w)

    def moment(j):
        y = w ** j * s
        return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(w)))

    m0, m1, m2 = moment(0), moment(1), moment(2)
    nu = math.sqrt(m0 * m2 / m1 ** 2 - 1.0)
    mu = (m1 / m0) ** 2 / G * math.sqrt(m0)
    return 3.0 * mu * (1.0 - nu + nu * nu), mu


class _State:
    """What GridSea reads of a SpectrumState: the sea, its time and the render origin."""

    def __init__(self, model):
        self.model, self.t, self.origin = model, T, np.zeros(3)


def heights_over(sea: GridSea, xz: np.ndarray, iterations: int = 16) -> np.ndarray:
    """The surface's heights over horizontal points: the rest positions under them by fixed point."""
    rest = xz.copy()
    for _ in range(iterations):
        rest = xz - sea.fields(rest)[:, [0, 2]]
    return sea.fields(rest)[:, 1]


def skewness(x: np.ndarray, weights=None) -> float:
    mean = np.average(x, weights=weights)
    return float(np.average((x - mean) ** 3, weights=weights) / np.average((x - mean) ** 2, weights=weights) ** 1.5)


def scene_sea(name: str, **changes) -> SpectrumModel:
    return SpectrumModel(dataclasses.replace(load_scene(f"scenes/{name}.toml").spectrum, **changes))


@pytest.mark.parametrize("name", ["storm", "breeze"])
def test_the_drawn_sea_has_the_second_order_skewness(name):
    """Over the largest patch, the storm's heights skew by 0.175 and the breeze's by 0.138, where
    Fedele & Tayfun give 0.157 and 0.135 (a linear sea, choppy or not, 0.03 and 0.015); the mean
    water level stays the rest plane (the choppy surface alone sits 0.20 m low in the storm)."""
    model = scene_sea(name)
    expected, _ = second_order_skewness(model.params, model.cascades[-1].band[1])
    points = np.random.default_rng(1).uniform(0.0, model.cascades[0].length, (30000, 2))
    heights = heights_over(GridSea(_State(model)), points)
    assert skewness(heights) == pytest.approx(expected, rel=0.2)
    sigma = math.sqrt(sum(model.cascade_variances()))
    assert abs(float(np.mean(heights))) < 0.01 * sigma
    linear = heights_over(GridSea(_State(scene_sea(name, bound_waves=0.0))), points)
    assert skewness(linear) < 0.3 * expected, "the linear sea the test would catch"


def test_the_gpu_draws_the_skewness(gpu):
    """The chunk's own sampling (surface_position, read back at 40000 rest points of the storm),
    weighted by the Jacobian (the area each rest point's surface covers over the plane), skews as
    Fedele & Tayfun's sea does, within 20 %; its normals are the twin grid's, the bound waves'
    slopes included (without them 0.02 rad off at worst)."""
    params = dataclasses.replace(load_scene("scenes/storm.toml").spectrum, resolution=128)
    fft = SpectrumFFT(gpu.device)
    update(fft, params, T)
    points = np.random.default_rng(2).uniform(0.0, fft.model.cascades[0].length, (40000, 2))
    sampled = SpectrumReadback(fft).sample(points)
    expected, _ = second_order_skewness(fft.model.params, fft.model.cascades[-1].band[1])
    area = np.clip(sampled["jacobian"], 0.0, None)
    assert skewness(sampled["displacement"][:, 1], area) == pytest.approx(expected, rel=0.2)
    twin = surface_normals(GridSea(_State(fft.model)).fields(points))
    assert np.abs(sampled["normal"] - twin).max() < 2e-3


def test_the_bound_waves_slopes_are_their_heights_gradient():
    """The twin's normal (the chunk's formula: the term's gradient from the fields, no second
    derivative sampled) against central differences of the twin's own displaced points, on the
    storm's sea: the same to 1e-6 rad, where the bound waves tilt the normal by up to 0.02 rad."""
    model = scene_sea("storm", resolution=64)
    rest = np.random.default_rng(3).uniform(0.0, 300.0, (24, 2))
    step = 1e-3

    def points(xz):
        f = model.fields_at(xz, T)
        return np.stack([xz[:, 0] + f[:, 0], f[:, 1], xz[:, 1] + f[:, 2]], 1)

    along_x = (points(rest + [step, 0.0]) - points(rest - [step, 0.0])) / (2 * step)
    along_z = (points(rest + [0.0, step]) - points(rest - [0.0, step])) / (2 * step)
    numeric = np.cross(along_z, along_x)
    numeric /= np.linalg.norm(numeric, axis=1, keepdims=True)
    drawn = model.normal_at(rest + model.displacement_at(rest, T)[:, [0, 2]], T)
    assert np.abs(drawn - numeric).max() < 1e-6
    linear = scene_sea("storm", resolution=64, bound_waves=0.0).fields_at(rest, T)
    assert np.abs(surface_normals(linear) - drawn).max() > 2e-3, "the term tilts the normal"


def test_crests_stand_as_high_as_tayfuns():
    """Crest heights between zero up-crossings along lines downwind over the storm's largest
    patch (about 4800 waves): the crest exceeded by one wave in 10 and one in 50 within 8 % of
    Tayfun's (0.94 and 0.96 of it; the linear sea's 0.87 and 0.87: its largest crests 13 % low).
    A short-crested sea's crests along a line fall a little short of a narrow-band law."""
    model = scene_sea("storm")
    sea = GridSea(_State(model))
    # Tayfun's mu is the skewness over 3: Fedele & Tayfun's, with the band's width.
    mu = second_order_skewness(model.params, model.cascades[-1].band[1])[0] / 3.0
    sigma = math.sqrt(sum(model.cascade_variances()))
    length = model.cascades[0].length
    heading = math.radians(model.params.wind_direction)
    along = np.arange(0.0, length, 2.0)[:, None] * [math.cos(heading), math.sin(heading)]
    crests = []
    for start in np.random.default_rng(4).uniform(0.0, length, (300, 2)):
        h = heights_over(sea, start + along)
        up = np.flatnonzero((h[:-1] < 0.0) & (h[1:] >= 0.0))
        crests += [h[a:b].max() for a, b in zip(up[:-1], up[1:])]
    crests = np.sort(crests)[::-1] / sigma
    for p in (0.1, 0.02):
        x0 = math.sqrt(-2.0 * math.log(p))
        tayfun = x0 + mu * x0 * x0 / 2.0
        assert 0.92 * tayfun < crests[int(p * len(crests))] < 1.05 * tayfun, p
