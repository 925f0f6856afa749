"""What the water is: a surface component, asked by everything that needs the water's shape.

Every kind of surface is one :class:`SurfaceComponent` in :data:`COMPONENTS`, the one registry the
renderer, the frame's passes and the twin read: ``gerstner`` (gerstner.py, the original's waves,
bumps and bounce) and ``spectrum`` (spectrum.py, the FFT sea of the ``spectrum`` section), chosen
per scene by ``water.surface``, and ``ripples`` (ripples.py, rings from floating objects and the
camera), added to whichever lies beneath where the scene turns it on (sum.py: the sum's chunk and twin). A component declares, in its module: its parameters (the scene
sections that act on it alone; params.SURFACE_COMPONENTS holds them, since the scene's schema sits
below this package, and the registry checks the two agree), its GPU half (the model below: its WGSL
chunk with its bindings declared once, its resources), its compute passes (joining the frame's
passes before the drawing ones), its float64 twin and its time contract. Its two halves must agree:
the WGSL chunk for the GPU and the float64 twin for the CPU.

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
    ``chunk_defines``  the chunk's own placeholders' values (a sum's: the chunks it is made of)
    ``bindings``    what the chunk reads (bindings.Bindings); a pass that includes the chunk adds them
    ``has_whitecaps``  whether surface_whitecaps can be above 0 (the whitecaps layer is compiled out if not)
    ``prepare(scene, camera, pixel_angle=None) -> SurfaceState``  once per frame, float64 in, on
                    the CPU alone (the Frame is built from it without touching the GPU);
                    ``pixel_angle`` (radians a pixel spans) lets a model leave out detail no pixel shows
    ``upload(state)``                           the frame's uploads (its uniforms; the spectrum's h0
                    when a parameter changed it), from the renderer's record step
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
from ..params import ADDED_SURFACE_COMPONENTS, SURFACE_COMPONENTS
from . import gerstner, ripples, spectrum
from .component import TIME_CONTRACTS, WORLD_CAMERA, SurfaceComponent
from .sum import SummedState, SummedSurface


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
    chunk_defines: dict
    has_whitecaps: bool

    def prepare(self, scene, camera, pixel_angle: float | None = None) -> SurfaceState: ...

    def upload(self, state: SurfaceState) -> None: ...

    def resources(self) -> dict: ...

    def constants(self, state: SurfaceState) -> dict: ...


# The registry: every surface component by name; water.surface picks one of the bases, and the
# added ones lie on whichever it picks, where the scene turns them on.
COMPONENTS: dict[str, SurfaceComponent] = {c.name: c for c in (gerstner.COMPONENT, spectrum.COMPONENT, ripples.COMPONENT)}
ADDED = tuple(c.name for c in COMPONENTS.values() if c.adds_to_beneath is not None)
# The components' compute passes (passes.base.Pass), run before the frame's drawing passes.
COMPUTE_PASSES = tuple(p for c in COMPONENTS.values() for p in c.compute_passes)


def _check_registry() -> None:
    """ValueError naming what disagrees: the registry and the scene's declared components, a time
    contract, a compute pass that names another component."""
    for kind, declared_by, added in (("", SURFACE_COMPONENTS, False), ("added ", ADDED_SURFACE_COMPONENTS, True)):
        declared = {name: tuple(sections) for name, sections in declared_by.items()}
        registered = {c.name: c.sections for c in COMPONENTS.values() if (c.adds_to_beneath is not None) == added}
        if declared != registered:
            raise ValueError(f"{kind}surface components {registered} are not the scene's params."
                             f"{'ADDED_' if added else ''}SURFACE_COMPONENTS {declared}")
    for c in COMPONENTS.values():
        if c.time not in TIME_CONTRACTS:
            raise ValueError(f"surface component {c.name!r}: time contract {c.time!r} is not one of {', '.join(TIME_CONTRACTS)}")
        for p in c.compute_passes:
            if getattr(p, "component", None) != c.name:
                raise ValueError(f"compute pass {p.name!r} of surface component {c.name!r} says it is "
                                 f"{getattr(p, 'component', None)!r}'s (its component attribute)")


_check_registry()


def added_to(scene) -> tuple[str, ...]:
    """The added components ``scene`` turns on, in the registry's order."""
    return tuple(name for name in ADDED if COMPONENTS[name].adds_to_beneath(scene))


def surface_model(scene, models: dict) -> SurfaceModel:
    """The model drawing ``scene``'s water, from ``models`` (by name, each component's model): the
    one water.surface names, or the sum of it and the added components the scene turns on (made
    on first use and kept in ``models`` under its name)."""
    beneath, added = scene.water.surface, added_to(scene)
    if not added:
        return models[beneath]
    name = "+".join((beneath, *added))
    if name not in models:
        models[name] = SummedSurface(models[beneath], COMPONENTS[beneath], {n: models[n] for n in added})
    return models[name]


def twin(scene, camera: Camera = WORLD_CAMERA) -> SurfaceState:
    """The float64 surface of ``scene`` at its time for ``camera`` (by default in world
    coordinates), without a GPU: tests, the bench, wgpu_ocean.waves. Every cascade of a spectrum
    sea is in it (the renderer's leaves out those its pixels cannot show)."""
    component = COMPONENTS[scene.water.surface]
    beneath = component.twin(scene, camera)
    added = {name: COMPONENTS[name].twin(scene, camera, beneath, component) for name in added_to(scene)}
    return SummedState(beneath, added) if added else beneath
