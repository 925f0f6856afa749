"""What the water is: a surface model, asked by everything that needs the water's shape.

A model has two halves that must agree, a WGSL chunk for the GPU and a float64 twin for the CPU.
Two models, chosen per scene by ``water.surface``: ``gerstner`` (gerstner.py, the original's
waves, bumps and bounce) and ``spectrum`` (spectrum.py, the FFT sea of the ``spectrum`` section).

``SurfaceModel`` (one per renderer, owns its GPU resources)
    ``name``        what ``water.surface`` calls it
    ``chunk``       the WGSL file defining, for camera-relative rest positions:
                    ``surface_position(rest_xz) -> vec3<f32>`` (the displaced point),
                    ``surface_normal(rest_xz, footprint)`` (unit upward normal, detail finer than
                    ``footprint`` world units faded out), ``surface_probe(rest_xz, footprint) -> SurfaceProbe``
                    (the point and its exact tangents d/d(rest x), d/d(rest z), common.wgsl:
                    what the per-pixel solve's Newton steps need; a model may leave out detail
                    finer than ``footprint``, the ray's footprint on the water there, so that a
                    pixel meets the surface it can show rather than a sub-pixel crest) and
                    ``surface_whitecaps(rest_xz, footprint) -> f32`` (foam coverage 0..1)
    ``bindings``    what the chunk reads (bindings.Bindings); a pass that includes the chunk adds them
    ``has_whitecaps``  whether surface_whitecaps can be above 0 (the whitecaps layer is compiled out if not)
    ``prepare(scene, camera, pixel_angle=None) -> SurfaceState``  once per frame, float64 in;
                    ``pixel_angle`` (radians a pixel spans) lets a model leave out detail no pixel shows
    ``upload(state)``                           writes the frame's uniforms
    ``resources()``                             the bound objects by binding name
    ``constants(state)``                        the chunk's pipeline constants (``override``): loop
                    counts and sizes never come from uniforms (lavapipe would recompile per draw)

``SurfaceState`` (one per frame: the float64 twin, relative to the camera's render origin)
    ``positions(rest_xz)``, ``normals(rest_xz)`` (unit, exact), ``rest_under(xz)`` (the rest
    position whose displaced point lies over xz), ``height_above(xz, iterations)``;
    bounds: ``vertical`` and ``horizontal`` (how far the surface reaches from y = 0 and sideways
    from its rest position), ``height_range`` (lo, hi), ``height_slope`` (max |dh/dx| along any
    direction) and ``horizontal_gain`` (max |dD/dx|, below 1 unless crests loop): the per-pixel
    solve's (wgsl/ray_surface.wgsl through Frame.surface_bounds) and the float64 first crossings'
    (reference.py);
    ``footprint_fields(rest_xz, half_size, transfer)``: the eight fields (spectrum.FIELDS)
    averaged over a rectangle, each oscillation e^{i nu t} they are made of multiplied by
    ``transfer(nu)`` first (floating.py: a floating object's response);
    ``uniforms()``: the model's block.

The projected grid's slab, the per-pixel solve, ``Renderer.eye_under_water``, floating objects, the read-back tests and
the bench's geometric error all go through these, never through a wave type.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from ..camera import Camera
from ..spectrum.model import model_for
from .gerstner import GerstnerState
from .spectrum import SpectrumState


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

    def footprint_fields(self, rest_xz, half_size, transfer=None) -> np.ndarray: ...


class SurfaceModel(Protocol):
    name: str
    chunk: str
    has_whitecaps: bool

    def prepare(self, scene, camera, pixel_angle: float | None = None) -> SurfaceState: ...

    def upload(self, state: SurfaceState) -> None: ...

    def resources(self) -> dict: ...

    def constants(self, state: SurfaceState) -> dict: ...


# A camera whose render origin is the world's: a twin made for it takes and gives world positions.
WORLD_CAMERA = Camera((0.0, 0.0, 0.0), 0.0, 0.0, 60.0, 1.0, 0.1, 100.0)


def twin(scene, camera: Camera = WORLD_CAMERA) -> SurfaceState:
    """The float64 surface of ``scene`` at its time for ``camera`` (by default in world
    coordinates), without a GPU: tests, the bench, wgpu_ocean.waves. Every cascade of a spectrum
    sea is in it (the renderer's leaves out those its pixels cannot show)."""
    if scene.water.surface == "spectrum":
        return SpectrumState(scene, camera, model_for(scene.spectrum))
    return GerstnerState(scene, camera)
