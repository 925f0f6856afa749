"""Main pass: the scene objects, lit and fogged, then the water grid into the water G-buffer.

Reads: the frame uniforms, the objects' placements, the water uniforms and heightmap.
Writes: the colour target (objects), the water G-buffer (rest positions) and the depth of both
(reversed-Z, cleared to 0 = infinitely far). One render pass because they share the depth test;
the sky and the water's shading come after, in the composite pass (composite.py).
"""

from __future__ import annotations

import wgpu

DEPTH_FORMAT = wgpu.TextureFormat.depth32float
# Rest position xz (and a vertex normal's xz): float32, since positions reach thousands of units.
SURFACE_FORMAT = wgpu.TextureFormat.rgba32float
NO_WATER = 3.0e38  # the G-buffer's clear value; NO_WATER in common.wgsl
ALPHA_BLEND = {
    "color": {"src_factor": "src-alpha", "dst_factor": "one-minus-src-alpha", "operation": "add"},
    "alpha": {"src_factor": "one", "dst_factor": "one-minus-src-alpha", "operation": "add"},
}


def depth_state(write: bool, compare: str = "greater") -> dict:
    return {"format": DEPTH_FORMAT, "depth_write_enabled": write, "depth_compare": compare}


def main_targets(color_format, writes: str) -> list[dict]:
    """The main pass's colour targets for a pipeline that ``writes`` "color" or "surface" (the other is masked)."""
    return [
        {"format": color_format, "write_mask": wgpu.ColorWrite.ALL if writes == "color" else 0},
        {"format": SURFACE_FORMAT, "write_mask": wgpu.ColorWrite.ALL if writes == "surface" else 0},
    ]
