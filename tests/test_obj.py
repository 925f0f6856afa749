"""OBJ files: what is read (trimesh), normals, the errors trimesh would let through, speed, and each
distinct file parsed once per renderer with bounded caches."""

import os
import time

import numpy as np
import pytest

from wgpu_ocean import meshes
from wgpu_ocean.meshes import SPARE_MESHES, GeometryCache, load_obj, obj_key
from wgpu_ocean.obj import ObjError, read_obj
from wgpu_ocean.params import ObjectParams, ParamError, apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

TRIANGLE = b"v 0 0 0\nv 1 0 0\nv 0 0 1\n"


def grid_obj(side: int) -> bytes:
    """A side x side vertex grid over a wavy surface: 2 (side - 1)^2 triangles, counter-clockwise from +Y."""
    x, z = np.meshgrid(np.linspace(0, 1, side), np.linspace(0, 1, side))
    y = 0.1 * np.sin(6 * x) * np.cos(5 * z)
    i = np.arange(side * side).reshape(side, side) + 1
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    faces = np.stack([a, c, b, b, c, d], axis=1).reshape(-1, 3)
    text = "".join("v %.6f %.6f %.6f\n" % p for p in zip(x.ravel(), y.ravel(), z.ravel()))
    return (text + "".join("f %d %d %d\n" % tuple(f) for f in faces)).encode()


def test_polygons_relative_indices_and_other_encodings():
    data = (b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\n"
            b"g mesh \xe9\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -4 -2 -1\n")
    positions, normals, triangles = read_obj(data)
    assert len(triangles) == 3  # the quad as two triangles, and the relative one
    assert np.allclose(positions[triangles].reshape(-1, 3)[:, 1], 0.0)
    assert np.allclose(normals, [0, -1, 0])  # counter-clockwise seen from below


def test_normals_follow_the_faces_around_each_vertex():
    # Face A (1 3 2) faces +Y, face B (1 2 4) faces +Z; they share positions 1 and 2.
    positions, normals, triangles = read_obj(TRIANGLE + b"v 0 1 0\nf 1 3 2\nf 1 2 4\n")
    normal_at = {tuple(p): n for p, n in zip(positions, normals)}
    assert np.allclose(normal_at[(0.0, 0.0, 1.0)], [0, 1, 0]) and np.allclose(normal_at[(0.0, 1.0, 0.0)], [0, 0, 1])
    shared = normal_at[(0.0, 0.0, 0.0)]
    assert shared[1] > 0.2 and shared[2] > 0.2 and abs(np.linalg.norm(shared) - 1.0) < 1e-9


@pytest.mark.parametrize("data, message", [
    (TRIANGLE + b"f 0 1 2\n", "line 4: a face index 0 is not allowed"),
    (TRIANGLE + b"vt 0 0\nf 1/0 2/1 3/1\n", "line 5: a face index 0 is not allowed"),
    (TRIANGLE + b"f 1 2 4\n", "malformed"),
    (b"v 0 0 0\nv 1e39 0 0\nv 0 0 1\nf 1 2 3\n", "not finite in float32"),
    (b"v 0 0 0\nv 1 0 0\n", "no triangles"),
    (b"not an obj at all\n", "no triangles"),
])
def test_malformed_files_are_one_line_errors(data, message):
    with pytest.raises(ObjError, match=message) as error:
        if message == "malformed":
            try:
                read_obj(data)
            except ObjError as e:
                raise ObjError(f"malformed: {e}") from e
        else:
            read_obj(data)
    assert "\n" not in str(error.value)


def test_an_index_ending_in_0_is_not_index_0():
    read_obj(b"v 0 0 0\nv 1 0 0\n" * 5 + b"f 10 1 2\nf -10 -1 -2\n")


def test_a_200k_triangle_mesh_loads_in_seconds(tmp_path):
    path = tmp_path / "grid.obj"
    path.write_bytes(grid_obj(318))  # 200,978 triangles
    start = time.perf_counter()
    geometry = load_obj(str(path))
    seconds = time.perf_counter() - start
    assert len(geometry.indices) == 3 * 2 * 317 ** 2
    assert seconds < 5.0, f"{seconds:.1f} s"
    assert np.all(geometry.normals[:, 1] > 0.5)  # counter-clockwise from +Y: normals point up


def test_a_device_or_missing_file_is_refused_before_reading():
    with pytest.raises(ParamError, match="not a regular file"):
        obj_key("/dev/zero", False, "objects.0.path")
    with pytest.raises(ParamError, match="cannot read OBJ file"):
        obj_key("/nonexistent/mesh.obj", False, "objects.0.path")


def test_each_distinct_file_is_parsed_once_and_reread_when_it_changes(tmp_path, monkeypatch, gpu):
    path = tmp_path / "tri.obj"
    path.write_bytes(TRIANGLE + b"f 1 3 2\n")
    parsed = []
    monkeypatch.setattr(meshes, "read_obj", lambda data: parsed.append(1) or read_obj(data))
    scene = apply_overrides(default_scene(), ["terrain.enabled=false"])
    scene.objects = [ObjectParams(path=str(path), position=(float(i), 0.0, 0.0)) for i in range(100)]
    scene.objects[7].scale = (-1.0, 1.0, 1.0)  # a mirror image shares the parse
    renderer = Renderer(16, 16, ctx=gpu)
    renderer.render(scene)
    renderer.render(scene)
    assert len(parsed) == 1
    path.write_bytes(TRIANGLE + b"v 0 1 0\nf 1 3 2\n")  # a different size: read again
    os.utime(path, ns=(time.time_ns(), time.time_ns()))
    renderer.render(scene)
    assert len(parsed) == 2


def test_mesh_caches_keep_only_a_few_unused_meshes(gpu):
    renderer = Renderer(16, 16, ctx=gpu)
    for seed in range(12):
        renderer.render(apply_overrides(default_scene(), [f"terrain.seed={seed}", "terrain.resolution=17"]))
    assert len(renderer.objects.cache) <= 1 + SPARE_MESHES
    assert len(renderer.objects.gpu_meshes) <= 1 + SPARE_MESHES


def test_geometry_cache_is_least_recently_used():
    cache = GeometryCache(spare=2)
    keys = [("terrain", seed, 17) for seed in range(4)]
    for key in keys:
        cache.geometry(key)
    cache.geometry(keys[0])  # used again: the most recent
    cache.trim({keys[3]})
    assert set(cache._items) == {keys[0], keys[2], keys[3]}
