"""A pygfx scene and the ocean in one frame, on one device, with depth that agrees.

wgpu-ocean renders its frame (colour and depth) first; pygfx then renders its own scene with a
camera that matches the ocean's (:func:`pygfx_camera`: the same eye, direction, vertical field of
view and near plane), and its last effect pass, :class:`OceanComposite`, lays the pygfx pixels over
the ocean's where they are nearer: both depths are turned into distances along the view axis (the
ocean's reversed-Z ``near / distance``, pygfx's standard [0, 1] depth through its projection), so a
mesh half under the sea shows only its upper half. Both renderers run on wgpu's default device
(:func:`shared_context`), the one pygfx draws with, so the ocean's colour target is read by
pygfx's pass directly; only the ocean's depth goes through the CPU (``Renderer.read_depth``: where the
composite solves the water per pixel its depth exists only as that read-back).

What the water does not do to a pygfx mesh: refract it, reflect it, or fog it. A mesh seen through the
water is hidden (the ocean's own ``[[objects]]`` are the ones it draws under and through the sea).
"""

from __future__ import annotations

import math

import numpy as np
import wgpu

from .camera import Camera
from .extras import require
from .gpu import OPTIONAL_FEATURES, GpuContext, choose_adapter, private_runtime_dir
from .renderer import Renderer

def _pygfx():
    return require("pygfx", "pygfx")


def shared_context(adapter: str | None = None) -> GpuContext:
    """A GpuContext on wgpu's default device, the one pygfx renders with. Made here first, it is on
    the adapter wgpu-ocean would choose (``adapter``: "gpu", "cpu" or None) with the optional
    features the ocean uses where they are offered; made already (pygfx drew something first), it is
    taken as it is."""
    _pygfx()
    private_runtime_dir()
    try:
        wgpu.utils.preconfigure_default_device("wgpu-ocean", adapter=choose_adapter(adapter),
                                               preferred_features=set(OPTIONAL_FEATURES))
    except RuntimeError:
        pass  # the default device exists: one device is the point, so it is the one used
    device = wgpu.utils.get_default_device()
    return GpuContext(adapter=device.adapter, device=device,
                      features=frozenset(f for f in OPTIONAL_FEATURES if f in device.features))


def _pygfx_fov(camera: Camera) -> float:
    """pygfx's ``fov`` for ``camera``'s vertical one: pygfx spreads its fov over the mean of the
    view's width and height (its frustum height is 2 size / (1 + aspect))."""
    half = math.atan(math.tan(math.radians(camera.fov) / 2.0) * (1.0 + camera.aspect) / 2.0)
    return math.degrees(2.0 * half)


def pygfx_camera(camera: Camera):
    """A pygfx PerspectiveCamera that sees what wgpu-ocean's ``camera`` sees: same position,
    direction, vertical field of view, aspect and near plane (its far plane is ``camera.far``)."""
    gfx = _pygfx()
    out = gfx.PerspectiveCamera(_pygfx_fov(camera), camera.aspect, depth_range=(camera.near, camera.far))
    position = np.asarray(camera.position, dtype=np.float64)
    out.local.position = tuple(position)
    out.look_at(tuple(position + camera.forward))
    return out


def _composite_pass_class():
    gfx = _pygfx()

    class OceanComposite(gfx.renderers.wgpu.EffectPass):
        """pygfx's pixels where they are nearer than the ocean's, the ocean's frame elsewhere."""

        USES_DEPTH = True
        uniform_type = dict(gfx.renderers.wgpu.EffectPass.uniform_type, ocean_near="f4", depth_a="f4",
                            depth_b="f4")
        wgsl = """
            @fragment
            fn fs_main(varyings: Varyings) -> @location(0) vec4<f32> {
                let texIndex = vec2i(varyings.position.xy);
                let ocean = textureLoad(oceanTex, texIndex, 0);
                let depth = textureLoad(depthTex, texIndex, 0);
                if (depth >= 1.0) {
                    return ocean;  // cleared to the far plane: nothing of pygfx's scene here
                }
                // Distances along the view axis: pygfx's depth is d = b / distance - a,
                // the ocean's reversed-Z near / distance (0: only sky, infinitely far).
                let mesh_distance = u_effect.depth_b / (depth + u_effect.depth_a);
                let ocean_depth = textureLoad(oceanDistance, texIndex, 0).r;
                if (ocean_depth > 0.0 && u_effect.ocean_near / ocean_depth <= mesh_distance) {
                    return ocean;
                }
                // pygfx's colour target holds display (sRGB) values already, as the ocean's.
                return vec4f(textureLoad(colorTex, texIndex, 0).rgb, 1.0);
            }
        """

        def __init__(self):
            super().__init__()
            self.ocean_view = self.distance_view = None

        def set_frame(self, ocean_view, distance_view, ocean_near: float, projection: np.ndarray) -> None:
            """The ocean's colour and reversed-Z depth views, its near plane, and pygfx's projection."""
            self.ocean_view, self.distance_view = ocean_view, distance_view
            self._uniform_data["ocean_near"] = ocean_near
            self._uniform_data["depth_a"], self._uniform_data["depth_b"] = projection[2, 2], projection[2, 3]

        def render(self, command_encoder, color_tex, depth_tex, target_tex):
            # EffectPass.render binds only pygfx's colour and depth; its base binds any named views.
            return super(gfx.renderers.wgpu.EffectPass, self).render(
                command_encoder, colorTex=color_tex, depthTex=depth_tex, oceanTex=self.ocean_view,
                oceanDistance=self.distance_view, targetTex=target_tex)

    return OceanComposite


class PygfxOcean:
    """The ocean with a pygfx scene in it, at a fixed size: ``scene`` (a ``pygfx.Scene``) is yours to
    fill, and :meth:`render` draws a wgpu-ocean Scene's frame with it, as an (height, width, 4) uint8
    array of display (sRGB) values, like Renderer.render. ``ocean`` is the wgpu-ocean Renderer and
    ``renderer`` pygfx's; both run on :func:`shared_context`'s device."""

    def __init__(self, width: int = 512, height: int = 512, adapter: str | None = None):
        gfx = _pygfx()
        self.ocean = Renderer(width, height, ctx=shared_context(adapter))
        self.device = self.ocean.device
        self.scene = gfx.Scene()
        self.width, self.height = width, height
        self.target = gfx.Texture(dim=2, size=(width, height, 1), format="rgba8unorm")
        # pixel_ratio 1: pygfx's internal frame is the ocean's size, the composite reads both texel for texel.
        self.renderer = gfx.renderers.WgpuRenderer(self.target, pixel_ratio=1)
        self.composite = _composite_pass_class()()
        self.renderer.effect_passes = [self.composite]
        self._distance = self.device.create_texture(
            label="ocean depth for pygfx", size=(width, height, 1), format=wgpu.TextureFormat.r32float,
            usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        self.camera = None  # the pygfx camera of the last frame

    def render(self, scene) -> np.ndarray:
        self.device.queue.submit([self.ocean.encode(scene)])
        depth = np.ascontiguousarray(self.ocean.read_depth(), dtype=np.float32)
        self.device.queue.write_texture({"texture": self._distance}, depth,
                                        {"bytes_per_row": self.width * 4, "rows_per_image": self.height},
                                        (self.width, self.height, 1))
        self.camera = pygfx_camera(self.ocean.camera(scene))
        self.composite.set_frame(self.ocean.color_view, self._distance.create_view(), scene.camera.near,
                                 np.asarray(self.camera.projection_matrix, dtype=np.float64))
        self.renderer.render(self.scene, self.camera)
        return np.asarray(self.renderer.snapshot())
