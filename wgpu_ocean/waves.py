"""The water's shape in float64, for either surface model (``water.surface``): public queries.

    from wgpu_ocean.waves import height_at, normal_at
    h = height_at(scene, [[0.0, 0.0], [12.5, -3.0]], t=42.0)   # (N,) world heights over world xz
    n = normal_at(scene, [[0.0, 0.0]], t=42.0)                  # (N, 3) upward unit normals

Both evaluate the surface model's float64 twin (surface.twin: the Gerstner sums with the bumps and
the bounce, or the spectrum sea's exact Fourier sum over all its cascades) at the scene's
parameters and time ``t``, in world coordinates, finding the rest positions under ``xz`` first
(the waves' sideways shift inverted). The Gerstner sums themselves (``displace``, ``prepare``,
``phase_offsets``, ``common_period``) live in surface/gerstner_waves.py and are kept here too.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import surface
from .surface.gerstner_waves import Wave, common_period, displace, gerstner, phase_offsets, prepare

__all__ = ["Wave", "common_period", "displace", "gerstner", "height_at", "normal_at", "phase_offsets", "prepare"]


def _twin(scene, t: float):
    return surface.twin(dataclasses.replace(scene, time=float(t)))


def height_at(scene, xz, t: float) -> np.ndarray:
    """(N,) float64 height of ``scene``'s water over world positions ``xz`` (N, 2) at time ``t``."""
    return _twin(scene, t).height_above(np.atleast_2d(np.asarray(xz, dtype=np.float64)))


def normal_at(scene, xz, t: float) -> np.ndarray:
    """(N, 3) float64 upward unit normals of ``scene``'s water over world positions ``xz`` at time ``t``."""
    state = _twin(scene, t)
    return state.normals(state.rest_under(np.atleast_2d(np.asarray(xz, dtype=np.float64))))
