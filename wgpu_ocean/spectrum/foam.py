"""Whitecaps: where crests break, how many do, and the trail of foam they leave, as a pure function of time.

Which crests break: the most compressed crests of the waves that carry the sea, those of the
cascade holding the wind sea's peak, where the surface's Jacobian J of the horizontal (choppy)
displacement is lowest: J falls to 0 where a crest steepens until it folds over, the Lagrangian
picture of a crest reaching its limiting form (Tessendorf 2001; Dupuy & Bruneton 2012 foam where J
is low). ``fold = clamp((threshold - J) / ramp, 0, 1)``, the ramp RAMP_SIGMAS standard
deviations of J. Shorter cascades do not foam: their crests ride the long ones and are compressed
at any wind alike (a saturated w^-5 tail), which gave foam at calm and storm alike.
How many: the cover the sea shows is Monahan & O'Muircheartaigh's (1980, JPO 10) observed
W = 3.84e-6 U10^3.41 (1 % at 10 m/s, 10 % at 20, stage A and B whitecaps, their trails included),
times ``foam.coverage``. A linear sea's statistics do not fix it: the compression of a
Gaussian sea's crests grows only slowly with the wind, where W grows as U^3.4. So the threshold
is the one at which this sea's foam, trails included, covers W: found once per sea state from the
twin's Jacobian at lattice times (``breaking_threshold``).
The trail a crest leaves is a history per texel on a lattice of times ``step`` seconds apart, in
fixed point (FOAM_ONE = 1):

    h_n = max(h_(n-1) - decay, fold_n)  =  max over j <= n of (fold_j - (n - j) decay), at least 0

decay = FOAM_ONE step / lifetime, so a fold fades linearly over ``lifetime`` seconds. In integers the
recurrence is exact and a sample older than ``steps`` = ceil(FOAM_ONE / decay) lattice times has
decayed to 0, so started from zero ``steps`` times back or carried over from the previous frame it
gives the same bits: an animation's frame equals a render of its time, byte for byte, and a still
frame computes nothing. The frame itself shows max(h_n - decay * (t - t_n) / step, fold(t)).

The lattice is made of ticks (cascades.tick: 2^24 per loop period), ``2^shift`` ticks a step with
the step nearest FOAM_STEP seconds, so it repeats with the sea: at t and t + loop_period the
history is the same. The GPU side is wgsl/spectrum_foam.wgsl, run by the row transform of
wgsl/spectrum_fft.wgsl (surface/spectrum_fft.py).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..params import FoamParams
from .cascades import TICK_BITS, absolute_tick
from .model import field_spectra
from .physics import wavenumber

FOAM_ONE = 1 << 16  # fixed-point 1 of the history (spectrum_foam.wgsl's FOAM_ONE)
FOAM_STEP = 0.1  # s: the lattice's nominal step; a crest of the storm (12 m/s) moves about 1 m a step
RAMP_SIGMAS = 1.5  # the Jacobian's drop below the threshold from no foam to full foam, in its std:
# wide, so that a whitecap's cover is mostly partial and breaks into the lace (whitecaps.wgsl)
# Whitecap cover W = a U10^b (Monahan & O'Muircheartaigh 1980, their eq. 5), at most all of it.
MONAHAN_COEFFICIENT, MONAHAN_EXPONENT = 3.84e-6, 3.41
# The threshold's calibration: the Jacobian at lattice times in this many windows spread over the
# loop, on every CALIBRATION_STRIDE-th texel of each axis, bisected this many times.
CALIBRATION_WINDOWS, CALIBRATION_STRIDE, CALIBRATION_ITERATIONS = 4, 2, 30
LIFETIME_MAX = next(f for f in dataclasses.fields(FoamParams) if f.name == "lifetime").metadata["range"][1]
# The longest warm-up: the longest lifetime over the shortest step (FOAM_STEP / sqrt 2, the rounding).
MAX_STEPS = math.ceil(LIFETIME_MAX / (FOAM_STEP / math.sqrt(2.0))) + 1


@dataclass(frozen=True)
class FoamLattice:
    """The lattice of one loop period and foam lifetime."""

    loop_period: float
    shift: int  # a step is 2^shift ticks
    decay: int  # history decay per step, FOAM_ONE units; FOAM_ONE: no trail

    @classmethod
    def of(cls, loop_period: float, lifetime: float) -> "FoamLattice":
        shift = min(max(round(math.log2(FOAM_STEP * (1 << TICK_BITS) / loop_period)), 0), TICK_BITS)
        step = loop_period * (1 << shift) / (1 << TICK_BITS)
        decay = FOAM_ONE if lifetime <= 0.0 else max(1, round(FOAM_ONE * step / lifetime))
        return cls(loop_period, shift, decay)

    @property
    def step(self) -> float:
        """Seconds between lattice times."""
        return self.loop_period * (1 << self.shift) / (1 << TICK_BITS)

    @property
    def steps(self) -> int:
        """Lattice times the history remembers (the warm-up from nothing); 0 without a trail."""
        return 0 if self.decay >= FOAM_ONE else -(-FOAM_ONE // self.decay)

    def index(self, t: float) -> int:
        """The last lattice time at or before ``t``, counted from t = 0 (it grows without wrapping)."""
        return absolute_tick(t, self.loop_period) >> self.shift

    def tick_of(self, index: int) -> int:
        """Lattice time ``index`` as a tick within its loop (what the FFT evolves to)."""
        return (index << self.shift) & ((1 << TICK_BITS) - 1)

    def decay_since(self, t: float) -> float:
        """The history's decay from its last lattice time to ``t``, FOAM_ONE units."""
        ticks = absolute_tick(t, self.loop_period)
        return self.decay * (ticks - (self.index(t) << self.shift)) / (1 << self.shift)

    def steps_to(self, t: float, last: int | None) -> tuple[bool, list[int]]:
        """(start afresh, lattice indices to run) to bring a history at index ``last`` (None: none
        yet) to time ``t``: the new indices when that is shorter than a warm-up, else the warm-up."""
        now = self.index(t)
        if last is not None and 0 <= now - last < self.steps:
            return False, list(range(last + 1, now + 1))
        return True, list(range(now - self.steps + 1, now + 1))


def whitecap_cover(wind_speed: float) -> float:
    """The observed share of the sea covered by whitecaps at U10 = ``wind_speed`` (Monahan 1980)."""
    return min(MONAHAN_COEFFICIENT * wind_speed ** MONAHAN_EXPONENT, 1.0)


def breaking_cascade(model) -> int | None:
    """The cascade whose band holds the wind sea's peak (None: no wind sea, or none holds it)."""
    if model.sea.wind_sea is None:
        return None
    k_p = wavenumber(model.sea.omega_p, model.params.depth)
    return next((c.index for c in model.cascades if c.band[0] <= k_p < c.band[1]), None)


@dataclass(frozen=True)
class Breaking:
    """Where the breaking cascade foams: fold = clamp((threshold - J) / ramp, 0, 1)."""

    cascade: int | None  # None: nothing breaks
    threshold: float
    ramp: float


def breaking_threshold(model, lattice: FoamLattice, coverage: float) -> Breaking:
    """The fold of ``model``'s breaking cascade whose foam, trails of ``lattice`` included, covers
    ``coverage`` times Monahan's W on average (module docstring)."""
    cascade = breaking_cascade(model)
    target = coverage * whitecap_cover(model.params.wind_speed) if cascade is not None else 0.0
    if target <= 0.0:
        return Breaking(None, 0.0, 1.0)
    c = model.cascades[cascade]
    steps = max(lattice.steps, 1)
    period = model.params.loop_period
    windows = []
    for w in range(CALIBRATION_WINDOWS):
        end = (w + 0.37) * period / CALIBRATION_WINDOWS
        times = [end - (steps - 1 - i) * lattice.step for i in range(steps)]
        windows.append(np.stack([cascade_jacobian(c, model.tick(t), model.params.choppiness) for t in times]))
    j = np.stack(windows)  # (window, lattice time, z, x), oldest time first
    ramp = RAMP_SIGMAS * float(np.std(j))
    age = (steps - 1 - np.arange(steps))[None, :, None, None] * (lattice.decay / FOAM_ONE)

    def cover(threshold: float) -> float:
        fold = np.clip((threshold - j) / ramp, 0.0, 1.0)
        return float(np.mean(np.max(fold - age, axis=1).clip(0.0)))

    low, high = float(j.min()) - ramp, float(j.max()) + ramp
    if target >= 1.0:
        return Breaking(cascade, high, ramp)
    for _ in range(CALIBRATION_ITERATIONS):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if cover(middle) < target else (low, middle)
    return Breaking(cascade, 0.5 * (low + high), ramp)


def cascade_jacobian(cascade, ticks: int, choppiness: float) -> np.ndarray:
    """J of one cascade's own displacement at ``ticks`` on every CALIBRATION_STRIDE-th texel (float64)."""
    spectra = field_spectra(cascade.kx, cascade.kz, cascade.height_spectrum(ticks), choppiness)
    n2 = cascade.n * cascade.n
    dxdz, dxdx, dzdz = (np.fft.ifft2(spectra[f]).real[::CALIBRATION_STRIDE, ::CALIBRATION_STRIDE] * n2 for f in (3, 6, 7))
    return (1.0 + dxdx) * (1.0 + dzdz) - dxdz * dxdz


@dataclass(frozen=True)
class Foam:
    """What the whitecaps of one frame depend on (foam.py): where crests break and the history's lattice."""

    breaking: Breaking
    lattice: FoamLattice

    @classmethod
    def of(cls, foam_params, model) -> "Foam":
        """The foam of ``foam_params`` on ``model``'s sea (its breaking threshold calibrated once per
        sea, choppiness, lifetime and coverage)."""
        lattice = FoamLattice.of(model.params.loop_period, foam_params.lifetime)
        key = ("breaking", len(model.cascades), float(model.params.choppiness), lattice, float(foam_params.coverage))
        return cls(model.memo(key, lambda: breaking_threshold(model, lattice, foam_params.coverage)), lattice)
