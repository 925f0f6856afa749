"""The sRGB transfer curve, in float64 numpy: the one CPU copy (assets, uniform packing, bench).

The original's colours are display values (sRGB-encoded), and so are the renderer's; the curve is
needed where light adds up physically (the stars' flux) and where the original applied it (clouds).
"""

from __future__ import annotations

import numpy as np


def srgb_to_linear(display) -> np.ndarray:
    """sRGB display values 0..1 -> linear 0..1."""
    x = np.clip(np.asarray(display, dtype=np.float64), 0.0, 1.0)
    out = x / 12.92
    curve = x > 0.04045
    out[curve] = np.power((x[curve] + 0.055) / 1.055, 2.4)
    return out


def linear_to_srgb(linear) -> np.ndarray:
    """Linear 0..1 -> sRGB display values 0..1."""
    x = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    out = 12.92 * x
    curve = x > 0.0031308  # only these need the (slow) power
    out[curve] = 1.055 * np.power(x[curve], 1.0 / 2.4) - 0.055
    return out
