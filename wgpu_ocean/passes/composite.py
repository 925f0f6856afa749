"""Composite pass: the water's shading layers and the sky, once per pixel.

Reads: ``local_reflection`` and ``local_refraction`` (1x1 stand-ins when skipped), ``sky_cube``,
the surface model's chunk and resources, and where the water is, by the frame's geometry:

    grid    ``water_surface`` (the projected grid's G-buffer), ``depth`` (attached read-only: it
            selects the pixels) and ``scene_depth`` (the depth pre-pass: what lies behind)
    pixel   ``depth`` (sampled: the main pass drew only the objects); each pixel's view ray is
            solved against the surface (wgsl/ray_surface.wgsl) in the rows that can see the
            water (Frame.water_rows, a scissor), the sky drawn in the others (from above the
            water blended over the objects' clear alpha, SKY_OVER_CLEAR: no depth read)

Writes: ``colour``: the main pass's ``objects_colour`` copied in, then the water and the sky blended
over it. Runs: whenever the frame shows the scene. A pass of its own because shading once per pixel here costs a fraction of shading the
grid's pixel-sized triangles (see wgsl/water.wgsl), and because it reads what the main pass wrote.

The water's shading is :data:`LAYERS`, in order: each a WGSL chunk ``wgsl/layers/NAME.wgsl``
defining ``layer_NAME(w: ptr<function, WaterPixel>)``, which reads what the layers before it
wrote into the pixel's state and adds its own, plus the bindings it samples. A new layer (foam,
say) is a file and a line here; a water debug view is a line in views.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import wgpu

from .. import views
from ..bindings import FRAGMENT, VERTEX, Bindings, sampler, texture, uniform
from ..shaders import struct_dtype
from .base import ALPHA_BLEND, COLOUR, MOVING, SCENE_VIEWS, Pass, depth_state
from . import cone

# Renderer.read_depth's target where the composite solves the water: one float a pixel.
DEPTH_READBACK_FORMAT = wgpu.TextureFormat.r32float
# The original's tint colours (display values, as every colour the shaders see).
DEEP_TINT = (0.0, 0.341, 0.482)
SHALLOW_TINT = (0.3, 0.941, 0.903)
# The pixel geometry's sky from above the water: drawn where the objects' colour is still clear
# (alpha 0), the objects kept where they are (alpha 1), so the sky draw needs no depth read.
SKY_OVER_CLEAR = {
    "color": {"src_factor": "one-minus-dst-alpha", "dst_factor": "one", "operation": "add"},
    "alpha": {"src_factor": "one-minus-dst-alpha", "dst_factor": "one", "operation": "add"},
}
# The foam's lace (composite.wgsl's foam_lace_noise): value noise repeating every LACE_CELLS cells,
# a cell FOAM_LACE_CELL world units for the lace, WHITECAP_LACE_CELL for the whitecaps' coarse one.
# The render origin is reduced modulo each period on the CPU; the WGSL's constants are written from these.
LACE_CELLS = 64
FOAM_LACE_CELL = 0.25
WHITECAP_LACE_CELL = 1.5
FOAM_LACE_PERIOD = LACE_CELLS * FOAM_LACE_CELL
WHITECAP_LACE_PERIOD = LACE_CELLS * WHITECAP_LACE_CELL
# The depth-tested water draw's plane (composite_pixel.wgsl's vs_view_rays_over_slab) lies this
# fraction of the eye's height over the slab above it, beyond the solve's own margin, so that no
# rounding of its depth or the objects' skips a pixel whose ray can reach the water: a part in a
# thousand of the view depth, against float32's few in ten million.
SLAB_PLANE_GAP = 1e-3
# The depth-tested water draw's bands of rows, each at its nearest row's depth, on multiples of this
# many rows: shorter bands skip more of what the objects hide. Lavapipe bins in 64-pixel tiles and
# shades a tile the draw covers whole faster than one it covers in part: bands of 16 rows not on
# tile edges cost the default frame 7 ms (in 105), of 16, 32 or 64 on them about 1.
SLAB_BAND_ROWS = 32


def lace_constants() -> str:
    """The lace's sizes as composite.wgsl's ``const`` declarations."""
    return (f"const FOAM_LACE_CELLS: i32 = {LACE_CELLS};\nconst FOAM_LACE_CELL: f32 = {FOAM_LACE_CELL!r};\n"
            f"const WHITECAP_LACE_CELL: f32 = {WHITECAP_LACE_CELL!r};")


@dataclass(frozen=True)
class Layer:
    name: str
    doc: str
    bindings: tuple = ()


LAYERS = (
    Layer("tint", "shallow to deep by the depth behind the water, dimmed at night"),
    Layer("refraction", "the local refraction target, bent by the normal", (texture("local_refraction"),)),
    Layer("clarity", "the refracted scene through the tint, by clarity and depth"),
    Layer("sky_reflection", "the sky cube in the reflected direction", (sampler("sky_sampler"), texture("sky_cube", "cube"))),
    Layer("sun", "the sun's highlight around the reflected direction"),
    Layer("local_reflection", "the local reflection target over the sky", (texture("local_reflection"),)),
    Layer("fresnel", "Schlick Fresnel (F0 = 0.02) between transmission and reflection"),
    Layer("subsurface", "sunlight through the thin crests towards the eye, seen against the sun (water.subsurface)"),
    Layer("whitecaps", "foam where the spectrum sea's crests break, trailing behind them (foam.whitecaps)"),
    Layer("shore_foam", "a lace of foam where the water is shallow over objects, by the depth delta (foam.shore)"),
    Layer("soft_edges", "alpha fading out where the water meets geometry"),
    Layer("fog", "towards the fog colour with distance"),
)


def pipeline_constants(frame, layers=LAYERS) -> dict:
    """The composite's pipeline constants this frame: the surface model's, those of ``layers``,
    whether the eye is under the water, and the per-pixel solve's probe count where it runs."""
    constants = {**frame.surface_model.constants(frame.surface), **layer_constants(frame, layers),
                 "eye_underwater": float(frame.underwater)}
    if frame.geometry == "pixel":
        constants["ray_steps"] = frame.scene.water.ray_steps
        constants["cone_tile"] = float(cone.CONE_TILE)
    return constants


def slab_plane_drop(frame) -> float:
    """The height of the depth-tested water draw's plane (just over the water's slab) less the
    eye's: negative where the eye is above it, which is where that draw can apply."""
    eye_y = float(frame.camera.local_position[1])
    return frame.slab_top + SLAB_PLANE_GAP * (eye_y - frame.slab_top) - eye_y


def slab_bands(first: int, end: int) -> list[tuple[int, int]]:
    """The depth-tested water draw's bands of rows [row, band_end) over [first, end), their inner
    edges on multiples of SLAB_BAND_ROWS."""
    edges = list(range(first - first % SLAB_BAND_ROWS + SLAB_BAND_ROWS, end, SLAB_BAND_ROWS))
    return list(zip([first, *edges], [*edges, end])) if end > first else []


def shading_uniforms(frame) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("Shading", "composite.wgsl"))
    water = frame.scene.water
    u["deep_color"], u["shallow_color"] = (*DEEP_TINT, 1.0), (*SHALLOW_TINT, 1.0)
    u["clarity"], u["tint_depth"], u["soft_edge_depth"] = water.clarity, water.tint_depth, water.soft_edge_depth
    u["visibility"] = water.visibility
    u["view"] = views.water_view_id(frame.view.name)
    u["vertex_normals"] = int(water.vertex_normals)
    foam = frame.scene.foam
    u["foam_color"] = (*foam.color, 1.0)
    u["foam_origin"] = [math.fmod(o, FOAM_LACE_PERIOD) for o in frame.camera.origin[[0, 2]]]
    u["whitecap_origin"] = [math.fmod(o, WHITECAP_LACE_PERIOD) for o in frame.camera.origin[[0, 2]]]
    u["whitecaps"], u["shore"], u["shore_depth"] = foam.whitecaps, foam.shore, foam.shore_depth
    # A crest lets the most light through from this high up: two standard deviations of the spectrum
    # sea's height, Hs / 2 (a third of its 6-sigma reach); a third of the Gerstner waves' reach.
    u["subsurface"], u["crest_height"] = water.subsurface, frame.surface.vertical / 3.0
    u["slab_plane_drop"] = slab_plane_drop(frame)
    return u


def layer_constants(frame, layers=LAYERS) -> dict:
    """The optional layers' pipeline constants (for those in ``layers``): on only where they add
    something, so the water's shading costs nothing more when they do not."""
    foam = frame.scene.foam
    constants = {"subsurface": ("water_subsurface", frame.scene.water.subsurface > 0.0),
                 "whitecaps": ("foam_whitecaps", foam.whitecaps > 0.0 and frame.surface_model.has_whitecaps),
                 "shore_foam": ("foam_shore", foam.shore > 0.0)}
    return {constants[layer.name][0]: float(constants[layer.name][1]) for layer in layers if layer.name in constants}


class CompositePass(Pass):
    name = "composite"
    runs = "when the view shows the scene: the water's layers, and the sky where nothing is"
    shows = SCENE_VIEWS
    writes = (COLOUR,)
    depth_tests_water = True  # the saving "hidden water skipped" (bench --savings turns it off)
    # The saving "march onto near crossings" (ray_surface.wgsl's ray_newton_near; bench --savings turns it off).
    marches_onto_near_crossings = True

    def __init__(self, shared, layers=LAYERS):
        super().__init__(shared)
        self.layers = layers
        self.buffer = self.device.create_buffer(size=struct_dtype("Shading", "composite.wgsl").itemsize,
                                                usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    @property
    def reads(self) -> tuple[str, ...]:
        # MOVING: the surface at the frame's time, into the frame's colour (the caller's view).
        return (MOVING, "objects_colour", "sky_cube", "scene_depth", "water_surface", "depth", "cone_distance",
                *(b.name for layer in self.layers for b in layer.bindings))

    def program_for(self, surface, geometry: str):
        """The composite's shader for a surface model and a water geometry ("grid" or "pixel")."""
        # Grid: the projected grid's G-buffer; pixel: where each tile's rays start (passes/cone.py).
        source = texture("water_surface" if geometry == "grid" else "cone_distance", sample="unfilterable-float")
        bindings = Bindings(
            uniform("frame", "Frame"), uniform("shading", "Shading"), surface.bindings,
            sampler("sky_sampler"), texture("sky_cube", "cube"), texture("scene_depth", sample="depth"),
            source, *(layer.bindings for layer in self.layers),
            visibility=VERTEX | FRAGMENT,  # the vertex stage reads the frame's view rays
        )
        return self.program(surface, "composite.wgsl", bindings, {
            "LAYERS": "\n".join(f'#include "layers/{layer.name}.wgsl"' for layer in self.layers),
            "LAYER_CALLS": "\n".join(f"    layer_{layer.name}(w);" for layer in self.layers),
            "VIEW_SWITCH": views.wgsl_view_switch(),
            "LACE_CONSTANTS": lace_constants(),
            "WATER_SOURCE": f"composite_{geometry}.wgsl",
            "WATER_SOURCE_CHUNKS": '#include "ray_surface.wgsl"' if geometry == "pixel" else "",
        }, variant=self._variant(geometry))

    def _variant(self, geometry: str) -> str:
        # One program per set of layers too (the bench's --layers leaves each out in turn).
        return geometry if self.layers == LAYERS else f"{geometry} layers {','.join(layer.name for layer in self.layers)}"

    def pipelines_for(self, program, constants: dict, geometry: str, tested: bool = False) -> dict:
        """The sky and water draws (by entry name) for the surface's pipeline constants, built on
        first use. Grid: the full-screen triangle lies at depth 0, "greater-equal" keeps the cleared
        (empty) pixels, "less" every pixel the main pass drew into. Pixel: no depth attachment, or
        where ``tested`` (skips_hidden_water) the objects' depth attached read-only: the sky drawn
        whatever it holds, the water on the plane over the slab (vs_view_rays_over_slab), only where
        nothing nearer than that was drawn (greater-equal, reversed Z)."""
        key = (tested, *sorted(constants.items()))
        if key not in program.pipelines:
            compares = ({"fs_sky": "always", "fs_water": "greater-equal"} if tested else
                        {"fs_sky": "greater-equal", "fs_water": "less"} if geometry == "grid" else {"fs_sky": None, "fs_water": None})
            vertices = {"fs_sky": "vs_view_rays", "fs_water": "vs_view_rays_over_slab" if tested else "vs_view_rays"}
            over_clear = geometry == "pixel" and not constants["eye_underwater"]
            blends = {"fs_sky": SKY_OVER_CLEAR if over_clear else ALPHA_BLEND, "fs_water": ALPHA_BLEND}
            program.pipelines[key] = {
                entry: self.device.create_render_pipeline(
                    label=f"composite {entry} ({geometry}{', depth-tested' if tested else ''})", layout=program.layout,
                    vertex={"module": program.module, "entry_point": vertices[entry]},
                    fragment={"module": program.module, "entry_point": entry, "constants": constants,
                              "targets": [{"format": self.shared.color_format, "blend": blends[entry]}]},
                    primitive={"topology": "triangle-list"},
                    depth_stencil=None if compare is None else depth_state(False, compare),
                )
                for entry, compare in compares.items()
            }
        return program.pipelines[key]

    def _group(self, program, frame, targets):
        # Pixel geometry: what lies behind the water is the main pass's depth (objects only).
        behind = {} if frame.geometry == "grid" else {"scene_depth": targets.read("depth")}
        return self.surface_group(program, frame, targets, shading=self.buffer, **behind)

    def record(self, encoder, frame, targets, timer) -> None:
        geometry = frame.geometry
        program = self.program_for(frame.surface_model, geometry)
        self.device.queue.write_buffer(self.buffer, 0, shading_uniforms(frame).tobytes())
        tested = self.skips_hidden_water(frame)
        attached = geometry == "grid" or tested
        depth = {"depth_stencil_attachment": {"view": targets.write("depth"), "depth_read_only": True}} if attached else {}
        # The objects are the main pass's, which it keeps while nothing moves: drawn over a copy.
        encoder.copy_texture_to_texture({"texture": targets.texture("objects_colour")}, {"texture": targets.texture("colour")},
                                        (frame.width, frame.height, 1))
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write("colour"), "load_op": "load", "store_op": "store"}],
            timestamp_writes=timer.writes(self.name), **depth,
        )
        rpass.set_bind_group(0, self._group(program, frame, targets))
        pipelines = self.pipelines_for(program, self.constants(frame), geometry, tested)
        if geometry == "grid":
            for pipeline in pipelines.values():
                rpass.set_pipeline(pipeline)
                rpass.draw(3)
        else:
            first, end = frame.water_rows
            # Depth-tested, the water is drawn in bands (slab_bands), the instance index each one's end.
            water = slab_bands(first, end) if tested else [(first, end)]
            for entry, bands in (("fs_sky", [(0, first), (end, frame.height)]), ("fs_water", water)):
                rpass.set_pipeline(pipelines[entry])
                for row, band_end in bands:
                    if band_end > row:
                        rpass.set_scissor_rect(0, row, frame.width, band_end - row)
                        rpass.draw(3, 1, 0, band_end)
        rpass.end()

    def constants(self, frame) -> dict:
        """This frame's pipeline_constants, the solve's saving "march onto near crossings" off where
        bench --savings turns it off."""
        constants = pipeline_constants(frame, self.layers)
        if frame.geometry == "pixel" and not self.marches_onto_near_crossings:
            constants["ray_newton_near"] = 0.0
        return constants

    def skips_hidden_water(self, frame) -> bool:
        """Whether the water draw is depth-tested (pipelines_for): in the pixel geometry, where
        objects above the water can hide it and the eye is above the slab."""
        return (self.depth_tests_water and frame.geometry == "pixel" and frame.objects_above_water
                and slab_plane_drop(frame) < 0.0)

    def record_depth(self, encoder, frame, targets, view) -> None:
        """Pixel geometry: the frame's depth (the water's where it is in front, else the objects')
        into ``view`` (DEPTH_READBACK_FORMAT, screen size), by the very solve fs_water runs, in
        the same rows (0 elsewhere)."""
        program = self.program_for(frame.surface_model, "pixel")
        rpass = encoder.begin_render_pass(color_attachments=[{"view": view, "load_op": "clear", "store_op": "store",
                                                              "clear_value": (0, 0, 0, 0)}])
        rpass.set_bind_group(0, self._group(program, frame, targets))
        # Pixel geometry: fs_depth, the depth the frame shows, into an r32float target (read-backs).
        rpass.set_pipeline(self.flat_pipeline(program, "vs_view_rays", "fs_depth", self.constants(frame),
                                              DEPTH_READBACK_FORMAT))
        first, end = frame.water_rows
        if end > first:
            rpass.set_scissor_rect(0, first, frame.width, end - first)
            rpass.draw(3)
        rpass.end()
