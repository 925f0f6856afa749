"""Redraw the spectrum sea's pictures in docs/images (the README's sea-states sheet, the storm from
its deck and from 1500 m) from the shipped scenes, so a change to the sea's look is one command:

    .venv/bin/python scripts/doc_images.py            # writes docs/images/
    .venv/bin/python scripts/doc_images.py OUT_FOLDER

The default view's pair and the bay clip's contact sheet have their own commands (docs/commands.md).
"""

from __future__ import annotations

import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np

from wgpu_ocean.params import apply_overrides, load_scene
from wgpu_ocean.renderer import Renderer

SHEET_SCENES = ("calm", "breeze", "storm")
SHEET_TILE = (320, 200)
SHEET_TIME = "time=5"
SHEET_GAP_PX = 4
FROM_1500_M = ("camera.position=[0, 1500, 0]", "camera.pitch=-89", "camera.far=5000")


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    width, height = SHEET_TILE
    renderer = Renderer(width, height)
    tiles = [renderer.render(apply_overrides(load_scene(name), [SHEET_TIME]))[..., :3] for name in SHEET_SCENES]
    gap = np.full((height, SHEET_GAP_PX, 3), 255, np.uint8)
    sheet = [part for tile in tiles for part in (tile, gap)][:-1]
    iio.imwrite(out / "sea_states.png", np.concatenate(sheet, axis=1))
    storm = load_scene("storm")
    iio.imwrite(out / "storm_deck.png", Renderer(640, 360).render(storm)[..., :3])
    iio.imwrite(out / "storm_1500.png", Renderer(512, 512).render(apply_overrides(storm, list(FROM_1500_M)))[..., :3])
    print(f"wrote sea_states.png, storm_deck.png and storm_1500.png to {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "docs" / "images")
