"""Spectrum pass: the FFT sea's textures at the frame's time, before anything samples them.

Reads: the frame's spectrum state (``frame.surface`` of the "spectrum" component: its time,
parameters, the cascades it draws, the foam). Writes: the model's displacement, derivatives and
foam texture arrays (spectrum_fft.py; they persist between frames and are not screen-sized).
Runs: when the frame's water is the spectrum sea and what the textures hold is not this frame's
(its time, spectrum, cascades or foam changed), so a still frame computes nothing. A pass of its
own: compute work whose result outlives the frame, sampled by both water passes after it. It is
the spectrum component's (surface/spectrum.py: COMPONENT), which joins it to the frame's passes.
"""

from __future__ import annotations

from ..passes.base import SCENE_VIEWS, Pass
from .sum import surface_part


class SpectrumPass(Pass):
    name = "spectrum_fft"
    runs = "when the water is the spectrum sea and its time, spectrum, cascades or foam changed (its textures persist)"
    shows = SCENE_VIEWS
    component = "spectrum"  # the surface component whose textures it makes

    def needed(self, frame) -> bool:
        part = surface_part(frame, self.component)
        return part is not None and part[0].pending(part[1])

    def record(self, encoder, frame, targets, timer) -> None:
        part = surface_part(frame, self.component)
        if part is not None:  # Renderer.always_run records it whatever the water is
            part[0].record(encoder, part[1], timer)
