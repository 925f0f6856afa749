"""GPU read-back of the spectrum sea through wgsl/spectrum_surface.wgsl, the chunk the water samples with.

For tests and the bench: the displacement, Jacobian and normal at chosen rest positions, computed
by the chunk's own functions from a SpectrumFFT's textures, so a test of these numbers against the
float64 twin tests the sampling code the water passes include (addressing, cascade sums, mips).
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..bindings import COMPUTE, Bindings, storage
from ..constants import WORKGROUP_SIZE
from ..shaders import load_wgsl, struct_dtype
from .spectrum import BINDINGS, CHUNK, chunk_resources, surface_uniforms

# The chunk's own bindings, declared once (surface/spectrum.py), then the queries and their answers.
READBACK_BINDINGS = Bindings(BINDINGS, storage("queries", "array<vec4<f32>>"),
                             storage("answers", "array<vec4<f32>>", writable=True), visibility=COMPUTE)


class SpectrumReadback:
    def __init__(self, fft):
        self.fft = fft
        device = self.device = fft.device
        self.module = device.create_shader_module(code=load_wgsl(
            "spectrum_readback.wgsl", {"BINDINGS": READBACK_BINDINGS.wgsl(), "SURFACE_CHUNK": CHUNK}))
        self.layout = READBACK_BINDINGS.layout(device)
        self.pipelines = {}  # by the cascade count, a pipeline constant
        self.uniforms = device.create_buffer(size=struct_dtype("SpectrumSurface", CHUNK).itemsize,
                                             usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def pipeline(self, cascades: int):
        if cascades not in self.pipelines:
            self.pipelines[cascades] = self.device.create_compute_pipeline(
                layout=self.device.create_pipeline_layout(bind_group_layouts=[self.layout]),
                compute={"module": self.module, "entry_point": "cs_main", "constants": self.fft.constants(cascades)})
        return self.pipelines[cascades]

    def sample(self, xz_world, footprint=0.0, origin_xz=(0.0, 0.0), cascades: int | None = None) -> dict[str, np.ndarray]:
        """``displacement`` (M, 3), ``jacobian`` (M,), ``normal`` (M, 3), ``whitecaps`` (M,) at world
        rest positions ``xz_world`` (M, 2), summed over the first ``cascades`` (None: all).

        Positions reach the shader camera-relative to ``origin_xz``, as the water passes give them;
        ``footprint`` (scalar or (M,)) is a pixel's size in world units (0: full detail).
        """
        xz = np.asarray(xz_world, dtype=np.float64)
        queries = np.zeros((len(xz), 4), dtype=np.float32)
        queries[:, :2] = xz - np.asarray(origin_xz, dtype=np.float64)
        queries[:, 2] = footprint
        device, fft = self.device, self.fft
        device.queue.write_buffer(self.uniforms, 0, surface_uniforms(fft.model, origin_xz).tobytes())
        source = device.create_buffer_with_data(data=queries, usage=wgpu.BufferUsage.STORAGE)
        answers = device.create_buffer(size=len(xz) * 32, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        pipeline = self.pipeline(fft.cascade_count if cascades is None else cascades)
        group = READBACK_BINDINGS.group(device, self.layout, {**chunk_resources(fft, self.uniforms),
                                                                "queries": source, "answers": answers})
        encoder = device.create_command_encoder()
        cpass = encoder.begin_compute_pass()
        cpass.set_pipeline(pipeline)
        cpass.set_bind_group(0, group)
        cpass.dispatch_workgroups(-(-len(xz) // WORKGROUP_SIZE))
        cpass.end()
        device.queue.submit([encoder.finish()])
        out = np.frombuffer(device.queue.read_buffer(answers), dtype=np.float32).reshape(-1, 2, 4).astype(np.float64)
        return {"displacement": out[:, 0, :3], "jacobian": out[:, 0, 3], "normal": out[:, 1, :3], "whitecaps": out[:, 1, 3]}
