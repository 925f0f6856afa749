"""Depth pre-pass: the scene objects' depth alone, into a screen-sized depth texture.

Reads: the scene objects (objects.py, variant "depth") and the frame uniforms. Writes:
``scene_depth`` (depth32float, reversed-Z infinite, cleared to 0 = nothing behind), which the
composite samples for the depth delta behind each water pixel (tint, clarity, soft edges).
Runs: when the scene has any object and the projected grid draws the water (water.geometry =
grid) or the frame shows this target (the depth view), kept while the camera and the objects hold
still; else the composite reads the 1x1 stand-in (infinitely deep), or, where each pixel solves its
water, the main pass's depth, which then holds the objects alone. A pass of its own because the
grid cannot sample the depth attachment of the pass it draws in (a read/write hazard); a pre-pass
target is the cheap, portable way round.
"""

from __future__ import annotations

from ..frame import pixel_size
from ..targets import DEPTH_FORMAT, TargetSpec
from .base import PLAN, Pass


class DepthPrepass(Pass):
    name = "depth_prepass"
    runs = "when there are objects and the grid draws the water (or the depth view shows it); kept while they and the camera hold still"
    writes = (TargetSpec("scene_depth", DEPTH_FORMAT, "screen"),)
    reads = ("frame.view_key", PLAN)

    def needed(self, frame) -> bool:
        return frame.has_objects and (frame.geometry == "grid" or frame.view.target == "scene_depth")

    def plan(self, frame) -> None:
        # The main pass's triangles (the same level), so the depths compare.
        self.draws = self.shared.objects.plan("depth", pixel=pixel_size(frame))

    def record(self, encoder, frame, targets, timer) -> None:
        rpass = encoder.begin_render_pass(
            color_attachments=[],
            depth_stencil_attachment={"view": targets.write("scene_depth"), "depth_load_op": "clear",
                                      "depth_store_op": "store", "depth_clear_value": 0.0},
            timestamp_writes=timer.writes(self.name),
        )
        self.shared.objects.record(rpass, self.draws)
        rpass.end()
