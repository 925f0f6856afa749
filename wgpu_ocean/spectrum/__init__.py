"""The FFT spectrum sea: physics (physics.py), cascades and time (cascades.py), the float64 twin
(model.py). The GPU side is wgpu_ocean/surface/spectrum_fft.py."""

from .cascades import TICKS_PER_LOOP, band_edges, tick
from .model import FIELDS, SpectrumModel, jacobian, surface_normals

__all__ = ["FIELDS", "TICKS_PER_LOOP", "SpectrumModel", "band_edges", "jacobian", "surface_normals", "tick"]
