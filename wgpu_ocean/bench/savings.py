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
    elif name == "hidden water skipped":
        with shading_hidden_water(renderer):
            yield scene, scene, None
    elif name == "solve started past the clear cone":
        with marching_from_the_slab(renderer):
            yield scene, scene, None
    elif name == "march onto near crossings":
        with marching_past_near_crossings(renderer):
            yield scene, scene, None
    else:
        raise ValueError(name)


@contextlib.contextmanager
def shading_hidden_water(renderer):
    """The composite's water drawn without its depth test: the water an object hides shaded too."""
    composite = renderer.pass_named("composite")
    composite.depth_tests_water = False
    try:
        yield
    finally:
        composite.depth_tests_water = True


@contextlib.contextmanager
def marching_from_the_slab(renderer):
    """The cone pre-pass off: every pixel's solve marches from its entry into the slab."""
    cone = renderer.pass_named("cone")
    cone.enabled = False
    try:
        yield
    finally:
        cone.enabled = True


@contextlib.contextmanager
def marching_past_near_crossings(renderer):
    """The per-pixel solve's march taking its least step past a crossing its tangent plane predicts
    nearer, and refining back (ray_surface.wgsl's ray_newton_near off)."""
    composite = renderer.pass_named("composite")
    composite.marches_onto_near_crossings = False
    try:
        yield
    finally:
        composite.marches_onto_near_crossings = True


def _rebind_every_frame(renderer) -> None:
    """What a naive frame does: build its bind groups again."""
    renderer.pass_named("composite").forget_bind_groups()
