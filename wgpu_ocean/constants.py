"""Numbers Python and WGSL must agree on, declared once: shaders.py writes them into common.wgsl
(its ``{{SHARED_CONSTANTS}}``) and the uniform layouts read array lengths from here."""

from __future__ import annotations

import math

from . import views

# The water G-buffer's clear value: a texel the grid did not cover holds no water.
NO_WATER = 3.0e38
# Gerstner waves the shaders have room for, as in the original.
MAX_WAVES = 4
# Beyond this distance along a view ray the per-pixel solve searches nothing (ray_surface.wgsl):
# float32 positions there are coarser than the waves.
RAY_FAR = 1.0e7
# The solve's slab is this much thicker than the surface's reach, relative to the eye's height over
# it (the composite's depth-tested water draw keeps its plane over that slab).
RAY_SLAB_MARGIN = 1.0e-5
# m/s^2: the spectrum's dispersion, the floating objects' buoyancy, the steepest swell allowed.
GRAVITY = 9.81
# Invocations per workgroup of the one-point-per-invocation compute shaders (the read-back).
WORKGROUP_SIZE = 64

WGSL = {
    "PI": ("f32", math.pi),
    "NO_WATER": ("f32", NO_WATER),
    "MAX_WAVES": ("u32", MAX_WAVES),
    "WORKGROUP_SIZE": ("u32", WORKGROUP_SIZE),
    "RAY_FAR": ("f32", RAY_FAR),
    "RAY_SLAB_MARGIN": ("f32", RAY_SLAB_MARGIN),
    "VIEW_SHADED": ("u32", views.SHADED_ID),
}


def wgsl() -> str:
    """The table as WGSL ``const`` declarations."""
    def literal(kind, value):
        return f"{value}u" if kind == "u32" else repr(float(value))
    return "\n".join(f"const {name}: {kind} = {literal(kind, value)};" for name, (kind, value) in WGSL.items())
