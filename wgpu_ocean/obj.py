"""Wavefront OBJ reading: triangles and vertex normals, vectorised with numpy (linear in the file).

What is read: ``v x y z`` (a fourth w or trailing colour values are ignored), ``vn x y z`` and
``f`` with ``v``, ``v/vt``, ``v/vt/vn`` or ``v//vn`` corners, 1-based or negative (relative)
indices, polygons split into fans; ``#`` comments; a trailing backslash continues a line; a UTF-8
byte-order mark. Everything else (``vt``, groups, objects, smoothing groups, materials, lines,
points) is skipped, and names and comments are never decoded, so any text encoding is fine.

Normals: where a corner names one it is used (hard edges stay hard); elsewhere the vertex normal
is the area-weighted sum of the normals of the triangles around the position. Each distinct
(position, normal) pair becomes one vertex.

Errors are :class:`ObjError`, one line naming the line of the file: a face index 0 or past the
statements read by then, a face with fewer than three corners, a field that does not parse, a
coordinate that is not finite or overflows float32 (the GPU's type), no faces at all.

Statements are gathered with one regular-expression scan per keyword and parsed as whole numpy
arrays; a Python loop per line took seconds per hundred thousand lines. Line numbers are worked
out only for an error or for relative indices, from the byte offsets of the statements.
"""

from __future__ import annotations

import re

import numpy as np

FLOAT32_MAX = float(np.finfo(np.float32).max)
UTF8_BOM = b"\xef\xbb\xbf"
_COMMENT = re.compile(rb"#[^\r\n]*")
KEYWORDS = (b"v", b"vn", b"f")


class ObjError(ValueError):
    """A malformed OBJ file; its str is one line."""


class _Statements:
    """The ``keyword`` lines of a file: their fields, flat, and which statement each field is in."""

    def __init__(self, data: bytes, keyword: bytes):
        self.data, self.pattern = data, re.compile(rb"^[ \t]*" + keyword + rb"[ \t]+([^\r\n]*)", re.M)
        payloads = self.pattern.findall(data)
        self.count = len(payloads)
        self.fields_per_statement = np.fromiter(map(len, map(bytes.split, payloads)), np.int64, self.count)
        text = b" ".join(payloads)
        self.has_slash = b"/" in text
        self.fields = np.array(text.split(), dtype=bytes)
        self.statement = np.repeat(np.arange(self.count), self.fields_per_statement)
        self._offsets = None

    def offsets(self) -> np.ndarray:
        """Byte offset of each statement in the file (for line numbers and relative indices)."""
        if self._offsets is None:
            self._offsets = np.fromiter((m.start() for m in self.pattern.finditer(self.data)), np.int64, self.count)
        return self._offsets

    def line(self, statement: int) -> int:
        return self.data.count(b"\n", 0, int(self.offsets()[statement])) + 1

    def first_three(self, what: str) -> np.ndarray:
        """(n, 3) float64 from the first three fields of each statement."""
        count = self.fields_per_statement
        if (count < 3).any():
            i = int(np.argmax(count < 3))
            raise ObjError(f"line {self.line(i)}: {what} needs 3 numbers, got {count[i]}")
        first = np.cumsum(count) - count
        picked = self.fields[(first[:, None] + np.arange(3)).ravel()]
        try:
            values = picked.astype(np.float64).reshape(-1, 3)
        except ValueError:
            bad = next(i for i, text in enumerate(picked) if not _is_number(text))
            raise ObjError(f"line {self.line(bad // 3)}: {what} coordinate "
                           f"{picked[bad].decode(errors='replace')!r} is not a number") from None
        bad = ~(np.abs(values) <= FLOAT32_MAX).all(axis=1)  # NaN compares false: caught too
        if bad.any():
            i = int(np.argmax(bad))
            raise ObjError(f"line {self.line(i)}: {what} {tuple(values[i])} is not finite in float32 "
                           f"(allowed magnitudes up to {FLOAT32_MAX:.3g})")
        return values


def _is_number(text: bytes) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _indices(fields: np.ndarray, faces: _Statements, face_of: np.ndarray, targets: _Statements,
             what: str) -> np.ndarray:
    """0-based indices into ``targets`` from OBJ's 1-based or negative (relative) ones; -1 where empty."""
    empty = fields == b""
    try:
        raw = np.where(empty, b"0", fields).astype(np.int64)
    except (ValueError, OverflowError):
        bad = next(i for i, text in enumerate(fields) if text and not text.lstrip(b"-").isdigit())
        raise ObjError(f"line {faces.line(face_of[bad])}: face {what} index "
                       f"{fields[bad].decode(errors='replace')!r} is not an integer") from None
    zero = (raw == 0) & ~empty
    if zero.any():
        raise ObjError(f"line {faces.line(face_of[np.argmax(zero)])}: face {what} index 0 is not allowed "
                       "(OBJ counts from 1, or back from -1)")
    if (raw < 0).any():  # relative: counted back from the statements read before this face
        before = np.searchsorted(targets.offsets(), faces.offsets()[face_of])
    else:
        before = np.full(len(raw), targets.count)
    index = np.where(raw > 0, raw - 1, before + raw)
    bad = ~empty & ((index < 0) | (index >= before))
    if bad.any():
        i = int(np.argmax(bad))
        raise ObjError(f"line {faces.line(face_of[i])}: face {what} index {raw[i]} is out of range: "
                       f"{before[i]} {what}s by then")
    return np.where(empty, -1, index)


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (unit; +Y where no triangle with area touches a vertex)."""
    p0, p1, p2 = (positions[triangles[:, k]] for k in range(3))
    face = np.cross(p1 - p0, p2 - p0)  # length: twice the triangle's area
    corners = triangles.T.ravel()  # every triangle's normal goes to each of its three corners
    normals = np.stack([np.bincount(corners, weights=np.tile(face[:, axis], 3), minlength=len(positions))
                        for axis in range(3)], axis=1)
    return _unit(normals, np.array([0.0, 1.0, 0.0]))


def _unit(vectors: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(vectors, axis=1, keepdims=True)
    return np.where(length > 0, vectors / np.where(length > 0, length, 1.0), fallback)


def parse_obj(data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (n, 3) float64, unit normals (n, 3) float64, triangles (m, 3) int64) of an OBJ file."""
    if data.startswith(UTF8_BOM):
        data = data[len(UTF8_BOM):]
    if b"#" in data:
        data = _COMMENT.sub(b"", data)
    data = data.replace(b"\\\r\n", b" ").replace(b"\\\n", b" ")  # continued lines (later line numbers shift)
    vertices, normals_in, faces = (_Statements(data, keyword) for keyword in KEYWORDS)
    if faces.count == 0:
        raise ObjError("no faces found (no 'f' lines)")
    corners_per_face = faces.fields_per_statement
    if (corners_per_face < 3).any():
        i = int(np.argmax(corners_per_face < 3))
        raise ObjError(f"line {faces.line(i)}: a face needs at least 3 corners, got {corners_per_face[i]}")
    positions = vertices.first_three("vertex")
    file_normals = normals_in.first_three("normal") if normals_in.count else np.zeros((0, 3))

    # A corner is v, v/vt, v/vt/vn or v//vn.
    vertex_field = faces.fields
    if faces.has_slash:
        vertex_field, _, rest = np.moveaxis(np.char.partition(faces.fields, b"/"), -1, 0)
        normal_field = np.char.partition(rest, b"/")[..., 2]
    if (vertex_field == b"").any():
        raise ObjError(f"line {faces.line(faces.statement[np.argmax(vertex_field == b'')])}: "
                       "a face corner has no vertex index")
    v_index = _indices(vertex_field, faces, faces.statement, vertices, "vertex")
    vn_index = np.full(len(v_index), -1)
    if faces.has_slash:
        vn_index = _indices(normal_field, faces, faces.statement, normals_in, "normal")

    # Fans: corner 0 of each face with its corners (k, k + 1).
    first = np.cumsum(corners_per_face) - corners_per_face
    fans = corners_per_face - 2
    fan_face = np.repeat(np.arange(faces.count), fans)
    k = np.arange(fans.sum()) - np.repeat(np.cumsum(fans) - fans, fans) + 1
    corner_triangles = np.stack([first[fan_face], first[fan_face] + k, first[fan_face] + k + 1], axis=1)

    # One vertex per distinct (position, normal) pair; area-weighted normals where the file gives none.
    span = len(file_normals) + 1
    pairs, vertex_of_corner = np.unique(v_index * span + (vn_index + 1), return_inverse=True)
    vertex_position, vertex_normal = pairs // span, pairs % span - 1
    normals = vertex_normals(positions, v_index[corner_triangles])[vertex_position]
    if len(file_normals):
        given = file_normals[np.maximum(vertex_normal, 0)]
        use = (vertex_normal >= 0)[:, None] & (np.linalg.norm(given, axis=1, keepdims=True) > 0)
        normals = np.where(use, _unit(given, np.zeros(3)), normals)
    return positions[vertex_position], normals, vertex_of_corner.reshape(-1)[corner_triangles]
