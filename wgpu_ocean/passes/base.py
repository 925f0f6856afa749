"""The shape every pass has, and what the passes share.

A pass is data plus one record function (see renderer.py for the loop over them):

    name           its name in the stats and the timer
    writes         the targets it writes (targets.TargetSpec): the registry builds them
    reads          what it reads, declared (:func:`read_key` derives its kept-frame key from these):
                   ``"scene.<path>"`` a scene parameter or section, ``"frame.<path>"`` a value the
                   Frame worked out, ``PLAN`` the draws its ``plan`` worked out, a target's name
                   (how often it was built or drawn into), ``MOVING`` what no key holds (the
                   surface's state at the frame's time, the caller's view): drawn every frame
    render_passes  how many GPU render passes it begins a frame (timestamp pairs)
    shows          the kinds of view (views.View.shows) whose frames include it
    needed(frame)  False when running it would add nothing to this frame (skipped, its targets
                   stood in for); the renderer's ``always_run`` overrides it for named passes
    plan(frame)    works out what it would record this frame (the objects' passes: their draws), before
                   its key is read; recording follows in the same frame unless it is kept
    record(encoder, frame, targets, timer)

A pass is kept, not recorded, where the values of its reads are those its targets were last drawn
with and nothing rebuilt or drew into them since (a still camera over still objects: the terrain is
not drawn again while the waves move); ``always_run`` draws it anyway.

``Shared`` holds what several passes use: the device and its features, the colour format, the Frame
uniform buffer, the surface models, the scene objects and the samplers, with their binding names.
A pass that includes the surface model's chunk builds one :class:`Program` per model (its shader,
layout, bind groups and pipelines), on first use, and takes the frame's (``frame.surface_model``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from operator import attrgetter

import wgpu

from ..bindings import BindGroupCache, Bindings
from ..shaders import load_wgsl
from ..targets import COLOR, DEPTH_FORMAT, SAMPLED, TargetSpec

# Reads (Pass.reads) that are not a scene parameter, a Frame value or a target.
PLAN = "plan"      # the draws the pass's plan(frame) worked out (ObjectDraws.key)
MOVING = "moving"  # what no key holds: the pass is drawn every frame
# The frame's views (views.View.shows) that draw the scene, and those that show one target.
SCENE_VIEWS = ("frame", "water")
TARGET_VIEWS = ("target",)
ALL_VIEWS = SCENE_VIEWS + TARGET_VIEWS
# The water G-buffer: rest position xz (and a vertex normal's xz), float32 since positions reach
# thousands of units.
SURFACE_FORMAT = wgpu.TextureFormat.rgba32float
# The frame's colour target (or the caller's view, a window's swap-chain texture): the composite
# copies the main pass's objects into it and draws over them, the target views draw into it.
# COPY_SRC: Renderer.render reads it back; COPY_DST: the composite's copy.
COLOUR_USAGE = SAMPLED | wgpu.TextureUsage.COPY_SRC | wgpu.TextureUsage.COPY_DST
COLOUR = TargetSpec("colour", COLOR, "screen", COLOUR_USAGE)
# The local reflection and refraction targets (passes/local.py) and the objects' pipelines drawing
# into them: display values, which the water mixes as they are.
LOCAL_COLOR_FORMAT = wgpu.TextureFormat.rgba8unorm
ALPHA_BLEND = {
    "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
}


def depth_state(write: bool, compare: str = "greater") -> dict:
    """Reversed-Z: nearer is greater, cleared to 0 (infinitely far)."""
    return {"format": DEPTH_FORMAT, "depth_write_enabled": write, "depth_compare": compare}


def main_targets(color_format, writes: str) -> list[dict]:
    """The main pass's colour attachments (colour, G-buffer) for a pipeline that ``writes`` "color"
    (the objects) or "surface" (the water grid); the other is masked."""
    return [
        {"format": color_format, "write_mask": wgpu.ColorWrite.ALL if writes == "color" else 0},
        {"format": SURFACE_FORMAT, "write_mask": wgpu.ColorWrite.ALL if writes == "surface" else 0},
    ]


@dataclass
class Shared:
    ctx: object
    color_format: str
    frame_buffer: object
    surfaces: dict  # surface model by name (surface/__init__.py)
    objects: object  # passes/objects.SceneObjects
    samplers: dict = field(default_factory=dict)

    @property
    def device(self):
        return self.ctx.device

    def resources(self, surface=None) -> dict:
        """Everything bindable that is not a target, by binding name (with ``surface``'s, a model)."""
        return {"frame": self.frame_buffer, **(surface.resources() if surface else {}), **self.samplers}


@dataclass
class Program:
    """A pass's shader for one surface model: its bindings, module, pipeline layout, bind groups and
    the pipelines built from them (by whatever key the pass uses: constants, wireframe)."""

    bindings: Bindings
    module: object
    layout: object
    groups: BindGroupCache
    pipelines: dict = field(default_factory=dict)


class Pass:
    name = ""
    runs = "every frame"  # when it runs, in words (the README's table)
    writes: tuple = ()
    render_passes = 1
    shows = ALL_VIEWS
    bindings = Bindings()

    def __init__(self, shared: Shared):
        self.shared, self.device = shared, shared.device

    reads: tuple[str, ...] = (MOVING,)
    draws = None  # what plan(frame) worked out this frame (PLAN reads its key)

    def reads_of(self, frame) -> tuple[str, ...]:
        """What the pass reads this frame (``reads``; a pass whose reads depend on the frame says so here)."""
        return self.reads

    def needed(self, frame) -> bool:
        return True

    def plan(self, frame) -> None:
        """Work out what recording this frame draws (nothing to work out by default)."""

    def record(self, encoder, frame, targets, timer) -> None:
        raise NotImplementedError

    # -- helpers for passes that bind one group of resources and targets -------------------------

    def shader(self, filename: str, defines: dict | None = None):
        """The pass's WGSL module, its ``{{BINDINGS}}`` written from ``self.bindings``."""
        return self.device.create_shader_module(
            label=self.name, code=load_wgsl(filename, {"BINDINGS": self.bindings.wgsl(), **(defines or {})}))

    def group_cache(self) -> BindGroupCache:
        layout = self.bindings.layout(self.device)
        self.pipeline_layout = self.device.create_pipeline_layout(bind_group_layouts=[layout])
        return BindGroupCache(self.bindings, layout)

    def program(self, surface, filename: str, bindings: Bindings, defines: dict | None = None,
                variant: str = "") -> Program:
        """This pass's :class:`Program` for the surface model ``surface`` (and the pass's own
        ``variant`` of it, if it has several), built on first use."""
        programs = self.__dict__.setdefault("_programs", {})
        key = (surface.name, variant)
        if key not in programs:
            label = f"{self.name} ({' '.join(filter(None, (surface.name, variant)))})"
            module = self.device.create_shader_module(label=label, code=load_wgsl(
                filename, {"BINDINGS": bindings.wgsl(), "SURFACE_CHUNK": surface.chunk, **surface.chunk_defines,
                           **(defines or {})}))
            layout = bindings.layout(self.device)
            programs[key] = Program(bindings, module, self.device.create_pipeline_layout(bind_group_layouts=[layout]),
                                    BindGroupCache(bindings, layout))
        return programs[key]

    def flat_pipeline(self, program: Program, vertex_entry: str, fragment_entry: str, constants: dict,
                      target_format) -> wgpu.GPURenderPipeline:
        """``program``'s pipeline drawing ``fragment_entry`` into one ``target_format`` target with no
        depth or blending (a value per pixel: the cone's distances, the depth read-back), one per entry
        and constants, built on first use."""
        key = (fragment_entry, *sorted(constants.items()))
        if key not in program.pipelines:
            program.pipelines[key] = self.device.create_render_pipeline(
                label=f"{self.name} {fragment_entry}", layout=program.layout,
                vertex={"module": program.module, "entry_point": vertex_entry},
                fragment={"module": program.module, "entry_point": fragment_entry, "constants": constants,
                          "targets": [{"format": target_format}]},
                primitive={"topology": "triangle-list"})
        return program.pipelines[key]

    def forget_bind_groups(self) -> None:
        """Drop every bind group made so far (the bench's "naive frame": built again each frame)."""
        for cache in [getattr(self, "groups", None), *(p.groups for p in self.__dict__.get("_programs", {}).values())]:
            if cache is not None:
                cache.clear()

    def surface_group(self, program: Program, frame, targets, **own):
        """The bind group of ``program`` this frame: the frame's surface model's resources, the shared
        ones, the targets it reads (or their stand-ins) and the pass's ``own`` (its buffers, or a
        target bound under another binding's name)."""
        resources = {**self.shared.resources(frame.surface_model), **targets.resources(program.bindings.names),
                     **own}
        return program.groups.get(self.device, resources, self.name)


def read_key(p: Pass, frame, write_counts) -> tuple | None:
    """The values of everything ``p`` reads this frame (Pass.reads), in order: its kept-frame key,
    derived from the declaration alone. None where it reads something MOVING: it is drawn every
    frame. ``write_counts``: how often each target was built or drawn into (Targets.writes)."""
    values = []
    for name in p.reads_of(frame):
        source, _, path = name.partition(".")
        if name == MOVING:
            return None
        if name == PLAN:
            values.append(p.draws.key)
        elif source == "scene":
            values.append(repr(attrgetter(path)(frame.scene)))  # reprs: parameters compare exactly, whatever their type
        elif source == "frame":
            values.append(attrgetter(path)(frame))
        else:
            values.append(write_counts[name])
    return tuple(values)
