"""Scene meshes: the procedural terrain and OBJ objects, as float64 geometry plus a placement.

A mesh's world position is ``anchor + scale * local``. The local vertices and normals are uploaded
once; the placement (anchor minus the camera origin, in float64, then the scale) travels in a small
per-frame uniform, so moving the camera, an object, or changing the terrain's height or size
re-uploads nothing. The GPU side lives in passes/objects.py.

Winding: triangles are counter-clockwise seen from outside (from +Y for the terrain); a placement
whose scale mirrors the mesh (negative determinant) gets its index order reversed, so culling
back faces stays right.
"""

from __future__ import annotations

import collections
import os
import stat
from dataclasses import dataclass

import numpy as np

from . import assets
from .floating import float_pose
from .obj import ObjError, read_obj
from .params import ParamError
from .vertex_order import grid_cells, grid_stride

TERRAIN_KEY = "terrain"
OBJ_KEY = "obj"
MAX_OBJ_BYTES = 2**30  # about 20 million triangles; a larger file (or a device such as /dev/zero) is refused
SPARE_MESHES = 4  # meshes kept besides the scene's, so switching back (a seed, a file) is free
# The heightfield's levels of detail: every k-th vertex each way, drawn from the same vertices (an
# index buffer a level); a level is kept while it has at least MIN_LEVEL_CELLS cells a side.
LEVEL_STEPS = (1, 2, 4, 8)
MIN_LEVEL_CELLS = 16


@dataclass(frozen=True)
class Geometry:
    """Local vertices (float64), unit normals and uint32 triangle indices of one mesh."""

    positions: np.ndarray  # (n, 3) float64
    normals: np.ndarray  # (n, 3) float64
    indices: np.ndarray  # (m * 3,) uint32, counter-clockwise from outside
    y_extent: tuple[float, float]  # local y range of the drawn vertices (padding excluded)
    # Coarser ways to draw it (heightfields): (step, indices, largest local height error), finest first.
    levels: tuple = ()

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) local corner of the drawn vertices' box (a heightfield's padding is at the origin)."""
        return self.positions.min(axis=0), self.positions.max(axis=0)

    def vertex_data(self) -> np.ndarray:
        """Interleaved float32 (position, normal) rows, as the objects pass reads them."""
        return np.ascontiguousarray(np.hstack([self.positions, self.normals]), dtype=np.float32)


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


@dataclass(frozen=True)
class Placement:
    """Where a mesh is drawn: ``key`` names its geometry, the rest is per-frame uniform data.
    World positions are ``anchor + rotation @ (scale * local)``."""

    key: tuple
    anchor: tuple[float, float, float]
    scale: tuple[float, float, float]
    color: tuple[float, float, float] | None  # display values; None: terrain colours
    y_range: tuple[float, float]  # world y extent, for deciding which local passes run
    rotation: tuple = IDENTITY  # rows of a 3x3 rotation: a floating object's pitch and roll


def heightfield_geometry(heights: np.ndarray) -> Geometry:
    """A unit-square grid (x, z in [-0.5, 0.5]) with y = heights; row = z, column = x.

    Vertex rows are padded to vertex_order.grid_stride (the padding is never drawn)."""
    n = heights.shape[0]
    stride = grid_stride(n)
    h = heights.astype(np.float64)
    c = np.linspace(-0.5, 0.5, n)
    x, z = np.meshgrid(c, c)
    positions = np.stack([x, h, z], axis=-1)
    # Local normals of the unit-square field; scaled placements renormalise them in the shader.
    dhdx = np.gradient(h, c, axis=1)
    dhdz = np.gradient(h, c, axis=0)
    normals = np.stack([-dhdx, np.ones_like(h), -dhdz], axis=-1)
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    padding = ((0, 0), (0, stride - n), (0, 0))
    positions = np.pad(positions, padding).reshape(-1, 3)
    normals = np.pad(normals, padding, constant_values=0.0).reshape(-1, 3)
    levels = tuple((step, level_indices(n, stride, step), level_error(h, step)) for step in LEVEL_STEPS
                   if (n - 1) % step == 0 and (n - 1) // step >= MIN_LEVEL_CELLS)
    return Geometry(positions, normals, levels[0][1], (float(h.min()), float(h.max())), levels)


def level_indices(n: int, stride: int, step: int) -> np.ndarray:
    """Triangles of an n x n heightfield (rows ``stride`` ids apart) drawn through every ``step``-th
    vertex: the cells of the coarse grid, in the vertex-cache order of vertex_order.grid_cells."""
    m = (n - 1) // step + 1
    coarse = grid_cells(m, m).astype(np.int64)
    ids = (coarse // m) * step * stride + (coarse % m) * step
    a, b, c0, d = ids.T.astype(np.uint32)  # corners (x0, z0), (x1, z0), (x0, z1), (x1, z1)
    return np.stack([a, c0, b, b, c0, d], axis=1).ravel()


def level_error(h: np.ndarray, step: int) -> float:
    """The largest height difference between the heightfield and its triangles through every
    ``step``-th vertex (split as level_indices splits them: the diagonal from (x1, z0) to (x0, z1))."""
    if step == 1:
        return 0.0
    n = h.shape[0]
    i = np.arange(n)
    cell, f = np.minimum(i // step, (n - 1) // step - 1), (i - np.minimum(i // step, (n - 1) // step - 1) * step) / step
    r, c = np.meshgrid(cell, cell, indexing="ij")
    v, u = np.meshgrid(f, f, indexing="ij")  # v along rows (z), u along columns (x)
    corner = lambda dr, dc: h[(r + dr) * step, (c + dc) * step]  # noqa: E731
    a, b, c0, d = corner(0, 0), corner(0, 1), corner(1, 0), corner(1, 1)
    lower = u + v <= 1.0
    plane = np.where(lower, a + u * (b - a) + v * (c0 - a), d + (1 - u) * (c0 - d) + (1 - v) * (b - d))
    return float(np.abs(plane - h).max())


def terrain_geometry(seed: int, resolution: int) -> Geometry:
    return heightfield_geometry(assets.asset("terrain", resolution=resolution, seed=seed))


def terrain_key(terrain) -> tuple:
    return (TERRAIN_KEY, terrain.seed, terrain.resolution)


def placement(key, anchor, scale, color, cache: "GeometryCache", where: str = "object") -> Placement:
    """A mesh drawn at anchor + scale * local; its world y range (for the local passes) from the geometry."""
    lo, hi = cache.geometry(key, where).y_extent
    ys = (anchor[1] + scale[1] * lo, anchor[1] + scale[1] * hi)
    return Placement(key, tuple(anchor), tuple(scale), None if color is None else tuple(color), (min(ys), max(ys)))


def floating_placement(key, obj, cache: "GeometryCache", surface, origin: np.ndarray, where: str) -> Placement:
    """An object riding the water (floating.py): its footprint is its mesh's xz box, scaled; the
    pose moves and tilts it about its anchor; its y range is that of its tilted box."""
    lo, hi = cache.geometry(key, where).bounds
    scale = np.asarray(obj.scale, dtype=np.float64)
    centre = 0.5 * (lo + hi) * scale
    half = 0.5 * np.abs((hi - lo) * scale)
    anchor = np.asarray(obj.position, dtype=np.float64)
    footprint = anchor[[0, 2]] + centre[[0, 2]] - origin[[0, 2]]
    pose = float_pose(surface, footprint, half[[0, 2]], obj.mass, obj.damping)
    anchor = anchor + pose.offset
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) * scale
    ys = anchor[1] + corners @ pose.rotation[1]
    return Placement(key, tuple(anchor), tuple(obj.scale), tuple(obj.color), (float(ys.min()), float(ys.max())),
                     tuple(map(tuple, pose.rotation)))


def obj_key(path: str, mirrored: bool, where: str) -> tuple:
    """The geometry key of an OBJ file as it is now: a changed file (time or size) is read again."""
    try:
        info = os.stat(path)
    except OSError as e:
        raise ParamError(f"{where} = {path!r}: cannot read OBJ file: {e.strerror or e}") from e
    if not stat.S_ISREG(info.st_mode):
        raise ParamError(f"{where} = {path!r}: not a regular file: allowed an OBJ file")
    if info.st_size > MAX_OBJ_BYTES:
        raise ParamError(f"{where} = {path!r}: {info.st_size:,} bytes is too large: allowed up to {MAX_OBJ_BYTES:,}")
    return (OBJ_KEY, path, info.st_mtime_ns, info.st_size, mirrored)


def load_obj(path: str, where: str = "object") -> Geometry:
    """Triangles and normals of an OBJ file (obj.py: trimesh); a missing or malformed file is a one-line ParamError."""
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_OBJ_BYTES + 1)
    except OSError as e:
        raise ParamError(f"{where} = {path!r}: cannot read OBJ file: {e.strerror or e}") from e
    try:
        positions, normals, triangles = read_obj(data)
    except ObjError as e:
        raise ParamError(f"{where} = {path!r}: malformed OBJ file ({e})") from e
    return Geometry(positions, normals, triangles.astype(np.uint32).ravel(),
                    (float(positions[:, 1].min()), float(positions[:, 1].max())))


class LruCache:
    """Values by key, made on first use; besides the keys in use, at most ``spare`` are kept (the
    least recently used go first), so a long session over many seeds or files stays bounded."""

    def __init__(self, spare: int):
        self.spare = spare
        self._items: collections.OrderedDict = collections.OrderedDict()

    def get(self, key, make):
        if key in self._items:
            self._items.move_to_end(key)
        else:
            self._items[key] = make()
        return self._items[key]

    def trim(self, in_use) -> None:
        """Drop the least recently used entries not in ``in_use`` beyond ``spare``."""
        idle = [key for key in self._items if key not in in_use]
        for key in idle[:max(0, len(idle) - self.spare)]:
            del self._items[key]

    def __len__(self) -> int:
        return len(self._items)


class GeometryCache(LruCache):
    """Geometry by placement key: the terrain built, each OBJ file read, once while it is cached."""

    def __init__(self, spare: int = SPARE_MESHES):
        super().__init__(spare)

    def geometry(self, key: tuple, where: str = "object") -> Geometry:
        if key[0] == TERRAIN_KEY:
            return self.get(key, lambda: terrain_geometry(key[1], key[2]))
        if key[-1]:  # mirrored: the file's geometry with its winding reversed
            return self.get(key, lambda: reversed_winding(self.geometry((*key[:-1], False), where)))
        return self.get(key, lambda: load_obj(key[1], where))

    def trim(self, in_use) -> None:
        # A mirrored mesh is made from the file's own geometry: that stays while the mirror is in use.
        super().trim(set(in_use) | {(*key[:-1], False) for key in in_use if key[0] == OBJ_KEY})


def reversed_winding(geometry: Geometry) -> Geometry:
    return Geometry(geometry.positions, geometry.normals, geometry.indices.reshape(-1, 3)[:, ::-1].ravel().copy(),
                    geometry.y_extent, tuple((step, indices.reshape(-1, 3)[:, ::-1].ravel().copy(), error)
                                             for step, indices, error in geometry.levels))


def scene_placements(scene, cache: GeometryCache, surface=None, origin=None) -> list[Placement]:
    """Every mesh the scene draws, terrain first; loads OBJ files on first sight (ParamError if bad).
    Floating objects ride ``surface`` (the frame's SurfaceState, relative to ``origin``; without
    one they stand where they are placed).

    The terrain's heightfield (heights about -0.35 at the seabed border to 1.0) is scaled to
    terrain.size by terrain.height and centred at terrain.center, so its peak stands terrain.height
    above the water and its border lies below it. Colour None: terrain colours by height and slope.
    """
    placements = []
    terrain = scene.terrain
    if terrain.enabled and terrain.height > 0:
        placements.append(placement(terrain_key(terrain), (terrain.center[0], 0.0, terrain.center[1]),
                                    (terrain.size, terrain.height, terrain.size), None, cache))
    for i, obj in enumerate(scene.objects):
        where = f"objects.{i}.path"
        key = obj_key(obj.path, bool(np.prod(obj.scale) < 0), where)
        if obj.float and surface is not None:
            placements.append(floating_placement(key, obj, cache, surface, origin, where))
        else:
            placements.append(placement(key, obj.position, obj.scale, obj.color, cache, where))
    return placements
