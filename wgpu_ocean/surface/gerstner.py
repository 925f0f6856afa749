"""The original's water: up to four Gerstner waves, the heightmap bumps and the vertical bounce.

GPU half: ``gerstner_surface.wgsl`` (the chunk), the bump heightmap texture and its sampler, the
``GerstnerSurface`` uniform block. CPU half: :class:`GerstnerState`, the same surface in float64
(gerstner_waves.py's Gerstner sum, the bumps sampled bilinearly with mirrored repeat as the GPU samples them,
the bounce), camera-relative as the renderer works.

What the shader is given is prepared here so that float32 never sees a large argument: each wave's
phase at the render origin is reduced modulo 2 pi in float64 (waves.phase_offsets), and so is the
bump texture's uv at the origin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import wgpu

from .. import assets
from . import gerstner_waves as wavemath
from ..bindings import Bindings, sampler, texture, uniform
from ..camera import Camera
from ..shaders import struct_dtype
from .component import SurfaceComponent

CHUNK = "gerstner_surface.wgsl"
# The original sampled its 2-D textures with mirrored repeat: the bump noise tiles as tile, mirror
# image, tile..., so its uv period is 2 (the origin's uv and the float64 twin reduce uv modulo this).
BUMP_ADDRESS_MODE = "mirror-repeat"
BUMP_UV_PERIOD = 2.0
BINDINGS = Bindings(uniform("surface", "GerstnerSurface"), sampler("bump_sampler"), texture("heightmap"))
# Bump heights averaged over a floating object's footprint: this many points a side.
FOOTPRINT_SAMPLES = 9


def bump_heightmap() -> np.ndarray:
    return assets.asset("noise")


def bounce_offset(water, t: float) -> float:
    """Vertical bounce at time t: the phase advances by t / period from its set value."""
    phase = water.bounce_phase + (t / water.bounce_period if water.bounce_period > 0 else 0.0)
    return water.bounce_amplitude * math.sin(2.0 * math.pi * math.fmod(phase, 1.0))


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


@dataclass(frozen=True)
class BumpMap:
    """The bump heightmap in float64 and what the bounds need of it, worked out once (a frame's
    state would otherwise scan its 512 x 512 texels again: a few ms of every frame's CPU time)."""

    heights: np.ndarray
    texel_step: float  # the largest height step between neighbouring texels
    reach: float  # the largest |2 h - 1|: how far a bump reaches from the mean, per unit bump_height

    @classmethod
    def of(cls, heights: np.ndarray) -> "BumpMap":
        h = np.asarray(heights, dtype=np.float64)
        step = max(np.abs(np.diff(h, axis=1)).max(), np.abs(np.diff(h, axis=0)).max())
        return cls(h, float(step), float(np.abs(2.0 * h - 1.0).max()))


class GerstnerState:
    """The float64 surface of ``scene`` at its time, relative to the render origin of ``camera``."""

    def __init__(self, scene, camera: Camera, bump: BumpMap | None = None):
        """``bump``: the bump heightmap, if the caller holds it (else it is loaded)."""
        self.scene, self.origin = scene, camera.origin
        bump = bump or BumpMap.of(bump_heightmap())
        self.heights = bump.heights
        self.waves = wavemath.prepare(scene.waves)
        self.bounce = bounce_offset(scene.water, scene.time)
        # Each wave's phase at the render origin: the sums below see camera-relative positions only.
        self.phases = wavemath.phase_offsets(self.waves, scene.time, (self.origin[0], self.origin[2]))
        active = [w for w in self.waves if w.active]
        water = scene.water
        # The slab |y| <= vertical holds every displaced point; a rest point moves at most
        # horizontal sideways (sum of Q_i A_i with the uploaded Q_i).
        self.vertical = sum(w.amplitude for w in scene.waves) + water.bump_height + water.bounce_amplitude
        self.horizontal = sum(w.q * w.amplitude for w in self.waves)
        # The largest slope of the horizontal shift over rest positions (1: the looping limit) and
        # of the height (the waves' A w, the bilinear bumps' steepest texel step along a diagonal).
        self.horizontal_gain = sum(w.q * w.amplitude * w.frequency for w in active)
        bump_slope = 2.0 * water.bump_height * water.bump_scale * bump.texel_step * self.heights.shape[0] * math.sqrt(2.0)
        self.height_slope = sum(w.amplitude * w.frequency for w in active) + bump_slope
        reach = sum(w.amplitude for w in active) + water.bump_height * bump.reach
        self.height_range = (self.bounce - reach, self.bounce + reach)

    @property
    def active_waves(self) -> int:
        """The waves the shaders loop over: the active ones, packed first by uniforms()."""
        return sum(w.active for w in self.waves)

    def _bump(self, xz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bump height (N,) at camera-relative rest positions and its gradient d/d(x, z) (N, 2)."""
        water = self.scene.water
        if water.bump_height == 0.0:
            return np.zeros(len(xz)), np.zeros((len(xz), 2))
        world = xz + self.origin[[0, 2]]
        # Reducing the uv by its period first keeps float64 exact far out.
        uv = np.mod(water.bump_scale * np.stack([world[:, 0], -world[:, 1]], axis=1), BUMP_UV_PERIOD)
        value, gradient = _bilinear_mirrored(self.heights, uv)
        scale = 2.0 * water.bump_height
        return scale * value - water.bump_height, scale * water.bump_scale * gradient * [1.0, -1.0]

    def bump(self, xz: np.ndarray) -> np.ndarray:
        return self._bump(np.asarray(xz, dtype=np.float64))[0]

    def surface(self, rest_xz) -> tuple[np.ndarray, np.ndarray]:
        """Camera-relative displaced points (N, 3) of rest positions (N, 2) and their exact
        tangents d(point)/d(rest x, rest z) (N, 3, 2): what the shader's surface_probe returns."""
        rest_xz = np.asarray(rest_xz, dtype=np.float64)
        p, jacobian = wavemath.gerstner(self.waves, self.phases, rest_xz)
        height, slope = self._bump(rest_xz)
        p[:, 1] += height + self.bounce
        jacobian[:, 1, :] += slope
        return p, jacobian

    def positions(self, rest_xz) -> np.ndarray:
        """Camera-relative displaced points (N, 3) of camera-relative rest positions (N, 2)."""
        return self.surface(rest_xz)[0]

    def normals(self, rest_xz) -> np.ndarray:
        """Upward unit normals (N, 3) of the surface at rest positions, exact (nothing faded)."""
        jacobian = self.surface(rest_xz)[1]
        n = np.cross(jacobian[:, :, 1], jacobian[:, :, 0])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    def rest_under(self, xz: np.ndarray, start: np.ndarray | None = None, iterations: int = 40) -> np.ndarray:
        """The rest positions whose displaced point lies over horizontal positions xz (N, 2):
        Newton's method on the horizontal shift from ``start`` (else xz; unique while
        horizontal_gain < 1)."""
        xz = np.atleast_2d(np.asarray(xz, dtype=np.float64))
        rest = xz.copy() if start is None else np.array(start, dtype=np.float64)
        if self.horizontal == 0.0 or not len(xz):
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
            # Near a crest at the looping limit the Jacobian is nearly singular: a fixed-point step there.
            rest -= np.where((np.abs(det) > 1e-6)[:, None], newton, miss)
        return rest

    def height_above(self, xz: np.ndarray, iterations: int = 40) -> np.ndarray:
        """Surface height over horizontal positions xz (the horizontal shift inverted)."""
        return self.positions(self.rest_under(xz, iterations=iterations))[:, 1]

    def footprint_fields(self, rest_xz, half_size, transfer=None) -> np.ndarray:
        """(8,) the fields (spectrum.FIELDS) averaged over the rectangle ``rest_xz`` +- ``half_size``,
        each oscillation e^{i nu t} multiplied by ``transfer(nu)`` first (None: as it is). Each wave
        oscillates at its phase speed, the bounce at its period; the bumps stand still (nu = 0)."""
        centre = np.asarray(rest_xz, dtype=np.float64).reshape(2)
        a, b = np.asarray(half_size, dtype=np.float64)
        values, frequencies = [], []
        for w, phase in zip(self.waves, self.phases):
            if not w.active:
                continue
            (dx, dz), k, qa, amp = w.direction, w.frequency, w.q * w.amplitude, w.amplitude
            # The mean of e^{i theta} over the rectangle: its value at the centre times the sincs.
            e = np.exp(1j * (k * (dx * centre[0] + dz * centre[1]) + phase)) * np.sinc(k * dx * a / np.pi) * np.sinc(k * dz * b / np.pi)
            values.append(e * np.array([qa * dx, -1j * amp, qa * dz, 1j * qa * k * dx * dz,
                                        amp * k * dx, amp * k * dz, 1j * qa * k * dx * dx, 1j * qa * k * dz * dz]))
            frequencies.append(w.speed)
        grid = (np.stack(np.meshgrid(np.linspace(-a, a, FOOTPRINT_SAMPLES), np.linspace(-b, b, FOOTPRINT_SAMPLES)), -1)
                .reshape(-1, 2) + centre)
        height, slope = self._bump(grid)
        slope = slope.mean(axis=0)
        values.append(np.array([0.0, height.mean(), 0.0, 0.0, slope[0], slope[1], 0.0, 0.0], dtype=complex))
        frequencies.append(0.0)
        water = self.scene.water
        if water.bounce_period > 0.0:
            cycles = math.fmod(water.bounce_phase + self.scene.time / water.bounce_period, 1.0)
            bounce = -1j * water.bounce_amplitude * np.exp(2j * math.pi * cycles)
            frequencies.append(2.0 * math.pi / water.bounce_period)
        else:
            bounce = self.bounce
            frequencies.append(0.0)
        values.append(np.array([0.0, bounce, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], dtype=complex))
        gains = np.ones(len(frequencies)) if transfer is None else transfer(np.array(frequencies))
        return (gains[:, None] * np.array(values)).sum(axis=0).real

    def uniforms(self) -> np.ndarray:
        """The GerstnerSurface block: active waves first, phases and the bump uv at the origin reduced."""
        u = np.zeros((), dtype=struct_dtype("GerstnerSurface", CHUNK))
        # Inactive waves are left out of the shaders' loops: a zero-amplitude wave costs nothing.
        active = [(w, p) for w, p in zip(self.waves, self.phases) if w.active]
        for i, (w, phase) in enumerate(active):
            u["wave_a"][i] = (w.direction[0], w.direction[1], w.amplitude, w.frequency)
            u["wave_b"][i] = (w.q, phase, 0.0, 0.0)
        water = self.scene.water
        origin_uv = np.mod(water.bump_scale * np.array([self.origin[0], -self.origin[2]]), BUMP_UV_PERIOD)
        u["bump"] = (origin_uv[0], origin_uv[1], water.bump_scale, water.bump_height)
        u["bounce"] = self.bounce
        return u


class GerstnerSurface:
    """The GPU half: the heightmap, its sampler and the uniform buffer the chunk reads."""

    name = "gerstner"
    chunk = CHUNK
    chunk_defines: dict = {}  # its chunk fills no placeholders of its own
    bindings = BINDINGS
    has_whitecaps = False  # its chunk's surface_whitecaps is 0

    def __init__(self, ctx):
        device = self.device = ctx.device
        self.bump = BumpMap.of(bump_heightmap())  # float64 once, for the twin
        self.heights = self.bump.heights
        self.sampler = device.create_sampler(mag_filter="linear", min_filter="linear",
                                             address_mode_u=BUMP_ADDRESS_MODE, address_mode_v=BUMP_ADDRESS_MODE)
        self.heightmap = _upload_heightmap(ctx, self.heights)
        self.buffer = device.create_buffer(size=struct_dtype("GerstnerSurface", CHUNK).itemsize,
                                           usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def prepare(self, scene, camera: Camera, pixel_angle: float | None = None) -> GerstnerState:
        """The frame's state (``pixel_angle``: unused, every wave is drawn)."""
        return GerstnerState(scene, camera, self.bump)

    def upload(self, state: GerstnerState) -> None:
        self.device.queue.write_buffer(self.buffer, 0, state.uniforms().tobytes())

    def resources(self) -> dict:
        return {"surface": self.buffer, "bump_sampler": self.sampler, "heightmap": self.heightmap}

    def constants(self, state: GerstnerState) -> dict:
        return {"wave_count": state.active_waves}


def _upload_heightmap(ctx, heights):
    """The bump heightmap, float32 where the adapter can filter it, else float16."""
    if ctx.has("float32-filterable"):
        fmt, data = wgpu.TextureFormat.r32float, heights.astype(np.float32)
    else:
        fmt, data = wgpu.TextureFormat.r16float, heights.astype(np.float16)
    rows, columns = heights.shape
    texture_ = ctx.device.create_texture(label="bump heightmap", size=(columns, rows, 1), format=fmt,
                                         usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    ctx.device.queue.write_texture({"texture": texture_}, np.ascontiguousarray(data),
                                   {"bytes_per_row": columns * data.itemsize}, (columns, rows, 1))
    return texture_.create_view()


COMPONENT = SurfaceComponent(GerstnerSurface.name, sections=("waves",), model=GerstnerSurface, twin=GerstnerState)
