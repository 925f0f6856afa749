"""Local reflections pass: the scene objects mirrored in the water plane y = 0.

Reads: the scene objects (objects.py, variant "reflection": world scale (1, -1, 1), winding
flipped, shaded with the unmirrored normal) and the frame uniforms. Writes: the local reflection
target (water.local_scale of the screen, display values, alpha 0 where nothing is mirrored), which
the water samples with its mirrored distortion (layer 6).
Runs: when some object rises above the water; else the water binds the 1x1 "nothing" stand-in.
A separate pass because it renders the scene from a mirrored point of view into its own target,
clipped to the half-space above the water (clip distance, or a discard without the feature).
"""

from __future__ import annotations

from .local import record_local

NAME = "reflection"


def needed(objects) -> bool:
    return objects.any_above_water


def record(encoder, objects, color_view, depth_view, timer) -> None:
    record_local(encoder, NAME, objects, color_view, depth_view, timer)
