"""Target views: one intermediate target shown full screen instead of the frame.

Reads: the target the view names (views.TARGET_VIEWS: the local reflection or refraction, the
depth pre-pass), or its 1x1 stand-in when its writer was skipped, so the view shows nothing
(black). Writes: ``colour`` (for a colour target its alpha is the target's coverage). Runs: when
the frame's view is a target view, instead of the main pass and the composite. A pass of its own
because it draws none of the scene.

The water views (normals, fresnel, alpha) are the composite showing that quantity instead of the
shaded water (views.py), so they need no pass of their own.
"""

from __future__ import annotations

from functools import cached_property

from .. import views
from ..bindings import Bindings, texture, uniform
from .base import COLOUR, MOVING, TARGET_VIEWS, Pass


class TargetViewPass(Pass):
    name = "debug"
    runs = "for a target view, instead of main and composite"
    shows = TARGET_VIEWS
    writes = (COLOUR,)
    bindings = Bindings(uniform("frame", "Frame"), texture("color_source", sample="unfilterable-float"),
                        texture("depth_source", sample="depth"))

    def __init__(self, shared):
        super().__init__(shared)
        self.groups = self.group_cache()
        self.pipelines = {}  # by fragment entry point, built when a target view first shows one

    @cached_property
    def module(self):
        return self.shader("debug.wgsl")

    def pipeline(self, entry: str):
        if entry not in self.pipelines:
            self.pipelines[entry] = self.device.create_render_pipeline(
                label=f"debug {entry}", layout=self.pipeline_layout,
                vertex={"module": self.module, "entry_point": "vs_fullscreen"},
                fragment={"module": self.module, "entry_point": entry,
                          "targets": [{"format": self.shared.color_format}]},
                primitive={"topology": "triangle-list"},
            )
        return self.pipelines[entry]

    # MOVING: it draws into the frame's colour, the caller's view (a new swap-chain texture a frame).
    reads = (MOVING, *(v.target for v in views.TARGET_VIEWS))

    def record(self, encoder, frame, targets, timer) -> None:
        name = frame.view.target
        depth = targets.targets.specs[name].is_depth
        shown = targets.read(name)
        resources = {**self.shared.resources(),
                     "color_source": targets.targets.stand_ins[False] if depth else shown,
                     "depth_source": shown if depth else targets.targets.stand_ins[True]}
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write("colour"), "load_op": "clear", "store_op": "store",
                                "clear_value": (0, 0, 0, 1)}],
            timestamp_writes=timer.writes(self.name),
        )
        rpass.set_pipeline(self.pipeline("fs_depth" if depth else "fs_color"))
        rpass.set_bind_group(0, self.groups.get(self.device, resources, self.name))
        rpass.draw(3)
        rpass.end()
