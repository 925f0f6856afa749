"""The sky's textures: the star and nebula cubemaps and the 1-D sky gradient, as sRGB display
values in uint8 RGBA (alpha 255), which the sky pass samples as they are (``rgba8unorm``).

Determinism: float64 throughout, but the colours pass through ``np.power`` (the sRGB curve) and
``np.exp``, which numpy may evaluate on different SIMD paths (differing in the last ulp); that
can flip a uint8 only when a value sits within an ulp of a rounding tie, which in practice does
not happen.
"""

from __future__ import annotations

import math

import numpy as np

from ..colour import linear_to_srgb, srgb_to_linear
from ..io import read_toml
from ..resources import data_file
from .cube import FACES, cube_face_directions
from .noise import GradientNoise, fbm, random_unit_vectors

# --------------------------------------------------------------------------------------
# Colours and intensity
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


def sky_intensity(rgba: np.ndarray) -> np.ndarray:
    """Grey intensity C of uint8 display texels, as the original's cloud shader computed it:
    the Rec.709 luma of the display values, then the sRGB encode. The measured statistics of
    the original's star and nebula cubemaps are of this C."""
    return linear_to_srgb(_luma(rgba[..., :3] / 255.0))


# --------------------------------------------------------------------------------------
# Star cubemap
# --------------------------------------------------------------------------------------

# The original's stars, measured on its own cubemap at 2048^2 a face: about 22,000 local maxima of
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
    directions = random_unit_vectors(rng, count, 3)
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
    axis, sign, (ua, us), (va, vs) = FACES[face]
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

# The original's clouds, measured on its own cubemap at 2048^2 a face, as the intensity C of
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
    noise = GradientNoise(rng, 3)
    offsets = rng.random((NEBULA_OCTAVES, 3)) * 64.0
    towards = random_unit_vectors(rng, 1, 3)[0]
    dirs = cube_face_directions(size)
    broad = _standardised(dirs[..., 0] * towards[0] + dirs[..., 1] * towards[1] + dirs[..., 2] * towards[2])
    detail = _standardised(fbm(noise, dirs * NEBULA_FREQUENCY, NEBULA_OCTAVES, offsets,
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
    noise = GradientNoise(rng, 3)
    t = fbm(noise, cube_face_directions(size) * 1.1, 3, rng.random((3, 3)) * 64.0)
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
    table = read_toml(data_file("assets", "sky_gradient.toml"), "the sky gradient's stops", ValueError).get("stop", [])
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
