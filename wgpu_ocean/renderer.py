"""The renderer: owns the GPU targets and passes, and runs the frame as a short list of passes.

    sky_cubemap    -> sky cube              only when the sky or fog changed
    reflection     -> local reflection      only when some object rises above the water
    refraction     -> local refraction      only when some object reaches below the water
    depth_prepass  -> scene depth           only when the scene has objects
    main           -> colour, water G-buffer, depth   scene objects, the water grid
    composite      -> colour                the water's nine layers and the sky, once per pixel
    (debug         -> colour                instead of main and composite, for the target views)

A skipped pass leaves the water reading a 1x1 stand-in ("nothing there"). Screen-sized targets
are (re)built in one place, :meth:`Renderer.resize`; the local reflection/refraction targets are
``water.local_scale`` of the screen. Rendering is camera-relative (see camera.py); all per-frame
CPU math is float64 (frame.py, projected_grid.py, meshes.py). A steady frame only writes
uniform buffers: it creates no buffers, bind groups or pipelines.

Interface (for the CLI and the viewer):

* ``Renderer(width, height, adapter=None, ctx=None, color_format=...)``: the colour target's format,
  a non-sRGB one (the frame writes display values, and blends them, as the original's framebuffer).
* ``encode(scene, color_view=None) -> command buffer``: record one frame (None: into the offscreen
  target); submit it yourself.
* ``collect_stats() -> FrameStats``: after that submit, waits for the GPU and fills
  ``stats.pass_ms`` (per-pass GPU milliseconds, or the frame's CPU time as ``"frame"``).
* ``render(scene) -> (h, w, 4) uint8``: encode, submit, read back, collect the stats.
* ``resize(width, height)``.
* ``view_mode``: one of :data:`VIEWS` (``"final"`` by default); ``wireframe``: a set of
  :data:`WIREFRAME_PARTS` drawn as lines (needs the ``polygon-mode-line`` feature,
  ``can_wireframe`` says if it is there). Both are plain attributes, read every frame.
* ``stats``: the :class:`FrameStats` of the last frame.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import wgpu

from . import waves as wavemath
from .camera import Camera
from .frame import frame_uniforms, water_uniforms, wave_count
from .gpu import GpuContext, create_context
from .passes import composite, debug, depth_prepass, reflection, refraction
from .passes.composite import Composite
from .passes.debug import DebugView
from .passes.main_pass import DEPTH_FORMAT, NO_WATER, SURFACE_FORMAT
from .passes.objects import LOCAL_COLOR_FORMAT, SceneObjects
from .passes.sky_cubemap import SkyCubemapPass
from .passes.water import WaterSurface, bump_heightmap, bump_sampler, upload_heightmap
from .projected_grid import grid_corners
from .reference import SurfaceReference
from .shaders import struct_dtype
from .timing import PassTimer

OFFSCREEN_FORMAT = wgpu.TextureFormat.rgba8unorm
VIEWS = ("final", "reflection", "refraction", "depth", "normals", "fresnel", "alpha")
WIREFRAME_PARTS = ("water", "terrain", "objects")
TEXEL_BYTES = {"rgba8unorm": 4, "rgba8unorm-srgb": 4, "bgra8unorm": 4, "bgra8unorm-srgb": 4, "rgba16float": 8,
               "rgba32float": 16, "depth32float": 4}
# Software rasterisers lay textures out in tiles: llvmpipe pads the width of a render target to
# 64 pixels and its height to a few; a texture's memory is estimated with both sides padded to 64.
TILE = 64
GIB = 2**30


def _padded(n: int) -> int:
    return -(-n // TILE) * TILE


def screen_targets(width: int, height: int, local_scale: float, color_format) -> dict[str, tuple]:
    """Every size-dependent target the frame uses: name -> ((width, height), format)."""
    screen = (width, height)
    local = (max(1, round(width * local_scale)), max(1, round(height * local_scale)))
    return {"colour": (screen, color_format), "depth": (screen, DEPTH_FORMAT),
            "water G-buffer": (screen, SURFACE_FORMAT), "scene depth": (screen, DEPTH_FORMAT),
            "local reflection": (local, LOCAL_COLOR_FORMAT), "local refraction": (local, LOCAL_COLOR_FORMAT),
            "local depth": (local, DEPTH_FORMAT)}


def available_host_memory() -> int | None:
    """Bytes of memory the system can still give (Linux MemAvailable), or None where unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def check_size(ctx: GpuContext, width, height, local_scale: float = 1.0, color_format=OFFSCREEN_FORMAT) -> None:
    """ValueError (one line) unless the targets of a width x height frame fit this device.

    No WebGPU limit covers a texture's bytes; wgpu reports the device's largest allocation as
    max-buffer-size (2 GiB - 1 on lavapipe, its maxMemoryAllocationSize), and a texture over it
    fails with "Not enough memory left". On a CPU adapter the textures live in host memory, so
    all of them (and the read-back of a frame) must also fit what the system has available.
    Checked before any target is made, so a refused size leaves the renderer as it was.
    """
    limits = ctx.device.limits
    side = limits["max-texture-dimension-2d"]
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= side:
            raise ValueError(f"{name} = {value!r} is not allowed: an integer 1..{side} pixels")
    targets = screen_targets(width, height, local_scale, color_format)
    per_texture = limits["max-buffer-size"]
    sizes = {name: _padded(w) * _padded(h) * TEXEL_BYTES[fmt] for name, ((w, h), fmt) in targets.items()}
    name, largest = max(sizes.items(), key=lambda item: item[1])
    if largest > per_texture:
        fits = (int((per_texture / TEXEL_BYTES[targets[name][1]]) ** 0.5) // TILE) * TILE
        raise ValueError(f"size {width}x{height} is too large for this adapter: its {name} target "
                         f"({targets[name][1]}) would take {largest:,} bytes, over the {per_texture:,} "
                         f"a texture may have (at most about {fits}x{fits} fits)")
    available = available_host_memory() if ctx.adapter.info["adapter_type"] == "CPU" else None
    needed = sum(sizes.values()) + 2 * width * height * TEXEL_BYTES[color_format]  # + read-back and its copy
    if available is not None and needed > available:
        raise ValueError(f"size {width}x{height} is too large for this adapter: its targets need "
                         f"{needed / GIB:.2f} GiB of memory, and {available / GIB:.2f} GiB is available")


def check_modes(view: str, wireframe) -> None:
    """ValueError naming a view mode or wireframe part that does not exist (checked before any GPU work)."""
    if view not in VIEWS:
        raise ValueError(f"--view {view!r} is not allowed: choose one of {', '.join(VIEWS)}")
    unknown = set(wireframe) - set(WIREFRAME_PARTS)
    if unknown:
        raise ValueError(f"--wireframe {', '.join(sorted(unknown))} is not allowed: "
                         f"a comma list of {', '.join(WIREFRAME_PARTS)}")


@dataclass
class FrameStats:
    """What the last frame did: the passes that ran, in order, and how long each took."""

    passes: list[str] = field(default_factory=list)
    pass_ms: dict[str, float] = field(default_factory=dict)
    timing: str = "cpu"  # "gpu-timestamps": pass_ms per pass from the GPU; "cpu": pass_ms["frame"] only
    cpu_ms: float = 0.0  # render(): submit to read-back, on the CPU clock


class Renderer:
    """Renders scenes (params.Scene) into an offscreen target or a given texture view."""

    VIEW_MODES = VIEWS
    WIREFRAME_PARTS = WIREFRAME_PARTS

    def __init__(self, width: int = 1024, height: int = 1024, adapter: str | None = None,
                 ctx: GpuContext | None = None, color_format=OFFSCREEN_FORMAT):
        if str(color_format).endswith("-srgb"):
            # The target would encode the display values again, and blend in linear light.
            raise ValueError(f"color_format {color_format!r} is not allowed: a non-sRGB format (the frame holds display values)")
        self.ctx = ctx or create_context(adapter)
        check_size(self.ctx, width, height, 1.0, color_format)  # before building anything
        device = self.device = self.ctx.device
        self.color_format = color_format
        self.frame_buffer = device.create_buffer(size=struct_dtype("Frame").itemsize,
                                                 usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.sky_sampler = device.create_sampler(mag_filter="linear", min_filter="linear")
        self.bump_sampler = bump_sampler(device)
        self.sky_cubemap = SkyCubemapPass(device)
        self.bump_heights = bump_heightmap().astype(np.float64)  # float64 once, for eye_under_water
        self.water = WaterSurface(self.ctx, color_format, self.frame_buffer,
                                  upload_heightmap(self.ctx, self.bump_heights), self.bump_sampler)
        self.composite = Composite(device, color_format, self.frame_buffer, self.water, self.sky_sampler)
        self.objects = SceneObjects(self.ctx, color_format, self.frame_buffer)
        self._nothing_color, self._nothing_depth = self._nothing_targets()
        self.debug = DebugView(device, color_format, self.frame_buffer, self._nothing_color, self._nothing_depth)
        self.timer = PassTimer(self.ctx)
        self.view_mode = "final"
        self.wireframe: set[str] = set()
        self.stats = FrameStats(timing=self.timer.kind)
        self.width = self.height = 0
        self.local_scale = 1.0
        self.resize(width, height)

    @property
    def can_wireframe(self) -> bool:
        return self.ctx.has("polygon-mode-line")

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

    def resize(self, width: int, height: int, local_scale: float | None = None) -> None:
        """Rebuild every size-dependent target; the one place that depends on the viewport size.
        A size the device cannot hold is a ValueError, and the renderer keeps its old targets."""
        local_scale = self.local_scale if local_scale is None else local_scale
        if (width, height, local_scale) == (self.width, self.height, self.local_scale):
            return
        check_size(self.ctx, width, height, local_scale, self.color_format)
        attach = wgpu.TextureUsage.RENDER_ATTACHMENT
        sampled = attach | wgpu.TextureUsage.TEXTURE_BINDING
        usage = {"colour": sampled | wgpu.TextureUsage.COPY_SRC, "depth": attach | wgpu.TextureUsage.COPY_SRC,
                 "local depth": attach}
        textures = {}
        try:
            for name, (size, fmt) in screen_targets(width, height, local_scale, self.color_format).items():
                textures[name] = self.device.create_texture(label=name, size=(*size, 1), format=fmt,
                                                            usage=usage.get(name, sampled))
        except wgpu.GPUError as error:  # a driver that refuses what check_size let through
            reason = " ".join(str(error).split())
            raise ValueError(f"size {width}x{height} is too large for this adapter: {reason}") from None
        self.width, self.height, self.local_scale = width, height, local_scale
        self.color_target, self.depth_target = textures["colour"], textures["depth"]
        self.color_view, self.depth_view = self.color_target.create_view(), self.depth_target.create_view()
        self.surface_view = textures["water G-buffer"].create_view()
        self.scene_depth_view = textures["scene depth"].create_view()
        self.reflection_view = textures["local reflection"].create_view()
        self.refraction_view = textures["local refraction"].create_view()
        self.local_depth_view = textures["local depth"].create_view()
        self.composite.forget_targets()
        self.debug.forget_targets()

    def _composite_group(self, ran: dict[str, bool]):
        """The composite's inputs this frame: the targets made, stand-ins for the passes skipped."""
        return self.composite.bind_group(
            self.sky_cubemap.cube,
            self.reflection_view if ran[reflection.NAME] else self._nothing_color,
            self.refraction_view if ran[refraction.NAME] else self._nothing_color,
            self.scene_depth_view if ran[depth_prepass.NAME] else self._nothing_depth,
            self.surface_view,
        )

    def _check_modes(self) -> None:
        check_modes(self.view_mode, self.wireframe)
        if self.wireframe and not self.can_wireframe:
            raise ValueError("wireframe needs the polygon-mode-line feature, which this adapter lacks")

    # -- the frame -----------------------------------------------------------------------------

    def camera(self, scene) -> Camera:
        return Camera.from_params(scene.camera, self.width / self.height)

    def eye_under_water(self, scene, camera: Camera) -> bool:
        """Whether the eye is below the displaced surface right above (or below) it, in float64."""
        surface = SurfaceReference(scene, camera, self.bump_heights).height_above(np.zeros((1, 2)), iterations=8)
        return camera.position[1] < surface[0]

    def encode(self, scene, color_view=None) -> wgpu.GPUCommandBuffer:
        """Record one frame of ``scene`` into ``color_view`` (None: the offscreen colour target);
        returns the command buffer to submit."""
        self._check_modes()
        self.resize(self.width, self.height, scene.water.local_scale)
        # Taken after the resize, which replaces the offscreen target when the local scale changed.
        color_view = color_view or self.color_view
        camera = self.camera(scene)
        self.objects.update(scene, camera.origin)
        corners = grid_corners(camera, wavemath.displacement_bound(scene), self.height, wavemath.horizontal_bound(scene))
        self.device.queue.write_buffer(self.frame_buffer, 0, frame_uniforms(scene, camera, self.width, self.height).tobytes())
        underwater = self.eye_under_water(scene, camera)
        waves = wave_count(scene)
        self.water.update(water_uniforms(scene, camera, corners, scene.water.grid, self.view_mode, underwater),
                          corners is not None, waves, scene.water.vertex_normals)
        ran = {m.NAME: m.needed(self.objects) for m in (reflection, refraction, depth_prepass)}

        encoder = self.device.create_command_encoder(label="frame")
        self.timer.begin()
        passes = []
        if self.sky_cubemap.needs_update(scene):
            self.sky_cubemap.record(encoder, scene, self.timer)
            passes.append(self.sky_cubemap.name)
        if ran[reflection.NAME]:
            reflection.record(encoder, self.objects, self.reflection_view, self.local_depth_view, self.timer)
            passes.append(reflection.NAME)
        if ran[refraction.NAME]:
            refraction.record(encoder, self.objects, self.refraction_view, self.local_depth_view, self.timer)
            passes.append(refraction.NAME)
        if ran[depth_prepass.NAME]:
            depth_prepass.record(encoder, self.objects, self.scene_depth_view, self.timer)
            passes.append(depth_prepass.NAME)
        if self.view_mode in debug.VIEWS:
            self._record_debug(encoder, color_view, ran)
            passes.append(debug.NAME)
        else:
            self._record_main(encoder, color_view)
            self.composite.record(encoder, color_view, self.depth_view, self._composite_group(ran), waves, self.timer)
            passes += ["main", composite.NAME]
        self.timer.resolve(encoder)
        self.stats = FrameStats(passes=passes, timing=self.timer.kind)
        return encoder.finish()

    def _record_main(self, encoder, color_view) -> None:
        """Scene objects, then the water grid into the G-buffer, in one pass (they share the depth test)."""
        rpass = encoder.begin_render_pass(
            color_attachments=[
                {"view": color_view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 1)},
                {"view": self.surface_view, "load_op": "clear", "store_op": "store",
                 "clear_value": (NO_WATER, 0, 0, 0)},
            ],
            depth_stencil_attachment={"view": self.depth_view, "depth_load_op": "clear",
                                      "depth_store_op": "store", "depth_clear_value": 0.0},
            timestamp_writes=self.timer.writes("main"),
        )
        self.objects.draw(rpass, "main", frozenset(self.wireframe))
        self.water.draw(rpass, "water" in self.wireframe)
        rpass.end()

    def _record_debug(self, encoder, color_view, ran) -> None:
        sources = {"reflection": (self.reflection_view, ran[reflection.NAME]),
                   "refraction": (self.refraction_view, ran[refraction.NAME]),
                   "depth": (self.scene_depth_view, ran[depth_prepass.NAME])}
        view, made = sources[self.view_mode]
        nothing = self._nothing_depth if self.view_mode == "depth" else self._nothing_color
        self.debug.record(encoder, self.view_mode, view if made else nothing, color_view, self.timer)

    def collect_stats(self, cpu_ms: float | None = None) -> FrameStats:
        """Fill ``stats.pass_ms`` for the submitted frame: GPU times per pass from timestamps
        (waits for the GPU), else ``cpu_ms`` (the caller's CPU time around submit) as "frame"."""
        if self.timer.enabled:
            self.stats.pass_ms = self.timer.read()
        elif cpu_ms is not None:
            self.stats.pass_ms = {"frame": cpu_ms}
        return self.stats

    def render(self, scene) -> np.ndarray:
        """The frame as an (height, width, 4) uint8 array of display (sRGB) values; nothing touches the disk."""
        start = time.perf_counter()
        self.device.queue.submit([self.encode(scene)])
        data = self.device.queue.read_texture(
            {"texture": self.color_target},
            {"bytes_per_row": self.width * 4, "rows_per_image": self.height},
            (self.width, self.height, 1),
        )
        image = np.frombuffer(data, dtype=np.uint8).reshape(self.height, self.width, 4).copy()
        cpu_ms = (time.perf_counter() - start) * 1000.0
        self.collect_stats(cpu_ms)
        self.stats.cpu_ms = cpu_ms
        return image

    def read_depth(self) -> np.ndarray:
        """The last frame's depth (height, width) float32: reversed-Z, near / view depth, 0 where only sky."""
        data = self.device.queue.read_texture(
            {"texture": self.depth_target, "aspect": wgpu.TextureAspect.depth_only},
            {"bytes_per_row": self.width * 4, "rows_per_image": self.height},
            (self.width, self.height, 1),
        )
        return np.frombuffer(data, dtype=np.float32).reshape(self.height, self.width).copy()
