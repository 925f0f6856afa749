"""Spectrum pass: the FFT sea's textures at the frame's time, before anything samples them.

Reads: the frame's spectrum state (``frame.surface`` of the "spectrum" surface model: its time,
parameters, the cascades it draws, the foam). Writes: the model's displacement, derivatives and
foam texture arrays (passes/spectrum_fft.py; they belong to the surface model, not to the target
registry: they are not screen-sized and persist between frames). Runs: when the frame's water is
the spectrum sea and what the textures hold is not this frame's (its time, spectrum, cascades or
foam changed), so a still frame computes nothing. A pass of its own: compute work whose result
outlives the frame, sampled by both water passes after it.
"""

from __future__ import annotations

from .base import SCENE_VIEWS, Pass


class SpectrumPass(Pass):
    name = "spectrum_fft"
    runs = "when the water is the spectrum sea and its time, spectrum, cascades or foam changed (its textures persist)"
    shows = SCENE_VIEWS

    def needed(self, frame) -> bool:
        model = frame.surface_model
        return model.name == "spectrum" and model.pending(frame.surface)

    def record(self, encoder, frame, targets, timer) -> None:
        if frame.surface_model.name == "spectrum":
            frame.surface_model.record(encoder, frame.surface, timer)
