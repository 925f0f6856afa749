"""The viewer's ImGui panel, generated from the parameter model: the parameters that act on the
scene's surface model, each labelled from its doc (the whole doc, range and default in its tooltip),
the shipped scenes and a reset, the render mode and wireframe, the FPS and frame-time plots, and
the save buttons. Its title bar's arrow folds it to one line; F1 hides it."""

from __future__ import annotations

import re

import numpy as np

from ..params import MAX_WAVES, load_scene, param_specs, shipped_scenes, surface_of

PLOT_SECONDS = 5.0
# The doc's first clause: up to the first "; ", ": ", ", " or " (".
_CLAUSE = re.compile(r"; |: |, | \(")


def label_of(key: str, doc: str) -> str:
    """A widget's label: the field's name in words and, where the doc opens with a unit or a symbol
    (one word: "hours", "degrees", "U10"), that word: "time of day (hours)". The whole doc, range and
    default are the widget's tooltip; a longer label would squeeze the widgets."""
    name = key.rsplit(".", 1)[-1].replace("_", " ")
    clause = _CLAUSE.split(doc, maxsplit=1)[0]
    return name if " " in clause else f"{name} ({clause})"


def acts_on(spec, scene) -> bool:
    """Whether the parameter changes this scene's frame: not one of the other surface model's."""
    return surface_of(spec.key) in (None, scene.water.surface)


class Panel:
    """The ImGui panel: every parameter of ``param_specs`` plus the viewer's own controls, drawn
    into the window of ``viewer`` (a window.Viewer, which makes its panel)."""

    WIDTH = 340

    def __init__(self, viewer):
        from imgui_bundle import imgui
        from wgpu.utils.imgui import ImguiRenderer

        self.imgui = imgui
        self.viewer = viewer
        self.gui = ImguiRenderer(viewer.device, viewer.canvas, render_target_format=viewer.surface_format)
        self.gui.set_gui(self.build)
        self.include_panel = False
        self.picked = 0  # the scene picker's entry; 0: none picked since the start or the last reset
        self.imgui.get_io().set_ini_filename("")

    def render(self) -> None:
        self.gui.render()

    def build(self) -> None:
        imgui, viewer = self.imgui, self.viewer
        height = viewer.canvas.get_logical_size()[1]
        imgui.set_next_window_pos(imgui.ImVec2(0, 0), imgui.Cond_.first_use_ever)
        imgui.set_next_window_size(imgui.ImVec2(self.WIDTH, min(height, 700)), imgui.Cond_.first_use_ever)
        imgui.begin("wgpu-ocean (F1 hides)")
        imgui.push_item_width(imgui.get_window_width() * 0.45)
        self._frame_times()
        self._scenes()
        self._actions()
        self._render_mode()
        self._parameters()
        imgui.pop_item_width()
        imgui.end()

    def _frame_times(self) -> None:
        imgui = self.imgui
        samples = self.viewer.frame_times
        fps = self.viewer.fps()
        if fps:
            imgui.text(f"{fps:.1f} FPS ({1000.0 / fps:.0f} ms a frame) at "
                       f"{self.viewer.renderer.width}x{self.viewer.renderer.height}")
        if not samples or not imgui.collapsing_header("frame time", 0):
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

    def _scenes(self) -> None:
        imgui, viewer = self.imgui, self.viewer
        names = list(shipped_scenes())
        changed, index = imgui.combo("scene##picker", self.picked, ["(pick a shipped scene)", *names])
        if changed and index > 0:
            self.picked = index
            viewer.show_scene(load_scene(names[index - 1]))
        imgui.set_item_tooltip("the shipped scenes (wgpu-ocean scenes); --scene NAME starts with one")
        imgui.same_line()
        if imgui.button("Reset"):
            self.picked = 0
            viewer.reset()
        imgui.set_item_tooltip("back to the scene the viewer started with, camera included")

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
        for spec in (s for s in param_specs(viewer.scene) if acts_on(s, viewer.scene)):
            parts = spec.key.split(".")
            section = parts[0] if len(parts) > 1 else "scene"
            group = ".".join(parts[:2]) if section in ("waves", "objects") else section
            if group != open_section:
                open_section = group
                visible = imgui.collapsing_header(group, 0)  # all folded: the panel opens small
                if visible and section == "waves":
                    self._wave_buttons(int(parts[1]))
            if visible:
                self._widget(spec)
        if (viewer.scene.water.surface == surface_of("waves") and len(viewer.scene.waves) < MAX_WAVES
                and imgui.button("Add wave")):
            viewer.add_wave()

    def _wave_buttons(self, index: int) -> None:
        if self.imgui.button(f"Remove wave {index}"):
            self.viewer.remove_wave(index)

    def _widget(self, spec) -> None:
        imgui, viewer = self.imgui, self.viewer
        value = viewer.scene
        for part in spec.key.split("."):
            value = value[int(part)] if part.isdigit() else getattr(value, part)
        label = f"{label_of(spec.key, spec.doc)}##{spec.key}"
        lo, hi = spec.lo, spec.hi
        if spec.choices:
            changed, index = imgui.combo(label, spec.choices.index(value), list(spec.choices))
            new = spec.choices[index]
        elif spec.type is bool:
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
        if spec.choices:
            range_text = " / ".join(spec.choices)
        elif lo is None and hi is None:
            range_text = "any"
        else:
            range_text = f"{'' if lo is None else f'{lo:g}'}..{'' if hi is None else f'{hi:g}'}"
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
