"""The storm and the breeze solved per pixel against the first crossing of their folded sea.

Their choppy crests fold (the twin's horizontal_gain is above 1), so a horizontal position may lie
under several sheets; fold_reference.folded_first_crossing finds the nearest crossing of the sea as
drawn (the FFT's float64 grid at full detail) along the ray's curve in rest space, whatever the
sheets. Each scene's rays, a lattice from 2 rows below its horizon to the bottom of a 512-pixel
view (within its far plane), are scored by the geometric error on screen (reference.pixel_error's
measure) for the per-pixel solve (wgsl/ray_surface.wgsl, read back) and the projected grid (the
depth it draws). Measured (16x16 rays, lavapipe): storm pixel median 0.03 px, p90 3.0, grid median
21 px, p90 48; breeze pixel 0.04 / 0.41, grid 0.06 / 0.74; at this 10x10 lattice the storm's p90
was 7.9 px, and 12.4 with the bound waves (issue 20: taller, sharper crests, whose tips 2 to 8 rows
below the horizon the solve missed), 1.11 since it meets grazing crests (breeze 1.14 then 0.44),
while the storm's grid, on the bound waves' taller slab, came to median 0.06 px, p90 1.1 (21.8 and
58 on the linear sea's slab); on no ray was the first crossing met in rest order behind a nearer one (a fold in front), on 11 % (storm) and 3 % (breeze) the ray crosses
the sea more than once.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fold_reference import GridSea, folded_first_crossing
from wgpu_ocean.params import apply_overrides
from wgpu_ocean.params.toml_io import load_scene
from wgpu_ocean.readback import RayReadback
from wgpu_ocean.reference import pixel_angle, pixel_rays
from wgpu_ocean.renderer import Renderer

SCENES = Path(__file__).resolve().parent.parent / "scenes"
SIZE = 512
LATTICE = 10
# name: (pixel median, pixel p90) bounds, from the figures above at this lattice.
BOUNDS = {"storm": (0.1, 3.0), "breeze": (0.1, 1.5)}


@pytest.fixture(scope="module")
def renderer(gpu):
    return Renderer(SIZE, SIZE, ctx=gpu)


def lattice_rays(camera):
    """Pixel centres from 2 rows below the horizon to the bottom, LATTICE rows of LATTICE."""
    horizon = camera.horizon_row(SIZE)
    rows = np.floor(np.concatenate([horizon + np.array([2.0, 4.0, 8.0, 16.0]),
                                    np.linspace(horizon + 32, SIZE - 1, LATTICE - 4)])) + 0.5
    x, y = np.meshgrid((np.arange(LATTICE) + 0.5) * SIZE / LATTICE, rows)
    return x.ravel(), y.ravel()


def screen_error(normals, dirs, exact, measured, angle):
    """reference.pixel_error's measure with the reference's own normals (the sheet it met)."""
    cos = np.abs(np.sum(normals * dirs, axis=1))
    return np.abs(measured - exact) * cos * np.sqrt(np.maximum(1.0 - cos ** 2, 0.0)) / (exact * angle)


@pytest.mark.parametrize("name", ["storm", "breeze"])
def test_the_pixel_solve_meets_the_folded_sea_first(renderer, name):
    # The spectrum sea's folds alone: the breeze's ripples (an added component, test_ripples.py) off.
    scene = apply_overrides(load_scene(SCENES / f"{name}.toml"), ["ripples.strength=0"])
    camera = renderer.camera(scene)
    x, y = lattice_rays(camera)
    dirs = pixel_rays(camera, SIZE, SIZE, x, y)
    t_near = camera.near / (dirs @ camera.forward)
    eye = camera.local_position
    renderer.render(apply_overrides(scene, ["water.geometry=pixel"]))  # the spectrum's textures at the scene's time
    state = renderer.frame(scene).surface
    exact, normals, crossings, _ = folded_first_crossing(GridSea(state), state.height_range, eye, dirs, t_near,
                                                         camera.far, state.horizontal)
    hit, t, _, _ = RayReadback(renderer).hits(scene, eye, dirs, t_near, height=SIZE)
    renderer.render(apply_overrides(scene, ["water.geometry=grid"]))
    depth = renderer.read_depth()[y.astype(int), x.astype(int)]
    t_grid = camera.near / np.where(depth > 0, depth, np.nan) / (dirs @ camera.forward)

    water = np.isfinite(exact)
    assert water.mean() > 0.6 and (hit[water]).all()  # the rest lie beyond the far plane
    angle = pixel_angle(camera, SIZE)
    pixel = screen_error(normals[water], dirs[water], exact[water], t[water], angle)
    grid = screen_error(normals[water], dirs[water], exact[water], t_grid[water], angle)
    median, p90 = BOUNDS[name]
    assert np.median(pixel) < median and np.percentile(pixel, 90) < p90, \
        f"pixel median {np.median(pixel):.3f} px, p90 {np.percentile(pixel, 90):.2f}"
    assert np.median(pixel) < max(np.nanmedian(grid), 0.1), "the grid meets the sea closer than the solve"
    # Rays that cross the sea more than once are there (the reference tells them apart).
    assert (crossings[water] > 1).any()


# The storm from its deck (6 m, level) at t = 120: the twin's highest crest within 400 m, 7.33 m,
# stands there (camera-relative x, z), 368 m away (1.3 m, two pixels of a 640-row view, above the eye).
CREST_TIME = 120.0
CREST_AT = np.array([-330.0, -162.0])
CREST_HEIGHT = 640
# Elevations from level (rad) of rays towards it: below level the sea behind lies 3-6 km away,
# above it nothing. The twin meets all four at 353-359 m; the solve at most 1.7 m off (+2 mrad
# and up pass within a pixel of the tip, which the footprint's filtering legitimately lowers).
CREST_ELEVATIONS = np.array([-2e-3, -1e-3, 0.0, 1e-3])


def test_rays_towards_a_crest_above_the_eye_meet_it(renderer):
    """From an eye inside the slab, grazing rays meet a crest standing above the eye (issue 20: from
    the deck the solve missed it, so no crest broke the horizon line)."""
    scene = apply_overrides(load_scene(SCENES / "storm.toml"), ["camera.pitch=0", f"time={CREST_TIME}"])
    renderer.render(scene)
    camera = renderer.camera(scene)
    state = renderer.frame(scene).surface
    eye = camera.local_position
    towards = np.array([CREST_AT[0], 0.0, CREST_AT[1]]) / np.linalg.norm(CREST_AT)
    dirs = towards * np.cos(CREST_ELEVATIONS)[:, None] + np.outer(np.sin(CREST_ELEVATIONS), [0.0, 1.0, 0.0])
    t_near = np.full(len(dirs), camera.near)
    exact, _, _, _ = folded_first_crossing(GridSea(state), state.height_range, eye, dirs, t_near, 1000.0,
                                           state.horizontal)
    crest = np.linalg.norm(CREST_AT)
    assert (np.abs(exact - crest) < 0.05 * crest).all(), f"the twin's crossings {exact}"
    hit, t, _, _ = RayReadback(renderer).hits(scene, eye, dirs, t_near, height=CREST_HEIGHT)
    assert hit.all() and (np.abs(t - exact) < 5.0).all(), f"solve {t} against the twin's {exact}"


def test_the_grid_sea_is_the_spectrum_drawn():
    """GridSea (the FFT's grid, bilinear) against the exact Fourier sum: within the textures'
    sampling error (storm: 0.09 m at most of a 7 m sea over 12 points)."""
    from wgpu_ocean.surface import twin

    state = twin(load_scene(SCENES / "storm.toml"))
    rest = np.random.default_rng(3).uniform(-60.0, 60.0, (12, 2))
    fields = GridSea(state).fields(rest)
    drawn = np.stack([rest[:, 0] + fields[:, 0], fields[:, 1], rest[:, 1] + fields[:, 2]], axis=1)
    assert np.abs(drawn - state.positions(rest)).max() < 0.15


class Trochoid:
    """One wave along x beyond the looping limit (k r = 1.5): x = a - r sin(k a), y = r cos(k a).
    Each crest is a loop: its front (rest a < 0) lies behind its back (a > 0), so a level ray from
    the trough before it meets the back's sheet first, at x = a - r sin(k a), a = acos(y / r) / k."""

    r, k = 1.0, 1.5
    finest_texel = 0.05

    def fields(self, rest):
        a = rest[:, 0]
        out = np.zeros((len(rest), 8))
        out[:, 0], out[:, 1] = -self.r * np.sin(self.k * a), self.r * np.cos(self.k * a)
        out[:, 4], out[:, 6] = -self.r * self.k * np.sin(self.k * a), -self.r * self.k * np.cos(self.k * a)
        return out


def test_the_reference_meets_the_nearest_sheet_of_a_loop():
    sea = Trochoid()
    heights = np.array([0.3, 0.6, 0.9])
    eye_x = -np.pi / sea.k  # over the trough before the crest at x = 0
    dirs = np.tile([[1.0, 0.0, 0.0]], (len(heights), 1))
    found = [folded_first_crossing(sea, (-1.0, 1.0), [eye_x, y, 0.0], dirs[:1], 0.0, 2 * np.pi / sea.k, 1.0)
             for y in heights]
    a = np.arccos(heights / sea.r) / sea.k
    back, front = a - sea.r * np.sin(sea.k * a), -a + sea.r * np.sin(sea.k * a)
    assert (back < front).all()  # the loop: the back's sheet nearer the eye
    for (t, _, crossings, met_first), near, far in zip(found, back - eye_x, front - eye_x):
        assert t[0] == pytest.approx(near, abs=1e-6) and met_first[0] == pytest.approx(far, abs=1e-6)
        assert crossings[0] >= 2
