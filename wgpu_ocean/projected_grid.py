"""The projected grid (Johanson 2004): four homogeneous corners of the visible water, in float64.

Each frame the camera frustum (exact: the original padded it by 1.2, which put a third of the rows
off screen) is intersected with the slab |y| <= bound that the displaced surface can occupy, and
widened by the surface's horizontal reach: a Gerstner wave moves rest points sideways by up to
Q A, so the rest point drawn at a visible spot can lie that far outside the frustum (at the edges
of a narrow view, a gap otherwise). A "projector" camera, like the viewer but
lifted at least bound + 1 above the plane and aimed down at it, parametrises the plane: the
intersection points, flattened to y = 0 and seen through the projector, give an x/y range, and
the unit square's corners mapped through that range back onto y = 0 are the grid's corners.

The corners are kept homogeneous (x, 0, z, w): interpolating them bilinearly and dividing by w
in the vertex shader reproduces the projector's perspective, so grid lines are dense near the
viewer and sparse at the horizon. All coordinates are camera-relative (see camera.py).
"""

from __future__ import annotations

import math

import numpy as np

from .camera import WORLD_UP, Camera, look_at, reversed_z_projection

FRUSTUM_PADDING = 1.0
MIN_FORWARD_Y = 0.001
# The grid reaches out until the water strip left below the horizon is under this many pixels.
HORIZON_GAP_PIXELS = 0.25

_CUBE_EDGES = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]


def grid_far(camera: Camera, bound: float, viewport_height: int) -> float:
    """Distance at which a plane point lies less than HORIZON_GAP_PIXELS above the true horizon."""
    pixel_angle = math.radians(camera.fov) / max(viewport_height, 1)
    height = max(abs(camera.position[1]), bound + 1.0)
    return max(camera.far, height / math.tan(HORIZON_GAP_PIXELS * pixel_angle))


def frustum_corners(camera: Camera, far: float) -> np.ndarray:
    """The 8 padded frustum corners (camera-relative), index bits: x sign, y sign, near/far."""
    f = camera.forward
    right = np.cross(f, WORLD_UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, f)
    ty = math.tan(math.radians(camera.fov) / 2.0) * FRUSTUM_PADDING
    tx = ty * camera.aspect
    eye = camera.local_position
    corners = []
    for d in (camera.near, far):
        for sy in (-1.0, 1.0):
            for sx in (-1.0, 1.0):
                corners.append(eye + d * (f + sx * tx * right + sy * ty * up))
    return np.array(corners)


def slab_points(corners: np.ndarray, bound: float, horizontal: float = 0.0) -> np.ndarray:
    """Frustum corners inside |y| <= bound and frustum edges crossing y = +-bound, flattened to y = 0,
    each widened to the corners of a square of half-side ``horizontal`` (which holds its disc)."""
    points = [c for c in corners if abs(c[1]) <= bound]
    for i, j in _CUBE_EDGES:
        a, b = corners[i], corners[j]
        dy = b[1] - a[1]
        if dy == 0.0:
            continue
        for plane in (bound, -bound):
            t = (plane - a[1]) / dy
            if 0.0 <= t <= 1.0:
                points.append(a + t * (b - a))
    if not points:
        return np.empty((0, 3))
    points = np.array(points)
    points[:, 1] = 0.0
    if horizontal > 0.0:
        square = np.array([[-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0]]) * horizontal
        points = (points[:, None, :] + square[None]).reshape(-1, 3)
    return points


def projector_matrix(camera: Camera, bound: float) -> np.ndarray:
    """View-projection of the projector: above the plane (mirrored if the eye is under it), aimed down."""
    eye = camera.local_position.copy()
    forward = camera.forward.copy()
    if eye[1] < 0.0:
        eye[1], forward[1] = -eye[1], -forward[1]
    # Only the angle to the plane matters for the aim: a camera looking up aims as if mirrored.
    fy = max(abs(forward[1]), MIN_FORWARD_Y)
    flat = np.array([forward[0], 0.0, forward[2]])
    plane_hit = eye * [1, 0, 1] + flat * (eye[1] / fy)
    ahead = eye * [1, 0, 1] + flat
    aim = ahead + (plane_hit - ahead) * fy
    eye[1] = max(eye[1], bound + 1.0)
    view = look_at(eye, aim)
    return reversed_z_projection(camera.fov, camera.aspect, camera.near) @ view


def grid_corners(camera: Camera, bound: float, viewport_height: int, horizontal: float = 0.0) -> np.ndarray | None:
    """Homogeneous camera-relative corners (4, 4) for (u, v) = (0,0), (1,0), (0,1), (1,1); None if no water is in view.

    ``bound`` is the surface's vertical reach (waves.displacement_bound), ``horizontal`` its
    sideways reach (waves.horizontal_bound).
    """
    points = slab_points(frustum_corners(camera, grid_far(camera, bound, viewport_height)), bound, horizontal)
    if len(points) == 0:
        return None
    m = projector_matrix(camera, bound)
    clip = np.c_[points, np.ones(len(points))] @ m.T
    if np.any(clip[:, 3] <= 0.0):
        # Points behind the projector would fold the grid; keep those in front.
        clip = clip[clip[:, 3] > 0.0]
        if len(clip) == 0:
            return None
    ndc = clip[:, :2] / clip[:, 3:4]
    (x0, y0), (x1, y1) = ndc.min(axis=0), ndc.max(axis=0)
    inverse = np.linalg.inv(m)
    corners = []
    for v in (0.0, 1.0):
        for u in (0.0, 1.0):
            x, y = x0 + u * (x1 - x0), y0 + v * (y1 - y0)
            near = inverse @ np.array([x, y, 1.0, 1.0])
            mid = inverse @ np.array([x, y, 0.5, 1.0])
            t = near[1] / (near[1] - mid[1])
            corners.append(near + t * (mid - near))
    corners = np.array(corners)
    corners[:, 1] = 0.0
    if corners[0, 3] < 0.0:
        corners = -corners
    return corners


def plane_uv(corners: np.ndarray, xz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Grid coordinates (N, 2) of camera-relative plane points (N, 2), and the homogeneous w there.

    The corners are the projector's image of a rectangle, so the vertex shader's bilinear map of them
    is a homography (corner 3 = corners 1 + 2 - 0); this inverts it.
    """
    c = corners[:, [0, 2, 3]]
    h = np.stack([c[1] - c[0], c[2] - c[0], c[0]], axis=1)  # columns: du, dv, origin
    q = np.linalg.solve(h, np.c_[xz, np.ones(len(xz))].T).T  # (u, v, 1) * s
    return q[:, :2] / q[:, 2:3], 1.0 / q[:, 2]
