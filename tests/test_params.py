"""The parameter model: defaults from REFERENCE.md, TOML round trips, overrides, errors."""

import copy
import dataclasses
import math
from pathlib import Path

import pytest

from wgpu_ocean import params as P
from wgpu_ocean.io import tomllib  # tomllib, or tomli on Python 3.10
from wgpu_ocean.params import ParamError
from wgpu_ocean.params.values import keyframe_field

REPO = Path(__file__).resolve().parent.parent
DEFAULT_TOML = REPO / "scenes" / "default.toml"


def test_defaults_match_reference():
    s = P.default_scene()
    assert s.camera.position == (0.0, 4.0, 70.0)
    assert (s.camera.yaw, s.camera.pitch, s.camera.fov) == (-90.0, 0.0, 72.0)
    assert (s.camera.near, s.camera.far) == (0.1, 100.0)
    sky = s.sky
    assert (sky.time_of_day, sky.cloud_proportion, sky.overcast) == (9.0, 0.6, 0.0)
    assert (sky.sun_horizon_darkness, sky.sun_shininess, sky.sun_strength) == (0.25, 50.0, 1.0)
    assert sky.seconds_per_hour == 1.0 and sky.animate is False
    assert s.fog.color == (1.0, 1.0, 1.0, 0.1) and (s.fog.near, s.fog.far) == (0.0, 1.0)
    w = s.water
    assert (w.clarity, w.tint_depth, w.soft_edge_depth) == (0.3, 0.1, 0.05)
    assert (w.bump_scale, w.bump_height) == (0.02, 1.0)
    assert (w.bounce_amplitude, w.bounce_phase, w.bounce_period) == (0.1, 0.0, 3.0)
    assert w.grid == 513 and w.animate is True
    assert s.time == 0.0 and s.objects == []
    assert len(s.waves) == 4
    w0, w1, w2, w3 = s.waves
    assert (w0.amplitude, w0.frequency, w0.speed, w0.steepness, w0.direction) == (0.06, 1.0, 2.0, 1.0, (1.0, 0.0))
    assert (w1.amplitude, w1.frequency, w1.speed, w1.steepness) == (0.1, 1.0, 0.2, 0.0)
    assert w1.direction == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))
    for inactive in (w2, w3):
        assert inactive == P.WaveParams(0.0, 0.0, 0.0, 0.0, (1.0, 0.0))
    P.validate(s)


def test_default_toml_is_default_scene():
    assert P.load_scene(DEFAULT_TOML) == P.default_scene()


def test_default_toml_spells_out_every_parameter():
    data = tomllib.loads(DEFAULT_TOML.read_text())
    spelled = {s.key for s in P.param_specs(P.default_scene())}
    written = set()
    for section, value in data.items():
        if isinstance(value, dict):
            written |= {f"{section}.{k}" for k in value}
        elif section == "waves":
            written |= {f"waves.{i}.{k}" for i, wave in enumerate(value) for k in wave}
        elif section != "objects":
            written.add(section)
    assert written == spelled


def modified_scene(tmp_path):
    s = P.apply_overrides(
        P.default_scene(),
        ["sky.time_of_day=18.5", "fog.color=0.5,0.6,0.7,0.3", "water.grid=129", "terrain.enabled=false", "time=3.25"],
    )
    s.waves = s.waves[:1]
    s.objects = [P.ObjectParams(path=str(tmp_path / "boat.obj"), position=(1.0, 2.0, 3.0), color=(0.1, 0.2, 0.3))]
    P.validate(s)
    return s


def test_toml_round_trip_default():
    s = P.default_scene()
    assert P.scene_from_dict(tomllib.loads(P.scene_to_toml(s))) == s


def test_toml_round_trip_modified(tmp_path):
    s = modified_scene(tmp_path)
    text = P.scene_to_toml(s)
    back = P.scene_from_dict(tomllib.loads(text))
    assert back == s
    assert len(back.waves) == 1 and back.objects[0].path == str(tmp_path / "boat.obj")
    (tmp_path / "scene.toml").write_text(text)
    assert P.load_scene(tmp_path / "scene.toml") == s


def test_missing_keys_take_defaults_and_waves_replace():
    s = P.scene_from_dict({"sky": {"time_of_day": 12}, "waves": [{"amplitude": 0.2, "direction": [0, 1]}]})
    assert s.sky.time_of_day == 12.0 and isinstance(s.sky.time_of_day, float)
    assert s.sky.cloud_proportion == 0.6
    assert s.waves == [P.WaveParams(amplitude=0.2, direction=(0.0, 1.0))]
    assert s.camera == P.CameraParams()


def test_object_paths_resolve_against_scene_folder(tmp_path):
    (tmp_path / "meshes").mkdir()
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text('[[objects]]\npath = "meshes/rock.obj"\nscale = [2, 2, 2]\n')
    s = P.load_scene(scene_file)
    assert s.objects[0].path == str(tmp_path.resolve() / "meshes" / "rock.obj")
    assert s.objects[0].scale == (2.0, 2.0, 2.0)
    assert s.objects[0].color == (0.6, 0.6, 0.6)


def test_integral_float_accepted_for_int():
    assert P.scene_from_dict({"sky": {"cubemap_size": 256.0}}).sky.cubemap_size == 256


def test_overrides_vectors_bools_and_scalars():
    base = P.default_scene()
    s = P.apply_overrides(
        base,
        [
            "camera.position=0,10,50",
            "fog.color=[1, 0.9, 0.8, 0.2]",
            "sky.time_of_day=18",
            "water.animate=false",
            "sky.animate=true",
            "time=12.5",
            "waves.0.amplitude=0.2",
            "waves.1.direction=0,1",
        ],
    )
    assert s.camera.position == (0.0, 10.0, 50.0)
    assert s.fog.color == (1.0, 0.9, 0.8, 0.2)
    assert s.sky.time_of_day == 18.0
    assert s.water.animate is False and s.sky.animate is True
    assert s.time == 12.5
    assert s.waves[0].amplitude == 0.2 and s.waves[1].direction == (0.0, 1.0)
    assert base == P.default_scene(), "apply_overrides mutated its input"


def test_override_pads_waves():
    one = P.scene_from_dict({"waves": [{"amplitude": 0.1, "frequency": 1.0}]})
    before = copy.deepcopy(one)
    s = P.apply_overrides(one, ["waves.2.amplitude=0.05"])
    assert len(s.waves) == 3
    assert s.waves[1] == P.WaveParams()  # inactive, direction (1, 0)
    assert s.waves[2].amplitude == 0.05 and s.waves[2].direction == (1.0, 0.0)
    assert one == before and len(one.waves) == 1


def test_get_and_set_param():
    s = P.default_scene()
    assert P.get_param(s, "waves.1.speed") == 0.2
    assert P.get_param(s, "camera.fov") == 72.0
    t = P.set_param(s, "camera.fov", 60)
    assert t.camera.fov == 60.0 and s.camera.fov == 72.0
    with pytest.raises(ParamError, match=r"camera\.fov = 200"):
        P.set_param(s, "camera.fov", 200)


def error_of(fn, *args) -> str:
    with pytest.raises(ParamError) as info:
        fn(*args)
    message = str(info.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize(
    "data, names",
    [
        ({"sky": {"tim_of_day": 3}}, ["'sky.tim_of_day'", "time_of_day"]),
        ({"skies": {}}, ["'skies'", "camera"]),
        ({"sky": {"time_of_day": "noon"}}, ["sky.time_of_day", "'noon'"]),
        ({"sky": {"time_of_day": 30.0}}, ["sky.time_of_day = 30.0 is out of range", "0..24"]),
        ({"sky": {"cubemap_size": 100.5}}, ["sky.cubemap_size", "100.5", "integer"]),
        ({"sky": {"animate": 1}}, ["sky.animate = 1", "true or false"]),
        ({"camera": {"fov": True}}, ["camera.fov = True"]),
        ({"camera": {"position": [0, 1]}}, ["camera.position = [0, 1]", "3"]),
        ({"camera": {"position": [0, float("inf"), 1]}}, ["camera.position", "inf", "finite"]),
        ({"fog": {"near": 0.8, "far": 0.5}}, ["fog.near = 0.8", "fog.far = 0.5"]),
        ({"waves": [{"direction": [0, 0]}]}, ["waves.0.direction = (0.0, 0.0)", "zero length"]),
        ({"waves": [{}] * 5}, ["waves", "5", "at most 4"]),
        ({"waves": {"amplitude": 1}}, ["waves", "array"]),
        ({"objects": [{"position": [0, 0, 0]}]}, ["objects.0.path", "required"]),
        ({"terrain": {"seed": -1}}, ["terrain.seed = -1", ">= 0"]),
    ],
)
def test_bad_scene_data_names_key_and_value(data, names):
    message = error_of(P.scene_from_dict, data)
    for name in names:
        assert name in message


def test_invalid_toml_names_file_and_position(tmp_path):
    bad = tmp_path / "broken.toml"
    bad.write_text("[sky]\ntime_of_day = = 3\n")
    message = error_of(P.load_scene, bad)
    assert "broken.toml" in message and "line 2" in message


def test_missing_file_names_file(tmp_path):
    assert "nope.toml" in error_of(P.load_scene, tmp_path / "nope.toml")


def test_bad_value_in_file_names_file_and_key(tmp_path):
    bad = tmp_path / "hot.toml"
    bad.write_text("[sky]\ntime_of_day = 30.0\n")
    message = error_of(P.load_scene, bad)
    assert "hot.toml" in message and "sky.time_of_day = 30.0" in message


@pytest.mark.parametrize(
    "override, names",
    [
        ("sky.time_of_day", ["'sky.time_of_day'", "KEY=VALUE"]),
        ("=3", ["'=3'"]),
        ("sky.tim_of_day=3", ["'sky.tim_of_day'"]),
        ("sky=3", ["'sky'"]),
        ("sky.time_of_day=30", ["sky.time_of_day = 30", "0..24"]),
        ("sky.time_of_day=late", ["sky.time_of_day = 'late'"]),
        ("camera.position=1,2", ["camera.position = [1.0, 2.0]"]),
        ("water.animate=1", ["water.animate = 1", "true or false"]),
        ("waves.4.amplitude=0.1", ["'4'", "waves.4.amplitude", "0..3"]),
        ("waves.x.amplitude=0.1", ["'x'", "waves.x.amplitude"]),
        ("waves.0.amp=0.1", ["'waves.0.amp'", "amplitude"]),
        ("waves.0.direction=0,0", ["waves.0.direction = (0.0, 0.0)"]),
        ("objects.0.scale=1,1,1", ["'0'", "objects.0.scale"]),
    ],
)
def test_bad_override_names_key_and_value(override, names):
    base = P.default_scene()
    message = error_of(P.apply_overrides, base, [override])
    for name in names:
        assert name in message
    assert base == P.default_scene()


def test_object_path_not_overridable(tmp_path):
    s = modified_scene(tmp_path)
    assert "objects.0.path" in error_of(P.apply_overrides, s, ["objects.0.path=other.obj"])


def test_override_order_does_not_matter_for_fog():
    s = P.apply_overrides(P.default_scene(), ["fog.near=0.6", "fog.far=0.7"])
    assert (s.fog.near, s.fog.far) == (0.6, 0.7)
    s = P.apply_overrides(s, ["fog.near=0.1", "fog.far=0.2"])
    assert (s.fog.near, s.fog.far) == (0.1, 0.2)
    message = error_of(P.apply_overrides, s, ["fog.near=0.9"])
    assert "fog.near = 0.9" in message and "fog.far = 0.2" in message


def test_validate_rejects_programmatic_mistakes():
    s = P.default_scene()
    s.camera.position = [0.0, 4.0, 70.0]  # a list would break equality with a loaded scene
    assert "camera.position" in error_of(P.validate, s)
    s = P.default_scene()
    s.waves.append(P.WaveParams())
    assert "at most 4" in error_of(P.validate, s)
    s = P.default_scene()
    s.camera.position = (0.0, math.nan, 70.0)
    assert "camera.position" in error_of(P.validate, s)


def field_count(cls) -> int:
    return len(dataclasses.fields(cls))


def test_param_specs_cover_every_field(tmp_path):
    s = modified_scene(tmp_path)
    s.waves = P.default_scene().waves
    specs = P.param_specs(s)
    sections = [P.CameraParams, P.SkyParams, P.FogParams, P.WaterParams, P.TerrainParams, P.SpectrumParams, P.FoamParams,
                P.RipplesParams]
    expected = (
        sum(field_count(c) for c in sections)
        + len(s.waves) * field_count(P.WaveParams)
        + 1  # time
        + len(s.objects) * (field_count(P.ObjectParams) - 1)  # path is not editable
    )
    keys = [spec.key for spec in specs]
    assert len(keys) == expected == len(set(keys))
    assert keys[0] == "camera.position" and "waves.3.direction" in keys and "objects.0.color" in keys
    assert "objects.0.path" not in keys
    for spec in specs:
        assert P.get_param(s, spec.key) is not None  # every spec key resolves


def test_param_spec_defaults_within_range():
    for spec in P.param_specs(P.default_scene()):
        assert spec.type in (float, int, bool, tuple, str)
        if spec.type is str:
            assert spec.choices and spec.default in spec.choices, spec.key
            continue
        components = spec.default if spec.length else (spec.default,)
        if spec.length:
            assert spec.type is tuple and len(spec.default) == spec.length
        for c in components:
            if spec.type is bool:
                assert isinstance(c, bool)
                continue
            assert math.isfinite(c)
            assert spec.lo is None or c >= spec.lo, spec.key
            assert spec.hi is None or c <= spec.hi, spec.key


def test_param_spec_defaults_are_default_scene_values():
    by_key = {s.key: s for s in P.param_specs(P.default_scene())}
    assert by_key["waves.1.amplitude"].default == 0.1
    assert by_key["sky.time_of_day"].default == 9.0
    assert by_key["sky.time_of_day"].lo == 0 and by_key["sky.time_of_day"].hi == 24


def test_params_markdown_lists_every_key():
    table = P.params_markdown()
    lines = table.strip().splitlines()
    assert lines[0] == "| key | default | range | doc |"
    specs = P.param_specs(P.default_scene())
    object_fields = len(dataclasses.fields(P.ObjectParams)) - 1  # path is not editable
    assert len(lines) == 2 + len(specs) + object_fields
    assert "| `sky.time_of_day` | 9 | 0..24 |" in table
    assert "| `water.surface` | gerstner | gerstner / spectrum |" in table
    assert "| `objects.N.float` | false | true / false |" in table


def test_a_choice_parameter_takes_only_its_names(tmp_path):
    """water.geometry: set by --set or the scene file, one of its names, never keyframed."""
    assert P.apply_overrides(P.default_scene(), ["water.geometry=grid"]).water.geometry == "grid"
    with pytest.raises(P.ParamError, match=r"water.geometry = 'mesh' is not one of the choices: allowed pixel or grid"):
        P.apply_overrides(P.default_scene(), ["water.geometry=mesh"])
    path = tmp_path / "scene.toml"
    path.write_text('[water]\ngeometry = "grid"\n')
    assert P.load_scene(path).water.geometry == "grid"
    path.write_text("[water]\ngeometry = 3\n")
    with pytest.raises(P.ParamError, match="allowed pixel or grid"):
        P.load_scene(path)
    with pytest.raises(P.ParamError, match="a choice and cannot be keyframed"):
        keyframe_field(P.default_scene(), "water.geometry")
