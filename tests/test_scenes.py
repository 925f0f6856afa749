"""Scenes by name (the shipped scenes/*.toml, package data in a wheel) and settings that would do
nothing on the scene's surface model, refused in one line."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from wgpu_ocean.params import (ParamError, apply_overrides, default_scene, find_scene, load_scene, scene_description,
                               scene_from_dict, set_param, shipped_scenes)

ROOT = Path(__file__).resolve().parents[1]


def cli(args, cwd):
    return subprocess.run([sys.executable, "-m", "wgpu_ocean", *args], cwd=cwd, capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=120)


def test_every_shipped_scene_loads_by_name_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no scenes/ folder here
    names = shipped_scenes()
    assert {"default", "storm", "calm", "breeze", "bay_day"} <= set(names)
    for name in names:
        scene = load_scene(name)
        assert scene == load_scene(f"scenes/{name}.toml") == load_scene(f"{name}.toml")
        assert scene == load_scene(ROOT / "scenes" / f"{name}.toml")


def test_a_file_that_exists_wins_over_a_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "storm.toml").write_text("time = 5.0\n")
    assert find_scene("storm.toml") == Path("storm.toml")
    assert load_scene("storm.toml").time == 5.0
    assert load_scene("storm").water.surface == "spectrum"  # a bare name is the shipped scene when no file has it


def test_an_unknown_scene_names_the_shipped_ones(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ParamError) as error:
        load_scene("stormy")
    assert str(error.value) == ("stormy: no such scene file, and not a shipped scene: allowed a TOML file or one of "
                                f"{', '.join(shipped_scenes())} (wgpu-ocean scenes lists them)")
    with pytest.raises(ParamError, match="no such scene file"):
        load_scene("elsewhere/storm.toml")  # a folder that is not scenes/: not the shipped one


def test_scenes_lists_each_with_its_own_description(tmp_path):
    result = cli(["scenes"], tmp_path)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert [line.split()[0] for line in lines] == list(shipped_scenes())
    storm = next(line for line in lines if line.startswith("storm "))
    assert storm.split(None, 1)[1] == scene_description(shipped_scenes()["storm"])
    assert storm.split(None, 1)[1].startswith("A gale on the open sea: 20 m/s of wind")


def test_a_description_is_the_first_sentence_of_the_opening_comment(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("# A quiet sea under a\n# grey sky. More words.\n#   wgpu-ocean render --scene s\ntime = 1.0\n")
    assert scene_description(path) == "A quiet sea under a grey sky."


# --- settings that do nothing ----------------------------------------------------------------------


@pytest.mark.parametrize("key, model", [("spectrum.wind_speed=20", "spectrum"), ("foam.coverage=0.5", "spectrum"),
                                        ("foam.lifetime=1", "spectrum")])
def test_a_spectrum_setting_on_the_gerstner_scene_is_refused(key, model):
    with pytest.raises(ParamError) as error:
        apply_overrides(default_scene(), [key], acting_only=True)
    name = key.partition("=")[0]
    assert str(error.value) == (f"{name} has no effect on this scene's gerstner surface: it acts on the {model} "
                                f"surface only (set water.surface={model} as well to use it)")


@pytest.mark.parametrize("key", ["waves.0.amplitude=0.2", "waves.3.speed=1", "water.bump_height=2",
                                 "water.bounce_period=5"])
def test_a_gerstner_setting_on_the_spectrum_sea_is_refused(key):
    with pytest.raises(ParamError, match=f"^{key.partition('=')[0]} has no effect on this scene's spectrum surface"):
        apply_overrides(load_scene("storm"), [key], acting_only=True)


def test_settings_that_act_everywhere_or_come_with_their_model_are_taken():
    switched = apply_overrides(default_scene(), ["spectrum.wind_speed=20", "water.surface=spectrum"], acting_only=True)
    assert switched.spectrum.wind_speed == 20
    assert apply_overrides(default_scene(), ["foam.shore=0.5", "sky.time_of_day=18"], acting_only=True).foam.shore == 0.5
    assert set_param(load_scene("storm"), "water.surface", "gerstner", acting_only=True).water.surface == "gerstner"
    with pytest.raises(ParamError, match="no effect"):
        set_param(default_scene(), "spectrum.gamma", 2.0, acting_only=True)  # the viewer's and the scripts' path too
    # A tool may set them on purpose (the spectrum bench times the spectrum section of any scene).
    assert apply_overrides(default_scene(), ["spectrum.resolution=64"]).spectrum.resolution == 64


def test_a_scene_file_may_spell_out_defaults_but_not_change_what_does_nothing(tmp_path):
    load_scene("default")  # the template writes every [spectrum] key at its default on the Gerstner scene
    with pytest.raises(ParamError, match="spectrum.wind_speed has no effect on this scene's gerstner surface"):
        scene_from_dict({"spectrum": {"wind_speed": 20.0}})
    with pytest.raises(ParamError, match="^waves has no effect on this scene's spectrum surface"):
        scene_from_dict({"water": {"surface": "spectrum"}, "waves": [{"amplitude": 0.2, "frequency": 1.0}]})
    with pytest.raises(ParamError, match=r"^keyframes.0: spectrum.wind_speed has no effect"):
        scene_from_dict({"keyframes": [{"t": 0.0, "spectrum": {"wind_speed": 12.0}}]})


def test_the_cli_says_so_in_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "x.png"
    result = cli(["render", "--set", "spectrum.wind_speed=20", "--size", "16x16", "--out", str(out)], tmp_path)
    assert result.returncode == 2
    assert result.stderr == ("wgpu-ocean: error: spectrum.wind_speed has no effect on this scene's gerstner surface: "
                             "it acts on the spectrum surface only (set water.surface=spectrum as well to use it)\n")
    assert not out.exists()


def test_sweep_refuses_a_varied_key_that_does_nothing_unless_it_varies_the_model_too(tmp_path):
    result = cli(["sweep", "--vary", "spectrum.wind_speed=5,10", "--out", str(tmp_path / "%d.png")], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith("wgpu-ocean: error: --vary spectrum.wind_speed has no effect on this scene's gerstner")
    result = cli(["sweep", "--scene", "storm", "--vary", "waves.0.amplitude=0.1,0.2", "--out", str(tmp_path / "%d.png")],
                 tmp_path)
    assert result.returncode == 2 and "--vary waves.0.amplitude has no effect on this scene's spectrum" in result.stderr
    assert list(tmp_path.iterdir()) == []
    # Varying the model too: the key acts in the Gerstner images (the sweep's checks pass; --index
    # onto a folder stops it there, before anything renders).
    result = cli(["sweep", "--scene", "storm", "--vary", 'water.surface="spectrum","gerstner"', "--vary",
                  "waves.0.amplitude=0.1", "--index", str(tmp_path), "--out", str(tmp_path / "%d.png")], tmp_path)
    assert result.returncode == 2 and "--index" in result.stderr and "must end in .json" in result.stderr
