"""What the renderer can show: the frame, or one of its inputs (the debug views), declared once.

The CLI's ``--view`` choices, the viewer's render-mode list, the README and the WGSL all come from
:data:`VIEWS`: a *water* view is drawn by the composite pass, which shows the WGSL expression given
(of the ``WaterPixel`` ``w`` its layers filled) instead of the shaded water; a *target* view replaces
the frame by one of the frame's targets (passes/debug.py).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class View:
    name: str
    doc: str
    shows: str  # "frame", "water" (a quantity of the water, per pixel) or "target" (an intermediate target)
    wgsl: str = ""  # water views: the display colour shown, a vec3<f32> expression of w: WaterPixel
    target: str = ""  # target views: the name of the target shown


VIEWS = (
    View("final", "the frame", "frame"),
    View("reflection", "the local reflection target: the objects mirrored in the water, clipped above it", "target",
         target="local_reflection"),
    View("refraction", "the local refraction target: the objects' part under the water, squashed", "target",
         target="local_refraction"),
    View("depth", "the depth pre-pass as grey, 1 - distance / far (white near, black far or empty)", "target",
         target="scene_depth"),
    View("normals", "the water's world normal as colour, n * 0.5 + 0.5", "water", wgsl="(*w).n * 0.5 + 0.5"),
    View("fresnel", "the water's Fresnel factor as grey", "water", wgsl="vec3<f32>((*w).fresnel)"),
    View("alpha", "the water's soft-edge alpha as grey (0 at the shore, 1 in open water)", "water",
         wgsl="vec3<f32>((*w).alpha)"),
    View("foam", "the water's foam coverage as grey: whitecaps and shoreline foam (black: none)", "water",
         wgsl="vec3<f32>((*w).foam)"),
)
NAMES = tuple(v.name for v in VIEWS)
BY_NAME = {v.name: v for v in VIEWS}
WATER_VIEWS = tuple(v for v in VIEWS if v.shows == "water")
TARGET_VIEWS = tuple(v for v in VIEWS if v.shows == "target")


# The composite's Shading.view for a view that shows the shaded water (common.wgsl's VIEW_SHADED).
SHADED_ID = 0


def water_view_id(name: str) -> int:
    """The composite's id of a view (Shading.view): SHADED_ID shades the water, k shows WATER_VIEWS[k - 1]."""
    return next((i + 1 for i, v in enumerate(WATER_VIEWS) if v.name == name), SHADED_ID)


def wgsl_view_switch() -> str:
    """The composite's choice of what a water pixel shows, one case per water view."""
    cases = "\n".join(f"        case {i + 1}u: {{ return vec4<f32>({v.wgsl}, 1.0); }}  // {v.name}"
                      for i, v in enumerate(WATER_VIEWS))
    return f"    switch shading.view {{\n{cases}\n        default: {{ return vec4<f32>((*w).color, (*w).alpha); }}\n    }}"


def markdown() -> str:
    """The README's list of views."""
    return "\n".join(f"- `{v.name}`: {v.doc}" for v in VIEWS) + "\n"
