"""The spectrum sea's float64 twin: the fields the GPU makes, on its grid and at any point.

``SpectrumModel(params)`` builds the cascades (their seeded initial spectra) once; every query
takes a time and evaluates the sea from them in float64:
- ``grid_fields(t)``: per cascade the eight fields the GPU writes, by numpy's inverse FFT, in the
  textures' layout: (dx, h, dz, dDx/dz) and (dh/dx, dh/dz, dDx/dx, dDz/dz), choppiness included;
- ``displacement_at(xz, t)``: the displacement (dx, h, dz) of rest points, by the exact Fourier
  sum over every mode of every cascade (not an interpolation of the grid), so it is the sea itself
  between texels too; ``height_at`` and ``normal_at`` take world positions, whose rest points
  they find by fixed-point iteration (exact where the surface does not fold over);
- ``bounds()``: how far the surface reaches vertically and sideways.
The points' fields hold the second-order bound waves (bound.py) on the height and its slopes;
the grid's are the linear fields the FFT makes (the chunk adds the term where it samples them).
Displacement convention: D = sum i (k / |k|) h(k) e^{i k.x}, the surface point of rest position
x is x + lambda D(x); crests pull points in (dDx/dx < 0 there), as Gerstner waves do.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math

import numpy as np

from ..params import SpectrumParams
from .bound import BoundWaves
from .cascades import Cascade, make_cascades, mode_power, phase, tick
from .physics import SeaState

# Fields per texel, in texture order: displacement texture, then derivatives texture.
FIELDS = ("dx", "height", "dz", "dxdz", "slope_x", "slope_z", "dxdx", "dzdz")
# A Gaussian sea stays below this many standard deviations (6: 2e-9 per sample) in practice.
STATISTICAL_REACH = 6.0
# Fixed-point steps from a world position back to its rest position (see height_at).
REST_ITERATIONS = 8
# Points per block of the exact Fourier sum (bounds the (points x modes) matrix in memory).
POINT_BLOCK = 64
# Up to this many points a sum is numpy's own loop (einsum), not BLAS: the renderer asks for one
# point a frame (is the eye under water?) while lavapipe's threads draw, and OpenBLAS's threads
# spinning against them made the storm's 512^2 frame 2.4 times as long (353 against 148 ms).
FEW_POINTS = 4


def field_spectra(kx: np.ndarray, kz: np.ndarray, height: np.ndarray, choppiness: float) -> list[np.ndarray]:
    """The eight fields' spectra from h(k, t) at wavenumbers (kx, kz), in FIELDS order."""
    k = np.hypot(kx, kz)
    inv_k = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0.0)
    ih = 1j * height
    lam = choppiness * inv_k
    return [lam * kx * ih, height, lam * kz * ih, -lam * kx * kz * height,
            kx * ih, kz * ih, -lam * kx * kx * height, -lam * kz * kz * height]


@dataclasses.dataclass(frozen=True)
class LiveModes:
    """A cascade's modes in its band, as flat arrays (what the point sums loop over)."""

    kx: np.ndarray
    kz: np.ndarray
    h0: np.ndarray
    h0_mirror: np.ndarray
    frequency_index: np.ndarray
    axis: np.ndarray  # (N,) the patch's wavenumbers along either axis, in FFT order
    column: np.ndarray  # each mode's index into axis along x
    row: np.ndarray  # and along z

    @classmethod
    def of(cls, cascade: Cascade) -> "LiveModes":
        live = cascade.live
        row, column = np.nonzero(live)  # the order of cascade.kx[live]
        return cls(cascade.kx[live], cascade.kz[live], cascade.h0[live], cascade.h0_mirror[live],
                   cascade.frequency_index[live], cascade.kx[0].copy(), column, row)

    def waves(self, xz: np.ndarray) -> np.ndarray:
        """(P, modes) e^{i k . x} at points ``xz`` (P, 2): products of the per-axis exponentials, one
        complex exp per point and axis wavenumber rather than per point and mode (N, not N^2)."""
        along_x = np.exp(1j * np.outer(xz[:, 0], self.axis))
        along_z = np.exp(1j * np.outer(xz[:, 1], self.axis))
        return along_x[:, self.column] * along_z[:, self.row]

    def parts(self, ticks: int) -> tuple[np.ndarray, np.ndarray]:
        """The two travelling parts of h(k, t) = h0 e^{-i w t} + conj(h0(-k)) e^{i w t}."""
        rotation = np.exp(1j * phase(self.frequency_index, ticks))
        return self.h0 / rotation, self.h0_mirror * rotation


class SpectrumModel:
    """The sea of one SpectrumParams: cascades, time ticks and float64 queries."""

    def __init__(self, params):
        self.params = params
        self.sea = SeaState(params)
        self.cascades = make_cascades(params)
        self._per_cascade: dict = {}  # per_cascade's values, shared with views

    def per_cascade(self, name: str, compute) -> list:
        """``compute(cascade)`` of each cascade, made once per cascade (a cascade's initial spectrum
        does not change once the model is made; views share these)."""
        out = []
        for c in self.cascades:
            key = (name, id(c))
            if key not in self._per_cascade:
                self._per_cascade[key] = compute(c)
            out.append(self._per_cascade[key])
        return out

    def memo(self, key, compute):
        """``compute()``, made once per ``key`` for this sea (shared with its views: put what
        differs between views, cascades and choppiness, in the key)."""
        if key not in self._per_cascade:
            self._per_cascade[key] = compute()
        return self._per_cascade[key]

    def tick(self, t: float) -> int:
        return tick(t, self.params.loop_period)

    def view(self, cascades: int, choppiness: float, bound_waves: float | None = None) -> "SpectrumModel":
        """The same sea limited to its first ``cascades``, at ``choppiness`` (and ``bound_waves``,
        None: this sea's): the cascades (and their initial spectra) are shared, not copied."""
        view = copy.copy(self)
        bound = self.params.bound_waves if bound_waves is None else bound_waves
        view.params = dataclasses.replace(self.params, choppiness=choppiness, bound_waves=bound)
        view.cascades = self.cascades[:cascades]
        return view

    # -- totals -------------------------------------------------------------------------------

    def band_variance(self) -> float:
        """Variance of the spectrum over all cascades' annuli, by 1-D integration of S(omega)."""
        return sum(self.sea.band_variance(*c.band) for c in self.cascades)

    def significant_wave_height(self) -> float:
        """4 sqrt(m0) of the band-limited spectrum (what the cascades can show)."""
        return 4.0 * math.sqrt(self.band_variance())

    # -- the grid: what the GPU computes --------------------------------------------------------

    def grid_fields(self, t: float) -> np.ndarray:
        """(cascades, N, N, 8) float64 fields at time ``t``, indexed [cascade, z texel, x texel, field]."""
        ticks = self.tick(t)
        n = self.params.resolution
        out = np.empty((len(self.cascades), n, n, len(FIELDS)))
        for c in self.cascades:
            for j, spectrum in enumerate(field_spectra(c.kx, c.kz, c.height_spectrum(ticks), self.params.choppiness)):
                out[c.index, :, :, j] = np.fft.ifft2(spectrum).real * (n * n)
        return out

    # -- points: the exact Fourier sum -------------------------------------------------------------

    def fields_at(self, xz, t: float) -> np.ndarray:
        """(M, 8) float64 fields at rest positions ``xz`` (M, 2), summed over cascades, the bound
        waves on the height and slopes."""
        return self.bound_waves().add_to(self.linear_fields_at(xz, t))

    def linear_fields_at(self, xz, t: float) -> np.ndarray:
        """(M, 8) the linear sea's fields at rest positions ``xz`` (M, 2): the grid's between texels."""
        xz = np.atleast_2d(np.asarray(xz, dtype=np.float64))
        ticks = self.tick(t)
        out = np.zeros((len(xz), len(FIELDS)))
        for modes, spectra in zip(self.live_modes(), self._live_spectra(ticks)):
            for start in range(0, len(xz), POINT_BLOCK):
                waves = modes.waves(xz[start:start + POINT_BLOCK])
                sums = np.einsum("pm,mf->pf", waves, spectra) if len(waves) <= FEW_POINTS else waves @ spectra
                out[start:start + POINT_BLOCK] += sums.real
        return out

    def bound_waves(self) -> BoundWaves:
        return BoundWaves.of(self)

    def live_modes(self) -> list[LiveModes]:
        return self.per_cascade("live modes", LiveModes.of)

    def _live_spectra(self, ticks: int) -> list[np.ndarray]:
        """Each cascade's (live modes, 8) field spectra at ``ticks``; the last time's are kept, since
        finding rest positions sums the same spectra at one time again and again."""
        key = (ticks, self.params.choppiness, len(self.cascades))
        if self.__dict__.get("_spectra_key") != key:
            self._spectra = [np.stack(field_spectra(m.kx, m.kz, sum(m.parts(ticks)), self.params.choppiness), 1)
                             for m in self.live_modes()]
            self._spectra_key = key
        return self._spectra

    def displacement_at(self, xz_rest, t: float) -> np.ndarray:
        """(M, 3) displacement (dx, height, dz) of rest positions ``xz_rest`` (M, 2)."""
        return self.fields_at(xz_rest, t)[:, :3]

    def rest_position(self, xz_world, t: float) -> np.ndarray:
        """Rest positions whose displaced points lie over ``xz_world``: x0 = xz - D(x0), iterated."""
        xz_world = np.atleast_2d(np.asarray(xz_world, dtype=np.float64))
        rest = xz_world.copy()
        if self.params.choppiness == 0.0:
            return rest
        for _ in range(REST_ITERATIONS):
            d = self.displacement_at(rest, t)
            rest = xz_world - d[:, [0, 2]]
        return rest

    def height_at(self, xz_world, t: float) -> np.ndarray:
        """(M,) surface height over world positions ``xz_world`` (M, 2)."""
        return self.displacement_at(self.rest_position(xz_world, t), t)[:, 1]

    def normal_at(self, xz_world, t: float) -> np.ndarray:
        """(M, 3) upward unit normals of the surface over world positions ``xz_world``."""
        f = self.fields_at(self.rest_position(xz_world, t), t)
        return surface_normals(f)

    # -- reach --------------------------------------------------------------------------------

    def bounds(self) -> tuple[float, float]:
        """(vertical, horizontal) reach in m of |height| and |(dx, dz)|, for the projected grid's slab.

        Per field the lesser of the strict bound (the sum of every mode's |h0(k)| + |h0(-k)|, times
        lambda sideways, as |k / |k|| = 1) and STATISTICAL_REACH standard deviations of the realised
        amplitudes: the first holds always but is far too wide for a broad spectrum; the second is
        what a Gaussian sea does not exceed in practice (tests check the fields over a loop). The
        bound waves add to the height's (height_range: by how much on either side).
        """
        low, high = self.height_range()
        return max(-low, high), self.params.choppiness * self._linear_vertical()

    def height_range(self) -> tuple[float, float]:
        """(lowest, highest) height of the drawn surface: the linear sea's reach, the bound waves' on it."""
        vertical = self._linear_vertical()
        below, above, _ = self._bound_reach(vertical)
        return -vertical - below, vertical + above

    def _linear_vertical(self) -> float:
        strict = sum(self.per_cascade("amplitude", lambda c: float(np.sum(np.abs(c.h0) + np.abs(c.h0_mirror)))))
        return min(strict, STATISTICAL_REACH * math.sqrt(sum(self.cascade_variances())))

    def _bound_reach(self, vertical: float) -> tuple[float, float, float]:
        """BoundWaves.reach on the linear sea's ``vertical`` reach."""
        variance, slope_variance = sum(self.cascade_variances()), self._slope_variance()
        return self.bound_waves().reach(vertical, STATISTICAL_REACH * math.sqrt(slope_variance), math.sqrt(variance),
                                        math.sqrt(slope_variance))

    def cascade_variances(self) -> list[float]:
        """Each cascade's realised height variance (m^2): the sum of its modes' powers."""
        return self.per_cascade("power", lambda c: float(np.sum(mode_power(c))))

    def _slope_variance(self) -> float:
        return sum(self.per_cascade("gradient", lambda c: float(np.sum((c.kx ** 2 + c.kz ** 2) * mode_power(c)))))

    def gradient_reach(self) -> float:
        """STATISTICAL_REACH standard deviations of |grad h|: the bound of the linear height's slope
        along any direction; lambda times it bounds the sideways shift's gradient |dD/dx|."""
        return STATISTICAL_REACH * math.sqrt(self._slope_variance())

    def height_slope_reach(self) -> float:
        """The bound of the drawn height's slope: the linear sea's and the bound waves'."""
        return self.gradient_reach() + self._bound_reach(self._linear_vertical())[2]


def surface_normals(fields: np.ndarray) -> np.ndarray:
    """Unit normals from (M, 8) fields: the cross product of the displaced surface's two tangents."""
    dx = np.stack([1.0 + fields[:, 6], fields[:, 4], fields[:, 3]], 1)
    dz = np.stack([fields[:, 3], fields[:, 5], 1.0 + fields[:, 7]], 1)
    n = np.cross(dz, dx)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def jacobian(fields: np.ndarray) -> np.ndarray:
    """J = (1 + dDx/dx)(1 + dDz/dz) - (dDx/dz)^2 (choppiness included): below 0 the surface folds."""
    return (1.0 + fields[..., 6]) * (1.0 + fields[..., 7]) - fields[..., 3] ** 2


@functools.lru_cache(maxsize=4)
def _shared_model(h0_fields: tuple) -> SpectrumModel:
    return SpectrumModel(SpectrumParams(*h0_fields))


def model_for(params) -> SpectrumModel:
    """The sea of ``params`` for float64 queries without a GPU (wgpu_ocean.waves, surface.twin): the
    initial spectra made once per parameter set (the last few kept), viewed at its choppiness."""
    h0_fields = dataclasses.astuple(dataclasses.replace(params, choppiness=0.0, bound_waves=0.0))
    return _shared_model(h0_fields).view(params.cascades, params.choppiness, params.bound_waves)
