"""Viewer scripts (``--script FILE``): timed input events replayed by the window, checked when loaded.

The format (TOML)::

    dt = 0.0166667                      # optional: a fixed step, seconds of viewer time per frame
    [[events]]
    t = 0.0                             # seconds from the start; events run in file order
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
    t = 1.8
    type = "scene"                      # a shipped scene (the panel's picker), or a TOML file
    name = "storm"
    [[events]]
    t = 1.9
    type = "reset"                      # back to the scene the viewer started with (the panel's Reset)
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

Without ``dt`` the clock is real time: frames are drawn as fast as they can and each advances the
clock by the time it took, so a script of 4 s takes about 4 s on a fast or a slow machine. With
``dt`` every frame advances it by ``dt`` (the same frames everywhere, however long they take).
Each frame first advances the clock and moves the camera and animations over the elapsed step
with the keys held during it, then runs the events due by the new time, then draws; so a key held
from t = a to t = b moves the camera by speed * (b - a). Without a ``quit`` event the window stays
open after the last event (``--frames N`` still ends the run after N drawn frames).

A minimised window has a 0 x 0 framebuffer: rendercanvas then skips drawing and the viewer keeps
its last targets. X servers without a window manager (Xvfb) can neither minimise nor make a 0 x 0
window, so the script's 0 x 0 ``resize`` sets the size rendercanvas sees, as glfw would report it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from ..io import OutputError, check_output, read_toml
from ..params import ParamError, load_scene, shown
from .controls import MAX_STEP

EVENT_FIELDS = {
    "key_down": {"key": str},
    "key_up": {"key": str},
    "drag": {"dx": (int, float), "dy": (int, float)},
    "scroll": {"notches": (int, float)},
    "set": {"key": str, "value": object},
    "scene": {"name": str},
    "reset": {},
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
    dt: float | None  # seconds a frame; None: real time
    events: tuple[ScriptEvent, ...]


def load_script(path: str | os.PathLike) -> Script:
    """A checked Script from a TOML file (format in the module docstring); ScriptError otherwise."""
    path = Path(path)
    data = read_toml(path, "script", ScriptError)
    unknown = set(data) - {"dt", "events"}
    if unknown:
        raise ScriptError(f"{path}: unknown top-level key(s) {shown(sorted(unknown))}: allowed dt, events")
    dt = data.get("dt")
    if dt is not None and (isinstance(dt, bool) or not isinstance(dt, (int, float)) or not 0 < dt <= MAX_STEP):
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
        if kind == "scene":  # loaded now, so a bad one fails before the first frame
            try:
                data["scene"] = load_scene(data.pop("name"))
            except ParamError as e:
                raise ScriptError(f"{where} (scene): {e}") from None
        if kind in OUTPUT_SUFFIX:  # checked now, not after the frames before it
            try:
                data["path"] = check_output(data["path"], kind, OUTPUT_SUFFIX[kind])
            except OutputError as e:
                raise ScriptError(f"{where}: {e}") from None
        events.append(ScriptEvent(float(t), kind, data))
    # A stable sort: events at the same time keep their file order.
    return Script(None if dt is None else float(dt), tuple(sorted(events, key=lambda e: e.t)))


def _type_names(types) -> str:
    if types is object:
        return "value"
    return " or ".join(t.__name__ for t in (types if isinstance(types, tuple) else (types,)))
