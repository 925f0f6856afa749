"""The renderer: owns the GPU targets and passes, and runs the frame as a short list of passes.

    sky_cubemap   -> sky cube            only when the sky or fog changed
    main          -> colour + depth      sky background, scene objects, water

Screen-sized targets are (re)built in one place, :meth:`Renderer.resize`. Rendering is
camera-relative (see camera.py); all per-frame CPU math is float64 (frame.py, projected_grid.py).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import wgpu

from . import waves as wavemath
from .camera import Camera
from .frame import frame_uniforms, water_uniforms
from .gpu import GpuContext, create_context
from .passes.main_pass import DEPTH_FORMAT, SkyBackground
from .passes.sky_cubemap import SkyCubemapPass
from .passes.water import WaterSurface, upload_heightmap
from .projected_grid import grid_corners
from .shaders import struct_dtype

OFFSCREEN_FORMAT = wgpu.TextureFormat.rgba8unorm_srgb


@dataclass
class FrameStats:
    passes: list[str] = field(default_factory=list)
    cpu_ms: float = 0.0


class Renderer:
    """Renders scenes (params.Scene) into an offscreen target or a given texture view."""

    def __init__(self, width: int = 1024, height: int = 1024, adapter: str | None = None,
                 ctx: GpuContext | None = None, color_format=OFFSCREEN_FORMAT):
        self.ctx = ctx or create_context(adapter)
        device = self.device = self.ctx.device
        self.color_format = color_format
        self.frame_buffer = device.create_buffer(size=struct_dtype("Frame").itemsize,
                                                 usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.sky_sampler = device.create_sampler(mag_filter="linear", min_filter="linear")
        self.bump_sampler = device.create_sampler(mag_filter="linear", min_filter="linear",
                                                  address_mode_u="repeat", address_mode_v="repeat")
        self.sky_cubemap = SkyCubemapPass(device)
        self.background = SkyBackground(device, color_format)
        self.water = WaterSurface(self.ctx, color_format, upload_heightmap(self.ctx), self.bump_sampler)
        self._nothing_color, self._nothing_depth = self._nothing_targets()
        self._bound_cube = None
        self.stats = FrameStats()
        self.width = self.height = 0
        self.resize(width, height)

    # -- targets -------------------------------------------------------------------------------

    def _nothing_targets(self):
        """1x1 stand-ins for skipped passes: no local reflection/refraction, nothing behind the water."""
        usage = wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.RENDER_ATTACHMENT
        color = self.device.create_texture(size=(1, 1, 1), format=wgpu.TextureFormat.rgba8unorm, usage=usage)
        depth = self.device.create_texture(size=(1, 1, 1), format=DEPTH_FORMAT, usage=usage)
        encoder = self.device.create_command_encoder()
        encoder.begin_render_pass(
            color_attachments=[{"view": color.create_view(), "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}],
            depth_stencil_attachment={"view": depth.create_view(), "depth_load_op": "clear", "depth_store_op": "store",
                                      "depth_clear_value": 0.0},
        ).end()
        self.device.queue.submit([encoder.finish()])
        return color.create_view(), depth.create_view()

    def resize(self, width: int, height: int) -> None:
        """Rebuild every screen-sized target; the one place that depends on the viewport size."""
        limit = self.device.limits["max-texture-dimension-2d"]
        for name, value in (("width", width), ("height", height)):
            if not isinstance(value, int) or not 1 <= value <= limit:
                raise ValueError(f"{name} = {value!r} is not allowed: an integer 1..{limit} pixels")
        if (width, height) == (self.width, self.height):
            return
        self.width, self.height = width, height
        self.color_target = self.device.create_texture(
            label="colour", size=(width, height, 1), format=self.color_format,
            usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC | wgpu.TextureUsage.TEXTURE_BINDING,
        )
        self.depth_target = self.device.create_texture(
            label="depth", size=(width, height, 1), format=DEPTH_FORMAT,
            usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC,
        )
        self._bound_cube = None

    def _bind(self) -> None:
        """Bind groups that name targets; rebuilt only when a target they name was replaced."""
        cube = self.sky_cubemap.cube
        if cube is self._bound_cube:
            return
        self.background.bind(self.frame_buffer, self.sky_sampler, cube)
        self.water.bind(self.frame_buffer, self.sky_sampler, cube, self._nothing_color, self._nothing_color,
                        self._nothing_depth)
        self._bound_cube = cube

    # -- the frame -----------------------------------------------------------------------------

    def camera(self, scene) -> Camera:
        return Camera.from_params(scene.camera, self.width / self.height)

    def encode(self, scene, color_view) -> wgpu.GPUCommandBuffer:
        """Record one frame of ``scene`` into ``color_view``; returns the command buffer to submit."""
        passes = []
        encoder = self.device.create_command_encoder(label="frame")
        if self.sky_cubemap.needs_update(scene):
            self.sky_cubemap.record(encoder, scene)
            passes.append(self.sky_cubemap.name)
        self._bind()

        camera = self.camera(scene)
        corners = grid_corners(camera, wavemath.displacement_bound(scene), self.height, wavemath.horizontal_bound(scene))
        self.device.queue.write_buffer(self.frame_buffer, 0, frame_uniforms(scene, camera, self.width, self.height).tobytes())
        self.water.update(water_uniforms(scene, camera, corners, scene.water.grid), corners is not None)

        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": color_view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 1)}],
            depth_stencil_attachment={"view": self.depth_target.create_view(), "depth_load_op": "clear",
                                      "depth_store_op": "store", "depth_clear_value": 0.0},
        )
        self.background.draw(rpass)
        self.water.draw(rpass)
        rpass.end()
        passes.append("main")
        self.stats = FrameStats(passes=passes)
        return encoder.finish()

    def render(self, scene) -> np.ndarray:
        """The frame as an (height, width, 4) uint8 sRGB array; nothing touches the disk."""
        start = time.perf_counter()
        self.device.queue.submit([self.encode(scene, self.color_target.create_view())])
        data = self.device.queue.read_texture(
            {"texture": self.color_target},
            {"bytes_per_row": self.width * 4, "rows_per_image": self.height},
            (self.width, self.height, 1),
        )
        image = np.frombuffer(data, dtype=np.uint8).reshape(self.height, self.width, 4).copy()
        self.stats.cpu_ms = (time.perf_counter() - start) * 1000.0
        return image

    def read_depth(self) -> np.ndarray:
        """The last frame's depth (height, width) float32: reversed-Z, near / view depth, 0 where only sky."""
        data = self.device.queue.read_texture(
            {"texture": self.depth_target, "aspect": wgpu.TextureAspect.depth_only},
            {"bytes_per_row": self.width * 4, "rows_per_image": self.height},
            (self.width, self.height, 1),
        )
        return np.frombuffer(data, dtype=np.float32).reshape(self.height, self.width).copy()
