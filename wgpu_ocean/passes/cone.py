"""Cone pre-pass: how far each screen tile's rays are known to be above the water, for the composite's
per-pixel solve to start there.

Reads: the frame uniforms and the surface model's chunk and resources (the surface at the frame's
time: MOVING). Writes: ``cone_distance`` (r32float, one texel a tile of CONE_TILE x CONE_TILE screen
pixels, ceil(width / CONE_TILE) x ceil(height / CONE_TILE), rebuilt with the screen): the distance
along the tile's centre ray up to which a cone around it holding every pixel ray of the tile is
above the surface (wgsl/cone.wgsl says how it is marched and why that is sound). Runs: where the
composite solves the water per pixel (water.geometry = pixel), the eye is above the water's slab and
the sea does not fold, every frame the composite runs; elsewhere (the grid; an eye inside the slab,
where the side a ray starts on is not known; a folding sea, whose slope no bound holds) it is
skipped and the composite reads the 1x1 stand-in (0: the solve starts where it did). A pass of its
own because one cone a tile marches the stretch of clear air that every pixel of the tile would
march again, at a 64th of the rays.
"""

from __future__ import annotations

import math

import wgpu

from ..bindings import FRAGMENT, Bindings, uniform
from ..targets import SAMPLED, TargetSpec
from .base import SCENE_VIEWS, MOVING, Pass

# Screen pixels a tile's side: lavapipe shades blocks 4 pixels wide in lock step, so a tile of 4
# or 8 keeps each block's pixels on one start (docs/performance.md has both measured).
CONE_TILE = 8
CONE_DISTANCE_FORMAT = wgpu.TextureFormat.r32float


def tiles(frame) -> tuple[int, int, int]:
    """The cone target's extent: one texel a tile, the last row and column of tiles partly off screen."""
    return math.ceil(frame.width / CONE_TILE), math.ceil(frame.height / CONE_TILE), 1


def eye_above_slab(frame) -> bool:
    """Whether the eye lies above the slab the per-pixel solve searches (ray_surface.wgsl's
    ``inside`` test, the other way round): there every ray starts above the surface."""
    return float(frame.camera.local_position[1]) > frame.slab_top


class ConePass(Pass):
    name = "cone"
    runs = ("where the composite solves the water per pixel, the eye is above its slab and the sea does not fold: "
            "every frame the composite runs")
    shows = SCENE_VIEWS
    # COPY_SRC: the tests read the distances back.
    writes = (TargetSpec("cone_distance", CONE_DISTANCE_FORMAT, tiles, SAMPLED | wgpu.TextureUsage.COPY_SRC),)
    reads = (MOVING,)  # the surface at the frame's time
    enabled = True  # the saving "solve started past the clear cone" (bench --savings turns it off)

    def needed(self, frame) -> bool:
        # A sea that folds (horizontal gain 1 or more) bounds no slope over horizontal positions: no
        # cone would be known clear past its entry.
        return (self.enabled and frame.geometry == "pixel" and frame.surface.horizontal_gain < 1.0
                and eye_above_slab(frame))

    def record(self, encoder, frame, targets, timer) -> None:
        surface = frame.surface_model
        program = self.program(surface, "cone.wgsl", Bindings(uniform("frame", "Frame"), surface.bindings,
                                                              visibility=FRAGMENT))
        constants = {**surface.constants(frame.surface), "cone_tile": float(CONE_TILE)}
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write("cone_distance"), "load_op": "clear", "store_op": "store",
                                "clear_value": (0, 0, 0, 0)}],
            timestamp_writes=timer.writes(self.name))
        rpass.set_pipeline(self.flat_pipeline(program, "vs_fullscreen", "fs_cone", constants, CONE_DISTANCE_FORMAT))
        rpass.set_bind_group(0, self.surface_group(program, frame, targets))
        # Only the tiles of the rows the composite solves (Frame.water_rows; the others stay 0).
        first, end = frame.water_rows
        rows = first // CONE_TILE, -(-end // CONE_TILE)
        if rows[1] > rows[0]:
            rpass.set_scissor_rect(0, rows[0], tiles(frame)[0], rows[1] - rows[0])
            rpass.draw(3)
        rpass.end()
