"""Composite pass: the water's shading layers and the sky, once per pixel.

Reads: ``water_surface`` (the G-buffer), ``depth`` (attached read-only: it selects the pixels),
``scene_depth``, ``local_reflection`` and ``local_refraction`` (1x1 stand-ins when skipped),
``sky_cube``, and the surface model's chunk and resources. Writes: ``colour``, blended over the
objects the main pass drew. Runs: whenever the frame shows the scene. A pass of its own because
shading once per pixel here costs a fraction of shading the grid's pixel-sized triangles (see
wgsl/water.wgsl), and because it reads what the main pass wrote.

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
from ..bindings import Bindings, sampler, texture, uniform
from ..shaders import struct_dtype
from .base import ALPHA_BLEND, COLOUR, SCENE_VIEWS, Pass, depth_state

# The original's tint colours (display values, as every colour the shaders see).
DEEP_TINT = (0.0, 0.341, 0.482)
SHALLOW_TINT = (0.3, 0.941, 0.903)
# World units after which the shoreline foam's lace repeats (layers/shore_foam.wgsl: 64 cells of 0.25).
SHORE_LACE_PERIOD = 16.0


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
    Layer("whitecaps", "foam where the spectrum sea's crests fold, trailing behind them (foam.whitecaps)"),
    Layer("shore_foam", "a lace of foam where the water is shallow over objects, by the depth delta (foam.shore)"),
    Layer("soft_edges", "alpha fading out where the water meets geometry"),
    Layer("fog", "towards the fog colour with distance"),
)


def shading_uniforms(frame) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("Shading", "composite.wgsl"))
    water = frame.scene.water
    u["deep_color"], u["shallow_color"] = (*DEEP_TINT, 1.0), (*SHALLOW_TINT, 1.0)
    u["clarity"], u["tint_depth"], u["soft_edge_depth"] = water.clarity, water.tint_depth, water.soft_edge_depth
    u["visibility"] = water.visibility
    u["view"] = views.water_view_id(frame.view.name)
    u["vertex_normals"] = int(water.vertex_normals)
    u["underwater"] = int(frame.underwater)
    foam = frame.scene.foam
    u["foam_color"] = (*foam.color, 1.0)
    u["foam_origin"] = [math.fmod(o, SHORE_LACE_PERIOD) for o in frame.camera.origin[[0, 2]]]
    u["whitecaps"], u["shore"], u["shore_depth"] = foam.whitecaps, foam.shore, foam.shore_depth
    return u


def layer_constants(frame) -> dict:
    """The foam layers' pipeline constants: on only where they add something, so the water's
    shading costs nothing more when they do not."""
    foam = frame.scene.foam
    return {"foam_whitecaps": float(foam.whitecaps > 0.0 and frame.surface_model.has_whitecaps),
            "foam_shore": float(foam.shore > 0.0)}


class CompositePass(Pass):
    name = "composite"
    runs = "when the view shows the scene: the water's layers, and the sky where nothing is"
    shows = SCENE_VIEWS
    writes = (COLOUR,)

    def __init__(self, shared, layers=LAYERS):
        super().__init__(shared)
        self.layers = layers
        self.buffer = self.device.create_buffer(size=struct_dtype("Shading", "composite.wgsl").itemsize,
                                                usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    @property
    def reads(self) -> tuple[str, ...]:
        return ("sky_cube", "scene_depth", "water_surface", *(b.name for layer in self.layers for b in layer.bindings))

    def program_for(self, surface):
        bindings = Bindings(
            uniform("frame", "Frame"), uniform("shading", "Shading"), surface.bindings,
            sampler("sky_sampler"), texture("sky_cube", "cube"), texture("scene_depth", sample="depth"),
            texture("water_surface", sample="unfilterable-float"), *(layer.bindings for layer in self.layers),
        )
        return self.program(surface, "composite.wgsl", bindings, {
            "LAYERS": "\n".join(f'#include "layers/{layer.name}.wgsl"' for layer in self.layers),
            "LAYER_CALLS": "\n".join(f"    layer_{layer.name}(w);" for layer in self.layers),
            "VIEW_SWITCH": views.wgsl_view_switch(),
        })

    def pipelines_for(self, program, constants: dict) -> list:
        """The sky and water draws for the surface's pipeline constants, built on first use."""
        key = tuple(sorted(constants.items()))
        if key not in program.pipelines:
            # The full-screen triangle lies at depth 0: "greater-equal" keeps the cleared (empty) pixels,
            # "less" every pixel the main pass drew into.
            program.pipelines[key] = [
                self.device.create_render_pipeline(
                    label=f"composite {entry}", layout=program.layout,
                    vertex={"module": program.module, "entry_point": "vs_fullscreen"},
                    fragment={"module": program.module, "entry_point": entry, "constants": constants,
                              "targets": [{"format": self.shared.color_format, "blend": ALPHA_BLEND}]},
                    primitive={"topology": "triangle-list"},
                    depth_stencil=depth_state(False, compare),
                )
                for entry, compare in (("fs_sky", "greater-equal"), ("fs_water", "less"))
            ]
        return program.pipelines[key]

    def record(self, encoder, frame, targets, timer) -> None:
        program = self.program_for(frame.surface_model)
        self.device.queue.write_buffer(self.buffer, 0, shading_uniforms(frame).tobytes())
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write("colour"), "load_op": "load", "store_op": "store"}],
            depth_stencil_attachment={"view": targets.write("depth"), "depth_read_only": True},
            timestamp_writes=timer.writes(self.name),
        )
        rpass.set_bind_group(0, self.surface_group(program, frame, targets, shading=self.buffer))
        constants = {**frame.surface_model.constants(frame.surface), **layer_constants(frame)}
        for pipeline in self.pipelines_for(program, constants):
            rpass.set_pipeline(pipeline)
            rpass.draw(3)
        rpass.end()
