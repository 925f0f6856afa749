"""What a surface component declares, in one place (surface/__init__.py registers each in COMPONENTS).

``SurfaceComponent``
    ``name``            what ``water.surface`` calls it
    ``sections``        the scene sections whose every parameter acts on it alone (its parameters)
    ``model``           its GPU half, made once per renderer from the GPU context: the WGSL chunk
                        with its bindings declared once (``chunk``, ``bindings``), its resources,
                        and ``prepare`` (the frame's state, its float64 twin); see SurfaceModel
    ``twin``            ``twin(scene, camera) -> SurfaceState``: the float64 surface without a GPU
                        (an added component's: ``twin(scene, camera, beneath, component)``, its own
                        part over the state beneath now, ``component`` the beneath's, for its past)
    ``compute_passes``  its compute passes (passes.base.Pass classes): they join the frame's passes,
                        before every drawing pass, and their targets the registry (targets.py)
    ``time``            its time contract, one of TIME_CONTRACTS: ``"pure"``, any frame is a function
                        of the scene at its time alone (a frame drawn on any worker, in any order,
                        is the same)
    ``adds_to_beneath`` None for a surface ``water.surface`` picks; for a component added to whichever
                        surface lies beneath (surface/sum.py), ``adds_to_beneath(scene)``: whether
                        the scene turns it on. Its model's chunk defines ``NAME_height(xz, footprint)
                        -> vec3<f32>`` (NAME: its ``name``), the height it adds over the
                        horizontal position xz and its slopes d/dx, d/dz; its state ``height(xz)``,
                        the same in float64, and the bounds ``reach`` (largest |height|) and ``slope``
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ..camera import Camera

TIME_CONTRACTS = ("pure",)
# A camera whose render origin is the world's: a twin made for it takes and gives world positions.
WORLD_CAMERA = Camera((0.0, 0.0, 0.0), 0.0, 0.0, 60.0, 1.0, 0.1, 100.0)


@dataclass(frozen=True)
class SurfaceComponent:
    name: str
    sections: tuple[str, ...]
    model: Callable
    twin: Callable
    compute_passes: tuple = ()
    time: str = "pure"
    adds_to_beneath: Callable | None = None
