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
    prepared = prepare(waves)
    return gerstner(prepared, phase_offsets(prepared, t), xz)[0]


def gerstner(prepared: list[Wave], phases, xz) -> tuple[np.ndarray, np.ndarray]:
    """Surface points (N, 3) of rest positions ``xz`` (N, 2), and their exact Jacobian (N, 3, 2):
    d(point)/d(rest x, rest z). ``phases``: each wave's phase where ``xz`` is zero."""
    xz = np.asarray(xz, dtype=np.float64)
    out = np.zeros((len(xz), 3))
    out[:, 0], out[:, 2] = xz[:, 0], xz[:, 1]
    jacobian = np.zeros((len(xz), 3, 2))
    jacobian[:, 0, 0] = jacobian[:, 2, 1] = 1.0
    for w, phase in zip(prepared, phases):
        if not w.active:
            continue
        d = np.array(w.direction)
        theta = w.frequency * (xz @ d) + phase
        c, s = np.cos(theta), np.sin(theta)
        out[:, 0] += w.q * w.amplitude * d[0] * c
        out[:, 1] += w.amplitude * s
        out[:, 2] += w.q * w.amplitude * d[1] * c
        # d(theta)/d(xz) = w D: the horizontal part moves along D by -q A w sin, the height by A w cos.
        along = np.array([d[0], 0.0, d[1]])[None, :, None] * (-w.q * w.amplitude * w.frequency * s)[:, None, None]
        jacobian += along * d[None, None, :]
        jacobian[:, 1, :] += (w.amplitude * w.frequency * c)[:, None] * d[None, :]
    return out, jacobian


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
