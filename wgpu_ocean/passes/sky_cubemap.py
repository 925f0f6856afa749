"""Sky cubemap pass: stars, atmosphere and sun, clouds and fog composed into a cube texture.

Reads: the star and nebula cubemaps and the sky gradient (procedural assets), sky and fog
parameters. Writes: ``cube`` (rgba16float display values, six faces of ``sky.cubemap_size``),
sampled by the composite pass, as the sky behind everything and in the water's reflection.
Runs: only when one of its inputs changed. The original re-rendered it every frame at 2048^2,
which on a software rasteriser costs more than the whole rest of the frame.

Each sky-cube texel samples the star and nebula cubes once, at its centre, so a layer finer than
the sky cube only aliases and a coarser one blurs. The stars, a texel or less across, follow the
sky cube's size (the next power of two, so only a few sizes are ever built) up to 2048, where their
catalogue has the original's statistics; below it each texel holds the light of the stars it
covers. The nebula is smooth over several texels at 256 (correlation 0.90 at 1/32 of a face), so
one 256 cube serves every sky size: larger ones magnify it a little, smaller ones skip texels of a
field that barely changes between them.
"""

from __future__ import annotations

import numpy as np
import wgpu

from .. import assets
from ..frame import sky_uniforms
from ..shaders import load_wgsl, struct_dtype

CUBE_FORMAT = wgpu.TextureFormat.rgba16float
NEBULA_SIZE = 256


def star_size(cubemap_size: int) -> int:
    """Face size of the star cube for a sky cube of ``cubemap_size``: the next power of two, at most 2048."""
    return min(assets.STAR_RESOLUTION, 1 << (cubemap_size - 1).bit_length())


class SkyCubemapPass:
    name = "sky_cubemap"

    def __init__(self, device):
        self.device = device
        self.pipeline = device.create_render_pipeline(
            label="sky cubemap",
            layout="auto",
            vertex={"module": device.create_shader_module(code=load_wgsl("sky_cubemap.wgsl")), "entry_point": "vs_main"},
            fragment={
                "module": device.create_shader_module(code=load_wgsl("sky_cubemap.wgsl")),
                "entry_point": "fs_main",
                "targets": [{"format": CUBE_FORMAT}],
            },
            primitive={"topology": "triangle-list"},
        )
        self.sampler = device.create_sampler(mag_filter="linear", min_filter="linear", address_mode_u="clamp-to-edge",
                                             address_mode_v="clamp-to-edge", address_mode_w="clamp-to-edge")
        gradient = assets.asset("sky_gradient")
        self.gradient = device.create_texture(
            label="sky gradient", size=(len(gradient), 1, 1), format=wgpu.TextureFormat.rgba8unorm,
            usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST,
        )
        # Display values, deliberately not an sRGB format: the layers blend as the original's did.
        device.queue.write_texture({"texture": self.gradient}, np.ascontiguousarray(gradient),
                                   {"bytes_per_row": len(gradient) * 4}, (len(gradient), 1, 1))
        self.face_buffers = [
            device.create_buffer(size=struct_dtype("SkyLayers").itemsize, usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
            for _ in range(6)
        ]
        self.layers = None  # (seed, star size) of the loaded layer cubes
        self.cube_texture = None
        self.cube = None
        self._inputs = None
        self.bind_groups = None

    def _load_layers(self, layers: tuple[int, int]) -> None:
        # Stars and nebula are sampled as display values too, hence the non-sRGB format.
        seed, stars = layers
        self.stars = self._display_cube(assets.asset("stars", size=stars, seed=seed), "stars")
        if self.layers is None or self.layers[0] != seed:
            self.nebula = self._display_cube(assets.asset("nebula", size=NEBULA_SIZE, seed=seed), "nebula")
        self.layers = layers

    def _display_cube(self, faces: np.ndarray, label: str):
        size = faces.shape[1]
        texture = self.device.create_texture(label=label, size=(size, size, 6), format=wgpu.TextureFormat.rgba8unorm,
                                             usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        self.device.queue.write_texture({"texture": texture}, np.ascontiguousarray(faces),
                                        {"bytes_per_row": size * 4, "rows_per_image": size}, (size, size, 6))
        return texture.create_view(dimension="cube")

    @staticmethod
    def inputs(scene) -> tuple:
        """Everything the cube depends on; the pass runs when this changes."""
        return (scene.sky, tuple(scene.fog.color))

    def needs_update(self, scene) -> bool:
        return self._inputs != repr(self.inputs(scene))

    def invalidate(self) -> None:
        """Render the cube on the next frame even if nothing changed (the original's every-frame sky)."""
        self._inputs = None

    def _ensure_targets(self, scene) -> None:
        size = scene.sky.cubemap_size
        layers = (scene.sky.seed, star_size(size))
        if self.layers != layers:
            self._load_layers(layers)
            self.bind_groups = None
        if self.cube_texture is None or self.cube_texture.size[0] != size:
            self.cube_texture = self.device.create_texture(
                label="sky cube", size=(size, size, 6), format=CUBE_FORMAT,
                # COPY_SRC: the tests read the faces back.
                usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_SRC,
            )
            self.cube = self.cube_texture.create_view(dimension="cube")
            self.face_views = [self.cube_texture.create_view(dimension="2d", base_array_layer=f, array_layer_count=1) for f in range(6)]
        if self.bind_groups is None:
            layout = self.pipeline.get_bind_group_layout(0)
            self.bind_groups = [
                self.device.create_bind_group(layout=layout, entries=[
                    {"binding": 0, "resource": {"buffer": buf}},
                    {"binding": 1, "resource": self.sampler},
                    {"binding": 2, "resource": self.stars},
                    {"binding": 3, "resource": self.nebula},
                    {"binding": 4, "resource": self.gradient.create_view()},
                ])
                for buf in self.face_buffers
            ]

    def record(self, encoder, scene, timer=None) -> None:
        """Render all six faces; the caller decides (needs_update) whether to call this."""
        self._ensure_targets(scene)
        size = scene.sky.cubemap_size
        for face, (view, buf, group) in enumerate(zip(self.face_views, self.face_buffers, self.bind_groups)):
            self.device.queue.write_buffer(buf, 0, sky_uniforms(scene, face, size).tobytes())
            rpass = encoder.begin_render_pass(
                color_attachments=[{"view": view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 1)}],
                timestamp_writes=timer.writes(self.name) if timer else None,
            )
            rpass.set_pipeline(self.pipeline)
            rpass.set_bind_group(0, group)
            rpass.draw(3)
            rpass.end()
        self._inputs = repr(self.inputs(scene))
