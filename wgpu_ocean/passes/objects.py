"""Scene objects on the GPU: the terrain and OBJ meshes, and the four ways they are drawn.

Reads: meshes.Placement list for this frame, the frame uniforms. Writes nothing by itself: its
``draw(rpass, variant, pixel=...)`` records into a pass that local.py, depth_prepass.py or main.py
begins. A heightfield is drawn at the coarsest of its levels (meshes.LEVEL_STEPS) whose largest
height error, seen from the eye at the mesh's nearest point, stays under LEVEL_ERROR_PX pixels of
the target drawn (``pixel``: a pixel's size at unit distance there): the local targets, a fraction
of the screen, and far terrain take coarser ones.
One shader (wgsl/objects.wgsl), four pipelines:

    main         lit and fogged, depth tested and written
    reflection   mirrored (1, -1, 1), keeps y >= 0, front faces clockwise (the mirror flips them)
    refraction   squashed (1, 0.75, 1), keeps y <= 0
    depth        the main draw with no colour output, for the water's depth delta

Keeping a side of the water plane uses the ``clip-distances`` feature where the adapter has it,
else a fragment discard (same pixels). Geometry is uploaded once per mesh; each frame writes
only the small Model uniforms (placement relative to the camera origin, in float64 first).
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..bindings import FRAGMENT, VERTEX, Bindings, uniform
from ..meshes import SPARE_MESHES, GeometryCache, LruCache, scene_placements
from ..shaders import load_wgsl, struct_dtype
from .base import depth_state, main_targets

# The local reflection/refraction targets hold display values, which the water mixes as they are.
LOCAL_COLOR_FORMAT = wgpu.TextureFormat.rgba8unorm

VARIANTS = {
    # name: (world scale, side of y = 0 kept: +1 above, -1 below, 0 all, front face)
    "main": ((1.0, 1.0, 1.0), 0.0, "ccw"),
    "reflection": ((1.0, -1.0, 1.0), 1.0, "cw"),
    "refraction": ((1.0, 0.75, 1.0), -1.0, "ccw"),
    "depth": ((1.0, 1.0, 1.0), 0.0, "ccw"),
}
VERTEX_LAYOUT = {
    "array_stride": 24,
    "attributes": [{"format": "float32x3", "offset": 0, "shader_location": 0},
                   {"format": "float32x3", "offset": 12, "shader_location": 1}],
}
UNIFORM = wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST
# A coarser level of a heightfield is drawn where its height error is under this many pixels.
LEVEL_ERROR_PX = 0.5
# Group 0: what a draw variant shares; group 1: one mesh's placement.
PASS_BINDINGS = Bindings(uniform("frame", "Frame"), uniform("pass_info", "ObjectPass"), visibility=VERTEX | FRAGMENT)
MODEL_BINDINGS = Bindings(uniform("model", "Model"), group=1, visibility=VERTEX | FRAGMENT)


def clip_defines(hardware: bool) -> dict[str, str]:
    if not hardware:
        return {"CLIP_ENABLE": "", "CLIP_FIELD": "", "CLIP_WRITE": ""}
    return {
        "CLIP_ENABLE": "enable clip_distances;",
        "CLIP_FIELD": "@builtin(clip_distances) clip_distances: array<f32, 1>,",
        "CLIP_WRITE": "out.clip_distances[0] = out.kept;",
    }


class _GpuMesh:
    def __init__(self, device, geometry):
        self.vertices = device.create_buffer_with_data(data=geometry.vertex_data(), usage=wgpu.BufferUsage.VERTEX)
        # (index buffer, index count, largest local height error), finest first.
        self.levels = [(device.create_buffer_with_data(data=indices, usage=wgpu.BufferUsage.INDEX), len(indices), error)
                       for _, indices, error in geometry.levels or ((1, geometry.indices, 0.0),)]

    def level(self, height_scale: float, distance: float, pixel: float | None):
        """(index buffer, count) of the coarsest level within LEVEL_ERROR_PX at ``distance``."""
        chosen = self.levels[0]
        if pixel is not None:
            for level in self.levels[1:]:
                if level[2] * abs(height_scale) <= LEVEL_ERROR_PX * distance * pixel:
                    chosen = level
        return chosen[:2]


class SceneObjects:
    def __init__(self, ctx, color_format, frame_buffer):
        device = self.device = ctx.device
        self.color_format = color_format
        self.hardware_clip = ctx.has("clip-distances")
        self.can_wireframe = ctx.has("polygon-mode-line")
        bindings = PASS_BINDINGS.wgsl() + "\n" + MODEL_BINDINGS.wgsl()
        self.module = device.create_shader_module(
            label="objects", code=load_wgsl("objects.wgsl", {"BINDINGS": bindings, **clip_defines(self.hardware_clip)}))
        pass_layout = PASS_BINDINGS.layout(device)
        self.model_layout = MODEL_BINDINGS.layout(device)
        self.layout = device.create_pipeline_layout(bind_group_layouts=[pass_layout, self.model_layout])
        self.pass_groups = {}
        for name, (scale, side, _) in VARIANTS.items():
            u = np.zeros((), dtype=struct_dtype("ObjectPass", "objects.wgsl"))
            u["scale"] = (*scale, 0.0)
            u["clip_side"] = side
            buffer = device.create_buffer_with_data(data=u.tobytes(), usage=UNIFORM)
            self.pass_groups[name] = PASS_BINDINGS.group(device, pass_layout, {"frame": frame_buffer, "pass_info": buffer},
                                                         f"objects {name}")
        self.pipelines = {}
        self.cache = GeometryCache()
        self.gpu_meshes = LruCache(SPARE_MESHES)  # _GpuMesh by placement key
        self.slots = []  # (placement, gpu mesh, model buffer, model bind group), in draw order
        self.placements = []
        self.distances = []  # per slot: how near the eye comes to it (level of detail)

    def pipeline(self, variant: str, wireframe: bool = False):
        """The pipeline of one draw variant; built on first use, then reused every frame."""
        key = (variant, wireframe)
        if key not in self.pipelines:
            _, side, front_face = VARIANTS[variant]
            primitive = {"topology": "triangle-list", "cull_mode": "back", "front_face": front_face}
            if wireframe:
                primitive = {**primitive, "cull_mode": "none", "polygon_mode": "Line"}  # "Line", as wgpu-py maps it
            fragment = None
            if variant != "depth":
                fragment = {"module": self.module, "entry_point": "fs_main", "targets": self._targets(variant),
                            "constants": {"discard_clip": float(side != 0.0 and not self.hardware_clip)}}
            self.pipelines[key] = self.device.create_render_pipeline(
                label=f"objects {variant}", layout=self.layout,
                vertex={"module": self.module, "entry_point": "vs_main", "buffers": [VERTEX_LAYOUT]},
                primitive=primitive, depth_stencil=depth_state(True), fragment=fragment,
            )
        return self.pipelines[key]

    def _targets(self, variant: str) -> list[dict]:
        if variant == "main":
            return main_targets(self.color_format, "color")
        return [{"format": LOCAL_COLOR_FORMAT}]

    # -- per frame -----------------------------------------------------------------------------

    def update(self, scene, origin: np.ndarray, surface=None) -> None:
        """Sync the mesh list with the scene (new buffers only when it changed), write placements;
        floating objects ride ``surface`` (the frame's SurfaceState)."""
        placements = scene_placements(scene, self.cache, surface, origin)
        if [p.key for p in placements] != [p.key for p, *_ in self.slots]:
            self.slots = []
            for p in placements:
                mesh = self.gpu_meshes.get(p.key, lambda: _GpuMesh(self.device, self.cache.geometry(p.key)))
                buffer = self.device.create_buffer(size=struct_dtype("Model", "objects.wgsl").itemsize, usage=UNIFORM)
                group = MODEL_BINDINGS.group(self.device, self.model_layout, {"model": buffer}, "model")
                self.slots.append((p, mesh, buffer, group))
            in_use = {p.key for p in placements}
            self.gpu_meshes.trim(in_use)
            self.cache.trim(in_use)
        self.placements = placements
        self.distances = []
        eye = np.array([0.0, scene.camera.position[1], 0.0])
        for p, (_, _, buffer, _) in zip(placements, self.slots):
            self.device.queue.write_buffer(buffer, 0, model_uniforms(p, scene, origin).tobytes())
            self.distances.append(max(nearest_distance(p, origin, eye), scene.camera.near))

    @property
    def any_above_water(self) -> bool:
        return any(p.y_range[1] > 0.0 for p in self.placements)

    @property
    def any_below_water(self) -> bool:
        return any(p.y_range[0] < 0.0 for p in self.placements)

    def draw(self, rpass, variant: str, wireframe: frozenset = frozenset(), pixel: float | None = None) -> None:
        """Record every mesh in ``variant``; ``pixel``: a pixel's size at unit distance in the target
        drawn, which picks each heightfield's level (None: the finest)."""
        for (placement, mesh, _, group), distance in zip(self.slots, self.distances):
            kind = "terrain" if placement.color is None else "objects"
            rpass.set_pipeline(self.pipeline(variant, variant == "main" and kind in wireframe))
            rpass.set_bind_group(0, self.pass_groups[variant])
            rpass.set_bind_group(1, group)
            rpass.set_vertex_buffer(0, mesh.vertices)
            indices, count = mesh.level(placement.scale[1], distance, pixel)
            rpass.set_index_buffer(indices, wgpu.IndexFormat.uint32)
            rpass.draw_indexed(count)


def nearest_distance(placement, origin: np.ndarray, eye: np.ndarray) -> float:
    """How near the eye (camera-relative) comes to a heightfield's box (its unit square scaled; a
    mesh with one level never asks), mirrored or squashed copies included (its y range widened to
    +-its reach)."""
    anchor = np.asarray(placement.anchor, dtype=np.float64) - origin
    half = 0.5 * np.abs(np.asarray(placement.scale, dtype=np.float64))
    reach = max(abs(placement.y_range[0]), abs(placement.y_range[1]))
    lo = np.array([anchor[0] - half[0], -reach, anchor[2] - half[2]])
    hi = np.array([anchor[0] + half[0], reach, anchor[2] + half[2]])
    return float(np.linalg.norm(np.maximum(np.maximum(lo - eye, eye - hi), 0.0)))


def model_uniforms(placement, scene, origin: np.ndarray) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("Model", "objects.wgsl"))
    u["offset"] = (*(np.asarray(placement.anchor, dtype=np.float64) - origin), 0.0)
    u["scale"] = (*placement.scale, 0.0)
    u["rotation"][:3, :3] = np.asarray(placement.rotation, dtype=np.float64).T  # column-major, as WGSL
    u["rotation"][3, 3] = 1.0
    if placement.color is None:
        u["color"] = (0.0, 0.0, 0.0, 0.0)
        u["terrain_height"] = scene.terrain.height
    else:
        u["color"] = (*placement.color, 1.0)
    return u
