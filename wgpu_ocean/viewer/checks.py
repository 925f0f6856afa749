"""What the viewer needs before it opens a window: its optional modules and a display."""

from __future__ import annotations

import importlib

VIEWER_MODULES = ("rendercanvas", "imgui_bundle")


def missing_modules() -> list[str]:
    """The viewer's optional dependencies that cannot be imported."""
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
