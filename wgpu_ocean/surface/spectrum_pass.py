"""Spectrum pass: the FFT sea's textures at the frame's time, before anything samples them.

Reads: the spectrum parameters, the foam settings, the time and the cascades the frame draws.
Writes: the displacement, derivatives and foam texture arrays (spectrum_fft.TARGETS: frame targets
of their own size, (N, N, cascades) with full mip chains; they persist between frames and are not
screen-sized). Runs: when the frame's water is the spectrum sea; kept (nothing recorded, its
textures read as they are) where what it reads is what its textures were last made from, so a
still frame, or one where only the camera moved, computes nothing. A pass of its own: compute work
whose result outlives the frame, sampled by both water passes after it. It is the spectrum
component's (surface/spectrum.py: COMPONENT), which joins it to the frame's passes.
"""

from __future__ import annotations

from ..passes.base import SCENE_VIEWS, Pass
from .spectrum_fft import TARGETS, TEXTURES
from .sum import SummedState, surface_part


class SpectrumPass(Pass):
    name = "spectrum_fft"
    runs = "when the water is the spectrum sea; kept while its time, spectrum, cascades and foam hold still (its textures persist)"
    shows = SCENE_VIEWS
    component = "spectrum"  # the surface component whose textures it makes
    writes = TARGETS
    reads = ("scene.spectrum", "scene.foam", "scene.time", "frame.surface.cascade_count")

    def needed(self, frame) -> bool:
        return surface_part(frame, self.component) is not None

    def reads_of(self, frame) -> tuple[str, ...]:
        if isinstance(frame.surface, SummedState):  # the sea beneath the added components
            return tuple(name.replace("frame.surface.", "frame.surface.beneath.") for name in self.reads)
        return self.reads

    def record(self, encoder, frame, targets, timer) -> None:
        part = surface_part(frame, self.component)
        if part is not None:  # Renderer.always_run records it whatever the water is
            textures = {key: targets.texture(name) for key, name in TEXTURES.items()}
            part[0].record(encoder, part[1], timer, textures)
