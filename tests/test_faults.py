"""Nothing lost, nothing hung, nothing silent: result files that are whole or absent, bounded counts,
and one line (never a traceback) for every fault a command can meet.

Full disks are a 16 KB tmpfs where this process may mount one (root, as CI runs), else a failing
write or a fake ffmpeg that fails as the real one does when its disk fills. Renders are 16x16 or
64x64 with a coarse grid, so each command is a few seconds of start-up and milliseconds of drawing.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import signal
import stat
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest

from wgpu_ocean import animate as animate_module
from wgpu_ocean import cli
from wgpu_ocean import renderer as renderer_module
from wgpu_ocean import io as wio
from wgpu_ocean.assets import cache as asset_cache

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["--width", "16", "--height", "16", "--set", "water.grid=9"]
ERROR = "wgpu-ocean: "


def run_cli(*argv) -> int:
    try:
        return cli.main([str(a) for a in argv])
    except SystemExit as exit:  # argparse's own errors
        return exit.code


PROGRESS = re.compile(r"^[\w ]+: +\d+%\|")  # a tqdm bar, "animate:  40%|####      | 2/5 [...]"


def own_lines(err: str) -> list[str]:
    """stderr less the progress bars (tqdm draws them with carriage returns): what the user reads."""
    assert "Traceback" not in err, err
    lines = [line for line in err.replace("\r", "\n").splitlines() if line.strip()]
    return [line for line in lines if not PROGRESS.match(line)]


def one_line(capsys) -> str:
    lines = own_lines(capsys.readouterr().err)
    assert len(lines) == 1, lines
    return lines[0]


@contextlib.contextmanager
def tiny_disk(folder: Path, size: str = "16k"):
    """A tmpfs of ``size`` at ``folder``; skips where mounting is not allowed (not root)."""
    folder.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (the monkeypatched full-disk tests cover this)")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=True)


# --- 1. a video is checked before it replaces anything -----------------------------------------


def test_a_video_whose_disk_fills_at_the_trailer_leaves_the_old_clip(tmp_path, capsys):
    with tiny_disk(tmp_path / "disk") as disk:
        clip = disk / "clip.mp4"
        old = os.urandom(12288)  # three of the four 4 KB pages: the encode runs out at its end
        clip.write_bytes(old)
        assert run_cli("animate", *SMALL, "--width", "64", "--height", "64", "--frames", "60", "--out", clip) == 2
        line = one_line(capsys)
        assert "cannot write" in line and "No space left on device" in line, line
        assert clip.read_bytes() == old
        assert [p.name for p in disk.iterdir()] == ["clip.mp4"]


FAKE_FFMPEG = """\
#!{python}
import sys
sys.stdin.buffer.read()
open(sys.argv[-1], "wb").write(b"\\x00\\x00\\x00\\x18ftypisom")  # the start of an mp4, never finished
print("[out#0/mp4 @ 0x5] Error writing trailer: No space left on device", file=sys.stderr)
sys.exit({status})
"""


@pytest.mark.parametrize("status", [1, 0], ids=["ffmpeg fails", "ffmpeg claims success"])
def test_a_video_that_does_not_reopen_whole_is_refused(tmp_path, monkeypatch, capsys, status):
    """The failure ffmpeg reports, and (status 0) one it does not: the file reopened says it."""
    fake = tmp_path / "ffmpeg"
    fake.write_text(FAKE_FFMPEG.format(python=sys.executable, status=status))
    fake.chmod(0o755)
    real = imageio_ffmpeg.get_ffmpeg_exe()
    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", lambda: str(fake))
    monkeypatch.setattr(imageio_ffmpeg._io, "get_ffmpeg_exe", lambda: real)  # the checker reads with the real one
    clip = tmp_path / "clip.mp4"
    clip.write_bytes(b"the old clip")
    assert run_cli("animate", *SMALL, "--frames", "3", "--out", clip) == 2
    line = one_line(capsys)
    assert ("Error writing trailer: No space left on device" if status else "does not open") in line, line
    assert clip.read_bytes() == b"the old clip"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4", "ffmpeg"]


DROPPING_FFMPEG = """\
#!{python}
import subprocess, sys
args = sys.argv[1:]
width, height = map(int, args[args.index("-s") + 1].split("x"))
frames = sys.stdin.buffer.read()
# A whole, playable mp4 of the first frame only, and a clean exit: what a dropped pipe could leave.
subprocess.run(["{real}", *args], input=frames[: width * height * 3], check=True)
"""


def test_a_video_short_of_frames_is_refused(tmp_path, monkeypatch, capsys):
    fake = tmp_path / "ffmpeg"
    fake.write_text(DROPPING_FFMPEG.format(python=sys.executable, real=imageio_ffmpeg.get_ffmpeg_exe()))
    fake.chmod(0o755)
    real = imageio_ffmpeg.get_ffmpeg_exe()
    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", lambda: str(fake))
    monkeypatch.setattr(imageio_ffmpeg._io, "get_ffmpeg_exe", lambda: real)
    clip = tmp_path / "clip.mp4"
    clip.write_bytes(b"the old clip")
    assert run_cli("animate", *SMALL, "--frames", "3", "--out", clip) == 2
    assert "the encoded video holds 1 frames in" in one_line(capsys)
    assert clip.read_bytes() == b"the old clip"


# --- 2, 8. temporaries: checked, read back, and what a killed process left is removed -------------


def test_a_killed_writer_s_temporary_is_removed_by_the_next(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".clip.mp4.{dead.pid}.abcd1234.tmp"
    stale.write_bytes(b"half a video")
    mine = tmp_path / f".clip.mp4.{os.getpid()}.efgh5678.tmp"  # a live process's: still being written
    mine.write_bytes(b"in progress")
    wio.write_atomic(tmp_path / "other.json", b"{}")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([mine.name, "other.json"])


def test_a_short_write_is_found_before_the_rename(tmp_path, monkeypatch):
    out = tmp_path / "frame.png"
    out.write_bytes(b"the old picture")
    real_fdopen = os.fdopen

    class Short:
        def __init__(self, f):
            self.f = f

        def write(self, data):
            return self.f.write(data[: len(data) // 2])  # a file system that drops the rest, silently

        def __getattr__(self, name):
            return getattr(self.f, name)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.f.close()

    monkeypatch.setattr(wio.os, "fdopen", lambda *a, **k: Short(real_fdopen(*a, **k)))
    with pytest.raises(wio.OutputError, match="does not read back as written"):
        wio.write_bytes(out, b"x" * 100, "--out", ".png")
    assert out.read_bytes() == b"the old picture"
    assert [p.name for p in tmp_path.iterdir()] == ["frame.png"]


# --- 3, 4, 8. counts and sizes bounded, each refused in one line naming its option ----------------


def test_workers_are_bounded_by_the_machine(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(animate_module, "cpu_cores", lambda: 2)
    out = tmp_path / "%d.png"
    for workers, shown in [("100000000", "100000000"), ("1e300", "1e300"), ("3", "3"), ("0", "0")]:
        assert run_cli("animate", *SMALL, "--frames", "2", "--workers", workers, "--out", out) == 2
        line = one_line(capsys)
        assert f"--workers: {shown} is not allowed: a whole number 1..2 on this machine (2 cores" in line, line
    assert list(tmp_path.iterdir()) == []


def test_more_workers_than_frames_start_no_idle_workers(monkeypatch):
    started = []

    class Farm:
        def __init__(self, workers, scheduler):
            started.append(workers)

        def __enter__(self):
            raise KeyboardInterrupt  # how many, not the rendering, is the point

        def __exit__(self, *exc):
            return False

    monkeypatch.setattr(animate_module, "Farm", Farm)
    monkeypatch.setattr(animate_module, "ending", lambda: None)  # this process goes on: keep its Ctrl-C
    args = type("Args", (), {"workers": 2, "scheduler": None})()
    animate_module.run_farm(args, lambda farm: 0, "1 frame", lambda: "nothing", frames=1)
    assert started == [1]


@pytest.mark.parametrize("args, message", [
    (["--duration", "1e308"], "--duration: 1e308 is not allowed: a number above 0, at most 2.07"),
    (["--duration", "1e6", "--fps", "30"], "is 30000000 frames: allowed up to 2073600"),
    (["--frames", "9" * 5000], "--frames: 999999999999999999999... is not allowed: a whole number 1..2073600"),
    (["--frames", "2", "--fps", "1e-7"], "--fps: 1e-7 is not allowed: 0.01..240"),
    (["--frames", "2", "--fps", "nan"], "--fps: nan is not allowed: 0.01..240"),
    (["--frames", "2", "--out", "OUT/" + "x" * 300 + "_%d.png"], "the name is 306 bytes long: allowed up to 233"),
    (["--frames", "2", "--out", "OUT/%0300d.png"], "the name is 304 bytes long: allowed up to 233"),
    (["--frames", "2", "--out", "OUT/" + "x" * 300 + ".mp4"], "the name is 304 bytes long: allowed up to 233"),
    (["--frames", "2", "--scheduler", "garbage!!"], "--scheduler: 'garbage!!' is not allowed: a Dask scheduler"),
    (["--frames", "2", "--scheduler", ""], "--scheduler: '' is not allowed: a Dask scheduler address"),
    (["--frames", "2", "--scheduler", "tcp://host:99999"], "port 1..65535"),
])
def test_bounds_are_one_line_naming_the_option(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    out.mkdir()
    args = [a.replace("OUT", str(out)) for a in args]
    if "--out" not in args:
        args += ["--out", str(out / "%d.png")]
    assert run_cli("animate", *SMALL, *args) == 2
    assert message in one_line(capsys)
    assert list(out.iterdir()) == []


def test_a_sequence_on_a_full_disk_is_one_line_and_keeps_its_frames(tmp_path, monkeypatch, capsys):
    frames = tmp_path / "frames"
    frames.mkdir()
    real_fsync, calls = os.fsync, []

    def full_after_two(fd):
        calls.append(fd)
        if len(calls) > 2:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)

    monkeypatch.setattr(wio.os, "fsync", full_after_two)
    assert run_cli("animate", *SMALL, "--frames", "5", "--out", frames / "%d.png") == 2
    line = one_line(capsys)
    assert f"cannot write {frames / '2.png'}: No space left on device" in line, line
    assert sorted(p.name for p in frames.iterdir()) == ["0.png", "1.png"]


def test_a_sweep_index_on_a_full_disk_is_one_line(tmp_path, monkeypatch, capsys):
    index = tmp_path / "index.json"
    index.write_text("the old index")
    real_fsync = os.fsync

    def full_for_json(fd):
        if os.readlink(f"/proc/self/fd/{fd}").endswith(".tmp") and ".index.json." in os.readlink(f"/proc/self/fd/{fd}"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)

    monkeypatch.setattr(wio.os, "fsync", full_for_json)
    assert run_cli("sweep", *SMALL, "--vary", "sky.time_of_day=8,9", "--out", tmp_path / "%d.png",
                   "--index", index) == 2
    assert "--index: cannot write" in one_line(capsys)
    assert index.read_text() == "the old index"


# --- 4, 7. messages: where a line is promised, a line ---------------------------------------------


def test_long_numbers_and_bad_mesh_paths_are_named(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert run_cli("render", *SMALL, "--set", "time=" + "1" * 5000, "--out", out) == 2
    assert one_line(capsys).startswith("wgpu-ocean: error: time = '111")
    scene = tmp_path / "big.toml"
    scene.write_text("[sky]\ntime_of_day = " + "1" * 5000 + "\n")
    assert run_cli("render", *SMALL, "--scene", scene, "--out", out) == 2
    assert f"{scene}: invalid TOML at line 2 (time_of_day): a number of more than" in one_line(capsys)
    scene.write_text('[[objects]]\npath = "missing.obj"\n')
    assert run_cli("render", *SMALL, "--scene", scene, "--out", out) == 2
    captured = capsys.readouterr()
    assert captured.out == "", "refused before the adapter line"
    assert f"objects.0.path = '{tmp_path / 'missing.obj'}': cannot read mesh file: No such file" in captured.err
    assert not out.exists()


# --- 5. accepted values draw what they say --------------------------------------------------------


@pytest.mark.parametrize("height, period, limit", [("10", "2", "0.892"), ("4", "3", "2.01")])
def test_a_swell_steeper_than_water_stands_is_refused(tmp_path, capsys, height, period, limit):
    assert run_cli("render", *SMALL, "--set", "water.surface=spectrum", "--set", f"spectrum.swell_height={height}",
                   "--set", f"spectrum.swell_period={period}", "--out", tmp_path / "x.png") == 2
    line = one_line(capsys)
    assert "steeper than water can stand" in line and f"allowed swell_height <= {limit} m" in line, line


def test_a_swell_at_the_limit_is_drawn(gpu):
    from wgpu_ocean.params import apply_overrides, default_scene
    from wgpu_ocean.renderer import Renderer

    scene = apply_overrides(default_scene(), ["water.surface=spectrum", "spectrum.swell_height=0.89",
                                              "spectrum.swell_period=2", "spectrum.resolution=64"])
    image = Renderer(16, 16, ctx=gpu).render(scene)
    assert np.isfinite(image.astype(float)).all() and image[..., :3].std() > 0


@pytest.mark.parametrize("key, value", [("terrain.center", "1e300,0"), ("waves.0.direction", "1e300,1"),
                                        ("camera.position", "0,1e300,0")])
def test_coordinates_beyond_float32_are_refused_with_the_range(tmp_path, capsys, key, value):
    assert run_cli("render", *SMALL, "--set", f"{key}={value}", "--out", tmp_path / "x.png") == 2
    line = one_line(capsys)
    assert line.startswith(f"wgpu-ocean: error: {key} = ") and "is out of range: allowed" in line and "-1e+06..1e+06" in line


def test_an_object_at_the_coordinate_limit_renders_without_warnings(tmp_path, capsys):
    mesh = ROOT / "tests" / "data" / "box.obj"
    scene = tmp_path / "far.toml"
    scene.write_text(textwrap.dedent(f"""\
        [[objects]]
        path = "{mesh}"
        position = [1e6, 0, -1e6]
        scale = [1e6, 1e6, 1e6]
    """))
    with np.errstate(all="raise"):
        assert run_cli("render", *SMALL, "--scene", scene, "--out", tmp_path / "x.png") == 0
    scene.write_text(scene.read_text().replace("1e6, 0, -1e6", "1e300, 0, 0"))
    assert run_cli("render", *SMALL, "--scene", scene, "--out", tmp_path / "y.png") == 2
    assert "objects.0.position = [1e+300, 0, 0] is out of range: allowed 3 numbers, each -1e+06..1e+06" in one_line(capsys)


# --- every command under every fault class ------------------------------------------------------

# Each command with an old result file it must leave as it was: (argv, the file, its old bytes).
COMMANDS = {
    "render": (["render", *SMALL, "--out", "OLD/frame.png"], "frame.png"),
    "animate png": (["animate", *SMALL, "--frames", "3", "--out", "OLD/%d.png"], "0.png"),
    "animate mp4": (["animate", *SMALL, "--frames", "3", "--out", "OLD/clip.mp4"], "clip.mp4"),
    "sweep": (["sweep", *SMALL, "--vary", "sky.time_of_day=8,9", "--out", "OLD/%d.png"], "index.json"),
    "bench": (["bench", "--size", "16x16", "--frames", "2", "--warmup", "1", "--set", "water.grid=9",
               "--json", "OLD/bench.json"], "bench.json"),
}
OLD = b"the old result"


def prepared(folder: Path, command: str) -> tuple[list[str], Path]:
    argv, name = COMMANDS[command]
    old = folder / name
    old.write_bytes(OLD)
    return [a.replace("OLD", str(folder)) for a in argv], old


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("kind", ["full disk", "read-only folder"])
def test_every_command_under_a_disk_fault_is_one_line(tmp_path, monkeypatch, capsys, command, kind):
    folder = tmp_path / "out"
    folder.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8k", "tmpfs", str(folder)],
                             capture_output=True).returncode == 0
    try:
        argv, old = prepared(folder, command)
        if kind == "read-only folder":
            if mounted:
                subprocess.run(["mount", "-o", "remount,ro", str(folder)], check=True)
            else:
                real_access = os.access
                monkeypatch.setattr(wio.os, "access", lambda p, mode, **k: not mode & os.W_OK and real_access(p, mode))
        elif mounted:
            (folder / "filler").write_bytes(bytes(4096))  # the second of the two 4 KB pages: none left
        else:
            monkeypatch.setattr(wio.os, "fsync", lambda fd: (_ for _ in ()).throw(OSError(errno.ENOSPC, "No space left on device")))
        before = sorted(p.name for p in folder.iterdir())
        code = run_cli(*argv)
        line = one_line(capsys)
        assert code != 0 and line.startswith(ERROR), (code, line)
        assert old.read_bytes() == OLD
        assert sorted(p.name for p in folder.iterdir()) == before, "no temporary left"
    finally:
        if mounted:
            subprocess.run(["umount", str(folder)], check=True)


def run_process(argv, env=None, interrupt_after: str | None = None) -> tuple[int, str]:
    """Run the CLI in a new process; with ``interrupt_after``, SIGINT to its process group (as a
    Ctrl-C at a terminal) once that text is on stdout. (status, stderr)"""
    command = [sys.executable, "-m", "wgpu_ocean.cli", *argv]
    env = dict(os.environ, PYTHONPATH=str(ROOT), **(env or {}))
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True)
    if interrupt_after is not None:
        for line in process.stdout:
            if interrupt_after in line:
                time.sleep(0.3)
                os.killpg(process.pid, signal.SIGINT)
                break
    out, err = process.communicate(timeout=180)
    return process.returncode, err


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_without_a_vulkan_driver_is_one_line(tmp_path, command):
    argv, old = prepared(tmp_path, command)
    code, err = run_process(argv, env={"VK_ICD_FILENAMES": "/nonexistent.json"})
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "install a Vulkan driver" in lines[0], (code, err)
    assert old.read_bytes() == OLD


@pytest.mark.parametrize("command", ["render", "animate png", "animate mp4", "sweep"])
def test_every_command_interrupted_is_one_line(tmp_path, command):
    argv, old = prepared(tmp_path, command)
    if command.startswith("animate"):
        argv[argv.index("--frames") + 1] = "2000"
    if command == "render":  # a first frame long enough (about a second) that the Ctrl-C lands inside it
        argv[argv.index("--width") + 1] = argv[argv.index("--height") + 1] = "512"
    code, err = run_process(argv, interrupt_after="adapter:" if command == "render" else "rendering")
    lines = own_lines(err)
    assert code == 130 and len(lines) == 1 and lines[0].startswith("wgpu-ocean: interrupted"), (code, err)
    assert old.read_bytes() == OLD


def test_ctrl_c_on_local_workers_is_one_line(tmp_path):
    argv = ["animate", *SMALL, "--frames", "2000", "--workers", "2", "--out", str(tmp_path / "%04d.png")]
    code, err = run_process(argv, interrupt_after="rendering")
    lines = own_lines(err)
    assert code == 130 and len(lines) == 1 and "frames are written" in lines[0], (code, err)


@pytest.mark.parametrize("command", ["render", "animate png"])  # sweep renders as animate does
def test_every_command_with_a_damaged_cache_says_so_and_draws_right(tmp_path, monkeypatch, capsys, command):
    """A damaged cache is not a failure: each damaged entry read is rebuilt, with one line, and the
    image is the one a clean cache gives."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("WGPU_OCEAN_CACHE", str(cache))
    images = {}
    for state in ("clean", "damaged"):
        monkeypatch.setattr(renderer_module, "_SHARED", {})  # a kept renderer holds its assets: read them again
        folder = tmp_path / state
        folder.mkdir()
        argv, _ = prepared(folder, command)
        assert run_cli(*argv) == 0
        lines = own_lines(capsys.readouterr().err)
        if state == "clean":
            entries = sorted(cache.glob("*.npy"))
            assert entries and lines == []
            for entry in entries:  # each half zeroed in place, its size kept
                data = bytearray(entry.read_bytes())
                data[len(data) // 4: len(data) // 2] = bytes(len(data) // 2 - len(data) // 4)
                entry.write_bytes(bytes(data))
        else:
            assert lines and all("does not match its checksum: rebuilding it" in line for line in lines), lines
            assert len(lines) == len(set(lines)), "one line for each damaged entry"
        images[state] = (folder / ("frame.png" if command == "render" else "0.png")).read_bytes()
    assert images["damaged"] == images["clean"]


# --- 6. an hour's clip checks its frames in seconds, and still finds the one bad frame ---------------


def test_frame_checks_find_a_frame_between_valid_keys(tmp_path):
    """Both keys stand (0.85 m at 2 s, 10 m at 6.7 s); between them the swell is steeper than 1/7
    (steepness is not convex in height and period), and only checking every frame finds it."""
    from wgpu_ocean.animate import FrameScenes, frame_times
    from wgpu_ocean.keyframes import Animation
    from wgpu_ocean.params import ParamError, apply_overrides, default_scene
    from wgpu_ocean.params.schema import Keyframe

    scene = apply_overrides(default_scene(), ["water.surface=spectrum"])
    scene.keyframes = [Keyframe(0.0, {"spectrum.swell_height": 0.85, "spectrum.swell_period": 2.0}),
                       Keyframe(1.0, {"spectrum.swell_height": 10.0, "spectrum.swell_period": 6.7})]
    animation = Animation(scene)
    times = frame_times(0.0, 10.0, 11)
    first_bad = next(t for t in times if _refused(animation, t))
    assert 0.0 < first_bad < 1.0
    with pytest.raises(ParamError) as refused:
        FrameScenes(animation, times).check(range(len(times)))
    assert str(refused.value).startswith(f"keyframes at t = {first_bad:g}: spectrum.swell_height")
    with pytest.raises(ParamError, match="steeper than water can stand"):
        animation.scene_at(first_bad)


def _refused(animation, t) -> bool:
    from wgpu_ocean.params import ParamError

    try:
        animation.scene_at(t)
    except ParamError:
        return True
    return False


FINALISER_INTERRUPTED = """
import os, signal, sys, time
from argparse import Namespace
from wgpu_ocean import cli

class Finaliser:  # as a wgpu object's __del__ that the garbage collector runs where a Ctrl-C lands
    def __del__(self):
        os.kill(os.getpid(), signal.{signal})
        for _ in range(200):
            time.sleep(0.001)  # the interrupt's exception is raised here, inside the finaliser

def command(args):
    Finaliser()
    for _ in range(500):
        time.sleep(0.01)
    print("ran to the end")
    return 0

class Parser:
    def parse_args(self, argv):
        return Namespace(run=command)

cli.build_parser = Parser
cli.program([])
"""


@pytest.mark.parametrize("signum", ["SIGINT", "SIGTERM"])
def test_an_interrupt_landing_in_a_finaliser_still_ends_the_command(signum):
    """Python prints an exception raised in a finaliser and drops it; an interrupt there would be a
    traceback, then lost (the command ran to its end, status 0): it ends the command all the same."""
    result = subprocess.run([sys.executable, "-c", FINALISER_INTERRUPTED.format(signal=signum)], capture_output=True,
                            text=True, timeout=60, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    lines = own_lines(result.stderr)
    assert result.returncode == 130 and "ran to the end" not in result.stdout, (result.returncode, result.stderr)
    assert lines == ["wgpu-ocean: interrupted: nothing written (any earlier file is as it was)"], result.stderr
