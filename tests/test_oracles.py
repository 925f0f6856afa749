"""One oracle per layer: each checks what a layer must do against a value computed independently of
the shaders (the camera math, the spec's formulas), so a one-line bug in that layer fails here even
where the reference images (test_reference_images.py) would only say "something changed".
"""

from __future__ import annotations

import dataclasses
import math

import imageio.v3 as iio
import numpy as np
import pytest

from wgpu_ocean import cli, frame
from wgpu_ocean.colour import linear_to_srgb, srgb_to_linear
from wgpu_ocean.params import ObjectParams, apply_overrides, default_scene
from wgpu_ocean.projected_grid import grid_corners, plane_uv
from wgpu_ocean.reference import pixel_rays
from wgpu_ocean.renderer import Renderer

SIZE = 128
# No waves, bumps or bounce: the water is the plane y = 0, so its normal is +Y everywhere.
FLAT = ["water.bump_height=0", "water.bounce_amplitude=0", "waves.0.amplitude=0", "waves.1.amplitude=0"]
OPEN_SEA = ["terrain.enabled=false", "sky.cubemap_size=64"]
# 8-bit levels: the half-step dither moves a byte by one, and the Fresnel view is an 8-bit grey.
LEVEL = 1.5


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def render_view(renderer, scene, view="final") -> np.ndarray:
    renderer.view_mode = view
    try:
        return renderer.render(scene)[..., :3].astype(np.float64)
    finally:
        renderer.view_mode = "final"


def column_rays(renderer, scene, column: int) -> np.ndarray:
    camera = renderer.camera(scene)
    rows = np.arange(SIZE) + 0.5
    return pixel_rays(camera, SIZE, SIZE, np.full(SIZE, column + 0.5), rows)


# -- Fresnel --------------------------------------------------------------------------------------


def schlick(cos_theta):
    return 0.02 + 0.98 * (1.0 - cos_theta) ** 5


@pytest.mark.parametrize("pitch", [-89.0, -20.0, 0.0])
def test_fresnel_view_follows_schlick_with_f0_002(renderer, pitch):
    """Over flat water N = +Y, so the factor at each pixel is Schlick's of the view ray's angle:
    F0 = 0.02 looking straight down, tending to 1 at the horizon."""
    scene = apply_overrides(default_scene(), [*FLAT, *OPEN_SEA, f"camera.pitch={pitch}", "camera.position=0,5,70"])
    image = render_view(renderer, scene, "fresnel")
    column = SIZE // 2
    dirs = column_rays(renderer, scene, column)
    water = dirs[:, 1] < -1e-3
    expected = 255.0 * schlick(-dirs[water, 1])
    got = image[water, column, 0]
    assert np.abs(got - expected).max() <= LEVEL, np.c_[got, expected][np.abs(got - expected) > LEVEL][:5]
    if pitch == -89.0:
        assert abs(got[SIZE // 2] - 255 * 0.02) <= LEVEL, "F0 at normal incidence"
    if pitch == 0.0:
        assert got[0] > 0.9 * 255, "close to 1 just below the horizon"


# -- subsurface scattering --------------------------------------------------------------------------

SUBSURFACE_COLOR = np.array([0.10, 0.55, 0.45])


# (yaw from the sun's azimuth, strength, the bounce's sine: the water's height in bounce amplitudes)
@pytest.mark.parametrize("yaw_from_sun, strength, lift", [(0.0, 1.0, 1.0), (25.0, 2.0, 1.0), (0.0, 3.0, 1.0 / 6.0),
                                                          (0.0, 3.0, -1.0)])
def test_subsurface_light_through_a_raised_crest_towards_the_sun(renderer, yaw_from_sun, strength, lift):
    """Flat water lifted by the bounce stands at a known height above the rest level, the crest
    height a third of the bounce's amplitude (the Gerstner surface's reach), so the light it lets
    through is exactly the layer's: colour x strength x (height / crest height)^2 (at most 1) x
    cos^4 of the angle between the view and the sun in azimuth x (1 - the view's steepness)^2 x
    (1 - Schlick) x the sun's strength and (1 - its height / 2), added to the water where fog is off; none
    below the rest level, none looking away from the sun."""
    hours, sun_strength = 16.5, 0.8
    sun = frame.sun_direction(hours)
    sun_yaw = math.degrees(math.atan2(sun[2], sun[0]))
    phase = math.asin(lift) / (2.0 * math.pi) % 1.0
    crest = min(max(lift * 3.0, 0.0), 1.0) ** 2
    base = [*FLAT, *OPEN_SEA, "water.bounce_amplitude=0.5", f"water.bounce_phase={phase}", "water.bounce_period=0",
            f"sky.time_of_day={hours}", f"sky.sun_strength={sun_strength}", "fog.color=[0.5, 0.5, 0.5, 0]",
            "camera.position=0,5,70",
            "camera.pitch=-25", f"camera.yaw={sun_yaw + yaw_from_sun}"]
    off = render_view(renderer, apply_overrides(default_scene(), base))
    scene = apply_overrides(default_scene(), [*base, f"water.subsurface={strength}"])
    on = render_view(renderer, scene)
    for column in (SIZE // 4, SIZE // 2, 3 * SIZE // 4):
        dirs = column_rays(renderer, scene, column)
        water = dirs[:, 1] < -0.05
        along = dirs[water][:, [0, 2]] / np.linalg.norm(dirs[water][:, [0, 2]], axis=1, keepdims=True)
        forward = np.clip(along @ (sun[[0, 2]] / np.linalg.norm(sun[[0, 2]])), 0.0, 1.0) ** 4
        across = (1.0 + dirs[water, 1]) ** 2
        amount = (strength * sun_strength * crest * forward * across * (1.0 - schlick(-dirs[water, 1]))
                  * (1.0 - 0.5 * sun[1]))
        expected = np.minimum(255.0 * amount[:, None] * SUBSURFACE_COLOR + off[water, column], 255.0) - off[water, column]
        got = on[water, column] - off[water, column]
        assert np.abs(got - expected).max() <= 2.0, np.c_[got, expected][:3]
        if lift > 0.0:
            assert expected[:, 1].max() > 15.0, "the lobe is there to see"
    away = apply_overrides(default_scene(), [*base, f"water.subsurface={strength}", f"camera.yaw={sun_yaw + 180.0}"])
    away_off = apply_overrides(default_scene(), [*base, f"camera.yaw={sun_yaw + 180.0}"])
    assert np.abs(render_view(renderer, away) - render_view(renderer, away_off)).max() <= 1.0


# -- fog ------------------------------------------------------------------------------------------


def test_full_density_fog_is_the_fog_colour_everywhere(renderer):
    """Density 1 from distance 0 at noon (no fade): sky, water and terrain alike are the fog colour."""
    fog = (0.8, 0.6, 0.4)
    scene = apply_overrides(default_scene(), ["sky.time_of_day=12", f"fog.color=[{fog[0]}, {fog[1]}, {fog[2]}, 1.0]",
                                              "fog.near=0", "fog.far=0", "sky.cubemap_size=64"])
    image = render_view(renderer, scene)
    assert np.abs(image - 255.0 * np.array(fog)).max() <= LEVEL


def test_fog_grows_linearly_between_near_and_far(renderer):
    """Density 1 reached at the far plane: the water halfway there is half way to the fog colour.
    The clear frame has the same fog (so the same fogged sky to reflect) starting only at the far plane."""
    base = [*FLAT, *OPEN_SEA, "sky.time_of_day=12", "camera.position=0,5,70", "camera.pitch=-10",
            "fog.color=[1, 1, 1, 1]", "fog.far=1"]
    clear = render_view(renderer, apply_overrides(default_scene(), [*base, "fog.near=1"]))
    fogged = render_view(renderer, apply_overrides(default_scene(), [*base, "fog.near=0"]))
    scene = apply_overrides(default_scene(), base)
    dirs = column_rays(renderer, scene, SIZE // 2)
    camera = renderer.camera(scene)
    distance = -camera.position[1] / np.minimum(dirs[:, 1], -1e-9)
    amount = np.clip(distance / camera.far, 0.0, 1.0)
    rows = np.nonzero((dirs[:, 1] < -0.02) & (amount < 0.9))[0]
    assert len(rows) > SIZE // 4
    # The shader mixes in linear light on an sRGB target, or in display values: either passes.
    c = clear[rows, SIZE // 2] / 255.0
    display = 255.0 * (c + (1.0 - c) * amount[rows, None])
    linear = 255.0 * linear_to_srgb(srgb_to_linear(c) + (1.0 - srgb_to_linear(c)) * amount[rows, None])
    got = fogged[rows, SIZE // 2]
    assert min(np.abs(got - display).max(), np.abs(got - linear).max()) <= 2.0


# -- local reflection and refraction --------------------------------------------------------------


@pytest.fixture(scope="module")
def box_obj(tmp_path_factory):
    trimesh = pytest.importorskip("trimesh")
    path = tmp_path_factory.mktemp("obj") / "box.obj"
    trimesh.creation.box(extents=(1.0, 1.0, 1.0)).export(str(path))
    return str(path)


def with_box(path, y_centre, *overrides):
    scene = apply_overrides(default_scene(), [*FLAT, *OPEN_SEA, *overrides])
    scene.objects = [ObjectParams(path=path, position=(0.0, y_centre, 60.0), scale=(2.0, 6.0, 2.0),
                                  color=(0.9, 0.1, 0.1))]
    return scene


def redness(image):
    return image[..., 0] - image[..., 2]


def test_reflection_lands_in_the_water_below_an_object_above_it(renderer, box_obj):
    """Clarity 0: the only way the red box can colour the water is as a reflection, mirrored below it."""
    eye = ["camera.position=0,0.6,70", "camera.pitch=-2", "water.clarity=0"]  # grazing: strong Fresnel
    scene = with_box(box_obj, 3.5, *eye)  # y 0.5 .. 6.5, above the water only
    mirrored = render_view(renderer, scene, "reflection")
    shown = render_view(renderer, scene)
    no_box = render_view(renderer, apply_overrides(default_scene(), [*FLAT, *OPEN_SEA, *eye]))
    below_horizon = np.arange(SIZE)[:, None] > SIZE // 2
    target = (mirrored.max(axis=2) > 10) & below_horizon
    assert target.sum() > 30
    gain = redness(shown)[target] - redness(no_box)[target]
    assert np.median(gain) > 10, np.percentile(gain, [10, 50, 90])
    water = below_horizon & ~target
    assert np.abs(shown - no_box).max(axis=2)[water].mean() < 1.0, "the rest of the water is untouched"


def test_refraction_lands_in_the_water_over_an_object_below_it(renderer, box_obj):
    """Soft edges off and a steep view (little reflection): a red box under the water shows through
    it only by the refraction layer, and only where the refraction target holds it."""
    eye = ["camera.position=0,6,70", "camera.pitch=-30", "water.clarity=1", "water.soft_edge_depth=0"]
    scene = with_box(box_obj, -3.6, *eye)  # y -6.6 .. -0.6, under the water only
    squashed = render_view(renderer, scene, "refraction")
    shown = render_view(renderer, scene)
    no_box = render_view(renderer, apply_overrides(default_scene(), [*FLAT, *OPEN_SEA, *eye]))
    target = squashed.max(axis=2) > 10
    assert target.sum() > 30
    gain = redness(shown)[target] - redness(no_box)[target]
    assert np.median(gain) > 10, np.percentile(gain, [10, 50, 90])
    assert np.abs(shown[~target] - no_box[~target]).max(axis=1).mean() < 1.0, "the rest of the water is untouched"


def test_objects_land_where_the_projection_puts_them_in_a_non_square_frame(renderer, box_obj):
    """A 96 x 48 frame from the default camera (level, looking down -Z, vertical field of view
    72 degrees): a point (x, y, -d) from the eye lands at column W / 2 (1 + x / (d tan(fov / 2) W / H))
    and row H / 2 (1 - y / (d tan(fov / 2))), the pinhole's similar triangles with the frame's aspect
    W / H. Two 3 m boxes up in the sky, right and left, are drawn there (their pixels' centre
    within a pixel), so a width/height mix-up, which squeezes the view sideways, fails."""
    width, height = 96, 48
    eye = np.array([0.0, 4.0, 70.0])
    centres = [np.array([8.0, 9.0, 40.0]), np.array([-11.0, 7.5, 44.0])]
    scene = apply_overrides(default_scene(), [*FLAT, *OPEN_SEA])
    boxes = dataclasses.replace(scene, objects=[ObjectParams(path=box_obj, position=tuple(c), scale=(3.0, 3.0, 3.0),
                                                             color=(0.9, 0.1, 0.1)) for c in centres])
    tan_half = math.tan(math.radians(scene.camera.fov) / 2.0)
    renderer.resize(width, height)
    try:
        shown, empty = renderer.render(boxes)[..., :3].astype(float), renderer.render(scene)[..., :3].astype(float)
    finally:
        renderer.resize(SIZE, SIZE)
    assert shown.shape == (height, width, 3)
    drawn = np.abs(shown - empty).max(axis=2) > 30
    drawn[height // 2:] = False  # the sky half: the boxes' reflections lie below the horizon
    rows, columns = np.nonzero(drawn)
    for c in centres:
        x, y, d = c[0] - eye[0], c[1] - eye[1], eye[2] - c[2]
        expected = (width / 2 * (1 + x / (d * tan_half * width / height)), height / 2 * (1 - y / (d * tan_half)))
        mine = (columns >= width / 2) == (x > 0)
        assert mine.sum() > 10, "the box is in view"
        got = (columns[mine].mean() + 0.5, rows[mine].mean() + 0.5)
        assert np.hypot(got[0] - expected[0], got[1] - expected[1]) < 1.0, (got, expected)


# -- the sky cube ---------------------------------------------------------------------------------


def read_cube(renderer) -> np.ndarray:
    """The sky cube's six faces (6, size, size, 4) float32, display values (what the layers blend)."""
    texture = renderer.targets.textures["sky_cube"]
    size = texture.size[0]
    data = renderer.device.queue.read_texture({"texture": texture, "origin": (0, 0, 0)},
                                              {"bytes_per_row": size * 8, "rows_per_image": size}, (size, size, 6))
    return np.frombuffer(data, dtype=np.float16).reshape(6, size, size, 4).astype(np.float32)


def test_every_texel_of_all_six_sky_faces_is_written(renderer):
    renderer.render(apply_overrides(default_scene(), ["sky.cubemap_size=64", "sky.time_of_day=10.5"]))
    cube = read_cube(renderer)
    # A texture starts zeroed; the sky writes alpha 1 and some light into every texel by day.
    assert np.all(cube[..., 3] == 1.0)
    assert np.all(np.isfinite(cube))
    assert np.all(cube[..., :3].max(axis=-1) > 0.0)


@pytest.mark.parametrize("hours, direction", [(6.0, (1.0, 0.0, 0.0)), (12.0, (0.0, 1.0, 0.0)), (18.0, (-1.0, 0.0, 0.0))])
def test_the_sun_is_east_at_six_overhead_at_noon_west_at_eighteen(renderer, hours, direction):
    """East is +X, west -X (params doc): the sun disc, the brightest part of a cloudless sky, lies there."""
    from wgpu_ocean.assets import cube_face_directions

    scene = apply_overrides(default_scene(), ["sky.cubemap_size=64", f"sky.time_of_day={hours}",
                                              "sky.cloud_proportion=0", "fog.color=[1, 1, 1, 0]",
                                              "sky.sun_shininess=200"])
    renderer.render(scene)
    cube = read_cube(renderer)
    luma = cube[..., :3] @ np.array([0.2126, 0.7152, 0.0722])
    dirs = cube_face_directions(cube.shape[1])
    brightest = luma >= luma.max() - 1e-3
    centre = dirs[brightest].sum(axis=0)
    centre /= np.linalg.norm(centre)
    angle = math.degrees(math.acos(np.clip(centre @ np.array(direction), -1.0, 1.0)))
    assert angle < 6.0, (centre, angle)
    assert np.allclose(frame.sun_direction(hours), direction, atol=1e-9)


def spec_sun(hours: float) -> np.ndarray:
    """REFERENCE.md: theta = hours / 24 * 2 pi - pi / 2, sun = (cos theta, sin theta, 0)."""
    theta = hours / 24.0 * 2.0 * math.pi - math.pi / 2.0
    return np.array([math.cos(theta), math.sin(theta), 0.0])


def face_bilinear(faces: np.ndarray, size: int) -> np.ndarray:
    """(6, size, size, 3) display values of a layer cube sampled at the centres of a size^2 cube's
    texels, with linear filtering on each face (exact away from the face borders)."""
    n = faces.shape[1]
    x = (np.arange(size) + 0.5) / size * n - 0.5
    i0 = np.clip(np.floor(x).astype(int), 0, n - 1)
    i1 = np.clip(i0 + 1, 0, n - 1)
    w = (x - np.floor(x))[None, :, None, None]
    f = faces[..., :3].astype(np.float64) / 255.0
    rows = f[:, i0] * (1 - w) + f[:, i1] * w
    w = w.reshape(1, 1, size, 1)
    return rows[:, :, i0] * (1 - w) + rows[:, :, i1] * w


def sky_layers(scene, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The original's four sky layers (REFERENCE.md, "The frame", 1.1-1.4) in float64 for every texel
    of a size^2 cube: (display colour (6, size, size, 3), cloud intensity C)."""
    from wgpu_ocean import assets
    from wgpu_ocean.passes.sky_cube import NEBULA_SIZE, star_size

    sky = scene.sky
    n = assets.cube_face_directions(size)
    light = spec_sun(sky.time_of_day)
    gradient = assets.asset("sky_gradient")[:, :3].astype(np.float64) / 255.0

    def ramp(u):
        x = np.clip(u * len(gradient) - 0.5, 0.0, len(gradient) - 1.0)
        k = np.minimum(np.floor(x).astype(int), len(gradient) - 2)
        return gradient[k] + (gradient[k + 1] - gradient[k]) * (x - k)[..., None]

    a1 = 0.25 * (light[1] + 1.0)
    peak, horizon = ramp(np.array(a1)), ramp(np.array(1.0 - a1)) * (1.0 - sky.sun_horizon_darkness)
    d = (n @ light)[..., None]
    atmosphere = np.where(d >= 0.0, horizon + (peak - horizon) * d, horizon * (1.0 - np.abs(d) * (1.0 - abs(light[1]))))
    atmosphere = atmosphere + np.where(d > 0.0, sky.sun_strength * np.maximum(d, 0.0) ** sky.sun_shininess, 0.0)
    atmosphere = np.minimum(atmosphere, 1.0)  # each layer is drawn into an 8-bit framebuffer, which clamps it
    alpha = np.maximum((light[1] + 1.0) / 1.1 if light[1] < 0.1 else 1.0, (d + 1.0) / 2.0)
    stars = face_bilinear(assets.asset("stars", size=star_size(size), seed=sky.seed), size)
    color = stars + (atmosphere - stars) * np.clip(alpha, 0.0, 1.0)

    nebula = face_bilinear(assets.asset("nebula", size=NEBULA_SIZE, seed=sky.seed), size)
    c = linear_to_srgb(nebula @ np.array([0.2126, 0.7152, 0.0722]))[..., None]
    p, overcast = sky.cloud_proportion, np.clip(light[1], 0.0, 1.0) * sky.overcast
    cloudy = (p > 0.0) & (c > 1.0 - p)
    grey = np.clip(light[1], 0.2, 1.0)
    cloud_rgb = np.where(cloudy, grey + (c - grey) * overcast, 0.5)
    cloud_alpha = np.where(cloudy, (c - (1.0 - p)) / max(p, 1e-12), overcast)
    color = color + (cloud_rgb - color) * np.clip(cloud_alpha, 0.0, 1.0)
    r, g, b, density = scene.fog.color
    fog = np.array([r, g, b]) * np.clip(light[1], 0.0, 1.0)
    color = color + (fog - color) * density
    return np.clip(color, 0.0, 1.0), c[..., 0]


@pytest.mark.parametrize("overrides", [
    ["sky.time_of_day=9"],
    ["sky.time_of_day=6.3", "sky.sun_horizon_darkness=0.6"],
    ["sky.time_of_day=12", "sky.overcast=0.5", "sky.cloud_proportion=0.8"],
    ["sky.time_of_day=17.5", "sky.sun_shininess=20", "fog.color=[0.9, 0.7, 0.5, 0.3]"],
    ["sky.time_of_day=0.5"],
    ["sky.time_of_day=7"],
], ids=["9h", "6.3h dark horizon", "noon overcast", "17.5h fog", "night", "7h low sun under the veil"])
def test_sky_cube_is_the_four_layers_of_the_spec(renderer, overrides):
    """Every sky texel against the spec's stars, atmosphere and sun, clouds and fog, evaluated in
    float64 from the same assets (face interiors: the GPU filters across face borders)."""
    size = 64
    scene = apply_overrides(default_scene(), [f"sky.cubemap_size={size}", *overrides])
    renderer.render(scene)
    gpu = read_cube(renderer)[..., :3]
    expected, c = sky_layers(scene, size)
    interior = np.zeros((6, size, size), bool)
    interior[:, 1:-1, 1:-1] = True
    # The cloud layer switches at its threshold; texels right at it may fall either side.
    clear_of_threshold = np.abs(c - (1.0 - scene.sky.cloud_proportion)) > 2e-3
    keep = interior & clear_of_threshold
    error = np.abs(gpu - expected).max(axis=-1)[keep]
    assert keep.mean() > 0.8
    assert error.max() < 1.0 / 255, (error.max() * 255, np.argwhere(np.abs(gpu - expected).max(axis=-1) * keep > 1 / 255)[:5])


def test_a_low_sun_behind_the_veil_is_a_grey_disc(renderer):
    """At 7 a.m. the sun's lobe is past white; the original's 8-bit face held it as white (1), so the
    grey cloud (0.259, the sun's height) and grey fog over it leave a neutral grey disc:
    ((1 - a) + a * 0.259) (1 - 0.1) + 0.1 * 0.259 for the cloud alpha a there, not the white (or
    peach) a sun of 2 under the same veil would give."""
    from wgpu_ocean import assets

    size = 64
    scene = apply_overrides(default_scene(), [f"sky.cubemap_size={size}", "sky.time_of_day=7"])
    renderer.render(scene)
    gpu = read_cube(renderer)[..., :3].astype(np.float64)
    _, c = sky_layers(scene, size)
    light = spec_sun(7.0)
    disc = assets.cube_face_directions(size) @ light > math.cos(math.radians(2.0))
    assert 2 <= disc.sum() <= 8
    alpha = np.clip((c[disc] - 0.4) / 0.6, 0.0, 1.0)
    assert alpha.min() > 0.1  # the veil does lie over the sun in this draw of the clouds
    grey = ((1.0 - alpha) + alpha * light[1]) * 0.9 + 0.1 * light[1]
    assert np.all(np.abs(gpu[disc] - grey[:, None]) < 1.5 / 255), (gpu[disc] * 255, grey * 255)


# -- the projected grid ---------------------------------------------------------------------------


@pytest.mark.parametrize("pitch, yaw", [(-40.0, -90.0), (-60.0, 10.0), (-89.0, -90.0)])
def test_the_grid_is_tight_to_the_frustum(renderer, pitch, yaw):
    """With nothing displacing the water the grid must just hold the frustum's footprint on the plane:
    the rays through the screen's corners meet the plane on the grid's edge (a wider grid spends its
    vertices off screen)."""
    scene = apply_overrides(default_scene(), [*FLAT, *OPEN_SEA, f"camera.pitch={pitch}", f"camera.yaw={yaw}"])
    camera = renderer.camera(scene)
    assert renderer.surface_for(scene).prepare(scene, camera).vertical == 0.0
    corners = grid_corners(camera, 0.0, SIZE, 0.0)
    rays = camera.ray_directions(np.array([[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]]))
    assert np.all(rays[:, 1] < 0.0), "every corner ray meets the water"
    eye = camera.local_position
    hits = eye[None] + rays * (-eye[1] / rays[:, 1])[:, None]
    uv, w = plane_uv(corners, hits[:, [0, 2]])
    assert np.all(w > 0.0) and np.all((uv > -1e-9) & (uv < 1.0 + 1e-9)), uv
    to_edge = np.minimum(uv, 1.0 - uv).min(axis=1)
    assert to_edge.max() < 1e-3, uv


# -- dither and the written image -----------------------------------------------------------------


def test_dither_moves_neighbouring_bytes_but_not_the_mean(renderer, monkeypatch):
    scene = apply_overrides(default_scene(), OPEN_SEA)
    dithered = render_view(renderer, scene)
    monkeypatch.setattr(frame, "DITHER_STEPS", 0.0)
    plain = render_view(renderer, scene)
    difference = dithered - plain
    assert np.abs(difference).max() <= 2
    assert np.mean(difference != 0) > 0.2, "the dither changes many pixels"
    for region in (difference[: SIZE // 3], difference[-SIZE // 3:]):
        assert abs(region.mean()) < 0.1, "and keeps the mean"


def test_the_written_png_is_the_rendered_image_row_for_row(renderer, tmp_path):
    out = tmp_path / "frame.png"
    assert cli.main(["render", "--width", "48", "--height", "40", "--out", str(out),
                     "--set", "sky.cubemap_size=64"]) == 0
    expected = Renderer(48, 40, ctx=renderer.ctx).render(apply_overrides(default_scene(), ["sky.cubemap_size=64"]))
    written = iio.imread(out)
    assert written.shape == (40, 48, 3)
    assert np.array_equal(written, expected[..., :3])
