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
import dataclasses
import os
import stat
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import assets
from .floating import float_pose
from .obj import ObjError, mesh_type, read_obj
from .params import ParamError
from .vertex_order import grid_stride

TERRAIN_KEY = "terrain"
OBJ_KEY = "obj"
MAX_OBJ_BYTES = 2**30  # about 20 million triangles; a larger file (or a device such as /dev/zero) is refused
SPARE_MESHES = 4  # meshes kept besides the scene's, so switching back (a seed, a file) is free
# The heightfield's levels of detail: every k-th vertex each way, drawn from the same vertices (an
# index buffer a level).
LEVEL_STEPS = (1, 2, 4, 8)
# The heightfield is drawn in square tiles of this many cells a side (the last row and column of
# tiles take what is left), so that each pass draws only the tiles it can see, on its side of the
# water, each at the level its distance allows (passes/objects.py). A tile keeps every vertex of its
# border at every level (border cells are fans around their centre vertex), so neighbours drawn at
# different levels meet without cracks. 33 vertices a row: two rows fit lavapipe's vertex cache.
TILE_CELLS = 32
# The heightfield's occluders (occlusion.py): blocks of this many cells a side, each with its lowest
# vertex.
BLOCK_CELLS = 16


@dataclass(frozen=True)
class Geometry:
    """Local vertices (float64), unit normals and uint32 triangle indices of one mesh."""

    positions: np.ndarray  # (n, 3) float64
    normals: np.ndarray  # (n, 3) float64
    indices: np.ndarray  # (m * 3,) uint32, counter-clockwise from outside
    y_extent: tuple[float, float]  # local y range of the drawn vertices (padding excluded)
    # The ways to draw it, finest first (a mesh from a file: one level of one tile).
    levels: tuple = ()  # of Level
    # (tiles, 2, 3): each tile's local box (lowest, highest corner); a mesh from a file is one tile.
    tiles: np.ndarray | None = None
    # Heightfields: (blocks, 2, 3) local boxes of BLOCK_CELLS-cell blocks (the lowest corner's y
    # their lowest vertex), and the highest point of the border, for occlusion.hidden_tiles.
    blocks: np.ndarray | None = None
    rim: float = 0.0

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) local corner of the drawn vertices' box (a heightfield's padding is at the origin)."""
        return self.positions.min(axis=0), self.positions.max(axis=0)

    @cached_property
    def tile_corners(self) -> np.ndarray:
        """(tiles, 8, 3): each tile's box corners, local."""
        lo, hi = self.tiles[:, 0], self.tiles[:, 1]
        return np.stack([np.where(np.array(bits, dtype=bool), hi, lo) for bits in np.ndindex(2, 2, 2)], axis=1)

    def vertex_data(self) -> np.ndarray:
        """Interleaved float32 (position, normal) rows, as the objects pass reads them."""
        return np.ascontiguousarray(np.hstack([self.positions, self.normals]), dtype=np.float32)


@dataclass(frozen=True)
class Level:
    """One way to draw a mesh: its triangles tile after tile, each tile's run of them and error."""

    step: int  # every step-th vertex each way (1: all)
    indices: np.ndarray  # uint32, counter-clockwise from outside
    runs: np.ndarray  # (tiles, 2) first index and index count of each tile's triangles
    errors: np.ndarray  # (tiles,) each tile's largest local height error at this level


def single_tile(geometry_indices: np.ndarray, positions: np.ndarray) -> tuple[tuple[Level], np.ndarray]:
    """The one level and one tile (its box) of a mesh that has no coarser ways to be drawn."""
    level = Level(1, geometry_indices, np.array([[0, len(geometry_indices)]]), np.zeros(1))
    return (level,), np.stack([positions.min(axis=0), positions.max(axis=0)])[None]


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
    """A unit-square grid (x, z in [-0.5, 0.5]) with y = heights; row = z, column = x, in tiles of
    TILE_CELLS cells at each of LEVEL_STEPS that divides every tile's sides.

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
    edges = [*range(0, n - 1, TILE_CELLS), n - 1]
    spans = [(r0, r1, c0, c1) for r0, r1 in zip(edges, edges[1:]) for c0, c1 in zip(edges, edges[1:])]
    tiles = cell_boxes(h, c, edges)
    levels = tuple(tiled_level(h, stride, spans, step) for step in LEVEL_STEPS
                   if all((r1 - r0) % step == 0 and (c1 - c0) % step == 0 for r0, r1, c0, c1 in spans))
    cuts = [*range(0, n - 1, BLOCK_CELLS), n - 1]
    blocks = cell_boxes(h, c, cuts)
    rim = float(max(h[0].max(), h[-1].max(), h[:, 0].max(), h[:, -1].max()))
    return Geometry(positions, normals, levels[0].indices, (float(h.min()), float(h.max())), levels, tiles,
                    blocks, rim)


def cell_boxes(h: np.ndarray, c: np.ndarray, cuts: list) -> np.ndarray:
    """(boxes, 2, 3): the local boxes (lowest, highest corner) of the field's parts between ``cuts``
    (vertex indices, the same both ways; ``c`` their coordinates), row by row."""
    return np.array([[[c[c0], h[r0:r1 + 1, c0:c1 + 1].min(), c[r0]], [c[c1], h[r0:r1 + 1, c0:c1 + 1].max(), c[r1]]]
                     for r0, r1 in zip(cuts, cuts[1:]) for c0, c1 in zip(cuts, cuts[1:])])


def tiled_level(h: np.ndarray, stride: int, spans: list, step: int) -> Level:
    """The level through every ``step``-th vertex of the tiles ``spans`` (first and end row, first
    and end column of each), tile after tile. Tiles of one size have the same triangles but for an
    offset of their first vertex's id: each size is made once (64 tiles, one or two sizes)."""
    by_size = {}
    for r0, r1, c0, c1 in spans:
        if (r1 - r0, c1 - c0) not in by_size:
            by_size[r1 - r0, c1 - c0] = tile_triangles(stride, (0, r1 - r0, 0, c1 - c0), step)
    parts = [by_size[r1 - r0, c1 - c0] + np.uint32(r0 * stride + c0) for r0, r1, c0, c1 in spans]
    counts = np.array([len(part) for part in parts])
    errors = np.array([level_error(h[r0:r1 + 1, c0:c1 + 1], step) for r0, r1, c0, c1 in spans])
    return Level(step, np.concatenate(parts), np.stack([np.cumsum(counts) - counts, counts], axis=1), errors)


def tile_triangles(stride: int, span: tuple, step: int) -> np.ndarray:
    """One tile's triangles through every ``step``-th vertex (rows ``stride`` ids apart), row by row:
    inner cells split by the diagonal from (x1, z0) to (x0, z1); with step > 1, the cells along the
    tile's border are fans around their centre vertex through every vertex on that border."""
    r0, r1, c0, c1 = span
    rows, cols = (r1 - r0) // step, (c1 - c0) // step
    triangles = []
    for i in range(rows):
        z0, z1 = r0 + i * step, r0 + (i + 1) * step
        if step == 1:
            inner = np.arange(cols)
        else:  # the border fans take the first and last cell, or the whole first and last row
            inner = np.arange(1, cols - 1) if 0 < i < rows - 1 else np.arange(0)
        x0 = c0 + inner * step
        a, b, c, d = z0 * stride + x0, z0 * stride + x0 + step, z1 * stride + x0, z1 * stride + x0 + step
        triangles.append(np.stack([a, c, b, b, c, d], axis=1).reshape(-1, 3))
        if step > 1:
            border = range(cols) if i in (0, rows - 1) else (0, cols - 1)
            for j in dict.fromkeys(border):
                triangles.append(border_fan(stride, z0, z1, c0 + j * step, c0 + (j + 1) * step,
                                            (j == 0, i == rows - 1, j == cols - 1, i == 0)))
    return np.concatenate(triangles).astype(np.uint32).ravel()


def border_fan(stride: int, z0: int, z1: int, x0: int, x1: int, on_border: tuple) -> np.ndarray:
    """A cell's triangles around its centre vertex, counter-clockwise from +Y, through its corners
    and every vertex of those of its sides (x0, z1, x1, z0, in that order) on the tile's border."""
    fine = [1 if edge else x1 - x0 for edge in on_border]
    ring = ([(z, x0) for z in range(z0, z1, fine[0])] + [(z1, x) for x in range(x0, x1, fine[1])]
            + [(z, x1) for z in range(z1, z0, -fine[2])] + [(z0, x) for x in range(x1, x0, -fine[3])])
    ids = np.array([z * stride + x for z, x in ring])
    centre = np.full(len(ids), (z0 + z1) // 2 * stride + (x0 + x1) // 2)
    return np.stack([centre, ids, np.roll(ids, -1)], axis=1)


def level_error(h: np.ndarray, step: int) -> float:
    """The largest height difference between the heightfield ``h`` (rows x columns) and its triangles
    through every ``step``-th vertex, split as tile_triangles splits inner cells (its border fans
    pass through more of the true heights)."""
    if step == 1:
        return 0.0

    def cells(count: int):
        i = np.arange(count)
        cell = np.minimum(i // step, (count - 1) // step - 1)
        return cell, (i - cell * step) / step

    (rc, fv), (cc, fu) = cells(h.shape[0]), cells(h.shape[1])
    r, c = np.meshgrid(rc, cc, indexing="ij")
    v, u = np.meshgrid(fv, fu, indexing="ij")  # v along rows (z), u along columns (x)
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


def floating_footprint(key, obj, cache: "GeometryCache", origin: np.ndarray, where: str) -> tuple[np.ndarray, np.ndarray]:
    """(centre, half size), xz relative to ``origin``: a floating object's footprint, its mesh's xz
    box scaled (what it rides, and where its ripples start: surface/ripples.py)."""
    lo, hi = cache.geometry(key, where).bounds
    scale = np.asarray(obj.scale, dtype=np.float64)
    centre = np.asarray(obj.position, dtype=np.float64) + 0.5 * (lo + hi) * scale - origin
    return centre[[0, 2]], 0.5 * np.abs((hi - lo) * scale)[[0, 2]]


def floating_placement(key, obj, cache: "GeometryCache", surface, origin: np.ndarray, where: str) -> Placement:
    """An object riding the water (floating.py): its footprint is its mesh's xz box, scaled; the
    pose moves and tilts it about its anchor; its y range is that of its tilted box."""
    lo, hi = cache.geometry(key, where).bounds
    scale = np.asarray(obj.scale, dtype=np.float64)
    pose = float_pose(surface, *floating_footprint(key, obj, cache, origin, where), obj.mass, obj.damping)
    anchor = np.asarray(obj.position, dtype=np.float64) + pose.offset
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]) * scale
    ys = anchor[1] + corners @ pose.rotation[1]
    return Placement(key, tuple(anchor), tuple(obj.scale), tuple(obj.color), (float(ys.min()), float(ys.max())),
                     tuple(map(tuple, pose.rotation)))


def obj_key(path: str, mirrored: bool, where: str) -> tuple:
    """The geometry key of an OBJ file as it is now: a changed file (time or size) is read again."""
    try:
        info = os.stat(path)
    except OSError as e:
        raise ParamError(f"{where} = {path!r}: cannot read mesh file: {e.strerror or e}") from e
    if not stat.S_ISREG(info.st_mode):
        raise ParamError(f"{where} = {path!r}: not a regular file: allowed a mesh file (OBJ, glTF)")
    if info.st_size > MAX_OBJ_BYTES:
        raise ParamError(f"{where} = {path!r}: {info.st_size:,} bytes is too large: allowed up to {MAX_OBJ_BYTES:,}")
    return (OBJ_KEY, path, info.st_mtime_ns, info.st_size, mirrored)


def load_obj(path: str, where: str = "object") -> Geometry:
    """Triangles and normals of a mesh file (OBJ or glTF, obj.py: trimesh); a missing or malformed file is a
    one-line ParamError."""
    try:
        file_type = mesh_type(path)
    except ObjError as e:
        raise ParamError(f"{where} = {path!r}: {e}") from e
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_OBJ_BYTES + 1)
    except OSError as e:
        raise ParamError(f"{where} = {path!r}: cannot read mesh file: {e.strerror or e}") from e
    try:
        positions, normals, triangles = read_obj(data, file_type, os.path.dirname(path))
    except ObjError as e:
        raise ParamError(f"{where} = {path!r}: malformed {file_type.upper()} file ({e})") from e
    indices = triangles.astype(np.uint32).ravel()
    return Geometry(positions, normals, indices, (float(positions[:, 1].min()), float(positions[:, 1].max())),
                    *single_tile(indices, positions))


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
    flip = lambda indices: indices.reshape(-1, 3)[:, ::-1].ravel().copy()  # noqa: E731
    return dataclasses.replace(geometry, indices=flip(geometry.indices), levels=tuple(
        dataclasses.replace(level, indices=flip(level.indices)) for level in geometry.levels))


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
