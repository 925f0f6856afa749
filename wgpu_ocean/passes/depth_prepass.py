"""Depth pre-pass: the scene objects' depth alone, into a screen-sized depth texture.

Reads: the scene objects (objects.py, variant "depth") and the frame uniforms. Writes: the
scene depth (depth32float, reversed-Z infinite, cleared to 0 = nothing behind), which the water
samples to get the depth delta behind each of its pixels (tint, clarity, soft edges).
Runs: when the scene has any object; else the water binds the 1x1 stand-in (infinitely deep).
A separate pass because the water cannot sample the depth attachment of the pass it draws in
(a read/write hazard); a pre-pass target is the cheap, portable way round.
"""

from __future__ import annotations

NAME = "depth_prepass"


def needed(objects) -> bool:
    return bool(objects.placements)


def record(encoder, objects, depth_view, timer) -> None:
    rpass = encoder.begin_render_pass(
        color_attachments=[],
        depth_stencil_attachment={"view": depth_view, "depth_load_op": "clear", "depth_store_op": "store",
                                  "depth_clear_value": 0.0},
        timestamp_writes=timer.writes(NAME),
    )
    objects.draw(rpass, "depth")
    rpass.end()
