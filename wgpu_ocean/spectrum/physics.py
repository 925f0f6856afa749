"""Sea-state physics in float64: the JONSWAP wind sea, a swell, directional spreading, dispersion.

Everything here is a pure function of the parameters (units: metres, seconds, radians), so the
GPU side, the float64 twin and the tests all read one definition.

- Wind sea: the JONSWAP spectral form (Hasselmann et al. 1973, "Measurements of wind-wave growth
  and swell decay during the Joint North Sea Wave Project", Dtsch. Hydrogr. Z. A8(12)),
      S(w) = alpha g^2 w^-5 exp(-5/4 (w_p / w)^4) gamma^exp(-(w - w_p)^2 / (2 sigma^2 w_p^2)),
      sigma = 0.07 below the peak, 0.09 above,
  fixed by the sea's energy and peak, not by the Phillips constant: with x = g F / U10^2,
      energy   g^2 m0 / U10^4 = 1.6e-7 x               (Hasselmann et al. 1973, their fig. 2.4)
      peak     omega_p U10 / g = 22 x^-0.33            (f_p U10 / g = 3.5 x^-0.33, ibid.)
  each capped where it reaches the fully developed sea of Pierson & Moskowitz (1964, JGR 69(24)),
      Hs = 0.21 U19.5^2 / g,  omega_p = 0.877 g / U19.5,
  taken at the same U10 through U19.5 = 1.075 U10 (the neutral log profile over the sea); alpha is
  then whatever makes the spectrum hold m0. The Phillips constant of the fetch law, 0.076 x^-0.22,
  with gamma 3.3 holds 1.16-1.25 times the energy law's m0 and, fully developed, 1.6 times
  Pierson-Moskowitz's: the measured energy is the law kept. The peak enhancement relaxes as the
  sea develops: gamma = 1 + 6.0 log10(Omega / Omega_PM), Omega = U10 / c_p the inverse wave age,
  at most the young sea's gamma (3.3, the JONSWAP mean); the slope is Donelan, Hamilton & Hui's
  (1985, Phil. Trans. R. Soc. A 315, gamma = 1.7 + 6.0 log10(U10 / c_p)), pinned to
  Pierson-Moskowitz's gamma = 1 at their fully developed peak.
  In finite depth the spectrum is the TMA form (Bouws et al. 1985, JGR 90(C1)): the deep-water
  spectrum times Kitaigorodskii's depth factor Phi(w sqrt(d / g)), which takes energy out of
  waves that feel the bottom, so a shallow sea is not as high as the open ocean under the same wind.
- Spreading of the wind sea: Donelan, Hamilton & Hui (1985, Phil. Trans. R. Soc. A 315),
  D = sech^2(beta theta), beta from omega / omega_p, with Banner's (1990, JPO 20) form above
  1.6 omega_p. Chosen over Mitsuyasu's cos^2s because it was fitted to wind seas across the
  whole range of omega / omega_p (it widens above the peak, where cos^2s fits extrapolate), and
  because its normalisation on the circle is closed-form (beta / (2 tanh(beta pi))), so energy
  is conserved exactly for any width. ``spread`` scales its angular width.
- Swell: a narrow Gaussian peak in frequency at 2 pi / period, scaled to its own significant
  height, spread as cos^2s(theta / 2) (Longuet-Higgins et al. 1963) with a large s: long-crested
  waves from far away, with no wind-sea fetch law behind them.
- Dispersion: omega = sqrt(g k tanh(k d)); its derivative turns S(omega, theta) into the
  wavenumber spectrum, S(k) = S(omega, theta) (d omega / d k) / k, since d^2k = k dk dtheta.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..constants import GRAVITY

# JONSWAP growth laws (Hasselmann et al. 1973), in x = g F / U10^2.
ENERGY_COEFFICIENT = 1.6e-7  # g^2 m0 / U10^4 per unit x
PEAK_COEFFICIENT, PEAK_EXPONENT = 22.0, -0.33  # omega_p U10 / g = 22 x^-0.33
SIGMA_BELOW_PEAK, SIGMA_ABOVE_PEAK = 0.07, 0.09
# Pierson & Moskowitz (1964) at 19.5 m; U19.5 = 1.075 U10 converts their fully developed sea to U10.
U19_5_PER_U10 = 1.075
PM_HEIGHT = 0.21  # Hs g / U19.5^2
PM_PEAK = 0.877  # omega_p U19.5 / g
FULLY_DEVELOPED_ENERGY = (PM_HEIGHT * U19_5_PER_U10 ** 2 / 4.0) ** 2  # g^2 m0 / U10^4
FULLY_DEVELOPED_PEAK = PM_PEAK / U19_5_PER_U10  # omega_p U10 / g
# The fetch (in x) where the energy law reaches Pierson-Moskowitz: past it the sea is fully developed.
FULLY_DEVELOPED_FETCH = FULLY_DEVELOPED_ENERGY / ENERGY_COEFFICIENT
# Donelan et al. (1985): gamma grows by this much per decade of inverse wave age.
GAMMA_PER_DECADE = 6.0
# Below this wind there is no wind sea (the fetch laws diverge at U10 = 0).
CALM_WIND = 1e-3  # m/s
# Donelan et al. 1985 spreading: beta of the sech^2 law; below 0.56 omega_p (outside their
# fit) the value at 0.56 is kept.
DONELAN_LOW_RATIO, DONELAN_PEAK_RATIO, BANNER_RATIO = 0.56, 0.95, 1.6
# Swell: Gaussian peak whose standard deviation is this fraction of its peak frequency.
SWELL_RELATIVE_WIDTH = 0.07
# exp() arguments below this are zero in float64: skip the evaluation instead of underflowing.
_EXP_FLOOR = -700.0


def omega(k, depth: float):
    """Angular frequency (rad/s) of wavenumber ``k`` (rad/m) in water ``depth`` (m) deep."""
    k = np.asarray(k, dtype=np.float64)
    return np.sqrt(GRAVITY * k * np.tanh(k * depth))


def wavenumber(w: float, depth: float) -> float:
    """The wavenumber (rad/m) of angular frequency ``w`` in water ``depth`` deep: omega's inverse, by Newton."""
    k = w * w / GRAVITY  # deep water; finite depth only lengthens the waves, so k grows from here
    k = max(k, w / math.sqrt(GRAVITY * depth))
    for _ in range(50):
        step = (float(omega(k, depth)) - w) / float(omega_derivative(k, depth))
        k -= step
        if abs(step) < 1e-12 * k:
            break
    return k


def omega_derivative(k, depth: float):
    """d omega / d k (the group velocity), finite at k = 0 (where it is sqrt(g d))."""
    k = np.asarray(k, dtype=np.float64)
    kd = k * depth
    tanh = np.tanh(kd)
    w = omega(k, depth)
    # g (tanh + kd sech^2) / (2 w); as k -> 0 both sides tend to sqrt(g d), so use the limit there.
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = GRAVITY * (tanh + kd * (1.0 - tanh * tanh)) / (2.0 * w)
    return np.where(w > 0.0, slope, math.sqrt(GRAVITY * depth))


@dataclass(frozen=True)
class WindSea:
    """The wind sea's spectral parameters at one U10 and fetch (deep water)."""

    m0: float  # height variance (m^2): Hs = 4 sqrt(m0)
    omega_p: float  # peak angular frequency (rad/s)
    gamma: float  # peak enhancement
    alpha: float  # the level of the w^-5 tail that makes the spectrum hold m0
    inverse_wave_age: float  # U10 / c_p, c_p = g / omega_p (0.816 fully developed)


def wind_sea(wind_speed: float, fetch: float, young_gamma: float) -> WindSea:
    """The JONSWAP wind sea of ``wind_speed`` (U10, m/s) over ``fetch`` (m): the energy and peak of the
    growth laws, capped at Pierson-Moskowitz, with gamma relaxing from ``young_gamma`` towards 1."""
    x = GRAVITY * fetch / (wind_speed * wind_speed)
    scale = wind_speed * wind_speed / GRAVITY  # m per unit of g m0^0.5 / U10^2
    m0 = min(ENERGY_COEFFICIENT * x, FULLY_DEVELOPED_ENERGY) * scale * scale
    age = max(PEAK_COEFFICIENT * x ** PEAK_EXPONENT, FULLY_DEVELOPED_PEAK)  # U10 / c_p
    omega_p = age * GRAVITY / wind_speed
    gamma = min(max(1.0 + GAMMA_PER_DECADE * math.log10(age / FULLY_DEVELOPED_PEAK), 1.0), young_gamma)
    alpha = m0 * omega_p ** 4 / (GRAVITY * GRAVITY * _shape_integral(gamma))
    return WindSea(m0, omega_p, gamma, alpha, age)


@functools.lru_cache(maxsize=64)
def _shape_integral(gamma: float) -> float:
    """The integral over x = w / w_p of x^-5 exp(-5/4 x^-4) gamma^r(x): m0 = alpha g^2 w_p^-4 times it
    (0.2 exactly for gamma = 1, Pierson-Moskowitz's shape)."""
    x = np.geomspace(0.3, 60.0, 40001)
    sigma = np.where(x <= 1.0, SIGMA_BELOW_PEAK, SIGMA_ABOVE_PEAK)
    y = x ** -5.0 * np.exp(-1.25 * x ** -4.0) * gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma * sigma))
    tail = 0.25 * x[-1] ** -4.0  # beyond the last sample the shape is x^-5
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x))) + tail


def tma_depth_factor(w, depth: float):
    """Kitaigorodskii's depth factor Phi(omega_h), omega_h = omega sqrt(d / g), in Bouws' approximation."""
    wh = np.asarray(w, dtype=np.float64) * math.sqrt(depth / GRAVITY)
    return np.where(wh <= 1.0, 0.5 * wh * wh, np.where(wh < 2.0, 1.0 - 0.5 * (2.0 - wh) ** 2, 1.0))


def jonswap(w, wind_speed: float, fetch: float, gamma: float, depth: float):
    """The wind sea's frequency spectrum S(omega) in m^2 s / rad (TMA form; zero without wind);
    ``gamma`` is the young sea's peak enhancement (see wind_sea)."""
    w = np.asarray(w, dtype=np.float64)
    if wind_speed < CALM_WIND:
        return np.zeros_like(w)
    sea = wind_sea(wind_speed, fetch, gamma)
    omega_p = sea.omega_p
    out = np.zeros_like(w)
    positive = w > 0.0
    wp = w[positive]
    ratio = omega_p / wp
    shape = -1.25 * ratio ** 4
    live = shape > _EXP_FLOOR
    wl, rl = wp[live], ratio[live]
    sigma = np.where(wl <= omega_p, SIGMA_BELOW_PEAK, SIGMA_ABOVE_PEAK)
    peak = np.exp(-((wl - omega_p) ** 2) / (2.0 * sigma * sigma * omega_p * omega_p))
    values = np.zeros_like(wp)
    values[live] = sea.alpha * GRAVITY * GRAVITY * wl ** -5.0 * np.exp(-1.25 * rl ** 4) * sea.gamma ** peak
    out[positive] = values * tma_depth_factor(wp, depth)
    return out


def donelan_beta(w, omega_p: float):
    """Donelan-Banner sech^2 width parameter beta at frequency ``w`` for a peak at ``omega_p``."""
    r = np.maximum(np.asarray(w, dtype=np.float64) / omega_p, DONELAN_LOW_RATIO)
    banner = 10.0 ** (-0.4 + 0.8393 * np.exp(-0.567 * np.log(r * r)))
    return np.where(r < DONELAN_PEAK_RATIO, 2.61 * r ** 1.3, np.where(r < BANNER_RATIO, 2.28 * r ** -1.3, banner))


def sech2_spreading(theta, beta):
    """sech^2(beta theta) normalised on (-pi, pi]: integrates to exactly 1 over the circle."""
    theta = np.asarray(theta, dtype=np.float64)
    return beta / (2.0 * np.tanh(beta * math.pi)) / np.cosh(beta * theta) ** 2


def cos2s_spreading(theta, s: float):
    """cos^2s(theta / 2) normalised on (-pi, pi] (Longuet-Higgins et al. 1963), log-gamma for large s."""
    theta = np.asarray(theta, dtype=np.float64)
    log_norm = (2.0 * s - 1.0) * math.log(2.0) - math.log(math.pi) + 2.0 * math.lgamma(s + 1.0) - math.lgamma(2.0 * s + 1.0)
    c = np.abs(np.cos(0.5 * theta))
    with np.errstate(divide="ignore"):
        return np.exp(log_norm + 2.0 * s * np.log(c))


def swell(w, height: float, period: float):
    """The swell's frequency spectrum: a Gaussian peak at 2 pi / period holding (height / 4)^2 of variance."""
    w = np.asarray(w, dtype=np.float64)
    if height <= 0.0:
        return np.zeros_like(w)
    omega_s = 2.0 * math.pi / period
    sigma = SWELL_RELATIVE_WIDTH * omega_s
    m0 = (height / 4.0) ** 2
    return m0 / (sigma * math.sqrt(2.0 * math.pi)) * np.exp(-0.5 * ((w - omega_s) / sigma) ** 2)


def wrap_angle(theta):
    """Angles reduced to (-pi, pi]."""
    return math.pi - np.mod(math.pi - np.asarray(theta, dtype=np.float64), 2.0 * math.pi)


class SeaState:
    """The directional spectrum of one parameter set, S(omega, theta) and S(kx, kz)."""

    def __init__(self, params):
        self.params = params
        self.wind_angle = math.radians(params.wind_direction)
        self.swell_angle = math.radians(params.swell_direction)
        self.wind_sea = wind_sea(params.wind_speed, params.fetch, params.gamma) if params.wind_speed >= CALM_WIND else None
        self.omega_p = self.wind_sea.omega_p if self.wind_sea else math.inf

    def frequency_spectrum(self, w):
        """S(omega) = the directional spectrum integrated over all directions (m^2 s / rad)."""
        p = self.params
        return jonswap(w, p.wind_speed, p.fetch, p.gamma, p.depth) + swell(w, p.swell_height, p.swell_period)

    def directional_spectrum(self, w, theta):
        """S(omega, theta) in m^2 s / rad^2; theta is the direction of travel (0 = +X, pi/2 = +Z)."""
        p = self.params
        w = np.asarray(w, dtype=np.float64)
        theta = np.asarray(theta, dtype=np.float64)
        wind = jonswap(w, p.wind_speed, p.fetch, p.gamma, p.depth)
        out = np.zeros(np.broadcast(w, theta).shape)
        if np.any(wind > 0.0):
            beta = donelan_beta(w, self.omega_p) / p.spread
            out = out + wind * sech2_spreading(wrap_angle(theta - self.wind_angle), beta)
        if p.swell_height > 0.0:
            out = out + swell(w, p.swell_height, p.swell_period) * cos2s_spreading(theta - self.swell_angle, p.swell_spread)
        return out

    def wavenumber_spectrum(self, kx, kz):
        """S(kx, kz) in m^4: variance per unit area of wavenumber plane (zero at k = 0)."""
        kx, kz = np.broadcast_arrays(np.asarray(kx, dtype=np.float64), np.asarray(kz, dtype=np.float64))
        k = np.hypot(kx, kz)
        out = np.zeros(k.shape)
        live = k > 0.0
        kl = k[live]
        w = omega(kl, self.params.depth)
        theta = np.arctan2(kz[live], kx[live])
        out[live] = self.directional_spectrum(w, theta) * omega_derivative(kl, self.params.depth) / kl
        return out

    def band_variance(self, k_low: float, k_high: float, samples: int = 20001) -> float:
        """Variance (m^2) of the waves with k_low <= |k| < k_high: the 1-D integral of S(omega)."""
        if k_high <= k_low:
            return 0.0
        depth = self.params.depth
        w_low, w_high = float(omega(k_low, depth)), float(omega(k_high, depth))
        # Log-spaced: the spectrum spans decades in omega; the trapezoid rule is then ample.
        w = np.geomspace(max(w_low, 1e-9), w_high, samples)
        s = self.frequency_spectrum(w)
        return float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(w)))
