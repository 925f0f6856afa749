"""The notebook (docs/notebook.ipynb) run headless by nbclient in a real kernel: a frame shows itself
as a PNG, the live view is a jupyter_rfb widget (rendercanvas's Jupyter backend) whose frames are
the renderer's, asked for as the front end would ask (get_frame, then the widget's snapshot)."""

from __future__ import annotations

import base64
import os
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient

import wgpu_ocean
from wgpu_ocean.io import png_image

ROOT = Path(__file__).resolve().parents[1]
WIDGET = "application/vnd.jupyter.widget-view+json"
# The front end's part, headless: say the widget's size (as a browser does once it shows it), ask
# it for a frame, let the kernel's loop finish the frame's read-back, then take the widget's
# snapshot of the frame it sent.
FRONT_END = [
    'viewer.canvas.handle_event({"event_type": "resize", "width": 320, "height": 180, "pixel_ratio": 1.0})\n'
    'still = wgpu_ocean.apply_overrides(wgpu_ocean.load_scene("default"), ["water.animate=false"])\n'
    'viewer.show_scene(still)\nviewer.canvas.get_frame()',
    "import asyncio\nfor _ in range(100):\n    if viewer.canvas.snapshot().data.shape[0] > 1:\n        break\n"
    "    await asyncio.sleep(0.1)\nsnap = viewer.canvas.snapshot().data\n"
    "print(snap.shape, int(abs(snap[..., :3].astype(int) - wgpu_ocean.render_array(still, (320, 180))).max()))",
]


@pytest.fixture(scope="module")
def executed():
    notebook = nbformat.read(ROOT / "docs" / "notebook.ipynb", as_version=4)
    notebook.cells += [nbformat.v4.new_code_cell(code) for code in FRONT_END]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    client = NotebookClient(notebook, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}})
    client.execute(env=env)  # the kernel's environment: it imports this checkout
    return notebook


def outputs(notebook, source_start: str):
    cell = next(c for c in notebook.cells if c.cell_type == "code" and c.source.startswith(source_start))
    return cell.outputs


def test_a_frame_shows_itself_as_the_rendered_png(executed):
    data = outputs(executed, "import wgpu_ocean")[0]["data"]
    shown = png_image(base64.b64decode(data["image/png"]))
    assert np.array_equal(shown, wgpu_ocean.render_array("calm", size=(320, 180)))


def test_the_live_view_is_a_widget_drawing_the_renderers_frames(executed):
    assert WIDGET in outputs(executed, "from wgpu_ocean.viewer import notebook")[0]["data"]
    printed = outputs(executed, "import asyncio")[0]["text"].split()
    assert printed[:3] == ["(180,", "320,", "4)"]
    assert int(printed[3]) <= 1  # 8-bit levels, as the window's screenshots against render


def test_a_slice_of_a_frame_is_an_array_not_a_picture():
    frame = wgpu_ocean.render_array("default", size=(16, 8))
    assert frame._repr_png_() is not None and frame[..., 0]._repr_png_() is None
