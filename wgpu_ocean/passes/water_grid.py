"""The water as geometry: the projected grid (Johanson 2004), displaced by the surface model.

Drawn inside the main pass (main.py). Reads: the frame uniforms, the grid's corners (computed on
the CPU in float64 each frame, projected_grid.py), the surface model's chunk and resources. Writes:
the water G-buffer (rest position per pixel, see wgsl/water.wgsl for why the shading is not done
here) and the depth. Draws nothing when the camera's frustum misses the water's slab.
"""

from __future__ import annotations

import numpy as np
import wgpu

from ..bindings import FRAGMENT, VERTEX, Bindings, uniform
from ..shaders import struct_dtype
from ..vertex_order import grid_cells, grid_stride
from .base import Pass, depth_state, main_targets


def grid_indices(n: int, stride: int) -> np.ndarray:
    """Two triangles per cell of the n x n grid, in the cache-friendly order of vertex_order.py."""
    a, b, c, d = grid_cells(n, stride).T
    return np.stack([a, b, c, b, d, c], axis=1).ravel()


def grid_uniforms(frame, stride: int) -> np.ndarray:
    """The Grid block: the projected grid's corners, its vertex count and row stride."""
    u = np.zeros((), dtype=struct_dtype("Grid", "water.wgsl"))
    if frame.corners is not None:
        u["corners"] = frame.corners
    u["grid_n"], u["grid_stride"] = frame.scene.water.grid, stride
    return u


class WaterGrid(Pass):
    """Not a pass of its own (it draws into the main pass), but built like one: its bindings are
    the frame, the grid and the frame's surface model's."""

    name = "water"

    def __init__(self, shared):
        super().__init__(shared)
        self.buffer = self.device.create_buffer(size=struct_dtype("Grid", "water.wgsl").itemsize,
                                                usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.grid_n = None
        self.index_buffer = None

    def program_for(self, surface):
        bindings = Bindings(uniform("frame", "Frame"), uniform("grid", "Grid"), surface.bindings,
                            visibility=VERTEX | FRAGMENT)
        return self.program(surface, "water.wgsl", bindings)

    def pipeline(self, program, frame, wireframe: bool):
        """The fill or wireframe (``polygon-mode-line``) pipeline for this frame's surface constants
        and normal mode (pipeline constants: a uniform-steered branch makes lavapipe recompile the
        vertex shader at every draw), built on first use."""
        constants = {**frame.surface_model.constants(frame.surface),
                     "vertex_normals": float(frame.scene.water.vertex_normals)}
        key = (wireframe, tuple(sorted(constants.items())))
        if key not in program.pipelines:
            # The projector can mirror the grid, so its winding says nothing about facing.
            primitive = {"topology": "triangle-list", "cull_mode": "none"}
            if wireframe:
                primitive["polygon_mode"] = "Line"  # wgpu-py 0.32 maps only "Line"; "line" silently fills
            program.pipelines[key] = self.device.create_render_pipeline(
                label="water wireframe" if wireframe else "water",
                layout=program.layout,
                vertex={"module": program.module, "entry_point": "vs_main", "constants": constants},
                fragment={"module": program.module, "entry_point": "fs_main",
                          "targets": main_targets(self.shared.color_format, "surface")},
                primitive=primitive,
                depth_stencil=depth_state(True),
            )
        return program.pipelines[key]

    def _ensure_grid(self, n: int) -> None:
        if n != self.grid_n:
            self.grid_stride = grid_stride(n)
            indices = grid_indices(n, self.grid_stride)
            self.index_buffer = self.device.create_buffer_with_data(data=indices, usage=wgpu.BufferUsage.INDEX)
            self.index_count = len(indices)
            self.grid_n = n

    def draw(self, rpass, frame, targets, wireframe: bool = False) -> None:
        if frame.corners is None:
            return
        self._ensure_grid(frame.scene.water.grid)
        self.device.queue.write_buffer(self.buffer, 0, grid_uniforms(frame, self.grid_stride).tobytes())
        program = self.program_for(frame.surface_model)
        rpass.set_pipeline(self.pipeline(program, frame, wireframe))
        rpass.set_bind_group(0, self.surface_group(program, frame, targets, grid=self.buffer))
        rpass.set_index_buffer(self.index_buffer, wgpu.IndexFormat.uint32)
        rpass.draw_indexed(self.index_count)
