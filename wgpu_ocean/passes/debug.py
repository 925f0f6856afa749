"""Debug views that replace the frame by one intermediate target, full screen.

Reads: the local reflection target (``reflection``), the local refraction target
(``refraction``) or the depth pre-pass (``depth``); the 1x1 stand-in when that pass was
skipped, so the view then shows nothing (black). Writes: the colour target (for the two colour
views its alpha is the target's coverage). Runs: instead of the main pass, when
``Renderer.view_mode`` is one of these. A separate pass because it draws none of the scene.

The other views (``normals``, ``fresnel``, ``alpha``) are the main pass with the water showing that
quantity (Water.view in wgsl/common.wgsl), so they need no pass of their own.
"""

from __future__ import annotations

from ..shaders import load_wgsl

NAME = "debug"
VIEWS = ("reflection", "refraction", "depth")


class DebugView:
    def __init__(self, device, color_format, frame_buffer, nothing_color, nothing_depth):
        module = device.create_shader_module(code=load_wgsl("debug.wgsl"))
        self.device = device
        self.frame_buffer = frame_buffer
        self.nothing = (nothing_color, nothing_depth)
        self.layout = device.create_bind_group_layout(entries=[
            {"binding": 0, "visibility": "FRAGMENT", "buffer": {"type": "uniform"}},
            {"binding": 1, "visibility": "FRAGMENT", "texture": {"sample_type": "unfilterable-float"}},
            {"binding": 2, "visibility": "FRAGMENT", "texture": {"sample_type": "depth"}},
        ])
        layout = device.create_pipeline_layout(bind_group_layouts=[self.layout])
        self.pipelines = {
            entry: device.create_render_pipeline(
                label=f"debug {entry}", layout=layout,
                vertex={"module": module, "entry_point": "vs_main"},
                fragment={"module": module, "entry_point": entry, "targets": [{"format": color_format}]},
                primitive={"topology": "triangle-list"},
            )
            for entry in ("fs_color", "fs_depth")
        }
        self.groups = {}

    def forget_targets(self) -> None:
        """Drop bind groups naming targets that Renderer.resize replaced."""
        self.groups = {}

    def _group(self, color, depth):
        key = (id(color), id(depth))
        if key not in self.groups:
            self.groups[key] = (self.device.create_bind_group(layout=self.layout, entries=[
                {"binding": 0, "resource": {"buffer": self.frame_buffer}},
                {"binding": 1, "resource": color},
                {"binding": 2, "resource": depth},
            ]), color, depth)
        return self.groups[key][0]

    def record(self, encoder, view: str, source, color_view, timer) -> None:
        """Show ``source`` (the view of the target ``view`` names) in ``color_view``."""
        color, depth = self.nothing
        if view == "depth":
            depth = source
        else:
            color = source
        rpass = encoder.begin_render_pass(
            color_attachments=[{"view": color_view, "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 1)}],
            timestamp_writes=timer.writes(NAME),
        )
        rpass.set_pipeline(self.pipelines["fs_depth" if view == "depth" else "fs_color"])
        rpass.set_bind_group(0, self._group(color, depth))
        rpass.draw(3)
        rpass.end()
