"""Water geometry: the projected grid, displaced by Gerstner waves, bumps and bounce.

Reads: the frame and water uniforms, the noise heightmap. Writes: the water G-buffer (rest
position per pixel; see wgsl/water.wgsl for why the shading is not done here) and the depth.
Runs: inside the main pass, whenever the camera's frustum meets the water's slab.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .. import assets
from ..shaders import load_wgsl, struct_dtype
from ..vertex_order import grid_cells, grid_stride
from .main_pass import depth_state, main_targets

# The original sampled its 2-D textures with mirrored repeat: the bump noise tiles as tile, mirror
# image, tile..., so its uv period is 2 (frame.py and reference.py reduce uv modulo this).
BUMP_ADDRESS_MODE = "mirror-repeat"
BUMP_UV_PERIOD = 2.0


def grid_indices(n: int, stride: int) -> np.ndarray:
    """Two triangles per cell of the n x n grid, in the cache-friendly order of vertex_order.py."""
    a, b, c, d = grid_cells(n, stride).T
    return np.stack([a, b, c, b, d, c], axis=1).ravel()


def bump_heightmap() -> np.ndarray:
    return assets.asset("noise")


def bump_sampler(device):
    return device.create_sampler(mag_filter="linear", min_filter="linear",
                                 address_mode_u=BUMP_ADDRESS_MODE, address_mode_v=BUMP_ADDRESS_MODE)


def upload_heightmap(ctx, heights):
    """The bump heightmap, float32 where the adapter can filter it, else float16."""
    if ctx.has("float32-filterable"):
        fmt, data = wgpu.TextureFormat.r32float, heights.astype(np.float32)
    else:
        fmt, data = wgpu.TextureFormat.r16float, heights.astype(np.float16)
    rows, columns = heights.shape
    texture = ctx.device.create_texture(label="bump heightmap", size=(columns, rows, 1), format=fmt,
                                        usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    ctx.device.queue.write_texture({"texture": texture}, np.ascontiguousarray(data),
                                   {"bytes_per_row": columns * data.itemsize}, (columns, rows, 1))
    return texture.create_view()


class WaterSurface:
    name = "water"

    def __init__(self, ctx, color_format, frame_buffer, heightmap_view, bump_sampler):
        device = ctx.device
        self.device = device
        self.color_format = color_format
        self.module = device.create_shader_module(code=load_wgsl("water.wgsl"))
        self.uniforms = device.create_buffer(size=struct_dtype("Water").itemsize,
                                             usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.heightmap = heightmap_view
        self.bump_sampler = bump_sampler
        both = wgpu.ShaderStage.VERTEX | wgpu.ShaderStage.FRAGMENT
        # Explicit, so the fill and wireframe pipelines share the bind group.
        layout = device.create_bind_group_layout(entries=[
            {"binding": 0, "visibility": both, "buffer": {"type": "uniform"}},
            {"binding": 1, "visibility": both, "buffer": {"type": "uniform"}},
            {"binding": 2, "visibility": wgpu.ShaderStage.VERTEX, "sampler": {"type": "filtering"}},
            {"binding": 3, "visibility": wgpu.ShaderStage.VERTEX, "texture": {"sample_type": "float"}},
        ])
        self.pipeline_layout = device.create_pipeline_layout(bind_group_layouts=[layout])
        self.bind_group = device.create_bind_group(layout=layout, entries=[
            {"binding": 0, "resource": {"buffer": frame_buffer}},
            {"binding": 1, "resource": {"buffer": self.uniforms}},
            {"binding": 2, "resource": bump_sampler},
            {"binding": 3, "resource": heightmap_view},
        ])
        self.pipelines = {}
        self.grid_n = None
        self.index_buffer = None
        self.visible = False
        self.wave_count = 0
        self.vertex_normals = False

    def pipeline(self, wireframe: bool = False):
        """The fill pipeline, or the wireframe one (``polygon-mode-line``), for this frame's wave count
        and normal mode (pipeline constants: see surface.wgsl), built on first use."""
        key = (wireframe, self.wave_count, self.vertex_normals)
        if key not in self.pipelines:
            # The projector can mirror the grid, so its winding says nothing about facing.
            primitive = {"topology": "triangle-list", "cull_mode": "none"}
            if wireframe:
                primitive["polygon_mode"] = "Line"  # wgpu-py 0.32 maps only "Line"; "line" silently fills
            self.pipelines[key] = self.device.create_render_pipeline(
                label="water wireframe" if wireframe else "water",
                layout=self.pipeline_layout,
                vertex={"module": self.module, "entry_point": "vs_main",
                        "constants": {"wave_count": self.wave_count, "vertex_normals": float(self.vertex_normals)}},
                fragment={"module": self.module, "entry_point": "fs_main",
                          "targets": main_targets(self.color_format, "surface")},
                primitive=primitive,
                depth_stencil=depth_state(True),
            )
        return self.pipelines[key]

    def _ensure_grid(self, n: int) -> None:
        if n != self.grid_n:
            self.grid_stride = grid_stride(n)
            indices = grid_indices(n, self.grid_stride)
            self.index_buffer = self.device.create_buffer_with_data(data=indices, usage=wgpu.BufferUsage.INDEX)
            self.index_count = len(indices)
            self.grid_n = n

    def update(self, uniforms: np.ndarray, visible: bool, wave_count: int, vertex_normals: bool) -> None:
        self.visible = visible
        self.wave_count, self.vertex_normals = wave_count, vertex_normals
        self._ensure_grid(int(uniforms["grid_n"]))
        uniforms["grid_stride"] = self.grid_stride
        self.device.queue.write_buffer(self.uniforms, 0, uniforms.tobytes())

    def draw(self, rpass, wireframe: bool = False) -> None:
        if not self.visible:
            return
        rpass.set_pipeline(self.pipeline(wireframe))
        rpass.set_bind_group(0, self.bind_group)
        rpass.set_index_buffer(self.index_buffer, wgpu.IndexFormat.uint32)
        rpass.draw_indexed(self.index_count)
