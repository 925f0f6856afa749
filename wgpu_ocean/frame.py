"""One frame: everything derived from a scene that the passes read, computed once per frame.

The renderer builds a :class:`Frame` (camera, the surface model's float64 state and bounds, the
projected grid's corners or the rows that can see the water, whether the eye is under the water, which sides of the water the scene
objects reach), then hands it to every pass. Everything here is float64 arithmetic on the CPU; only
the packed results (camera-relative matrices, phases reduced modulo 2 pi) reach float32.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .camera import Camera
from .constants import RAY_SLAB_MARGIN
from .shaders import struct_dtype
from .views import View

DITHER_STEPS = 1.0


def sun_direction(hours: float) -> np.ndarray:
    """The original's sun: up from the east (+X) at 6, overhead at 12, down in the west (-X) at 18."""
    theta = hours / 24.0 * 2.0 * math.pi - math.pi / 2.0
    return np.array([math.cos(theta), math.sin(theta), 0.0])


def fog_display_color(scene) -> np.ndarray:
    """Fog RGB (display values) faded with the sun height, and its density."""
    r, g, b, a = scene.fog.color
    fade = min(max(sun_direction(scene.sky.time_of_day)[1], 0.0), 1.0)
    return np.array([r * fade, g * fade, b * fade, a])


@dataclass(frozen=True)
class Frame:
    scene: object  # params.Scene
    camera: Camera
    width: int
    height: int
    view: View
    wireframe: frozenset
    surface_model: object  # the surface model drawing the water (surface/)
    surface: object  # its SurfaceState this frame: float64 twin and bounds
    geometry: str  # how the water's shape is found (water.geometry): "pixel" or "grid"
    corners: np.ndarray | None  # grid: the projected grid's homogeneous corners; None: no water in view (or pixel)
    water_rows: tuple[int, int]  # pixel: the screen rows [first, end) whose view rays can meet the water
    underwater: bool
    has_objects: bool
    objects_above_water: bool
    objects_below_water: bool

    @cached_property
    def uniforms(self) -> np.ndarray:
        """The Frame block of common.wgsl (:func:`frame_uniforms`), worked out once."""
        return frame_uniforms(self)

    @cached_property
    def slab_top(self) -> float:
        """The top of the slab the per-pixel solve searches (ray_surface.wgsl: the surface's highest
        reach and a hair, relative to the eye's height over it), in camera-relative height."""
        low, high = self.surface.height_range
        eye_y = float(self.camera.local_position[1])
        return high + RAY_SLAB_MARGIN * (1.0 + abs(eye_y - 0.5 * (low + high)))

    @cached_property
    def view_key(self) -> bytes:
        """The Frame block as the objects' draws see it: all of it but the water's own bounds, which
        move with the waves while everything else holds still with the camera."""
        u = self.uniforms.copy()
        u["surface_bounds"] = 0.0
        return u.tobytes()


def _mat(m: np.ndarray) -> np.ndarray:
    # WGSL matrices are column-major: memory holds the columns, i.e. the transpose's rows.
    return np.ascontiguousarray(m.T, dtype=np.float32)


def pixel_size(frame: Frame, scale: float = 1.0) -> float:
    """A pixel's size at unit distance in a target ``scale`` of the screen's height (Frame.pixel_angle)."""
    return frame.camera.pixel_angle(frame.height * scale)


def frame_uniforms(frame: Frame) -> np.ndarray:
    """The Frame block of common.wgsl, read by every pass."""
    scene, camera = frame.scene, frame.camera
    u = np.zeros((), dtype=struct_dtype("Frame"))
    vp = camera.view_projection()
    u["view_proj"] = _mat(vp)
    u["inv_view_proj"] = _mat(np.linalg.inv(vp))
    u["inv_eye_view_proj"] = _mat(np.linalg.inv(camera.eye_view_projection()))
    u["yaw_view"] = _mat(camera.yaw_view())
    u["eye"] = (*camera.local_position, 1.0)
    u["sun_dir"] = (*sun_direction(scene.sky.time_of_day), 0.0)
    u["fog_color"] = fog_display_color(scene)
    u["viewport"] = (frame.width, frame.height, 1.0 / frame.width, 1.0 / frame.height)
    u["near"], u["far"] = camera.near, camera.far
    u["fog_near"], u["fog_far"] = scene.fog.near, scene.fog.far
    u["sun_strength"], u["sun_shininess"] = scene.sky.sun_strength, scene.sky.sun_shininess
    u["dither"] = DITHER_STEPS
    u["pixel_angle"] = pixel_size(frame)
    state = frame.surface
    u["surface_bounds"] = (*state.height_range, state.height_slope, state.horizontal_gain)
    return u
