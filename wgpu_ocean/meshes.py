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

from dataclasses import dataclass
import numpy as np

from . import assets
from .vertex_order import grid_cells, grid_stride
from .params import ParamError

TERRAIN_KEY = "terrain"


@dataclass(frozen=True)
class Geometry:
    """Local vertices (float64), unit normals and uint32 triangle indices of one mesh."""

    positions: np.ndarray  # (n, 3) float64
    normals: np.ndarray  # (n, 3) float64
    indices: np.ndarray  # (m * 3,) uint32, counter-clockwise from outside
    y_extent: tuple[float, float]  # local y range of the drawn vertices (padding excluded)

    def vertex_data(self) -> np.ndarray:
        """Interleaved float32 (position, normal) rows, as the objects pass reads them."""
        return np.ascontiguousarray(np.hstack([self.positions, self.normals]), dtype=np.float32)


@dataclass(frozen=True)
class Placement:
    """Where a mesh is drawn: ``key`` names its geometry, the rest is per-frame uniform data."""

    key: tuple
    anchor: tuple[float, float, float]
    scale: tuple[float, float, float]
    color: tuple[float, float, float] | None  # display values; None: terrain colours
    y_range: tuple[float, float]  # world y extent, for deciding which local passes run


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
    a, b, c0, d = grid_cells(n, stride).T  # corners (x0, z0), (x1, z0), (x0, z1), (x1, z1)
    indices = np.stack([a, c0, b, b, c0, d], axis=1).ravel()
    return Geometry(positions, normals, indices, (float(h.min()), float(h.max())))


def terrain_geometry(seed: int, resolution: int) -> Geometry:
    return heightfield_geometry(assets.asset("terrain", resolution=resolution, seed=seed))


def terrain_key(terrain) -> tuple:
    return (TERRAIN_KEY, terrain.seed, terrain.resolution)


def placement(key, anchor, scale, color, cache: "GeometryCache") -> Placement:
    """A mesh drawn at anchor + scale * local; its world y range (for the local passes) from the geometry."""
    lo, hi = cache.get(key).y_extent
    ys = (anchor[1] + scale[1] * lo, anchor[1] + scale[1] * hi)
    return Placement(key, tuple(anchor), tuple(scale), None if color is None else tuple(color), (min(ys), max(ys)))


def load_obj(path: str, where: str = "object") -> Geometry:
    """Triangles of an OBJ file, via trimesh; a missing or malformed file is a one-line ParamError."""
    import trimesh

    try:
        with open(path, "rb") as f:
            mesh = trimesh.load(f, file_type="obj", force="mesh", process=False)
    except OSError as e:
        raise ParamError(f"{where} = {path!r}: cannot read OBJ file: {e.strerror or e}") from e
    except Exception as e:  # trimesh raises whatever its parser hits on a broken file
        raise ParamError(f"{where} = {path!r}: malformed OBJ file ({type(e).__name__}: {e})") from e
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if len(faces) == 0 or len(vertices) == 0:
        raise ParamError(f"{where} = {path!r}: malformed OBJ file (no triangles found)")
    if not np.isfinite(vertices).all() or faces.min() < 0 or faces.max() >= len(vertices):
        raise ParamError(f"{where} = {path!r}: malformed OBJ file (bad vertex or face data)")
    normals = np.asarray(mesh.vertex_normals, dtype=np.float64)
    return Geometry(vertices, normals, faces.astype(np.uint32).ravel(),
                    (float(vertices[:, 1].min()), float(vertices[:, 1].max())))


class GeometryCache:
    """Geometry by placement key, loaded (terrain built, OBJ read) once per key."""

    def __init__(self):
        self._geometry: dict[tuple, Geometry] = {}

    def get(self, key: tuple) -> Geometry:
        if key not in self._geometry:
            if key[0] == TERRAIN_KEY:
                self._geometry[key] = terrain_geometry(key[1], key[2])
            else:
                _, path, mirrored, index = key
                geometry = load_obj(path, f"objects.{index}.path")
                self._geometry[key] = reversed_winding(geometry) if mirrored else geometry
        return self._geometry[key]


def reversed_winding(geometry: Geometry) -> Geometry:
    return Geometry(geometry.positions, geometry.normals, geometry.indices.reshape(-1, 3)[:, ::-1].ravel().copy(),
                    geometry.y_extent)


def scene_placements(scene, cache: GeometryCache) -> list[Placement]:
    """Every mesh the scene draws, terrain first; loads OBJ files on first sight (ParamError if bad).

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
        mirrored = bool(np.prod(obj.scale) < 0)
        placements.append(placement(("obj", obj.path, mirrored, i), obj.position, obj.scale, obj.color, cache))
    return placements
