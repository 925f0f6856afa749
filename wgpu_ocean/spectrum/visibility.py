"""Model only what a scene needs: the cascades whose waves a pixel can show at this camera.

A cascade is drawn (and updated by the FFT pass) unless every pixel that sees the water would show
less than it can resolve of it:

- its displacement, as the water grid's vertices take it (at full detail), moves no point by
  VISIBLE_PIXELS of a pixel at the nearest water the camera can see, and
- its slopes, as the shading samples them (at the mip level of that pixel's footprint, the finest
  any pixel samples), tilt no normal by VISIBLE_SLOPE.

Both are reaches (STATISTICAL_REACH standard deviations, as SpectrumModel.bounds) of the cascade's
realised modes, each mode's amplitude multiplied by what the mip chain's 2^l x 2^l means leave of
it. The nearest visible water is the steepest view ray's distance down (or up, from below) to the
surface's reach; with the eye inside that slab, nothing is skipped on those grounds. Only trailing
cascades can be left out (the shaders loop over the first ``spectrum_cascades``), and at least one
is kept. A cascade with no energy (a calm sea's wind-sea bands) is always below both.
"""

from __future__ import annotations

import math

import numpy as np

from .cascades import mode_power
from .model import STATISTICAL_REACH, SpectrumModel

VISIBLE_PIXELS = 0.5  # displacement, in pixels, a viewer could notice
VISIBLE_SLOPE = 5e-4  # normal tilt in radians: under 1/255 of shading, even on the sun's highlight


def _box_gain(k: np.ndarray, texel: float, block: int) -> np.ndarray:
    """What the mean of ``block`` consecutive texels leaves of a wave of wavenumber ``k`` along one axis."""
    half = 0.5 * k * texel
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.abs(np.sin(block * half) / (block * np.sin(half)))
    return np.where(np.abs(half) < 1e-12, 1.0, gain)


def _slope_reach(cascade) -> np.ndarray:
    """STATISTICAL_REACH standard deviations of the cascade's slope after each mip level's means."""
    live = cascade.live
    power = mode_power(cascade)[live]
    kx, kz = cascade.kx[live], cascade.kz[live]
    levels = cascade.n.bit_length()
    reach = np.zeros(levels)
    for level in range(levels):
        gain = _box_gain(kx, cascade.texel, 1 << level) * _box_gain(kz, cascade.texel, 1 << level)
        reach[level] = STATISTICAL_REACH * math.sqrt(np.sum((kx * kx + kz * kz) * power * gain * gain))
    return reach


def nearest_water(camera, vertical: float) -> float:
    """The shortest distance from the eye to water it can see (camera.near from inside the slab
    |y| <= vertical; inf when no view ray reaches the slab)."""
    eye_y = camera.position[1]
    half_fov = camera.fov / 2.0
    if eye_y > vertical:
        gap, steepest = eye_y - vertical, half_fov - camera.pitch  # degrees below the horizon
    elif eye_y < -vertical:
        gap, steepest = -vertical - eye_y, half_fov + camera.pitch  # degrees above it
    else:
        return camera.near
    if steepest <= 0.0:
        return math.inf
    return max(gap / math.sin(math.radians(min(steepest, 90.0))), camera.near)


def visible_cascades(model: SpectrumModel, camera, pixel_angle: float) -> int:
    """How many leading cascades of ``model`` the view of ``camera`` (pixels ``pixel_angle`` radians
    across at the centre) can show; at least 1."""
    footprint = nearest_water(camera, model.bounds()[0]) * pixel_angle
    if not math.isfinite(footprint):
        return 1  # no view ray meets the water
    # Height and the sideways shift, lambda times as long (|k / |k|| = 1), at full detail.
    stretch = math.sqrt(1.0 + model.params.choppiness ** 2)
    powers = model.cascade_variances()
    slopes = model.per_cascade("slope reach", _slope_reach)
    count = 1
    for c, power, slope in zip(model.cascades, powers, slopes):
        level = min(int(math.log2(max(footprint / c.texel, 1.0))), len(slope) - 1)
        displacement = STATISTICAL_REACH * stretch * math.sqrt(power)
        if displacement >= VISIBLE_PIXELS * footprint or slope[level] >= VISIBLE_SLOPE:
            count = c.index + 1
    return count
