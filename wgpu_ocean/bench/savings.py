"""Savings (``--savings``): each of the frame's savings timed on and off, with the objects it creates."""

from __future__ import annotations

import contextlib

from ..params import apply_overrides

SAVINGS = ("sky cache", "unchanged passes kept", "zero-amplitude waves skipped", "no per-frame object creation",
           "pass skipping", "hidden water skipped", "solve started past the clear cone",
           "march onto near crossings")


@contextlib.contextmanager
def always_running(renderer, names):
    """The named passes run every frame, needed or not (their saving off); restored afterwards."""
    saved, renderer.always_run = renderer.always_run, set(names)
    try:
        yield
    finally:
        renderer.always_run = saved


@contextlib.contextmanager
def drawing_everything(renderer, on: bool = True):
    """Every pass drawn every frame, as while the camera moves (``on``; else as it is); restored afterwards."""
    saved = renderer.keep_unchanged
    renderer.keep_unchanged = saved and not on
    try:
        yield
    finally:
        renderer.keep_unchanged = saved


@contextlib.contextmanager
def saving_off(renderer, name: str, scene):
    """Yield (scene with the saving on, the same with it off, per-frame hook for off); restores the renderer."""
    if name == "sky cache":
        with always_running(renderer, {"sky_cubemap"}):
            yield scene, scene, None
    elif name == "unchanged passes kept":
        with drawing_everything(renderer):
            yield scene, scene, None
    elif name == "zero-amplitude waves skipped":
        # Tiny but non-zero amplitudes keep the idle waves in the shader's loop.
        idle = [f"waves.{i}.amplitude=1e-12" for i, w in enumerate(scene.waves) if w.amplitude == 0.0]
        idle += [f"waves.{i}.frequency=1" for i, w in enumerate(scene.waves) if w.amplitude == 0.0]
        yield scene, apply_overrides(scene, idle), None
    elif name == "no per-frame object creation":
        yield scene, scene, _rebind_every_frame
    elif name == "pass skipping":
        # Measured without scene objects: with them every pass is needed anyway.
        bare = apply_overrides(scene, ["terrain.enabled=false"])
        with always_running(renderer, {"reflection", "refraction", "depth_prepass"}):
            yield bare, bare, None
    elif name in PASS_SWITCHES:
        with switched_off(renderer, *PASS_SWITCHES[name]):
            yield scene, scene, None
    else:
        raise ValueError(name)


# The savings a pass switches by one attribute, True while on (the pass's comment says what it saves):
# the composite's water draw depth-tested (off: the water an object hides shaded too); the cone
# pre-pass (off: every pixel's solve marches from its entry into the slab); the solve's march onto
# a crossing its tangent plane predicts nearer than the least step (off: the least step past it and
# the refine back, ray_surface.wgsl's ray_newton_near).
PASS_SWITCHES = {
    "hidden water skipped": ("composite", "depth_tests_water"),
    "solve started past the clear cone": ("cone", "enabled"),
    "march onto near crossings": ("composite", "marches_onto_near_crossings"),
}


@contextlib.contextmanager
def switched_off(renderer, pass_name: str, attribute: str):
    """A pass's saving off (its switch ``attribute`` False) for the block, on again afterwards."""
    owner = renderer.pass_named(pass_name)
    setattr(owner, attribute, False)
    try:
        yield
    finally:
        setattr(owner, attribute, True)


def _rebind_every_frame(renderer) -> None:
    """What a naive frame does: build its bind groups again."""
    renderer.pass_named("composite").forget_bind_groups()
