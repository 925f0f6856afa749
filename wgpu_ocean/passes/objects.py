"""Scene objects on the GPU: the terrain and OBJ meshes, and the four ways they are drawn.

Reads: meshes.Placement list for this frame, the frame uniforms. Writes nothing by itself: its
``plan(variant, pixel=...)`` works out a variant's draws this frame, with a key of what they draw
(the pass keeps its targets while the key holds, see passes/base.py), and ``record(rpass, draws)``
records them into a pass that local.py, depth_prepass.py or main.py begins. A mesh is drawn tile by tile (meshes.TILE_CELLS; a mesh from a file is one tile): only the
tiles inside the view and, for the local passes, on their side of the water (lavapipe shades and
sets up every triangle it is given, on one thread, visible or not), each at the coarsest of its
levels (meshes.LEVEL_STEPS) whose largest height error, seen from the eye at the tile's nearest
point, stays under terrain.detail_error pixels of the target drawn (``pixel``: a pixel's size at unit
distance there; terrain.reflection_error in the reflection, terrain.through_water_error where only the
water shows it): the local targets, a fraction of the screen, and far tiles take coarser ones.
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

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import wgpu

from ..bindings import FRAGMENT, VERTEX, Bindings, uniform
from ..meshes import IDENTITY, SPARE_MESHES, GeometryCache, LruCache, scene_placements
from ..occlusion import hidden_tiles
from ..shaders import load_wgsl, struct_dtype
from .base import LOCAL_COLOR_FORMAT, depth_state, main_targets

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
        self.index_buffers = [device.create_buffer_with_data(data=level.indices, usage=wgpu.BufferUsage.INDEX)
                              for level in geometry.levels]
        self.levels = geometry.levels


class SceneObjects:
    def __init__(self, ctx, color_format, frame_buffer):
        device = self.device = ctx.device
        self.color_format = color_format
        self.hardware_clip = ctx.has("clip-distances")
        self.can_wireframe = ctx.has("polygon-mode-line")
        pass_layout = PASS_BINDINGS.layout(device)
        self.model_layout = MODEL_BINDINGS.layout(device)
        self.layout = device.create_pipeline_layout(bind_group_layouts=[pass_layout, self.model_layout])
        self.pass_groups = {}
        for name, (scale, side, _) in VARIANTS.items():
            u = np.zeros((), dtype=struct_dtype("ObjectPass", "objects.wgsl"))
            u["scale"] = (*scale, 0.0)
            u["clip_side"] = side
            # What lies behind the water (its depth) is read from these two: there the terrain's
            # border sinks away (objects.wgsl, TERRAIN_BORDER_BAND).
            u["sink_border"] = float(name in ("main", "depth"))
            buffer = device.create_buffer_with_data(data=u.tobytes(), usage=UNIFORM)
            self.pass_groups[name] = PASS_BINDINGS.group(device, pass_layout, {"frame": frame_buffer, "pass_info": buffer},
                                                         f"objects {name}")
        self.pipelines = {}
        self.cache = GeometryCache()
        self.gpu_meshes = LruCache(SPARE_MESHES)  # _GpuMesh by placement key
        self.slots = []  # (placement, gpu mesh, model buffer, model bind group), in draw order
        self.placements = []
        self.tile_corners = []
        self.tile_hidden = []
        self._hidden = {}  # the last tiles hidden, by eye and placement
        self.view_proj, self.eye, self.near = np.eye(4), np.zeros(3), 1.0
        self.water_below, self.detail_px, self.through_water_px, self.reflection_px = None, 0.0, 0.0, 0.0
        self.triangles = {}  # by variant: how many the last draw of it recorded (the bench's sweep)
        self.model_bytes = []  # per slot: its Model uniform this frame

    @cached_property
    def module(self):
        """The objects' shader, made when a pipeline is first needed (a scene with no objects makes none)."""
        bindings = PASS_BINDINGS.wgsl() + "\n" + MODEL_BINDINGS.wgsl()
        return self.device.create_shader_module(
            label="objects", code=load_wgsl("objects.wgsl", {"BINDINGS": bindings, **clip_defines(self.hardware_clip)}))

    def pipeline(self, variant: str, wireframe: bool = False, water_surface: bool = False):
        """The pipeline of one draw variant (``water_surface``: the main pass has the water grid's
        G-buffer attached too); built on first use, then reused every frame."""
        key = (variant, wireframe, water_surface)
        if key not in self.pipelines:
            _, side, front_face = VARIANTS[variant]
            primitive = {"topology": "triangle-list", "cull_mode": "back", "front_face": front_face}
            if wireframe:
                primitive = {**primitive, "cull_mode": "none", "polygon_mode": "Line"}  # "Line", as wgpu-py maps it
            fragment = None
            if variant != "depth":
                fragment = {"module": self.module, "entry_point": "fs_main", "targets": self._targets(variant, water_surface),
                            "constants": {"discard_clip": float(side != 0.0 and not self.hardware_clip)}}
            self.pipelines[key] = self.device.create_render_pipeline(
                label=f"objects {variant}", layout=self.layout,
                vertex={"module": self.module, "entry_point": "vs_main", "buffers": [VERTEX_LAYOUT]},
                primitive=primitive, depth_stencil=depth_state(True), fragment=fragment,
            )
        return self.pipelines[key]

    def _targets(self, variant: str, water_surface: bool) -> list[dict]:
        if variant == "main":
            return main_targets(self.color_format, "color") if water_surface else [{"format": self.color_format}]
        return [{"format": LOCAL_COLOR_FORMAT}]

    # -- per frame -----------------------------------------------------------------------------

    def place(self, scene, camera, surface=None, water_below: float | None = None) -> None:
        """The frame's objects, on the CPU alone (the Frame is built from them): their placements
        (floating objects ride ``surface``, the frame's SurfaceState), each one's tiles in the
        camera's world and those it hides, its Model uniform; upload() gives them to the GPU.
        ``water_below``: the height under which everything is seen only through the water (None:
        the eye is in it)."""
        origin = camera.origin
        self.placements = scene_placements(scene, self.cache, surface, origin)
        self.view_proj = camera.view_projection()
        self.eye = camera.local_position
        self.near = camera.near
        self.water_below = water_below
        self.detail_px = scene.terrain.detail_error
        self.through_water_px = scene.terrain.through_water_error
        self.reflection_px = scene.terrain.reflection_error
        self.model_bytes = [model_uniforms(p, scene, origin).tobytes() for p in self.placements]
        geometries = [self.cache.geometry(p.key) for p in self.placements]
        # Per placement: its tiles' box corners (camera-relative world), the tiles its own heightfield hides.
        self.tile_corners = [world_corners(p, g.tile_corners, origin) for p, g in zip(self.placements, geometries)]
        self.tile_hidden = [self.hidden(p, g, origin) for p, g in zip(self.placements, geometries)]

    def upload(self) -> None:
        """What place() worked out, on the GPU: a mesh's buffers when the list of meshes changed, and
        every Model uniform (the frame's record step, once the Frame is built)."""
        if [p.key for p in self.placements] != [p.key for p, *_ in self.slots]:
            self.slots = []
            for p in self.placements:
                mesh = self.gpu_meshes.get(p.key, lambda: _GpuMesh(self.device, self.cache.geometry(p.key)))
                buffer = self.device.create_buffer(size=struct_dtype("Model", "objects.wgsl").itemsize, usage=UNIFORM)
                group = MODEL_BINDINGS.group(self.device, self.model_layout, {"model": buffer}, "model")
                self.slots.append((p, mesh, buffer, group))
            in_use = {p.key for p in self.placements}
            self.gpu_meshes.trim(in_use)
            self.cache.trim(in_use)
        self.slots = [(p, *slot[1:]) for p, slot in zip(self.placements, self.slots)]
        for (_, _, buffer, _), model in zip(self.slots, self.model_bytes):
            self.device.queue.write_buffer(buffer, 0, model)

    def hidden(self, placement, mesh, origin: np.ndarray) -> np.ndarray:
        """The tiles a heightfield hides from the eye itself (occlusion.py), worked out again only
        when the eye or the placement moved (not as time runs); none for a mesh from a file."""
        if mesh.blocks is None or placement.rotation != IDENTITY:
            return np.zeros(len(mesh.tiles), dtype=bool)
        anchor = np.asarray(placement.anchor, dtype=np.float64) - origin
        key = (placement.key, tuple(anchor), tuple(placement.scale), tuple(self.eye), self.near)
        if key not in self._hidden:
            scale = np.asarray(placement.scale, dtype=np.float64)
            tiles = np.sort(anchor + mesh.tiles * scale, axis=1)
            blocks = anchor + mesh.blocks * scale
            rim = anchor[1] + mesh.rim * scale[1]
            self._hidden = {key: hidden_tiles(tiles, blocks, rim, self.eye, self.near)}
        return self._hidden[key]

    @property
    def any_above_water(self) -> bool:
        return any(p.y_range[1] > 0.0 for p in self.placements)

    @property
    def any_below_water(self) -> bool:
        return any(p.y_range[0] < 0.0 for p in self.placements)

    def plan(self, variant: str, wireframe: frozenset = frozenset(), pixel: float | None = None,
             water_surface: bool = False) -> "ObjectDraws":
        """What recording ``variant`` draws this frame: every mesh's tiles in its view, on its side of
        the water, each at its level; ``pixel``: a pixel's size at unit distance in the target drawn
        (None: the finest); ``water_surface``: the main pass has the water G-buffer attached."""
        draws = []
        for slot, (placement, mesh, _, _), corners, hidden in zip(range(len(self.slots)), self.slots, self.tile_corners,
                                                                  self.tile_hidden):
            runs = tuple(self.runs(placement, mesh, corners, variant, pixel, hidden))
            if runs:
                kind = "terrain" if placement.color is None else "objects"
                draws.append((slot, (variant, variant == "main" and kind in wireframe, water_surface), runs))
        key = (variant, tuple((self.slots[slot][0].key, self.model_bytes[slot], pipeline, runs)
                              for slot, pipeline, runs in draws))
        return ObjectDraws(variant, tuple(draws), key)

    def record(self, rpass, draws: "ObjectDraws") -> None:
        """Record what :meth:`plan` worked out (this frame's: the slots it names are this frame's)."""
        self.triangles[draws.variant] = 0
        for slot, pipeline, runs in draws.draws:
            _, mesh, _, group = self.slots[slot]
            self.triangles[draws.variant] += sum(count for _, _, count in runs) // 3
            rpass.set_pipeline(self.pipeline(*pipeline))
            rpass.set_bind_group(0, self.pass_groups[draws.variant])
            rpass.set_bind_group(1, group)
            rpass.set_vertex_buffer(0, mesh.vertices)
            bound = None
            for level, first, count in runs:
                if level != bound:
                    rpass.set_index_buffer(mesh.index_buffers[level], wgpu.IndexFormat.uint32)
                    bound = level
                rpass.draw_indexed(count, 1, first)

    # A coarser level of a heightfield is drawn where its height error is under terrain.detail_error
    # pixels. Where the eye sees a tile only through the water (the refraction target; in the main pass the
    # tiles below the water's lowest point, seen from above) terrain.through_water_error pixels are
    # allowed instead: the water shows them under its tint, by the depth behind it, mixed by clarity,
    # so their error shows far less (`wgpu-ocean bench --sweep terrain`, bench/results/sweep_terrain.md).
    # The local reflection allows terrain.reflection_error pixels of its target: the water shows it
    # moved about by the waves' normals and dimmed by the Fresnel term (`--sweep terrain_reflection`).
    def runs(self, placement, mesh, corners: np.ndarray, variant: str, pixel: float | None,
             hidden: np.ndarray | None = None) -> list[tuple[int, int, int]]:
        """(level, first index, index count) of the draws of one mesh in ``variant``: its tiles in
        view, each at the coarsest level whose height error, at the tile's nearest point to the eye,
        stays under terrain.detail_error pixels (terrain.through_water_error where only the water shows it,
        terrain.reflection_error in the reflection);
        nearest first, neighbouring tiles of one level in one draw. ``hidden``: the tiles the mesh
        hides from the eye itself, left out of the unmirrored draws."""
        scale, side, _ = VARIANTS[variant]
        world = corners * np.asarray(scale)
        shown = in_view(world, self.view_proj)
        if hidden is not None and scale[1] == 1.0:
            shown &= ~hidden
        if side:
            shown &= (corners[..., 1] * side).max(axis=1) > 0.0
        lo, hi = world.min(axis=1), world.max(axis=1)
        distance = np.maximum(np.linalg.norm(np.maximum(np.maximum(lo - self.eye, self.eye - hi), 0.0), axis=1),
                              self.near)
        level = np.zeros(len(corners), dtype=int)
        if pixel is not None and len(mesh.levels) > 1:
            through_water = np.zeros(len(corners), dtype=bool)
            if self.water_below is not None:
                through_water |= variant == "refraction"
                through_water |= (variant in ("main", "depth")) & (corners[..., 1].max(axis=1) < self.water_below)
            seen = self.reflection_px if variant == "reflection" else self.detail_px
            tolerance = np.where(through_water, self.through_water_px, seen)
            allowed = tolerance * distance * pixel / abs(placement.scale[1] * scale[1])
            for k, coarser in enumerate(mesh.levels[1:], start=1):
                level = np.where(coarser.errors <= allowed, k, level)
        # Nearest first: the depth test then rejects the hidden fragments before they are shaded
        # (drawn in the buffer's row order, the main pass shaded the far side of the view first and
        # painted over most of it).
        shown_tiles = np.flatnonzero(shown)
        runs = []
        for tile in shown_tiles[np.argsort(distance[shown_tiles], kind="stable")]:
            first, count = (int(v) for v in mesh.levels[level[tile]].runs[tile])
            if runs and runs[-1][0] == level[tile] and runs[-1][1] + runs[-1][2] == first:
                runs[-1] = (runs[-1][0], runs[-1][1], runs[-1][2] + count)
            elif runs and runs[-1][0] == level[tile] and first + count == runs[-1][1]:
                runs[-1] = (runs[-1][0], first, runs[-1][2] + count)
            else:
                runs.append((int(level[tile]), first, count))
        return runs


@dataclass(frozen=True)
class ObjectDraws:
    """One variant's draws in one frame: (slot, pipeline key, runs) per mesh drawn, and ``key``:
    what they draw (each mesh's placement, Model uniform, pipeline and runs), equal only between
    frames whose draws would fill a target alike (with the same Frame, see Frame.view_key)."""
    variant: str
    draws: tuple
    key: tuple


def world_corners(placement, corners: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """A mesh's tile corners (tiles, 8, 3) in camera-relative world space, as vs_main places them."""
    anchor = np.asarray(placement.anchor, dtype=np.float64) - origin
    rotation = np.asarray(placement.rotation, dtype=np.float64)
    return anchor + (corners * np.asarray(placement.scale, dtype=np.float64)) @ rotation.T


def in_view(corners: np.ndarray, view_proj: np.ndarray) -> np.ndarray:
    """Per box (corners (boxes, 8, 3), camera-relative): False where all its corners lie outside
    one plane of the view (the four sides, or nearer than the near plane: reversed-Z has no far)."""
    clip = np.concatenate([corners, np.ones(corners.shape[:-1] + (1,))], axis=-1) @ view_proj.T
    x, y, z, w = np.moveaxis(clip, -1, 0)
    outside = [x < -w, x > w, y < -w, y > w, z > w]
    return ~np.any([o.all(axis=1) for o in outside], axis=0)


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
