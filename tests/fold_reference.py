"""The first crossing of a folded sea, in float64: where a view ray first meets the spectrum sea as
drawn, also where its crests fold (the horizontal Jacobian below 0) and a horizontal position lies
under several sheets, so that reference.first_crossing (which follows one sheet by the rest
position under the ray) has no single answer.

The sea is the FFT's own float64 grid sampled bilinearly at full detail, as the GPU samples its
textures at mip 0, the bound waves added to the sums as the chunk adds them (the exact Fourier sum is 3.5 ms a point, far too slow for dense rays). A ray's
crossings all lie on one curve in rest space: the rest positions whose displaced points lie in the
ray's vertical plane. The curve is walked at a quarter of the finest cascade's texel in the rest
coordinate along the ray, never inverting the Jacobian (so a fold is walked through, its sheets in
turn), each point put on the plane by Newton across it; the surface point's side of the ray is
the sign of its offset from the ray within the plane. Every change of side is a crossing; the
first crossing is the one nearest the eye, found by bisection.
"""

from __future__ import annotations

import numpy as np

# The walk's step in rest space, in texels of the finest cascade drawn.
STEP_TEXELS = 0.25
# Newton steps putting a rest position on the ray's plane (from the neighbour's across offset).
PLANE_ITERATIONS = 4
BISECTIONS = 30


class GridSea:
    """The spectrum sea of a SpectrumState as drawn at full detail: its cascades' float64 FFT grids,
    sampled bilinearly with wrap (texel i of a cascade of side L sits at world i L / N)."""

    def __init__(self, state):
        model = state.model
        self.grids = model.grid_fields(state.t)
        self.bound = model.bound_waves()
        self.lengths = np.array([c.length for c in model.cascades])
        self.n = model.params.resolution
        self.origin = np.asarray(state.origin, dtype=np.float64)[[0, 2]]
        self.finest_texel = float(self.lengths.min() / self.n)

    def fields(self, rest: np.ndarray) -> np.ndarray:
        """(M, 8) fields (spectrum.FIELDS) at camera-relative rest positions (M, 2)."""
        world = rest + self.origin
        out = np.zeros((len(rest), self.grids.shape[-1]))
        n = self.n
        for grid, length in zip(self.grids, self.lengths):
            u = world * (n / length)
            base = np.floor(u)
            f = u - base
            i = base.astype(np.int64) % n
            i1 = (i + 1) % n
            fx, fz = f[:, 0:1], f[:, 1:2]
            out += ((grid[i[:, 1], i[:, 0]] * (1 - fx) + grid[i[:, 1], i1[:, 0]] * fx) * (1 - fz)
                    + (grid[i1[:, 1], i[:, 0]] * (1 - fx) + grid[i1[:, 1], i1[:, 0]] * fx) * fz)
        return self.bound.add_to(out)



def normal(sea, rest: np.ndarray) -> np.ndarray:
    """The upward unit normal of ``sea`` at one rest position (2,): the tangents' cross product."""
    f = sea.fields(rest[None])[0]
    n = np.cross([f[3], f[5], 1.0 + f[7]], [1.0 + f[6], f[4], f[3]])
    return n / np.linalg.norm(n)


def _frames(dirs: np.ndarray):
    """Per ray: the horizontal direction e (rest-space walk), the plane's horizontal normal m and
    the in-plane direction w perpendicular to the ray, upwards."""
    e = dirs[:, [0, 2]].copy()
    norm = np.linalg.norm(e, axis=1, keepdims=True)
    e = np.where(norm > 1e-12, e / np.maximum(norm, 1e-300), np.array([[1.0, 0.0]]))
    m = np.stack([-e[:, 1], np.zeros(len(e)), e[:, 0]], axis=1)
    w = np.cross(m, dirs)
    return e, m, w


def _on_plane(sea: GridSea, eye, rest_along, across, e, m):
    """Rest positions eye.xz + along e + across m_h moved across until their displaced points lie in
    the ray's vertical plane: (points (M, 3), across)."""
    mh = m[:, [0, 2]]
    for _ in range(PLANE_ITERATIONS):
        rest = eye[[0, 2]] + rest_along[:, None] * e + across[:, None] * mh
        f = sea.fields(rest)
        offset = (rest[:, 0] + f[:, 0] - eye[0]) * m[:, 0] + (rest[:, 1] + f[:, 2] - eye[2]) * m[:, 2]
        # d(offset)/d(across) = m_h . J m_h, J the horizontal Jacobian (1 + dDx/dx, dDx/dz; dDz/dx, 1 + dDz/dz).
        rate = (mh[:, 0] ** 2 * (1 + f[:, 6]) + 2 * mh[:, 0] * mh[:, 1] * f[:, 3] + mh[:, 1] ** 2 * (1 + f[:, 7]))
        across = across - offset / np.where(np.abs(rate) > 0.05, rate, np.sign(rate + 1e-300) * 0.05)
    rest = eye[[0, 2]] + rest_along[:, None] * e + across[:, None] * mh
    f = sea.fields(rest)
    points = np.stack([rest[:, 0] + f[:, 0], f[:, 1], rest[:, 1] + f[:, 2]], axis=1)
    return points, across


def folded_first_crossing(sea, height_range, eye, dirs, t_near, t_far, reach: float):
    """(t (N,), inf where none; the normal there (N, 3); crossings (N,): how many times the ray
    crosses the surface before t_far; met_first (N,): the distance of the first crossing met in
    rest order, which is the first crossing unless a fold lies in front) for unit rays from
    camera-relative ``eye`` against ``sea`` (a GridSea, or any with its ``fields`` and
    ``finest_texel``) within ``height_range``. ``reach``: how far the surface moves sideways from
    its rest position (the walk starts and ends that much beyond the ray's stretch in the slab)."""
    eye = np.asarray(eye, dtype=np.float64)
    dirs = np.asarray(dirs, dtype=np.float64)
    e, m, w = _frames(dirs)
    low, high = height_range
    across_h = np.linalg.norm(dirs[:, [0, 2]], axis=1)
    with np.errstate(divide="ignore"):
        t_low, t_high = (low - eye[1]) / dirs[:, 1], (high - eye[1]) / dirs[:, 1]
    t0 = np.maximum(np.minimum(t_low, t_high), t_near)
    t1 = np.minimum(np.maximum(t_low, t_high), t_far)
    step = STEP_TEXELS * sea.finest_texel
    result = np.full(len(dirs), np.inf), np.zeros((len(dirs), 3)), np.zeros(len(dirs), int), np.full(len(dirs), np.inf)
    for ray in np.flatnonzero(t0 < t1):
        a0, a1 = t0[ray] * across_h[ray] - reach, t1[ray] * across_h[ray] + reach
        along = np.arange(a0, a1 + step, step)
        ones = np.ones((len(along), 1))
        d, ee, mm, ww = dirs[ray] * ones, e[ray] * ones, m[ray] * ones, w[ray] * ones
        points, across = _on_plane(sea, eye, along, np.zeros(len(along)), ee, mm)
        t = (points - eye) @ dirs[ray]
        side = (points - eye) @ w[ray]  # > 0: the surface above the ray
        valid = (t > t0[ray]) & (t < t1[ray])
        change = np.flatnonzero((np.sign(side[:-1]) != np.sign(side[1:])) & valid[:-1] & valid[1:])
        if not len(change):
            continue
        lo, hi = along[change], along[change + 1]
        c_lo, c_hi = across[change], across[change + 1]
        s_lo = np.sign(side[change])
        k = len(change)
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            p, c_mid = _on_plane(sea, eye, mid, 0.5 * (c_lo + c_hi), ee[:k], mm[:k])
            same = np.sign((p - eye) @ w[ray]) == s_lo
            lo, c_lo = np.where(same, mid, lo), np.where(same, c_mid, c_lo)
            hi, c_hi = np.where(same, hi, mid), np.where(same, c_hi, c_mid)
        p, _ = _on_plane(sea, eye, hi, c_hi, ee[:k], mm[:k])
        hits = (p - eye) @ dirs[ray]
        first = np.argmin(hits)
        rest = eye[[0, 2]] + hi[first] * e[ray] + c_hi[first] * m[ray, [0, 2]]
        result[0][ray], result[1][ray], result[2][ray], result[3][ray] = hits[first], normal(sea, rest), k, hits[0]
    return result
