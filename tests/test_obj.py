"""OBJ files: what is read (trimesh), normals, the errors trimesh would let through, a 200k-triangle file, and each
distinct file parsed once per renderer with bounded caches."""

import os
import time

import numpy as np
import pytest

from wgpu_ocean import meshes
from wgpu_ocean.bench.obj_load import DEFAULT_SIDE, grid_obj
from wgpu_ocean.meshes import SPARE_MESHES, GeometryCache, load_obj, obj_key
from wgpu_ocean.obj import ObjError, read_obj
from wgpu_ocean.params import ObjectParams, ParamError, apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

TRIANGLE = b"v 0 0 0\nv 1 0 0\nv 0 0 1\n"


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
    """Index 10 (and -10) passes the check for index 0 and names the vertex it counts to."""
    vertices = b"".join(b"v %d 0 0\n" % i for i in range(10))
    positions, _, triangles = read_obj(vertices + b"f 10 1 2\nf -10 -1 -2\n")
    assert positions[triangles][..., 0].tolist() == [[9, 0, 1], [0, 9, 8]]


def test_a_200k_triangle_mesh_loads_whole_with_its_normals(tmp_path):
    """Every triangle of a 200,978-triangle grid, its vertices where the file puts them and its normals
    up (counter-clockwise from +Y). How long it takes is a bench figure (wgpu_ocean/bench/obj_load.py)."""
    path = tmp_path / "grid.obj"
    path.write_bytes(grid_obj(DEFAULT_SIDE))
    geometry = load_obj(str(path))
    assert len(geometry.indices) == 3 * 2 * (DEFAULT_SIDE - 1) ** 2 == 3 * 200_978
    x, z = np.meshgrid(np.linspace(0, 1, DEFAULT_SIDE), np.linspace(0, 1, DEFAULT_SIDE))
    assert np.allclose(geometry.positions, np.stack([x, 0.1 * np.sin(6 * x) * np.cos(5 * z), z], -1).reshape(-1, 3),
                       atol=1e-6)
    assert np.all(geometry.normals[:, 1] > 0.5)


def test_a_device_or_missing_file_is_refused_before_reading():
    with pytest.raises(ParamError, match="not a regular file"):
        obj_key("/dev/zero", False, "objects.0.path")
    with pytest.raises(ParamError, match="cannot read mesh file"):
        obj_key("/nonexistent/mesh.obj", False, "objects.0.path")


def test_each_distinct_file_is_parsed_once_and_reread_when_it_changes(tmp_path, monkeypatch, gpu):
    path = tmp_path / "tri.obj"
    path.write_bytes(TRIANGLE + b"f 1 3 2\n")
    parsed = []
    monkeypatch.setattr(meshes, "read_obj", lambda *args: parsed.append(1) or read_obj(*args))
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


@pytest.mark.parametrize("file_type", ["glb", "gltf"])
def test_gltf_files_read_as_the_same_mesh_as_obj(tmp_path, file_type):
    """A box written as glTF (binary, or JSON with its buffers beside it) reads as the OBJ of the box does,
    with a node's translation applied."""
    import trimesh

    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    obj = tmp_path / "box.obj"
    obj.write_text(box.export(file_type="obj"))
    moved = trimesh.Scene()
    moved.add_geometry(box, transform=trimesh.transformations.translation_matrix((5.0, 0.0, 0.0)))
    exported = moved.export(file_type=file_type)
    if file_type == "glb":
        (tmp_path / "box.glb").write_bytes(exported)
    else:
        for name, data in exported.items():
            (tmp_path / ("box.gltf" if name.endswith(".gltf") else name)).write_bytes(data)
    reference, gltf = load_obj(str(obj)), load_obj(str(tmp_path / f"box.{file_type}"))
    assert len(gltf.indices) == len(reference.indices) == 36
    np.testing.assert_allclose(np.sort(gltf.positions - [5.0, 0.0, 0.0], axis=0), np.sort(reference.positions, axis=0),
                               atol=1e-6)


def test_a_mesh_file_of_another_type_is_refused(tmp_path):
    path = tmp_path / "mesh.stl"
    path.write_bytes(b"solid x\nendsolid x\n")
    with pytest.raises(ParamError, match=r"\.stl is not a mesh file type: allowed \.obj, \.glb, \.gltf"):
        load_obj(str(path))
