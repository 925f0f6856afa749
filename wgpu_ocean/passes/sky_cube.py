"""Sky cube pass: stars, atmosphere and sun, clouds and fog composed into a cube texture.

Reads: the star and nebula cubes and the sky gradient (procedural assets, owned here), the sky and
fog parameters. Writes: ``sky_cube`` (rgba16float display values, six faces of ``sky.cubemap_size``),
sampled by the composite as the sky behind everything and in the water's reflection.
Runs: only when one of its inputs changed (kept between frames otherwise). The original
re-rendered it every frame at 2048^2, which on a software rasteriser costs more than the whole rest
of the frame. A pass of its own: it renders six 90-degree views, not the camera's.

Each sky-cube texel samples the star and nebula cubes once, at its centre, so a layer finer than
the sky cube only aliases and a coarser one blurs. The stars, a texel or less across, follow the
sky cube's size (the next power of two, so only a few sizes are ever built) up to 2048, where their
catalogue has the original's statistics; below it each texel holds the light of the stars it
covers. The nebula is smooth over several texels at 256 (correlation 0.90 at 1/32 of a face), so
one 256 cube serves every sky size: larger ones magnify it a little, smaller ones skip texels of a
field that barely changes between them.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import wgpu

from .. import assets
from ..bindings import Bindings, sampler, texture, uniform
from ..frame import fog_display_color, sun_direction
from ..shaders import struct_dtype
from ..targets import SAMPLED, TargetSpec
from .base import Pass

CUBE_FORMAT = wgpu.TextureFormat.rgba16float
NEBULA_SIZE = 256
FACES = 6


def star_size(cubemap_size: int) -> int:
    """Face size of the star cube for a sky cube of ``cubemap_size``: the next power of two, at most 2048."""
    return min(assets.STAR_RESOLUTION, 1 << (cubemap_size - 1).bit_length())


def sky_uniforms(scene, face: int, face_size: int) -> np.ndarray:
    u = np.zeros((), dtype=struct_dtype("SkyLayers", "sky_cube.wgsl"))
    sky = scene.sky
    u["sun_dir"] = (*sun_direction(sky.time_of_day), 0.0)
    u["fog_color"] = fog_display_color(scene)
    u["cloud_proportion"], u["overcast"] = sky.cloud_proportion, sky.overcast
    u["horizon_darkness"] = sky.sun_horizon_darkness
    u["sun_shininess"], u["sun_strength"] = sky.sun_shininess, sky.sun_strength
    u["face"], u["face_size"] = face, face_size
    return u


def _cube_extent(frame) -> tuple[int, int, int]:
    size = frame.scene.sky.cubemap_size
    return size, size, FACES


class SkyCubePass(Pass):
    name = "sky_cubemap"
    runs = "when the sky or fog changed (kept otherwise)"
    # COPY_SRC: the tests read the faces back.
    writes = (TargetSpec("sky_cube", CUBE_FORMAT, _cube_extent, SAMPLED | wgpu.TextureUsage.COPY_SRC, "cube"),)
    render_passes = FACES
    reads = ("scene.sky", "scene.fog.color")  # everything the cube depends on, sky.cubemap_size among it
    bindings = Bindings(uniform("sky", "SkyLayers"), sampler("sky_sampler"), texture("stars", "cube"),
                        texture("nebula", "cube"), texture("gradient"))

    def __init__(self, shared):
        super().__init__(shared)
        device = self.device
        self.groups = self.group_cache()
        gradient = assets.asset("sky_gradient")
        texture_ = device.create_texture(label="sky gradient", size=(len(gradient), 1, 1),
                                         format=wgpu.TextureFormat.rgba8unorm,
                                         usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        # Display values, deliberately not an sRGB format: the layers blend as the original's did.
        device.queue.write_texture({"texture": texture_}, np.ascontiguousarray(gradient),
                                   {"bytes_per_row": len(gradient) * 4}, (len(gradient), 1, 1))
        self.gradient = texture_.create_view()
        self.face_buffers = [device.create_buffer(size=struct_dtype("SkyLayers", "sky_cube.wgsl").itemsize,
                                                  usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
                             for _ in range(FACES)]
        self.layers = None  # (seed, star size) of the loaded layer cubes

    @cached_property
    def pipeline(self):
        """Built when the cube is first drawn (a view that needs no sky builds none)."""
        module = self.shader("sky_cube.wgsl")
        return self.device.create_render_pipeline(
            label="sky cube", layout=self.pipeline_layout,
            vertex={"module": module, "entry_point": "vs_fullscreen"},
            fragment={"module": module, "entry_point": "fs_main", "targets": [{"format": CUBE_FORMAT}]},
            primitive={"topology": "triangle-list"},
        )

    def _load_layers(self, layers: tuple[int, int]) -> None:
        # Stars and nebula are sampled as display values too, hence the non-sRGB format.
        seed, stars = layers
        self.stars = self._display_cube(assets.asset("stars", size=stars, seed=seed), "stars")
        if self.layers is None or self.layers[0] != seed:
            self.nebula = self._display_cube(assets.asset("nebula", size=NEBULA_SIZE, seed=seed), "nebula")
        self.layers = layers

    def _display_cube(self, faces: np.ndarray, label: str):
        size = faces.shape[1]
        texture_ = self.device.create_texture(label=label, size=(size, size, FACES), format=wgpu.TextureFormat.rgba8unorm,
                                              usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        self.device.queue.write_texture({"texture": texture_}, np.ascontiguousarray(faces),
                                        {"bytes_per_row": size * 4, "rows_per_image": size}, (size, size, FACES))
        return texture_.create_view(dimension="cube")

    def record(self, encoder, frame, targets, timer) -> None:
        scene = frame.scene
        size = scene.sky.cubemap_size
        layers = (scene.sky.seed, star_size(size))
        if self.layers != layers:
            self._load_layers(layers)
        resources = {"sky_sampler": self.shared.samplers["sky_sampler"], "stars": self.stars, "nebula": self.nebula,
                     "gradient": self.gradient}
        for face, (view, buffer) in enumerate(zip(targets.layers("sky_cube"), self.face_buffers)):
            self.device.queue.write_buffer(buffer, 0, sky_uniforms(scene, face, size).tobytes())
            rpass = encoder.begin_render_pass(
                color_attachments=[{"view": view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 1)}],
                timestamp_writes=timer.writes(self.name),
            )
            rpass.set_pipeline(self.pipeline)
            rpass.set_bind_group(0, self.groups.get(self.device, {**resources, "sky": buffer}, self.name))
            rpass.draw(3)
            rpass.end()
