"""The composite's depth-tested water draw (passes/composite.py, "hidden water skipped"): where an
object above the water hides it, the pixel geometry's water is drawn in bands of rows, each at the
depth where its nearest row enters the water's slab, so the depth test skips what the object
covers before the solve runs. It must change no pixel, and its bands must lie at the slab's depth:
nearer than every ray's entry (else water is skipped), but no nearer than the band's own edge
(else nothing is, and the saving is gone).
"""

from __future__ import annotations

import numpy as np
import pytest
import wgpu

from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.passes.base import DEPTH_FORMAT, depth_state
from wgpu_ocean.passes.composite import DEPTH_READBACK_FORMAT, SLAB_PLANE_GAP, pipeline_constants, slab_bands
from wgpu_ocean.reference import pixel_rays
from wgpu_ocean.renderer import Renderer

SIZE = 192
# The island filling most of the rows that can see the water; the eye low over the water beside
# it; high above, looking down across it; the original's view (the island's foot below the horizon).
POSES = {
    "before the island": ["camera.position=0,6,50", "camera.pitch=-8"],
    "low beside it": ["camera.position=0,1.2,48", "camera.pitch=5"],
    "high above": ["camera.position=10,40,90", "camera.pitch=-30"],
    "the original's view": [],
}


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


@pytest.mark.parametrize("pose", POSES)
def test_skipping_hidden_water_changes_no_pixel(renderer, pose):
    scene = apply_overrides(default_scene(), POSES[pose])
    composite = renderer.pass_named("composite")
    assert composite.skips_hidden_water(renderer.frame(scene))
    composite.depth_tests_water = False
    try:
        shaded_everywhere = renderer.render(scene)
    finally:
        composite.depth_tests_water = True
    assert renderer.render(scene).tobytes() == shaded_everywhere.tobytes()


def test_not_depth_tested_from_below_or_inside_the_slab_or_without_objects(renderer):
    composite = renderer.pass_named("composite")
    for overrides in (["camera.position=0,-2,70"], ["camera.position=0,0.01,70"], ["terrain.enabled=false"],
                      ["water.geometry=grid"]):
        assert not composite.skips_hidden_water(renderer.frame(apply_overrides(default_scene(), overrides)))


def band_depths(renderer, scene) -> np.ndarray:
    """The depth the depth-tested draw's triangles lie at, a row each (0 outside the water rows): its
    vertex stage drawn into a depth target, in the composite's bands."""
    renderer.render(scene)
    frame, targets = renderer._last_frame
    composite = renderer.pass_named("composite")
    program = composite.program_for(frame.surface_model, "pixel")
    pipeline = renderer.device.create_render_pipeline(
        layout=program.layout, vertex={"module": program.module, "entry_point": "vs_view_rays_over_slab"},
        fragment={"module": program.module, "entry_point": "fs_depth", "constants": pipeline_constants(frame),
                  "targets": [{"format": DEPTH_READBACK_FORMAT}]},
        primitive={"topology": "triangle-list"}, depth_stencil=depth_state(True, "always"))
    usage = wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC
    colour = renderer.device.create_texture(size=(SIZE, SIZE, 1), format=DEPTH_READBACK_FORMAT, usage=usage)
    depth = renderer.device.create_texture(size=(SIZE, SIZE, 1), format=DEPTH_FORMAT, usage=usage)
    encoder = renderer.device.create_command_encoder()
    rpass = encoder.begin_render_pass(
        color_attachments=[{"view": colour.create_view(), "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}],
        depth_stencil_attachment={"view": depth.create_view(), "depth_load_op": "clear", "depth_store_op": "store",
                                  "depth_clear_value": 0.0})
    rpass.set_bind_group(0, composite._group(program, frame, targets))
    rpass.set_pipeline(pipeline)
    for row, band_end in slab_bands(*frame.water_rows):
        rpass.set_scissor_rect(0, row, SIZE, band_end - row)
        rpass.draw(3, 1, 0, band_end)
    rpass.end()
    renderer.device.queue.submit([encoder.finish()])
    data = renderer.device.queue.read_texture({"texture": depth, "aspect": wgpu.TextureAspect.depth_only},
                                              {"bytes_per_row": SIZE * 4, "rows_per_image": SIZE}, (SIZE, SIZE, 1))
    return np.frombuffer(data, dtype=np.float32).reshape(SIZE, SIZE)


def slab_entry_depth(frame, rows: np.ndarray) -> np.ndarray:
    """Reversed-Z depth (near / view depth) where the view rays through these pixel rows (at their
    centres, or at fractional rows) first meet the top of the water's slab, float64; 0 where they do not."""
    camera = frame.camera
    dirs = pixel_rays(camera, SIZE, SIZE, np.full(rows.shape, SIZE / 2.0), rows)
    drop = float(camera.position[1]) - frame.surface.height_range[1]
    t = np.where(dirs[:, 1] < 0.0, drop / np.maximum(-dirs[:, 1], 1e-300), np.inf)
    return camera.near / (t * (dirs @ camera.forward))


@pytest.mark.parametrize("pose", ["before the island", "high above", "the original's view"])
def test_each_band_lies_at_its_nearest_rows_entry_into_the_slab(renderer, pose):
    scene = apply_overrides(default_scene(), POSES[pose])
    depths = band_depths(renderer, scene)
    frame = renderer._last_frame[0]
    # Each band one depth across its rows and columns.
    for row, band_end in slab_bands(*frame.water_rows):
        assert np.all(depths[row:band_end] == depths[row, 0]), (row, band_end)
        band = depths[row, 0]
        entries = slab_entry_depth(frame, np.arange(row, band_end) + 0.5)
        # Never farther than a ray of the band enters the slab: no pixel that may see water is skipped.
        assert band >= entries.max() * (1.0 - 1e-6), (row, band_end)
        # No nearer than the band's lowest edge enters the slab raised by the plane's gap (the
        # near plane caps it at 1): what an object nearer than that hides is skipped.
        edge = slab_entry_depth(frame, np.array([float(band_end)]))[0]
        assert band <= min(edge * (1.0 + 2.0 * SLAB_PLANE_GAP) + 1e-6, 1.0), (row, band_end, band, edge)
