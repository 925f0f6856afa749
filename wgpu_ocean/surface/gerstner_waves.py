"""Gerstner waves (GPU Gems 1, ch. 1) in float64: the CPU reference for the original's water surface.

The shader evaluates the same sum; what it is given is prepared here so that float32 never sees
a large argument: each wave's phase at the render origin, w (D . origin) + phi t, is reduced
modulo 2 pi in float64, and the shader adds only w (D . local_xz) for camera-relative xz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Wave:
    """One wave as the surface equations use it: unit direction and the uploaded steepness."""

    amplitude: float
    frequency: float
    speed: float
    q: float  # Q / (w A N): horizontal displacement factor; 0 where w A = 0
    direction: tuple[float, float]

    @property
    def active(self) -> bool:
        return self.amplitude > 0.0


def prepare(waves) -> list[Wave]:
    """Normalise directions and scale steepness as the original (N = number of waves in the scene)."""
    n = len(waves)
    out = []
    for w in waves:
        d = np.asarray(w.direction, dtype=np.float64)
        d = d / np.linalg.norm(d)
        wa = w.frequency * w.amplitude
        q = w.steepness / (wa * n) if wa > 0.0 else 0.0
        out.append(Wave(float(w.amplitude), float(w.frequency), float(w.speed), q, (float(d[0]), float(d[1]))))
    return out


def phase_offsets(waves: list[Wave], t: float, origin_xz=(0.0, 0.0)) -> np.ndarray:
    """Each wave's phase at ``origin_xz`` and time ``t``, reduced to [0, 2 pi) in float64."""
    ox, oz = origin_xz
    return np.array(
        [math.fmod(w.frequency * (w.direction[0] * ox + w.direction[1] * oz) + w.speed * t, TWO_PI) % TWO_PI for w in waves]
    )


def displace(waves, xz, t: float) -> np.ndarray:
    """Float64 Gerstner surface points (N, 3) for rest positions ``xz`` (N, 2) at time ``t``.

    ``waves`` are the scene's wave parameters (amplitude, frequency, speed, steepness, direction).
    """
    xz = np.asarray(xz, dtype=np.float64)
    out = np.zeros((len(xz), 3))
    out[:, 0], out[:, 2] = xz[:, 0], xz[:, 1]
    prepared = prepare(waves)
    for w, phase in zip(prepared, phase_offsets(prepared, t)):
        if not w.active:
            continue
        theta = w.frequency * (xz @ np.array(w.direction)) + phase
        c = np.cos(theta)
        out[:, 0] += w.q * w.amplitude * w.direction[0] * c
        out[:, 1] += w.amplitude * np.sin(theta)
        out[:, 2] += w.q * w.amplitude * w.direction[1] * c
    return out


def common_period(waves, tolerance: float = 1e-9, limit: float = 1e7) -> float | None:
    """A time T after which every active wave repeats (phi_i T a multiple of 2 pi), if one exists below ``limit``."""
    speeds = [w.speed for w in waves if w.amplitude > 0.0 and w.speed > 0.0]
    if not speeds:
        return TWO_PI
    base = TWO_PI / speeds[0]
    for k in range(1, 100000):
        period = base * k
        if period > limit:
            return None
        if all(abs(s * period / TWO_PI - round(s * period / TWO_PI)) < tolerance for s in speeds):
            return period
    return None
