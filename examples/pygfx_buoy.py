"""A pygfx mesh floating on the ocean: a red box riding the water's height where it floats, drawn
by pygfx into wgpu-ocean's frame on the same device, its part under the sea hidden by the sea.

    python examples/pygfx_buoy.py --scene calm --set time=2.5 --size 640x360 --out buoy.png

Needs the pygfx extra: pip install 'wgpu-ocean[pygfx]'.
"""

from __future__ import annotations

import math

import imageio.v3 as iio

import wgpu_ocean
from wgpu_ocean.arguments import OneLineParser, add_scene_arguments, add_size_argument, scene_from_args
from wgpu_ocean.extras import MissingExtra
from wgpu_ocean.gpu import AdapterError
from wgpu_ocean.keyframes import Animation
from wgpu_ocean.params import ParamError
from wgpu_ocean.pygfx_scene import PygfxOcean

SIZE = 6.0  # the box's edge (m)
AHEAD = 30.0  # how far in front of the camera it floats (m)


def where(scene) -> tuple[float, float]:
    """The box's x and z: AHEAD metres in front of ``scene``'s camera, level."""
    yaw = math.radians(scene.camera.yaw)
    x, _, z = scene.camera.position
    return x + AHEAD * math.cos(yaw), z + AHEAD * math.sin(yaw)


def make_buoy(ocean: PygfxOcean):
    """A red box in ``ocean``'s pygfx scene."""
    import pygfx as gfx

    box = gfx.Mesh(gfx.box_geometry(SIZE, SIZE, SIZE), gfx.MeshBasicMaterial(color="#ff2020"))
    ocean.scene.add(box)
    return box


def float_on(box, scene, t: float) -> float:
    """Put ``box``'s centre on ``scene``'s water at time ``t``; returns the water's height there."""
    x, z = where(scene)
    height = float(wgpu_ocean.height_at(scene, [(x, z)], t)[0])
    box.local.position = (x, height, z)
    return height


def main(argv=None) -> None:
    parser = OneLineParser(prog="pygfx_buoy.py", description=__doc__.splitlines()[0])
    add_scene_arguments(parser)
    add_size_argument(parser, "640x360")
    parser.add_argument("--out", default="buoy.png", help="the PNG to write")
    args = parser.parse_args(argv)
    try:
        scene = scene_from_args(args)
        scene = Animation(scene).scene_at(scene.time)
        ocean = PygfxOcean(*args.size, adapter=args.adapter)
    except (MissingExtra, ParamError, AdapterError, ValueError) as error:
        parser.error(str(error))
    float_on(make_buoy(ocean), scene, scene.time)
    iio.imwrite(args.out, ocean.render(scene)[..., :3])


if __name__ == "__main__":
    main()
