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
Displacement convention: D = sum i (k / |k|) h(k) e^{i k.x}, the surface point of rest position
x is x + lambda D(x); crests pull points in (dDx/dx < 0 there), as Gerstner waves do.
"""

from __future__ import annotations

import math

import numpy as np

from .cascades import Cascade, make_cascades, tick
from .physics import SeaState

# Fields per texel, in texture order: displacement texture, then derivatives texture.
FIELDS = ("dx", "height", "dz", "dxdz", "slope_x", "slope_z", "dxdx", "dzdz")
# A Gaussian sea stays below this many standard deviations (6: 2e-9 per sample) in practice.
STATISTICAL_REACH = 6.0
# Fixed-point steps from a world position back to its rest position (see height_at).
REST_ITERATIONS = 8
# Points per block of the exact Fourier sum (bounds the (points x modes) matrix in memory).
POINT_BLOCK = 64


def field_spectra(cascade: Cascade, height: np.ndarray, choppiness: float) -> list[np.ndarray]:
    """The eight fields' spectra from h(k, t), in FIELDS order."""
    kx, kz = cascade.kx, cascade.kz
    k = np.hypot(kx, kz)
    inv_k = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0.0)
    ih = 1j * height
    lam = choppiness * inv_k
    return [lam * kx * ih, height, lam * kz * ih, -lam * kx * kz * height,
            kx * ih, kz * ih, -lam * kx * kx * height, -lam * kz * kz * height]


class SpectrumModel:
    """The sea of one SpectrumParams: cascades, time ticks and float64 queries."""

    def __init__(self, params):
        self.params = params
        self.sea = SeaState(params)
        self.cascades = make_cascades(params)

    def tick(self, t: float) -> int:
        return tick(t, self.params.loop_period)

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
            for j, spectrum in enumerate(field_spectra(c, c.height_spectrum(ticks), self.params.choppiness)):
                out[c.index, :, :, j] = np.fft.ifft2(spectrum).real * (n * n)
        return out

    # -- points: the exact Fourier sum -------------------------------------------------------------

    def fields_at(self, xz, t: float) -> np.ndarray:
        """(M, 8) float64 fields at rest positions ``xz`` (M, 2), summed over cascades."""
        xz = np.atleast_2d(np.asarray(xz, dtype=np.float64))
        ticks = self.tick(t)
        out = np.zeros((len(xz), len(FIELDS)))
        for c in self.cascades:
            live = c.live
            spectra = np.stack([s[live] for s in field_spectra(c, c.height_spectrum(ticks), self.params.choppiness)], 1)
            kx, kz = c.kx[live], c.kz[live]
            for start in range(0, len(xz), POINT_BLOCK):
                block = xz[start:start + POINT_BLOCK]
                waves = np.exp(1j * (np.outer(block[:, 0], kx) + np.outer(block[:, 1], kz)))
                out[start:start + POINT_BLOCK] += (waves @ spectra).real
        return out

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
        what a Gaussian sea does not exceed in practice (tests check the fields over a loop).
        """
        strict = variance = 0.0
        for c in self.cascades:
            strict += float(np.sum(np.abs(c.h0) + np.abs(c.h0_mirror)))
            variance += float(np.sum(np.abs(c.h0) ** 2 + np.abs(c.h0_mirror) ** 2))
        vertical = min(strict, STATISTICAL_REACH * math.sqrt(variance))
        return vertical, self.params.choppiness * vertical


def surface_normals(fields: np.ndarray) -> np.ndarray:
    """Unit normals from (M, 8) fields: the cross product of the displaced surface's two tangents."""
    dx = np.stack([1.0 + fields[:, 6], fields[:, 4], fields[:, 3]], 1)
    dz = np.stack([fields[:, 3], fields[:, 5], 1.0 + fields[:, 7]], 1)
    n = np.cross(dz, dx)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def jacobian(fields: np.ndarray) -> np.ndarray:
    """J = (1 + dDx/dx)(1 + dDz/dz) - (dDx/dz)^2 (choppiness included): below 0 the surface folds."""
    return (1.0 + fields[..., 6]) * (1.0 + fields[..., 7]) - fields[..., 3] ** 2
