"""The viewer's camera controls and its clock.

Controls (the original's keys, made smooth): W/S forward/back along the view direction, A/D
left/right, E/Q up/down, at ``CameraController.speed`` units per second while held (Shift:
``fast_factor`` times faster); left-drag rotates by 0.5 degree per pixel; the scroll wheel changes
the vertical fov by 10 degrees a notch, clamped to 15..105; Esc or closing the window quits (the
window maps the events onto these methods). Movement is scaled by the frame time, so the speed is
per second at any frame rate; the step is capped at ``MAX_STEP`` so a stall (or a minimised window)
is not a jump.

Clock: interactively, and for a ``--script`` without ``dt``, real time: a script's times are seconds
(of the scene's time, which advances with the clock), however fast the frames are drawn. A script
with ``dt``, and ``--frames`` without a script, step the clock by ``dt`` a frame (default 1/60), so
a run gives the same frames on any machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..camera import WORLD_UP, forward_vector
from ..params import MAX_CAMERA_COORDINATE, CameraParams

DEFAULT_STEP = 1.0 / 60.0
# Seconds; longer frame intervals (stalls, a minimised window) count as this. Above the frame time
# of a slow adapter (lavapipe at 1280x720: about 0.5 s), or a capped step would slow the camera there.
MAX_STEP = 1.0
DRAG_DEGREES_PER_PIXEL = 0.5
FOV_DEGREES_PER_NOTCH = 10.0


@dataclass(frozen=True)
class CameraController:
    """Pure camera controls: each method maps CameraParams (and input) to new CameraParams."""

    speed: float = 3.0  # units per second; the original moved 0.1 a key event at ~30 key repeats a second
    fast_factor: float = 5.0  # while Shift is held

    MOVES = {"w": (1, 0, 0), "s": (-1, 0, 0), "d": (0, 1, 0), "a": (0, -1, 0), "e": (0, 0, 1), "q": (0, 0, -1)}

    def update(self, camera: CameraParams, dt: float, keys_held, fast: bool = False) -> CameraParams:
        """Move for ``dt`` seconds with ``keys_held`` (lower-case key names)."""
        forward = forward_vector(camera.yaw, camera.pitch)
        right = np.cross(forward, WORLD_UP)
        right /= np.linalg.norm(right)
        step = np.zeros(3)
        for key in keys_held:
            f, r, u = self.MOVES.get(key, (0, 0, 0))
            step += f * forward + r * right + u * WORLD_UP
        if not step.any():
            return camera
        distance = self.speed * (self.fast_factor if fast else 1.0) * dt
        position = np.asarray(camera.position, dtype=np.float64) + distance * step
        # Kept inside the parameter's range, so the scene stays valid (and saves) however far one flies.
        position = np.clip(position, -MAX_CAMERA_COORDINATE, MAX_CAMERA_COORDINATE)
        return replace(camera, position=tuple(float(c) for c in position))

    def drag(self, camera: CameraParams, dx: float, dy: float) -> CameraParams:
        """Rotate for a pointer move of (dx, dy) pixels, y down: right turns right, up looks up."""
        yaw = math.fmod(camera.yaw + DRAG_DEGREES_PER_PIXEL * dx, 360.0)
        pitch = min(max(camera.pitch - DRAG_DEGREES_PER_PIXEL * dy, -89.0), 89.0)
        return replace(camera, yaw=yaw, pitch=pitch)

    def scroll(self, camera: CameraParams, notches: float) -> CameraParams:
        """Change the fov; positive notches (wheel down) widen it."""
        return replace(camera, fov=min(max(camera.fov + FOV_DEGREES_PER_NOTCH * notches, 15.0), 105.0))
