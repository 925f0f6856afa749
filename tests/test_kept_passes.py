"""Kept passes: a pass whose targets already hold what it would draw is not recorded again (a still
camera over still objects: the terrain, its reflection and refraction, the sky cube), and every
frame still equals the one a fresh renderer draws, whatever changed since the last."""

from __future__ import annotations

from pathlib import Path

import pytest
import wgpu

from wgpu_ocean.params import ObjectParams, apply_overrides, default_scene
from wgpu_ocean.passes.base import Pass
from wgpu_ocean.passes import PASSES
from wgpu_ocean.passes.main import MainPass
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.targets import SAMPLED, TargetSpec

SIZE = 64
VIEW_PASSES = ["reflection", "refraction", "main"]  # what the default scene draws that depends on the view
MOVING_PASSES = {"cone", "composite"}  # what it draws every frame: the surface at the frame's time
BOX = str(Path(__file__).parent / "data" / "box.obj")


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def floating_box(scene):
    scene = apply_overrides(scene, [])
    scene.objects = [ObjectParams(path=BOX, position=(-3.0, 0.0, 62.0), scale=(1.0, 1.0, 1.0), color=(0.9, 0.2, 0.1),
                                  float=True, mass=0.0)]
    return scene


def changes():
    """(what changed, its overrides, the passes that must draw again), each on top of those before."""
    return [
        ("the waves only", ["time=1.5"], []),
        ("the camera turns", ["camera.yaw=-85"], VIEW_PASSES),
        ("the camera climbs", ["camera.position=0,5,70"], VIEW_PASSES),
        ("the sun moves", ["sky.time_of_day=15"], ["sky_cubemap", *VIEW_PASSES]),
        ("the fog thickens", ["fog.color=1,1,1,0.4"], ["sky_cubemap", *VIEW_PASSES]),
        ("the clouds spread", ["sky.cloud_proportion=0.9"], ["sky_cubemap"]),
        ("the terrain coarsens", ["terrain.detail_error=6"], ["main"]),  # the 32x32 mirror: coarsest already
        ("the local targets shrink", ["water.local_scale=0.25"], ["reflection", "refraction"]),
    ]


def test_a_still_frame_keeps_what_did_not_change_and_equals_a_fresh_one(renderer, gpu):
    """Each change draws exactly the passes it reaches again; each frame is byte-identical to a fresh
    renderer's (which draws everything)."""
    scene = default_scene()
    renderer.render(scene)
    for what, overrides, drawn in changes():
        scene = apply_overrides(scene, overrides)
        image = renderer.render(scene)
        assert set(renderer.stats.passes) == {*drawn, *MOVING_PASSES}, (what, renderer.stats)
        assert set(renderer.stats.kept) == {"sky_cubemap", *VIEW_PASSES} - set(drawn), (what, renderer.stats)
        fresh = Renderer(SIZE, SIZE, ctx=gpu).render(scene)
        assert image.tobytes() == fresh.tobytes(), what


def test_a_floating_object_draws_every_frame(renderer, gpu):
    """It rides the waves: the objects' passes see it move though the camera holds still."""
    renderer.render(floating_box(default_scene()))
    scene = floating_box(apply_overrides(default_scene(), ["time=0.7"]))
    image = renderer.render(scene)
    assert set(VIEW_PASSES) <= set(renderer.stats.passes), renderer.stats
    assert image.tobytes() == Renderer(SIZE, SIZE, ctx=gpu).render(scene).tobytes()


def test_the_grid_draws_the_main_pass_every_frame(renderer, gpu):
    """The projected grid moves with the waves, in the main pass's depth; the objects' depth pre-pass
    is kept."""
    grid = apply_overrides(default_scene(), ["water.geometry=grid"])
    renderer.render(grid)
    later = apply_overrides(grid, ["time=0.5"])
    image = renderer.render(later)
    assert "main" in renderer.stats.passes and {"reflection", "refraction", "depth_prepass"} <= set(renderer.stats.kept)
    assert image.tobytes() == Renderer(SIZE, SIZE, ctx=gpu).render(later).tobytes()
    turned = apply_overrides(later, ["camera.yaw=-80"])
    image = renderer.render(turned)
    assert "depth_prepass" in renderer.stats.passes
    assert image.tobytes() == Renderer(SIZE, SIZE, ctx=gpu).render(turned).tobytes()


def test_a_resize_draws_again_and_keep_unchanged_false_draws_everything(gpu):
    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    scene = default_scene()
    renderer.render(scene)
    renderer.resize(SIZE, SIZE // 2)
    image = renderer.render(scene)
    assert {"sky_cubemap"} == set(renderer.stats.kept), "the screen's targets were rebuilt: nothing in them"
    assert image.tobytes() == Renderer(SIZE, SIZE // 2, ctx=gpu).render(scene).tobytes()
    renderer.keep_unchanged = False
    renderer.render(scene)
    assert renderer.stats.kept == [] and {"sky_cubemap", *VIEW_PASSES} <= set(renderer.stats.passes)


class Overwrite(Pass):
    """A pass that clears the main pass's objects to red in the frames at time 1: the main pass's
    kept content is gone after it."""

    name = "overwrite"
    writes = MainPass.writes[:1]  # objects_colour

    def record(self, encoder, frame, targets, timer) -> None:
        encoder.begin_render_pass(color_attachments=[{"view": targets.write("objects_colour"), "load_op": "clear",
                                                      "store_op": "store", "clear_value": (1, 0, 0, 1)}]).end()

    def needed(self, frame) -> bool:
        return frame.scene.time == 1.0


class Failing(Pass):
    """A pass that fails to record once: the frame is never submitted, so nothing it drew is kept."""

    name = "failing"
    fail = False

    def record(self, encoder, frame, targets, timer) -> None:
        if Failing.fail:
            raise RuntimeError("failed")


def test_another_writer_or_a_failed_frame_leaves_nothing_kept(gpu):
    main = PASSES.index(MainPass) + 1
    renderer = Renderer(SIZE, SIZE, ctx=gpu, passes=(*PASSES[:main], Overwrite, Failing, *PASSES[main:]))
    scene = default_scene()
    renderer.render(scene)
    renderer.render(apply_overrides(scene, ["time=1"]))  # main kept, then overwritten
    image = renderer.render(apply_overrides(scene, ["time=2"]))
    assert "main" in renderer.stats.passes, "another pass drew into its target after it"
    assert image.tobytes() == Renderer(SIZE, SIZE, ctx=gpu).render(apply_overrides(scene, ["time=2"])).tobytes()
    Failing.fail = True
    with pytest.raises(RuntimeError):
        renderer.encode(apply_overrides(scene, ["camera.yaw=-80"]))
    Failing.fail = False
    image = renderer.render(apply_overrides(scene, ["camera.yaw=-80"]))
    assert "main" in renderer.stats.passes, "the failed frame's draws were never submitted"
    assert image.tobytes() == Renderer(SIZE, SIZE, ctx=gpu).render(apply_overrides(scene, ["camera.yaw=-80"])).tobytes()


class ClarityMark(Pass):
    """A pass a newcomer might add that reads one scene parameter no other pass keys on: it declares
    the read and nothing else (no key of its own), and clears its target to the clarity's value."""

    name = "clarity_mark"
    writes = (TargetSpec("clarity_mark", "rgba8unorm", "screen", SAMPLED | wgpu.TextureUsage.COPY_SRC),)
    reads = ("scene.water.clarity",)

    def record(self, encoder, frame, targets, timer) -> None:
        clarity = frame.scene.water.clarity
        encoder.begin_render_pass(color_attachments=[{"view": targets.write("clarity_mark"), "load_op": "clear",
                                                      "store_op": "store", "clear_value": (clarity, 0, 0, 1)}]).end()


class Undeclared(Pass):
    """A pass that declares no reads: nothing can say its targets hold the frame, so it is drawn every frame."""

    name = "undeclared"

    def record(self, encoder, frame, targets, timer) -> None:
        pass


def test_a_new_parameter_a_pass_reads_draws_it_again_by_its_declaration_alone(gpu):
    renderer = Renderer(SIZE, SIZE, ctx=gpu, passes=(*PASSES, ClarityMark, Undeclared))
    scene = apply_overrides(default_scene(), ["sky.cubemap_size=64"])
    renderer.render(scene)
    renderer.render(scene)
    assert "clarity_mark" in renderer.stats.kept and "undeclared" in renderer.stats.passes, renderer.stats
    renderer.render(apply_overrides(scene, ["water.clarity=0.25"]))
    assert "clarity_mark" in renderer.stats.passes, "a new value of what it reads left its old frame kept"
    data = renderer.device.queue.read_texture({"texture": renderer.targets.textures["clarity_mark"]},
                                              {"bytes_per_row": SIZE * 4, "rows_per_image": SIZE}, (SIZE, SIZE, 1))
    assert bytes(data)[:4] == bytes([64, 0, 0, 255])
