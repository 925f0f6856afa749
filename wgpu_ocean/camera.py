"""The yaw/pitch camera of the original, with WebGPU's [0, 1] depth.

Rendering is camera-relative: world positions are shifted by ``origin`` = (camera x, 0, camera z)
in float64 on the CPU before anything reaches the GPU, so a camera at x = 1e6 loses no float32
precision and the water plane stays at y = 0.

Depth is reversed-Z with an infinite far plane: ndc z = near / distance. With a float32 depth
target this keeps about 7 significant digits of *relative* depth at every distance, so depth
deltas near the horizon stay precise; ``far`` only sets the fog distances, as in the original.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pyrr

WORLD_UP = np.array([0.0, 1.0, 0.0])


def forward_vector(yaw_deg: float, pitch_deg: float) -> np.ndarray:
    yaw, pitch = math.radians(yaw_deg), math.radians(pitch_deg)
    return np.array([math.cos(yaw) * math.cos(pitch), math.sin(pitch), math.sin(yaw) * math.cos(pitch)])


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray = WORLD_UP) -> np.ndarray:
    """World-to-view matrix (column vectors, right-handed, looking down -Z)."""
    # pyrr builds row-vector matrices; transpose to the column-vector convention used here.
    return pyrr.matrix44.create_look_at(eye, target, up, dtype=np.float64).T


def reversed_z_projection(fov_y_deg: float, aspect: float, near: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    return np.array(
        [
            [f / aspect, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0],
            [0.0, 0.0, 0.0, near],
            [0.0, 0.0, -1.0, 0.0],
        ]
    )


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float]
    yaw: float
    pitch: float
    fov: float
    aspect: float
    near: float
    far: float

    @classmethod
    def from_params(cls, params, aspect: float) -> "Camera":
        return cls(tuple(map(float, params.position)), params.yaw, params.pitch, params.fov, aspect, params.near, params.far)

    @property
    def forward(self) -> np.ndarray:
        return forward_vector(self.yaw, self.pitch)

    @property
    def origin(self) -> np.ndarray:
        """The render origin: the camera's x and z on the water plane."""
        return np.array([self.position[0], 0.0, self.position[2]])

    @property
    def local_position(self) -> np.ndarray:
        """The camera position relative to :attr:`origin`."""
        return np.array([0.0, self.position[1], 0.0])

    def view(self) -> np.ndarray:
        eye = self.local_position
        return look_at(eye, eye + self.forward)

    def projection(self) -> np.ndarray:
        return reversed_z_projection(self.fov, self.aspect, self.near)

    def view_projection(self) -> np.ndarray:
        return self.projection() @ self.view()

    def eye_view_projection(self) -> np.ndarray:
        """The view projection with the eye at the origin: maps points relative to the eye, so view
        rays read from its inverse keep their precision however high the eye is."""
        return self.projection() @ look_at(np.zeros(3), self.forward)

    def yaw_view(self) -> np.ndarray:
        """Rotation into a view space that turns with the yaw only (pitch ignored)."""
        flat = forward_vector(self.yaw, 0.0)
        return look_at(np.zeros(3), flat)

    def pixel_angle(self, height: float) -> float:
        """World size of a pixel at unit distance, at the centre of a ``height``-pixel-high view."""
        return 2.0 * math.tan(math.radians(self.fov) / 2.0) / height

    def horizon_row(self, height: int) -> float:
        """Where level rays cross a ``height``-pixel-high screen, in pixel rows from the top: with no
        roll the horizon is a row, the same in every column."""
        ndc = -math.tan(math.radians(self.pitch)) / math.tan(math.radians(self.fov) / 2.0)
        return (1.0 - ndc) / 2.0 * height

    def rows_meeting_slab(self, height: int, low: float, high: float) -> tuple[int, int]:
        """The rows [first, end) of a ``height``-pixel-high screen whose view rays can meet the slab
        ``low`` <= y <= ``high``: below the horizon seen from above it, above it seen from below,
        all from inside (a row of margin either way). With no roll, whether a view ray rises or
        falls depends on its row alone."""
        eye_y = self.position[1]
        if low <= eye_y <= high:
            return 0, height
        horizon = self.horizon_row(height)
        if eye_y > high:
            return int(min(max(math.floor(horizon) - 1, 0), height)), height
        return 0, int(min(max(math.ceil(horizon) + 1, 0), height))

    def ray_directions(self, ndc_xy: np.ndarray) -> np.ndarray:
        """Unit world directions of the view rays through NDC points (N, 2)."""
        t = math.tan(math.radians(self.fov) / 2.0)
        f = self.forward
        right = np.cross(f, WORLD_UP)
        right /= np.linalg.norm(right)
        up = np.cross(right, f)
        d = f[None] + ndc_xy[:, :1] * t * self.aspect * right[None] + ndc_xy[:, 1:2] * t * up[None]
        return d / np.linalg.norm(d, axis=1, keepdims=True)
