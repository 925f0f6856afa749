"""Cascades: square patches that sample the directional spectrum, and time as an exact tick count.

Cascade i is an N x N periodic patch of side L_i, holding the wavenumbers k = 2 pi n / L_i
(n in [-N/2, N/2)^2) that fall in its annulus k_low <= |k| < k_high. The annuli partition
(0, k_top): each wavenumber of the sea belongs to exactly one cascade. The boundary between a
coarser patch (L_a) and the next finer one (L_b) is the lower of
- BOUNDARY_FUNDAMENTALS fundamentals of the finer patch: below that its modes are too sparse
  to sample the spectrum's directions (a ring of radius n holds about 2 pi n modes), and
- the wavenumber whose waves are COARSE_TEXELS_PER_WAVE texels long on the coarser patch:
  shorter waves would lose contrast to bilinear filtering there.
The finest patch stops at its Nyquist circle |k| < pi N / L (a circle, not the square, so no
direction is favoured). If the patches are more than about N / (4 BOUNDARY_FUNDAMENTALS) times
apart in size, the finer one has no modes just above the boundary and that band is missing.

Patch sides follow from the spectrum unless given (``patch_lengths`` all 0, the default): the
largest holds PEAK_FUNDAMENTALS wavelengths of the longest peak (the wind sea's or the swell's), so
the peak lies on a ring of about 2 pi PEAK_FUNDAMENTALS modes and nothing of the sea is longer than
the patch; each next one is the widest step that keeps BOUNDARY_FUNDAMENTALS of the finer patch
below the boundary and AUTO_TEXELS_PER_WAVE texels a wave of the coarser one above it (a ratio of
N / (AUTO_TEXELS_PER_WAVE BOUNDARY_FUNDAMENTALS), 7.1 at N = 256), so the cascades reach as short a
wave as they can without bilinear filtering blunting the coarser patch's shortest waves, but stop at
FINEST_PATCH. From above, the largest patch is what repeats: at 8 peak wavelengths it spans
as much sea as a view 1.5 km up takes in of the storm.

Each cascade's modes are scaled so that their variance is the spectrum's integral over its band:
a seed's Gaussian amplitudes (and a lattice of modes on a peaked spectrum) give the sea a height
that scatters by 10 % and more about the one the spectrum states; this way the sea drawn has the
stated height at any seed, and the seed only chooses which waves are where.

Time: frequencies are quantised to the loop period T, omega_q = n 2 pi / T with an integer n
per mode (at least 1, so no wave stands still), and time is a tick count m within the loop
(TICKS_PER_LOOP ticks per period, reduced from t in float64). The phase of a mode is then the
exact integer (n m) mod TICKS_PER_LOOP over TICKS_PER_LOOP cycles: the GPU forms it in u32
(whose wrap-around modulo 2^32 keeps the residue, 2^24 dividing 2^32), so t and t + T give the
same bits at any t.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..params import SpectrumParams
from .physics import SeaState, omega, wavenumber

TICK_BITS = 24
TICKS_PER_LOOP = 1 << TICK_BITS
BOUNDARY_FUNDAMENTALS = 6
COARSE_TEXELS_PER_WAVE = 4
PEAK_FUNDAMENTALS = 8  # wavelengths of the longest peak in the largest patch
FINEST_PATCH = 0.5  # m: no patch is made smaller than this (its shortest wave is 2 FINEST_PATCH / N)
AUTO_TEXELS_PER_WAVE = 6  # the coarser patch's shortest wave, in its texels, when the sides are from the spectrum
# The Gaussian numbers of h0 are drawn for the largest N and looked up by wavenumber index, so a
# wavenumber keeps its amplitude and phase whatever N is: a finer N only adds shorter waves.
NOISE_SIZE = next(f for f in dataclasses.fields(SpectrumParams) if f.name == "resolution").metadata["range"][1]


def band_edges(lengths, n: int) -> list[float]:
    """The annulus edges k_0 = 0 < k_1 < ... < k_C (rad/m) of cascades with patch sides ``lengths``."""
    edges = [0.0]
    for coarse, fine in zip(lengths, lengths[1:]):
        edges.append(min(BOUNDARY_FUNDAMENTALS * 2.0 * math.pi / fine,
                         (n / COARSE_TEXELS_PER_WAVE) * 2.0 * math.pi / coarse))
    edges.append(math.pi * n / lengths[-1])
    return edges


def tick(t: float, loop_period: float) -> int:
    """The tick count of time ``t`` (s) within its loop: t mod T, reduced exactly in float64, in 1 / 2^24 of T."""
    fraction = math.fmod(t, loop_period) / loop_period
    return int(round(fraction * TICKS_PER_LOOP)) % TICKS_PER_LOOP


def absolute_tick(t: float, loop_period: float) -> int:
    """Ticks from t = 0 to ``t``, counting whole loops: ``tick(t)`` is this modulo TICKS_PER_LOOP
    (a time that rounds up to the end of its loop counts as the next loop's start)."""
    fraction = math.fmod(t, loop_period) / loop_period
    loops = round((t - math.fmod(t, loop_period)) / loop_period)
    return (loops + round(fraction * TICKS_PER_LOOP) // TICKS_PER_LOOP) * TICKS_PER_LOOP + tick(t, loop_period)


def phase(frequency_index: np.ndarray, ticks: int) -> np.ndarray:
    """Phase omega_q t in radians, reduced to [-pi, pi], exactly as the GPU forms it."""
    residue = (frequency_index.astype(np.int64) * ticks) & (TICKS_PER_LOOP - 1)
    cycles = residue / TICKS_PER_LOOP
    return 2.0 * math.pi * (cycles - np.round(cycles))


@dataclass
class Cascade:
    """One patch: its wavenumbers, its band and its seeded initial spectrum."""

    index: int
    length: float  # patch side L (m)
    n: int  # FFT size N
    band: tuple[float, float]  # k_low <= |k| < k_high (rad/m)
    kx: np.ndarray  # (N, N) rad/m, indexed [z index, x index] in FFT order
    kz: np.ndarray
    h0: np.ndarray  # (N, N) complex: h0(k) (m); zero outside the band
    h0_mirror: np.ndarray  # conj(h0(-k)) at the same index
    frequency_index: np.ndarray  # (N, N) int: omega_q = index 2 pi / T; 0 outside the band
    variance: float  # sum of S(k) dk^2 over the band's modes: the patch's expected height variance (m^2)

    @property
    def texel(self) -> float:
        return self.length / self.n

    @property
    def live(self) -> np.ndarray:
        """Mask of the modes in the band."""
        return self.frequency_index > 0

    def height_spectrum(self, ticks: int) -> np.ndarray:
        """h(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{i w t}: waves travel along +k."""
        rotation = np.exp(1j * phase(self.frequency_index, ticks))
        return self.h0 / rotation + self.h0_mirror * rotation


def mode_power(cascade: Cascade) -> np.ndarray:
    """|h0(k)|^2 + |h0(-k)|^2 per mode: each mode's share of the height variance (m^2)."""
    return np.abs(cascade.h0) ** 2 + np.abs(cascade.h0_mirror) ** 2


def make_cascade(sea: SeaState, index: int, length: float, n: int, band: tuple[float, float]) -> Cascade:
    params = sea.params
    dk = 2.0 * math.pi / length
    indices = np.round(np.fft.fftfreq(n, d=1.0 / n)).astype(np.int64)
    kx, kz = np.meshgrid(indices * dk, indices * dk)  # [z, x]
    k = np.hypot(kx, kz)
    live = (k > 0.0) & (k >= band[0]) & (k < band[1])
    density = np.where(live, sea.wavenumber_spectrum(kx, kz), 0.0)
    # E|h0|^2 = S dk^2 / 2, so that h(k) and its mirror add up to S dk^2 of variance per mode.
    rng = np.random.default_rng((params.seed, index))
    noise_rows = np.mod(indices, NOISE_SIZE)
    gauss = rng.standard_normal((2, NOISE_SIZE, NOISE_SIZE))[:, noise_rows[:, None], noise_rows[None, :]]
    h0 = (gauss[0] + 1j * gauss[1]) * np.sqrt(density) * dk / 2.0
    mirror = np.conj(np.roll(np.flip(h0, (0, 1)), 1, (0, 1)))  # h0 at index -i mod N
    realised = float(np.sum(np.abs(h0) ** 2 + np.abs(mirror) ** 2))
    if realised > 0.0:  # the band's variance, whatever the seed drew (see the module docstring)
        scale = math.sqrt(sea.band_variance(*band) / realised)
        h0, mirror = h0 * scale, mirror * scale
    w0 = 2.0 * math.pi / params.loop_period
    quantised = np.maximum(1, np.round(omega(k, params.depth) / w0)).astype(np.int64)
    frequency_index = np.where(live, quantised, 0)
    return Cascade(index, float(length), n, band, kx, kz, h0, mirror, frequency_index,
                   float(np.sum(density) * dk * dk))


def peak_wavelength(params) -> float:
    """The wavelength (m) of the longest of the wind sea's and the swell's peaks (0: neither)."""
    sea = SeaState(params)
    peaks = [sea.omega_p] if sea.wind_sea is not None else []
    if params.swell_height > 0.0:
        peaks.append(2.0 * math.pi / params.swell_period)
    return max((2.0 * math.pi / wavenumber(w, params.depth) for w in peaks), default=0.0)


def patch_lengths(params) -> tuple[float, ...]:
    """The sides (m) of the ``params.cascades`` patches: as given, or from the spectrum (all 0)."""
    given = tuple(params.patch_lengths[: params.cascades])
    if any(given):
        return given
    largest = max(PEAK_FUNDAMENTALS * peak_wavelength(params), FINEST_PATCH)
    steps = params.cascades - 1
    widest = params.resolution / (AUTO_TEXELS_PER_WAVE * BOUNDARY_FUNDAMENTALS)
    ratio = min(widest, (largest / FINEST_PATCH) ** (1.0 / steps)) if steps else 1.0
    ratio = max(ratio, 1.5)  # patches must decrease, however little there is to cover
    return tuple(largest / ratio ** i for i in range(params.cascades))


def make_cascades(params) -> list[Cascade]:
    """The cascades of ``params`` (a SpectrumParams), with their seeded initial spectra."""
    sea = SeaState(params)
    lengths = patch_lengths(params)
    edges = band_edges(lengths, params.resolution)
    return [make_cascade(sea, i, length, params.resolution, (edges[i], edges[i + 1])) for i, length in enumerate(lengths)]
