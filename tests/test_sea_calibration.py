"""The spectrum sea against the published relations of wind-wave growth, with reference code of its own.

The relations, coded here from the papers (not from wgpu_ocean.spectrum.physics):
- fully developed (Pierson & Moskowitz 1964, JGR 69(24)): Hs = 0.21 U19.5^2 / g and
  omega_p = 0.877 g / U19.5, with U19.5 = 1.075 U10 (the wind the renderer takes is U10);
- fetch-limited (Hasselmann et al. 1973, JONSWAP): g^2 m0 / U10^4 = 1.6e-7 x and
  f_p U10 / g = 3.5 x^-0.33, x = g F / U10^2;
- the peak enhancement gamma, 3.3 in the young seas JONSWAP measured, 1 for Pierson-Moskowitz.
What is measured is what the renderer draws: the spectrum's integral and peak, the cascades' modes,
and the height of the generated sea.
"""

import dataclasses
import math

import numpy as np
import pytest

from wgpu_ocean.params import SpectrumParams, load_scene
from wgpu_ocean.spectrum import SpectrumModel, physics
from wgpu_ocean.spectrum.cascades import patch_lengths

G = 9.81
SCENES = ("storm", "breeze", "calm")


def pierson_moskowitz(u10: float) -> tuple[float, float]:
    """(Hs in m, omega_p in rad/s) of the fully developed sea at U10."""
    u195 = 1.075 * u10
    return 0.21 * u195 ** 2 / G, 0.877 * G / u195


def jonswap_growth(u10: float, fetch: float) -> tuple[float, float]:
    """(Hs in m, omega_p in rad/s) of the fetch-limited sea."""
    x = G * fetch / u10 ** 2
    m0 = 1.6e-7 * x * u10 ** 4 / G ** 2
    return 4.0 * math.sqrt(m0), 2.0 * math.pi * 3.5 * x ** -0.33 * G / u10


def measured(u10: float, fetch: float, gamma: float = 3.3) -> tuple[float, float, float]:
    """(Hs, omega_p, gamma) of the renderer's wind-sea spectrum, measured from S(omega) alone."""
    w = np.geomspace(0.05, 60.0, 400001) * G / u10
    s = physics.jonswap(w, u10, fetch, gamma, depth=1e5)
    m0 = float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(w)))
    peak = int(np.argmax(s))
    wp = float(w[peak])
    # The enhancement: the peak's value over the bare Pierson-Moskowitz shape at the level of the
    # tail, read at 4 omega_p where the peak factor is 1 to 1e-40.
    tail = int(np.searchsorted(w, 4.0 * wp))
    level = s[tail] * w[tail] ** 5 / (G ** 2 * math.exp(-1.25 * (wp / w[tail]) ** 4))
    bare = level * G ** 2 * wp ** -5 * math.exp(-1.25)
    return 4.0 * math.sqrt(m0), wp, float(s[peak] / bare)


@pytest.mark.parametrize("u10", [1.0, 5.0, 10.0, 20.0, 30.0])
def test_a_fully_developed_sea_is_pierson_moskowitz(u10):
    hs, wp, gamma = measured(u10, fetch=1e7 * (u10 / 10.0) ** 2)
    hs_pm, wp_pm = pierson_moskowitz(u10)
    assert hs == pytest.approx(hs_pm, rel=0.10) and wp == pytest.approx(wp_pm, rel=0.10)
    assert gamma == pytest.approx(1.0, abs=0.05), "fully developed: no peak enhancement"


@pytest.mark.parametrize("u10, fetch", [(10.0, 1e4), (10.0, 1e5), (15.0, 5e4), (20.0, 1e5), (20.0, 3e4)])
def test_a_fetch_limited_sea_follows_the_jonswap_laws(u10, fetch):
    hs, wp, _ = measured(u10, fetch)
    hs_law, wp_law = jonswap_growth(u10, fetch)
    assert hs == pytest.approx(hs_law, rel=0.10) and wp == pytest.approx(wp_law, rel=0.10)


def test_the_peak_enhancement_relaxes_as_the_sea_develops():
    fetches = [2e3, 2e4, 1e5, 4e5, 1e6, 1e8]
    gammas = [measured(15.0, f)[2] for f in fetches]
    assert gammas[0] == pytest.approx(3.3, rel=0.03), "a young sea has the JONSWAP mean"
    assert all(a >= b - 1e-6 for a, b in zip(gammas, gammas[1:])), gammas
    assert gammas[-1] == pytest.approx(1.0, abs=0.05)
    assert measured(15.0, 2e3, gamma=5.0)[2] == pytest.approx(5.0, rel=0.03), "gamma sets the young sea's"


@pytest.mark.parametrize("swell_height", [0.0, 0.5])
@pytest.mark.parametrize("u10", [1.0, 3.0, 10.0, 20.0, 30.0])
def test_the_patches_hold_the_sea_and_resolve_its_peak(u10, swell_height):
    """Patch sides from the spectrum: 97 % of the variance on live modes, the peak on many of them."""
    params = SpectrumParams(wind_speed=u10, fetch=1e7, swell_height=swell_height, resolution=128)
    model = SpectrumModel(params)
    total = model.sea.band_variance(0.0, 1e4)
    live = 0.0
    peak_modes = 0
    k_p = (physics.wind_sea(u10, 1e7, 3.3).omega_p) ** 2 / G
    for c in model.cascades:
        k = np.hypot(c.kx, c.kz)[c.live]
        live += model.sea.band_variance(*c.band)
        peak_modes += int(np.sum(np.abs(k / k_p - 1.0) < 0.2))
    assert live >= 0.97 * total
    assert peak_modes >= 20, f"the wind sea's peak band holds {peak_modes} modes"


def test_patch_lengths_set_by_hand_are_kept():
    params = SpectrumParams(cascades=3, patch_lengths=(300.0, 40.0, 6.0, 1.0))
    assert patch_lengths(params) == (300.0, 40.0, 6.0)
    assert [c.length for c in SpectrumModel(params).cascades] == [300.0, 40.0, 6.0]


@pytest.mark.parametrize("name", SCENES)
def test_the_sea_drawn_has_the_height_the_scene_states(name):
    """4 std of the generated heights, at three seeds, within 2 % of 4 sqrt(m0) of the whole
    spectrum (what the scene's wind, fetch, depth and swell state; 10 % is the aim, 0.4 % measured
    over 8 seeds: what is left is each mode's standing part, h0(k) h0(-k), beating in time). The
    cascades' bands are disjoint, so the sea's variance is the sum of theirs, each measured over
    its whole patch."""
    spectrum = load_scene(f"scenes/{name}.toml").spectrum
    stated = 4.0 * math.sqrt(physics.SeaState(spectrum).band_variance(0.0, 1e4))
    for seed in (1, 2, 3):
        model = SpectrumModel(dataclasses.replace(spectrum, seed=seed, resolution=128))
        fields = model.grid_fields(17.0 + 100.0 * seed)
        drawn = 4.0 * math.sqrt(sum(float(np.var(fields[c.index, :, :, 1])) for c in model.cascades))
        assert drawn == pytest.approx(stated, rel=0.02), f"seed {seed}"


def test_the_height_over_world_points_is_the_stated_height():
    """The same for the surface as drawn, height_at over world positions (the choppy sea's heights
    where a view ray meets it, not at rest positions), over a patch of the storm."""
    spectrum = dataclasses.replace(load_scene("scenes/storm.toml").spectrum, resolution=64)
    model = SpectrumModel(spectrum)
    stated = 4.0 * math.sqrt(model.sea.band_variance(0.0, 1e4))
    points = np.random.default_rng(5).uniform(0.0, model.cascades[0].length, (400, 2))
    assert 4.0 * float(np.std(model.height_at(points, 40.0))) == pytest.approx(stated, rel=0.10)
