"""Gradient noise and its fractal sums, the raw material of the nebula, the bumps and the terrain.

Determinism: only +, -, *, /, floor, abs, sqrt, min/max, sorting, sequential sums and integer
table look-ups, all exact IEEE operations in a fixed order (no threads, no BLAS, no libm), so
every value is bit-identical on any machine.
"""

from __future__ import annotations

import numpy as np

class GradientNoise:
    """Perlin gradient noise in any dimension, from a seeded permutation and gradient table.

    Lattice corners are hashed through a 256-entry permutation (as in Perlin's "improved
    noise") to one of 256 random unit gradients; the corner contributions are blended with
    the quintic fade 6t^5 - 15t^4 + 10t^3. All of it is exact arithmetic and table look-ups,
    so it is bit-identical everywhere. Values lie roughly in [-1, 1] (mostly [-0.7, 0.7]).
    """

    def __init__(self, rng: np.random.Generator, dim: int):
        self.dim = dim
        perm = rng.permutation(256)
        self.perm = np.concatenate([perm, perm])  # doubled so perm[perm[a] + b] needs no wrap
        grads = random_unit_vectors(rng, 256, dim)
        self.grads = [np.ascontiguousarray(grads[:, a]) for a in range(dim)]  # per component

    def __call__(self, p: np.ndarray, period: int | None = None) -> np.ndarray:
        """Noise at points p (..., dim). With ``period`` (an integer <= 256) the lattice
        wraps every ``period`` cells on every axis, so the noise tiles with that period."""
        # Per axis: the two lattice indices (wrapped, then folded into the table), the
        # offsets from both corners, and the fade weight.
        idx, offs, fades = [], [], []
        for a in range(self.dim):
            cell = np.floor(p[..., a])
            frac = p[..., a] - cell
            i0 = cell.astype(np.int64)
            i1 = i0 + 1
            if period:
                i0, i1 = i0 % period, i1 % period
            idx.append((i0 & 255, i1 & 255))
            offs.append((frac, frac - 1.0))
            fades.append(frac * frac * frac * (frac * (frac * 6.0 - 15.0) + 10.0))

        # Hash every corner: h = perm[... perm[perm[i_0] + i_1] ... + i_last], built one axis
        # at a time; corners are listed with axis 0 most significant.
        hashes = [self.perm[idx[0][0]], self.perm[idx[0][1]]]
        for a in range(1, self.dim):
            hashes = [self.perm[h + idx[a][c]] for h in hashes for c in (0, 1)]

        # Corner contributions: gradient . (p - corner).
        values = []
        for k, h in enumerate(hashes):
            corner = [(k >> (self.dim - 1 - a)) & 1 for a in range(self.dim)]
            dot = self.grads[0][h] * offs[0][corner[0]]
            for a in range(1, self.dim):
                dot = dot + self.grads[a][h] * offs[a][corner[a]]
            values.append(dot)

        # Blend the corners with the fade weights, last axis first (adjacent pairs).
        for a in reversed(range(self.dim)):
            f = fades[a]
            values = [v0 + (v1 - v0) * f for v0, v1 in zip(values[0::2], values[1::2])]
        return values[0]


def random_unit_vectors(rng: np.random.Generator, n: int, dim: int) -> np.ndarray:
    """n uniformly distributed unit vectors in `dim` dimensions, by rejection sampling in
    the cube (only arithmetic and sqrt, so no libm/SIMD differences between machines)."""
    out = np.empty((0, dim))
    while len(out) < n:
        cand = rng.random((2 * n, dim)) * 2.0 - 1.0
        r2 = cand[:, 0] * cand[:, 0]
        for a in range(1, dim):
            r2 = r2 + cand[:, a] * cand[:, a]
        keep = (r2 <= 1.0) & (r2 > 1e-6)
        out = np.concatenate([out, cand[keep] / np.sqrt(r2[keep])[:, None]])
    return out[:n]


def fbm(noise: GradientNoise, p: np.ndarray, octaves: int, offsets: np.ndarray,
         period: int | None = None, ridged: bool = False, persistence: float = 0.5) -> np.ndarray:
    """Fractal sum: octave k has frequency 2^k and amplitude persistence^k.

    Each octave is shifted by its own offset so the octaves' lattices do not line up.
    ``period`` is the lattice period of octave 0 (doubled with the frequency, so the sum
    tiles with the base period). ``ridged`` sums (1 - |n|)^2 instead, weighting every octave
    by the previous one, which gives sharp, branching crests (rocky ridges).
    """
    total = np.zeros(p.shape[:-1])
    amplitude, frequency, weight = 1.0, 1.0, 1.0
    for k in range(octaves):
        n = noise(p * frequency + offsets[k], period * int(frequency) if period else None)
        if ridged:
            ridge = 1.0 - np.abs(n) * 1.6  # |n| rarely exceeds ~0.6, so this spans ~[0, 1]
            ridge = np.clip(ridge, 0.0, 1.0)
            ridge = ridge * ridge * weight
            weight = np.clip(ridge * 2.0, 0.0, 1.0)
            total = total + amplitude * ridge
        else:
            total = total + amplitude * n
        amplitude *= persistence
        frequency *= 2.0
    return total


def exact_mean(x: np.ndarray) -> float:
    """Mean by a sorted cumulative sum: a fixed summation order, so the same bits everywhere."""
    return float(np.cumsum(np.sort(x.ravel()))[-1] / x.size)


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)
