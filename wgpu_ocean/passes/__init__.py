"""The frame, as the list of passes it draws, in order (each module says what its pass reads and
writes, when it runs and why it is a pass of its own). The renderer builds one of each with the
shared resources (base.Shared), after the surface components' compute passes
(surface.COMPUTE_PASSES), and runs those the frame needs; adding a pass is a module, a WGSL file and
a line here.
"""

from .composite import CompositePass
from .cone import ConePass
from .debug import TargetViewPass
from .depth_prepass import DepthPrepass
from .local import LocalPass
from .main import MainPass
from .sky_cube import SkyCubePass

PASSES = (
    SkyCubePass,                              # sky_cube          when the sky or fog changed
    # The cone reads only the surface; drawn between main and the composite it added 6-8 ms to the
    # main pass on lavapipe (docs/performance.md, the solve started past the clear cone).
    ConePass,                                 # cone_distance     where each pixel solves: how far each tile is clear
    LocalPass.variant("reflection"),          # local_reflection  when an object rises above the water
    LocalPass.variant("refraction"),          # local_refraction  when an object reaches below it
    DepthPrepass,                             # scene_depth       when there are objects and the grid draws the water
    MainPass,                                 # colour, water_surface, depth: the objects (and the water grid)
    CompositePass,                            # colour: the water's layers and the sky, once per pixel
    TargetViewPass,                           # colour: a target instead of the frame (target views)
)


def passes_markdown(passes=PASSES) -> str:
    """The README's table of the frame: each pass, what it writes, when it runs."""
    rows = ["| pass | writes | runs |", "| --- | --- | --- |"]
    for p in passes:
        rows.append(f"| `{p.name}` | {', '.join(f'`{t.name}`' for t in p.writes) or '-'} | {p.runs} |")
    return "\n".join(rows) + "\n"


def layers_markdown() -> str:
    """The README's list of the composite's layers, in order."""
    from .composite import LAYERS

    return "\n".join(f"{i}. `{layer.name}`: {layer.doc}" for i, layer in enumerate(LAYERS, 1)) + "\n"
