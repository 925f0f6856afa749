"""GPU read-back of the water surface: the surface model's own surface_position() for chosen points.

The tests compare it with the model's float64 twin, so they check the very WGSL chunk that the water
geometry and the composite include, fed by the same uniform packing.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .bindings import COMPUTE, Bindings, storage
from .constants import WORKGROUP_SIZE
from .shaders import load_wgsl


class SurfaceReadback:
    def __init__(self, renderer):
        self.renderer = renderer
        self.device = renderer.device
        self.programs = {}

    def program(self, surface):
        """(bindings, layout, module, pipelines) of the read-back for a surface model, built on first use."""
        if surface.name not in self.programs:
            bindings = Bindings(surface.bindings, storage("rest", "array<vec2<f32>>"),
                                storage("displaced", "array<vec4<f32>>", writable=True), visibility=COMPUTE)
            module = self.device.create_shader_module(code=load_wgsl(
                "displace.wgsl", {"BINDINGS": bindings.wgsl(), "SURFACE_CHUNK": surface.chunk}))
            self.programs[surface.name] = (bindings, bindings.layout(self.device), module, {})
        return self.programs[surface.name]

    def pipeline(self, surface, constants: dict):
        """The read-back for the surface's pipeline constants (its wave count, say)."""
        _, layout, module, pipelines = self.program(surface)
        key = tuple(sorted(constants.items()))
        if key not in pipelines:
            pipelines[key] = self.device.create_compute_pipeline(
                layout=self.device.create_pipeline_layout(bind_group_layouts=[layout]),
                compute={"module": module, "entry_point": "cs_main", "constants": constants})
        return pipelines[key]

    def positions(self, scene, xz_world) -> np.ndarray:
        """World-space surface points (N, 3) for world rest positions ``xz_world`` (N, 2), as the GPU computes them."""
        camera = self.renderer.camera(scene)
        origin = camera.origin[[0, 2]]
        local = np.ascontiguousarray(np.asarray(xz_world, dtype=np.float64) - origin, dtype=np.float32)
        surface, device = self.renderer.surface_for(scene), self.device
        state = surface.prepare(scene, camera)
        surface.upload(state)
        bindings, layout, _, _ = self.program(surface)
        rest = device.create_buffer_with_data(data=local, usage=wgpu.BufferUsage.STORAGE)
        out = device.create_buffer(size=len(local) * 16, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        group = bindings.group(device, layout, {**surface.resources(), "rest": rest, "displaced": out})
        encoder = device.create_command_encoder()
        cpass = encoder.begin_compute_pass()
        cpass.set_pipeline(self.pipeline(surface, surface.constants(state)))
        cpass.set_bind_group(0, group)
        cpass.dispatch_workgroups(-(-len(local) // WORKGROUP_SIZE))
        cpass.end()
        device.queue.submit([encoder.finish()])
        result = np.frombuffer(device.queue.read_buffer(out), dtype=np.float32).reshape(-1, 4)[:, :3].astype(np.float64)
        result[:, [0, 2]] += origin
        return result
