"""Local reflection and refraction passes: the scene objects seen in and through the water.

    reflection   the objects mirrored in the plane y = 0 (world scale (1, -1, 1), winding flipped,
                 shaded with the unmirrored normal), clipped to the half-space above the water
    refraction   the objects' part under the water squashed by (1, 0.75, 1) (the original's cheap
                 stand-in for the bending of rays at the surface), clipped to below it

Reads: the scene objects (objects.py, the variant of the same name), the frame uniforms. Writes:
``local_reflection`` or ``local_refraction`` (``water.local_scale`` of the screen, display values,
cleared to alpha 0 = nothing there) and a scratch depth, which the composite's layers sample with
their distortion. Runs: when some object rises above (reflection) or reaches below (refraction) the
water, else the composite reads the 1x1 stand-in; kept while the camera and the objects hold still
(the terrain's reflection does not change as the waves move). A pass of its own: it draws other geometry, from
a mirrored or squashed world, into its own target, which the water reads while it draws into the
frame's.
"""

from __future__ import annotations

from ..frame import pixel_size
from ..targets import ATTACH, DEPTH_FORMAT, TargetSpec
from .base import LOCAL_COLOR_FORMAT, PLAN, Pass

LOCAL_DEPTH = TargetSpec("local_depth", DEPTH_FORMAT, "local", ATTACH)


class LocalPass(Pass):
    """The pass of one variant of the objects' draw (objects.VARIANTS), into ``local_<variant>``."""

    reads = ("frame.view_key", PLAN)

    @classmethod
    def variant(cls, name: str) -> type:
        target = f"local_{name}"
        side = "rises above" if name == "reflection" else "reaches below"
        return type(f"{name.title()}Pass", (cls,), {
            "name": name, "target": target, "runs": f"when an object {side} the water; kept while it and the camera hold still",
            "writes": (TargetSpec(target, LOCAL_COLOR_FORMAT, "local"), LOCAL_DEPTH)})

    def needed(self, frame) -> bool:
        return frame.objects_above_water if self.name == "reflection" else frame.objects_below_water

    def plan(self, frame) -> None:
        self.draws = self.shared.objects.plan(self.name, pixel=pixel_size(frame, frame.scene.water.local_scale))

    def record(self, encoder, frame, targets, timer) -> None:
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write(self.target), "load_op": "clear", "store_op": "store",
                                "clear_value": (0, 0, 0, 0)}],
            depth_stencil_attachment={"view": targets.write("local_depth"), "depth_load_op": "clear",
                                      "depth_store_op": "discard", "depth_clear_value": 0.0},
            timestamp_writes=timer.writes(self.name),
        )
        self.shared.objects.record(rpass, self.draws)
        rpass.end()
