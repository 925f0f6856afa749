"""The viewer in Jupyter (the notebook extra): rendercanvas's Jupyter backend, a jupyter_rfb widget
that the notebook's front end asks for frames, drawn by the same Viewer as the window::

    import wgpu_ocean.viewer.notebook as ocean_notebook
    viewer = ocean_notebook.view("calm", size=(640, 360))
    viewer                                  # the live view: drag to turn, W/A/S/D to move
    viewer.set_param("sky.time_of_day", 18)

The panel (ImGui) is the window's only: in a notebook the scene is changed from Python
(``set_param``, ``show_scene``, ``reset``). A single frame that shows itself is
``wgpu_ocean.render_array`` (a Picture, with ``_repr_png_``).
"""

from __future__ import annotations

from ..extras import require


def view(scene="default", size: tuple[int, int] = (640, 360), adapter: str | None = None):
    """A Viewer of ``scene`` (a Scene, a shipped scene's name or a TOML file) in a notebook widget."""
    require("notebook", "jupyter_rfb", "rendercanvas.jupyter")
    from ..params import Scene, load_scene
    from .window import Viewer

    return Viewer(scene if isinstance(scene, Scene) else load_scene(scene), size=size, adapter=adapter, panel=False,
                  backend="jupyter")
