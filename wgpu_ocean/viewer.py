"""``wgpu-ocean view``: the interactive sandbox, a glfw window (rendercanvas) over the shared Renderer.

The window's swap-chain texture is the renderer's colour target: ``Renderer.encode`` records the
same frame ``render`` reads back, straight into the texture that is presented, and the ImGui panel
(``wgpu.utils.imgui``) is drawn over it in a second pass. A screenshot copies the swap-chain texture
before the panel pass (the 3-D frame, equal to ``render``'s image) or, if asked, after it (the window
as seen, panel included).

Controls (REFERENCE.md, made smooth): W/S forward/back along the view direction, A/D left/right,
E/Q up/down, at ``CameraController.speed`` units per second while held (Shift: ``fast_factor``
times faster); left-drag rotates by 0.5 degree per pixel; the scroll wheel changes the vertical fov
by 10 degrees a notch, clamped to 15..105; Esc or closing the window quits. Movement is scaled by
the frame time, which is capped at ``MAX_STEP`` so a stall (or a minimised window) is not a jump.

Clock: interactively, real time. With ``--frames`` or ``--script`` the clock is fixed-step
(``dt`` seconds a frame, default 1/60), so a run gives the same frames on any machine.

Script format (``--script FILE``, TOML)::

    dt = 0.0166667                      # optional: seconds of viewer time per frame
    [[events]]
    t = 0.0                             # viewer time in seconds; events run in file order
    type = "key_down"                   # key_down | key_up: key = "w", "Shift", "Escape", ...
    key = "w"
    [[events]]
    t = 1.0
    type = "key_up"
    key = "w"
    [[events]]
    t = 1.0
    type = "drag"                       # left-drag by dx, dy pixels (y grows downwards)
    dx = 40
    dy = -20
    [[events]]
    t = 1.0
    type = "scroll"                     # wheel notches; positive scrolls down and widens the fov
    notches = 2
    [[events]]
    t = 1.5
    type = "set"                        # a parameter, through the panel's code path
    key = "sky.time_of_day"
    value = 18
    [[events]]
    t = 2.0
    type = "resize"                     # window size in pixels; 0 x 0 emulates a minimised window
    width = 320
    height = 200
    [[events]]
    t = 2.5
    type = "screenshot"                 # PNG of this frame; panel = true includes the panel
    path = "shot.png"
    [[events]]
    t = 2.5
    type = "save_scene"                 # the scene of this frame as TOML (``render --scene``)
    path = "scene.toml"
    [[events]]
    t = 2.5
    type = "view"                       # render mode, as render --view: final, reflection, ...
    mode = "normals"
    [[events]]
    t = 2.5
    type = "wireframe"                  # parts drawn as lines, as render --wireframe ([] for none)
    parts = ["water"]
    [[events]]
    t = 3.0
    type = "quit"

Each frame first advances the clock and moves the camera and animations over the elapsed step
with the keys held during it, then runs the events due by the new time, then draws; so a key held
from t = a to t = b moves the camera by speed * (b - a). Without a ``quit`` event the window stays
open after the last event (``--frames N`` still ends the run after N drawn frames).

A minimised window has a 0 x 0 framebuffer: rendercanvas then skips drawing and the viewer keeps
its last targets. X servers without a window manager (Xvfb) can neither minimise nor make a 0 x 0
window, so the script's 0 x 0 ``resize`` sets the size rendercanvas sees, as glfw would report it.
"""

from __future__ import annotations

import collections
import copy
import math
import os
import time
from dataclasses import dataclass, replace
from datetime import datetime
from pathlib import Path

import numpy as np
import wgpu

from .camera import WORLD_UP, forward_vector
from .io import InputError, OutputError, check_output, read_toml, write_png, write_text
from .params import (MAX_CAMERA_COORDINATE, MAX_WAVES, CameraParams, ParamError, WaveParams, default_scene, param_specs,
                     scene_to_toml, set_param, shown, validate)

VIEWER_MODULES = ("rendercanvas", "imgui_bundle")
DEFAULT_STEP = 1.0 / 60.0
MAX_STEP = 0.1  # seconds; longer frame intervals (stalls, a minimised window) count as this
PLOT_SECONDS = 5.0
DRAG_DEGREES_PER_PIXEL = 0.5
FOV_DEGREES_PER_NOTCH = 10.0
WHEEL_UNITS_PER_NOTCH = 100.0  # rendercanvas reports one glfw wheel notch as dy = 100
TIME_LIMIT = next(spec.hi for spec in param_specs(default_scene()) if spec.key == "time")


def missing_modules() -> list[str]:
    """The viewer's optional dependencies that cannot be imported."""
    import importlib

    missing = []
    for name in VIEWER_MODULES:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name.replace("_", "-"))
    return missing


def window_system_error() -> str | None:
    """Why glfw cannot open a window here (no display), or None."""
    import glfw

    reporting, glfw.ERROR_REPORTING = glfw.ERROR_REPORTING, "ignore"
    try:
        if glfw.init():
            return None
    finally:
        glfw.ERROR_REPORTING = reporting
    return "glfw cannot open a window: no display (DISPLAY / WAYLAND_DISPLAY unset or unreachable; Xvfb works)"


# --- camera controls ----------------------------------------------------------------------------


@dataclass(frozen=True)
class CameraController:
    """Pure camera controls: each method maps CameraParams (and input) to new CameraParams."""

    speed: float = 3.0  # units per second; the original moved 0.1 a key event at ~30 key repeats a second
    fast_factor: float = 5.0  # while Shift is held

    MOVES = {"w": (1, 0, 0), "s": (-1, 0, 0), "d": (0, 1, 0), "a": (0, -1, 0), "e": (0, 0, 1), "q": (0, 0, -1)}

    def update(self, camera: CameraParams, dt: float, keys_held, fast: bool = False) -> CameraParams:
        """Move for ``dt`` seconds with ``keys_held`` (lower-case key names)."""
        forward = forward_vector(camera.yaw, camera.pitch)
        right = np.cross(forward, WORLD_UP)
        right /= np.linalg.norm(right)
        step = np.zeros(3)
        for key in keys_held:
            f, r, u = self.MOVES.get(key, (0, 0, 0))
            step += f * forward + r * right + u * WORLD_UP
        if not step.any():
            return camera
        distance = self.speed * (self.fast_factor if fast else 1.0) * dt
        position = np.asarray(camera.position, dtype=np.float64) + distance * step
        # Kept inside the parameter's range, so the scene stays valid (and saves) however far one flies.
        position = np.clip(position, -MAX_CAMERA_COORDINATE, MAX_CAMERA_COORDINATE)
        return replace(camera, position=tuple(float(c) for c in position))

    def drag(self, camera: CameraParams, dx: float, dy: float) -> CameraParams:
        """Rotate for a pointer move of (dx, dy) pixels, y down: right turns right, up looks up."""
        yaw = math.fmod(camera.yaw + DRAG_DEGREES_PER_PIXEL * dx, 360.0)
        pitch = min(max(camera.pitch - DRAG_DEGREES_PER_PIXEL * dy, -89.0), 89.0)
        return replace(camera, yaw=yaw, pitch=pitch)

    def scroll(self, camera: CameraParams, notches: float) -> CameraParams:
        """Change the fov; positive notches (wheel down) widen it."""
        return replace(camera, fov=min(max(camera.fov + FOV_DEGREES_PER_NOTCH * notches, 15.0), 105.0))


# --- scripts ------------------------------------------------------------------------------------

EVENT_FIELDS = {
    "key_down": {"key": str},
    "key_up": {"key": str},
    "drag": {"dx": (int, float), "dy": (int, float)},
    "scroll": {"notches": (int, float)},
    "set": {"key": str, "value": object},
    "resize": {"width": int, "height": int},
    "screenshot": {"path": str},
    "save_scene": {"path": str},
    "view": {"mode": str},
    "wireframe": {"parts": list},
    "quit": {},
}
OPTIONAL_FIELDS = {"screenshot": {"panel": bool}}
NUMBER_FIELDS = {"drag": ("dx", "dy"), "scroll": ("notches",)}  # TOML allows inf and nan: not as input
OUTPUT_SUFFIX = {"screenshot": ".png", "save_scene": ".toml"}


class ScriptError(ValueError):
    """A bad script file; its str is one line."""


@dataclass(frozen=True)
class ScriptEvent:
    t: float
    type: str
    data: dict


@dataclass(frozen=True)
class Script:
    dt: float
    events: tuple[ScriptEvent, ...]


def load_script(path: str | os.PathLike) -> Script:
    """A checked Script from a TOML file (format in the module docstring); ScriptError otherwise."""
    path = Path(path)
    try:
        data = read_toml(path, "script")
    except InputError as e:
        raise ScriptError(f"{path}: {e}") from e
    unknown = set(data) - {"dt", "events"}
    if unknown:
        raise ScriptError(f"{path}: unknown top-level key(s) {shown(sorted(unknown))}: allowed dt, events")
    dt = data.get("dt", DEFAULT_STEP)
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not 0 < dt <= MAX_STEP:
        raise ScriptError(f"{path}: dt = {shown(dt)} is not allowed: seconds per frame, 0 < dt <= {MAX_STEP}")
    items = data.get("events", [])
    if not isinstance(items, list):
        raise ScriptError(f"{path}: events = {shown(items)} is not allowed: an array of tables ([[events]])")
    events = []
    for i, item in enumerate(items):
        where = f"{path}: events[{i}]"
        kind = item.get("type") if isinstance(item, dict) else None
        if kind not in EVENT_FIELDS:
            raise ScriptError(f"{where}: type = {shown(kind)} is not allowed: one of {', '.join(EVENT_FIELDS)}")
        t = item.get("t")
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not 0 <= t < math.inf:
            raise ScriptError(f"{where}: t = {shown(t)} is not allowed: seconds of viewer time, >= 0")
        needed, optional = EVENT_FIELDS[kind], OPTIONAL_FIELDS.get(kind, {})
        for name, types in needed.items():
            if name not in item or isinstance(item[name], bool) and types is not object or not isinstance(item[name], types):
                raise ScriptError(f"{where} ({kind}): field {name!r} is missing or not a {_type_names(types)}")
        for name, types in optional.items():
            if name in item and not isinstance(item[name], types):
                raise ScriptError(f"{where} ({kind}): field {name!r} is not a {_type_names(types)}")
        extra = set(item) - {"t", "type"} - set(needed) - set(optional)
        if extra:
            allowed = ", ".join(["t", "type", *needed, *optional])
            raise ScriptError(f"{where} ({kind}): unknown field(s) {', '.join(sorted(extra))}: allowed {allowed}")
        if kind == "resize" and not (item["width"] >= 0 and item["height"] >= 0 and (item["width"] > 0) == (item["height"] > 0)):
            raise ScriptError(f"{where} (resize): {item['width']}x{item['height']} is not allowed: both > 0, or 0x0")
        for name in NUMBER_FIELDS.get(kind, ()):
            if not math.isfinite(item[name]):
                raise ScriptError(f"{where} ({kind}): {name} = {item[name]} is not allowed: a finite number")
        data = {k: v for k, v in item.items() if k not in ("t", "type")}
        if kind in OUTPUT_SUFFIX:  # checked now, not after the frames before it
            try:
                data["path"] = check_output(data["path"], kind, OUTPUT_SUFFIX[kind])
            except OutputError as e:
                raise ScriptError(f"{where}: {e}") from None
        events.append(ScriptEvent(float(t), kind, data))
    # A stable sort: events at the same time keep their file order.
    return Script(float(dt), tuple(sorted(events, key=lambda e: e.t)))


def _type_names(types) -> str:
    if types is object:
        return "value"
    return " or ".join(t.__name__ for t in (types if isinstance(types, tuple) else (types,)))


# --- the window ---------------------------------------------------------------------------------


class Viewer:
    """A window that renders ``scene`` with a Renderer, moves the camera and shows the panel."""

    def __init__(self, scene, size=(1024, 1024), adapter=None, panel=True, frames=None, screenshot=None,
                 script: Script | None = None, vsync=True):
        from rendercanvas.glfw import RenderCanvas, loop

        from .gpu import create_context
        from .renderer import Renderer, check_size

        self.loop = loop
        self.scene = scene
        self.controller = CameraController()
        self.frames_left = frames
        self.final_screenshot = screenshot
        self.script = script
        self.fixed_step = script.dt if script else (DEFAULT_STEP if frames else None)
        self.pending_events = collections.deque(script.events if script else ())
        self.show_panel = panel

        ctx = create_context(adapter)
        # Before the window exists: a surface configured past the device's limits is a Rust panic.
        check_size(ctx, *size, scene.water.local_scale)
        self.canvas = RenderCanvas(size=size, title="wgpu-ocean", update_mode="continuous", max_fps=1000,
                                   vsync=vsync and self.fixed_step is None)
        self.device = ctx.device
        self.context = self.canvas.get_wgpu_context()
        self.surface_format = _display_format(self.context.get_preferred_format(ctx.adapter))
        self.context.configure(device=self.device, format=self.surface_format,
                               usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
        width, height = self.canvas.get_physical_size()
        self.renderer = Renderer(width, height, ctx=ctx, color_format=self.surface_format)

        self.keys_held: set[str] = set()
        self.drag_from = None
        self.clock = 0.0
        self.last_tick = None
        self.frames_drawn = 0
        self.frame_times = collections.deque()  # (clock, frame interval ms, cpu ms, GPU ms per pass)
        # Files to write after the frame being drawn: (path, include panel, from the panel), (path, from the panel).
        # A failed write from the panel is shown there; from a script or --screenshot it ends the run.
        self.captures = []
        self.scene_saves = []
        self.message = ""
        self.error = ""
        self.closing = False
        self.failure = None

        self.panel = Panel(self) if panel else None
        self.canvas.add_event_handler(self.on_key_down, "key_down")
        # Releases run before the panel's handlers, which may stop events it uses: no stuck keys.
        self.canvas.add_event_handler(self.on_key_up, "key_up", order=-100)
        self.canvas.add_event_handler(self.on_pointer_down, "pointer_down")
        self.canvas.add_event_handler(self.on_pointer_up, "pointer_up", order=-100)
        self.canvas.add_event_handler(self.on_pointer_move, "pointer_move")
        self.canvas.add_event_handler(self.on_wheel, "wheel")
        self.canvas.add_event_handler(self.on_resize, "resize")
        self.canvas.request_draw(self.draw)

    def run(self) -> None:
        """Run until the window closes; an error in a frame closes it and is raised here."""
        self.loop.run()
        if self.failure is not None:
            raise self.failure

    def quit(self) -> None:
        """Close the window once the current frame (and its screenshots) is done."""
        self.closing = True

    # -- parameters: the one path the panel and scripts take -----------------------------------

    def set_param(self, key: str, value) -> bool:
        """Set one parameter for the next frame; a bad value is kept out and shown in the panel."""
        try:
            self.scene = set_param(self.scene, key, value)
        except ParamError as e:
            self.error = str(e)
            return False
        self.error = ""
        return True

    def add_wave(self) -> None:
        if len(self.scene.waves) < MAX_WAVES:
            self._replace_waves([*self.scene.waves, WaveParams()])

    def remove_wave(self, index: int) -> None:
        self._replace_waves([w for i, w in enumerate(self.scene.waves) if i != index])

    def _replace_waves(self, waves) -> None:
        scene = copy.deepcopy(self.scene)
        scene.waves = copy.deepcopy(waves)
        validate(scene)
        self.scene = scene

    # -- input ---------------------------------------------------------------------------------

    def on_key_down(self, event) -> None:
        key = event["key"].lower()
        if key == "escape":
            self.quit()
        self.keys_held.add(key)

    def on_key_up(self, event) -> None:
        self.keys_held.discard(event["key"].lower())

    def on_pointer_down(self, event) -> None:
        if event["button"] == 1:
            self.drag_from = (event["x"], event["y"])

    def on_pointer_up(self, event) -> None:
        if event["button"] == 1:
            self.drag_from = None

    def on_pointer_move(self, event) -> None:
        if self.drag_from is None:
            return
        x0, y0 = self.drag_from
        self.drag_from = (event["x"], event["y"])
        self.scene.camera = self.controller.drag(self.scene.camera, event["x"] - x0, event["y"] - y0)

    def on_wheel(self, event) -> None:
        self.scene.camera = self.controller.scroll(self.scene.camera, event["dy"] / WHEEL_UNITS_PER_NOTCH)

    def on_resize(self, event) -> None:
        width, height = self.canvas.get_physical_size()
        if width > 0 and height > 0:
            try:
                self.renderer.resize(width, height)
            except ValueError as error:
                # A window grown past what the device holds: the next draw closes it (not this
                # handler, which glfw may be running from its event poll) before it would
                # configure the surface at that size, and run() reports the error.
                self.failure, self.closing = error, True
        elif self.fixed_step:
            # rendercanvas draws nothing while minimised; the script clock goes on without frames.
            self.loop.call_later(0.0, self._paused_tick)

    def _paused_tick(self) -> None:
        width, height = self.canvas.get_physical_size()
        if width > 0 and height > 0 or self.canvas.get_closed():
            return
        self.clock += self.fixed_step
        if not self._guarded(self._run_due_events):
            self.loop.call_later(0.001, self._paused_tick)

    # -- script --------------------------------------------------------------------------------

    def _run_due_events(self) -> None:
        while self.pending_events and self.pending_events[0].t <= self.clock + 1e-9:
            self._run_event(self.pending_events.popleft())

    def _run_event(self, event: ScriptEvent) -> None:
        d = event.data
        cx, cy = (s / 2 for s in self.canvas.get_logical_size())
        if event.type in ("key_down", "key_up"):
            (self.on_key_down if event.type == "key_down" else self.on_key_up)({"key": d["key"]})
        elif event.type == "drag":
            self.on_pointer_down({"button": 1, "x": cx, "y": cy})
            self.on_pointer_move({"x": cx + d["dx"], "y": cy + d["dy"]})
            self.on_pointer_up({"button": 1})
        elif event.type == "scroll":
            self.on_wheel({"dy": d["notches"] * WHEEL_UNITS_PER_NOTCH})
        elif event.type == "set":
            if not self.set_param(d["key"], d["value"]):
                raise ScriptError(f"script event at t = {event.t}: {self.error}")
        elif event.type == "resize":
            if d["width"] > 0:
                from .renderer import check_size

                try:
                    check_size(self.renderer.ctx, d["width"], d["height"], self.scene.water.local_scale)
                except ValueError as error:
                    raise ScriptError(f"script event at t = {event.t}: resize: {error}") from None
            # As a real resize, between frames: this frame's swap-chain texture keeps its size.
            self.loop.call_soon(self._resize_window, d["width"], d["height"])
        elif event.type == "screenshot":
            self.captures.append((d["path"], d.get("panel", False), False))
        elif event.type == "save_scene":
            self.scene_saves.append((d["path"], False))
        elif event.type in ("view", "wireframe"):
            # The panel's render-mode and wireframe controls, checked as the command line checks them.
            from .renderer import check_modes

            mode = d.get("mode", self.renderer.view_mode)
            parts = set(d.get("parts", self.renderer.wireframe))
            try:
                check_modes(mode, parts)
            except ValueError as error:
                raise ScriptError(f"script event at t = {event.t}: {error}") from None
            self.renderer.view_mode, self.renderer.wireframe = mode, parts
        elif event.type == "quit":
            self.quit()

    def _resize_window(self, width: int, height: int) -> None:
        size_info, ratio = self.canvas._size_info, self.canvas.get_pixel_ratio()
        if width == 0:
            size_info.set_physical_size(0, 0, ratio)
            return
        self.canvas.set_logical_size(width, height)
        # Back from 0 x 0 to the size the window already has, glfw reports no change: say it.
        size_info.set_physical_size(round(width * ratio), round(height * ratio), ratio)

    # -- the frame -----------------------------------------------------------------------------

    def _advance(self) -> float:
        now = time.perf_counter()
        if self.fixed_step:
            dt = self.fixed_step if self.last_tick is not None else 0.0
        else:
            dt = min(now - self.last_tick, MAX_STEP) if self.last_tick is not None else 0.0
        self.last_tick = now
        self.clock += dt
        scene = self.scene
        fast = "shift" in self.keys_held
        scene.camera = self.controller.update(scene.camera, dt, self.keys_held, fast)
        if scene.water.animate:
            # Wrapped inside the parameter's range, or every later set_param would fail on it.
            scene.time = math.fmod(scene.time + dt, TIME_LIMIT)
        if scene.sky.animate and scene.sky.seconds_per_hour > 0:
            scene.sky.time_of_day = math.fmod(scene.sky.time_of_day + dt / scene.sky.seconds_per_hour, 24.0)
        return dt

    def draw(self) -> None:
        self._guarded(self._draw)

    def _guarded(self, step) -> bool:
        """Run one step of the loop; a failure (reported by run()) or a quit closes the window. True if closed."""
        try:
            step()
        except Exception as e:
            self.failure = e
            self.closing = True
        if self.closing:
            self.canvas.close()
        return self.closing

    def _draw(self) -> None:
        if self.closing:
            return
        start = time.perf_counter()
        interval = (start - self.last_tick) * 1000.0 if self.last_tick is not None else 0.0
        self._advance()
        self._run_due_events()
        if self.frames_left is not None and self.frames_left == 1 and self.final_screenshot:
            self.captures.append((self.final_screenshot, False, False))

        texture = self.context.get_current_texture()
        commands = [self.renderer.encode(self.scene, texture.create_view())]
        frame_only = [(path, interactive) for path, panel, interactive in self.captures if not panel]
        with_panel = [(path, interactive) for path, panel, interactive in self.captures if panel]
        if frame_only:
            commands.append(self._copy_to_buffer(texture))
        self.device.queue.submit(commands)
        scene_drawn = self.scene
        if frame_only:
            self._save_captures(frame_only)
        pass_ms = {}
        if self.panel and self.show_panel:
            # Per-pass GPU times for the panel's plot; reading them waits for the GPU.
            pass_ms = dict(self.renderer.collect_stats().pass_ms)
            self.panel.render()
        if with_panel:
            self.device.queue.submit([self._copy_to_buffer(texture)])
            self._save_captures(with_panel)
        self.captures = []
        text = scene_to_toml(scene_drawn) if self.scene_saves else ""
        for path, interactive in self.scene_saves:
            self._deliver(path, interactive, lambda: write_text(path, text, "save_scene", ".toml"))
        self.scene_saves = []

        self.frames_drawn += 1
        self.frame_times.append((self.clock, interval, (time.perf_counter() - start) * 1000.0, pass_ms))
        while self.frame_times and self.frame_times[0][0] < self.clock - PLOT_SECONDS:
            self.frame_times.popleft()
        if self.frames_left is not None:
            self.frames_left -= 1
            if self.frames_left == 0:
                self.closing = True

    def _copy_to_buffer(self, texture):
        width, height = texture.size[:2]
        stride = (width * 4 + 255) // 256 * 256
        self._readback = (self.device.create_buffer(size=stride * height, usage=wgpu.BufferUsage.COPY_DST
                                                    | wgpu.BufferUsage.MAP_READ), stride, width, height)
        encoder = self.device.create_command_encoder(label="screenshot")
        encoder.copy_texture_to_buffer({"texture": texture}, {"buffer": self._readback[0], "bytes_per_row": stride,
                                                              "rows_per_image": height}, (width, height, 1))
        return encoder.finish()

    def _save_captures(self, requests) -> None:
        buffer, stride, width, height = self._readback
        buffer.map_sync("read")
        pixels = np.frombuffer(buffer.read_mapped(), dtype=np.uint8).reshape(height, stride)[:, :width * 4]
        buffer.unmap()
        image = pixels.reshape(height, width, 4)[..., :3]
        if self.surface_format.startswith("bgra"):
            image = image[..., ::-1]
        image = np.ascontiguousarray(image)
        for path, interactive in requests:
            self._deliver(path, interactive, lambda: write_png(path, image, "screenshot"))

    def _deliver(self, path, interactive: bool, write) -> None:
        """Write one requested file; a failure goes to the panel, or (scripted) ends the run."""
        try:
            write()
        except OutputError as error:
            if not interactive:
                raise ScriptError(str(error)) from None
            self.error = str(error)
        else:
            self.message = f"wrote {path}"

    def save_screenshot(self, panel: bool) -> None:
        self.captures.append((Path(datetime.now().strftime("wgpu-ocean-%Y%m%d-%H%M%S.png")).resolve(), panel, True))

    def save_scene(self) -> None:
        self.scene_saves.append((Path(datetime.now().strftime("wgpu-ocean-%Y%m%d-%H%M%S.toml")).resolve(), True))

    def summary(self) -> str:
        intervals = [ms for _, ms, _, _ in self.frame_times if ms > 0]
        if not intervals:
            return f"frames: {self.frames_drawn}"
        median = float(np.median(intervals))
        return (f"frames: {self.frames_drawn}; last {len(intervals)} frame intervals: median {median:.1f} ms "
                f"({1000.0 / median:.1f} FPS) at {self.renderer.width}x{self.renderer.height}"
                f"{'' if self.panel and self.show_panel else ', no panel'}")


def _display_format(surface_format: str) -> str:
    """The frame holds display values: present them through the plain (non-sRGB) variant of the format."""
    return surface_format.removesuffix("-srgb")


# --- the panel ----------------------------------------------------------------------------------


class Panel:
    """The ImGui panel: every parameter of ``param_specs`` plus the viewer's own controls."""

    WIDTH = 420

    def __init__(self, viewer: Viewer):
        from imgui_bundle import imgui
        from wgpu.utils.imgui import ImguiRenderer

        self.imgui = imgui
        self.viewer = viewer
        self.gui = ImguiRenderer(viewer.device, viewer.canvas, render_target_format=viewer.surface_format)
        self.gui.set_gui(self.build)
        self.include_panel = False
        self.imgui.get_io().set_ini_filename("")

    def render(self) -> None:
        self.gui.render()

    def build(self) -> None:
        imgui, viewer = self.imgui, self.viewer
        height = viewer.canvas.get_logical_size()[1]
        imgui.set_next_window_pos(imgui.ImVec2(0, 0), imgui.Cond_.first_use_ever)
        imgui.set_next_window_size(imgui.ImVec2(self.WIDTH, min(height, 700)), imgui.Cond_.first_use_ever)
        imgui.begin("wgpu-ocean")
        imgui.push_item_width(imgui.get_window_width() * 0.5)
        self._frame_times()
        self._actions()
        self._render_mode()
        self._parameters()
        imgui.pop_item_width()
        imgui.end()

    def _frame_times(self) -> None:
        imgui = self.imgui
        samples = self.viewer.frame_times
        if not samples or not imgui.collapsing_header("frame time", imgui.TreeNodeFlags_.default_open):
            return
        self._plot("frame", [ms for _, ms, _, _ in samples], f"frame interval over the last {PLOT_SECONDS:g} s")
        self._plot("cpu", [ms for _, _, ms, _ in samples],
                   "CPU time of the frame: update, encode, submit, GPU-time read-back, screenshots and this panel")
        stats = self.viewer.renderer.stats
        if stats.timing != "gpu-timestamps":
            imgui.text("GPU times per pass: not available (no timestamp queries on this adapter)")
        for name in stats.passes:
            self._plot(name, [ms.get(name, 0.0) for _, _, _, ms in samples], f"GPU time of the {name} pass")

    def _plot(self, name: str, values, tooltip: str) -> None:
        imgui = self.imgui
        values = np.array(values, dtype=np.float32)
        imgui.plot_lines(f"##{name}", values, overlay_text=f"{name} {values[-1]:.1f} ms", scale_min=0.0,
                         graph_size=imgui.ImVec2(imgui.get_content_region_avail().x, 28))
        imgui.set_item_tooltip(tooltip)

    def _actions(self) -> None:
        imgui, viewer = self.imgui, self.viewer
        if imgui.button("Save screenshot"):
            viewer.save_screenshot(self.include_panel)
        imgui.same_line()
        _, self.include_panel = imgui.checkbox("with panel", self.include_panel)
        imgui.same_line()
        if imgui.button("Save scene"):
            viewer.save_scene()
        imgui.set_item_tooltip("the current parameters as TOML; render --scene FILE reproduces the frame")
        if viewer.message:
            imgui.text(viewer.message)
        if viewer.error:
            imgui.text_colored(imgui.ImVec4(1.0, 0.4, 0.3, 1.0), viewer.error)

    def _render_mode(self) -> None:
        imgui, renderer = self.imgui, self.viewer.renderer
        modes = list(renderer.VIEW_MODES)
        changed, index = imgui.combo("render mode", modes.index(renderer.view_mode), modes)
        if changed:
            renderer.view_mode = modes[index]
        imgui.begin_disabled(not renderer.can_wireframe)
        imgui.text("wireframe")
        for part in renderer.WIREFRAME_PARTS:
            imgui.same_line()
            changed, on = imgui.checkbox(f"{part}##wireframe", part in renderer.wireframe)
            if changed:
                renderer.wireframe = renderer.wireframe | {part} if on else renderer.wireframe - {part}
        imgui.end_disabled()
        if not renderer.can_wireframe:
            imgui.set_item_tooltip("needs the polygon-mode-line feature, which this adapter lacks")

    def _parameters(self) -> None:
        imgui, viewer = self.imgui, self.viewer
        open_section = None
        for spec in param_specs(viewer.scene):
            parts = spec.key.split(".")
            section = parts[0] if len(parts) > 1 else "scene"
            group = ".".join(parts[:2]) if section in ("waves", "objects") else section
            if group != open_section:
                open_section = group
                visible = imgui.collapsing_header(group, imgui.TreeNodeFlags_.default_open if group == "sky" else 0)
                if visible and section == "waves":
                    self._wave_buttons(int(parts[1]))
            if visible:
                self._widget(spec)
        if len(viewer.scene.waves) < MAX_WAVES and imgui.button("Add wave"):
            viewer.add_wave()

    def _wave_buttons(self, index: int) -> None:
        if self.imgui.button(f"Remove wave {index}"):
            self.viewer.remove_wave(index)

    def _widget(self, spec) -> None:
        imgui, viewer = self.imgui, self.viewer
        value = viewer.scene
        for part in spec.key.split("."):
            value = value[int(part)] if part.isdigit() else getattr(value, part)
        label = f"{spec.key.rsplit('.', 1)[-1]}##{spec.key}"
        lo, hi = spec.lo, spec.hi
        if spec.type is bool:
            changed, new = imgui.checkbox(label, value)
        elif spec.type is int:
            if lo is not None and hi is not None:
                changed, new = imgui.slider_int(label, value, int(lo), int(hi))
            else:
                changed, new = imgui.input_int(label, value)
                new = max(new, int(lo)) if lo is not None else new
        elif spec.type is float:
            if lo is not None and hi is not None and hi - lo <= 1000:
                changed, new = imgui.slider_float(label, value, lo, hi)
            else:
                speed = max(abs(value), 1.0) * 0.01
                changed, new = imgui.drag_float(label, value, speed, lo if lo is not None else -3e38, hi if hi is not None else 3e38)
        else:
            changed, new = self._vector(label, spec, value)
        range_text = "any" if lo is None and hi is None else f"{'' if lo is None else f'{lo:g}'}..{'' if hi is None else f'{hi:g}'}"
        imgui.set_item_tooltip(f"{spec.key}: {spec.doc}\nrange {range_text}, default {spec.default}")
        if changed:
            viewer.set_param(spec.key, new)

    def _vector(self, label, spec, value):
        imgui = self.imgui
        lo, hi = spec.lo, spec.hi
        if spec.key.endswith("color") and spec.length == 4:
            changed, vec = imgui.color_edit4(label, imgui.ImVec4(*value))
            return changed, (vec.x, vec.y, vec.z, vec.w)
        if spec.key.endswith("color") and spec.length == 3:
            changed, new = imgui.color_edit3(label, list(value))
            return changed, tuple(new)
        drag = {2: imgui.drag_float2, 3: imgui.drag_float3, 4: imgui.drag_float4}[spec.length]
        speed = max(max(abs(v) for v in value), 1.0) * 0.01
        changed, new = drag(label, list(value), speed, lo if lo is not None else -3e38, hi if hi is not None else 3e38)
        return changed, tuple(new)


def run(scene, size, adapter=None, panel=True, frames=None, screenshot=None, script=None) -> Viewer:
    """Open the viewer and run until it is closed; returns it (for its summary)."""
    viewer = Viewer(scene, size=size, adapter=adapter, panel=panel, frames=frames, screenshot=screenshot, script=script)
    viewer.run()
    return viewer
