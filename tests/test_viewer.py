"""The viewer: camera controls, scripted sessions, screenshots against `render`, resize and minimise.

Windows open under a virtual X server this module starts on a free display (skipped, with the
reason, only where Xvfb is not installed). Each viewer run is a subprocess of the checkout this file
is in, on the fixed-step clock of --frames/--script, so results do not depend on machine speed.
Screenshots of the 3-D frame must equal `render`'s PNG to within 1 level in every channel.
"""

from __future__ import annotations

import math
import os
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from wgpu_ocean.camera import forward_vector
from wgpu_ocean.params import CameraParams, load_scene, param_specs
from wgpu_ocean.viewer import CameraController, ScriptError, load_script, window
from wgpu_ocean.viewer.controls import MAX_STEP
from wgpu_ocean.viewer.panel import acts_on, label_of

ROOT = Path(__file__).resolve().parents[1]
TOLERANCE = 1  # 8-bit levels per channel between a viewer screenshot and render's image
# Where the per-pixel solve meets the terrain, whether water or shore is in front is decided in
# shader arithmetic, which lavapipe compiles per colour format (the window's bgra, render's rgba),
# rounding differently: a few knife-edge shore pixels may flip (4 of 128^2 in the normals view, where
# the water is opaque; the final view's soft edges hide them).
KNIFE_EDGE_SHARE = 0.001
FAST = ["--set", "water.grid=129"]  # a coarser grid keeps lavapipe frames short; same frame in both


@pytest.fixture(scope="module")
def display():
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb): the viewer tests need an X server")
    number = next(n for n in range(90, 200) if not Path(f"/tmp/.X{n}-lock").exists()
                  and not Path(f"/tmp/.X11-unix/X{n}").exists())
    server = subprocess.Popen([xvfb, f":{number}", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 10
    while not Path(f"/tmp/.X11-unix/X{number}").exists():
        if server.poll() is not None or time.monotonic() > deadline:
            server.kill()
            pytest.fail(f"Xvfb :{number} did not start")
        time.sleep(0.05)
    yield f":{number}"
    server.terminate()
    server.wait(10)


def wgpu_ocean(display, *args, timeout=60):
    env = dict(os.environ, DISPLAY=display, PYTHONPATH=str(ROOT))
    result = subprocess.run([sys.executable, "-m", "wgpu_ocean.cli", *map(str, args)], env=env, text=True,
                            capture_output=True, timeout=timeout)
    assert result.returncode == 0, result.stderr[-3000:]
    # lavapipe's one harmless line aside, a clean run says nothing on stderr about errors.
    noise = [line for line in result.stderr.splitlines() if "XDG_RUNTIME_DIR" not in line]
    assert not any("error" in line.lower() or "Traceback" in line for line in noise), result.stderr
    return result


def run_script(display, tmp_path, text, *args):
    script = tmp_path / "script.toml"
    script.write_text(text)
    return wgpu_ocean(display, "view", "--script", script, *args)


def image(path):
    return iio.imread(path).astype(np.int16)


def rendered(display, tmp_path, width, height, *args):
    out = tmp_path / "render.png"
    wgpu_ocean(display, "render", "--size", f"{width}x{height}", "--out", out, *args)
    return image(out)


def assert_same(a, b, flipped: float = 0.0):
    """Equal to within TOLERANCE levels, but on at most a ``flipped`` share of the pixels."""
    assert a.shape == b.shape
    off = np.abs(a - b).max(axis=-1) > TOLERANCE
    assert off.mean() <= flipped, f"{off.sum()} pixels off by more than {TOLERANCE} levels"


# --- the pure camera controller --------------------------------------------------------------


def test_held_key_moves_by_speed_times_time():
    controller, camera = CameraController(), CameraParams()
    moved = camera
    for _ in range(30):
        moved = controller.update(moved, 1 / 30, {"w"})
    expected = np.array(camera.position) + controller.speed * forward_vector(camera.yaw, camera.pitch)
    assert np.allclose(moved.position, expected)
    fast = controller.update(camera, 0.5, {"w"}, fast=True)
    assert math.isclose(np.linalg.norm(np.subtract(fast.position, camera.position)),
                        controller.speed * controller.fast_factor * 0.5)
    assert controller.update(camera, 0.5, {"w", "s"}) == camera
    right = controller.update(camera, 1.0, {"d"})
    assert np.allclose(right.position, (controller.speed, 4.0, 70.0))  # yaw -90 looks down -Z: right is +X
    up = controller.update(camera, 1.0, {"e"})
    assert np.allclose(up.position, (0.0, 4.0 + controller.speed, 70.0))


def test_drag_and_scroll():
    controller, camera = CameraController(), CameraParams()
    turned = controller.drag(camera, 40, -20)
    assert (turned.yaw, turned.pitch) == (-70.0, 10.0)
    assert controller.drag(camera, 0, -1000).pitch == 89.0
    assert -360 < controller.drag(camera, 2000, 0).yaw < 360
    assert controller.scroll(camera, 1).fov == 82.0
    assert controller.scroll(camera, -10).fov == 15.0
    assert controller.scroll(camera, 10).fov == 105.0


def test_the_clock_steps_by_real_time_up_to_a_second_or_by_the_scripts_dt(monkeypatch):
    """At 2 frames a second the camera still moves its speed a second: a frame's step is the time it
    took up to MAX_STEP (1 s), not the 0.1 s that held it to a fifth (the _step of a bare Viewer)."""
    assert MAX_STEP >= 0.5
    ticks = iter([10.0, 10.5, 11.0, 11.5, 13.5])
    monkeypatch.setattr(window.time, "perf_counter", lambda: next(ticks))
    viewer = object.__new__(window.Viewer)
    viewer.fixed_step, viewer.last_tick, viewer.clock = None, None, 0.0
    assert [viewer._step() for _ in range(5)] == [0.0, 0.5, 0.5, 0.5, MAX_STEP]
    assert viewer.clock == 1.5 + MAX_STEP
    viewer.fixed_step, viewer.last_tick, viewer.clock = 0.05, None, 0.0
    ticks = iter([0.0, 7.0, 9.0])
    assert [viewer._step() for _ in range(3)] == [0.0, 0.05, 0.05]


def test_the_panel_shows_what_acts_on_the_scene_labelled_from_the_docs():
    gerstner, storm = load_scene("default"), load_scene("storm")
    shown = {name: {s.key for s in param_specs(scene) if acts_on(s, scene)} for name, scene in
             (("gerstner", gerstner), ("storm", storm))}
    assert "waves.0.amplitude" in shown["gerstner"] and "water.bump_height" in shown["gerstner"]
    assert not any(k.startswith("spectrum.") or k in ("foam.whitecaps", "foam.coverage") for k in shown["gerstner"])
    assert "spectrum.wind_speed" in shown["storm"] and "foam.lifetime" in shown["storm"]
    assert not any(k.startswith("waves.") or k.startswith("water.bounce") for k in shown["storm"])
    assert {"sky.time_of_day", "foam.shore", "camera.fov"} <= shown["gerstner"] & shown["storm"]
    docs = {s.key: s.doc for s in param_specs(storm)}
    assert label_of("sky.time_of_day", docs["sky.time_of_day"]) == "time of day (hours)"
    assert label_of("spectrum.wind_speed", docs["spectrum.wind_speed"]) == "wind speed (U10)"
    assert label_of("water.soft_edge_depth", docs["water.soft_edge_depth"]) == "soft edge depth"


@pytest.mark.parametrize("text, message", [
    ('[[events]]\nt = 0\ntype = "jump"', "type = 'jump' is not allowed"),
    ('[[events]]\nt = 0\ntype = "scene"\nname = "stormy"', "events.0. .scene.: stormy: no such scene file"),
    ('[[events]]\nt = -1\ntype = "quit"', "t = -1 is not allowed"),
    ('[[events]]\nt = 0\ntype = "drag"\ndx = 3', "field 'dy' is missing"),
    ('[[events]]\nt = 0\ntype = "resize"\nwidth = 0\nheight = 5', "both > 0, or 0x0"),
    ('dt = 0\n', "dt = 0 is not allowed"),
    ('events = 5\n', "events = 5 is not allowed"),
    ('[[events]]\nt = 0\ntype = "drag"\ndx = nan\ndy = 0', "dx = nan is not allowed"),
    ('[[events]]\nt = 0\ntype = "drag"\ndx = inf\ndy = 0', "dx = inf is not allowed"),
    ('[[events]]\nt = 0\ntype = "scroll"\nnotches = -inf', "notches = -inf is not allowed"),
    ('[[events]]\nt = 0\ntype = "save_scene"\npath = "no-such-folder/s.toml"', "does not exist"),
    ('[[events]]\nt = 0\ntype = "screenshot"\npath = "shot.jpg"', "must end in .png"),
    ('dt = ' + '[' * 5000, "nested too deeply"),
])
def test_bad_scripts_are_one_line_errors(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ScriptError, match=message) as error:
        load_script(path)
    assert "\n" not in str(error.value)


def test_view_without_its_extra_is_a_one_line_error():
    code = ("import sys; sys.modules['imgui_bundle'] = None; from wgpu_ocean.cli import main; "
            "sys.exit(main(['view', '--frames', '1']))")
    result = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, PYTHONPATH=str(ROOT)),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "pip install 'wgpu-ocean[viewer]'" in result.stderr


# --- the window ------------------------------------------------------------------------------


@pytest.mark.parametrize("panel", [[], ["--no-panel"]], ids=["panel shown", "panel hidden"])
def test_screenshot_matches_render(display, tmp_path, panel):
    """The screenshot is the 3-D frame, taken before the panel is drawn over it."""
    still = [*FAST, "--set", "water.animate=false"]
    shot = tmp_path / "view.png"
    wgpu_ocean(display, "view", "--size", "256x256", "--frames", 30, "--screenshot", shot, *still, *panel)
    assert_same(image(shot), rendered(display, tmp_path, 256, 256, *still))
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(os.stat(shot).st_mode) == 0o666 & ~umask  # as any tool would write it, not 0600


def test_scripted_keys_drag_and_scroll(display, tmp_path):
    dt, speed, fast = 0.05, CameraController().speed, CameraController().fast_factor
    saves = {name: tmp_path / f"{name}.toml" for name in ("walk", "run", "drag", "narrow", "wide")}
    run_script(display, tmp_path, f"""
dt = {dt}
events = [
  {{ t = 0.0, type = "key_down", key = "w" }},
  {{ t = 1.0, type = "key_up", key = "w" }},
  {{ t = 1.0, type = "save_scene", path = "{saves['walk']}" }},
  {{ t = 1.0, type = "key_down", key = "Shift" }},
  {{ t = 1.0, type = "key_down", key = "w" }},
  {{ t = 1.5, type = "key_up", key = "w" }},
  {{ t = 1.5, type = "key_up", key = "Shift" }},
  {{ t = 1.5, type = "save_scene", path = "{saves['run']}" }},
  {{ t = 1.6, type = "drag", dx = 40, dy = -20 }},
  {{ t = 1.6, type = "save_scene", path = "{saves['drag']}" }},
  {{ t = 1.7, type = "scroll", notches = -10 }},
  {{ t = 1.7, type = "save_scene", path = "{saves['narrow']}" }},
  {{ t = 1.8, type = "scroll", notches = 20 }},
  {{ t = 1.8, type = "save_scene", path = "{saves['wide']}" }},
  {{ t = 1.9, type = "key_down", key = "Escape" }},
]
""", "--size", "96x96", "--no-panel", *FAST)
    cams = {name: load_scene(path).camera for name, path in saves.items()}
    assert np.allclose(cams["walk"].position, (0.0, 4.0, 70.0 - speed * 1.0))
    assert np.allclose(cams["run"].position, (0.0, 4.0, 70.0 - speed * 1.0 - speed * fast * 0.5))
    assert (cams["drag"].yaw, cams["drag"].pitch) == (-70.0, 10.0)
    assert cams["narrow"].fov == 15.0 and cams["wide"].fov == 105.0


def test_a_script_without_dt_runs_on_real_time(display, tmp_path):
    """No dt: each frame steps the clock by the time it took, so the key held from t = 0 to 1 moved the
    camera its speed times the scene time that passed, at whatever frame rate lavapipe drew."""
    saved = tmp_path / "walk.toml"
    run_script(display, tmp_path, f"""
events = [
  {{ t = 0.0, type = "key_down", key = "w" }},
  {{ t = 1.0, type = "key_up", key = "w" }},
  {{ t = 1.0, type = "save_scene", path = "{saved}" }},
  {{ t = 1.0, type = "quit" }},
]
""", "--size", "96x96", "--no-panel", *FAST)
    scene = load_scene(saved)
    assert 1.0 <= scene.time <= 1.0 + MAX_STEP
    assert np.allclose(scene.camera.position, (0.0, 4.0, 70.0 - CameraController().speed * scene.time))


def test_the_scene_picker_and_reset(display, tmp_path):
    """The `scene` and `reset` events take the panel's picker and Reset: a shipped scene's frame is
    render's, and Reset brings back the scene the viewer started with."""
    shots = {name: tmp_path / f"{name}.png" for name in ("first", "calm", "reset")}
    still = [*FAST, "--set", "water.animate=false"]
    run_script(display, tmp_path, f"""
dt = 0.05
events = [
  {{ t = 0.0, type = "screenshot", path = "{shots['first']}" }},
  {{ t = 0.05, type = "scene", name = "calm" }},
  {{ t = 0.05, type = "screenshot", path = "{shots['calm']}" }},
  {{ t = 0.1, type = "reset" }},
  {{ t = 0.1, type = "screenshot", path = "{shots['reset']}" }},
  {{ t = 0.1, type = "quit" }},
]
""", "--size", "96x64", *still)
    assert_same(image(shots["calm"]), rendered(display, tmp_path, 96, 64, "--scene", "calm"))
    assert_same(image(shots["reset"]), image(shots["first"]))
    assert np.abs(image(shots["calm"]) - image(shots["first"])).mean() > 3


def test_set_changes_next_frame_and_saved_scene_reproduces(display, tmp_path):
    """`set` takes Viewer.set_param, the path of the panel's widgets; waves animate meanwhile."""
    before, after, saved = tmp_path / "before.png", tmp_path / "after.png", tmp_path / "scene.toml"
    run_script(display, tmp_path, f"""
dt = 0.05
events = [
  {{ t = 0.0, type = "screenshot", path = "{before}" }},
  {{ t = 0.1, type = "set", key = "sky.time_of_day", value = 18.5 }},
  {{ t = 0.1, type = "screenshot", path = "{after}" }},
  {{ t = 0.1, type = "save_scene", path = "{saved}" }},
  {{ t = 0.1, type = "quit" }},
]
""", "--size", "160x128", *FAST)
    assert np.abs(image(after) - image(before)).mean() > 10  # dusk is far darker than morning
    scene = load_scene(saved)
    assert scene.sky.time_of_day == 18.5 and math.isclose(scene.time, 0.1)
    assert_same(image(after), rendered(display, tmp_path, 160, 128, "--scene", saved))


def test_resize_and_minimise_keep_rendering(display, tmp_path):
    shots = {name: tmp_path / f"{name}.png" for name in ("first", "resized", "restored")}
    result = run_script(display, tmp_path, f"""
dt = 0.05
events = [
  {{ t = 0.0, type = "screenshot", path = "{shots['first']}" }},
  {{ t = 0.1, type = "resize", width = 200, height = 120 }},
  {{ t = 0.2, type = "screenshot", path = "{shots['resized']}" }},
  {{ t = 0.3, type = "resize", width = 0, height = 0 }},
  {{ t = 0.6, type = "resize", width = 128, height = 128 }},
  {{ t = 0.7, type = "screenshot", path = "{shots['restored']}" }},
  {{ t = 0.7, type = "quit" }},
]
""", "--size", "128x128", *FAST, "--set", "water.animate=false")
    assert image(shots["resized"]).shape == (120, 200, 3)
    assert_same(image(shots["restored"]), image(shots["first"]))
    assert_same(image(shots["resized"]), rendered(display, tmp_path, 200, 120, *FAST, "--set", "water.animate=false"))
    frames = int(result.stdout.split("frames: ")[1].split(";")[0])
    assert frames <= 11, f"{frames} frames: the 0x0 window should have drawn none for 0.3 s (6 frames)"


def test_view_without_a_display_is_a_one_line_error():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-m", "wgpu_ocean.cli", "view", "--frames", "1"],
                            env=dict(env, PYTHONPATH=str(ROOT)), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "no display" in result.stderr


def test_scripted_render_mode_and_wireframe_match_render(display, tmp_path):
    """The `view` and `wireframe` events take the panel's controls; the frames equal render's."""
    normals, lines = tmp_path / "normals.png", tmp_path / "lines.png"
    still = [*FAST, "--set", "water.animate=false"]
    run_script(display, tmp_path, f"""
events = [
  {{ t = 0.0, type = "view", mode = "normals" }},
  {{ t = 0.0, type = "screenshot", path = "{normals}" }},
  {{ t = 0.05, type = "view", mode = "final" }},
  {{ t = 0.05, type = "wireframe", parts = ["water"] }},
  {{ t = 0.05, type = "screenshot", path = "{lines}" }},
  {{ t = 0.05, type = "quit" }},
]
""", "--size", "128x128", *still)
    assert_same(image(normals), rendered(display, tmp_path, 128, 128, *still, "--view", "normals"), KNIFE_EDGE_SHARE)
    assert_same(image(lines), rendered(display, tmp_path, 128, 128, *still, "--wireframe", "water"))
    assert np.abs(image(lines) - image(normals)).mean() > 20


def test_bad_render_mode_event_is_a_one_line_error(display, tmp_path):
    script = tmp_path / "script.toml"
    script.write_text('[[events]]\nt = 0\ntype = "view"\nmode = "xray"\n')
    env = dict(os.environ, DISPLAY=display, PYTHONPATH=str(ROOT))
    result = subprocess.run([sys.executable, "-m", "wgpu_ocean.cli", "view", "--script", str(script), "--size", "64x64"],
                            env=env, text=True, capture_output=True, timeout=60)
    errors = [line for line in result.stderr.splitlines() if "XDG_RUNTIME_DIR" not in line]
    assert result.returncode == 2 and len(errors) == 1 and "xray" in errors[0], result.stderr


def failed_run(display, *args, code=None, timeout=60):
    """(exit status, stderr lines but lavapipe's harmless one) of a viewer run expected to fail."""
    env = dict(os.environ, DISPLAY=display, PYTHONPATH=str(ROOT))
    command = [sys.executable, "-c", code] if code else [sys.executable, "-m", "wgpu_ocean.cli", *map(str, args)]
    result = subprocess.run(command, env=env, text=True, capture_output=True, timeout=timeout)
    return result.returncode, [line for line in result.stderr.splitlines() if "XDG_RUNTIME_DIR" not in line]


@pytest.mark.parametrize("how", ["start", "script", "window"])
def test_a_size_past_the_device_is_a_one_line_error(display, tmp_path, how):
    """At start, from a script and from the window itself: one line, exit 2, never a Rust panic."""
    if how == "start":
        code, errors = failed_run(display, "view", "--size", "16385x128", "--no-panel", "--frames", 3)
    elif how == "script":
        script = tmp_path / "script.toml"
        script.write_text('[[events]]\nt = 0.05\ntype = "resize"\nwidth = 20000\nheight = 20000\n')
        code, errors = failed_run(display, "view", "--size", "64x64", "--no-panel", "--script", script, *FAST)
    else:  # the window manager (here: the test) makes the window too large
        code, errors = failed_run(display, code=(
            "import sys; from wgpu_ocean import cli, viewer\n"
            "real = viewer.Viewer.__init__\n"
            "def grow_later(self, *a, **k):\n"
            "    real(self, *a, **k)\n"
            "    self.loop.call_later(0.2, lambda: self.canvas.set_logical_size(20000, 20000))\n"
            "viewer.Viewer.__init__ = grow_later\n"
            "sys.exit(cli.main(['view', '--size', '64x64', '--no-panel', '--frames', '100000', '--set', 'water.grid=17']))\n"))
    assert code == 2 and len(errors) == 1 and ("16385" in errors[0] or "20000" in errors[0]), errors


def test_a_scripted_save_onto_a_folder_is_refused_at_load(tmp_path):
    (tmp_path / "scene.toml").mkdir()
    script = tmp_path / "script.toml"
    script.write_text(f'[[events]]\nt = 0\ntype = "save_scene"\npath = "{tmp_path / "scene.toml"}"\n')
    with pytest.raises(ScriptError, match="is a folder"):
        load_script(script)


def test_animated_time_wraps_inside_its_range(display, tmp_path):
    """Past time's maximum the clock wraps, so later `set` events (which validate the scene) still work."""
    saved = tmp_path / "scene.toml"
    run_script(display, tmp_path, f"""
dt = 0.05
events = [
  {{ t = 0.3, type = "set", key = "sky.time_of_day", value = 12 }},
  {{ t = 0.3, type = "save_scene", path = "{saved}" }},
  {{ t = 0.3, type = "quit" }},
]
""", "--size", "32x32", "--no-panel", "--set", "time=999999999.95", *FAST)
    scene = load_scene(saved)
    assert 0.0 <= scene.time < 1.0 and scene.sky.time_of_day == 12.0


def test_a_failed_save_from_the_panel_is_shown_there_and_from_a_script_ends_the_run(tmp_path):
    from types import SimpleNamespace

    from wgpu_ocean.io import write_text
    from wgpu_ocean.viewer import Viewer

    viewer = SimpleNamespace(error="", message="")
    missing = tmp_path / "missing" / "scene.toml"
    Viewer._deliver(viewer, missing, True, lambda: write_text(missing, "", "save_scene", ".toml"))
    assert "does not exist" in viewer.error and viewer.message == ""
    with pytest.raises(ScriptError, match="does not exist"):
        Viewer._deliver(viewer, missing, False, lambda: write_text(missing, "", "save_scene", ".toml"))
    saved = tmp_path / "scene.toml"
    Viewer._deliver(viewer, saved, True, lambda: write_text(saved, "time = 1\n", "save_scene", ".toml"))
    assert viewer.message == f"wrote {saved}" and saved.read_text() == "time = 1\n"


def resident_mb_after(display, marker: Path, *args, interval=0.05):
    """RSS samples (MB) of a viewer subprocess from when ``marker`` appears (the script's first
    screenshot: start-up is over) until it exits, every ``interval`` seconds."""
    env = dict(os.environ, DISPLAY=display, PYTHONPATH=str(ROOT))
    process = subprocess.Popen([sys.executable, "-m", "wgpu_ocean.cli", *map(str, args)], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    samples = []
    while process.poll() is None:
        if marker.exists():
            try:
                with open(f"/proc/{process.pid}/statm") as f:
                    pages = int(f.read().split()[1])
            except (OSError, ValueError, IndexError):
                pages = 0
            if pages:  # 0: exiting
                samples.append(pages * os.sysconf("SC_PAGE_SIZE") / 2**20)
        time.sleep(interval)
    assert process.wait() == 0, process.stderr.read()[-2000:]
    return samples


@pytest.mark.skipif(not Path("/proc/self/statm").exists(), reason="reads RSS from /proc (Linux)")
def test_the_viewer_holds_resident_memory_flat(display, tmp_path):
    """A scripted session of a few hundred frames holds RSS flat once started (the water's
    per-draw shader leak added 0.4 MB a frame). The camera moves sideways all along: every pass that
    depends on the view draws every frame, none is kept."""
    marker, script = tmp_path / "started.png", tmp_path / "script.toml"
    script.write_text(f'events = [{{ t = 0.0, type = "key_down", key = "d" }}, '
                      f'{{ t = 0.5, type = "screenshot", path = "{marker}" }}, {{ t = 5.5, type = "quit" }}]\n')
    samples = resident_mb_after(display, marker, "view", "--size", "64x64", "--no-panel", "--script", script,
                                "--set", "water.grid=17", "--set", "terrain.resolution=17")
    assert len(samples) > 20, samples
    fifth = len(samples) // 5
    growth = float(np.median(samples[-fifth:]) - np.median(samples[:fifth]))
    assert growth < 15.0, f"RSS grew {growth:.1f} MB over 300 frames: {samples[::max(1, fifth // 4)]}"
