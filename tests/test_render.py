"""The foundation frame: GPU surface against the float64 reference, horizon, determinism, bad input."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from wgpu_ocean import cli
from wgpu_ocean.camera import Camera
from wgpu_ocean.frame import frame_uniforms
from wgpu_ocean.params import WaveParams, apply_overrides, default_scene
from wgpu_ocean.passes.composite import shading_uniforms
from wgpu_ocean.passes.sky_cube import star_size
from wgpu_ocean.passes.water_grid import grid_uniforms
from wgpu_ocean.readback import SurfaceReadback
from wgpu_ocean.renderer import Renderer
from wgpu_ocean.waves import displace

SIZE = 192


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def flat(scene):
    """The scene with bumps and bounce off: what is left is the Gerstner sum alone."""
    return apply_overrides(scene, ["water.bump_height=0", "water.bounce_amplitude=0"])


WAVE_SETS = {
    "default": default_scene().waves,
    "steep four": [WaveParams(0.3, 0.8, 1.3, 1.0, (1.0, 0.2)), WaveParams(0.2, 0.5, 0.7, 1.0, (-0.3, 1.0)),
                   WaveParams(0.1, 1.0, 3.0, 1.0, (0.6, -0.8)), WaveParams(0.05, 0.9, 9.0, 1.0, (-1.0, -1.0))],
    "one oblique": [WaveParams(1.0, 0.2, 0.5, 0.5, (3.0, 4.0))],
}


# float32 positions about 100 units from the camera and float32 sin/cos of phases up to ~100 rad:
# a few 1e-5 in practice; 5e-4 leaves room for other GPUs' transcendentals.
POSITION_TOLERANCE = 5e-4


@pytest.mark.parametrize("t", [0.0, 7.3, 12345.678])
@pytest.mark.parametrize("wave_set", WAVE_SETS)
def test_gpu_displacement_matches_float64_reference(renderer, wave_set, t):
    scene = flat(default_scene())
    scene.waves = list(WAVE_SETS[wave_set])
    scene.time = t
    rng = np.random.default_rng(1)
    camera_xz = np.array([scene.camera.position[0], scene.camera.position[2]])
    xz = camera_xz + rng.uniform(-100.0, 100.0, size=(500, 2))
    gpu_points = SurfaceReadback(renderer).positions(scene, xz)
    reference = displace(scene.waves, xz, t)
    assert np.max(np.abs(gpu_points - reference)) < POSITION_TOLERANCE
    # The comparison means something only if the waves actually moved the points.
    assert np.max(np.abs(reference[:, 1])) > 0.01


@pytest.mark.parametrize("position", ["0,4,70", "1000000,4,-250000"])
def test_gpu_surface_with_bumps_matches_float64_reference(renderer, position):
    """Waves, mirrored-repeat bumps and bounce together: the GPU's surface against the float64 twin,
    over points spanning several mirrored tiles of the noise (one tile is 1 / bump_scale = 50 units)."""
    scene = apply_overrides(default_scene(), [f"camera.position={position}", "time=7.3", "water.bump_height=2"])
    camera = renderer.camera(scene)
    origin = camera.origin[[0, 2]]
    xz = origin + np.random.default_rng(5).uniform(-150.0, 150.0, size=(800, 2))
    gpu_points = SurfaceReadback(renderer).positions(scene, xz)
    twin = renderer.surface_for(scene).prepare(scene, camera)
    reference = twin.positions(xz - origin)
    reference[:, [0, 2]] += origin
    assert np.max(np.abs(gpu_points - reference)) < POSITION_TOLERANCE
    # The bumps moved the points, and far more than the tolerance.
    bump = twin.bump(xz - origin)
    assert np.std(bump) > 100 * POSITION_TOLERANCE


def test_gpu_displacement_far_from_origin(renderer):
    """Camera-relative upload: at x = 1e6 the surface is as exact as at the origin."""
    scene = flat(apply_overrides(default_scene(), ["camera.position=1000000,4,-250000", "time=5"]))
    xz = np.array([1e6, -2.5e5]) + np.random.default_rng(2).uniform(-50, 50, size=(200, 2))
    assert np.max(np.abs(SurfaceReadback(renderer).positions(scene, xz) - displace(scene.waves, xz, 5.0))) < POSITION_TOLERANCE


def horizon_row(camera: Camera, height: int) -> float:
    """Image row (0 = top) of the true horizon, the plane seen at infinite distance."""
    ndc_y = -math.tan(math.radians(camera.pitch)) / math.tan(math.radians(camera.fov) / 2.0)
    return (1.0 - ndc_y) / 2.0 * height


@pytest.mark.parametrize("pitch", [0.0, -10.0, 12.0])
def test_sky_above_water_below_at_the_predicted_horizon(renderer, pitch):
    # The terrain writes depth too (and rises above the horizon): the open sea alone here.
    scene = apply_overrides(default_scene(), [f"camera.pitch={pitch}", "terrain.enabled=false"])
    renderer.render(scene)
    water = renderer.read_depth() > 0.0
    row = horizon_row(renderer.camera(scene), SIZE)
    first_water_row = np.argmax(water, axis=0)
    assert water.any(axis=0).all(), "every column reaches water"
    # Pixel rows are sampled at centres (r + 0.5): the first covered row is the one whose centre is below the horizon.
    assert np.all(np.abs(first_water_row + 0.5 - row) <= 1.0), (row, np.unique(first_water_row))
    assert not water[: int(row) - 1].any(), "no water above the horizon"
    assert water[int(row) + 2:].all(), "no gaps in the water below the horizon"


def test_render_is_deterministic_and_finite(renderer, gpu):
    scene = default_scene()
    a = renderer.render(scene)
    b = renderer.render(scene)
    c = Renderer(SIZE, SIZE, ctx=gpu).render(scene)
    assert a.shape == (SIZE, SIZE, 4) and a.dtype == np.uint8
    assert a.tobytes() == b.tobytes() == c.tobytes()
    frame = renderer.frame(apply_overrides(scene, ["water.geometry=grid"]))
    assert frame.corners is not None
    for block in (frame_uniforms(frame), frame.surface.uniforms(), shading_uniforms(frame), grid_uniforms(frame, 520)):
        for name in block.dtype.names:
            assert np.all(np.isfinite(block[name])), name


def test_default_frame_looks_like_sky_over_sea(renderer):
    image = renderer.render(default_scene())[..., :3].astype(float)
    sky, sea = image[: SIZE // 3], image[SIZE * 2 // 3:]
    assert sky.mean() > sea.mean() + 20, "daylight sky brighter than the deep water"
    assert sea[..., 2].mean() > sea[..., 0].mean() + 20, "the sea is blue"
    assert sea.std() > 3, "waves give the water structure"


def test_dither_keeps_smooth_gradients_free_of_bands(gpu, monkeypatch):
    """Quantising the sky and deep water to 8 bits leaves contour bands of up to half a step; with the
    dither, the 16x16 local mean of the 8-bit frame follows the unquantised frame within 0.25 steps
    (the horizon's edge, where a block would straddle sky and water, is left out)."""
    import wgpu_ocean.frame as frame

    size, block = 256, 16
    slabs = (slice(0, 112), slice(144, 256))  # sky, and water, clear of the horizon at row 128
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "sky.cloud_proportion=0"])
    exact = Renderer(size, size, ctx=gpu, color_format="rgba16float")
    eight_bit = Renderer(size, size, ctx=gpu)

    def local_means(image):
        parts = [image[rows, :, :3].astype(np.float64) for rows in slabs]
        return np.concatenate([p.reshape(len(p) // block, block, size // block, block, 3).mean(axis=(1, 3))
                               for p in parts])

    monkeypatch.setattr(frame, "DITHER_STEPS", 0.0)
    exact.device.queue.submit([exact.encode(scene)])
    data = exact.device.queue.read_texture({"texture": exact.color_target},
                                           {"bytes_per_row": size * 8, "rows_per_image": size}, (size, size, 1))
    truth = local_means(np.frombuffer(data, dtype=np.float16).reshape(size, size, 4) * 255.0)
    banded = np.max(np.abs(local_means(eight_bit.render(scene)) - truth))
    monkeypatch.undo()
    dithered = np.max(np.abs(local_means(eight_bit.render(scene)) - truth))
    assert dithered < 0.25 < banded, (dithered, banded)


def test_an_srgb_colour_target_is_refused(gpu):
    """The frame writes display values: an sRGB target would encode them again and blend in linear light."""
    with pytest.raises(ValueError, match="non-sRGB"):
        Renderer(8, 8, ctx=gpu, color_format="rgba8unorm-srgb")


def test_sky_cube_renders_only_when_its_inputs_change(renderer):
    scene = default_scene()
    renderer.render(scene)
    renderer.render(apply_overrides(scene, ["time=3", "camera.yaw=-60"]))
    assert "sky_cubemap" not in renderer.stats.passes
    renderer.render(apply_overrides(scene, ["sky.time_of_day=17"]))
    assert "sky_cubemap" in renderer.stats.passes


def test_star_cube_follows_the_sky_cube_size(renderer):
    """Each sky texel samples the stars once: their cube is the sky cube's size (a power of two, up to 2048)."""
    assert [star_size(n) for n in (64, 200, 256, 257, 2048)] == [64, 256, 256, 512, 2048]
    renderer.render(apply_overrides(default_scene(), ["sky.cubemap_size=128"]))
    sky = renderer.pass_named("sky_cubemap")
    assert sky.layers == (default_scene().sky.seed, 128)
    renderer.render(default_scene())
    assert sky.layers == (default_scene().sky.seed, 256)


def test_no_water_when_the_frustum_misses_it(renderer):
    scene = apply_overrides(default_scene(), ["camera.position=0,50,0", "camera.pitch=89"])
    image = renderer.render(scene)
    assert not (renderer.read_depth() > 0).any()
    assert image[..., 3].min() == 255


def run_cli(argv) -> int:
    """The exit status of ``wgpu-ocean argv``, whether argparse exits or main returns."""
    try:
        return cli.main(argv)
    except SystemExit as exit:
        return exit.code


BAD_INPUTS = [
    (["--set", "sky.tim_of_day=3"], "sky.tim_of_day"),
    (["--set", "sky.time_of_day=abc"], "sky.time_of_day"),
    (["--set", "sky.time_of_day=30"], "0..24"),
    (["--set", "fog.near=0.8", "--set", "fog.far=0.5"], "fog.near"),
    (["--set", "waves.0.direction=0,0"], "waves.0.direction"),
    (["--set", "camera.position=1,2"], "camera.position"),
    (["--set", "novalue"], "novalue"),
    (["--width", "0"], "width"),
    (["--width", "abc"], "width"),
    (["--out", "/nonexistent-folder/frame.png"], "does not exist"),
    (["--stats", "stats.txt"], "--stats"),
    (["--width", "16385"], "width = 16385"),
    (["--set", "time=5 # x"], "one value, without comments"),
    (["--set", "time=5\nsky.time_of_day=3"], "one value, without comments"),
    (["--set", "time=" + "[" * 5000], "time = '[[[["),
    (["--set", "camera.position=0,1e38,70"], "camera.position"),
    (["--scene", "/dev/zero"], "not a regular file"),
    # Accepted side by side, but the rgba32float G-buffer passes the device's 2 GiB per texture.
    (["--width", "11586", "--height", "11586"], "too large for this adapter"),
    (["--width", "16384", "--height", "16384"], "too large for this adapter"),
]


@pytest.mark.parametrize("argv,named", BAD_INPUTS)
def test_bad_input_is_one_clear_line_exit_2_and_no_image(tmp_path, capsys, argv, named):
    out = tmp_path / "frame.png"
    assert run_cli(["render", "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err, err
    assert not out.exists()


def test_bad_scene_file(tmp_path, capsys):
    scene = tmp_path / "bad.toml"
    scene.write_text("[sky]\ntime_of_day = = 3\n")
    out = tmp_path / "frame.png"
    assert cli.main(["render", "--scene", str(scene), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "bad.toml" in err and "TOML" in err
    assert not out.exists()


def test_render_command_writes_png(tmp_path, capsys):
    import imageio.v3 as iio

    out = tmp_path / "frame.png"
    assert cli.main(["render", "--width", "64", "--height", "48", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "adapter:" in printed and "frame:" in printed
    assert iio.imread(out).shape == (48, 64, 3)


def test_adapter_choice(capsys, tmp_path):
    import wgpu

    has_gpu = any(a.info["adapter_type"] != "CPU" for a in wgpu.gpu.enumerate_adapters_sync())
    code = cli.main(["render", "--adapter", "gpu", "--width", "8", "--height", "8", "--out", str(tmp_path / "g.png")])
    if has_gpu:
        assert code == 0
    else:
        assert code == 2 and "no GPU adapter" in capsys.readouterr().err


def test_changing_the_local_scale_renders_the_next_frame_right(renderer):
    """The local scale rebuilds the targets inside encode(); the frame must land in the new ones."""
    full = apply_overrides(default_scene(), ["water.local_scale=1.0"])
    half = apply_overrides(default_scene(), ["water.local_scale=0.5"])
    reference = renderer.render(full)
    renderer.render(half)
    assert renderer.render(full).tobytes() == reference.tobytes()


def test_under_water_the_view_is_through_water(renderer):
    """Below the surface, 'nothing' is deep water lit by the sun, not the sky cube's lower half."""
    from wgpu_ocean.frame import sun_direction
    from wgpu_ocean.passes.composite import DEEP_TINT

    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "camera.position=0,-3,70", "camera.pitch=-30"])
    camera = renderer.camera(scene)
    assert renderer.eye_under_water(scene, camera)
    assert not renderer.eye_under_water(default_scene(), renderer.camera(default_scene()))
    image = renderer.render(scene)[..., :3].astype(float)
    expected = 255 * np.array(DEEP_TINT) * sun_direction(scene.sky.time_of_day)[1]  # display values
    bottom = image[-SIZE // 4:].reshape(-1, 3)
    assert np.all(np.abs(bottom.mean(axis=0) - expected) < 1.5), (bottom.mean(axis=0), expected)


@pytest.mark.parametrize("crest, offset, under", [(1, -0.01, True), (1, 0.01, False), (-1, 0.01, False),
                                                   (-1, -0.01, True)],
                         ids=["under a crest", "over a crest", "over a trough", "under a trough"])
def test_the_eye_is_under_the_waves_over_it_not_the_rest_level(renderer, crest, offset, under):
    """One Gerstner wave y = A sin(k x0 + phi t) (GPU Gems 1, ch. 1): where its phase is +-pi/2 the
    sideways shift Q A cos(...) is 0, so the crest (or trough) at height +-A stands right over x0.
    An eye 1 cm under a crest 0.5 m above the rest level is under the water, one 1 cm over a trough
    0.5 m below it above, whatever the sign of its height."""
    amplitude, k, phi, x0 = 0.5, 0.5, 1.0, 7.0
    t = ((crest * math.pi / 2 - k * x0) % (2 * math.pi)) / phi
    eye_y = crest * amplitude + offset
    scene = apply_overrides(default_scene(), [
        f"waves.0.amplitude={amplitude}", f"waves.0.frequency={k}", f"waves.0.speed={phi}", "waves.0.steepness=0.6",
        "waves.0.direction=1,0", "waves.1.amplitude=0", "water.bump_height=0", "water.bounce_amplitude=0",
        "terrain.enabled=false", f"camera.position={x0},{eye_y},3", f"time={t!r}"])
    assert renderer.frame(scene).underwater == under


def water_normals(renderer, scene) -> tuple[np.ndarray, np.ndarray]:
    """The `normals` view's world normal per pixel (n * 0.5 + 0.5 in 8 bits) and where water is."""
    renderer.view_mode = "normals"
    try:
        image = renderer.render(scene)[..., :3].astype(float) / 255.0 * 2.0 - 1.0
    finally:
        renderer.view_mode = "final"
    return image, renderer.read_depth() > 0.0


@pytest.mark.parametrize("overrides", [[], ["water.bump_height=2"], ["camera.pitch=-20", "time=4"]],
                         ids=["default", "steep bumps", "looking down"])
def test_no_normal_seen_from_above_points_down(renderer, overrides):
    """Above the water a normal facing away from the eye is a slope seen edge-on: it stays up.
    (The old flip to face the eye turned 0.5 % of the default frame's water normals downwards.)"""
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", *overrides])
    normals, water = water_normals(renderer, scene)
    assert water.sum() > SIZE * SIZE // 4
    assert np.sum(water & (normals[..., 1] < 0.0)) == 0


def test_seen_from_below_every_normal_points_down(renderer):
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "camera.position=0,-3,70", "camera.pitch=30"])
    normals, water = water_normals(renderer, scene)
    assert water.sum() > SIZE * SIZE // 4
    assert np.all(normals[..., 1][water] < 0.0)


# The original's default frame (time of day 9, default camera, no terrain), measured at 1024x1024
# (REFERENCE.md): mean display RGB of the sky rows 5-25 % of the height and of the water rows
# 75-95 %, the sky's saturation, and the share of its water brighter than luma 150.
ORIGINAL_SKY, ORIGINAL_SKY_SATURATION = (72.9, 177.4, 203.7), 0.65
ORIGINAL_WATER = (8.0, 71.6, 96.7)
REGION_TOLERANCE = 8.0  # per channel, in 8-bit steps
SATURATION_TOLERANCE = 0.05
BRIGHT_LUMA, BRIGHT_WATER_LIMIT = 150.0, 0.003  # the original: 0.06 %
# The original's water stopped at its far plane, row 539 of 1024; the port's reaches the true
# horizon (row 512), where the water mirrors the bright horizon sky at grazing incidence. The bright
# share is taken over the water the original had.
ORIGINAL_WATER_TOP = 539 / 1024
# Region means and saturation at 512x512 equal those at 1024 to within 0.2 steps and 0.001; the
# bright share is 0.06 % at 512 and 0.17 % at 1024 (thin crest lines), both under the limit.
LOOK_SIZE = 512


def mean_saturation(pixels: np.ndarray) -> float:
    """Mean of the per-pixel HSV saturation, (max - min) / max (0 for black)."""
    top, bottom = pixels.max(axis=-1), pixels.min(axis=-1)
    return float(np.mean(np.where(top > 0, (top - bottom) / np.maximum(top, 1e-9), 0.0)))


def test_default_view_without_terrain_looks_like_the_original(gpu):
    renderer = Renderer(LOOK_SIZE, LOOK_SIZE, ctx=gpu)
    image = renderer.render(apply_overrides(default_scene(), ["terrain.enabled=false"]))[..., :3].astype(float)
    water = renderer.read_depth() > 0.0
    h = LOOK_SIZE
    sky, sea = image[int(0.05 * h):int(0.25 * h)], image[int(0.75 * h):int(0.95 * h)]
    assert not water[int(0.05 * h):int(0.25 * h)].any() and water[int(0.75 * h):int(0.95 * h)].all()
    sky_mean, sea_mean = sky.reshape(-1, 3).mean(axis=0), sea.reshape(-1, 3).mean(axis=0)
    assert np.all(np.abs(sky_mean - ORIGINAL_SKY) <= REGION_TOLERANCE), sky_mean
    assert np.all(np.abs(sea_mean - ORIGINAL_WATER) <= REGION_TOLERANCE), sea_mean
    assert abs(mean_saturation(sky) - ORIGINAL_SKY_SATURATION) <= SATURATION_TOLERANCE, mean_saturation(sky)
    luma = image @ np.array([0.2126, 0.7152, 0.0722])
    theirs = water & (np.arange(h)[:, None] >= ORIGINAL_WATER_TOP * h)
    assert np.mean(luma[theirs] > BRIGHT_LUMA) < BRIGHT_WATER_LIMIT, np.mean(luma[theirs] > BRIGHT_LUMA)


def test_a_refused_size_keeps_the_renderer_working(renderer):
    before = renderer.render(default_scene())
    with pytest.raises(ValueError, match="too large for this adapter") as error:
        renderer.resize(11586, 11586)
    assert "\n" not in str(error.value)
    assert (renderer.width, renderer.height) == (SIZE, SIZE)
    assert renderer.render(default_scene()).tobytes() == before.tobytes()


def fake_context(adapter_type: str, max_buffer: int = 2**31 - 1):
    from types import SimpleNamespace

    limits = {"max-texture-dimension-2d": 16384, "max-buffer-size": max_buffer}
    return SimpleNamespace(device=SimpleNamespace(limits=limits), adapter=SimpleNamespace(info={"adapter_type": adapter_type}))


def test_size_budget_counts_every_target(monkeypatch):
    """Per texture: the padded bytes against max-buffer-size; on a CPU adapter, all targets against host
    memory. Only the arithmetic runs: nothing is allocated, and the host memory each case has is
    given to it (a test that needed the 6.5 GiB it budgets would fail on a busy healthy machine)."""
    from wgpu_ocean import renderer as module
    from wgpu_ocean import targets

    def host_memory(available):
        monkeypatch.setattr(targets, "available_host_memory", lambda: available)

    # At local scale 1 the targets hold 44 bytes a pixel (side padded to 64), the read-back 8 more.
    side = 11584  # a multiple of 64: rgba32float 2,147,024,896 bytes, just under the 2 GiB a texture may have
    host_memory(52 * side * side)
    module.check_size(fake_context("CPU"), side, side)
    host_memory(52 * side * side - 1)
    with pytest.raises(ValueError, match=r"its targets need 6\.50 GiB of memory, and 6\.50 GiB is available"):
        module.check_size(fake_context("CPU"), side, side)
    host_memory(None)  # unknown: the per-texture limit alone
    with pytest.raises(ValueError, match="water_surface"):
        module.check_size(fake_context("CPU"), side + 1, side)  # padded to 11648 columns: over
    with pytest.raises(ValueError, match="at most about 2048x2048"):
        module.check_size(fake_context("DiscreteGPU", max_buffer=2**26), 4096, 4096)
    host_memory(52 * 2**20 - 1)
    with pytest.raises(ValueError, match="GiB of memory"):
        module.check_size(fake_context("CPU"), 1024, 1024)
    module.check_size(fake_context("DiscreteGPU"), 1024, 1024)  # GPU memory is not host memory: not counted
    host_memory(52 * 2**20)
    module.check_size(fake_context("CPU"), 1024, 1024)


@pytest.mark.parametrize("option", ["--out", "--stats"])
def test_an_existing_folder_as_output_is_refused_before_rendering(tmp_path, capsys, monkeypatch, option):
    folder = tmp_path / ("frame.png" if option == "--out" else "stats.json")
    folder.mkdir()
    monkeypatch.setattr("wgpu_ocean.renderer.Renderer.render", lambda *a: pytest.fail("rendered first"))
    assert run_cli(["render", option, str(folder)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is a folder" in err, err
    assert folder.is_dir() and not any(folder.iterdir())


def test_a_scene_with_a_byte_order_mark_is_read(tmp_path):
    from wgpu_ocean.params import load_scene

    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf[sky]\ntime_of_day = 18\n")
    assert load_scene(path).sky.time_of_day == 18.0


def test_error_lines_stay_short(tmp_path, capsys):
    scene = tmp_path / "huge.toml"
    scene.write_text("[camera]\nposition = [" + ", ".join(["1.0"] * 100_000) + "]\n")
    assert run_cli(["render", "--scene", str(scene), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "camera.position" in err and len(err) < 500, len(err)


def test_the_entry_point_prints_no_runtime_dir_warnings(tmp_path):
    """Run as .venv/bin/wgpu-ocean is, with no XDG_RUNTIME_DIR: nothing on stderr."""
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    out = tmp_path / "frame.png"
    result = subprocess.run([sys.executable, "-c", "import sys; from wgpu_ocean.cli import main; sys.exit(main())",
                             "render", "--width", "8", "--height", "8", "--out", str(out)],
                            env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and out.exists(), result.stderr
    assert result.stderr == ""


def test_the_frame_sized_targets_have_a_budget_too(monkeypatch):
    """The sky cube and the spectrum's texture arrays (sized by the scene, not the screen): each
    against what a texture may hold, all of them against host memory on a CPU adapter; nothing is
    allocated."""
    from types import SimpleNamespace

    from wgpu_ocean import targets
    from wgpu_ocean.surface.spectrum_fft import TARGETS

    spec = TARGETS[0].resolved("rgba8unorm", SimpleNamespace(features={"float32-filterable"}))
    specs, extents = {spec.name: spec}, {spec.name: (512, 512, 4)}
    # 512^2 + 256^2 + 128^2 + 64^2 (seven levels padded to 64) texels, 4 layers of 16 bytes.
    size = (512**2 + 256**2 + 128**2 + 7 * 64**2) * 4 * 16
    assert targets.texture_bytes(spec, extents[spec.name]) == size
    monkeypatch.setattr(targets, "available_host_memory", lambda: size)
    targets.check_frame_sized(fake_context("CPU"), specs, extents)
    with pytest.raises(ValueError, match=r"over the 1,048,576 a texture may have"):
        targets.check_frame_sized(fake_context("CPU", max_buffer=2**20), specs, extents)
    monkeypatch.setattr(targets, "available_host_memory", lambda: size - 1)
    with pytest.raises(ValueError, match="spectrum_displacement_texture need 0.02 GiB of memory"):
        targets.check_frame_sized(fake_context("CPU"), specs, extents)
