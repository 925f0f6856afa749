"""Cube-map geometry: which direction each texel of a cube face looks along.

Faces are in the WebGPU/Vulkan cube-map convention, in the order +X, -X, +Y, -Y, +Z, -Z, row 0 =
the top row of a face image (first in memory). The GPU sky pass renders each face with the same
formula, so texel (f, j, i) here is texel (f, j, i) there.
"""

from __future__ import annotations

import numpy as np

# Per face, in the order +X, -X, +Y, -Y, +Z, -Z: the major axis and its sign, then which
# axis (and sign) the face's u (columns, "sc") and v (rows, "tc") run along. This is the
# Vulkan spec's cube-map face selection table, e.g. +X: direction (1, -v, -u), so u runs
# along -z and v along -y. It is used both ways: texel -> direction and direction -> texel.
FACES = (
    # (major axis, sign, (u axis, u sign), (v axis, v sign))
    (0, +1.0, (2, -1.0), (1, -1.0)),  # +X: ( 1, -v, -u)
    (0, -1.0, (2, +1.0), (1, -1.0)),  # -X: (-1, -v,  u)
    (1, +1.0, (0, +1.0), (2, +1.0)),  # +Y: ( u,  1,  v)
    (1, -1.0, (0, +1.0), (2, -1.0)),  # -Y: ( u, -1, -v)
    (2, +1.0, (0, +1.0), (1, -1.0)),  # +Z: ( u, -v,  1)
    (2, -1.0, (0, -1.0), (1, -1.0)),  # -Z: (-u, -v, -1)
)


def cube_face_directions(size: int) -> np.ndarray:
    """Unit direction of every texel centre: shape (6, size, size, 3) float64.

    Entry [f, j, i] is face f (+X, -X, +Y, -Y, +Z, -Z), row j (0 = top row of the face
    image), column i, with u = 2(i + 0.5)/size - 1 and v = 2(j + 0.5)/size - 1, mapped by
    the Vulkan/WebGPU table (+X: (1, -v, -u), -X: (-1, -v, u), +Y: (u, 1, v),
    -Y: (u, -1, -v), +Z: (u, -v, 1), -Z: (-u, -v, -1)) and normalised. The GPU sky pass
    renders each face with the same formula, so texel (f, j, i) here is texel (f, j, i) there.
    """
    c = (2.0 * (np.arange(size) + 0.5)) / size - 1.0
    v, u = np.meshgrid(c, c, indexing="ij")  # v varies along rows j, u along columns i
    dirs = np.zeros((6, size, size, 3))
    for f, (axis, sign, (ua, us), (va, vs)) in enumerate(FACES):
        dirs[f, ..., axis] = sign
        dirs[f, ..., ua] = us * u
        dirs[f, ..., va] = vs * v
    x, y, z = dirs[..., 0], dirs[..., 1], dirs[..., 2]
    return dirs / np.sqrt(x * x + y * y + z * z)[..., None]
