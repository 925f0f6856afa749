"""Local refractions pass: the part of the scene objects under the water, squashed in y.

Reads: the scene objects (objects.py, variant "refraction": world scale (1, 0.75, 1), the
original's cheap stand-in for the bending of rays at the surface) and the frame uniforms.
Writes: the local refraction target (water.local_scale of the screen, alpha 0 where nothing is
under water), which the water samples with its distortion (layers 2 and 3).
Runs: when some object reaches below the water; else the water binds the 1x1 stand-in.
A separate pass because it draws different geometry (squashed, clipped to y <= 0) into its own
target, which the water reads while it draws into the main one.
"""

from __future__ import annotations

from .local import record_local

NAME = "refraction"


def needed(objects) -> bool:
    return objects.any_below_water


def record(encoder, objects, color_view, depth_view, timer) -> None:
    record_local(encoder, NAME, objects, color_view, depth_view, timer)
