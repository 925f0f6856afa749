"""Float64 references for what the GPU drew: view rays against the surface model's float64 twin.

:func:`first_crossing` finds where view rays first meet a surface state (surface/: its bounds,
``rest_under`` and ``positions``), :func:`pixel_error` turns a ray distance's error into pixels on
screen. The per-pixel solver's tests (wgsl/ray_surface.wgsl), the stability tests and the bench's
geometric error compare the GPU's ray distances with these.
"""

from __future__ import annotations

import math

import numpy as np

from .camera import Camera

# Below this many world units a step is not shortened further (relative to the distance): a crossing
# closer than that to a tangency is a sliver of the water thinner than 1e-13 of the distance.
MIN_STEP = 1e-8
# With the crests looping (horizontal_gain >= 1) the height over horizontal positions has no slope
# bound: step this fraction of the surface's own length scale instead, its height range over its
# steepest slope over rest positions (the shortest run from trough to crest).
LOOPING_STEP = 1.0 / 64.0
BISECTIONS = 64
SLAB_MARGIN = 1e-9


def pixel_rays(camera: Camera, width: int, height: int, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Unit world directions (N, 3) through pixel coordinates (x right, y down, centres at +0.5)."""
    ndc = np.stack([px / width * 2.0 - 1.0, 1.0 - py / height * 2.0], axis=1)
    return camera.ray_directions(ndc)


def first_crossing(state, eye, dirs, t_near: float | np.ndarray = 0.0,
                   t_far: float = 1e7) -> tuple[np.ndarray, np.ndarray]:
    """Distance along each unit ray (N, 3) from ``eye`` to its first crossing of the surface state
    ``state`` in (t_near, t_far), inf where none, and the rest position there (N, 2; nan where none).

    Only the part of the ray inside the surface's height range is searched. The march is
    conservative: from a point at vertical distance f from the surface, the next |f| / L along
    the ray cannot reach it, L being the largest rate at which the ray can approach it (its climb
    plus its horizontal speed times the surface's slope bound over horizontal positions,
    height_slope / (1 - horizontal_gain)), so no crossing is stepped over, however thin; the
    crossing found is then bisected to float64 precision.
    """
    eye = np.asarray(eye, dtype=np.float64)
    dirs = np.asarray(dirs, dtype=np.float64)
    n = len(dirs)
    lo, hi = state.height_range
    # A hair thicker than the surface's range, so flat water is a slab too.
    margin = SLAB_MARGIN * (1.0 + abs(eye[1] - 0.5 * (lo + hi)))
    lo, hi = lo - margin, hi + margin
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lo, t_hi = (lo - eye[1]) / dirs[:, 1], (hi - eye[1]) / dirs[:, 1]
    level = dirs[:, 1] == 0.0
    inside = (lo <= eye[1]) & (eye[1] <= hi)
    t_near = np.broadcast_to(np.asarray(t_near, dtype=np.float64), (n,))
    t0 = np.where(level, np.where(inside, t_near, np.inf), np.maximum(np.minimum(t_lo, t_hi), t_near))
    t1 = np.where(level, t_far if inside else -np.inf, np.minimum(np.maximum(t_lo, t_hi), t_far))
    horizontal = np.linalg.norm(dirs[:, [0, 2]], axis=1)
    if state.horizontal_gain >= 1.0:
        scale = (hi - lo) / max(state.height_slope, 1e-12)
        fixed_step = LOOPING_STEP * scale / np.maximum(horizontal, 1e-12)
        approach = None
    else:
        approach = np.abs(dirs[:, 1]) + horizontal * state.height_slope / (1.0 - state.horizontal_gain)

    def side(d, t, rest_guess):
        p = eye[None] + t[:, None] * d
        rest = state.rest_under(p[:, [0, 2]], rest_guess)
        return p[:, 1] - state.positions(rest)[:, 1], rest

    hit_t, hit_rest = np.full(n, np.inf), np.full((n, 2), np.nan)
    todo = np.flatnonzero(t0 < t1)
    dirs_now = dirs[todo]
    t = t0[todo]
    f, rest = side(dirs_now, t, None)
    on_surface = f == 0.0
    hit_t[todo[on_surface]], hit_rest[todo[on_surface]] = t[on_surface], rest[on_surface]
    start = np.sign(f)
    while len(todo):
        step = fixed_step[todo] if approach is None else np.abs(f) / approach[todo]
        t_next = np.minimum(t + np.maximum(step, MIN_STEP * (1.0 + t)), t1[todo])
        f_next, rest_next = side(dirs_now, t_next, rest + (t_next - t)[:, None] * dirs_now[:, [0, 2]])
        crossed = (np.sign(f_next) != start) & ~on_surface
        if crossed.any():
            b, r = _bisect(state, eye, dirs_now[crossed], t[crossed], t_next[crossed], start[crossed], rest_next[crossed])
            hit_t[todo[crossed]], hit_rest[todo[crossed]] = b, r
        keep = ~(crossed | on_surface | (t_next >= t1[todo]))
        todo, dirs_now = todo[keep], dirs_now[keep]
        t, f, rest, start, on_surface = t_next[keep], f_next[keep], rest_next[keep], start[keep], on_surface[keep]
    return hit_t, hit_rest


def _bisect(state, eye, dirs, a, b, start, rest):
    """Shrink [a, b] (a on the ``start`` side, b past it) to float64 precision: (b, the rest position there)."""
    for _ in range(BISECTIONS):
        m = 0.5 * (a + b)
        p = eye[None] + m[:, None] * dirs
        rest_m = state.rest_under(p[:, [0, 2]], rest)
        same = np.sign(p[:, 1] - state.positions(rest_m)[:, 1]) == start
        a, b = np.where(same, m, a), np.where(same, b, m)
        rest = rest_m
    p = eye[None] + b[:, None] * dirs
    return b, state.rest_under(p[:, [0, 2]], rest)


def pixel_error(state, eye, dirs, t_exact, t_measured, pixel_angle: float) -> np.ndarray:
    """The error of a ray distance in pixels: |t_measured - t_exact| turned into an offset along
    the surface normal at the exact hit (times |d.n|), seen on screen (times the sine of the
    angle between ray and normal) over the pixel footprint at that distance."""
    eye = np.asarray(eye, dtype=np.float64)
    points = eye[None] + t_exact[:, None] * dirs
    rest = state.rest_under(points[:, [0, 2]])
    cos = np.abs(np.sum(state.normals(rest) * dirs, axis=1))
    return np.abs(t_measured - t_exact) * cos * np.sqrt(np.maximum(1.0 - cos**2, 0.0)) / (t_exact * pixel_angle)


def pixel_angle(camera: Camera, height: int) -> float:
    return math.radians(camera.fov) / height


def error_stats(errors: np.ndarray) -> dict:
    """Median, p90 and max of an array of errors."""
    return {"median": float(np.median(errors)), "p90": float(np.percentile(errors, 90)), "max": float(np.max(errors))}
