"""Procedural, seeded, deterministic assets: the textures and the terrain the frame reads.

The original renderer loaded a star and a nebula cubemap made offline by a space-skybox
generator, a hand-painted 1-D sky gradient, a tiling noise texture for the water bumps and
a scanned mountain mesh. Here each of them is generated from a seed with numpy alone:

=================================  ==========================  ===============================
builder                            returns                      feeds
=================================  ==========================  ===============================
``star_cubemap(size, seed)``       (6, size, size, 4) uint8    sky pass, stars layer
``nebula_cubemap(size, seed)``     (6, size, size, 4) uint8    sky pass, cloud layer
``sky_gradient(width)``            (width, 4) uint8            sky pass, atmosphere/sun layer
``noise_heightmap(size, seed)``    (size, size) float32 0..1   water surface, bumps
``terrain_heightfield(res, seed)`` (res, res) float32 max 1    terrain mesh
=================================  ==========================  ===============================

The rooms: ``cube.py`` (which direction a cube texel looks along), ``noise.py`` (gradient noise
and fBm), ``sky.py`` (stars, nebula, gradient), ``heightfields.py`` (bumps, terrain),
``cache.py`` (the ``.npy`` disk cache). Each builder's module says why its output is the same
on every machine: everything is float64 from ``np.random.default_rng(seed)`` draws, with no
threads and no BLAS; the noise and the height fields are exact to the bit, the uint8 colours
to within a rounding tie.

Loading (the one way the rest of the project should use)
--------------------------------------------------------
``asset(name, **args)`` looks the builder up in :data:`BUILDERS` ("stars", "nebula",
"sky_gradient", "noise", "terrain"), fills in its defaults, and returns the array from the
``.npy`` cache (see :func:`cache.cached`), building and storing it on a miss. The builders can
also be called directly; they never touch the cache.
"""

from __future__ import annotations

import inspect
from typing import Callable

import numpy as np

from .cache import cache_path, cached
from .cube import cube_face_directions
from .heightfields import noise_heightmap, terrain_heightfield
from .sky import STAR_RESOLUTION, nebula_cubemap, sky_gradient, sky_intensity, star_cubemap

__all__ = [
    "BUILDERS", "STAR_RESOLUTION", "asset", "cache_path", "cached", "cube_face_directions", "nebula_cubemap",
    "noise_heightmap", "sky_gradient", "sky_intensity", "star_cubemap", "terrain_heightfield",
]

# The registry asset() dispatches through.
BUILDERS: dict[str, Callable[..., np.ndarray]] = {
    "stars": star_cubemap,
    "nebula": nebula_cubemap,
    "sky_gradient": sky_gradient,
    "noise": noise_heightmap,
    "terrain": terrain_heightfield,
}
# Not worth caching: builds in well under a millisecond, and depends on a data file the
# cache key would not see.
_UNCACHED = {"sky_gradient"}


def asset(name: str, **args) -> np.ndarray:
    """The asset ``name`` (a key of BUILDERS) built with ``args``, through the disk cache.

    Defaults are filled in before hashing, so ``asset("stars")`` and
    ``asset("stars", size=512, seed=1)`` share one cache file.
    """
    try:
        builder = BUILDERS[name]
    except KeyError:
        raise KeyError(f"unknown asset {name!r}; known: {sorted(BUILDERS)}") from None
    bound = inspect.signature(builder).bind(**args)
    bound.apply_defaults()
    kwargs = dict(bound.arguments)
    if name in _UNCACHED:
        return builder(**kwargs)
    return cached(name, kwargs, lambda: builder(**kwargs))
