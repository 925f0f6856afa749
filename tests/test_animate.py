"""animate and sweep: frames equal single renders, mp4 length, resuming, Dask workers (one killed), bad input.

Small frames (64x64, a 65-vertex grid) keep each frame to a few milliseconds on lavapipe; the
10 s, 30 fps, 512x512 clip and its 300-frame comparison are run by hand (README, "Animation").
"""

from __future__ import annotations

import logging
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import imageio.v3 as iio
import imageio_ffmpeg
import numpy as np
import pytest

from wgpu_ocean import cli, farm
from wgpu_ocean.animate import frame_times
from wgpu_ocean.farm import Farm, render_png
from wgpu_ocean.keyframes import Animation
from wgpu_ocean.params import apply_overrides, default_scene, load_scene
from wgpu_ocean.renderer import Renderer

ROOT = Path(__file__).resolve().parents[1]
SIZE = ["--size", "64x64"]
# A time-lapse and a camera move, so that every frame differs from its neighbours.
SCENE = """
[water]
grid = 65

[[keyframes]]
t = 0
sky.time_of_day = 6.5
camera.position = [0, 4, 70]
camera.yaw = -90

[[keyframes]]
t = 0.5
camera.position = [4, 7, 62]

[[keyframes]]
t = 1
sky.time_of_day = 17.5
camera.position = [10, 5, 55]
camera.yaw = -60
"""
FPS = 10


@pytest.fixture
def scene_file(tmp_path) -> Path:
    path = tmp_path / "clip.toml"
    path.write_text(SCENE)
    return path


def animate(scene_file, out, *extra) -> int:
    return cli.main(["animate", "--scene", str(scene_file), *SIZE, "--fps", str(FPS), "--out", str(out), *extra])


def render_file(scene_file, path: Path, t: float) -> bytes:
    assert cli.main(["render", "--scene", str(scene_file), *SIZE, "--set", f"time={t!r}", "--out", str(path)]) == 0
    return path.read_bytes()


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def interruption_line(capsys) -> str:
    """The line after the progress bar (which tqdm draws with carriage returns)."""
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert line.startswith("wgpu-ocean: interrupted: "), line
    return line


def test_a_frame_is_a_pure_function_of_its_scene(gpu):
    """Whatever the renderer drew before (another sky, size, local scale), the frame is the same."""
    scene = apply_overrides(default_scene(), ["water.grid=65", "time=3", "sky.time_of_day=8"])
    other = apply_overrides(default_scene(), ["water.grid=129", "time=9", "sky.time_of_day=19", "water.local_scale=1"])
    fresh = Renderer(64, 64, ctx=gpu).render(scene)
    used = Renderer(96, 48, ctx=gpu)
    used.render(other)
    used.resize(64, 64)
    assert np.array_equal(used.render(scene), fresh)


def test_a_range_of_frames_through_a_hash_pattern_keeps_the_clips_numbers(scene_file, tmp_path, capsys):
    (tmp_path / "frames").mkdir()
    assert animate(scene_file, tmp_path / "frames" / "f_####.png", "--frames", "12", "--range", "9-10") == 0
    assert sorted(f.name for f in (tmp_path / "frames").iterdir()) == ["f_0009.png", "f_0010.png"]
    times = frame_times(0.0, FPS, 12)
    assert (tmp_path / "frames" / "f_0010.png").read_bytes() == render_file(scene_file, tmp_path / "one.png", times[10])
    assert "rendering frames 9-10 of 12 frames" in capsys.readouterr().out


def test_png_frames_equal_single_renders_byte_for_byte(scene_file, tmp_path, capsys):
    (tmp_path / "frames").mkdir()
    assert animate(scene_file, tmp_path / "frames" / "%03d.png", "--duration", "1.2") == 0
    frames = sorted((tmp_path / "frames").glob("*.png"))
    assert [f.name for f in frames] == [f"{k:03d}.png" for k in range(12)]
    times = frame_times(0.0, FPS, 12)
    for k in (0, 3, 7, 11):  # at a key, between keys, and held after the last key
        assert frames[k].read_bytes() == render_file(scene_file, tmp_path / "single.png", times[k]), k
    assert frames[3].read_bytes() != frames[4].read_bytes()
    assert "rendered 12 frames" in capsys.readouterr().out


def test_mp4_has_the_frames_in_order_and_the_duration(scene_file, tmp_path):
    clip, frames = tmp_path / "clip.mp4", tmp_path / "frames"
    frames.mkdir()
    assert animate(scene_file, clip, "--frames", "8") == 0
    assert animate(scene_file, frames / "%02d.png", "--frames", "8") == 0
    assert imageio_ffmpeg.count_frames_and_secs(str(clip)) == (8, 0.8)
    meta = iio.immeta(clip, plugin="FFMPEG")
    assert meta["fps"] == FPS and meta["duration"] == pytest.approx(0.8) and meta["size"] == (64, 64)
    assert_video_shows(clip, [(frames / f"{k:02d}.png").read_bytes() for k in range(8)])
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == [], "no temporary file left"


def assert_video_shows(clip: Path, pngs: list[bytes]) -> None:
    """The mp4's frames are the stills ``pngs``, in their order and at their size.

    H.264 is lossy: each video frame is nearest to the still of its own index, and far nearer than
    to any other (CRF 18 leaves 2 to 4 levels on these 64-pixel frames; neighbours differ by 15 to 90)."""
    video = iio.imread(clip, plugin="FFMPEG", index=None).astype(np.int16)
    stills = np.stack([iio.imread(png) for png in pngs]).astype(np.int16)
    assert video.shape == stills.shape, (video.shape, stills.shape)
    error = np.abs(video[:, None] - stills[None]).mean(axis=(2, 3, 4))
    assert list(error.argmin(axis=1)) == list(range(len(pngs))), error.argmin(axis=1)
    others = error + np.diag(np.full(len(pngs), np.inf))
    assert np.all(error.diagonal() < 0.5 * others.min(axis=1)), error


def test_an_interrupted_mp4_leaves_the_old_file(scene_file, tmp_path, monkeypatch, capsys):
    clip = tmp_path / "clip.mp4"
    clip.write_bytes(b"the old clip")
    calls = []

    def interrupted_after_two(*args):
        calls.append(1)
        if len(calls) > 2:
            raise KeyboardInterrupt
        return render_png(*args)

    monkeypatch.setattr(farm, "render_png", interrupted_after_two)
    assert animate(scene_file, clip, "--frames", "6") == 130
    assert "no video written" in interruption_line(capsys)
    assert clip.read_bytes() == b"the old clip"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4", "clip.toml"]


def test_resume_renders_only_the_missing_frames(scene_file, tmp_path, monkeypatch, capsys):
    frames = tmp_path / "frames"
    frames.mkdir()
    pattern = frames / "%02d.png"
    calls = []

    def counted(*args):
        calls.append(args[0].time)
        if stop_after is not None and len(calls) > stop_after:
            raise KeyboardInterrupt
        return render_png(*args)

    monkeypatch.setattr(farm, "render_png", counted)
    stop_after = 3
    assert animate(scene_file, pattern, "--frames", "8") == 130
    assert "3 of 8 frames are written; rerun the same command" in interruption_line(capsys)
    kept = {p.name: os.stat(p) for p in frames.iterdir()}
    assert sorted(kept) == ["00.png", "01.png", "02.png"]
    (frames / "05.png").write_bytes((frames / "01.png").read_bytes()[:100])  # a torn file does not count
    calls.clear()
    stop_after = None
    assert animate(scene_file, pattern, "--frames", "8") == 0
    assert calls == frame_times(0.0, FPS, 8)[3:], "only the missing frames, the torn one included"
    assert "3 of 8 frames already there: rendering the other 5" in capsys.readouterr().out
    for name, stat in kept.items():
        now = os.stat(frames / name)
        assert (now.st_ino, now.st_mtime_ns) == (stat.st_ino, stat.st_mtime_ns), f"{name} was rewritten"
    assert (frames / "05.png").read_bytes() == render_file(scene_file, tmp_path / "single.png", frame_times(0.0, FPS, 8)[5])


def test_sigterm_keeps_whole_frames(scene_file, tmp_path):
    frames = tmp_path / "frames"
    frames.mkdir()
    command = [sys.executable, "-m", "wgpu_ocean.cli", "animate", "--scene", str(scene_file), *SIZE,
               "--frames", "400", "--out", str(frames / "%03d.png")]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while len(list(frames.glob("*.png"))) < 3 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    written = sorted(frames.glob("*.png"))
    assert 3 <= len(written) < 400
    # One line says what is left (read among all of stderr: under load a late progress-bar
    # refresh may follow it).
    interrupted = [line for line in err.splitlines() if "wgpu-ocean: interrupted:" in line]
    assert len(interrupted) == 1 and f"{len(written)} of 400 frames are written" in interrupted[0], err
    assert all(iio.imread(p).shape == (64, 64, 3) for p in written)
    assert [p for p in frames.iterdir() if not p.name.endswith(".png")] == [], "no temporary file left"


def frame_scenes(scene_file, count: int):
    animation = Animation(load_scene(scene_file))
    return [animation.scene_at(t) for t in frame_times(0.0, FPS, count)]


def test_an_mp4_on_two_workers_has_the_serial_frames_in_order(scene_file, tmp_path, capsys):
    """A non-square clip rendered on a local cluster shows the frames a serial render makes, in
    their order (the workers finish them in any order) and 64 wide by 48 high."""
    clip = tmp_path / "clip.mp4"
    assert cli.main(["animate", "--scene", str(scene_file), "--width", "64", "--height", "48", "--fps", str(FPS),
                     "--frames", "10", "--workers", "2", "--out", str(clip)]) == 0
    printed = capsys.readouterr()
    assert "on a local Dask cluster of 2 worker processes" in printed.out
    assert re.search(r"^Dask dashboard: http://127\.0\.0\.1:\d+/status$", printed.out, re.M), printed.out
    assert "8787" not in printed.err and "Port" not in printed.err
    assert_video_shows(clip, [render_png(scene, 64, 48, None) for scene in frame_scenes(scene_file, 10)])


class LastFirst(Farm):
    """Renders every job here and hands the frames back last first, as a cluster's workers may."""

    def render(self, jobs, width, height, adapter):
        frames = [(index, render_png(scene, width, height, adapter)) for index, scene in jobs]
        yield from reversed(frames)


def test_an_mp4_takes_its_frames_in_index_order_whatever_order_they_finish(scene_file, tmp_path):
    from types import SimpleNamespace

    from wgpu_ocean.animate import render_video

    scenes = frame_scenes(scene_file, 6)
    clip = tmp_path / "clip.mp4"
    args = SimpleNamespace(size=(64, 48), fps=FPS, adapter=None)
    with LastFirst() as farm:
        assert render_video(farm, scenes, clip, args, range(6)) == 6
    assert_video_shows(clip, [render_png(scene, 64, 48, None) for scene in scenes])


@pytest.fixture
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.CRITICAL) as local, Client(local) as client:
        yield local, client


def test_a_killed_worker_s_frames_are_rendered_again(scene_file, cluster):
    local, client = cluster
    scenes = frame_scenes(scene_file, 16)
    serial = [render_png(scene, 64, 64, None) for scene in scenes]
    pids = client.run(os.getpid)
    results, victim = {}, None
    for index, png in Farm(client=client).render(enumerate(scenes), 64, 64, None):
        results[index] = png
        if len(results) == 2 and victim is None:
            busy = {worker: len(keys) for worker, keys in client.processing().items()}
            victim = max(busy, key=busy.get)
            assert busy[victim] > 0, "the worker is killed while it has frames to render"
            os.kill(pids[victim], signal.SIGKILL)
    assert victim is not None
    assert sorted(results) == list(range(16))
    assert [results[k] for k in range(16)] == serial


def test_scheduler_address_renders_on_a_running_cluster(scene_file, cluster, tmp_path, capsys):
    local, _ = cluster
    frames = tmp_path / "frames"
    frames.mkdir()
    assert animate(scene_file, frames / "%d.png", "--frames", "3", "--scheduler", local.scheduler_address) == 0
    assert f"on the Dask scheduler at {local.scheduler_address}" in capsys.readouterr().out
    assert [(frames / f"{k}.png").read_bytes() for k in range(3)] == [
        render_png(s, 64, 64, None) for s in frame_scenes(scene_file, 3)]


def test_unreachable_scheduler_is_one_line(scene_file, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(farm, "CONNECT_TIMEOUT_S", 1)
    (tmp_path / "frames").mkdir()
    assert animate(scene_file, tmp_path / "frames" / "%d.png", "--frames", "2", "--scheduler", "tcp://127.0.0.1:9") == 2
    assert "cannot render on the Dask scheduler at tcp://127.0.0.1:9" in one_error_line(capsys)
    assert list((tmp_path / "frames").iterdir()) == []


BAD_KEYFRAMES = "[[keyframes]]\nt = 2\nsky.time_of_day = 9\n[[keyframes]]\nt = 1\nsky.time_of_day = 12\n"


@pytest.mark.parametrize("args, names", [
    (["--scene", "BAD", "--frames", "3", "--out", "OUT/%d.png"], "keyframes.1.t = 1 is not after keyframes.0.t = 2"),
    (["--scene", "KEYED", "--set", "sky.time_of_day=3", "--frames", "3", "--out", "OUT/%d.png"],
     "--set sky.time_of_day: the scene's keyframes animate sky.time_of_day"),
    (["--frames", "3", "--width", "63", "--out", "OUT/clip.mp4"], "63x64 is not allowed for an mp4"),
    (["--frames", "3", "--out", "OUT/clip.avi"], "a .mp4 file or a PNG sequence pattern"),
    (["--frames", "3", "--out", "OUT/%d_%d.png"], "needs one frame-number field"),
    (["--frames", "3", "--out", "OUT/##_##.png"], "needs one frame-number field, e.g. frames/%05d.png or frames/#####.png"),
    (["--frames", "3", "--range", "2-3", "--out", "OUT/%d.png"], "the clip has 3 frames, allowed within 0-2"),
    (["--frames", "3", "--range", "2-1", "--out", "OUT/%d.png"], "'2-1' is not a frame range"),
    (["--frames", "3", "--out", "OUT/%d.jpg"], "must end in .png"),
    (["--frames", "3", "--out", "OUT/missing/%d.png"], "does not exist"),
    (["--duration", "0.01", "--out", "OUT/%d.png"], "is no frame"),
    (["--frames", "0", "--out", "OUT/%d.png"], "0 is not allowed: a whole number 1..2073600"),
    (["--fps", "-3", "--frames", "2", "--out", "OUT/%d.png"], "-3 is not allowed: 0.01..240"),
    (["--out", "OUT/%d.png"], "one of the arguments --duration --frames is required"),
    (["--frames", "2", "--workers", "2", "--scheduler", "tcp://x:1", "--out", "OUT/%d.png"], "not allowed with argument"),
])
def test_bad_animate_input_is_one_line_and_writes_nothing(tmp_path, scene_file, capsys, args, names):
    out = tmp_path / "out"
    out.mkdir()
    bad = tmp_path / "bad.toml"
    bad.write_text(BAD_KEYFRAMES)
    replace = {"BAD": str(bad), "KEYED": str(scene_file)}
    args = [replace.get(a, a.replace("OUT", str(out))) for a in args]
    try:
        code = cli.main(["animate", "--width", "64", "--height", "64", *args] if "--width" not in args
                        else ["animate", "--height", "64", *args])
    except SystemExit as exit:
        code = exit.code
    assert code == 2
    assert names in one_error_line(capsys)
    assert list(out.iterdir()) == []


def test_render_applies_the_keyframes_at_its_time(scene_file, tmp_path):
    keyed = render_file(scene_file, tmp_path / "keyed.png", 1.0)
    plain = tmp_path / "plain.png"
    assert cli.main(["render", *SIZE, "--set", "water.grid=65", "--set", "time=1", "--set", "sky.time_of_day=17.5",
                     "--set", "camera.position=10,5,55", "--set", "camera.yaw=-60", "--out", str(plain)]) == 0
    assert keyed == plain.read_bytes()


def test_sweep_renders_every_combination_with_an_index(tmp_path, capsys):
    import json

    out = tmp_path / "sweep"
    out.mkdir()
    args = ["sweep", *SIZE, "--set", "water.grid=65", "--vary", "sky.time_of_day=7,18",
            "--vary", "waves.0.amplitude=0.02,0.1", "--vary", "camera.position=[0,4,70],[0,9,60]", "--out",
            str(out / "%02d.png")]
    assert cli.main(args) == 0
    index = json.loads((out / "index.json").read_text())
    assert len(index["images"]) == 8 and index["vary"]["sky.time_of_day"] == [7, 18]
    image = index["images"][5]
    assert image["file"] == "05.png"
    assert image["values"] == {"sky.time_of_day": 18, "waves.0.amplitude": 0.02, "camera.position": [0, 9, 60]}
    single = tmp_path / "single.png"
    set_items = [item for s in ["water.grid=65", *image["set"]] for item in ("--set", s)]
    assert cli.main(["render", *SIZE, *set_items, "--out", str(single)]) == 0
    assert (out / "05.png").read_bytes() == single.read_bytes()
    assert len({(out / i["file"]).read_bytes() for i in index["images"]}) == 8
    capsys.readouterr()
    assert cli.main([*args[:-2], "--vary", "water.grid=65,oops", "--out", str(out / "%02d.png")]) == 2
    assert "--vary water.grid" in one_error_line(capsys)
