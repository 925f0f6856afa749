"""Float64 references for what the GPU drew: the whole water surface and view rays against it.

waves.displace is the Gerstner sum alone; :class:`SurfaceReference` adds what the water shader
adds (the heightmap bumps, sampled bilinearly with mirrored repeat as the GPU does, and the bounce), camera-relative as the renderer
works, and :func:`first_crossing` finds where view rays first meet it. The stability tests, the
per-pixel solver's tests (ray_surface.wgsl) and the bench's geometric-error sweep compare the GPU's
ray distances with it, in pixels as :func:`pixel_error` defines them.
"""

from __future__ import annotations

import math

import numpy as np

from . import waves as wavemath
from .camera import Camera
from .frame import bounce_offset
from .passes.water import BUMP_UV_PERIOD, bump_heightmap


def pixel_rays(camera: Camera, width: int, height: int, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Unit world directions (N, 3) through pixel coordinates (x right, y down, centres at +0.5)."""
    ndc = np.stack([px / width * 2.0 - 1.0, 1.0 - py / height * 2.0], axis=1)
    return camera.ray_directions(ndc)


# -- float64 reference surface ---------------------------------------------------------------


def _mirrored(index: np.ndarray, size: int) -> np.ndarray:
    """Texel index under mirrored-repeat addressing (the Vulkan rule): 0 .. size-1, then back down."""
    i = index % (2 * size)
    return np.where(i < size, i, 2 * size - 1 - i)


def _bilinear_mirrored(image: np.ndarray, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear sample with mirrored-repeat addressing, texel centres at (i + 0.5) / size, as the
    GPU's bump sampler; and its exact gradient d/d(u, v) (N, 2), constant along each texel edge."""
    rows, columns = image.shape
    x, y = uv[..., 0] * columns - 0.5, uv[..., 1] * rows - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = x - x0, y - y0
    i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
    i0, i1 = _mirrored(i0, columns), _mirrored(i0 + 1, columns)
    j0, j1 = _mirrored(j0, rows), _mirrored(j0 + 1, rows)
    a, b, c, d = image[j0, i0], image[j0, i1], image[j1, i0], image[j1, i1]
    value = (1 - fx) * (1 - fy) * a + fx * (1 - fy) * b + (1 - fx) * fy * c + fx * fy * d
    du = ((1 - fy) * (b - a) + fy * (d - c)) * columns
    dv = ((1 - fx) * (c - a) + fx * (d - b)) * rows
    return value, np.stack([du, dv], axis=-1)


class SurfaceReference:
    """The float64 surface of ``scene`` relative to the render origin of ``camera``."""

    def __init__(self, scene, camera: Camera, heights: np.ndarray | None = None):
        """``heights``: the bump heightmap, if the caller holds it (else it is loaded)."""
        self.scene, self.origin = scene, camera.origin
        if heights is None:
            heights = bump_heightmap()
        self.heights = np.asarray(heights, dtype=np.float64)
        self.bounce = bounce_offset(scene.water, scene.time)
        # Each wave's phase at the render origin, so the sums below see camera-relative positions only.
        self.waves = [w for w in wavemath.prepare(scene.waves) if w.active]
        self.phases = wavemath.phase_offsets(self.waves, scene.time, (self.origin[0], self.origin[2]))
        # The largest slope of the horizontal shift (1 is the looping limit) and of the height over rest positions.
        self.horizontal_gain = sum(w.q * w.amplitude * w.frequency for w in self.waves)
        water = scene.water
        texel_step = max(np.abs(np.diff(self.heights, axis=1)).max(), np.abs(np.diff(self.heights, axis=0)).max())
        bump_slope = 2.0 * water.bump_height * water.bump_scale * texel_step * self.heights.shape[0] * math.sqrt(2.0)
        self.height_slope = sum(w.amplitude * w.frequency for w in self.waves) + bump_slope
        reach = sum(w.amplitude for w in self.waves) + water.bump_height * float(np.abs(2.0 * self.heights - 1.0).max())
        self.height_range = (self.bounce - reach, self.bounce + reach)

    def _bump(self, xz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bump height (N,) at rest positions and its gradient d/d(x, z) (N, 2)."""
        water = self.scene.water
        if water.bump_height == 0.0:
            return np.zeros(len(xz)), np.zeros((len(xz), 2))
        world = xz + self.origin[[0, 2]]
        # The mirrored texture repeats every BUMP_UV_PERIOD / bump_scale units; reducing first keeps
        # float64 exact far out.
        uv = np.mod(water.bump_scale * np.stack([world[:, 0], -world[:, 1]], axis=1), BUMP_UV_PERIOD)
        value, gradient = _bilinear_mirrored(self.heights, uv)
        scale = 2.0 * water.bump_height
        return scale * value - water.bump_height, scale * water.bump_scale * gradient * [1.0, -1.0]

    def bump(self, xz: np.ndarray) -> np.ndarray:
        return self._bump(np.asarray(xz, dtype=np.float64))[0]

    def surface(self, rest_xz) -> tuple[np.ndarray, np.ndarray]:
        """Camera-relative displaced points (N, 3) of rest positions (N, 2) and d(point)/d(rest) (N, 3, 2)."""
        rest_xz = np.asarray(rest_xz, dtype=np.float64)
        p, jacobian = wavemath.gerstner(self.waves, self.phases, rest_xz)
        height, slope = self._bump(rest_xz)
        p[:, 1] += height + self.bounce
        jacobian[:, 1, :] += slope
        return p, jacobian

    def positions(self, rest_xz) -> np.ndarray:
        """Camera-relative displaced points (N, 3) of camera-relative rest positions (N, 2)."""
        return self.surface(rest_xz)[0]

    def rest_under(self, xz: np.ndarray, start: np.ndarray | None = None, iterations: int = 40) -> np.ndarray:
        """The rest positions whose displaced point lies over horizontal positions xz (N, 2):
        Newton's method on the horizontal shift (unique while horizontal_gain < 1)."""
        xz = np.asarray(xz, dtype=np.float64)
        rest = xz.copy() if start is None else np.array(start, dtype=np.float64)
        if not self.waves or not len(xz):
            return rest
        tolerance = 1e-13 * (1.0 + np.abs(xz).max())
        for _ in range(iterations):
            p, jacobian = wavemath.gerstner(self.waves, self.phases, rest)
            miss = p[:, [0, 2]] - xz
            if np.abs(miss).max() <= tolerance:
                break
            j = jacobian[:, [0, 2], :]
            det = j[:, 0, 0] * j[:, 1, 1] - j[:, 0, 1] * j[:, 1, 0]
            newton = np.stack([j[:, 1, 1] * miss[:, 0] - j[:, 0, 1] * miss[:, 1],
                               j[:, 0, 0] * miss[:, 1] - j[:, 1, 0] * miss[:, 0]], axis=1) / np.where(det == 0, 1, det)[:, None]
            # Near a crest at the looping limit the Jacobian is nearly singular: fall back to a fixed-point step.
            rest -= np.where((np.abs(det) > 1e-6)[:, None], newton, miss)
        return rest

    def height_above(self, xz: np.ndarray, iterations: int = 40) -> np.ndarray:
        """Surface height over horizontal positions xz (the horizontal shift inverted)."""
        return self.positions(self.rest_under(xz, iterations=iterations))[:, 1]

    def normals(self, rest_xz) -> np.ndarray:
        """Upward unit normals (N, 3) of the surface at rest positions."""
        jacobian = self.surface(rest_xz)[1]
        n = np.cross(jacobian[:, :, 1], jacobian[:, :, 0])
        return n / np.linalg.norm(n, axis=1, keepdims=True)


# Below this many world units a step is not shortened further (relative to the distance): a crossing
# closer than that to a tangency is a sliver of the water thinner than 1e-13 of the distance.
MIN_STEP = 1e-8
# With the waves at the looping limit the height field's slope has no bound: step this fraction
# of the shortest wavelength and of a bump texel instead (horizontally).
LOOPING_STEP = 1.0 / 16.0
BISECTIONS = 64
SLAB_MARGIN = 1e-9


def first_crossing(reference: SurfaceReference, eye, dirs, t_near: float = 0.0,
                   t_far: float = 1e7) -> tuple[np.ndarray, np.ndarray]:
    """Distance along each unit ray (N, 3) from ``eye`` to its first crossing of the surface in
    (t_near, t_far), inf where none, and the rest position there (N, 2; nan where none).

    Only the part of the ray inside the surface's height range is searched. The march is
    conservative: from a point at vertical distance f from the surface, the next |f| / L along
    the ray cannot reach it, L being the largest rate at which the ray can approach it (the
    ray's climb plus its horizontal speed times the surface's slope bound), so no crossing is
    stepped over, however thin; the crossing found is then bisected to float64 precision.
    """
    eye = np.asarray(eye, dtype=np.float64)
    dirs = np.asarray(dirs, dtype=np.float64)
    n = len(dirs)
    # A hair thicker than the surface's range, so flat water is a slab too.
    margin = SLAB_MARGIN * (1.0 + abs(eye[1] - reference.bounce))
    lo, hi = reference.height_range[0] - margin, reference.height_range[1] + margin
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lo, t_hi = (lo - eye[1]) / dirs[:, 1], (hi - eye[1]) / dirs[:, 1]
    level = dirs[:, 1] == 0.0
    inside = (lo <= eye[1]) & (eye[1] <= hi)
    t0 = np.where(level, t_near if inside else np.inf, np.maximum(np.minimum(t_lo, t_hi), t_near))
    t1 = np.where(level, t_far if inside else -np.inf, np.minimum(np.maximum(t_lo, t_hi), t_far))
    horizontal = np.linalg.norm(dirs[:, [0, 2]], axis=1)
    looping = reference.horizontal_gain >= 1.0
    if looping:
        texel = 1.0 / (reference.heights.shape[0] * max(reference.scene.water.bump_scale, 1e-12))
        shortest = min([2 * math.pi / w.frequency for w in reference.waves] + [texel])
        fixed_step = LOOPING_STEP * shortest / np.maximum(horizontal, 1e-12)
    else:
        approach = np.abs(dirs[:, 1]) + horizontal * reference.height_slope / (1.0 - reference.horizontal_gain)

    def side(d, t, rest_guess):
        p = eye[None] + t[:, None] * d
        rest = reference.rest_under(p[:, [0, 2]], rest_guess)
        return p[:, 1] - reference.positions(rest)[:, 1], rest

    hit_t, hit_rest = np.full(n, np.inf), np.full((n, 2), np.nan)
    todo = np.flatnonzero(t0 < t1)
    dirs_now = dirs[todo]
    t = t0[todo]
    f, rest = side(dirs_now, t, None)
    on_surface = f == 0.0
    hit_t[todo[on_surface]], hit_rest[todo[on_surface]] = t[on_surface], rest[on_surface]
    start = np.sign(f)
    while len(todo):
        step = fixed_step[todo] if looping else np.abs(f) / approach[todo]
        t_next = np.minimum(t + np.maximum(step, MIN_STEP * (1.0 + t)), t1[todo])
        f_next, rest_next = side(dirs_now, t_next, rest + (t_next - t)[:, None] * dirs_now[:, [0, 2]])
        crossed = (np.sign(f_next) != start) & ~on_surface
        if crossed.any():
            b, r = _bisect(reference, eye, dirs_now[crossed], t[crossed], t_next[crossed], start[crossed], rest_next[crossed])
            hit_t[todo[crossed]], hit_rest[todo[crossed]] = b, r
        keep = ~(crossed | on_surface | (t_next >= t1[todo]))
        todo, dirs_now = todo[keep], dirs_now[keep]
        t, f, rest, start, on_surface = t_next[keep], f_next[keep], rest_next[keep], start[keep], on_surface[keep]
    return hit_t, hit_rest


def _bisect(reference, eye, dirs, a, b, start, rest):
    """Shrink [a, b] (a on the ``start`` side, b past it) to float64 precision: (b, the rest position there)."""
    for _ in range(BISECTIONS):
        m = 0.5 * (a + b)
        p = eye[None] + m[:, None] * dirs
        rest_m = reference.rest_under(p[:, [0, 2]], rest)
        same = np.sign(p[:, 1] - reference.positions(rest_m)[:, 1]) == start
        a, b = np.where(same, m, a), np.where(same, b, m)
        rest = rest_m
    p = eye[None] + b[:, None] * dirs
    return b, reference.rest_under(p[:, [0, 2]], rest)


def pixel_error(reference: SurfaceReference, eye, dirs, t_exact, t_measured, pixel_angle: float) -> np.ndarray:
    """The error of a ray distance in pixels: |t_measured - t_exact| turned into an offset along
    the surface normal at the exact hit (times |d.n|), seen on screen (times the sine of the
    angle between ray and normal) over the pixel footprint at that distance."""
    eye = np.asarray(eye, dtype=np.float64)
    points = eye[None] + t_exact[:, None] * dirs
    rest = reference.rest_under(points[:, [0, 2]])
    cos = np.abs(np.sum(reference.normals(rest) * dirs, axis=1))
    return np.abs(t_measured - t_exact) * cos * np.sqrt(np.maximum(1.0 - cos**2, 0.0)) / (t_exact * pixel_angle)


def pixel_angle(camera: Camera, height: int) -> float:
    return math.radians(camera.fov) / height
