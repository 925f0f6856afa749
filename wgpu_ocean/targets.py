"""The frame's targets in one registry: declared by the passes that write them, built here, rebuilt
here when their size changes, and stood in for when their writer is skipped.

A :class:`TargetSpec` names a target, its format and usage, and its size class:

    "screen"   the viewport
    "local"    ``water.local_scale`` of the viewport (the local reflection and refraction)
    a function of the frame returning (width, height, layers) (the sky cube: ``sky.cubemap_size``;
               the spectrum sea's texture arrays, persistent: they hold a surface component's state)

A spec whose format is :data:`COLOR` takes the renderer's colour format (a window's, or the
offscreen one); a format given as a function of the device is what that device picks (the spectrum's
rgba32float where it can filter it). ``mip_levels``: the count, or a function of the extent.
Budgets: the screen and local targets are checked before any is built (check_budget), those sized
by the frame whenever one of them changes (check_frame_sized), mip chains included. A reader of a target whose writer did not run this frame gets a 1x1 stand-in that means "nothing
there" (colour with alpha 0; depth 0, infinitely far in reversed-Z), unless its writer was kept:
its targets already held this frame's content (renderer.py), so they are read as they are.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import wgpu

ATTACH = wgpu.TextureUsage.RENDER_ATTACHMENT
SAMPLED = wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.TEXTURE_BINDING
DEPTH_FORMAT = wgpu.TextureFormat.depth32float
TEXEL_BYTES = {"rgba8unorm": 4, "rgba8unorm-srgb": 4, "bgra8unorm": 4, "bgra8unorm-srgb": 4, "rgba16float": 8,
               "rgba32float": 16, "depth32float": 4, "r32float": 4}
# Software rasterisers lay textures out in tiles: llvmpipe pads the width of a render target to
# 64 pixels and its height to a few; a texture's memory is estimated with both sides padded to 64.
TILE = 64
GIB = 2**30
COLOR = "colour format"  # a spec's format: the renderer's colour format


@dataclass(frozen=True)
class TargetSpec:
    name: str
    format: str
    size: str | Callable = "screen"  # "screen", "local", or frame -> (width, height, layers)
    usage: int = SAMPLED
    view_dimension: str = "2d"  # of the view readers bind ("cube" for the sky, "2d-array")
    mip_levels: int | Callable = 1  # or extent -> count

    @property
    def readable(self) -> bool:
        """Whether anything can see what it holds (sampled or copied); a bare attachment is scratch."""
        return bool(self.usage & (wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_SRC))

    @property
    def is_depth(self) -> bool:
        return self.format.startswith("depth")

    def resolved(self, color_format: str, device=None) -> "TargetSpec":
        """The spec with its format decided: COLOR the renderer's, a function of the device (given one) its pick."""
        if self.format == COLOR:
            return dataclasses.replace(self, format=color_format)
        if callable(self.format) and device is not None:
            return dataclasses.replace(self, format=self.format(device))
        return self

    def mip_count(self, extent: tuple[int, int, int]) -> int:
        return self.mip_levels(extent) if callable(self.mip_levels) else self.mip_levels

    def create(self, device, extent: tuple[int, int, int]) -> wgpu.GPUTexture:
        """A texture of this (resolved) spec and ``extent`` (width, height, layers)."""
        return device.create_texture(label=self.name, size=extent, format=self.format, usage=self.usage,
                                     mip_level_count=self.mip_count(extent))

    def extent(self, width: int, height: int, local_scale: float, frame=None) -> tuple[int, int, int]:
        if self.size == "screen":
            return width, height, 1
        if self.size == "local":
            return max(1, round(width * local_scale)), max(1, round(height * local_scale)), 1
        return self.size(frame)


def _padded(n: int) -> int:
    return -(-n // TILE) * TILE


def texture_bytes(spec: TargetSpec, extent: tuple[int, int, int]) -> int:
    """The estimated bytes of a texture of ``spec`` (resolved) at ``extent``: every mip level, each
    with both sides padded to TILE."""
    w, h, layers = extent
    texels = sum(_padded(max(1, w >> level)) * _padded(max(1, h >> level)) for level in range(spec.mip_count(extent)))
    return texels * layers * TEXEL_BYTES[spec.format]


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


def check_budget(ctx, specs, width, height, local_scale: float) -> None:
    """ValueError (one line) unless the screen and local targets of a width x height frame fit.

    No WebGPU limit covers a texture's bytes; wgpu reports the device's largest allocation as
    max-buffer-size (2 GiB - 1 on lavapipe, its maxMemoryAllocationSize), and a texture over it
    fails with "Not enough memory left". On a CPU adapter the textures live in host memory, so
    all of them (and the read-back of a frame) must also fit what the system has available.
    Checked before any target is made, so a refused size leaves everything as it was.
    """
    limits = ctx.device.limits
    side = limits["max-texture-dimension-2d"]
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= side:
            raise ValueError(f"{name} = {value!r} is not allowed: an integer 1..{side} pixels")
    sized = {s.name: s for s in specs if s.size in ("screen", "local")}
    sizes = {name: texture_bytes(spec, spec.extent(width, height, local_scale)) for name, spec in sized.items()}
    per_texture = limits["max-buffer-size"]
    name, largest = max(sizes.items(), key=lambda item: item[1])
    if largest > per_texture:
        fits = (int((per_texture / TEXEL_BYTES[sized[name].format]) ** 0.5) // TILE) * TILE
        raise ValueError(f"size {width}x{height} is too large for this adapter: its {name} target "
                         f"({sized[name].format}) would take {largest:,} bytes, over the {per_texture:,} "
                         f"a texture may have (at most about {fits}x{fits} fits)")
    available = available_host_memory() if ctx.adapter.info["adapter_type"] == "CPU" else None
    colour = TEXEL_BYTES[sized["colour"].format] if "colour" in sized else 4
    needed = sum(sizes.values()) + 2 * width * height * colour  # + the read-back and its copy
    if available is not None and needed > available:
        raise ValueError(f"size {width}x{height} is too large for this adapter: its targets need "
                         f"{needed / GIB:.2f} GiB of memory, and {available / GIB:.2f} GiB is available")


def check_frame_sized(ctx, specs: dict, extents: dict) -> None:
    """ValueError (one line) unless each target sized by the frame (the sky cube, the spectrum's
    arrays), at ``extents`` (by name), fits what a texture may hold and, on a CPU adapter, all of
    them the memory the system has available (check_budget covers the screen-sized ones)."""
    sizes = {name: texture_bytes(specs[name], extent) for name, extent in extents.items()}
    per_texture = ctx.device.limits["max-buffer-size"]
    for name, size in sizes.items():
        if size > per_texture:
            raise ValueError(f"target {name} of {extents[name]} ({specs[name].format}) would take {size:,} bytes, "
                             f"over the {per_texture:,} a texture may have on this adapter")
    available = available_host_memory() if ctx.adapter.info["adapter_type"] == "CPU" else None
    if available is not None and sum(sizes.values()) > available:
        raise ValueError(f"targets {', '.join(sizes)} need {sum(sizes.values()) / GIB:.2f} GiB of memory, "
                         f"and {available / GIB:.2f} GiB is available")


class Targets:
    """Every target the passes declare, by name; the one place that builds and rebuilds them."""

    def __init__(self, ctx, specs, color_format: str):
        self.ctx, self.device = ctx, ctx.device
        self.specs: dict[str, TargetSpec] = {}
        for spec in (s.resolved(color_format, self.device) for s in specs):
            if self.specs.setdefault(spec.name, spec) != spec:
                raise ValueError(f"target {spec.name!r} declared twice, differently")
        self.textures: dict[str, wgpu.GPUTexture] = {}
        self.views: dict[str, wgpu.GPUTextureView] = {}
        self.layer_views: dict[str, list] = {}
        self.extents: dict[str, tuple] = {}
        # How many times each target was built or drawn into: a kept pass's key holds its targets'
        # counts, so a rebuild or another writer makes it draw again (renderer.py).
        self.writes: dict[str, int] = {name: 0 for name in self.specs}
        self.stand_ins = self._stand_ins()

    def _stand_ins(self) -> dict[bool, wgpu.GPUTextureView]:
        """1x1 "nothing there" for skipped writers, by depth-ness: colour alpha 0, depth 0 (far); the
        colour one also as a one-layer array (``array_stand_in``, for targets read as 2-D arrays)."""
        usage = wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.RENDER_ATTACHMENT
        color = self.device.create_texture(label="nothing (colour)", size=(1, 1, 1),
                                           format=wgpu.TextureFormat.rgba8unorm, usage=usage)
        depth = self.device.create_texture(label="nothing (depth)", size=(1, 1, 1), format=DEPTH_FORMAT, usage=usage)
        encoder = self.device.create_command_encoder()
        encoder.begin_render_pass(
            color_attachments=[{"view": color.create_view(), "load_op": "clear", "store_op": "store",
                                "clear_value": (0, 0, 0, 0)}],
            depth_stencil_attachment={"view": depth.create_view(), "depth_load_op": "clear", "depth_store_op": "store",
                                      "depth_clear_value": 0.0},
        ).end()
        self.device.queue.submit([encoder.finish()])
        self.array_stand_in = color.create_view(dimension="2d-array")
        return {False: color.create_view(), True: depth.create_view()}

    def check(self, width, height, local_scale: float) -> None:
        check_budget(self.ctx, self.specs.values(), width, height, local_scale)

    def update(self, width: int, height: int, local_scale: float, frame=None) -> None:
        """(Re)build the targets whose extent changed. Screen and local ones are checked first
        (:meth:`check`), so a refused size builds nothing."""
        wanted = {name: spec.extent(width, height, local_scale, frame) for name, spec in self.specs.items()
                  if frame is not None or spec.size in ("screen", "local")}
        changed = {name for name, extent in wanted.items() if self.extents.get(name) != extent}
        if changed & {n for n, s in self.specs.items() if s.size in ("screen", "local")}:
            self.check(width, height, local_scale)
        frame_sized = {name: wanted[name] for name in wanted if callable(self.specs[name].size)}
        if changed & set(frame_sized):
            check_frame_sized(self.ctx, self.specs, frame_sized)
        built = {}
        try:
            for name in changed:
                built[name] = self.specs[name].create(self.device, wanted[name])
        except wgpu.GPUError as error:  # a driver that refuses what check() let through
            reason = " ".join(str(error).split())
            raise ValueError(f"size {width}x{height} is too large for this adapter: {reason}") from None
        for name, texture in built.items():
            spec = self.specs[name]
            self.textures[name], self.extents[name] = texture, wanted[name]
            self.writes[name] += 1
            self.views[name] = texture.create_view(dimension=spec.view_dimension)
            layers = wanted[name][2]
            self.layer_views[name] = [texture.create_view(dimension="2d", base_array_layer=i, array_layer_count=1)
                                      for i in range(layers)] if layers > 1 else [self.views[name]]

    def stand_in(self, name: str) -> wgpu.GPUTextureView:
        spec = self.specs[name]
        return self.array_stand_in if spec.view_dimension == "2d-array" else self.stand_ins[spec.is_depth]


class FrameTargets:
    """The targets as one frame sees them: a reader of a skipped writer's target gets the stand-in,
    and the colour target may be the caller's (a window's swap-chain texture)."""

    def __init__(self, targets: Targets, writers: dict[str, set[str]], color_view=None):
        self.targets, self.writers, self.color_view = targets, writers, color_view
        self.ran: set[str] = set()
        self.kept: set[str] = set()  # passes whose targets held this frame's content already

    def write(self, name: str) -> wgpu.GPUTextureView:
        if name == "colour" and self.color_view is not None:
            return self.color_view
        return self.targets.views[name]

    def texture(self, name: str) -> wgpu.GPUTexture:
        """The texture behind :meth:`write` (copies take textures)."""
        if name == "colour" and self.color_view is not None:
            return self.color_view.texture
        return self.targets.textures[name]

    def read(self, name: str) -> wgpu.GPUTextureView:
        if self.writers.get(name, set()) & (self.ran | self.kept):
            return self.write(name)
        return self.targets.stand_in(name)

    def layers(self, name: str) -> list:
        return self.targets.layer_views[name]

    def resources(self, names) -> dict:
        """The targets among ``names`` as a binding resource mapping (reads)."""
        return {name: self.read(name) for name in names if name in self.targets.specs}
