"""GPU read-backs of the water surface: the shaders' own WGSL run for chosen inputs.

:class:`SurfaceReadback` returns surface_position() for rest positions (surface.wgsl) and
:class:`RayReadback` surface_hit() for rays (ray_surface.wgsl), each fed by the same uniform
packing as the frame (frame.py), so the tests compare the very code that draws with the float64
references (waves.displace, reference.first_crossing).
"""

from __future__ import annotations

import numpy as np
import wgpu

from .frame import water_uniforms, wave_count
from .shaders import load_wgsl

WORKGROUP = 64  # the compute shaders' @workgroup_size


class _Readback:
    """One compute shader over the water uniforms and the bump heightmap: inputs in, vec4s out."""

    SHADER = ""

    def __init__(self, renderer):
        self.renderer = renderer
        device = self.device = renderer.device
        self.module = device.create_shader_module(code=load_wgsl(self.SHADER))
        self.pipelines = {}
        self.uniforms = device.create_buffer(size=renderer.water.uniforms.size,
                                             usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def pipeline(self, constants: dict):
        """The compute pipeline for these pipeline constants (``wave_count`` and the shader's own)."""
        key = tuple(sorted(constants.items()))
        if key not in self.pipelines:
            self.pipelines[key] = self.device.create_compute_pipeline(
                layout="auto", compute={"module": self.module, "entry_point": "cs_main", "constants": constants})
        return self.pipelines[key]

    def run(self, scene, camera, inputs: np.ndarray, outputs: int, constants: dict | None = None,
            invocations: int | None = None) -> np.ndarray:
        """(outputs, 4) float32 results of the shader over float32 ``inputs``, for ``scene`` seen by
        ``camera``, from ``invocations`` threads (one per output unless given)."""
        device = self.device
        device.queue.write_buffer(self.uniforms, 0, water_uniforms(scene, camera, None, scene.water.grid).tobytes())
        source = device.create_buffer_with_data(data=np.ascontiguousarray(inputs, dtype=np.float32),
                                                usage=wgpu.BufferUsage.STORAGE)
        out = device.create_buffer(size=outputs * 16, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        water = self.renderer.water
        pipeline = self.pipeline({"wave_count": wave_count(scene), **(constants or {})})
        group = device.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
            {"binding": 0, "resource": {"buffer": self.uniforms}},
            {"binding": 1, "resource": water.bump_sampler},
            {"binding": 2, "resource": water.heightmap},
            {"binding": 3, "resource": {"buffer": source}},
            {"binding": 4, "resource": {"buffer": out}},
        ])
        encoder = device.create_command_encoder()
        cpass = encoder.begin_compute_pass()
        cpass.set_pipeline(pipeline)
        cpass.set_bind_group(0, group)
        cpass.dispatch_workgroups(-(-(invocations or outputs) // WORKGROUP))
        cpass.end()
        device.queue.submit([encoder.finish()])
        return np.frombuffer(device.queue.read_buffer(out), dtype=np.float32).reshape(-1, 4)


class SurfaceReadback(_Readback):
    SHADER = "displace.wgsl"

    def positions(self, scene, xz_world) -> np.ndarray:
        """World-space surface points (N, 3) for world rest positions ``xz_world`` (N, 2), as the GPU computes them."""
        camera = self.renderer.camera(scene)
        origin = camera.origin[[0, 2]]
        local = np.asarray(xz_world, dtype=np.float64) - origin
        result = self.run(scene, camera, local, len(local))[:, :3].astype(np.float64)
        result[:, [0, 2]] += origin
        return result


class RayReadback(_Readback):
    SHADER = "ray_readback.wgsl"

    def hits(self, scene, camera, eye, dirs, t_near, constants: dict | None = None):
        """surface_hit() for camera-relative rays from ``eye`` along unit ``dirs`` (N, 3), beyond
        ``t_near`` (one or N), as the GPU solves them: hit (N,) bool, t (N,), camera-relative
        rest position (N, 2), normal (N, 3), float64. ``constants``: the solver's pipeline
        constants (ray_march_steps, ...), else its defaults."""
        dirs = np.asarray(dirs, dtype=np.float64)
        rays = np.zeros((len(dirs), 2, 4))
        rays[:, 0, :3], rays[:, 0, 3] = eye, t_near
        rays[:, 1, :3] = dirs
        out = self.run(scene, camera, rays.reshape(-1, 4), 2 * len(dirs), constants, len(dirs)).astype(np.float64)
        out = out.reshape(-1, 2, 4)
        return out[:, 0, 0] > 0.5, out[:, 0, 1], out[:, 0, 2:], out[:, 1, :3]
