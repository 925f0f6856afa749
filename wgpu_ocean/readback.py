"""GPU read-backs of the water: the shaders' own WGSL run for chosen inputs.

:class:`SurfaceReadback` returns the surface model's surface_position() for rest positions (its
chunk), :class:`NormalReadback` its surface_normal() and :class:`RayReadback` the per-pixel solve's surface_hit() for rays (ray_surface.wgsl),
each fed by the frame's own uniform packing, so the tests compare the very code that draws with the
float64 twin and reference.first_crossing.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import wgpu

from .bindings import COMPUTE, Bindings, storage, uniform
from .constants import WORKGROUP_SIZE
from .frame import frame_uniforms
from .shaders import load_wgsl, struct_dtype


class _Readback:
    """One compute shader over the surface model's chunk: float32 inputs in, vec4s out."""

    SHADER = ""
    INPUT = "array<vec4<f32>>"

    def __init__(self, renderer):
        self.renderer = renderer
        self.device = renderer.device
        self.programs = {}
        self.frame_buffer = self.device.create_buffer(size=struct_dtype("Frame").itemsize,
                                                      usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def program(self, surface):
        """(bindings, layout, module, pipelines) of the read-back for a surface model, built on first use."""
        if surface.name not in self.programs:
            bindings = Bindings(uniform("frame", "Frame"), surface.bindings, storage("inputs", self.INPUT),
                                storage("outputs", "array<vec4<f32>>", writable=True), visibility=COMPUTE)
            module = self.device.create_shader_module(code=load_wgsl(
                self.SHADER, {"BINDINGS": bindings.wgsl(), "SURFACE_CHUNK": surface.chunk,
                                 **surface.chunk_defines}))
            self.programs[surface.name] = (bindings, bindings.layout(self.device), module, {})
        return self.programs[surface.name]

    def pipeline(self, surface, constants: dict):
        """The read-back for these pipeline constants (the surface's, and the shader's own)."""
        _, layout, module, pipelines = self.program(surface)
        key = tuple(sorted(constants.items()))
        if key not in pipelines:
            pipelines[key] = self.device.create_compute_pipeline(
                layout=self.device.create_pipeline_layout(bind_group_layouts=[layout]),
                compute={"module": module, "entry_point": "cs_main", "constants": constants})
        return pipelines[key]

    def run(self, scene, inputs: np.ndarray, outputs: int, invocations: int, constants: dict | None = None,
            height: int | None = None) -> np.ndarray:
        """(outputs, 4) float32 results of the shader over float32 ``inputs`` for ``scene`` (seen by
        the renderer's camera), from ``invocations`` threads; ``height``: the screen's pixel rows
        the frame uniforms say (the renderer's unless given)."""
        renderer, device = self.renderer, self.device
        frame = renderer.frame(scene)
        if height is not None:
            frame = dataclasses.replace(frame, height=height)
        surface = frame.surface_model
        surface.upload(frame.surface)
        device.queue.write_buffer(self.frame_buffer, 0, frame_uniforms(frame).tobytes())
        bindings, layout, _, _ = self.program(surface)
        source = device.create_buffer_with_data(data=np.ascontiguousarray(inputs, dtype=np.float32),
                                                usage=wgpu.BufferUsage.STORAGE)
        out = device.create_buffer(size=outputs * 16, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        group = bindings.group(device, layout, {**surface.resources(), "frame": self.frame_buffer,
                                                "inputs": source, "outputs": out})
        encoder = device.create_command_encoder()
        cpass = encoder.begin_compute_pass()
        cpass.set_pipeline(self.pipeline(surface, {**surface.constants(frame.surface), **(constants or {})}))
        cpass.set_bind_group(0, group)
        cpass.dispatch_workgroups(-(-invocations // WORKGROUP_SIZE))
        cpass.end()
        device.queue.submit([encoder.finish()])
        return np.frombuffer(device.queue.read_buffer(out), dtype=np.float32).reshape(-1, 4)


class SurfaceReadback(_Readback):
    SHADER = "displace.wgsl"
    INPUT = "array<vec2<f32>>"

    def positions(self, scene, xz_world) -> np.ndarray:
        """World-space surface points (N, 3) for world rest positions ``xz_world`` (N, 2), as the GPU computes them."""
        origin = self.renderer.camera(scene).origin[[0, 2]]
        local = np.asarray(xz_world, dtype=np.float64) - origin
        result = self.run(scene, local, len(local), len(local))[:, :3].astype(np.float64)
        result[:, [0, 2]] += origin
        return result


class NormalReadback(_Readback):
    SHADER = "normal_readback.wgsl"

    def normals(self, scene, xz_world, footprint=0.0) -> np.ndarray:
        """Unit shading normals (N, 3) at world rest positions ``xz_world`` (N, 2) for a pixel of
        ``footprint`` world units (one or N; 0: full detail), as the GPU computes them."""
        local = np.asarray(xz_world, dtype=np.float64) - self.renderer.camera(scene).origin[[0, 2]]
        queries = np.zeros((len(local), 4))
        queries[:, :2], queries[:, 2] = local, footprint
        return self.run(scene, queries, len(local), len(local))[:, :3].astype(np.float64)


class RayReadback(_Readback):
    SHADER = "ray_readback.wgsl"

    def hits(self, scene, eye, dirs, t_near, constants: dict | None = None, height: int | None = None, t_far=None):
        """surface_hit() for camera-relative rays from ``eye`` along unit ``dirs`` (N, 3), beyond
        ``t_near`` (one or N) and short of ``t_far`` (one or N: what lies in front of the water; none
        if not given), as the GPU solves them for ``scene`` (its surface relative to the
        renderer's camera) on a screen ``height`` pixels high (the solve's tolerances are in
        pixels; the renderer's height unless given): hit (N,) bool, t (N,), camera-relative rest
        position (N, 2), normal (N, 3), float64. ``constants``: the solver's pipeline constants
        (ray_steps, ...), else the scene's (water.ray_steps) and the shader's defaults."""
        out = self._solve(scene, eye, dirs, t_near, constants, height, t_far)
        return out[:, 0, 0] > 0.5, out[:, 0, 1], out[:, 0, 2:], out[:, 1, :3]

    def probes(self, scene, eye, dirs, t_near, constants: dict | None = None, height: int | None = None,
               t_far=None) -> np.ndarray:
        """The probes surface_hit() takes for each ray (N,) int, the rays and settings as hits()'s."""
        return self._solve(scene, eye, dirs, t_near, constants, height, t_far)[:, 1, 3].astype(int)

    def _solve(self, scene, eye, dirs, t_near, constants, height, t_far) -> np.ndarray:
        """(N, 2, 4) float64: the read-back's two vec4s a ray (hit, t, rest; normal, probes)."""
        dirs = np.asarray(dirs, dtype=np.float64)
        rays = np.zeros((len(dirs), 2, 4))
        rays[:, 0, :3], rays[:, 0, 3] = eye, t_near
        rays[:, 1, :3] = dirs
        rays[:, 1, 3] = 0.0 if t_far is None else t_far
        constants = {"ray_steps": scene.water.ray_steps, **(constants or {})}
        out = self.run(scene, rays.reshape(-1, 4), 2 * len(dirs), len(dirs), constants, height).astype(np.float64)
        return out.reshape(-1, 2, 4)
