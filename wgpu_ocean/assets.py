"""Procedural, seeded, deterministic assets: the textures and the terrain the frame reads.

The original renderer loaded a star and a nebula cubemap made offline by a space-skybox
generator, a hand-painted 1-D sky gradient, a tiling noise texture for the water bumps and
a scanned mountain mesh. Here each of them is generated from a seed with numpy alone:

=================================  ==========================  ===============================
builder                            returns                      feeds
=================================  ==========================  ===============================
``star_cubemap(size, seed)``       (6, size, size, 4) uint8    sky pass, stars layer
``nebula_cubemap(size, seed)``     (6, size, size, 4) uint8    sky pass, cloud layer
``sky_gradient(width)``            (width, 4) uint8            sky pass, atmosphere/sun layer
``noise_heightmap(size, seed)``    (size, size) float32 0..1   water surface, bumps
``terrain_heightfield(res, seed)`` (res, res) float32 max 1    terrain mesh
=================================  ==========================  ===============================

Conventions
-----------
* Cubemaps are in the WebGPU/Vulkan cube-map convention, faces in the order
  +X, -X, +Y, -Y, +Z, -Z, row 0 = the top row of a face image (first in memory); see
  :func:`cube_face_directions`. The uint8 colour assets hold sRGB display values with
  alpha 255, which the renderer samples as they are (``rgba8unorm``) and blends as the
  original did.
* Determinism: everything is computed in float64 from ``np.random.default_rng(seed)``
  draws, with no threads and no BLAS. The noise and the two float32 height fields use only
  +, -, *, /, floor, abs, sqrt, min/max, sorting, sequential sums and integer table
  look-ups, which are exact IEEE operations in a fixed order, so they are bit-identical on
  any machine. The uint8 colour assets pass through ``np.power`` (the sRGB curve) and
  ``np.exp``, which numpy may evaluate on different SIMD paths (differing in the last ulp);
  that can flip a uint8 only when a value sits within an ulp of a rounding tie, which in
  practice does not happen.

Loading (the one way the rest of the project should use)
--------------------------------------------------------
``asset(name, **args)`` looks the builder up in :data:`BUILDERS` ("stars", "nebula",
"sky_gradient", "noise", "terrain"), fills in its defaults, and returns the array from the
``.npy`` cache (see :func:`cached`), building and storing it on a miss. The builders can
also be called directly; they never touch the cache.
"""

from __future__ import annotations

import contextlib
import hashlib
import inspect
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Callable

import numpy as np

from .colour import linear_to_srgb, srgb_to_linear

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from wgpu_ocean.resources import data_file

# Bump whenever a builder's output changes for the same arguments: it is part of every
# cache key, so stale files are simply never looked up again (and age out, see trim_cache).
ASSET_VERSION = 2
# The disk cache keeps its most recently used files up to this total: the default scene's
# assets take about 9 MB, each further sky.seed about 7.4 MB, each terrain seed 0.25 MB.
CACHE_LIMIT_BYTES = 256 * 2**20


# --------------------------------------------------------------------------------------
# Colour helpers
# --------------------------------------------------------------------------------------

# Rec.709 luma weights: of linear colour for light, of display values for the clouds' intensity.
_LUMA = np.array([0.2126, 0.7152, 0.0722])


def _luma(rgb: np.ndarray) -> np.ndarray:
    """Rec.709 luma of (..., 3) colour, written out (no BLAS matmul: fixed order)."""
    return _LUMA[0] * rgb[..., 0] + _LUMA[1] * rgb[..., 1] + _LUMA[2] * rgb[..., 2]


def _to_unorm8(display: np.ndarray) -> np.ndarray:
    """0..1 floats -> uint8, rounding half up (exact, unlike a float32 cast)."""
    return np.floor(np.clip(display, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def _rgba8(display_rgb: np.ndarray) -> np.ndarray:
    """(..., 3) sRGB display floats -> (..., 4) uint8 with alpha 255."""
    rgb = _to_unorm8(display_rgb)
    alpha = np.full(rgb.shape[:-1] + (1,), 255, dtype=np.uint8)
    return np.concatenate([rgb, alpha], axis=-1)


# --------------------------------------------------------------------------------------
# Cube-map geometry
# --------------------------------------------------------------------------------------

# Per face, in the order +X, -X, +Y, -Y, +Z, -Z: the major axis and its sign, then which
# axis (and sign) the face's u (columns, "sc") and v (rows, "tc") run along. This is the
# Vulkan spec's cube-map face selection table, e.g. +X: direction (1, -v, -u), so u runs
# along -z and v along -y. It is used both ways: texel -> direction and direction -> texel.
_FACES = (
    # (major axis, sign, (u axis, u sign), (v axis, v sign))
    (0, +1.0, (2, -1.0), (1, -1.0)),  # +X: ( 1, -v, -u)
    (0, -1.0, (2, +1.0), (1, -1.0)),  # -X: (-1, -v,  u)
    (1, +1.0, (0, +1.0), (2, +1.0)),  # +Y: ( u,  1,  v)
    (1, -1.0, (0, +1.0), (2, -1.0)),  # -Y: ( u, -1, -v)
    (2, +1.0, (0, +1.0), (1, -1.0)),  # +Z: ( u, -v,  1)
    (2, -1.0, (0, -1.0), (1, -1.0)),  # -Z: (-u, -v, -1)
)


def cube_face_directions(size: int) -> np.ndarray:
    """Unit direction of every texel centre: shape (6, size, size, 3) float64.

    Entry [f, j, i] is face f (+X, -X, +Y, -Y, +Z, -Z), row j (0 = top row of the face
    image), column i, with u = 2(i + 0.5)/size - 1 and v = 2(j + 0.5)/size - 1, mapped by
    the Vulkan/WebGPU table (+X: (1, -v, -u), -X: (-1, -v, u), +Y: (u, 1, v),
    -Y: (u, -1, -v), +Z: (u, -v, 1), -Z: (-u, -v, -1)) and normalised. The GPU sky pass
    renders each face with the same formula, so texel (f, j, i) here is texel (f, j, i) there.
    """
    c = (2.0 * (np.arange(size) + 0.5)) / size - 1.0
    v, u = np.meshgrid(c, c, indexing="ij")  # v varies along rows j, u along columns i
    dirs = np.zeros((6, size, size, 3))
    for f, (axis, sign, (ua, us), (va, vs)) in enumerate(_FACES):
        dirs[f, ..., axis] = sign
        dirs[f, ..., ua] = us * u
        dirs[f, ..., va] = vs * v
    x, y, z = dirs[..., 0], dirs[..., 1], dirs[..., 2]
    return dirs / np.sqrt(x * x + y * y + z * z)[..., None]


# --------------------------------------------------------------------------------------
# Noise
# --------------------------------------------------------------------------------------


class _GradientNoise:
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
        grads = _random_unit_vectors(rng, 256, dim)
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


def _random_unit_vectors(rng: np.random.Generator, n: int, dim: int) -> np.ndarray:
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


def _fbm(noise: _GradientNoise, p: np.ndarray, octaves: int, offsets: np.ndarray,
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


def _exact_mean(x: np.ndarray) -> float:
    """Mean by a sorted cumulative sum: a fixed summation order, so the same bits everywhere."""
    return float(np.cumsum(np.sort(x.ravel()))[-1] / x.size)


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


# --------------------------------------------------------------------------------------
# Intensity, as the sky pass sees it
# --------------------------------------------------------------------------------------


def sky_intensity(rgba: np.ndarray) -> np.ndarray:
    """Grey intensity C of uint8 display texels, as the original's cloud shader computed it:
    the Rec.709 luma of the display values, then the sRGB encode. The measured statistics of
    the original's star and nebula cubemaps are of this C."""
    return linear_to_srgb(_luma(rgba[..., :3] / 255.0))


# --------------------------------------------------------------------------------------
# Star cubemap
# --------------------------------------------------------------------------------------

# The original's stars were measured at 2048^2 a face (REFERENCE.md): about 22,000 local maxima of
# C above 0.3 a face, 3,900 above 0.7, and 2.5 % of the texels above 0.05 (nearly all of the face
# is black). The catalogue below is made for that resolution: STARS_PER_FACE stars a face's worth
# of sky, uniformly spread, their light (linear luma, in 2048 texels) following a power law
# N(> light) ~ light^-STAR_LIGHT_SLOPE from STAR_LIGHT_MIN, each a Gaussian of STAR_SIGMA texels at
# 2048. At any other size the same stars are drawn conserving each star's light (its flux per
# solid angle), as a downsampled 2048 cube would hold them. tests/test_assets.py renders the
# catalogue at 2048 and checks the three figures.
STAR_RESOLUTION = 2048
STARS_PER_FACE = 29500
STAR_LIGHT_MIN = 0.006
STAR_LIGHT_SLOPE = 0.53
STAR_SIGMA = 0.23
# Colour temperature range (linear, luma 1 after normalising), from hot bluish to cool orange-white.
_STAR_BLUE = np.array([0.62, 0.74, 1.00])
_STAR_ORANGE = np.array([1.00, 0.80, 0.58])


def star_catalogue(seed: int = 1) -> dict[str, np.ndarray]:
    """The stars of the whole sky: unit ``direction`` (n, 3) and ``colour`` (n, 3), the star's light
    as the linear colour it would give one texel of a 2048^2 face if all of it fell there."""
    rng = np.random.default_rng(seed)
    count = 6 * STARS_PER_FACE
    directions = _random_unit_vectors(rng, count, 3)
    # Inverse-CDF draw of the power law (1 - U lies in (0, 1]).
    light = STAR_LIGHT_MIN * (1.0 - rng.random(count)) ** (-1.0 / STAR_LIGHT_SLOPE)
    temperature = rng.random(count)[:, None]
    tint = _STAR_BLUE + (_STAR_ORANGE - _STAR_BLUE) * temperature
    colour = light[:, None] * tint / _luma(tint)[:, None]
    return {"direction": directions, "colour": colour}


def _erf(x: np.ndarray) -> np.ndarray:
    """The error function to within 1.5e-7 (Abramowitz and Stegun 7.1.26), vectorised."""
    t = 1.0 / (1.0 + 0.3275911 * np.abs(x))
    poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))))
    return np.sign(x) * (1.0 - poly * np.exp(-x * x))


def _texel_shares(position: np.ndarray, sigma: float, centre: np.ndarray, offsets: range) -> np.ndarray:
    """Share of a 1-D Gaussian at ``position`` (texel centres at integers) that falls in texel
    centre + k for each k of ``offsets``, normalised over those texels: (len(offsets), n)."""
    edges = np.stack([(centre + k - 0.5 - position) for k in (*offsets, offsets[-1] + 1)])
    cdf = 0.5 * (1.0 + _erf(edges / (sigma * math.sqrt(2.0))))
    shares = np.diff(cdf, axis=0)
    return shares / shares.sum(axis=0)


def _star_light(catalogue: dict, face: int, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The lit texels of one face of the star cube: flat indices (n,) and linear colours (n, 3).

    Each star is a Gaussian of STAR_SIGMA texels at 2048 (STAR_SIGMA * size / 2048 here),
    integrated over the texels around it, so the texels share the star's light; a texel of size S
    covers (2048 / S)^2 texels of 2048 and holds their mean, so the light per solid angle is the
    same at every size. A star is drawn onto every face whose (extended) plane it projects
    near, so a dot on an edge continues onto the neighbour.
    """
    axis, sign, (ua, us), (va, vs) = _FACES[face]
    directions, colour = catalogue["direction"], catalogue["colour"]
    major = sign * directions[:, axis]
    front = major > 0.05  # stars behind the plane (or nearly in it) cannot land here
    m, d, c = major[front], directions[front], colour[front]
    # Continuous texel coordinates: texel centres at integers, as cube_face_directions.
    x = (us * d[:, ua] / m + 1.0) * (size / 2.0) - 0.5
    y = (vs * d[:, va] / m + 1.0) * (size / 2.0) - 0.5
    near = (x > -3.0) & (x < size + 2.0) & (y > -3.0) & (y < size + 2.0)
    x, y, c = x[near], y[near], c[near]
    scale = size / STAR_RESOLUTION
    sigma = max(STAR_SIGMA * scale, 1e-3)
    flux = c * (scale * scale)  # the light of one 2048 texel, spread over a texel of this size
    cx, cy = np.floor(x + 0.5).astype(np.int64), np.floor(y + 0.5).astype(np.int64)
    reach = range(-2, 3)
    wx, wy = _texel_shares(x, sigma, cx, reach), _texel_shares(y, sigma, cy, reach)
    texels, shares, stars = [], [], []
    for j, oy in enumerate(reach):
        for i, ox in enumerate(reach):
            ix, iy = cx + ox, cy + oy
            ok = np.nonzero((ix >= 0) & (ix < size) & (iy >= 0) & (iy < size))[0]
            texels.append(iy[ok] * size + ix[ok])
            shares.append(wx[i, ok] * wy[j, ok])
            stars.append(ok)
    lit, where = np.unique(np.concatenate(texels), return_inverse=True)
    shares, stars = np.concatenate(shares), np.concatenate(stars)
    # bincount sums the overlapping stars in a fixed order: deterministic.
    channels = [np.bincount(where, shares * flux[stars, ch], minlength=len(lit)) for ch in range(3)]
    return lit, np.stack(channels, axis=-1)


def star_face(catalogue: dict, face: int, size: int) -> np.ndarray:
    """One face of the star cube: (size, size, 4) uint8, sRGB display values, black between the stars."""
    image = np.zeros((size * size, 4), dtype=np.uint8)
    image[:, 3] = 255
    lit, linear = _star_light(catalogue, face, size)
    image[lit] = _rgba8(linear_to_srgb(linear))
    return image.reshape(size, size, 4)


def star_cubemap(size: int = 256, seed: int = 1) -> np.ndarray:
    """The night sky: (6, size, size, 4) uint8 RGBA, sRGB display values, alpha 255.

    The stars of :func:`star_catalogue` on a black sky, drawn at ``size`` conserving their light
    (see :func:`_star_light`); at 2048 a face they have the original's statistics. Colours are a
    random mix of bluish and orange-white.
    """
    catalogue = star_catalogue(seed)
    return np.stack([star_face(catalogue, f, size) for f in range(6)])


# --------------------------------------------------------------------------------------
# Nebula cubemap
# --------------------------------------------------------------------------------------

# The original's clouds, measured at 2048^2 a face (REFERENCE.md), as the intensity C of
# sky_intensity: per face a mean of 0.43 to 0.73; with the default threshold 0.4 a cloud alpha
# (C - 0.4) / 0.6 of mean 0.07 to 0.54 per face (0.27 over the sky), p90 0.18 to 0.70, at most
# 0.82; correlation 0.90 at 1/32 of a face, 0.61 at 1/8, 0.34 at 1/4. The model: a broad
# brightening towards one random direction (the per-face spread) plus fBm of 3-D gradient noise
# (the within-face structure), rising to a soft ceiling. Its constants were fitted to those
# figures (least squares, by random search) over seeds 1-6 at 128^2 a face; the statistics hardly
# change with the size; tests/test_assets.py checks them.
NEBULA_FREQUENCY = 1.44  # lattice cells per unit of direction, octave 0
NEBULA_OCTAVES = 6
NEBULA_PERSISTENCE = 0.668
NEBULA_MEAN = 0.559  # C where both parts are 0
NEBULA_BROAD = 0.101  # standard deviation of the broad part, in C
NEBULA_DETAIL = 0.087  # standard deviation of the fBm part, in C
NEBULA_CEILING = 0.970  # C approaches this, never reaches it
# Tints (sRGB display values) the nebula drifts between: blue, violet, pink.
_NEBULA_TINTS = np.array([[0.55, 0.68, 1.00], [0.72, 0.60, 1.00], [1.00, 0.64, 0.88]])
_NEBULA_SATURATION = 0.6


def _standardised(x: np.ndarray) -> np.ndarray:
    return (x - x.mean()) / x.std()


def nebula_intensity(size: int = 256, seed: int = 1) -> np.ndarray:
    """The designed cloud intensity C of every texel of the nebula cube, (6, size, size) float64."""
    rng = np.random.default_rng(seed)
    noise = _GradientNoise(rng, 3)
    offsets = rng.random((NEBULA_OCTAVES, 3)) * 64.0
    towards = _random_unit_vectors(rng, 1, 3)[0]
    dirs = cube_face_directions(size)
    broad = _standardised(dirs[..., 0] * towards[0] + dirs[..., 1] * towards[1] + dirs[..., 2] * towards[2])
    detail = _standardised(_fbm(noise, dirs * NEBULA_FREQUENCY, NEBULA_OCTAVES, offsets,
                                persistence=NEBULA_PERSISTENCE))
    headroom = NEBULA_CEILING - NEBULA_MEAN
    return NEBULA_MEAN + headroom * np.tanh((NEBULA_BROAD * broad + NEBULA_DETAIL * detail) / headroom)


def nebula_cubemap(size: int = 256, seed: int = 1) -> np.ndarray:
    """Coloured nebula clouds: (6, size, size, 4) uint8 RGBA, sRGB display values, alpha 255.

    The renderer reads it as grey intensity C (:func:`sky_intensity`) and calls C > 1 -
    cloudProportion cloud, so C is what is designed (:func:`nebula_intensity`). The colour is
    then chosen so that its display luma is exactly srgb_to_linear(C): a slowly varying
    blue/violet/pink tint, desaturated towards white where full saturation would need a channel
    above 1.
    """
    intensity = nebula_intensity(size, seed)
    rng = np.random.default_rng([seed, 1])  # the tint's own draws: C does not depend on them
    noise = _GradientNoise(rng, 3)
    t = _fbm(noise, cube_face_directions(size) * 1.1, 3, rng.random((3, 3)) * 64.0)
    t = ((t - t.min()) / (t.max() - t.min()))[..., None]
    tints = _NEBULA_TINTS / _luma(_NEBULA_TINTS)[:, None]  # each tint now has luma 1 (to rounding)
    low = tints[0] + (tints[1] - tints[0]) * np.clip(2.0 * t, 0.0, 1.0)
    tint = low + (tints[2] - tints[1]) * np.clip(2.0 * t - 1.0, 0.0, 1.0)

    # colour = Y * (white + s * (tint - white)) keeps luma(colour) = Y for any s (luma is
    # linear and white, tint both have luma 1); cap s so no channel exceeds 1.
    luma = srgb_to_linear(intensity)[..., None]
    excess = np.max(tint, axis=-1, keepdims=True) - 1.0
    s_max = (1.0 / np.maximum(luma, 1e-12) - 1.0) / np.maximum(excess, 1e-12)
    s = np.minimum(_NEBULA_SATURATION, s_max)
    return _rgba8(luma * (1.0 + s * (tint - 1.0)))


# --------------------------------------------------------------------------------------
# Sky gradient
# --------------------------------------------------------------------------------------


GRADIENT_WIDTH = 4096  # the original's texture: 4096 x 1


def _hex_colour(text) -> list[float]:
    if not (isinstance(text, str) and len(text) == 6 and all(c in "0123456789abcdefABCDEF" for c in text)):
        raise ValueError(f"sky_gradient.toml: color = {text!r} is not allowed: six hex digits RRGGBB")
    return [int(text[i:i + 2], 16) / 255.0 for i in (0, 2, 4)]


def gradient_stops() -> tuple[np.ndarray, np.ndarray]:
    """The gradient's stops from ``assets/sky_gradient.toml``: u (n,) increasing, display colours (n, 3)."""
    with open(data_file("assets", "sky_gradient.toml"), "rb") as f:
        table = tomllib.load(f).get("stop", [])
    u = np.array([float(stop["u"]) for stop in table])
    colours = np.array([_hex_colour(stop["color"]) for stop in table]).reshape(-1, 3)
    if len(u) < 2 or np.any(np.diff(u) <= 0) or u[0] < 0.0 or u[-1] > 1.0:
        raise ValueError("sky_gradient.toml: needs at least two [[stop]] tables with u increasing within 0..1")
    return u, colours


def sky_gradient(width: int = GRADIENT_WIDTH) -> np.ndarray:
    """The 1-D sky gradient texture: (width, 4) uint8 RGBA, sRGB display values, alpha 255.

    Laid out as the original's: texel k has centre u = (k + 0.5) / width and holds the stops'
    piecewise-linear colour there, clamped beyond the first and last stop. The sky pass reads
    the sun-peak colour at u = (L.y + 1) / 4 and the horizon colour at 1 - u (see the TOML file).
    """
    stops, colours = gradient_stops()
    u = (np.arange(width) + 0.5) / width
    rgb = np.stack([np.interp(u, stops, colours[:, ch]) for ch in range(3)], axis=-1)
    return _rgba8(rgb)


# --------------------------------------------------------------------------------------
# Height fields
# --------------------------------------------------------------------------------------


# The original's bump noise, measured (REFERENCE.md): 512 x 512; mapped to [-1, 1], mean 0 and
# standard deviation 0.20, range about -0.65 .. 0.62, autocorrelation 0.83 at a lag of 12 texels,
# its power at 2 to 4 cycles per tile. Four octaves of persistence 0.63 over a base lattice of 5
# cells per tile give that (seed 3: autocorrelation 0.83, range -0.58 .. 0.63, the power peaking at
# 3 cycles); tests/test_assets.py checks each figure. More octaves fit those figures as well but
# add ripples finer than the original's (the water's brightness gradient doubles with six).
NOISE_SIZE = 512
NOISE_BASE_PERIOD = 5
NOISE_OCTAVES = 4
NOISE_PERSISTENCE = 0.63
NOISE_STD = 0.20


def noise_heightmap(size: int = NOISE_SIZE, seed: int = 3) -> np.ndarray:
    """Tiling fractal noise for the water bumps: (size, size) float32, the shader maps it to [-1, 1].

    2-D gradient noise whose lattice wraps exactly once per tile on every octave (5 cells at the
    base octave), so the tile has no seam, scaled to the original's spread: the stored value is
    0.5 + n / 2, n with mean 0 and standard deviation NOISE_STD. The renderer samples it with
    mirrored repeat, as the original did.
    """
    rng = np.random.default_rng(seed)
    noise = _GradientNoise(rng, 2)
    offsets = rng.random((NOISE_OCTAVES, 2)) * 256.0
    c = np.arange(size) * (NOISE_BASE_PERIOD / size)
    yy, xx = np.meshgrid(c, c, indexing="ij")
    n = _fbm(noise, np.stack([xx, yy], axis=-1), NOISE_OCTAVES, offsets, period=NOISE_BASE_PERIOD,
             persistence=NOISE_PERSISTENCE)
    n = n - _exact_mean(n)
    n = n * (NOISE_STD / np.sqrt(_exact_mean(n * n)))
    return (0.5 + 0.5 * n).astype(np.float32)


TERRAIN_BORDER_HEIGHT = -0.35


def terrain_heightfield(resolution: int = 257, seed: int = 7) -> np.ndarray:
    """A mountain island: (resolution, resolution) float32 heights, max exactly 1.0.

    Row index = z, column = x, over a square; the renderer scales by terrain.height and adds
    its base offset. Shape: a radial profile around a peak slightly off centre (cone-like near
    the top, smoothly levelling out to a flat seabed at the borders), roughened by ridged fBm
    that fades out towards the sea floor. Affinely normalised so the peak is 1.0 and the border
    averages TERRAIN_BORDER_HEIGHT (-0.35) (all border values below about -0.25), which
    leaves roughly 37-40% of the area above 0.
    """
    rng = np.random.default_rng(seed)
    noise = _GradientNoise(rng, 2)
    centre = (rng.random(2) - 0.5) * 0.2  # up to 0.1 off the middle, in [-1, 1] units
    offsets = rng.random((6, 2)) * 256.0
    c = np.linspace(-1.0, 1.0, resolution)
    z, x = np.meshgrid(c, c, indexing="ij")
    dx, dz = x - centre[0], z - centre[1]
    r = np.sqrt(dx * dx + dz * dz)  # 0 at the peak, 1 where the seabed starts

    # Radial profile: mostly linear (a cone, so it reads as a mountain, not a dome) plus some
    # smoothstep (so it meets the flat seabed without a crease). 1 at the peak, 0 beyond r=1.
    rc = np.clip(r, 0.0, 1.0)
    profile = 1.0 - (0.7 * rc + 0.3 * _smoothstep(rc))
    ridges = _fbm(noise, np.stack([x, z], axis=-1) * 2.5, 6, offsets, ridged=True)
    ridges = ridges / ridges.max()  # 0..1
    # Ridges modulate the mountain by +-15%, and leave a faint (4%) texture on the seabed.
    h = profile * (0.7 + 0.3 * ridges) + 0.04 * ridges * (1.0 - profile)

    border = np.concatenate([h[0, :], h[-1, :], h[1:-1, 0], h[1:-1, -1]])
    border_mean = _exact_mean(border)
    top = h.max()
    h = (h - border_mean) * ((1.0 - TERRAIN_BORDER_HEIGHT) / (top - border_mean))
    h = h + TERRAIN_BORDER_HEIGHT
    return h.astype(np.float32)


# --------------------------------------------------------------------------------------
# Cache and loading
# --------------------------------------------------------------------------------------


def cache_dir() -> Path:
    """``$WGPU_OCEAN_CACHE`` if set (and not empty), else ``~/.cache/wgpu-ocean``."""
    env = os.environ.get("WGPU_OCEAN_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "wgpu-ocean"


def cache_path(name: str, args: dict) -> Path:
    """Where ``cached(name, args, ...)`` keeps its file: name + a hash of args and version."""
    key = json.dumps({"args": args, "version": ASSET_VERSION}, sort_keys=True)
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:16]
    return cache_dir() / f"{name}-{digest}.npy"


def cached(name: str, args: dict, build: Callable[[], np.ndarray]) -> np.ndarray:
    """Return ``build()``, memoised on disk as ``<cache_dir>/<name>-<hash>.npy``.

    ``args`` must be JSON-serialisable; together with ASSET_VERSION it forms the key. The
    file is written to a temporary name in the same folder and then moved into place with
    os.replace, so a reader never sees a half-written file. An unreadable (corrupt) file is
    rebuilt; a missing or read-only cache folder just means building every time. A file's
    modification time marks its last use, and after each new file the folder is trimmed to
    CACHE_LIMIT_BYTES (see :func:`trim_cache`).
    """
    path = cache_path(name, args)
    try:
        array = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError):
        pass  # missing, unreadable or truncated: build it
    else:
        with contextlib.suppress(OSError):
            os.utime(path)  # used now: the last to go when the cache is trimmed
        return array
    array = build()
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{name}-", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as f:
            np.save(f, array, allow_pickle=False)
        os.replace(tmp, path)
        tmp = None
        trim_cache(path.parent, keep=path)
    except OSError:
        pass  # cannot write the cache: the built array is still good
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return array


def trim_cache(folder: Path, keep: Path, limit: int | None = None) -> None:
    """Delete the least recently used ``.npy`` files of ``folder`` until they total ``limit`` bytes
    (CACHE_LIMIT_BYTES) or less; ``keep`` (the file just written) stays whatever its size."""
    limit = CACHE_LIMIT_BYTES if limit is None else limit
    files = []
    for entry in os.scandir(folder):
        if entry.name.endswith(".npy") and entry.is_file():
            info = entry.stat()
            files.append((info.st_mtime_ns, info.st_size, Path(entry.path)))
    total = sum(size for _, size, _ in files)
    for _, size, path in sorted(files):
        if total <= limit:
            break
        if path != keep:
            with contextlib.suppress(OSError):
                path.unlink()
                total -= size


# The registry asset() dispatches through.
BUILDERS: dict[str, Callable[..., np.ndarray]] = {
    "stars": star_cubemap,
    "nebula": nebula_cubemap,
    "sky_gradient": sky_gradient,
    "noise": noise_heightmap,
    "terrain": terrain_heightfield,
}
# Not worth caching: builds in well under a millisecond, and depends on a data file the
# cache key would not see.
_UNCACHED = {"sky_gradient"}


def asset(name: str, **args) -> np.ndarray:
    """The asset ``name`` (a key of BUILDERS) built with ``args``, through the disk cache.

    Defaults are filled in before hashing, so ``asset("stars")`` and
    ``asset("stars", size=512, seed=1)`` share one cache file.
    """
    try:
        builder = BUILDERS[name]
    except KeyError:
        raise KeyError(f"unknown asset {name!r}; known: {sorted(BUILDERS)}") from None
    bound = inspect.signature(builder).bind(**args)
    bound.apply_defaults()
    kwargs = dict(bound.arguments)
    if name in _UNCACHED:
        return builder(**kwargs)
    return cached(name, kwargs, lambda: builder(**kwargs))
