"""Height fields: the tiling bump noise of the water and the terrain's mountain island, float32
arrays that are bit-identical on any machine (see noise.py)."""

from __future__ import annotations

import numpy as np

from .noise import GradientNoise, exact_mean, fbm, smoothstep

# The original's bump noise, measured on its own texture: 512 x 512; mapped to [-1, 1], mean 0 and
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
    noise = GradientNoise(rng, 2)
    offsets = rng.random((NOISE_OCTAVES, 2)) * 256.0
    c = np.arange(size) * (NOISE_BASE_PERIOD / size)
    yy, xx = np.meshgrid(c, c, indexing="ij")
    n = fbm(noise, np.stack([xx, yy], axis=-1), NOISE_OCTAVES, offsets, period=NOISE_BASE_PERIOD,
             persistence=NOISE_PERSISTENCE)
    n = n - exact_mean(n)
    n = n * (NOISE_STD / np.sqrt(exact_mean(n * n)))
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
    noise = GradientNoise(rng, 2)
    centre = (rng.random(2) - 0.5) * 0.2  # up to 0.1 off the middle, in [-1, 1] units
    offsets = rng.random((6, 2)) * 256.0
    c = np.linspace(-1.0, 1.0, resolution)
    z, x = np.meshgrid(c, c, indexing="ij")
    dx, dz = x - centre[0], z - centre[1]
    r = np.sqrt(dx * dx + dz * dz)  # 0 at the peak, 1 where the seabed starts

    # Radial profile: mostly linear (a cone, so it reads as a mountain, not a dome) plus some
    # smoothstep (so it meets the flat seabed without a crease). 1 at the peak, 0 beyond r=1.
    rc = np.clip(r, 0.0, 1.0)
    profile = 1.0 - (0.7 * rc + 0.3 * smoothstep(rc))
    ridges = fbm(noise, np.stack([x, z], axis=-1) * 2.5, 6, offsets, ridged=True)
    ridges = ridges / ridges.max()  # 0..1
    # Ridges modulate the mountain by +-15%, and leave a faint (4%) texture on the seabed.
    h = profile * (0.7 + 0.3 * ridges) + 0.04 * ridges * (1.0 - profile)

    border = np.concatenate([h[0, :], h[-1, :], h[1:-1, 0], h[1:-1, -1]])
    border_mean = exact_mean(border)
    top = h.max()
    h = (h - border_mean) * ((1.0 - TERRAIN_BORDER_HEIGHT) / (top - border_mean))
    h = h + TERRAIN_BORDER_HEIGHT
    return h.astype(np.float32)
