"""Main pass: the sky background, then the scene objects, then the alpha-blended water.

Reads: the sky cube, the frame uniforms and, for the water, the local reflection/refraction
targets and the depth pre-pass. Writes: the colour target and its depth (reversed-Z, cleared
to 0 = infinitely far). One render pass, because all three draw into the same attachments.
"""

from __future__ import annotations

import wgpu

from ..shaders import load_wgsl

DEPTH_FORMAT = wgpu.TextureFormat.depth32float
ALPHA_BLEND = {
    "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
}


def depth_state(write: bool, compare: str = "greater") -> dict:
    return {"format": DEPTH_FORMAT, "depth_write_enabled": write, "depth_compare": compare}


class SkyBackground:
    """The sky cube behind everything: no depth write, so every later draw passes in front."""

    def __init__(self, device, color_format, frame_buffer, sampler):
        module = device.create_shader_module(code=load_wgsl("sky_background.wgsl"))
        self.device = device
        self.frame_buffer, self.sampler = frame_buffer, sampler
        self.pipeline = device.create_render_pipeline(
            label="sky background",
            layout="auto",
            vertex={"module": module, "entry_point": "vs_main"},
            fragment={"module": module, "entry_point": "fs_main", "targets": [{"format": color_format}]},
            primitive={"topology": "triangle-list"},
            depth_stencil=depth_state(False, "always"),
        )
        self.bound_cube = self.bind_group = None

    def draw(self, rpass, sky_cube) -> None:
        if sky_cube is not self.bound_cube:  # a new cube (size or seed changed): bind it once
            self.bind_group = self.device.create_bind_group(layout=self.pipeline.get_bind_group_layout(0), entries=[
                {"binding": 0, "resource": {"buffer": self.frame_buffer}},
                {"binding": 1, "resource": self.sampler},
                {"binding": 2, "resource": sky_cube},
            ])
            self.bound_cube = sky_cube
        rpass.set_pipeline(self.pipeline)
        rpass.set_bind_group(0, self.bind_group)
        rpass.draw(3)
