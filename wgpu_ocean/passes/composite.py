"""Composite pass: the water's nine shading layers and the sky, one full-screen triangle.

Reads: the water G-buffer, the main depth (attached read-only: it selects the pixels), the depth pre-pass, the
local reflection and refraction targets (1x1 "nothing" stand-ins when skipped), the sky cube,
the heightmap. Writes: the colour target, blended over the objects the main pass drew.
Runs: every frame, after the main pass. A pass of its own because shading once per pixel here
costs a fraction of shading the grid's pixel-sized triangles (see wgsl/water.wgsl), and because
it reads what the main pass wrote.
"""

from __future__ import annotations

import wgpu

from ..shaders import load_wgsl
from .main_pass import ALPHA_BLEND, DEPTH_FORMAT

NAME = "composite"
FRAGMENT = wgpu.ShaderStage.FRAGMENT


class Composite:
    def __init__(self, device, color_format, frame_buffer, water, sky_sampler):
        self.device = device
        self.frame_buffer, self.water, self.sky_sampler = frame_buffer, water, sky_sampler
        module = device.create_shader_module(code=load_wgsl("composite.wgsl"))

        def texture(binding, sample_type="float", dimension="2d"):
            return {"binding": binding, "visibility": FRAGMENT,
                    "texture": {"sample_type": sample_type, "view_dimension": dimension}}

        self.layout = device.create_bind_group_layout(entries=[
            {"binding": 0, "visibility": FRAGMENT, "buffer": {"type": "uniform"}},
            {"binding": 1, "visibility": FRAGMENT, "buffer": {"type": "uniform"}},
            {"binding": 2, "visibility": FRAGMENT, "sampler": {"type": "filtering"}},
            texture(3),
            {"binding": 4, "visibility": FRAGMENT, "sampler": {"type": "filtering"}},
            texture(5, dimension="cube"),
            texture(6), texture(7), texture(8, "depth"),
            texture(9, "unfilterable-float"),
        ])
        self.module, self.color_format = module, color_format
        self.pipeline_layout = device.create_pipeline_layout(bind_group_layouts=[self.layout])
        self.pipelines = {}
        self.groups = {}

    def pipelines_for(self, wave_count: int) -> list:
        """The sky and water draws for ``wave_count`` waves (a pipeline constant, see surface.wgsl)."""
        if wave_count not in self.pipelines:
            # The full-screen triangle lies at depth 0: "greater-equal" keeps the cleared (empty) pixels,
            # "less" every pixel the main pass drew into.
            self.pipelines[wave_count] = [
                self.device.create_render_pipeline(
                    label=f"composite {entry}", layout=self.pipeline_layout,
                    vertex={"module": self.module, "entry_point": "vs_main"},
                    fragment={"module": self.module, "entry_point": entry, "constants": {"wave_count": wave_count},
                              "targets": [{"format": self.color_format, "blend": ALPHA_BLEND}]},
                    primitive={"topology": "triangle-list"},
                    depth_stencil={"format": DEPTH_FORMAT, "depth_write_enabled": False, "depth_compare": compare},
                )
                for entry, compare in (("fs_sky", "greater-equal"), ("fs_water", "less"))
            ]
        return self.pipelines[wave_count]

    def bind_group(self, sky_cube, reflection, refraction, scene_depth, surface):
        """The bind group over these views, built once per combination (targets change only on resize)."""
        views = (sky_cube, reflection, refraction, scene_depth, surface)
        key = tuple(id(v) for v in views)
        if key not in self.groups:
            water = self.water
            group = self.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 0, "resource": {"buffer": self.frame_buffer}},
                {"binding": 1, "resource": {"buffer": water.uniforms}},
                {"binding": 2, "resource": water.bump_sampler},
                {"binding": 3, "resource": water.heightmap},
                {"binding": 4, "resource": self.sky_sampler},
                *({"binding": b, "resource": v} for b, v in zip(range(5, 10), views)),
            ])
            self.groups[key] = (group, views)  # the views stay alive while their id is a key
        return self.groups[key][0]

    def forget_targets(self) -> None:
        self.groups = {}

    def record(self, encoder, color_view, depth_view, group, wave_count: int, timer) -> None:
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": color_view, "load_op": "load", "store_op": "store"}],
            depth_stencil_attachment={"view": depth_view, "depth_read_only": True},
            timestamp_writes=timer.writes(NAME),
        )
        rpass.set_bind_group(0, group)
        for pipeline in self.pipelines_for(wave_count):
            rpass.set_pipeline(pipeline)
            rpass.draw(3)
        rpass.end()
