"""The renderer: builds the frame's state once, then runs the passes of passes.PASSES in order.

Each frame it works out a :class:`frame.Frame` from the scene (camera, the surface model's float64
state, the projected grid, the eye under water, which sides of the water the objects reach), writes
the shared Frame uniforms, and loops over the passes: a pass runs when the frame's view includes it
(``Pass.shows``) and it adds something (``Pass.needed``, unless named in ``always_run``); a skipped
writer's targets read as 1x1 stand-ins ("nothing there"). A pass whose targets already hold what it
would draw (the values of what it declares it reads, ``Pass.reads``, are those it last drew them
from, and nothing rebuilt or drew into them since) is kept: not recorded, its targets read as they are. The targets live in one registry
(targets.py), built from what the passes declare and rebuilt there on a resize. Rendering is
camera-relative (camera.py) and all per-frame CPU math is float64. A steady frame only writes
uniform buffers: it creates no buffers, bind groups or pipelines.

Interface (for the CLI, the viewer, the bench):

* ``Renderer(width, height, adapter=None, ctx=None, color_format=..., passes=PASSES)``: the colour
  target's format, a non-sRGB one (the frame writes display values, and blends them, as the
  original's framebuffer); ``passes``: the drawing passes, run after the surface components'
  compute passes (surface.COMPUTE_PASSES).
* ``encode(scene, color_view=None) -> command buffer``: record one frame (None: into the offscreen
  target; a view's texture needs RENDER_ATTACHMENT and COPY_DST usage); submit it yourself.
* ``collect_stats() -> FrameStats``: after that submit, waits for the GPU and fills
  ``stats.pass_ms`` (per-pass GPU milliseconds, or the frame's CPU time as ``"frame"``).
* ``render(scene) -> (h, w, 4) uint8``: encode, submit, read back, collect the stats.
* ``resize(width, height)``.
* ``view_mode``: one of views.NAMES (``"final"`` by default); ``wireframe``: a set of
  :data:`WIREFRAME_PARTS` drawn as lines (needs the ``polygon-mode-line`` feature,
  ``can_wireframe`` says if it is there); ``always_run``: names of passes that run even when not
  needed or kept (the bench's savings off); ``keep_unchanged``: False draws every pass every frame,
  as while the camera moves (the faithful preset: the original's way). Plain attributes, read every
  frame.
* ``stats``: the :class:`FrameStats` of the last frame.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import wgpu

from . import views
from .camera import Camera
from .frame import Frame
from .gpu import GpuContext, create_context
from .passes import PASSES
from .passes.base import Shared, read_key
from .passes.composite import DEPTH_READBACK_FORMAT
from .passes.objects import SceneObjects
from .projected_grid import grid_corners
from .shaders import struct_dtype
from .surface import COMPONENTS, COMPUTE_PASSES, surface_model
from .targets import FrameTargets, Targets, check_budget
from .timing import PassTimer

OFFSCREEN_FORMAT = wgpu.TextureFormat.rgba8unorm
VIEWS = views.NAMES
WIREFRAME_PARTS = ("water", "terrain", "objects")


def check_size(ctx: GpuContext, width, height, local_scale: float = 1.0, color_format=OFFSCREEN_FORMAT,
               passes=PASSES) -> None:
    """ValueError (one line) unless a width x height frame's targets fit this device (targets.check_budget);
    for a size checked before a renderer exists (the viewer's window)."""
    check_budget(ctx, [spec.resolved(color_format) for p in (*COMPUTE_PASSES, *passes) for spec in p.writes],
                 width, height, local_scale)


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
    """What the last frame did: the passes that ran, in order, those kept, and how long each took."""

    passes: list[str] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)  # passes whose targets held this frame already
    pass_ms: dict[str, float] = field(default_factory=dict)
    timing: str = "cpu"  # "gpu-timestamps": pass_ms per pass from the GPU; "cpu": pass_ms["frame"] only
    cpu_ms: float = 0.0  # render(): submit to read-back, on the CPU clock


class Renderer:
    """Renders scenes (params.Scene) into an offscreen target or a given texture view."""

    VIEW_MODES = VIEWS
    WIREFRAME_PARTS = WIREFRAME_PARTS

    def __init__(self, width: int = 1024, height: int = 1024, adapter: str | None = None,
                 ctx: GpuContext | None = None, color_format=OFFSCREEN_FORMAT, passes=PASSES):
        if str(color_format).endswith("-srgb"):
            # The target would encode the display values again, and blend in linear light.
            raise ValueError(f"color_format {color_format!r} is not allowed: a non-sRGB format (the frame holds display values)")
        self.ctx = ctx or create_context(adapter)
        device = self.device = self.ctx.device
        self.color_format = color_format
        frame_buffer = device.create_buffer(size=struct_dtype("Frame").itemsize,
                                            usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        surfaces = {name: component.model(self.ctx) for name, component in COMPONENTS.items()}
        self.shared = Shared(self.ctx, color_format, frame_buffer, surfaces,
                             SceneObjects(self.ctx, color_format, frame_buffer),
                             {"sky_sampler": device.create_sampler(mag_filter="linear", min_filter="linear")})
        # The surface components' compute passes first: the drawing passes sample what they make.
        self.passes = [make(self.shared) for make in (*COMPUTE_PASSES, *passes)]
        self.targets = Targets(self.ctx, [spec for p in self.passes for spec in p.writes], color_format)
        self.targets.check(width, height, 1.0)  # before building any target
        # Which passes write each target, for the stand-ins of skipped writers.
        self.writers: dict[str, set[str]] = {}
        for p in self.passes:
            for spec in p.writes:
                self.writers.setdefault(spec.name, set()).add(p.name)
        self.timer = PassTimer(self.ctx, sum(p.render_passes for p in self.passes))
        self.view_mode = "final"
        self.wireframe: set[str] = set()
        self.always_run: set[str] = set()
        self.keep_unchanged = True
        self.stats = FrameStats(timing=self.timer.kind)
        self._last_frame = None  # (Frame, FrameTargets) of the last encode, for read_depth
        self._drawn = {}  # by pass: the key its targets hold (its reads' values, their write counts)
        self._depth_readback = None  # read_depth's target where the composite solves the water
        self.width = self.height = 0
        self.local_scale = 1.0
        self.resize(width, height)

    @property
    def can_wireframe(self) -> bool:
        return self.ctx.has("polygon-mode-line")

    def surface_for(self, scene):
        """The surface model (surface/) that draws ``scene``'s water (``water.surface``, and the
        components the scene adds on it): its chunk, resources and float64 twin."""
        return surface_model(scene, self.shared.surfaces)

    @property
    def objects(self) -> SceneObjects:
        return self.shared.objects

    def pass_named(self, name: str):
        return next(p for p in self.passes if p.name == name)

    # -- targets -------------------------------------------------------------------------------

    def resize(self, width: int, height: int, local_scale: float | None = None) -> None:
        """Rebuild every size-dependent target; the one place that depends on the viewport size.
        A size the device cannot hold is a ValueError, and the renderer keeps its old targets."""
        local_scale = self.local_scale if local_scale is None else local_scale
        if (width, height, local_scale) == (self.width, self.height, self.local_scale):
            return
        self.targets.update(width, height, local_scale)
        self.width, self.height, self.local_scale = width, height, local_scale

    @property
    def color_target(self) -> wgpu.GPUTexture:
        return self.targets.textures["colour"]

    @property
    def color_view(self) -> wgpu.GPUTextureView:
        return self.targets.views["colour"]

    # -- the frame -----------------------------------------------------------------------------

    def camera(self, scene) -> Camera:
        return Camera.from_params(scene.camera, self.width / self.height)

    def eye_under_water(self, scene, camera: Camera, state=None) -> bool:
        """Whether the eye is below the displaced surface right above (or below) it, in float64."""
        state = state or self.surface_for(scene).prepare(scene, camera)
        if abs(camera.position[1]) > state.vertical:  # outside the slab the surface reaches: no need to look
            return camera.position[1] < 0.0
        return camera.position[1] < state.height_above(np.zeros((1, 2)), iterations=8)[0]

    def _check_modes(self) -> None:
        check_modes(self.view_mode, self.wireframe)
        if self.wireframe and not self.can_wireframe:
            raise ValueError("wireframe needs the polygon-mode-line feature, which this adapter lacks")

    def frame(self, scene) -> Frame:
        """Everything the passes read of ``scene`` this frame, worked out once (float64) on the CPU
        alone: nothing reaches the GPU until encode uploads it."""
        camera = self.camera(scene)
        model = self.surface_for(scene)
        state = model.prepare(scene, camera, pixel_angle=camera.pixel_angle(self.height))
        underwater = self.eye_under_water(scene, camera, state)
        # From above, what lies below the water's lowest point is seen only through the water.
        self.objects.place(scene, camera, state, None if underwater else state.height_range[0])
        # The water's wireframe is the projected grid's triangles: showing it draws the grid.
        geometry = "grid" if "water" in self.wireframe else scene.water.geometry
        return Frame(
            scene=scene, camera=camera, width=self.width, height=self.height, view=views.BY_NAME[self.view_mode],
            wireframe=frozenset(self.wireframe), surface_model=model, surface=state, geometry=geometry,
            corners=grid_corners(camera, state.vertical, self.height, state.horizontal) if geometry == "grid" else None,
            water_rows=camera.rows_meeting_slab(self.height, *state.height_range),
            underwater=underwater,
            has_objects=bool(self.objects.placements), objects_above_water=self.objects.any_above_water,
            objects_below_water=self.objects.any_below_water,
        )

    def encode(self, scene, color_view=None) -> wgpu.GPUCommandBuffer:
        """Record one frame of ``scene`` into ``color_view`` (None: the offscreen colour target);
        returns the command buffer to submit."""
        self._check_modes()
        if color_view is not None and not color_view.texture.usage & wgpu.TextureUsage.COPY_DST:
            raise ValueError("color_view's texture lacks COPY_DST usage: the frame starts as a copy of the objects "
                             "(configure a window's surface with RENDER_ATTACHMENT | COPY_DST)")
        self.resize(self.width, self.height, scene.water.local_scale)
        frame = self.frame(scene)
        self.targets.update(self.width, self.height, self.local_scale, frame)
        # The frame's uploads, in this one place: the Frame was built on the CPU alone.
        self.device.queue.write_buffer(self.shared.frame_buffer, 0, frame.uniforms.tobytes())
        frame.surface_model.upload(frame.surface)
        self.objects.upload()

        targets = FrameTargets(self.targets, self.writers, color_view)
        encoder = self.device.create_command_encoder(label="frame")
        self.timer.begin()
        drawn = {}
        for p in self.passes:
            if frame.view.shows not in p.shows or not (p.name in self.always_run or p.needed(frame)):
                continue
            p.plan(frame)
            reads = read_key(p, frame, self.targets.writes)
            keep = self.keep_unchanged and p.name not in self.always_run
            if keep and reads is not None and self._drawn.get(p.name) == self._key(p, reads):
                targets.kept.add(p.name)
                continue
            p.record(encoder, frame, targets, self.timer)
            targets.ran.add(p.name)
            for spec in p.writes:
                self.targets.writes[spec.name] += 1
            drawn[p.name] = None if reads is None else self._key(p, reads)
        self._drawn.update(drawn)  # once the whole frame is recorded
        self.timer.resolve(encoder)
        self.stats = FrameStats(passes=[p.name for p in self.passes if p.name in targets.ran],
                                kept=[p.name for p in self.passes if p.name in targets.kept], timing=self.timer.kind)
        self._last_frame = (frame, targets)
        return encoder.finish()

    def _key(self, p, reads) -> tuple:
        """What ``p``'s targets hold once it drew from ``reads`` (passes.base.read_key): that, and how
        many times each target anyone can see was built or drawn into (scratch attachments hold
        nothing anyone sees)."""
        return reads, tuple(self.targets.writes[spec.name] for spec in p.writes if spec.readable)

    def collect_stats(self, cpu_ms: float | None = None) -> FrameStats:
        """Fill ``stats.pass_ms`` for the submitted frame: GPU times per pass from timestamps
        (waits for the GPU), else ``cpu_ms`` (the caller's CPU time around submit) as "frame"."""
        if self.timer.enabled:
            self.stats.pass_ms = self.timer.read()
        elif cpu_ms is not None:
            self.stats.pass_ms = {"frame": cpu_ms}
        return self.stats

    def render(self, scene) -> np.ndarray:
        """The frame as an (height, width, 4) uint8 array of display (sRGB) values. Nothing is written;
        the procedural assets are read from (or built into) their disk cache, see assets.py."""
        start = time.perf_counter()
        self.device.queue.submit([self.encode(scene)])
        image = self._read(self.color_target, np.uint8, 4)
        cpu_ms = (time.perf_counter() - start) * 1000.0
        self.collect_stats(cpu_ms)
        self.stats.cpu_ms = cpu_ms
        return image

    def read_depth(self) -> np.ndarray:
        """The last frame's depth (height, width) float32: reversed-Z, near / view depth, 0 where only
        sky; the objects' and the water's, as the depth test keeps the nearer. Where the composite
        solved the water per pixel, the main pass's depth holds only the objects: the water's
        comes from the composite's own solve, run again into a float target (composite.record_depth)."""
        frame, targets = self._last_frame
        if frame.geometry == "grid" or "composite" not in targets.ran:
            return self._read(self.targets.textures["depth"], np.float32, 1, wgpu.TextureAspect.depth_only)
        if self._depth_readback is None or self._depth_readback.size[:2] != (self.width, self.height):
            self._depth_readback = self.device.create_texture(
                label="depth read-back", size=(self.width, self.height, 1), format=DEPTH_READBACK_FORMAT,
                usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
        encoder = self.device.create_command_encoder(label="depth read-back")
        self.pass_named("composite").record_depth(encoder, frame, targets, self._depth_readback.create_view())
        self.device.queue.submit([encoder.finish()])
        return self._read(self._depth_readback, np.float32, 1)

    def _read(self, texture, dtype, channels: int, aspect=wgpu.TextureAspect.all) -> np.ndarray:
        data = self.device.queue.read_texture(
            {"texture": texture, "aspect": aspect},
            {"bytes_per_row": self.width * channels * np.dtype(dtype).itemsize, "rows_per_image": self.height},
            (self.width, self.height, 1),
        )
        image = np.frombuffer(data, dtype=dtype).reshape(self.height, self.width, channels).copy()
        return image if channels > 1 else image[..., 0]


_SHARED: dict = {}  # adapter choice -> Renderer, one per process (render_array, and each Dask worker's frames)


def shared_renderer(width: int, height: int, adapter: str | None = None) -> Renderer:
    """This process's Renderer for ``adapter`` (made on first use), resized to ``width`` x ``height``: the
    device, pipelines and assets are made once for all the frames it renders."""
    renderer = _SHARED.get(adapter)
    if renderer is None:
        renderer = _SHARED[adapter] = Renderer(width, height, adapter=adapter)
    renderer.resize(width, height)
    return renderer


class Picture(np.ndarray):
    """A numpy array that shows itself as a picture in Jupyter and IPython (``_repr_png_``): what
    render_array returns. Everything else about it is the array's."""

    def _repr_png_(self) -> bytes | None:
        from .io import png_bytes

        # A slice or a sum is a Picture too; only an image is shown as one (None: the array's repr).
        image = self.ndim == 3 and self.shape[2] in (3, 4) and self.dtype == np.uint8
        return png_bytes(np.asarray(self)[..., :3]) if image else None


def render_array(scene="default", size: tuple[int, int] = (512, 512), adapter: str | None = None) -> Picture:
    """One frame as an (height, width, 3) uint8 array of display (sRGB) values: a Picture, which
    shows itself in a notebook.

    ``scene``: a Scene, a shipped scene's name (``"storm"``) or a TOML file; its keyframes are
    resolved at its ``time``. ``size``: (width, height) in pixels. ``adapter``: "gpu", "cpu" or None
    (the best). Frames share one Renderer per adapter (shared_renderer)."""
    from .keyframes import Animation
    from .params import Scene, load_scene

    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    width, height = size
    image = shared_renderer(width, height, adapter).render(Animation(scene).scene_at(scene.time))[..., :3]
    return np.ascontiguousarray(image).view(Picture)
