"""Float64 references for what the GPU drew: the whole water surface and view rays against it.

waves.displace is the Gerstner sum alone; :class:`SurfaceReference` adds what the water shader
adds (the heightmap bumps, sampled bilinearly with mirrored repeat as the GPU does, and the bounce), camera-relative as the renderer
works, and :func:`ray_surface_distance` ray-marches it along view rays. The stability tests and
the bench's geometric-error sweep compare the rendered depth (Renderer.read_depth) with it.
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


def _bilinear_mirrored(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear sample with mirrored-repeat addressing, texel centres at (i + 0.5) / size, as the GPU's bump sampler."""
    rows, columns = image.shape
    x, y = uv[..., 0] * columns - 0.5, uv[..., 1] * rows - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = x - x0, y - y0
    i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
    i0, i1 = _mirrored(i0, columns), _mirrored(i0 + 1, columns)
    j0, j1 = _mirrored(j0, rows), _mirrored(j0 + 1, rows)
    return ((1 - fx) * (1 - fy) * image[j0, i0] + fx * (1 - fy) * image[j0, i1]
            + (1 - fx) * fy * image[j1, i0] + fx * fy * image[j1, i1])


class SurfaceReference:
    """The float64 surface of ``scene`` relative to the render origin of ``camera``."""

    def __init__(self, scene, camera: Camera, heights: np.ndarray | None = None):
        """``heights``: the bump heightmap, if the caller holds it (else it is loaded)."""
        self.scene, self.origin = scene, camera.origin
        if heights is None:
            heights = bump_heightmap()
        self.heights = np.asarray(heights, dtype=np.float64)
        self.bounce = bounce_offset(scene.water, scene.time)
        self.horizontal_gain = sum(w.q * w.amplitude * w.frequency for w in wavemath.prepare(scene.waves))

    def bump(self, xz: np.ndarray) -> np.ndarray:
        water = self.scene.water
        if water.bump_height == 0.0:
            return np.zeros(len(xz))
        world = xz + self.origin[[0, 2]]
        # The mirrored texture repeats every BUMP_UV_PERIOD / bump_scale units; reducing first keeps
        # float64 exact far out.
        uv = np.mod(water.bump_scale * np.stack([world[:, 0], -world[:, 1]], axis=1), BUMP_UV_PERIOD)
        return water.bump_height * (_bilinear_mirrored(self.heights, uv) * 2.0 - 1.0)

    def positions(self, rest_xz) -> np.ndarray:
        """Camera-relative displaced points (N, 3) of camera-relative rest positions (N, 2)."""
        rest_xz = np.asarray(rest_xz, dtype=np.float64)
        p = wavemath.displace(self.scene.waves, rest_xz + self.origin[[0, 2]], self.scene.time)
        p[:, 0] -= self.origin[0]
        p[:, 2] -= self.origin[2]
        p[:, 1] += self.bump(rest_xz) + self.bounce
        return p

    def height_above(self, xz: np.ndarray, iterations: int = 40) -> np.ndarray:
        """Surface height over horizontal positions xz: invert the horizontal Gerstner shift by fixed point."""
        rest = xz.copy()
        for _ in range(iterations if self.horizontal_gain > 0.0 else 1):
            p = self.positions(rest)
            rest = rest + (xz - p[:, [0, 2]])
        return self.positions(rest)[:, 1]


def ray_surface_distance(reference: SurfaceReference, eye: np.ndarray, dirs: np.ndarray, bound: float,
                         step: float = 0.05, max_steps: int = 2000) -> np.ndarray:
    """Distance along each unit ray (N, 3) from ``eye`` to the first surface crossing; inf where none.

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
