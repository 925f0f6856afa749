"""What the viewer needs before it opens a window: its optional modules (the viewer extra) and a display."""

from __future__ import annotations

from ..extras import require

VIEWER_MODULES = ("glfw", "rendercanvas", "imgui_bundle")


def require_modules() -> None:
    """MissingExtra (one line, the pip command) unless the viewer's optional modules import."""
    require("viewer", *VIEWER_MODULES)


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
