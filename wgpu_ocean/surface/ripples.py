"""Ripples: ring waves that floating objects and the camera send over the sea beneath.

An added surface component (surface/sum.py adds its height to whichever surface lies beneath). A
source is something the water moves against: a floating object (its heave against the water
under its footprint, floating.py's oscillator) or the eye while the surface comes within
``ripples.camera_radius`` of it (a fixed post the waves run up and down). What it radiates is
narrow-band: waves of the one wavelength ``ripples.wavelength``, k = 2 pi / wavelength, whose
frequency is the capillary-gravity dispersion's (deep water; Lamb, Hydrodynamics, sec. 267),

    omega^2 = g k + (tension / density) k^3,   group velocity c_g = d omega / d k,

dying away by viscosity as exp(-2 nu k^2 t) (Lamb, sec. 348). Such a train's crests move at
omega / k and its envelope, what the source's motion wrote into it, at c_g. It is a sum of packets:
every Delta seconds (Delta a whole number of wave periods) each source emits one, of amplitude
``strength`` times its speed against the water then; the packet emitted at t_e is, at time t, with
age a = t - t_e and r the distance from where the source was (sqrt(d.d + core^2): smooth inside
the source's radius, ``core``),

    h = A(t_e) exp(-2 nu k^2 a) sqrt(core / r) exp(-(r - core - c_g a)^2 / (2 sigma^2)) cos(k r - omega t),

sigma = c_g Delta / 2 (at least a wavelength, so that a packet holds a carrier), so that
consecutive packets overlap into one train (Delta a whole number of periods: they agree in phase),
and 1 / sqrt(r) the ring's spreading. The youngest and oldest
packets are faded in and out over one Delta, so the sum moves smoothly as packets are born and die.

Time contract "pure": the sources' past motion comes from the sea beneath at the frame's time
alone: each oscillation e^{i nu t} of its footprint_fields shifted back by a is multiplied by
e^{-i nu a}, and the object's response by floating.transfer. A frame is the same on any worker in
any order. The eye is taken to have stood where it stands now (the resolved scene holds no past
camera), and floating objects ride the sea beneath, not its ripples (they are the ripples' sources).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import wgpu

from ..bindings import Bindings, uniform
from ..camera import Camera
from ..constants import GRAVITY
from ..floating import MIN_HALF_SIZE, WATER_DENSITY, natural_frequency, transfer
from ..meshes import GeometryCache, floating_footprint, obj_key
from ..params import ParamError
from ..shaders import struct_dtype
from .component import WORLD_CAMERA, SurfaceComponent

CHUNK = "ripples_surface.wgsl"
BINDINGS = Bindings(uniform("ripples", "Ripples"))
LAYOUT = struct_dtype("Ripples", CHUNK)
MAX_RINGS = LAYOUT["ring"].shape[0]  # the chunk's array length, declared there once
# The chunk leaves an envelope out past this many sigma from its radius (exp(-8): 3e-4 of a ring).
ENVELOPE_REACH = 4.0


def angular_frequency(k, tension: float):
    """omega (rad/s) of deep-water capillary-gravity waves of wavenumber k (tension in N/m)."""
    return np.sqrt(GRAVITY * k + tension / WATER_DENSITY * k ** 3)


def group_velocity(k, tension: float):
    """c_g = d omega / d k (m/s) of the dispersion above."""
    return (GRAVITY + 3.0 * tension / WATER_DENSITY * k * k) / (2.0 * angular_frequency(k, tension))


@dataclass(frozen=True)
class Source:
    """Something the water moves against, in world coordinates: a floating object's footprint
    ``centre`` +- ``half`` (its ``mass`` and ``damping``), or the eye at ``centre`` (``half`` 0,
    ``mass`` None) at height ``eye_height``, disturbing the water within ``core`` of it."""

    centre: tuple
    half: tuple
    core: float
    mass: float | None = None
    damping: float = 0.0
    eye_height: float = 0.0

    def at(self, sea) -> tuple[float, np.ndarray]:
        """(its vertical speed against the water, where it is (world xz)) over ``sea``, the
        SurfaceState beneath at some time (world coordinates)."""
        centre = np.array(self.centre)
        if self.mass is None:
            point = np.full(2, MIN_HALF_SIZE)
            height = sea.footprint_fields(centre, point)[1]
            rise = sea.footprint_fields(centre, point, lambda nu: 1j * nu)[1]
            return -rise * max(0.0, 1.0 - abs(self.eye_height - height) / self.core), centre
        half = np.maximum(np.abs(self.half), MIN_HALF_SIZE)
        omega_n = natural_frequency(self.mass, 4.0 * half[0] * half[1])
        speed = sea.footprint_fields(centre, half, lambda nu: (transfer(nu, omega_n, self.damping) - 1.0) * 1j * nu)[1]
        drift = sea.footprint_fields(centre, half, lambda nu: transfer(nu, omega_n, self.damping))[[0, 2]]
        return speed, centre + drift


def scene_sources(scene, camera: Camera, cache: GeometryCache, vertical: float) -> list[Source]:
    """The scene's sources: its floating objects, then the eye if it stands within
    ``ripples.camera_radius`` of the slab |y| <= ``vertical`` the sea beneath reaches."""
    sources = []
    for i, obj in enumerate(scene.objects):
        if obj.float:
            where = f"objects.{i}.path"
            centre, half = floating_footprint(obj_key(obj.path, bool(np.prod(obj.scale) < 0), where), obj, cache,
                                              np.zeros(3), where)
            sources.append(Source(tuple(centre), tuple(half), float(np.hypot(*half)), obj.mass, obj.damping))
    radius = scene.ripples.camera_radius
    if radius > 0.0 and abs(camera.position[1]) < vertical + radius:
        eye = camera.position
        sources.append(Source((eye[0], eye[2]), (0.0, 0.0), radius, eye_height=eye[1]))
    if len(sources) > MAX_RINGS:
        raise ParamError(f"ripples: {len(sources)} sources (floating objects and the eye): allowed at most {MAX_RINGS}")
    return sources


class History:
    """What each source did at each emission time, from the sea beneath at that time alone (so a
    value is the same whichever frame asks first): ``beneath.twin`` of the scene at t_e, in world
    coordinates. ``keep``: remember the last frame's values (the renderer's; a new emission every
    interval is then all a frame works out)."""

    def __init__(self, keep: bool = False):
        self.keep, self.values = keep, {}

    def of(self, scene, beneath, sources: list[Source], times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(speeds (S * E,), world centres (S * E, 2)) of ``sources`` at ``times`` (E,), source by source."""
        # The sea beneath is a function of the water section and its component's own sections.
        sea_key = repr((scene.water, *(getattr(scene, name) for name in beneath.sections)))
        values, seas = {}, {}
        for source in sources:
            for t in times:
                key = (sea_key, source, float(t))
                if key not in values:
                    values[key] = self.values.get(key)
                if values[key] is None:
                    if t not in seas:
                        seas[t] = beneath.twin(dataclasses.replace(scene, time=float(t)), WORLD_CAMERA)
                    values[key] = source.at(seas[t])
        if self.keep:
            self.values = values
        keys = [(sea_key, source, float(t)) for source in sources for t in times]
        return np.array([values[k][0] for k in keys]), np.array([values[k][1] for k in keys]).reshape(-1, 2)


class RippleState:
    """The rings at the scene's time over the sea beneath, camera-relative, float64: the packets'
    centres (N, 2), envelope radii, amplitudes and cores (N,). ``beneath``: the sea's state now
    (its bounds), ``component``: its SurfaceComponent (its twin, for the sources' past)."""

    def __init__(self, scene, camera: Camera, beneath, component, history: History | None = None,
                 cache: GeometryCache | None = None):
        ripples = scene.ripples
        self.k = 2.0 * math.pi / ripples.wavelength
        omega = float(angular_frequency(self.k, ripples.surface_tension))
        speed = float(group_velocity(self.k, ripples.surface_tension))
        self.phase = math.fmod(omega * scene.time, 2.0 * math.pi)
        sources = scene_sources(scene, camera, cache or GeometryCache(), beneath.vertical)
        per_source = MAX_RINGS // max(len(sources), 1)
        period = 2.0 * math.pi / omega
        self.interval = period * math.ceil(ripples.lifetime / (per_source * period))
        count = min(per_source, math.ceil(ripples.lifetime / self.interval))
        # Consecutive envelopes c_g Delta apart overlap into one train; at least a wavelength wide,
        # a packet holds a carrier (narrow-band: its envelope then moves at c_g).
        self.sigma = max(0.5 * speed * self.interval, ripples.wavelength)
        # The packets are born on the multiples of the interval and faded in and out over one.
        births = self.interval * (math.floor(scene.time / self.interval) - np.arange(count))
        ages = scene.time - births
        fade = np.clip(ages / self.interval, 0.0, 1.0) * np.clip(count - ages / self.interval, 0.0, 1.0)
        weights = ripples.strength * fade * np.exp(-2.0 * ripples.viscosity * self.k ** 2 * ages)
        speeds, centres = (history or History()).of(scene, component, sources, births)
        self.amplitudes = np.tile(weights, len(sources)) * speeds
        self.centres = centres - camera.origin[[0, 2]]
        self.cores = np.repeat([s.core for s in sources], count)
        self.radii = self.cores + speed * np.tile(ages, len(sources))
        bounds = [self._bounds(slice(i * count, (i + 1) * count)) for i in range(len(sources))]
        self.reach = sum(b[0] for b in bounds)
        self.slope = sum(b[1] for b in bounds)

    def _bounds(self, rings: slice) -> tuple[float, float]:
        """(largest |height|, largest |slope|) one source's rings can reach together: the sums of
        their envelopes' magnitudes (|cos| <= 1), taken along r on a grid an eighth of sigma fine
        (2 % added for what falls between its points)."""
        amplitudes, radii, core = np.abs(self.amplitudes[rings]), self.radii[rings], self.cores[rings][:1]
        if not len(amplitudes):
            return 0.0, 0.0
        r = np.arange(core[0], radii.max() + 8.0 * self.sigma, self.sigma / 8.0)[:, None]
        u = (r - radii) / self.sigma
        envelope = amplitudes * np.sqrt(core / r) * np.exp(-0.5 * u * u)
        slope = envelope * (0.5 / r + np.abs(u) / self.sigma + self.k)
        return 1.02 * float(envelope.sum(axis=1).max()), 1.02 * float(slope.sum(axis=1).max())

    @property
    def ring_count(self) -> int:
        return len(self.amplitudes)

    def height(self, xz) -> tuple[np.ndarray, np.ndarray]:
        """(heights (M,), slopes d/d(x, z) (M, 2)) of the rings over camera-relative xz (M, 2), exact."""
        xz = np.atleast_2d(np.asarray(xz, dtype=np.float64))
        d = xz[:, None, :] - self.centres[None]
        r = np.sqrt((d * d).sum(axis=-1) + self.cores ** 2)
        u = (r - self.radii) / self.sigma
        theta = self.k * r - self.phase
        h = self.amplitudes * np.sqrt(self.cores / r) * np.exp(-0.5 * u * u)
        dr = h * ((-0.5 / r - u / self.sigma) * np.cos(theta) - self.k * np.sin(theta))
        return (h * np.cos(theta)).sum(axis=1), (dr[..., None] * d / r[..., None]).sum(axis=1)

    def uniforms(self) -> np.ndarray:
        """The Ripples block: the rings first, the carrier."""
        u = np.zeros((), dtype=LAYOUT)
        n = self.ring_count
        u["ring"][:n] = np.column_stack([self.centres, self.radii, self.amplitudes])
        u["core"][:n, 0] = self.cores
        u["carrier"] = (self.k, self.phase, self.sigma, 0.0)
        # The chunk leaves out whatever lies farther from every ring than its envelopes reach.
        centre = self.centres.mean(axis=0) if n else np.zeros(2)
        outer = max((np.hypot(*(c - centre)) + r + ENVELOPE_REACH * self.sigma for c, r in zip(self.centres, self.radii)),
                    default=0.0)
        u["reach"] = (*centre, outer * outer, 0.0)
        return u


def ripples_on(scene) -> bool:
    return scene.ripples.strength > 0.0


class RippleSurface:
    """The GPU half: the Ripples uniform buffer its chunk reads (no compute pass: the rings are
    evaluated where the water is drawn)."""

    name = "ripples"
    chunk = CHUNK
    bindings = BINDINGS

    def __init__(self, ctx):
        self.device = ctx.device
        self.meshes = GeometryCache()  # the floating objects' bounds, read once
        self.history = History(keep=True)
        self.buffer = self.device.create_buffer(size=LAYOUT.itemsize,
                                                usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)

    def prepare(self, scene, camera: Camera, beneath, component) -> RippleState:
        """The frame's rings over ``beneath`` (the sea's state now), ``component``'s sea."""
        return RippleState(scene, camera, beneath, component, self.history, self.meshes)

    def upload(self, state: RippleState) -> None:
        self.device.queue.write_buffer(self.buffer, 0, state.uniforms().tobytes())

    def resources(self) -> dict:
        return {"ripples": self.buffer}

    def constants(self, state: RippleState) -> dict:
        return {"ripple_rings": state.ring_count, "ripple_envelope_reach": ENVELOPE_REACH}


COMPONENT = SurfaceComponent(RippleSurface.name, sections=("ripples",), model=RippleSurface, twin=RippleState,
                             adds_to_beneath=ripples_on)
