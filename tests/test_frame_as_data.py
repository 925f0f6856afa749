"""The frame as data: a pass registered by a line runs, is timed and is skipped when not needed;
bindings generate their WGSL and layouts from one declaration; the target registry stands in for
skipped writers; the timer refuses to drop a pass; the views table drives the composite."""

from __future__ import annotations

import numpy as np
import pytest
import wgpu

from wgpu_ocean import views
from wgpu_ocean.bindings import BindGroupCache, Bindings, sampler, storage, texture, uniform
from wgpu_ocean.params import apply_overrides, default_scene
from wgpu_ocean.passes import PASSES
from wgpu_ocean.passes.base import Pass
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.targets import TargetSpec
from wgpu_ocean.timing import PassTimer

SIZE = 48


class HorizonMask(Pass):
    """A pass a newcomer might add: where the sky is, into a target nothing else reads; needed only
    when the camera looks up."""

    name = "horizon_mask"
    writes = (TargetSpec("horizon_mask", "rgba8unorm", "screen"),)
    bindings = Bindings(uniform("frame", "Frame"))
    recorded = 0  # how many frames recorded it (Pass.runs is the README's words for when it runs)

    def __init__(self, shared):
        super().__init__(shared)
        module = self.device.create_shader_module(code="""
            @vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
                let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
                return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
            }
            @fragment fn fs() -> @location(0) vec4<f32> { return vec4<f32>(1.0); }""")
        self.pipeline = self.device.create_render_pipeline(
            layout="auto", vertex={"module": module, "entry_point": "vs"},
            fragment={"module": module, "entry_point": "fs", "targets": [{"format": "rgba8unorm"}]},
            primitive={"topology": "triangle-list"})

    def needed(self, frame) -> bool:
        return frame.camera.pitch > 0

    def record(self, encoder, frame, targets, timer) -> None:
        HorizonMask.recorded += 1
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": targets.write("horizon_mask"), "load_op": "clear", "store_op": "store",
                                "clear_value": (0, 0, 0, 0)}],
            timestamp_writes=timer.writes(self.name))
        rpass.set_pipeline(self.pipeline)
        rpass.draw(3)
        rpass.end()


def test_an_extra_pass_runs_is_timed_and_is_skipped_when_not_needed(gpu):
    renderer = Renderer(SIZE, SIZE, ctx=gpu, passes=(*PASSES, HorizonMask))
    plain = Renderer(SIZE, SIZE, ctx=gpu)
    up = apply_overrides(default_scene(), ["camera.pitch=20", "sky.cubemap_size=64"])
    image = renderer.render(up)
    assert "horizon_mask" in renderer.stats.passes and HorizonMask.recorded == 1
    if renderer.timer.enabled:
        assert renderer.stats.pass_ms["horizon_mask"] > 0
    assert renderer.targets.textures["horizon_mask"].size[:2] == (SIZE, SIZE)
    assert image.tobytes() == plain.render(up).tobytes(), "a target nobody reads changes nothing"
    renderer.render(apply_overrides(up, ["camera.pitch=-20"]))
    assert "horizon_mask" not in renderer.stats.passes and HorizonMask.recorded == 1
    renderer.always_run = {"horizon_mask"}
    renderer.render(apply_overrides(up, ["camera.pitch=-20"]))
    assert HorizonMask.recorded == 2
    renderer.resize(SIZE * 2, SIZE)
    assert renderer.targets.textures["horizon_mask"].size[:2] == (SIZE * 2, SIZE), "rebuilt on resize"


def test_bindings_write_wgsl_and_layouts_from_one_declaration():
    chunk = Bindings(uniform("surface", "GerstnerSurface"), sampler("bump_sampler"), texture("heightmap"))
    b = Bindings(uniform("frame", "Frame"), chunk, texture("sky_cube", "cube"), texture("depth", sample="depth"),
                 storage("out", "array<vec4<f32>>", writable=True), group=1)
    assert b.names == ("frame", "surface", "bump_sampler", "heightmap", "sky_cube", "depth", "out")
    lines = b.wgsl().splitlines()
    assert lines[0] == "@group(1) @binding(0) var<uniform> frame: Frame;"
    assert lines[4] == "@group(1) @binding(4) var sky_cube: texture_cube<f32>;"
    assert lines[5] == "@group(1) @binding(5) var depth: texture_depth_2d;"
    assert lines[6] == "@group(1) @binding(6) var<storage, read_write> out: array<vec4<f32>>;"
    entries = b.layout_entries()
    assert [e["binding"] for e in entries] == list(range(7))
    assert entries[4]["texture"] == {"sample_type": "float", "view_dimension": "cube"}
    assert entries[6]["buffer"] == {"type": "storage"}
    # A chunk's binding listed again by its user is one binding; a different one of the same name is an error.
    assert Bindings(chunk, sampler("bump_sampler")).names == chunk.names
    with pytest.raises(ValueError, match="heightmap"):
        Bindings(chunk, texture("heightmap", "cube"))
    with pytest.raises(KeyError, match="bump_sampler"):
        chunk.entries({"surface": object(), "heightmap": object()})


def test_a_skipped_writer_reads_as_a_stand_in_and_a_cache_persists(gpu):
    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    composite = renderer.pass_named("composite")
    grid = apply_overrides(default_scene(), ["water.geometry=grid"])
    renderer.render(grid)  # the terrain: every local pass runs
    with_terrain = set(renderer.stats.passes)
    renderer.render(apply_overrides(grid, ["terrain.enabled=false"]))
    skipped = with_terrain - set(renderer.stats.passes)
    assert skipped == {"sky_cubemap", "reflection", "refraction", "depth_prepass"}, renderer.stats.passes
    # What the composite bound last: stand-ins for the three skipped targets, the cached sky cube.
    program = composite.program_for(renderer.surface_for(grid), "grid")
    resources = dict(zip(program.bindings.names, list(program.groups._groups.values())[-1][1]))
    stand_ins = set(map(id, renderer.targets.stand_ins.values()))
    for name in ("local_reflection", "local_refraction", "scene_depth"):
        assert id(resources[name]) in stand_ins, name
    assert resources["sky_cube"] is renderer.targets.views["sky_cube"], "the cube persisted, not rendered again"


def test_the_pixel_geometry_runs_no_depth_prepass_and_samples_the_main_depth(gpu):
    """Where each pixel solves its water, nothing needs the pre-pass: with objects in view it is
    skipped, the main pass draws no water, and the composite binds the main pass's depth as what
    lies behind the water."""
    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    scene = default_scene()  # the terrain: objects above and below the water
    assert scene.water.geometry == "pixel"
    renderer.render(scene)
    assert "depth_prepass" not in renderer.stats.passes and {"main", "composite"} <= set(renderer.stats.passes)
    program = renderer.pass_named("composite").program_for(renderer.surface_for(scene), "pixel")
    resources = dict(zip(program.bindings.names, list(program.groups._groups.values())[-1][1]))
    assert "water_surface" not in resources
    assert resources["scene_depth"] is renderer.targets.views["depth"]
    renderer.render(apply_overrides(scene, ["water.geometry=grid"]))
    assert "depth_prepass" in renderer.stats.passes


def test_the_timer_refuses_more_passes_than_it_was_sized_for(gpu):
    timer = PassTimer(gpu, capacity=2)
    if not timer.enabled:
        pytest.skip("no timestamp-query on this adapter")
    timer.begin()
    timer.writes("a")
    timer.writes("b")
    with pytest.raises(RuntimeError, match="sized for"):
        timer.writes("c")


def test_the_timer_is_sized_from_the_passes(gpu):
    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    assert renderer.timer.capacity == sum(p.render_passes for p in renderer.passes) >= 6 + 5


def test_every_view_of_the_table_shows_a_picture_of_its_own(gpu):
    """Each view (views.VIEWS: the CLI's choices, the composite's switch, the debug pass's targets)
    draws something no other view draws: a water view's id picks its own case of the switch, a
    target view shows a target the passes declare."""
    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    scene = apply_overrides(default_scene(), ["sky.cubemap_size=64", "camera.pitch=-10"])
    images = {}
    for name in views.NAMES:
        renderer.view_mode = name
        images[name] = renderer.render(scene).tobytes()
    assert len(set(images.values())) == len(views.NAMES), "two views show the same picture"
    assert {v.target for v in views.TARGET_VIEWS} <= set(renderer.targets.textures)


def test_the_bind_group_cache_makes_nothing_for_a_known_combination(gpu):
    b = Bindings(texture("t"))
    cache = BindGroupCache(b, b.layout(gpu.device), size=2)
    views_ = [gpu.device.create_texture(size=(1, 1, 1), format="rgba8unorm",
                                        usage=wgpu.TextureUsage.TEXTURE_BINDING).create_view() for _ in range(3)]
    first = cache.get(gpu.device, {"t": views_[0]})
    assert cache.get(gpu.device, {"t": views_[0]}) is first
    cache.get(gpu.device, {"t": views_[1]})
    cache.get(gpu.device, {"t": views_[2]})  # past the size: the least recently used goes
    assert len(cache._groups) == 2 and cache.get(gpu.device, {"t": views_[0]}) is not first
    assert np.all([isinstance(g[0], wgpu.GPUBindGroup) for g in cache._groups.values()])


def test_one_registry_of_surface_components_is_what_the_frame_runs(gpu, monkeypatch):
    """The renderer makes each registered component's model and runs its compute passes before the
    drawing passes; the twin asks the registry; a registry that disagrees with the scene's declared
    components, or a compute pass naming another component, fails at once with what disagrees."""
    from wgpu_ocean import surface
    from wgpu_ocean.surface.component import SurfaceComponent

    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    assert set(renderer.shared.surfaces) == set(surface.COMPONENTS)
    compute = [p.name for p in renderer.passes[:len(surface.COMPUTE_PASSES)]]
    assert compute == [p.name for c in surface.COMPONENTS.values() for p in c.compute_passes] == ["spectrum_fft"]
    scene = default_scene()
    calls = []
    spectrum = surface.COMPONENTS["spectrum"]
    monkeypatch.setitem(surface.COMPONENTS, "gerstner", SurfaceComponent(
        "gerstner", ("waves",), surface.COMPONENTS["gerstner"].model, lambda s, c: calls.append(s) or "twin"))
    assert surface.twin(scene) == "twin" and calls == [scene]
    monkeypatch.setitem(surface.COMPONENTS, "wakes", SurfaceComponent("wakes", (), spectrum.model, spectrum.twin))
    with pytest.raises(ValueError, match="SURFACE_COMPONENTS"):
        surface._check_registry()
    monkeypatch.delitem(surface.COMPONENTS, "wakes")
    monkeypatch.setitem(surface.COMPONENTS, "gerstner", SurfaceComponent(
        "gerstner", ("waves",), spectrum.model, spectrum.twin, compute_passes=spectrum.compute_passes))
    with pytest.raises(ValueError, match="says it is 'spectrum'"):
        surface._check_registry()


def test_building_the_frame_touches_no_gpu(gpu, monkeypatch):
    """Renderer.frame works the frame out on the CPU alone, even where it first meets a mesh and a
    new sea (the breeze: its buoy, the spectrum's h0): buffers, textures and uploads come in encode."""
    from wgpu_ocean.bench.harness import CREATE_METHODS
    from wgpu_ocean.params import load_scene

    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    device = renderer.device
    touched = []
    for name in CREATE_METHODS:
        monkeypatch.setattr(device, name, lambda *a, _name=name, **k: touched.append(_name))
    for name in ("write_buffer", "write_texture", "submit"):
        monkeypatch.setattr(device.queue, name, lambda *a, _name=name, **k: touched.append(_name))
    frame = renderer.frame(load_scene("breeze"))
    assert touched == [] and frame.has_objects and frame.surface_model.name == "spectrum+ripples"
    monkeypatch.undo()
    renderer.render(load_scene("breeze"))
    assert renderer.objects.slots and "spectrum_fft" in renderer.stats.passes


def test_an_entry_point_binds_a_subset_of_a_declaration_under_its_numbers():
    """A shader with several entry points (the spectrum FFT's steps) declares its bindings once;
    each entry point's layout and bind group hold the ones it names, numbered as the WGSL says."""
    b = Bindings(uniform("evolve", "Evolve", dynamic_offset=True), texture("modes", "2d-array", "uint"),
                 storage("history", "array<u32>", writable=True), visibility=wgpu.ShaderStage.COMPUTE)
    assert b.wgsl().splitlines()[1] == "@group(0) @binding(1) var modes: texture_2d_array<u32>;"
    entries = b.layout_entries(only=("history", "evolve"))
    assert [e["binding"] for e in entries] == [0, 2]
    assert entries[0]["buffer"] == {"type": "uniform", "has_dynamic_offset": True}
    assert entries[1]["visibility"] == wgpu.ShaderStage.COMPUTE
    history = object()
    assert b.entries({"history": history}, only=("history",)) == [{"binding": 2, "resource": history}]
    with pytest.raises(KeyError, match="stage_a"):
        b.layout_entries(only=("stage_a",))


def test_the_spectrum_textures_are_frame_targets_counted_kept_and_stood_in_for(gpu):
    """The spectrum pass's textures are the registry's (targets.py): built at the sea's size with full
    mip chains, counted when the pass writes them, kept on a still frame (read as they are, no stand-in),
    a 2-D array stand-in for a reader whose writer did not run, a texel where the water is another sea."""
    from wgpu_ocean.params import load_scene
    from wgpu_ocean.surface.spectrum_fft import TEXTURES
    from wgpu_ocean.targets import FrameTargets

    renderer = Renderer(SIZE, SIZE, ctx=gpu)
    registry = renderer.targets
    storm = load_scene("storm")
    n, cascades = storm.spectrum.resolution, storm.spectrum.cascades
    renderer.render(storm)
    written = {name: registry.writes[name] for name in TEXTURES.values()}
    fft = renderer.surface_for(storm).fft
    for key, name in TEXTURES.items():
        assert registry.extents[name] == (n, n, cascades), name
        assert registry.textures[name].mip_level_count == n.bit_length(), name
        assert getattr(fft, key) is registry.textures[name], "the FFT writes the registry's texture"
    renderer.render(storm)  # the same time: the pass is kept, its textures read as they are
    assert "spectrum_fft" in renderer.stats.kept and "spectrum_fft" not in renderer.stats.passes
    assert {name: registry.writes[name] for name in written} == written
    composite = renderer.pass_named("composite")
    program = composite.program_for(renderer.surface_for(storm), storm.water.geometry)
    bound = dict(zip(program.bindings.names, list(program.groups._groups.values())[-1][1]))
    assert bound["spectrum_displacement_texture"] is registry.views["spectrum_displacement_texture"]
    renderer.render(apply_overrides(storm, ["time=1.5"]))
    assert "spectrum_fft" in renderer.stats.passes
    assert all(registry.writes[name] == count + 1 for name, count in written.items())
    assert FrameTargets(registry, renderer.writers).read("spectrum_foam_texture") is registry.array_stand_in
    renderer.render(default_scene())
    assert all(registry.extents[name] == (1, 1, 1) for name in TEXTURES.values())
