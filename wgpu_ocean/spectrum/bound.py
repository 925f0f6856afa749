"""Second-order bound waves: the crest-trough asymmetry of a real sea on the linear spectrum sea.

A linear (Gaussian) sea has crests as deep as its troughs are low. To second order in the
steepness the sea carries bound waves; in the narrow-band form of Tayfun (1980, J. Geophys. Res.
85(C3)) the surface is eta + (k_m / 2)(eta^2 - etahat^2), etahat the quadrature (Hilbert) field
of eta: crests higher and sharper, troughs shallower and flatter, skewness 3 k_m sigma. Fedele &
Tayfun (2009, J. Fluid Mech. 620) give the skewness of a broad-band sea as 3 mu (1 - nu + nu^2),
mu = k_m sigma, k_m = omega_m^2 / g, omega_m = m1 / m0, nu = sqrt(m0 m2 / m1^2 - 1) its bandwidth;
so the coefficient here is k_m (1 - nu + nu^2), from the drawn modes' own moments.

The quadrature field needs no transform of its own: the choppy displacement is it. D = lambda
sum i (k / |k|) h(k) e^{i k.x} is lambda times the Riesz transform of eta, whose length is
etahat for a wave of any direction and length (a cos(k.x) gives |D| / lambda = a |sin(k.x)|), and
E|D|^2 / lambda^2 = E eta^2 mode by mode, so the term has mean 0 for any spectrum. Its gradient is
exact from the same fields: grad (|D|^2) = 2 J_D^T D, J_D the displacement's derivatives the
textures hold (dDx/dx, dDx/dz, dDz/dz). A sea of choppiness 0 has no quadrature field drawn and
stays linear.

What the term adds is what the choppy surface lacks of that sea. Over fixed horizontal points
(what a view ray meets) the choppy surface is already eta - D . grad eta to second order: a wave
A cos(phi) becomes A cos(phi) + (lambda k / 2) A^2 (cos(2 phi) - 1), a Gerstner wave's sharper
crest, but lowered by (lambda k / 2) A^2 under every group, which cancels its skewness and sinks
the mean level by lambda sum |k| P. So the term is (k_m / 2)(eta^2 + (2 lambda - 1) etahat^2):
with it the narrow-band surface is Tayfun's eta + (k_m / 2) A^2 cos(2 phi) exactly, its crests
A + (k_m / 2) A^2 and troughs -A + (k_m / 2) A^2, and its mean level 0 as deep-water second-order
theory has it (no set-down); what a broad band leaves of the mean (the chop's |k| per mode
against k_m) is taken off as a constant, so the rest plane y = 0 stays the mean water level.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .cascades import mode_power
from .physics import omega, wavenumber

# |X Y| of two independent unit Gaussians stays below this (its tail e^-t: about 2e-9 at 20, the
# chance of the STATISTICAL_REACH of 6 standard deviations): the reach of eta times a slope.
PRODUCT_REACH = 20.0


@dataclasses.dataclass(frozen=True)
class BoundWaves:
    """The bound-wave term of a sea: coefficient k (rad/m; 0: a linear sea), the sea's choppiness
    lambda and the level that leaves the surface's mean at 0 (m)."""

    coefficient: float
    choppiness: float
    mean_level: float

    @classmethod
    def of(cls, model) -> "BoundWaves":
        """The term of ``model``'s drawn cascades (at its choppiness and params.bound_waves), made once per view."""
        params = model.params
        key = ("bound waves", len(model.cascades), params.choppiness, params.bound_waves)
        return model.memo(key, lambda: _bound_waves(model))

    @property
    def quadrature_weight(self) -> float:
        """(2 lambda - 1) / lambda^2: the weight of |D|^2 = lambda^2 etahat^2 (0 at lambda 0, where k is 0)."""
        lam = self.choppiness
        return (2.0 * lam - 1.0) / (lam * lam) if lam > 0.0 else 0.0

    def uniform(self) -> tuple[float, float, float, float]:
        """The chunk's SpectrumSurface.bound: (coefficient, quadrature weight, mean level, 0)."""
        return (self.coefficient, self.quadrature_weight, self.mean_level, 0.0)

    def add_to(self, fields: np.ndarray) -> np.ndarray:
        """(M, 8) summed linear fields (spectrum.FIELDS) with the term added to the height and its
        gradient to the slopes (a new array)."""
        f = np.array(fields, dtype=np.float64)
        dx, h, dz = fields[:, 0], fields[:, 1], fields[:, 2]
        k, q = self.coefficient, self.quadrature_weight
        f[:, 1] += 0.5 * k * (h * h + (dx * dx + dz * dz) * q) + self.mean_level
        # grad |D|^2 / 2 = J_D^T D, J_D = (dDx/dx, dDx/dz; dDz/dx, dDz/dz), symmetric.
        f[:, 4] += k * (h * fields[:, 4] + (fields[:, 6] * dx + fields[:, 3] * dz) * q)
        f[:, 5] += k * (h * fields[:, 5] + (fields[:, 3] * dx + fields[:, 7] * dz) * q)
        return f

    def reach(self, vertical: float, slope: float, height_sigma: float, slope_sigma: float) -> tuple[float, float, float]:
        """(below, above, slope): how far the term moves the height down and up, and tilts it, from the
        linear sea's reaches and standard deviations. The term is (k / 2)(eta^2 + (2 lambda - 1)
        etahat^2) + level with eta^2 + etahat^2 <= vertical^2, so at lambda >= 1/2 it only raises
        the surface; |grad term| <= k (|eta grad eta| + |2 lambda - 1| |J_D D| / lambda^2), each a
        product of an eta-sized and a slope-sized Gaussian, within PRODUCT_REACH of their
        standard deviations' product (and of the reaches' product)."""
        quadrature = 2.0 * self.choppiness - 1.0
        square = 0.5 * self.coefficient * vertical * vertical
        level = abs(self.mean_level)
        products = min(vertical * slope, PRODUCT_REACH * height_sigma * slope_sigma)
        return (square * max(-quadrature, 0.0) + level, square * max(quadrature, 1.0) + level,
                self.coefficient * (1.0 + abs(quadrature)) * products)

def _bound_waves(model) -> BoundWaves:
    params = model.params
    lam = params.choppiness
    if lam == 0.0 or params.bound_waves == 0.0:
        return BoundWaves(0.0, lam, 0.0)
    power, k = [], []
    for c in model.cascades:
        power.append(mode_power(c)[c.live])
        k.append(np.hypot(c.kx, c.kz)[c.live])
    power, k = np.concatenate(power), np.concatenate(k)
    w = omega(k, params.depth)
    m0, m1, m2 = float(np.sum(power)), float(np.sum(w * power)), float(np.sum(w * w * power))
    if m0 == 0.0:
        return BoundWaves(0.0, lam, 0.0)
    bandwidth = math.sqrt(max(m0 * m2 / (m1 * m1) - 1.0, 0.0))
    coefficient = params.bound_waves * wavenumber(m1 / m0, params.depth) * (1.0 - bandwidth + bandwidth * bandwidth)
    # The chop lowers the mean by lambda sum |k| P, the term raises it by (k / 2)(1 + 2 lambda - 1) m0.
    return BoundWaves(coefficient, lam, lam * float(np.sum(k * power)) - coefficient * lam * m0)
