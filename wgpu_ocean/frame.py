"""Per-frame state: the uniform blocks, packed once per frame from the scene and the camera.

Everything here is float64 arithmetic on the CPU; only the results (camera-relative matrices,
phases reduced modulo 2 pi) reach float32 on the GPU.
"""

from __future__ import annotations

import math

import numpy as np

from . import waves as wavemath
from .camera import Camera
from .passes.water import BUMP_UV_PERIOD
from .shaders import struct_dtype

# The original's tint colours (display values, as every colour the shaders see).
DEEP_TINT = (0.0, 0.341, 0.482)
SHALLOW_TINT = (0.3, 0.941, 0.903)
DITHER_STEPS = 1.0


def sun_direction(hours: float) -> np.ndarray:
    theta = hours / 24.0 * 2.0 * math.pi - math.pi / 2.0
    return np.array([math.cos(theta), math.sin(theta), 0.0])


def fog_display_color(scene) -> np.ndarray:
    """Fog RGB (display values) faded with the sun height, and its density."""
    r, g, b, a = scene.fog.color
    fade = min(max(sun_direction(scene.sky.time_of_day)[1], 0.0), 1.0)
    return np.array([r * fade, g * fade, b * fade, a])


def _mat(m: np.ndarray) -> np.ndarray:
    # WGSL matrices are column-major: memory holds the columns, i.e. the transpose's rows.
    return np.ascontiguousarray(m.T, dtype=np.float32)


def frame_uniforms(scene, camera: Camera, width: int, height: int) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("Frame"))
    vp = camera.view_projection()
    u["view_proj"] = _mat(vp)
    u["inv_view_proj"] = _mat(np.linalg.inv(vp))
    u["yaw_view"] = _mat(camera.yaw_view())
    u["eye"] = (*camera.local_position, 1.0)
    u["sun_dir"] = (*sun_direction(scene.sky.time_of_day), 0.0)
    fog = fog_display_color(scene)
    u["fog_color"] = fog
    u["viewport"] = (width, height, 1.0 / width, 1.0 / height)
    u["near"], u["far"] = camera.near, camera.far
    u["fog_near"], u["fog_far"] = scene.fog.near, scene.fog.far
    u["sun_strength"], u["sun_shininess"] = scene.sky.sun_strength, scene.sky.sun_shininess
    u["dither"] = DITHER_STEPS
    u["pixel_angle"] = 2.0 * math.tan(math.radians(camera.fov) / 2.0) / height
    return u


def sky_uniforms(scene, face: int, face_size: int) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("SkyLayers"))
    sky = scene.sky
    u["sun_dir"] = (*sun_direction(sky.time_of_day), 0.0)
    u["fog_color"] = fog_display_color(scene)
    u["cloud_proportion"], u["overcast"] = sky.cloud_proportion, sky.overcast
    u["horizon_darkness"] = sky.sun_horizon_darkness
    u["sun_shininess"], u["sun_strength"] = sky.sun_shininess, sky.sun_strength
    u["face"], u["face_size"] = face, face_size
    return u


def bounce_offset(water, t: float) -> float:
    """Vertical bounce at time t: the phase advances by t / period from its set value."""
    phase = water.bounce_phase + (t / water.bounce_period if water.bounce_period > 0 else 0.0)
    return water.bounce_amplitude * math.sin(2.0 * math.pi * math.fmod(phase, 1.0))


# What the composite writes for the water in each view mode (the VIEW_* constants of common.wgsl).
WATER_VIEWS = {"normals": 1, "fresnel": 2, "alpha": 3}


def wave_count(scene) -> int:
    """The waves the shaders loop over (the ``wave_count`` pipeline constant of surface.wgsl):
    the active ones, packed first by water_uniforms."""
    return sum(w.active for w in wavemath.prepare(scene.waves))


def water_uniforms(scene, camera: Camera, corners: np.ndarray | None, grid_n: int, view: str = "final",
                   underwater: bool = False) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("Water"))
    u["view"] = WATER_VIEWS.get(view, 0)
    u["vertex_normals"] = int(scene.water.vertex_normals)
    u["underwater"], u["visibility"] = int(underwater), scene.water.visibility
    if corners is not None:
        u["corners"] = corners
    prepared = wavemath.prepare(scene.waves)
    origin = camera.origin
    phases = wavemath.phase_offsets(prepared, scene.time, (origin[0], origin[2]))
    # Inactive waves are left out of the shaders' loops (see wave_count): a zero-amplitude wave costs nothing.
    active = [(w, p) for w, p in zip(prepared, phases) if w.active]
    for i, (w, phase) in enumerate(active):
        u["wave_a"][i] = (w.direction[0], w.direction[1], w.amplitude, w.frequency)
        u["wave_b"][i] = (w.q, phase, 0.0, 0.0)
    water = scene.water
    # The mirrored heightmap repeats every BUMP_UV_PERIOD in uv, so the origin's uv is reduced in float64.
    origin_uv = np.mod(water.bump_scale * np.array([origin[0], -origin[2]]), BUMP_UV_PERIOD)
    u["bump"] = (origin_uv[0], origin_uv[1], water.bump_scale, water.bump_height)
    u["deep_color"] = (*DEEP_TINT, 1.0)
    u["shallow_color"] = (*SHALLOW_TINT, 1.0)
    u["bounce"] = bounce_offset(water, scene.time)
    u["clarity"], u["tint_depth"], u["soft_edge_depth"] = water.clarity, water.tint_depth, water.soft_edge_depth
    u["grid_n"] = grid_n
    return u
