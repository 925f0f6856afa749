"""``wgpu-ocean view``: the interactive sandbox, a glfw window (rendercanvas) over the shared Renderer.

The window's swap-chain texture is the renderer's colour target: ``Renderer.encode`` records the
same frame ``render`` reads back, straight into the texture that is presented, and the ImGui panel
(``wgpu.utils.imgui``) is drawn over it in a second pass.

The rooms: ``checks.py`` (what must be there before a window opens), ``controls.py`` (the camera
controls and the clock), ``script.py`` (the ``--script`` format and its loader), ``window.py``
(the Viewer: input, the frame, screenshots), ``panel.py`` (the ImGui panel). Importing the package
needs neither rendercanvas nor imgui-bundle: the window and the panel import them when made.
"""

from __future__ import annotations

from .checks import require_modules, window_system_error
from .controls import CameraController
from .script import Script, ScriptError, ScriptEvent, load_script
from .window import Viewer

__all__ = ["CameraController", "Script", "ScriptError", "ScriptEvent", "Viewer", "load_script", "require_modules",
           "run", "window_system_error"]


def run(scene, size, adapter=None, panel=True, frames=None, screenshot=None, script=None) -> Viewer:
    """Open the viewer and run until it is closed; returns it (for its summary)."""
    viewer = Viewer(scene, size=size, adapter=adapter, panel=panel, frames=frames, screenshot=screenshot, script=script)
    viewer.run()
    return viewer
