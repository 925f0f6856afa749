"""Layer costs (``--layers``): the composite timed with each of its water layers left out in turn.

Every configuration renders one frame of each in turn, at the same animated time, so a shared
machine's changing load falls on all alike; the composite's program for each set of layers is
built once (passes/composite.py keys it by the layers) and kept.
"""

from __future__ import annotations

import numpy as np

from .harness import animated_frames, render_frame

ALL = "all layers"


def layer_costs(renderer, scene, frames: int, warmup: int) -> dict[str, float]:
    """Median composite ms (GPU where timed, else the frame's CPU ms) with every layer, and with
    each one left out: {"all layers": ms, "without NAME": ms, ...}."""
    composite = renderer.pass_named("composite")
    full = composite.layers
    configs = {ALL: full, **{f"without {layer.name}": tuple(x for x in full if x is not layer) for layer in full}}
    ms = {name: [] for name in configs}
    try:
        for timed, frame_scene in animated_frames(scene, frames, warmup, "--layers"):
            for name, layers in configs.items():
                composite.layers = layers
                cpu_ms, passes = render_frame(renderer, frame_scene)
                if timed:
                    ms[name].append(passes.get("composite", cpu_ms))
    finally:
        composite.layers = full
    return {name: float(np.median(values)) for name, values in ms.items()}


def print_layer_costs(costs: dict[str, float]) -> None:
    print("| composite | ms (median) | saved against all layers |")
    print("| --- | --- | --- |")
    for name, value in costs.items():
        saved = "" if name == ALL else f"{costs[ALL] - value:.1f}"
        print(f"| {name} | {value:.1f} | {saved} |")
