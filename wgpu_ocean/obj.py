"""Wavefront OBJ meshes: read by trimesh, then checked for what trimesh lets through.

trimesh parses the file (polygons, ``v/vt/vn`` corners, relative indices, any text encoding through
charset-normalizer) and gives the vertex normals: the file's own where it has them, else the
triangles' normals summed at each vertex (fast with scipy's sparse matrices; without scipy it falls
back to a loop that is quadratic in the mesh size, hence the declared dependency).

What trimesh accepts silently and the renderer must not: a face index 0 (OBJ counts from 1, or back
from -1; trimesh reads 0 as the last vertex and drops a corner), coordinates that overflow float32
(the GPU's type: they would draw as infinities), and a file without triangles. Each is an
:class:`ObjError`, one line.
"""

from __future__ import annotations

import io
import re

import numpy as np

FLOAT32_MAX = float(np.finfo(np.float32).max)
# A face line holding a corner index (vertex, texture or normal) written as 0.
_ZERO_INDEX = re.compile(rb"^[ \t]*f[ \t][^\r\n#]*?(?<=[ \t/])[+-]?0+(?=[/ \t\r\n#]|$)", re.M)


class ObjError(ValueError):
    """A malformed OBJ file; its str is one line."""


def read_obj(data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (n, 3) float64, unit vertex normals (n, 3) float64, triangles (m, 3) int64) of an OBJ file."""
    import trimesh

    zero = _ZERO_INDEX.search(data)
    if zero:
        line = data.count(b"\n", 0, zero.start()) + 1
        raise ObjError(f"line {line}: a face index 0 is not allowed (OBJ counts from 1, or back from -1)")
    try:
        mesh = trimesh.load(io.BytesIO(data), file_type="obj", force="mesh", process=False)
    except Exception as error:  # trimesh raises whatever its parser meets on a broken file
        raise ObjError(f"{type(error).__name__}: {error}") from error
    positions = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    triangles = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if len(triangles) == 0 or len(positions) == 0:
        raise ObjError("no triangles found")
    overflow = ~(np.abs(positions) <= FLOAT32_MAX).all(axis=1)  # NaN compares false: caught too
    if overflow.any():
        raise ObjError(f"vertex {tuple(positions[np.argmax(overflow)])} is not finite in float32 "
                       f"(allowed magnitudes up to {FLOAT32_MAX:.3g})")
    if triangles.min() < 0 or triangles.max() >= len(positions):
        raise ObjError("a face names a vertex the file does not have")
    return positions, np.asarray(mesh.vertex_normals, dtype=np.float64), triangles
