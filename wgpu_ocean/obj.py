"""Mesh files (Wavefront OBJ, glTF 2.0 as .glb or .gltf): read by trimesh (the meshes extra), then
checked for what trimesh lets through.

trimesh parses the file (polygons, ``v/vt/vn`` corners, relative indices, any text encoding through
charset-normalizer) and gives the vertex normals: the file's own where it has them, else the
triangles' normals summed at each vertex (fast with scipy's sparse matrices; without scipy it falls
back to a loop that is quadratic in the mesh size, hence the declared dependency).

What trimesh accepts silently and the renderer must not: a face index 0 (OBJ counts from 1, or back
from -1; trimesh reads 0 as the last vertex and drops a corner), coordinates that overflow float32
(the GPU's type: they would draw as infinities), and a file without triangles. Each is an
:class:`ObjError`, one line. A glTF file's scene is flattened into one mesh, its nodes' transforms
applied (glTF is +Y up, as the renderer); a ``.gltf`` reads its buffers from beside it.
"""

from __future__ import annotations

import io
import os
import re

import numpy as np

from .extras import require

FLOAT32_MAX = float(np.finfo(np.float32).max)
# A face line holding a corner index (vertex, texture or normal) written as 0.
_ZERO_INDEX = re.compile(rb"^[ \t]*f[ \t][^\r\n#]*?(?<=[ \t/])[+-]?0+(?=[/ \t\r\n#]|$)", re.M)


class ObjError(ValueError):
    """A malformed OBJ file; its str is one line."""


# File name ending -> trimesh's file type.
MESH_TYPES = {".obj": "obj", ".glb": "glb", ".gltf": "gltf"}


def mesh_type(path: str) -> str:
    """trimesh's file type for a mesh file, or an ObjError naming the endings allowed."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in MESH_TYPES:
        raise ObjError(f"{suffix or 'no ending'} is not a mesh file type: allowed {', '.join(MESH_TYPES)}")
    return MESH_TYPES[suffix]


def read_obj(data: bytes, file_type: str = "obj", folder: str | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (n, 3) float64, unit vertex normals (n, 3) float64, triangles (m, 3) int64) of a mesh
    file's bytes; ``folder``: where a .gltf's buffers are."""
    trimesh = require("meshes", "trimesh", "scipy")

    zero = _ZERO_INDEX.search(data) if file_type == "obj" else None
    if zero:
        line = data.count(b"\n", 0, zero.start()) + 1
        raise ObjError(f"line {line}: a face index 0 is not allowed (OBJ counts from 1, or back from -1)")
    resolver = trimesh.resolvers.FilePathResolver(folder) if folder and file_type == "gltf" else None
    try:
        mesh = trimesh.load(io.BytesIO(data), file_type=file_type, force="mesh", process=False, resolver=resolver)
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
