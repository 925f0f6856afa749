"""What the water is: a surface model, asked by everything that needs the water's shape.

A model has two halves that must agree, a WGSL chunk for the GPU and a float64 twin for the CPU:

``SurfaceModel`` (one per renderer, owns its GPU resources)
    ``name``        what ``water.surface`` calls it
    ``chunk``       the WGSL file defining ``surface_position(rest_xz) -> vec3<f32>`` (camera-relative
                    displaced point of a rest position), ``surface_normal(rest_xz, footprint)`` (unit
                    upward normal, detail finer than ``footprint`` world units faded out) and
                    ``surface_probe(rest_xz) -> SurfaceProbe`` (the point and its exact tangents
                    d/d(rest x), d/d(rest z), common.wgsl: what the per-pixel solve's Newton steps need)
    ``bindings``    what the chunk reads (bindings.Bindings); a pass that includes the chunk adds them
    ``prepare(scene, camera) -> SurfaceState``  once per frame, float64 in
    ``upload(state)``                           writes the frame's uniforms
    ``resources()``                             the bound objects by binding name
    ``constants(state)``                        the chunk's pipeline constants (``override``)

``SurfaceState`` (one per frame: the float64 twin, relative to the camera's render origin)
    ``positions(rest_xz)``, ``height_above(xz)``, ``normals(rest_xz)`` (unit, exact), ``rest_under(xz)``
    (the rest position whose displaced point lies over xz), ``uniforms()`` (the chunk's block), and bounds:
    ``vertical`` and ``horizontal`` (how far the surface reaches from y = 0 and sideways from its rest
    position: the projected grid's slab), ``height_range`` (lowest, highest point), ``height_slope``
    (max |dh/dx| over rest positions along any direction) and ``horizontal_gain`` (max |dD/dx| of the
    sideways shift, < 1 unless crests loop): the per-pixel solve's (wgsl/ray_surface.wgsl, through
    Frame.surface_bounds) and the float64 first crossings' (reference.py)

The projected grid's slab, the per-pixel solve, ``Renderer.eye_under_water``, the read-back tests and the bench's
geometric error all go through these, never through a wave type, so a second model (the FFT
spectrum) plugs in as one module and one WGSL file.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class SurfaceState(Protocol):
    vertical: float
    horizontal: float
    height_range: tuple[float, float]
    height_slope: float
    horizontal_gain: float

    def positions(self, rest_xz: np.ndarray) -> np.ndarray: ...

    def normals(self, rest_xz: np.ndarray) -> np.ndarray: ...

    def rest_under(self, xz: np.ndarray, start: np.ndarray | None = None, iterations: int = 40) -> np.ndarray: ...

    def uniforms(self) -> np.ndarray: ...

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
