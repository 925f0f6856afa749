"""Floating objects (``[[objects]] float = true``): heave, pitch and roll from the water under them.

An object of mass m over a footprint of water-plane area A is a damped oscillator driven by the
surface: buoyancy k = rho g A pulls it towards the water's mean height under the footprint, a
damper of ratio ``damping`` to its vertical speed,

    m y'' + c y' + k y = c h' + k h,   omega_n = sqrt(k / m),   c = 2 damping m omega_n,

and its tilt follows the footprint's mean slope the same way. The system is linear, so each
oscillation e^{i nu t} of the surface (SurfaceState.footprint_fields) comes out multiplied by

    H(nu) = (omega_n^2 + 2 i damping omega_n nu) / (omega_n^2 - nu^2 + 2 i damping omega_n nu):

the oscillator's steady state, what it settles to from any start. The pose is computed from it
directly rather than by stepping the oscillator from frame to frame, so it is a pure function of
the scene at its time: an animation's frame equals ``render --set time=T`` byte for byte, and the
spectrum sea's objects repeat with its loop. A heavy object (low omega_n) ignores waves much
shorter than its period, a light one (mass 0: H = 1) rides the surface point for point. Sideways
the object drifts with the water's orbital motion (the mean horizontal displacement, filtered
alike), so a light object stays on the surface it floats on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .spectrum.model import surface_normals
from .spectrum.physics import GRAVITY

WATER_DENSITY = 1025.0  # kg/m^3, sea water
MIN_HALF_SIZE = 1e-3  # a flat or zero-scaled footprint still has this much water under it (m)


@dataclass(frozen=True)
class Pose:
    """Where a floating object is this frame, relative to where it would stand on still water."""

    offset: np.ndarray  # (3,) the anchor's displacement (dx, heave, dz)
    rotation: np.ndarray  # (3, 3) tilting the object's up (+Y) onto the water's mean normal


def natural_frequency(mass: float, area: float) -> float:
    """omega_n (rad/s) of heave for ``mass`` kg on ``area`` m^2 of water plane; inf for no mass."""
    return math.inf if mass <= 0.0 else math.sqrt(WATER_DENSITY * GRAVITY * area / mass)


def transfer(nu: np.ndarray, omega_n: float, damping: float) -> np.ndarray:
    """H(nu): what the oscillator makes of a surface oscillation e^{i nu t} (1 for an infinitely light object)."""
    nu = np.asarray(nu, dtype=np.float64)
    if not math.isfinite(omega_n):
        return np.ones(nu.shape, dtype=complex)
    damper = 2j * damping * omega_n * nu
    return (omega_n * omega_n + damper) / (omega_n * omega_n - nu * nu + damper)


def tilt(normal: np.ndarray) -> np.ndarray:
    """The rotation (3, 3) taking +Y onto the unit ``normal`` about the horizontal axis between them
    (pitch about x and roll about z; no yaw)."""
    up = np.array([0.0, 1.0, 0.0])
    axis = np.cross(up, normal)
    s, c = np.linalg.norm(axis), float(np.dot(up, normal))
    if s < 1e-15:
        return np.eye(3)
    x, y, z = axis / s
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + s * cross + (1.0 - c) * cross @ cross


def float_pose(state, rest_xz, half_size, mass: float, damping: float) -> Pose:
    """The pose of an object whose footprint is the rectangle ``rest_xz`` +- ``half_size``
    (camera-relative, as ``state``: a surface model's SurfaceState)."""
    half = np.maximum(np.abs(np.asarray(half_size, dtype=np.float64)), MIN_HALF_SIZE)
    omega_n = natural_frequency(mass, 4.0 * half[0] * half[1])
    fields = state.footprint_fields(rest_xz, half, lambda nu: transfer(nu, omega_n, damping))
    return Pose(fields[:3].copy(), tilt(surface_normals(fields[None])[0]))
