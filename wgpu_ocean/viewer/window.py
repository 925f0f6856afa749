"""The viewer's window: input events, the frame drawn into the swap-chain texture, screenshots and
saved scenes.

A screenshot copies the swap-chain texture before the panel pass (the 3-D frame, equal to
``render``'s image) or, if asked, after it (the window as seen, panel included).
"""

from __future__ import annotations

import collections
import copy
import importlib
import math
import time
from datetime import datetime
from pathlib import Path

import numpy as np
import wgpu

from ..io import OutputError, write_png, write_text
from ..params import MAX_WAVES, ParamError, WaveParams, default_scene, param_specs, scene_to_toml, set_param, validate
from .controls import DEFAULT_STEP, MAX_STEP, CameraController
from .panel import PLOT_SECONDS, Panel
from .script import Script, ScriptError, ScriptEvent

WHEEL_UNITS_PER_NOTCH = 100.0  # rendercanvas reports one glfw wheel notch as dy = 100
PANEL_KEY = "F1"  # shows and hides the panel (its title bar's arrow folds it to one line)
TITLE_SECONDS = 1.0  # how often the window title's FPS figure is renewed
TIME_LIMIT = next(spec.hi for spec in param_specs(default_scene()) if spec.key == "time")


class Viewer:
    """A window that renders ``scene`` with a Renderer, moves the camera and shows the panel."""

    def __init__(self, scene, size=(1024, 1024), adapter=None, panel=True, frames=None, screenshot=None,
                 script: Script | None = None, vsync=True, backend: str = "glfw"):
        """``backend``: the rendercanvas backend, "glfw" (a window) or "jupyter" (a notebook widget,
        viewer.notebook)."""
        backend_module = importlib.import_module(f"rendercanvas.{backend}")
        RenderCanvas, loop = backend_module.RenderCanvas, backend_module.loop

        from ..gpu import create_context
        from ..renderer import Renderer, check_size

        self.loop = loop
        self.scene = scene
        self.controller = CameraController()
        self.frames_left = frames
        self.final_screenshot = screenshot
        self.script = script
        self.fixed_step = script.dt if script else (DEFAULT_STEP if frames else None)
        self.started_with = copy.deepcopy(scene)  # what the panel's Reset goes back to
        self.pending_events = collections.deque(script.events if script else ())
        self.show_panel = panel

        ctx = create_context(adapter)
        # Before the window exists: a surface configured past the device's limits is a Rust panic.
        check_size(ctx, *size, scene.water.local_scale)
        # A script or a frame count draws as fast as it can: no wait for the display.
        self.canvas = RenderCanvas(size=size, title="wgpu-ocean", update_mode="continuous", max_fps=1000,
                                   vsync=vsync and script is None and frames is None)
        self.device = ctx.device
        self.context = self.canvas.get_wgpu_context()
        self.surface_format = _display_format(self.context.get_preferred_format(ctx.adapter))
        # COPY_DST: the frame starts as a copy of the objects the renderer kept (passes/composite.py).
        self.context.configure(device=self.device, format=self.surface_format,
                               usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC | wgpu.TextureUsage.COPY_DST)
        width, height = self.canvas.get_physical_size()
        self.renderer = Renderer(width, height, ctx=ctx, color_format=self.surface_format)

        self.keys_held: set[str] = set()
        self.drag_from = None
        self.clock = 0.0
        self.last_tick = None
        self.frames_drawn = 0
        self.titled_at = 0.0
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
            self.scene = set_param(self.scene, key, value, acting_only=True)
        except ParamError as e:
            self.error = str(e)
            return False
        self.error = ""
        return True

    def show_scene(self, scene) -> None:
        """Show ``scene`` from the next frame on (the panel's scene picker and its Reset)."""
        validate(scene)
        self.scene = copy.deepcopy(scene)
        self.error = ""

    def reset(self) -> None:
        """Back to the scene the viewer started with (its camera included)."""
        self.show_scene(self.started_with)

    def _repr_mimebundle_(self, **kwargs):
        """In a notebook, the viewer shows as its canvas widget (the jupyter backend)."""
        return self.canvas._repr_mimebundle_(**kwargs)

    def fps(self) -> float | None:
        """Frames a second over the last second of frame intervals (None before two frames)."""
        recent = [ms for clock, ms, _, _ in self.frame_times if ms > 0 and clock >= self.clock - 1.0]
        return 1000.0 / float(np.median(recent)) if recent else None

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
        elif key == PANEL_KEY.lower() and self.panel:
            self.show_panel = not self.show_panel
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
        elif self.script is not None:
            # rendercanvas draws nothing while minimised; the script clock goes on without frames.
            self.loop.call_later(0.0, self._paused_tick)

    def _paused_tick(self) -> None:
        width, height = self.canvas.get_physical_size()
        if width > 0 and height > 0 or self.canvas.get_closed():
            return
        self._step()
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
        elif event.type == "scene":
            self.show_scene(d["scene"])
        elif event.type == "reset":
            self.reset()
        elif event.type == "resize":
            if d["width"] > 0:
                from ..renderer import check_size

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
            from ..renderer import check_modes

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

    def _step(self) -> float:
        """Advance the clock: by the fixed step, or by the real time since the last step (capped)."""
        now = time.perf_counter()
        if self.fixed_step:
            dt = self.fixed_step if self.last_tick is not None else 0.0
        else:
            dt = min(now - self.last_tick, MAX_STEP) if self.last_tick is not None else 0.0
        self.last_tick = now
        self.clock += dt
        return dt

    def _advance(self) -> float:
        dt = self._step()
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
        if time.perf_counter() - self.titled_at >= TITLE_SECONDS and self.fps():
            self.canvas.set_title(f"wgpu-ocean: {self.fps():.1f} FPS at {self.renderer.width}x{self.renderer.height}")
            self.titled_at = time.perf_counter()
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
