"""Float64 references for what the GPU drew: view rays against the surface model's float64 twin.

:func:`ray_surface_distance` ray-marches a surface state (surface/: ``height_above``) along view
rays to its first crossing. The stability tests and the bench's geometric-error sweep compare the
rendered depth (Renderer.read_depth) with it.
"""

from __future__ import annotations

import math

import numpy as np

from .camera import Camera


def pixel_rays(camera: Camera, width: int, height: int, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Unit world directions (N, 3) through pixel coordinates (x right, y down, centres at +0.5)."""
    ndc = np.stack([px / width * 2.0 - 1.0, 1.0 - py / height * 2.0], axis=1)
    return camera.ray_directions(ndc)


def ray_surface_distance(reference, eye: np.ndarray, dirs: np.ndarray, bound: float,
                         step: float = 0.05, max_steps: int = 2000) -> np.ndarray:
    """Distance along each unit ray (N, 3) from ``eye`` to the first crossing of the surface state
    ``reference`` (its ``height_above``); inf where none.

    Marches the part of the ray inside the slab |y| <= bound in steps of at most ``step`` world
    units (at most ``max_steps`` of them), then bisects the first sign change of
    (ray height - surface height) to float64 precision.
    """
    n = len(dirs)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_top, t_bottom = (bound - eye[1]) / dirs[:, 1], (-bound - eye[1]) / dirs[:, 1]
    inside = abs(eye[1]) <= bound
    t0 = np.zeros(n) if inside else np.minimum(t_top, t_bottom)
    t1 = np.maximum(t_top, t_bottom)
    valid = np.isfinite(t0) & np.isfinite(t1) & (t0 >= 0.0) & (t1 > 0.0)
    t0, t1 = np.where(valid, t0, 0.0), np.where(valid, t1, 0.0)
    steps = np.clip(np.ceil((t1 - t0) / step), 1, max_steps)
    dt = (t1 - t0) / steps

    def side(t, iterations):
        p = eye[None] + t[:, None] * dirs
        return p[:, 1] - reference.height_above(p[:, [0, 2]], iterations)

    start = np.sign(side(t0, 40))
    hit = np.full(n, np.nan)
    found = ~valid
    for k in range(1, int(steps.max()) + 1):
        t = np.minimum(t0 + dt * k, t1)
        # A coarse inversion of the horizontal shift is enough to find the bracket.
        crossed = ~found & (np.sign(side(t, 8)) != start)
        hit[crossed] = t[crossed]
        found |= crossed
    bracketed = valid & np.isfinite(hit)
    a, b = hit[bracketed] - dt[bracketed], hit[bracketed]
    sign_a, d = start[bracketed], dirs[bracketed]
    for _ in range(50):
        m = 0.5 * (a + b)
        p = eye[None] + m[:, None] * d
        same = np.sign(p[:, 1] - reference.height_above(p[:, [0, 2]])) == sign_a
        a, b = np.where(same, m, a), np.where(same, b, m)
    hit[bracketed] = 0.5 * (a + b)
    return np.where(bracketed, hit, np.inf)


def pixel_angle(camera: Camera, height: int) -> float:
    return math.radians(camera.fov) / height
