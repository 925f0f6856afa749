"""Sea-state physics in float64: the JONSWAP wind sea, a swell, directional spreading, dispersion.

Everything here is a pure function of the parameters (units: metres, seconds, radians), so the
GPU side, the float64 twin and the tests all read one definition.

- Wind sea: the JONSWAP spectrum (Hasselmann et al. 1973, "Measurements of wind-wave growth and
  swell decay during the Joint North Sea Wave Project", Dtsch. Hydrogr. Z. A8(12)), with their
  fetch laws for the Phillips constant and the peak frequency from U10 and the fetch F:
      x = g F / U10^2,  alpha = 0.076 x^-0.22,  omega_p = 22 (g / U10) x^-0.33,
      S(w) = alpha g^2 w^-5 exp(-5/4 (w_p / w)^4) gamma^exp(-(w - w_p)^2 / (2 sigma^2 w_p^2)),
      sigma = 0.07 below the peak, 0.09 above.
  Past the fetch where alpha falls to Phillips' 0.0081 (Pierson & Moskowitz 1964, x ~ 2.6e4)
  the sea is fully developed and the fetch no longer grows it, so x is capped there.
  In finite depth the spectrum is the TMA form (Bouws et al. 1985, JGR 90(C1)): JONSWAP times
  Kitaigorodskii's depth factor Phi(w sqrt(d / g)), which takes energy out of waves that feel
  the bottom, so a shallow sea is not as high as the open ocean under the same wind.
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

import math

import numpy as np

GRAVITY = 9.81  # m/s^2
# JONSWAP fetch laws (Hasselmann et al. 1973).
ALPHA_COEFFICIENT, ALPHA_EXPONENT = 0.076, -0.22
PEAK_COEFFICIENT, PEAK_EXPONENT = 22.0, -0.33
SIGMA_BELOW_PEAK, SIGMA_ABOVE_PEAK = 0.07, 0.09
# Phillips' constant of the fully developed sea (Pierson & Moskowitz 1964): caps the fetch law.
FULLY_DEVELOPED_ALPHA = 0.0081
FULLY_DEVELOPED_FETCH = (FULLY_DEVELOPED_ALPHA / ALPHA_COEFFICIENT) ** (1.0 / ALPHA_EXPONENT)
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


def jonswap_parameters(wind_speed: float, fetch: float) -> tuple[float, float]:
    """(alpha, omega_p) of the fetch-limited wind sea, fully developed past the cap."""
    x = min(GRAVITY * fetch / (wind_speed * wind_speed), FULLY_DEVELOPED_FETCH)
    alpha = ALPHA_COEFFICIENT * x ** ALPHA_EXPONENT
    omega_p = PEAK_COEFFICIENT * (GRAVITY / wind_speed) * x ** PEAK_EXPONENT
    return alpha, omega_p


def tma_depth_factor(w, depth: float):
    """Kitaigorodskii's depth factor Phi(omega_h), omega_h = omega sqrt(d / g), in Bouws' approximation."""
    wh = np.asarray(w, dtype=np.float64) * math.sqrt(depth / GRAVITY)
    return np.where(wh <= 1.0, 0.5 * wh * wh, np.where(wh < 2.0, 1.0 - 0.5 * (2.0 - wh) ** 2, 1.0))


def jonswap(w, wind_speed: float, fetch: float, gamma: float, depth: float):
    """The wind sea's frequency spectrum S(omega) in m^2 s / rad (TMA form; zero without wind)."""
    w = np.asarray(w, dtype=np.float64)
    if wind_speed < CALM_WIND:
        return np.zeros_like(w)
    alpha, omega_p = jonswap_parameters(wind_speed, fetch)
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
    values[live] = alpha * GRAVITY * GRAVITY * wl ** -5.0 * np.exp(-1.25 * rl ** 4) * gamma ** peak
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
        self.omega_p = jonswap_parameters(params.wind_speed, params.fetch)[1] if params.wind_speed >= CALM_WIND else math.inf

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
