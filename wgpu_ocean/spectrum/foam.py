"""Whitecaps as a pure function of time: the lattice of earlier times the foam's trail is made of.

A cascade foams where its own Jacobian folds: ``fold = clamp((threshold - J) / FOLD_RAMP, 0, 1)``.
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
wgsl/spectrum_fft.wgsl (passes/spectrum_fft.py).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..params import FoamParams
from .cascades import TICK_BITS, absolute_tick

FOAM_ONE = 1 << 16  # fixed-point 1 of the history (spectrum_foam.wgsl's FOAM_ONE)
FOAM_STEP = 0.1  # s: the lattice's nominal step; a crest of the storm (12 m/s) moves about 1 m a step
FOLD_RAMP = 0.5  # the Jacobian's drop below the threshold from no foam to full foam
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
