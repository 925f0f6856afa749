"""Main pass: the scene objects, lit and fogged, then (water.geometry = grid) the water grid into
the water G-buffer.

Reads: the frame uniforms, the objects' placements, the surface model. Writes: ``objects_colour``
(which the composite copies into the frame's colour and draws the water over),
``water_surface`` (grid geometry: the G-buffer, the water's rest position per pixel) and ``depth``
(reversed-Z, cleared to 0 = infinitely far) of both. Runs: whenever the frame shows the scene (not
a target view); where each pixel solves its water it is kept while the camera and the objects hold
still. One render pass because objects and water share the depth test; the sky and the water's
shading come after, in the composite (composite.py). Where each pixel solves its water
(water.geometry = pixel) this pass draws the objects alone, and the composite samples their depth.
"""

from __future__ import annotations

import wgpu

from ..constants import NO_WATER
from ..frame import pixel_size
from ..targets import COLOR, DEPTH_FORMAT, SAMPLED, TargetSpec
from .base import MOVING, PLAN, SCENE_VIEWS, SURFACE_FORMAT, Pass
from .water_grid import WaterGrid


class MainPass(Pass):
    name = "main"
    runs = ("when the view shows the scene: the objects, then the water grid's rest positions (grid geometry); "
            "kept while the camera and objects hold still (pixel geometry)")
    shows = SCENE_VIEWS
    reads = ("frame.view_key", PLAN)
    # COPY_SRC: the composite copies the objects' colour into the frame's, and Renderer.read_depth
    # reads the depth back; TEXTURE_BINDING: the pixel geometry's composite samples the depth.
    writes = (
        TargetSpec("objects_colour", COLOR, "screen", wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC),
        TargetSpec("water_surface", SURFACE_FORMAT, "screen"),
        TargetSpec("depth", DEPTH_FORMAT, "screen", SAMPLED | wgpu.TextureUsage.COPY_SRC),
    )

    def __init__(self, shared):
        super().__init__(shared)
        self.water = WaterGrid(shared)

    def reads_of(self, frame) -> tuple[str, ...]:
        return (*self.reads, MOVING) if frame.geometry == "grid" else self.reads  # the grid moves with the waves

    def plan(self, frame) -> None:
        self.draws = self.shared.objects.plan("main", frame.wireframe, pixel_size(frame),
                                              water_surface=frame.geometry == "grid")

    def record(self, encoder, frame, targets, timer) -> None:
        grid = frame.geometry == "grid"
        # Alpha 0 where no object is: the composite's sky goes there (composite.SKY_OVER_CLEAR).
        colour = {"view": targets.write("objects_colour"), "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}
        # Only the grid writes the G-buffer: per-pixel water leaves it out (clearing 16 bytes a pixel for nothing).
        surface = {"view": targets.write("water_surface"), "load_op": "clear", "store_op": "store",
                   "clear_value": (NO_WATER, 0, 0, 0)}
        rpass = encoder.begin_render_pass(
            color_attachments=[colour, surface] if grid else [colour],
            depth_stencil_attachment={"view": targets.write("depth"), "depth_load_op": "clear",
                                      "depth_store_op": "store", "depth_clear_value": 0.0},
            timestamp_writes=timer.writes(self.name),
        )
        self.shared.objects.record(rpass, self.draws)
        if grid:
            self.water.draw(rpass, frame, targets, "water" in frame.wireframe)
        rpass.end()
