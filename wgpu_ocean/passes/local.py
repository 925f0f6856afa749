"""What the two local passes (reflection.py, refraction.py) share: one render pass of the scene
objects in a variant, into a colour target cleared to alpha 0 (alpha 0 = nothing there) with its
own depth. The variants themselves (scale, clip side, winding) are in objects.py.
"""

from __future__ import annotations


def record_local(encoder, name: str, objects, color_view, depth_view, timer) -> None:
    rpass = encoder.begin_render_pass(
        color_attachments=[{"view": color_view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}],
        depth_stencil_attachment={"view": depth_view, "depth_load_op": "clear", "depth_store_op": "discard",
                                  "depth_clear_value": 0.0},
        timestamp_writes=timer.writes(name),
    )
    objects.draw(rpass, name)
    rpass.end()
