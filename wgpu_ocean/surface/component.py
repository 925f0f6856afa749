"""What a surface component declares, in one place (surface/__init__.py registers each in COMPONENTS).

``SurfaceComponent``
    ``name``            what ``water.surface`` calls it
    ``sections``        the scene sections whose every parameter acts on it alone (its parameters)
    ``model``           its GPU half, made once per renderer from the GPU context: the WGSL chunk
                        with its bindings declared once (``chunk``, ``bindings``), its resources,
                        and ``prepare`` (the frame's state, its float64 twin); see SurfaceModel
    ``twin``            ``twin(scene, camera) -> SurfaceState``: the float64 surface without a GPU
    ``compute_passes``  its compute passes (passes.base.Pass classes): they join the frame's passes,
                        before every drawing pass, and their targets the registry (targets.py)
    ``time``            its time contract, one of TIME_CONTRACTS: ``"pure"``, any frame is a function
                        of the scene at its time alone (a frame drawn on any worker, in any order,
                        is the same)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

TIME_CONTRACTS = ("pure",)


@dataclass(frozen=True)
class SurfaceComponent:
    name: str
    sections: tuple[str, ...]
    model: Callable
    twin: Callable
    compute_passes: tuple = ()
    time: str = "pure"
