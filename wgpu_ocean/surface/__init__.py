"""What the water is: a surface model, asked by everything that needs the water's shape.

A model has two halves that must agree, a WGSL chunk for the GPU and a float64 twin for the CPU:

``SurfaceModel`` (one per renderer, owns its GPU resources)
    ``name``        what ``water.surface`` calls it
    ``chunk``       the WGSL file defining ``surface_position(rest_xz) -> vec3<f32>`` (camera-relative
                    displaced point of a rest position) and ``surface_normal(rest_xz, footprint)`` (unit
                    upward normal, detail finer than ``footprint`` world units faded out)
    ``bindings``    what the chunk reads (bindings.Bindings); a pass that includes the chunk adds them
    ``prepare(scene, camera) -> SurfaceState``  once per frame, float64 in
    ``upload(state)``                           writes the frame's uniforms
    ``resources()``                             the bound objects by binding name
    ``constants(state)``                        the chunk's pipeline constants (``override``)

``SurfaceState`` (one per frame: the float64 twin, relative to the camera's render origin)
    ``positions(rest_xz)``, ``height_above(xz)``, ``vertical`` and ``horizontal`` bounds (how far the
    surface reaches from y = 0 and sideways from its rest position)

The projected grid's slab, ``Renderer.eye_under_water``, the read-back tests and the bench's
geometric error all go through these, never through a wave type, so a second model (the FFT
spectrum) plugs in as one module and one WGSL file.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class SurfaceState(Protocol):
    vertical: float
    horizontal: float

    def positions(self, rest_xz: np.ndarray) -> np.ndarray: ...

    def height_above(self, xz: np.ndarray, iterations: int = 40) -> np.ndarray: ...


class SurfaceModel(Protocol):
    name: str
    chunk: str

    def prepare(self, scene, camera) -> SurfaceState: ...

    def upload(self, state: SurfaceState) -> None: ...

    def resources(self) -> dict: ...

    def constants(self, state: SurfaceState) -> dict: ...


def twin(scene, camera) -> SurfaceState:
    """The float64 surface of ``scene`` for ``camera``, without a GPU (tests, the bench, queries)."""
    from .gerstner import GerstnerState

    return GerstnerState(scene, camera)
