"""A surface with components added on top: the sea beneath (``water.surface``) plus each added
component the scene turns on (surface/component.py: ``adds_to_beneath``), each a height over the
horizontal position of the surface beneath.

GPU: ``surface_sum.wgsl`` includes the beneath's chunk with its contract's names renamed
(``base_surface_*``), then each added chunk, and defines the contract's functions from them; its
bindings and resources are the parts' together, its pipeline constants too. CPU:
:class:`SummedState`, the same sum in float64. A scene that turns no component on draws the sea
beneath as it is (its own chunk, its own programs): nothing added costs nothing.
"""

from __future__ import annotations

import numpy as np

from ..bindings import Bindings

CHUNK = "surface_sum.wgsl"


class SummedState:
    """The float64 sum: ``beneath`` (its SurfaceState) and ``added`` ({name: its state}), with the
    bounds of the two together. Floating objects ride the sea beneath (footprint_fields is its):
    the added components' sources are they, and their own heights do not move them."""

    def __init__(self, beneath, added: dict):
        self.beneath, self.added = beneath, added
        reach = sum(state.reach for state in added.values())
        self.vertical = beneath.vertical + reach
        self.horizontal = beneath.horizontal
        self.horizontal_gain = beneath.horizontal_gain
        low, high = beneath.height_range
        self.height_range = (low - reach, high + reach)
        # d(height)/d(rest): an added slope reaches it through the beneath's horizontal Jacobian.
        self.height_slope = beneath.height_slope + (1.0 + beneath.horizontal_gain) * sum(
            state.slope for state in added.values())

    def added_height(self, xz) -> tuple[np.ndarray, np.ndarray]:
        """(heights (N,), slopes (N, 2)) of the added components over horizontal positions xz."""
        heights, slopes = zip(*(state.height(xz) for state in self.added.values()))
        return sum(heights), sum(slopes)

    def positions(self, rest_xz) -> np.ndarray:
        p = self.beneath.positions(rest_xz)
        p[:, 1] += self.added_height(p[:, [0, 2]])[0]
        return p

    def normals(self, rest_xz) -> np.ndarray:
        """The beneath's normal n tilted by the added slope s: n - n_y (s_x, 0, s_z), normalised."""
        n = self.beneath.normals(rest_xz)
        slope = self.added_height(self.beneath.positions(rest_xz)[:, [0, 2]])[1]
        n = n - n[:, 1:2] * np.column_stack([slope[:, 0], np.zeros(len(n)), slope[:, 1]])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    def rest_under(self, xz, start=None, iterations: int = 40) -> np.ndarray:
        return self.beneath.rest_under(xz, start, iterations)  # the added heights move nothing sideways

    def height_above(self, xz, iterations: int = 40) -> np.ndarray:
        return self.positions(self.rest_under(xz, iterations=iterations))[:, 1]

    def footprint_fields(self, rest_xz, half_size, transfer=None) -> np.ndarray:
        return self.beneath.footprint_fields(rest_xz, half_size, transfer)

    def uniforms(self) -> np.ndarray:
        """The fields of the parts' blocks together, by name (each part's model uploads its own block)."""
        blocks = [self.beneath.uniforms(), *(state.uniforms() for state in self.added.values())]
        out = np.zeros((), dtype=[(name, block.dtype[name]) for block in blocks for name in block.dtype.names])
        for block in blocks:
            for name in block.dtype.names:
                out[name] = block[name]
        return out


class SummedSurface:
    """The GPU half of a sum: the beneath's model and the added ones', one chunk."""

    chunk = CHUNK

    def __init__(self, beneath, component, added: dict):
        """``beneath``: its model, ``component``: its SurfaceComponent; ``added``: {name: model}."""
        self.beneath, self.component, self.added = beneath, component, added
        self.name = "+".join((beneath.name, *added))
        self.bindings = Bindings(beneath.bindings, *(m.bindings for m in added.values()))
        self.has_whitecaps = beneath.has_whitecaps
        self.chunk_defines = {
            **beneath.chunk_defines, "BASE_CHUNK": beneath.chunk,
            "ADDED_INCLUDES": "\n".join(f'#include "{m.chunk}"' for m in added.values()),
            "ADDED_HEIGHTS": " + ".join(f"{name}_height(xz, footprint)" for name in added)}

    def parts(self, state: SummedState) -> dict:
        """{name: (model, state)} of the sum's components, the beneath's under its own name."""
        return {self.beneath.name: (self.beneath, state.beneath),
                **{name: (model, state.added[name]) for name, model in self.added.items()}}

    def prepare(self, scene, camera, pixel_angle: float | None = None) -> SummedState:
        beneath = self.beneath.prepare(scene, camera, pixel_angle)
        return SummedState(beneath, {name: m.prepare(scene, camera, beneath, self.component)
                                     for name, m in self.added.items()})

    def upload(self, state: SummedState) -> None:
        for model, part in self.parts(state).values():
            model.upload(part)

    def resources(self) -> dict:
        return {k: v for m in (self.beneath, *self.added.values()) for k, v in m.resources().items()}

    def constants(self, state: SummedState) -> dict:
        return {k: v for model, part in self.parts(state).values() for k, v in model.constants(part).items()}


def surface_part(frame, name: str):
    """(model, state) of the component ``name`` in ``frame``'s surface, or None where it has no part
    in it (a compute pass asks for its own component's)."""
    model, state = frame.surface_model, frame.surface
    if model.name == name:
        return model, state
    return model.parts(state).get(name) if isinstance(model, SummedSurface) else None
