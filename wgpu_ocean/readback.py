"""GPU read-back of the water surface: the shader's own surface_position() for chosen points.

The tests compare it with the float64 reference (waves.displace), so they check the very WGSL
that the water geometry and the composite use (surface.wgsl), fed by the same uniform packing (frame.py).
"""

from __future__ import annotations

import numpy as np
import wgpu

from .frame import water_uniforms, wave_count
from .shaders import load_wgsl


class SurfaceReadback:
    def __init__(self, renderer):
        self.renderer = renderer
        device = self.device = renderer.device
        self.module = device.create_shader_module(code=load_wgsl("displace.wgsl"))
        self.pipelines = {}
        self.uniforms = device.create_buffer(size=renderer.water.uniforms.size,
                                             usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def pipeline(self, waves: int):
        """The read-back for ``waves`` active waves (a pipeline constant of surface.wgsl)."""
        if waves not in self.pipelines:
            self.pipelines[waves] = self.device.create_compute_pipeline(
                layout="auto", compute={"module": self.module, "entry_point": "cs_main", "constants": {"wave_count": waves}})
        return self.pipelines[waves]

    def positions(self, scene, xz_world) -> np.ndarray:
        """World-space surface points (N, 3) for world rest positions ``xz_world`` (N, 2), as the GPU computes them."""
        camera = self.renderer.camera(scene)
        origin = camera.origin[[0, 2]]
        local = np.ascontiguousarray(np.asarray(xz_world, dtype=np.float64) - origin, dtype=np.float32)
        device = self.device
        device.queue.write_buffer(self.uniforms, 0, water_uniforms(scene, camera, None, scene.water.grid).tobytes())
        rest = device.create_buffer_with_data(data=local, usage=wgpu.BufferUsage.STORAGE)
        out = device.create_buffer(size=len(local) * 16, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        water = self.renderer.water
        pipeline = self.pipeline(wave_count(scene))
        group = device.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
            {"binding": 0, "resource": {"buffer": self.uniforms}},
            {"binding": 1, "resource": water.bump_sampler},
            {"binding": 2, "resource": water.heightmap},
            {"binding": 3, "resource": {"buffer": rest}},
            {"binding": 4, "resource": {"buffer": out}},
        ])
        encoder = device.create_command_encoder()
        cpass = encoder.begin_compute_pass()
        cpass.set_pipeline(pipeline)
        cpass.set_bind_group(0, group)
        cpass.dispatch_workgroups(-(-len(local) // 64))
        cpass.end()
        device.queue.submit([encoder.finish()])
        result = np.frombuffer(device.queue.read_buffer(out), dtype=np.float32).reshape(-1, 4)[:, :3].astype(np.float64)
        result[:, [0, 2]] += origin
        return result
