"""Sweeps (``--sweep grid cubemap local_scale waves geometry terrain terrain_detail terrain_reflection``):
each setting rendered, timed and compared with the highest setting.

The image error is the RMSE in linear RGB and the PSNR; the grid and geometry sweeps also measure
the geometric error: the rendered depth along sampled view rays against the first crossings of the
exact float64 surface (reference.py), in world units and in pixels. The geometry sweep sets the
projected grid's size against the per-pixel solve's probe count (water.geometry and water.grid or
water.ray_steps), its highest setting being the solve with the most probes.
"""

from __future__ import annotations

import collections
import math

import numpy as np

from ..colour import srgb_to_linear
from ..params import apply_overrides
from ..reference import error_stats, first_crossing, pixel_angle, pixel_error, pixel_rays
from .harness import read_image, render_frame, time_alternating, time_frames

SWEEPS = {
    "grid": ("water.grid", [65, 129, 257, 513, 1025]),
    "geometry": ("water.geometry", ["grid 129", "grid 257", "grid 513", "grid 1025",
                                    "pixel 8", "pixel 12", "pixel 16", "pixel 24", "pixel 32", "pixel 64", "pixel 128"]),
    "cubemap": ("sky.cubemap_size", [64, 128, 256, 512, 1024, 2048]),
    "local_scale": ("water.local_scale", [0.25, 0.5, 0.75, 1.0]),
    "waves": ("active waves", [0, 1, 2, 3, 4]),
    "terrain": ("terrain.through_water_error", [256.0, 64.0, 16.0, 4.0, 1.0, 0.5]),
    "terrain_detail": ("terrain.detail_error", [8.0, 4.0, 2.0, 1.0, 0.5, 0.0]),
    "terrain_reflection": ("terrain.reflection_error", [16.0, 8.0, 4.0, 2.0, 1.0, 0.0]),
}
# A scene for the wave-count sweep: four waves, all active; fewer drops the smallest first.
FOUR_WAVES = [
    "waves.2.amplitude=0.04", "waves.2.frequency=0.8", "waves.2.speed=1.1", "waves.2.steepness=0.5",
    "waves.2.direction=-0.3,1", "waves.3.amplitude=0.02", "waves.3.frequency=1.0", "waves.3.speed=3.0",
    "waves.3.steepness=0.5", "waves.3.direction=0.6,-0.8",
]
GEOMETRY_SAMPLES = 24  # sampled pixels per side for the geometric error
GEOMETRIC = ("grid", "geometry")  # the sweeps that measure it
# The sweeps whose settings change no cached target, timed a frame of each in turn.
ALTERNATED = (*GEOMETRIC, "terrain", "terrain_detail", "terrain_reflection")
# The geometry sweep's settings: how the water is found, and the grid's size or the solve's probes.
GEOMETRY_KNOB = {"grid": "water.grid", "pixel": "water.ray_steps"}


def image_error(image: np.ndarray, reference: np.ndarray) -> dict:
    """RMSE of linear RGB (0..1) and PSNR in dB of two 8-bit sRGB images."""
    a, b = srgb_to_linear(image / 255.0), srgb_to_linear(reference / 255.0)
    rmse = float(np.sqrt(np.mean((a - b) ** 2)))
    return {"rmse": rmse, "psnr": float(20 * math.log10(1.0 / rmse)) if rmse > 0 else math.inf}


def lattice_pixels(width: int, height: int, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Integer pixel coordinates (x, y) of a ``samples`` x ``samples`` lattice spanning the screen."""
    gx, gy = np.meshgrid(np.linspace(0, width - 1, samples).astype(int), np.linspace(0, height - 1, samples).astype(int))
    return gx.ravel(), gy.ravel()


def geometric_error(renderer, scene, samples: int = GEOMETRY_SAMPLES, pixels=None) -> dict:
    """Rendered surface against the exact float64 surface along view rays, over a pixel lattice
    (or at the integer ``pixels`` (x, y) given).

    World error: |rendered distance - exact distance| along the ray (the exact one: the float64
    first crossing, reference.first_crossing). Pixel error: reference.pixel_error.
    """
    depth = renderer.read_depth()
    camera = renderer.camera(scene)
    h, w = depth.shape
    gx, gy = lattice_pixels(w, h, samples) if pixels is None else pixels
    z = depth[gy, gx].astype(np.float64)
    keep = z > 0.0
    gx, gy, z = gx[keep], gy[keep], z[keep]
    dirs = pixel_rays(camera, w, h, gx + 0.5, gy + 0.5)
    rendered = camera.near / z / (dirs @ camera.forward)
    state = renderer.surface_for(scene).prepare(scene, camera)
    exact, _ = first_crossing(state, camera.local_position, dirs, camera.near / (dirs @ camera.forward))
    ok = np.isfinite(exact)
    err = np.abs(rendered - exact)[ok]
    px = pixel_error(state, camera.local_position, dirs[ok], exact[ok], rendered[ok], pixel_angle(camera, h))
    return {"world": error_stats(err), "pixels": error_stats(px), "rays": int(ok.sum())}


def sweep_scene(name: str, scene, value):
    key, _ = SWEEPS[name]
    if name == "waves":
        scene = apply_overrides(scene, FOUR_WAVES)
        order = np.argsort([-w.amplitude for w in scene.waves])
        return apply_overrides(scene, [f"waves.{i}.amplitude=0" for i in order[value:]])
    if name == "geometry":
        geometry, count = value.split()
        return apply_overrides(scene, [f"water.geometry={geometry}", f"{GEOMETRY_KNOB[geometry]}={count}"])
    return apply_overrides(scene, [f"{key}={value}"])


def run_sweep(renderer, scene, name: str, frames: int, warmup: int) -> list[dict]:
    key, values = SWEEPS[name]
    rows = []
    best = sweep_scene(name, scene, values[-1])
    render_frame(renderer, best)
    reference_image = read_image(renderer)
    scenes = {value: sweep_scene(name, scene, value) for value in values}
    # Settings that change no cached target are timed a frame of each in turn, so a shared
    # machine's load (it moves by 2x within a minute) falls on all alike.
    alternated = time_alternating(renderer, scenes, frames, warmup, name) if name in ALTERNATED else {}
    for value in values:
        s = scenes[value]
        timing = alternated.get(value) or time_frames(renderer, s, frames, warmup, f"{name} = {value}")
        # Error on one still frame at the scene's own time (time_frames advanced a copy).
        render_frame(renderer, s)
        row = {"value": value, "frame_ms": timing["frame_ms"]["median"], **image_error(read_image(renderer), reference_image)}
        if name.startswith("terrain"):
            row["triangles"] = dict(renderer.objects.triangles)
        if name in GEOMETRIC:
            # Water only: terrain pixels hold the terrain's depth, not the surface's.
            water_only = apply_overrides(s, ["terrain.enabled=false"])
            render_frame(renderer, water_only)
            geo = geometric_error(renderer, water_only)
            row.update(geo_world_median=geo["world"]["median"], geo_world_p90=geo["world"]["p90"],
                       geo_px_median=geo["pixels"]["median"], geo_px_p90=geo["pixels"]["p90"], geo_px_max=geo["pixels"]["max"])
        rows.append(row)
    return rows


def sweep_markdown(name: str, rows: list[dict], context: str) -> str:
    key, _ = SWEEPS[name]
    geo = name in GEOMETRIC
    head = f"| {key} | frame ms (median) | RMSE linear | RMSE x 255 | PSNR dB |"
    head += " geo err world median / p90 | geo err px median / p90 / max |" if geo else ""
    head += " triangles main / refraction / reflection |" if name.startswith("terrain") else ""
    lines = [f"### sweep: {name} ({context})", "", head, "|" + " --- |" * (head.count("|") - 1)]
    for r in rows:
        line = f"| {r['value']} | {r['frame_ms']:.1f} | {r['rmse']:.5f} | {r['rmse'] * 255:.2f} | {r['psnr']:.1f} |"
        if geo:
            line += (f" {r['geo_world_median']:.4f} / {r['geo_world_p90']:.4f} |"
                     f" {r['geo_px_median']:.3f} / {r['geo_px_p90']:.3f} / {r['geo_px_max']:.2f} |")
        if name.startswith("terrain"):
            line += " {main} / {refraction} / {reflection} |".format_map(collections.defaultdict(int, r["triangles"]))
        lines.append(line)
    return "\n".join(lines) + "\n"
