"""The command line's shared options: one --size for every command (--width/--height its older
spelling), help that shows defaults, and render's start-up reported apart from its frame time."""

from __future__ import annotations

import pytest

from wgpu_ocean import cli
from wgpu_ocean.outputs import frame_pattern

COMMANDS = {"render": [], "view": [], "bench": [], "animate": ["--frames", "1", "--out", "x.mp4"],
            "sweep": ["--vary", "time=1,2", "--out", "%d.png"]}


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_takes_size_and_the_old_spelling_sets_one_side(command):
    parse = cli.build_parser().parse_args
    extra = COMMANDS[command]
    assert parse([command, *extra]).size == (1024, 1024)
    assert parse([command, "--size", "320x200", *extra]).size == (320, 200)
    assert parse([command, "--size", "320x200", "--width", "64", *extra]).size == (64, 200)
    assert parse([command, "--height", "48", "--width", "64", *extra]).size == (64, 48)


@pytest.mark.parametrize("bad, message", [("--size=0x10", "0 is not allowed: at least 1 pixels"),
                                          ("--size=big", "'big' is not a size: allowed WxH"),
                                          ("--width=-2", "-2 is not allowed")])
def test_a_bad_size_is_one_line(capsys, bad, message):
    with pytest.raises(SystemExit) as exit:
        cli.build_parser().parse_args(["render", bad])
    assert exit.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_help_shows_the_defaults(capsys):
    with pytest.raises(SystemExit):
        cli.build_parser().parse_args(["render", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "image size in pixels (default: 1024x1024)" in text
    assert "PNG to write (default: ocean.png)" in text
    assert "(default: None)" not in text and "(default: False)" not in text
    with pytest.raises(SystemExit):
        cli.build_parser().parse_args(["animate", "--help"])
    text = capsys.readouterr().out
    assert "--out clip.mp4|frames/%05d.png|frames/#####.png" in text and "%%" not in text


def test_hash_patterns_are_printf_patterns():
    assert frame_pattern("frames/frame_####.png") == "frames/frame_%04d.png"
    assert frame_pattern("frames/%05d.png") == "frames/%05d.png"
    assert frame_pattern("a#b/#.png") == "a#b/#.png"  # two runs: left for the one-field check to refuse


def test_render_reports_start_up_apart_from_the_frame(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert cli.main(["render", "--size", "16x16", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].startswith("start-up: ") and " s to the PNG (imports and scene " in lines[1]
    steps = dict(part.rsplit(" ", 1) for part in lines[1].split("(", 1)[1].split(" s;")[0].split(", "))
    assert list(steps) == ["imports and scene", "device", "renderer", "first frame", "PNG"]
    total = float(lines[1].split()[1])
    assert abs(sum(map(float, steps.values())) - total) <= 0.01 + 0.005 * len(steps)
    assert lines[2].startswith("frame: ") and " ms (16x16, drawn: " in lines[2] and "the timed frame again: " in lines[2]
