"""Reference images: small renders of scenes that together show every layer and pass, compared with
the PNGs stored in tests/reference/ (made on lavapipe, as the wgpu-py and pygfx examples are), in
both water geometries: the projected grid's (water.geometry = grid, the original's way) in
tests/reference/, the per-pixel solve's (the default) in tests/reference/pixel/. The wireframe
scene is the grid's alone: the per-pixel solve draws no water triangles.

When a change of look is intended, regenerate them, look at them, and say so in the commit:

    scripts/test.sh tests/test_reference_images.py --update-references

A failing comparison writes the render, the reference and their difference (x 8) to
out/reference-failures/ for a person to look at.

Tolerances, per image, in 8-bit levels: the mean absolute difference over all channels at most
MEAN_LEVELS, and at most OUTLIER_SHARE of the pixels off by more than OUTLIER_LEVELS in some channel.
The same machine renders byte-identical images; the slack is for another CPU's rasteriser rounding
differently (a few pixels on an edge flipping, a level here and there), not for a change of look.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from wgpu_ocean.params import ObjectParams, apply_overrides, default_scene
from wgpu_ocean.renderer import Renderer

SIZE = 160
MEAN_LEVELS = 0.25
OUTLIER_LEVELS = 16
OUTLIER_SHARE = 0.001
HERE = Path(__file__).resolve().parent
REFERENCE = HERE / "reference"
REFERENCE_FOLDERS = {"grid": REFERENCE, "pixel": REFERENCE / "pixel"}
FAILURES = HERE.parent / "out" / "reference-failures"
BOX = str(HERE / "data" / "box.obj")
# A smaller sky cube and grid keep the set fast; each scene is still every layer of the full frame.
FAST = ["sky.cubemap_size=128", "water.grid=257"]
OPEN_SEA = ["terrain.enabled=false"]
STEEP_WAVES = [
    "waves.0.amplitude=0.5", "waves.0.frequency=0.6", "waves.0.steepness=1", "waves.0.speed=1.2",
    "waves.1.amplitude=0.3", "waves.1.frequency=0.9", "waves.1.steepness=1", "waves.1.speed=0.8",
    "waves.2.amplitude=0.15", "waves.2.frequency=1", "waves.2.steepness=0.8", "waves.2.speed=2",
    "waves.2.direction=-0.4,1", "time=12.5",
]

# name: (overrides, objects, view mode, wireframe parts)
SCENES = {
    "day": ([], [], "final", ()),
    "day_open_sea": (OPEN_SEA, [], "final", ()),
    "sunrise_east": ([*OPEN_SEA, "sky.time_of_day=6.4", "camera.yaw=0", "camera.pitch=5"], [], "final", ()),
    "sunset_west": (["sky.time_of_day=17.6", "camera.yaw=180", "camera.pitch=5"], [], "final", ()),
    "night_stars": ([*OPEN_SEA, "sky.time_of_day=0.5", "camera.pitch=35"], [], "final", ()),
    "looking_up": ([*OPEN_SEA, "camera.pitch=89", "sky.time_of_day=10"], [], "final", ()),
    "straight_down": (["camera.position=0,8,75", "camera.pitch=-89"], [], "final", ()),
    "under_water": (["camera.position=0,-2.5,62", "camera.pitch=-5"], [], "final", ()),
    "under_water_looking_up": ([*OPEN_SEA, "camera.position=0,-3,70", "camera.pitch=40"], [], "final", ()),
    "overcast_fog": (["sky.overcast=0.8", "sky.cloud_proportion=0.8", "fog.color=[0.8, 0.85, 0.9, 0.6]",
                      "fog.near=0.1", "fog.far=0.6"], [], "final", ()),
    "steep_waves": ([*OPEN_SEA, *STEEP_WAVES, "camera.pitch=-8"], [], "final", ()),
    "object_through_water": ([*OPEN_SEA, "camera.position=0,3,72", "camera.pitch=-8"],
                             [((-3.0, 0.5, 62.0), (2.0, 5.0, 2.0), (0.8, 0.3, 0.2)),
                              ((3.0, -2.0, 62.0), (3.0, 3.0, 3.0), (0.9, 0.8, 0.2))], "final", ()),
    "view_reflection": ([], [], "reflection", ()),
    "view_refraction": ([], [], "refraction", ()),
    "view_depth": ([], [], "depth", ()),
    "view_normals": ([], [], "normals", ()),
    "view_fresnel": ([], [], "fresnel", ()),
    "view_alpha": ([], [], "alpha", ()),
    "wireframe": (["water.grid=33", "terrain.resolution=33"], [], "final", ("water", "terrain")),
}


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def render(renderer, name: str, geometry: str) -> np.ndarray:
    overrides, objects, view, wireframe = SCENES[name]
    scene = apply_overrides(default_scene(), [*FAST, f"water.geometry={geometry}", *overrides])
    scene.objects = [ObjectParams(path=BOX, position=p, scale=s, color=c) for p, s, c in objects]
    if wireframe and not renderer.can_wireframe:
        pytest.skip("this adapter has no polygon-mode-line")
    renderer.view_mode, renderer.wireframe = view, set(wireframe)
    try:
        return renderer.render(scene)[..., :3]
    finally:
        renderer.view_mode, renderer.wireframe = "final", set()


def compare(image: np.ndarray, reference: np.ndarray) -> dict:
    difference = np.abs(image.astype(np.int16) - reference.astype(np.int16))
    return {"mean": float(difference.mean()), "outliers": float(np.mean(difference.max(axis=2) > OUTLIER_LEVELS)),
            "max": int(difference.max()), "difference": difference}


CASES = [(geometry, name) for geometry in REFERENCE_FOLDERS for name in SCENES
         if geometry == "grid" or not SCENES[name][3]]


@pytest.mark.parametrize("geometry, name", CASES, ids=[f"{g}-{n}" for g, n in CASES])
def test_matches_reference(renderer, update_references, geometry, name):
    image = render(renderer, name, geometry)
    folder = REFERENCE_FOLDERS[geometry]
    path = folder / f"{name}.png"
    if update_references:
        folder.mkdir(parents=True, exist_ok=True)
        iio.imwrite(path, image)
        return
    assert path.exists(), f"no reference image {path}: run with --update-references (see this file's docstring)"
    reference = iio.imread(path)
    result = compare(image, reference)
    if result["mean"] > MEAN_LEVELS or result["outliers"] > OUTLIER_SHARE:
        FAILURES.mkdir(parents=True, exist_ok=True)
        iio.imwrite(FAILURES / f"{geometry}-{name}-render.png", image)
        iio.imwrite(FAILURES / f"{geometry}-{name}-reference.png", reference)
        iio.imwrite(FAILURES / f"{geometry}-{name}-difference.png",
                    np.clip(result["difference"] * 8, 0, 255).astype(np.uint8))
        pytest.fail(f"{geometry} {name}: mean difference {result['mean']:.3f} levels (allowed {MEAN_LEVELS}), "
                    f"{result['outliers']:.2%} of pixels off by more than {OUTLIER_LEVELS} (allowed "
                    f"{OUTLIER_SHARE:.1%}), worst {result['max']}; images in {FAILURES}")


def test_the_comparison_sees_a_small_change():
    """The tolerances let a rasteriser's rounding through but not a layer's change."""
    rng = np.random.default_rng(0)
    reference = rng.integers(0, 256, (SIZE, SIZE, 3), dtype=np.uint8)
    noisy = np.clip(reference.astype(int) + rng.integers(-1, 2, reference.shape) * (rng.random(reference.shape) < 0.2),
                    0, 255).astype(np.uint8)
    assert compare(noisy, reference)["mean"] <= MEAN_LEVELS
    shifted = np.clip(reference.astype(int) + 1, 0, 255).astype(np.uint8)  # a one-level shift of everything
    assert compare(shifted, reference)["mean"] > MEAN_LEVELS
    blotch = reference.copy()
    blotch[:8, :8] = 255 - blotch[:8, :8]  # a 64-pixel blotch
    assert compare(blotch, reference)["outliers"] > OUTLIER_SHARE
