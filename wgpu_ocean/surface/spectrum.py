"""The FFT spectrum sea as a surface model: JONSWAP wind sea and swell in 1-4 cascades (spectrum/).

GPU half: ``spectrum_surface.wgsl`` (the chunk), the displacement, derivatives and foam texture
arrays and their sampler, which the spectrum_fft pass (spectrum_pass.py) keeps at the frame's
time, and the ``SpectrumSurface`` uniform block (each patch's uv offset at the render origin,
reduced in float64). CPU half: :class:`SpectrumState`, the same sea in float64 by the exact Fourier
sum of its modes (spectrum.SpectrumModel), camera-relative as the renderer works. The GPU samples
the FFT's grid bilinearly, so the two differ by that interpolation (the spectrum bench's
"sampling" error, millimetres at N = 256), not by float32: both reduce every phase exactly
(integer ticks, see spectrum/cascades.py).

Only the leading cascades a pixel can show at the frame's camera are drawn and updated
(spectrum/visibility.py); the state holds just those, so the twin is the sea that is drawn.
"""

from __future__ import annotations

import math

import numpy as np

from ..bindings import Bindings, sampler, texture, uniform
from ..camera import Camera
from ..shaders import struct_dtype
from ..spectrum.foam import Foam
from ..spectrum.model import STATISTICAL_REACH, LiveModes, SpectrumModel, field_spectra, model_for, surface_normals
from ..spectrum.visibility import visible_cascades
from .component import SurfaceComponent
from .spectrum_fft import SpectrumFFT
from .spectrum_pass import SpectrumPass

CHUNK = "spectrum_surface.wgsl"
BINDINGS = Bindings(uniform("spectrum", "SpectrumSurface"), texture("spectrum_displacement_texture", "2d-array"),
                    texture("spectrum_derivatives_texture", "2d-array"), texture("spectrum_foam_texture", "2d-array"),
                    sampler("spectrum_sampler"))
# Fixed-point steps from a horizontal position back to its rest position (rest_under).
REST_ITERATIONS = 12


def surface_uniforms(model: SpectrumModel, origin_xz=(0.0, 0.0)) -> np.ndarray:
    """The SpectrumSurface block of ``model``'s cascades for camera-relative positions around world ``origin_xz``.

    Per cascade (1 / L, uv offset, texels per m); the offset is the origin modulo the patch,
    reduced in float64, plus half a texel (texel centres sit at (i + 0.5) / N); and the bound
    waves' term (spectrum/bound.py).
    """
    block = np.zeros((), dtype=struct_dtype("SpectrumSurface", CHUNK))
    n = model.params.resolution
    for c in model.cascades:
        offset = [math.fmod(o, c.length) / c.length + 0.5 / n for o in origin_xz]
        block["cascades"][c.index] = (1.0 / c.length, offset[0], offset[1], n / c.length)
    block["bound"] = model.bound_waves().uniform()
    return block


def _sinc(x: np.ndarray) -> np.ndarray:
    """sin(x) / x, 1 at 0: the mean of e^{i k x} over x in [-a, a] is sinc(k a)."""
    return np.sinc(x / math.pi)


class SpectrumState:
    """The float64 sea of ``scene`` at its time, relative to the render origin of ``camera``, as
    drawn: ``model`` holds the cascades the frame draws."""

    def __init__(self, scene, camera: Camera, model: SpectrumModel):
        self.scene, self.origin, self.model = scene, camera.origin, model
        self.t = scene.time
        self.cascade_count = len(model.cascades)
        self.vertical, self.horizontal = model.bounds()
        self.height_range = model.height_range()
        self.height_slope = model.height_slope_reach()
        self.horizontal_gain = model.params.choppiness * model.gradient_reach()

    def _world(self, rest_xz) -> np.ndarray:
        return np.atleast_2d(np.asarray(rest_xz, dtype=np.float64)) + self.origin[[0, 2]]

    def fields(self, rest_xz) -> np.ndarray:
        """(N, 8) fields (spectrum.FIELDS) at camera-relative rest positions."""
        return self.model.fields_at(self._world(rest_xz), self.t)

    def positions(self, rest_xz) -> np.ndarray:
        """Camera-relative displaced points (N, 3) of camera-relative rest positions (N, 2)."""
        rest = np.atleast_2d(np.asarray(rest_xz, dtype=np.float64))
        d = self.model.displacement_at(self._world(rest), self.t)
        return np.stack([rest[:, 0] + d[:, 0], d[:, 1], rest[:, 1] + d[:, 2]], axis=1)

    def rest_under(self, xz, start=None, iterations: int = REST_ITERATIONS) -> np.ndarray:
        """The rest positions whose displaced points lie over camera-relative xz (N, 2): the sideways
        shift inverted by fixed point from ``start`` (else xz; unique while horizontal_gain < 1,
        where crests do not fold)."""
        xz = np.atleast_2d(np.asarray(xz, dtype=np.float64))
        rest = xz.copy() if start is None else np.array(start, dtype=np.float64)
        if self.model.params.choppiness == 0.0:
            return rest
        for _ in range(iterations):
            d = self.model.displacement_at(self._world(rest), self.t)
            rest = xz - d[:, [0, 2]]
        return rest

    def height_above(self, xz, iterations: int = REST_ITERATIONS) -> np.ndarray:
        """Surface height over camera-relative horizontal positions xz (N, 2)."""
        return self.positions(self.rest_under(xz, iterations=iterations))[:, 1]

    def normals(self, rest_xz) -> np.ndarray:
        """Upward unit normals (N, 3) at camera-relative rest positions, exact."""
        return surface_normals(self.fields(rest_xz))

    def uniforms(self) -> np.ndarray:
        """The SpectrumSurface block: each patch's uv offset at the render origin."""
        return surface_uniforms(self.model, (self.origin[0], self.origin[2]))

    def footprint_fields(self, rest_xz, half_size, transfer=None) -> np.ndarray:
        """(8,) the fields (spectrum.FIELDS) averaged over the rectangle ``rest_xz`` +- ``half_size``
        (camera-relative rest positions), each oscillation e^{i nu t} of the sea multiplied by
        ``transfer(nu)`` first (None: as it is). Every mode is two oscillations:
        h0 e^{-i w t} and conj(h0(-k)) e^{i w t}.

        A floating object asks this every frame, so what does not depend on it is made once: each
        cascade's fields as one (8, modes) matrix (a field is a fixed multiple of h per mode), its
        distinct frequencies (the transfer is evaluated on those, not on every mode) and, per
        frame, the modes' two parts at its time; the bound waves (a product of fields, not a sum of
        oscillations) are added to the result. Per object: one matrix-vector product a cascade
        (about 90 ms an object was eight full field arrays, two transfers and two sincs per mode)."""
        world = self._world(rest_xz)[0]
        step = 2.0 * math.pi / self.model.params.loop_period
        chop = self.model.params.choppiness
        out = np.zeros(8)
        for modes, (matrix, omegas, of_mode), (backward, forward) in zip(
                self.model.live_modes(), self.model.per_cascade(f"footprint sums {chop!r}", lambda c: _footprint_sums(c, chop)),
                self._parts()):
            # The mean of e^{i k.x} over the rectangle: its value at the centre times the sincs.
            at = (modes.waves(world[None])[0] * _sinc(modes.axis * half_size[0])[modes.column]
                  * _sinc(modes.axis * half_size[1])[modes.row])
            if transfer is not None:
                backward = backward * transfer(-omegas * step)[of_mode]
                forward = forward * transfer(omegas * step)[of_mode]
            # numpy's own loop, not BLAS: OpenBLAS's threads spinning after the product run against
            # lavapipe's (the breeze's frame with its buoy took twice as long; see model.FEW_POINTS).
            out += np.einsum("fm,m->f", matrix, (backward + forward) * at).real
        # The bound waves of the averaged, transferred sea, as the chunk adds them to filtered samples.
        return self.model.bound_waves().add_to(out[None])[0]

    def _parts(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each cascade's two travelling parts at this state's time (made once for all its objects)."""
        if "_parts_at_t" not in self.__dict__:
            ticks = self.model.tick(self.t)
            self._parts_at_t = [modes.parts(ticks) for modes in self.model.live_modes()]
        return self._parts_at_t


def _footprint_sums(cascade, choppiness: float):
    """(fields matrix (8, modes), distinct frequency indices, each mode's index into them) of a cascade."""
    modes = LiveModes.of(cascade)
    matrix = np.stack(field_spectra(modes.kx, modes.kz, np.ones(modes.kx.shape, dtype=complex), choppiness))
    omegas, of_mode = np.unique(modes.frequency_index, return_inverse=True)
    return matrix, omegas.astype(np.float64), of_mode


def chunk_resources(fft: SpectrumFFT, uniforms) -> dict:
    """What the chunk's BINDINGS bind, by name: the ``uniforms`` buffer (a SpectrumSurface block) and ``fft``'s textures."""
    return {"spectrum": uniforms, "spectrum_displacement_texture": fft.displacement_view,
            "spectrum_derivatives_texture": fft.derivatives_view, "spectrum_foam_texture": fft.foam_view,
            "spectrum_sampler": fft.sampler}


class SpectrumSurface:
    """The GPU half: the FFT (made on first use) and the uniform buffer the chunk reads."""

    name = "spectrum"
    chunk = CHUNK
    chunk_defines: dict = {}  # its chunk fills no placeholders of its own
    bindings = BINDINGS
    has_whitecaps = True

    def __init__(self, ctx):
        self.device = ctx.device
        self._fft: SpectrumFFT | None = None
        self.buffer = None
        # False: every cascade is drawn and updated whatever the camera (the bench's saving off).
        self.skip_invisible = True

    @property
    def fft(self) -> SpectrumFFT:
        if self._fft is None:
            import wgpu

            self._fft = SpectrumFFT(self.device, own_textures=False)  # the registry's targets (spectrum_pass.py)
            self.buffer = self.device.create_buffer(size=struct_dtype("SpectrumSurface", CHUNK).itemsize,
                                                    usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        return self._fft

    def prepare(self, scene, camera: Camera, pixel_angle: float | None = None) -> SpectrumState:
        """The frame's state, on the CPU alone (the sea of model_for, which upload gives the FFT);
        ``pixel_angle`` (radians a pixel spans): drop the cascades it cannot show (None:
        draw them all)."""
        model = model_for(scene.spectrum)
        count = len(model.cascades)
        if pixel_angle is not None and self.skip_invisible:
            count = visible_cascades(model, camera, pixel_angle)
        return SpectrumState(scene, camera, model.view(count, scene.spectrum.choppiness))

    def foam(self, state: SpectrumState) -> Foam | None:
        """The whitecaps to make this frame (None: none to draw)."""
        scene = state.scene
        return Foam.of(scene.foam, state.model) if scene.foam.whitecaps > 0.0 else None

    def record(self, encoder, state: SpectrumState, timer=None, textures: dict | None = None) -> bool:
        """The FFT's update for this frame into ``textures`` (the registry's, by spectrum_fft.TEXTURES key)."""
        return self.fft.record(encoder, state.scene.spectrum, state.t, timer, state.cascade_count, self.foam(state),
                               textures)

    def upload(self, state: SpectrumState) -> None:
        """The frame's uploads: h0 where a parameter but the choppiness changed, and the uniforms."""
        params = state.scene.spectrum
        self.fft.update(params, model_for(params))
        self.device.queue.write_buffer(self.buffer, 0, state.uniforms().tobytes())

    def resources(self) -> dict:
        return chunk_resources(self.fft, self.buffer)

    def constants(self, state: SpectrumState) -> dict:
        foam = self.foam(state)
        breaking = foam.breaking.cascade if foam is not None and foam.breaking.cascade is not None else 0
        return {"spectrum_cascades": state.cascade_count, "spectrum_foam_cascade": breaking}


def spectrum_twin(scene, camera: Camera) -> SpectrumState:
    """The float64 sea of ``scene`` without a GPU: every cascade (the renderer's leaves out those no pixel shows)."""
    return SpectrumState(scene, camera, model_for(scene.spectrum))


COMPONENT = SurfaceComponent(SpectrumSurface.name, sections=("spectrum",), model=SpectrumSurface, twin=spectrum_twin,
                             compute_passes=(SpectrumPass,))
