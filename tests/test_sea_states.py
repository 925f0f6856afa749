"""The spectrum sea as the renderer draws it: whitecaps where the breaking cascade's crests break
(and the trail they leave) against the float64 twin, none on a calm sea, a rendered image that repeats after the
loop at t = 1e7, no NaN at wind 0 or at the top of every range, a still frame that computes
nothing, cascades a pixel cannot show left out (and the image that says it was right), and the
default Gerstner frame untouched by any of it."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from test_spectrum import read_level
from wgpu_ocean.params import FoamParams, SpectrumParams, apply_overrides, default_scene
from wgpu_ocean.params.keys import param_specs
from wgpu_ocean.params.toml_io import load_scene
from wgpu_ocean.spectrum.foam import Foam
from wgpu_ocean.surface.spectrum_fft import SpectrumFFT
from wgpu_ocean.readback import SurfaceReadback
from wgpu_ocean.renderer import Renderer
from wgpu_ocean import surface
from wgpu_ocean.spectrum.foam import FOAM_ONE, Breaking
from wgpu_ocean.spectrum.model import SpectrumModel, jacobian

SCENES = Path(__file__).resolve().parent.parent / "scenes"
WIDTH, HEIGHT = 96, 64
FAST = ["sky.cubemap_size=128", "water.grid=129", "terrain.enabled=false"]
OPEN_SEA = [*FAST, "water.surface=spectrum", "spectrum.resolution=64", "camera.position=[0, 6, 0]",
            "camera.pitch=-12", "camera.far=300"]


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(WIDTH, HEIGHT, ctx=gpu)


def sea(*overrides):
    return apply_overrides(default_scene(), [*OPEN_SEA, *overrides])


def water_rows(image: np.ndarray) -> np.ndarray:
    """The lower third of a frame looking down at the open sea: water only."""
    return image[2 * HEIGHT // 3:]


def test_the_drawn_surface_is_the_twins(renderer):
    """The chunk's surface_position (the water geometry's), read back after a frame has updated the
    textures, against the float64 twin: within the FFT grid's bilinear sampling (about 2 cm RMS and
    under 10 cm at worst on a 1.7 m sea at N = 128, whose largest patch, 8 swell wavelengths, has
    texels of 10 m), where the sideways displacement alone reaches a metre."""
    scene = sea("spectrum.resolution=128", "camera.position=[0, 2, 0]", "time=9.5")
    renderer.render(scene)
    assert renderer.frame(scene).surface.cascade_count == scene.spectrum.cascades
    xz = np.random.default_rng(4).uniform(-40.0, 40.0, (256, 2))
    drawn = SurfaceReadback(renderer).positions(scene, xz)
    exact = surface.twin(scene).positions(xz)
    assert np.sqrt(np.mean((drawn - exact) ** 2)) < 0.03 and np.max(np.abs(drawn - exact)) < 0.1
    assert np.max(np.abs(exact[:, [0, 2]] - xz)) > 0.5


# -- whitecaps -----------------------------------------------------------------------------------


def folds(model: SpectrumModel, t: float, breaking) -> np.ndarray:
    """(cascades, N, N) each cascade's breaking 0..1 at ``t`` from the twin, in FOAM_ONE units as the
    GPU rounds it: only the breaking cascade's."""
    fields = model.grid_fields(t)
    out = np.zeros(fields.shape[:3])
    c = breaking.cascade
    out[c] = np.round(np.clip((breaking.threshold - jacobian(fields[c])) / breaking.ramp, 0.0, 1.0) * FOAM_ONE)
    return out


def gpu_foam(fft) -> np.ndarray:
    return read_level(fft, fft.foam, 0)[..., 0]


def record(fft, params, t, foam):
    encoder = fft.device.create_command_encoder()
    fft.record(encoder, params, t, foam=foam)
    fft.device.queue.submit([encoder.finish()])


STORMY = dataclasses.replace(SpectrumParams(), resolution=64, cascades=2, wind_speed=18.0, choppiness=1.6,
                             patch_lengths=(60.0, 9.0, 2.0, 0.5))


def test_whitecaps_are_where_the_breaking_cascade_breaks_now(gpu):
    """Without a trail the foam texture is the breaking cascade's breaking now, texel for texel
    (float32 FFT against the float64 twin), the other cascades none, and some of the stormy sea
    breaks while most of it does not."""
    fft = SpectrumFFT(gpu.device)
    fft.update(STORMY)
    foam = Foam.of(FoamParams(lifetime=0.0), fft.model)
    assert foam.breaking.cascade == 0, "the 18 m/s sea's peak (about 80 m) is on the 60 m patch's band"
    record(fft, STORMY, 41.3, foam)
    expected = folds(fft.model, 41.3, foam.breaking) / FOAM_ONE
    got = gpu_foam(fft)
    assert np.max(np.abs(got - expected)) < 2e-3
    assert 0.002 < np.mean(expected[0] > 0.0) < 0.3
    assert np.all(got[1] == 0.0)


def test_only_the_breaking_cascades_layer_holds_foam(gpu):
    """The foam is made on the breaking cascade's layer alone (the chunk samples no other); when a
    new sea breaks on another cascade, the old layer is cleared at every mip level."""
    fft = SpectrumFFT(gpu.device)
    fft.update(STORMY)
    foam = Foam.of(FoamParams(lifetime=0.0), fft.model)
    record(fft, STORMY, 41.3, foam)
    levels = range(STORMY.resolution.bit_length())
    assert np.abs(read_level(fft, fft.foam, 1)[0]).max() > 0.0
    moved = dataclasses.replace(foam, breaking=dataclasses.replace(foam.breaking, cascade=1))
    record(fft, STORMY, 41.4, moved)
    assert all(np.all(read_level(fft, fft.foam, level)[0] == 0.0) for level in levels)
    assert np.abs(read_level(fft, fft.foam, 0)[1]).max() > 0.0, "the 9 m patch's crests are compressed too"
    # No cascade breaks: no foam, even at a threshold every texel's Jacobian is below.
    calm = dataclasses.replace(foam, breaking=Breaking(None, 2.0, 1.0))
    record(fft, STORMY, 41.5, calm)
    assert np.all(gpu_foam(fft) == 0.0)


def test_whitecaps_trail_behind_the_crests_exactly(gpu):
    """With a lifetime the foam is the history on the lattice of earlier times (foam.py), each
    fold fading linearly: the same from a fresh start as carried on from an earlier frame."""
    t = 73.37
    model = SpectrumModel(STORMY)
    foam = Foam.of(FoamParams(lifetime=1.0), model)
    lattice = foam.lattice
    now = lattice.index(t)
    history = np.zeros((STORMY.cascades, STORMY.resolution, STORMY.resolution))
    for j in range(now - lattice.steps + 1, now + 1):
        history = np.maximum(history - lattice.decay, folds(model, j * lattice.step, foam.breaking))
        history = np.maximum(history, 0.0)
    breaking_now = folds(model, t, foam.breaking)
    expected = np.maximum(np.maximum(history - lattice.decay_since(t), 0.0), breaking_now) / FOAM_ONE

    fresh = SpectrumFFT(gpu.device)
    record(fresh, STORMY, t, foam)
    carried = SpectrumFFT(gpu.device)
    for earlier in (t - 0.75, t - 0.4, t):
        record(carried, STORMY, earlier, foam)
    got = gpu_foam(fresh)
    assert np.array_equal(got, gpu_foam(carried))
    assert np.max(np.abs(got - expected)) < 2e-3
    # The trail: foam where nothing breaks now.
    assert np.mean((expected > 0.05) & (breaking_now == 0)) > 0.002


@pytest.mark.parametrize("wind_speed", [3.0, 6.0, 12.0, 20.0, 25.0])
def test_whitecap_cover_follows_monahan(gpu, wind_speed):
    """The foam the GPU makes at the default foam settings, trails included, covers what Monahan &
    O'Muircheartaigh (1980) observed, W = 3.84e-6 U10^3.41, within a factor of 2 from 6 to 25 m/s
    (measured within 10 %), and next to nothing below 4 m/s. Mean over the foam texture at three
    times of a fully developed sea (only the breaking cascade foams, so its layer is the sea's)."""
    monahan = 3.84e-6 * wind_speed ** 3.41
    params = SpectrumParams(wind_speed=wind_speed, fetch=1e7, resolution=64)
    fft = SpectrumFFT(gpu.device)
    fft.update(params)
    foam = Foam.of(FoamParams(), fft.model)
    covers = []
    for t in (100.0, 350.0, 620.0):
        record(fft, params, t, foam)
        covers.append(float(gpu_foam(fft)[foam.breaking.cascade].mean()))
    cover = float(np.mean(covers))
    if wind_speed < 4.0:
        assert cover < 1e-3
    else:
        assert monahan / 2.0 < cover < 2.0 * monahan, (cover, monahan)


def test_foam_view_shows_whitecaps_on_a_storm_and_none_on_a_calm_sea(renderer):
    # Five times the observed cover (half the sea), so that the little sea in view surely breaks.
    stormy = renderer.render(sea("spectrum.wind_speed=20", "spectrum.choppiness=1.6", "foam.coverage=5", "time=12"))
    renderer.view_mode = "foam"
    try:
        storm_foam = water_rows(renderer.render(sea("spectrum.wind_speed=20", "spectrum.choppiness=1.6",
                                                    "foam.coverage=5", "time=12")))
        calm_foam = water_rows(renderer.render(sea("spectrum.wind_speed=1.5", "spectrum.swell_height=1.5",
                                                   "spectrum.swell_period=12", "time=12")))
    finally:
        renderer.view_mode = "final"
    assert np.mean(storm_foam[..., 0] > 40) > 0.02
    assert calm_foam[..., :3].max() == 0
    # The final image carries the foam: off, the same storm is darker where it was.
    no_caps = renderer.render(sea("spectrum.wind_speed=20", "spectrum.choppiness=1.6", "foam.coverage=5",
                                  "foam.whitecaps=0", "time=12"))
    foamy = storm_foam[..., 0] > 40
    assert water_rows(stormy)[foamy].astype(int).sum() > water_rows(no_caps)[foamy].astype(int).sum() * 1.05


# -- time, NaN, still frames ---------------------------------------------------------------------------


def test_the_rendered_sea_repeats_after_its_loop_at_1e7_seconds(renderer):
    """t and t + loop_period give the same bytes at t = 1e7 s (whitecap trail and all), and half a
    second later the sea has moved."""
    scene = load_scene(SCENES / "storm.toml")
    scene = apply_overrides(scene, [*FAST, "spectrum.resolution=64"])
    t = 1e7 + 123.25
    image = renderer.render(dataclasses.replace(scene, time=t))
    again = renderer.render(dataclasses.replace(scene, time=t + scene.spectrum.loop_period))
    assert np.array_equal(image, again)
    assert not np.array_equal(image, renderer.render(dataclasses.replace(scene, time=t + 0.5)))


def spectrum_and_foam_tops() -> list[str]:
    """Every spectrum and foam parameter at the top of its range (the patch lengths decreasing)."""
    items = []
    for spec in param_specs(default_scene()):
        section, _, name = spec.key.partition(".")
        if section not in ("spectrum", "foam") or spec.hi is None:
            continue
        if name == "patch_lengths":
            items.append(f"spectrum.patch_lengths=[{', '.join(str(spec.hi / 8.0 ** i) for i in range(4))}]")
        elif name == "color":
            items.append("foam.color=[1, 1, 1]")
        else:
            items.append(f"{spec.key}={spec.type(spec.hi)}")
    return items


@pytest.mark.parametrize("case", ["no wind", "flat", "shallow", "top of every range"])
def test_no_nan_in_the_rendered_edge_seas(renderer, case):
    """Every pixel of the lower rows is water (a NaN vertex would drop its triangles and show the
    sky) whose normal (the normals view) is unit length and upward (a NaN normal is not), and the
    final image is a lit sea, not black."""
    overrides = {"no wind": ["spectrum.wind_speed=0"], "flat": ["spectrum.wind_speed=0", "spectrum.swell_height=0"],
                 "shallow": ["spectrum.depth=0.1", "foam.shore=1"], "top of every range": spectrum_and_foam_tops()}[case]
    scene = sea(*overrides, "time=77")
    image = renderer.render(scene)
    assert water_rows(image)[..., :3].mean() > 10, case
    renderer.view_mode = "normals"
    try:
        normals = water_rows(renderer.render(scene))[..., :3] / 255.0 * 2.0 - 1.0
    finally:
        renderer.view_mode = "final"
    assert np.all(np.abs(np.linalg.norm(normals, axis=-1) - 1.0) < 0.03), case
    assert np.all(normals[..., 1] > 0.0), case


def test_a_still_frame_computes_nothing_and_the_gerstner_frame_no_fft(renderer):
    scene = sea("time=5")
    renderer.render(scene)
    assert "spectrum_fft" in renderer.stats.passes
    renderer.render(scene)
    assert "spectrum_fft" not in renderer.stats.passes
    renderer.render(dataclasses.replace(scene, time=5.1))
    assert "spectrum_fft" in renderer.stats.passes
    gerstner = Renderer(WIDTH, HEIGHT, ctx=renderer.ctx)
    gerstner.render(apply_overrides(default_scene(), FAST))
    assert "spectrum_fft" not in gerstner.stats.passes
    assert gerstner.shared.surfaces["spectrum"]._fft is None  # the FFT is never made for a Gerstner frame


# -- model only what a pixel can show ------------------------------------------------------------------


def test_cascades_a_pixel_cannot_show_are_left_out_without_changing_the_image(renderer):
    """High above the sea the fine cascades are skipped (fewer cascades drawn), and the image is
    the one drawn with all of them, to within a level; close to the water every cascade is drawn."""
    model = renderer.shared.surfaces["spectrum"]
    lengths = "spectrum.patch_lengths=[250, 35, 5, 0.75]"  # at N = 64 the sides from the spectrum are all long
    high = sea("spectrum.cascades=4", lengths, "camera.position=[0, 150, 0]", "camera.pitch=-30", "camera.far=2000", "time=3")
    low = sea("spectrum.cascades=4", lengths, "camera.position=[0, 2, 0]", "camera.pitch=-20", "time=3")
    skipped = renderer.render(high)
    assert renderer.frame(high).surface.cascade_count < 4
    assert renderer.frame(low).surface.cascade_count == 4
    model.skip_invisible = False
    try:
        assert renderer.frame(high).surface.cascade_count == 4
        everything = renderer.render(high)
    finally:
        model.skip_invisible = True
    difference = np.abs(skipped[..., :3].astype(int) - everything[..., :3].astype(int))
    assert difference.mean() < 0.5 and np.mean(difference > 8) < 0.01


@pytest.mark.parametrize("model", ["gerstner", "spectrum"])
def test_shoreline_foam_where_the_water_is_shallow_over_the_island(renderer, model):
    """foam.shore puts foam on the water just over the island's flanks (small depth delta), none
    in open water (the foam view shows the sky and the island as they are)."""
    base = apply_overrides(default_scene(), ["sky.cubemap_size=128", "water.grid=129", f"water.surface={model}",
                                             "spectrum.resolution=64", "spectrum.wind_speed=3", "time=4"])
    renderer.view_mode = "foam"
    try:
        shore = renderer.render(apply_overrides(base, ["foam.shore=1", "foam.shore_depth=0.05"]))[..., 0]
        none = renderer.render(base)[..., 0]
    finally:
        renderer.view_mode = "final"
    open_water = slice(-HEIGHT // 6, None)  # the rows right in front of the camera
    assert none[open_water].max() == 0
    foam = shore.astype(int) - none
    assert foam.min() >= 0 and np.mean(foam > 40) > 0.002
    assert foam[open_water].max() == 0


def test_the_per_pixel_solve_meets_the_waves_a_pixel_can_show(gpu):
    """The storm solved per pixel against its projected grid (192x192), in the near half of the
    water (rows 128 on; the horizon at row 96): the solve's probes filtered to the ray's footprint
    keep the sea from a field of speckles (measured on the calibrated 7 m storm: RMSE 5.8 levels,
    about 5 % of the pixels more than 16 levels off). Towards the horizon the two part (RMSE 20 in
    rows 96-128): there the grid's cells are metres wide and it misses the crests' relief (against
    the folded sea's first crossing the grid is 21 px off at the median, the solve 0.03 px:
    tests/test_folds.py), so the storm is drawn per pixel."""
    storm = Renderer(192, 192, ctx=gpu)
    shown = {geometry: storm.render(apply_overrides(load_scene(SCENES / "storm.toml"), [f"water.geometry={geometry}"]))
             [128:, :, :3].astype(float) for geometry in ("pixel", "grid")}
    difference = np.abs(shown["pixel"] - shown["grid"])
    assert np.sqrt(np.mean(difference ** 2)) < 8.0
    assert np.mean(difference.max(axis=-1) > 16) < 0.10


def autocorrelation_past(image: np.ndarray, lag: float) -> float:
    """The largest circular autocorrelation of the image's grey levels at lags past ``lag`` pixels."""
    grey = image[..., :3].astype(float).mean(axis=-1)
    grey -= grey.mean()
    power = np.abs(np.fft.fft2(grey)) ** 2
    correlation = np.fft.ifft2(power).real
    correlation /= correlation[0, 0]
    n, m = grey.shape
    rows, columns = np.meshgrid(np.fft.fftfreq(n) * n, np.fft.fftfreq(m) * m, indexing="ij")
    return float(correlation[np.hypot(rows, columns) > lag].max())


def test_nothing_repeats_from_high_above_the_storm(gpu):
    """Straight down from 1500 m the storm's view spans 2.1 km: its largest patch, 8 peak
    wavelengths (2.1 km), repeats at most once across it, so no lag past two peak wavelengths
    (530 m, 32 of 128 pixels; nearer lags are the waves themselves) correlates by more than 0.2
    (0.32 at the 700 m patch's lag before; at 512x512, 0.11 past 24 pixels now)."""
    scene = apply_overrides(load_scene(SCENES / "storm.toml"), [
        "spectrum.resolution=64", "camera.position=[0, 1500, 0]", "camera.pitch=-89", "camera.far=5000",
        "sky.cubemap_size=64"])
    image = Renderer(128, 128, ctx=gpu).render(scene)
    assert autocorrelation_past(image, 32.0) < 0.2


def test_the_trail_fades_smoothly_between_the_foams_time_steps(gpu):
    """Where nothing breaks, nothing new enters the history, so a trail's foam falls linearly in
    time, by dt / lifetime (Foam's lifetime 1 s): 0.03 s apart, a third of a lattice step, each such
    texel 0.03 lower, whether or not a lattice time lies between (a trail that fades in steps, the
    decay since the last lattice time left out, stays put or drops a whole step's 0.095)."""
    model = SpectrumModel(STORMY)
    foam = Foam.of(FoamParams(lifetime=1.0), model)
    t1, dt = 52.61, 0.03
    fields = []
    for t in (t1, t1 + dt):
        fft = SpectrumFFT(gpu.device)
        record(fft, STORMY, t, foam)
        fields.append(gpu_foam(fft)[foam.breaking.cascade])
    quiet = (folds(model, t1, foam.breaking)[foam.breaking.cascade] == 0) & \
            (folds(model, t1 + dt, foam.breaking)[foam.breaking.cascade] == 0)
    trail = quiet & (fields[0] > 0.1) & (fields[0] < 0.9)
    assert trail.sum() > 20, "a trail to watch"
    assert np.abs((fields[0] - fields[1])[trail] - dt / 1.0).max() < 2e-3
