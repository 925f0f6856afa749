"""Tests of the procedural assets: conventions, determinism, ranges, tiling and the cache."""

from __future__ import annotations

import hashlib
import os

import numpy as np
import pytest

from wgpu_ocean import assets
from wgpu_ocean.colour import linear_to_srgb, srgb_to_linear
from wgpu_ocean.assets import (
    asset,
    cache_path,
    cached,
    cube_face_directions,
    nebula_cubemap,
    noise_heightmap,
    sky_gradient,
    star_cubemap,
    terrain_heightfield,
)

PX, NX, PY, NY, PZ, NZ = range(6)


# --- cube-map convention -----------------------------------------------------------------


def _literal_table(size: int) -> np.ndarray:
    """The Vulkan cube-map table exactly as written in the brief, unnormalised."""
    c = 2.0 * (np.arange(size) + 0.5) / size - 1.0
    v, u = np.meshgrid(c, c, indexing="ij")
    one = np.ones_like(u)
    faces = [
        (one, -v, -u),  # +X
        (-one, -v, u),  # -X
        (u, one, v),  # +Y
        (u, -one, -v),  # -Y
        (u, -v, one),  # +Z
        (-u, -v, -one),  # -Z
    ]
    return np.stack([np.stack(f, axis=-1) for f in faces])


@pytest.mark.parametrize("size", [1, 2, 7, 16])
def test_cube_directions_match_the_vulkan_table(size):
    d = cube_face_directions(size)
    assert d.shape == (6, size, size, 3) and d.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0, atol=1e-15)
    lit = _literal_table(size)
    lit = lit / np.linalg.norm(lit, axis=-1, keepdims=True)
    np.testing.assert_array_equal(d, lit)


def test_cube_direction_landmarks():
    d = cube_face_directions(1)  # one texel per face: its centre is the face axis
    np.testing.assert_array_equal(d[:, 0, 0], np.array(
        [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float))
    d = cube_face_directions(32)
    assert np.all(d[PY, 0, :, 2] < -0.5)  # +Y: the top row points towards -Z
    assert np.all(d[PY, -1, :, 2] > 0.5)  # ... and the bottom row towards +Z
    assert np.all(np.sign(d[PZ, 0, 0]) == [-1, 1, 1])  # +Z top-left texel is (-, +, +)
    assert np.all(np.sign(d[PX, 0, 0]) == [1, 1, 1])  # +X top-left texel is (+, +, +)
    assert np.all(d[PX, :, -1, 2] < -0.5)  # +X right column points towards -Z


def test_cube_faces_meet_at_their_edges():
    size = 16
    d = cube_face_directions(size)
    # Explicit shared edges, from the table: +X right column = -Z left column (row by row),
    # +Y top row = -Z top row reversed, +Z right column = +X left column.
    tol = 1.5 / size  # texel spacing at an edge is about 1/size radians
    for a, b in [
        (d[PX, :, -1], d[NZ, :, 0]),
        (d[PY, 0, :], d[NZ, 0, ::-1]),
        (d[PZ, :, -1], d[PX, :, 0]),
        (d[NY, -1, :], d[NZ, -1, ::-1]),
    ]:
        gap = np.linalg.norm(a - b, axis=-1)
        assert np.all(gap < tol) and np.all(gap > 0.5 / size)
    # Every edge texel of every face has a texel of another face within about one texel
    # (no gaps or overlaps anywhere around the cube).
    for f in range(6):
        edge = np.concatenate([d[f, 0], d[f, -1], d[f, :, 0], d[f, :, -1]])
        others = np.concatenate([d[g].reshape(-1, 3) for g in range(6) if g != f])
        nearest = np.min(np.linalg.norm(edge[:, None] - others[None], axis=-1), axis=1)
        assert nearest.max() < tol and nearest.min() > 0.5 / size


def test_face_major_axis_selects_the_face():
    # Each texel direction's largest component is its face's axis with the face's sign:
    # exactly how the GPU picks the face when sampling, so texels land on their own face.
    d = cube_face_directions(24)
    axis = np.argmax(np.abs(d), axis=-1)
    sign = np.take_along_axis(d, axis[..., None], -1)[..., 0] > 0
    for f in range(6):
        assert np.all(axis[f] == f // 2)
        assert np.all(sign[f] == (f % 2 == 0))


# --- determinism ---------------------------------------------------------------------------

SMALL = [
    (star_cubemap, dict(size=32)),
    (nebula_cubemap, dict(size=32)),
    (noise_heightmap, dict(size=32)),
    (terrain_heightfield, dict(resolution=33)),
]


@pytest.mark.parametrize("build,kwargs", SMALL, ids=lambda x: getattr(x, "__name__", ""))
def test_same_seed_same_bits_other_seed_differs(build, kwargs):
    a, b = build(seed=5, **kwargs), build(seed=5, **kwargs)
    assert a.dtype == b.dtype and np.array_equal(a, b)
    c = build(seed=6, **kwargs)
    assert not np.array_equal(a, c)


def test_exact_arithmetic_assets_have_pinned_bits():
    # noise_heightmap and terrain_heightfield use only exact IEEE operations, so their bytes
    # are the same on every machine; a change here means ASSET_VERSION must be bumped.
    def digest(a):
        return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()[:16]

    assert digest(noise_heightmap(32, seed=3)) == NOISE_32_DIGEST
    assert digest(terrain_heightfield(33, seed=7)) == TERRAIN_33_DIGEST


NOISE_32_DIGEST = "eab9b1a39221ff12"
TERRAIN_33_DIGEST = "69491ce2911866d0"


# --- stars -----------------------------------------------------------------------------------


def test_star_cubemap_shape_background_and_stars():
    size = 128
    s = star_cubemap(size, seed=1)
    assert s.shape == (6, size, size, 4) and s.dtype == np.uint8
    assert np.all(s[..., 3] == 255)
    rgb = s[..., :3].astype(int)
    bg = np.median(rgb.reshape(-1, 3), axis=0)
    assert np.all(bg > 0) and np.all(bg < 12)  # faint, not pure black
    lit = rgb.max(-1) > bg.max() + 10
    assert 0.005 < lit.mean() < 0.3  # a sparse field, not a wash
    assert rgb.max() == 255 and np.percentile(rgb.max(-1)[lit], 50) < 120  # few bright, many faint
    # Colour temperature varies: among lit texels some are bluish, some warm.
    r, b = rgb[..., 0][lit], rgb[..., 2][lit]
    assert np.mean(b > r + 5) > 0.05 and np.mean(r > b + 5) > 0.05
    # Uniform directions: every face gets about a sixth of the stars.
    per_face = lit.reshape(6, -1).sum(axis=1)
    assert per_face.max() < 1.4 * per_face.min()


def test_star_dots_are_small():
    s = star_cubemap(128, seed=2)[..., :3].max(-1).astype(int)
    bg = np.median(s)
    # A faint star (peak just above background) must not light more than a few texels:
    # its 3x3 neighbourhood already holds most of its light.
    f, j, i = np.unravel_index(np.argmax(np.where(s > bg + 30, -s, -1000)), s.shape)
    assert s[f, j, i] > bg + 30
    lit = s[f, max(j - 4, 0): j + 5, max(i - 4, 0): i + 5] > bg + 3
    assert 1 <= lit.sum() <= 16


# --- nebula ----------------------------------------------------------------------------------


def _renderer_intensity(rgba: np.ndarray) -> np.ndarray:
    """C as the sky pass computes it: sRGB-encode(Rec.709 luma(linear colour))."""
    lin = srgb_to_linear(rgba[..., :3] / 255.0)
    return linear_to_srgb(assets._luma(lin))


def test_nebula_intensity_is_spread_over_0_1():
    n = nebula_cubemap(48, seed=1)
    assert n.shape == (6, 48, 48, 4) and n.dtype == np.uint8 and np.all(n[..., 3] == 255)
    c = _renderer_intensity(n)
    assert 0.5 < np.mean(c > 0.4) < 0.7  # default cloud proportion 0.6 covers ~60%
    lo, hi = np.percentile(c, [5, 95])
    assert lo < 0.1 and hi > 0.9
    # Tinted, not grey: blue/violet/pink means blue at least as strong as green on average.
    rgb = n[..., :3].astype(float)
    assert np.mean(np.abs(rgb[..., 2] - rgb[..., 1])) > 3
    assert np.mean(rgb[..., 2]) > np.mean(rgb[..., 1])


def test_nebula_has_structure_and_is_seamless():
    c = _renderer_intensity(nebula_cubemap(64, seed=1))
    interior = np.mean(np.abs(np.diff(c[PX], axis=1)))
    seam = np.mean(np.abs(c[PX, :, -1] - c[NZ, :, 0]))  # +X right edge meets -Z left edge
    assert seam < 2.0 * interior
    # Large-scale structure: a face's halves differ far more than neighbouring texels do.
    assert np.std(c.reshape(6, -1).mean(axis=1)) > interior


# --- sky gradient ----------------------------------------------------------------------------


def _texel(width: int, sun_height: float, half: str) -> int:
    if half == "peak":  # left half, u = (L.y + 1) / 4, kept inside the half at L.y = 1
        return min(int((sun_height + 1.0) / 4.0 * width), width // 2 - 1)
    return min(int((3.0 - sun_height) / 4.0 * width), width - 1)


def test_sky_gradient_layout_and_colours():
    w = 256
    g = sky_gradient(w)
    assert g.shape == (w, 4) and g.dtype == np.uint8 and np.all(g[:, 3] == 255)
    rgb = g[:, :3].astype(int)

    def peak(h):
        return rgb[_texel(w, h, "peak")]

    def horizon(h):
        return rgb[_texel(w, h, "horizon")]

    assert peak(-1.0).sum() < 40 and peak(-1.0)[2] > peak(-1.0)[0]  # deep navy
    assert peak(1.0).sum() > 4 * peak(-1.0).sum()  # night darker than noon
    assert peak(1.0)[2] > peak(1.0)[0] + 80  # strong blue at noon
    assert horizon(-1.0).sum() < horizon(1.0).sum() / 4  # dark horizon at night
    assert horizon(1.0).min() > 180  # pale blue-white horizon at noon
    sunrise = horizon(0.05)
    assert sunrise[0] > sunrise[2] + 80  # orange/red horizon near sunrise ...
    assert horizon(1.0)[0] <= horizon(1.0)[2]  # ... but not at noon
    # The two halves run in opposite directions: u = 0.5 is noon for the horizon half.
    assert rgb[w // 2].sum() > rgb[w - 1].sum()


def test_sky_gradient_interpolates_the_toml_stops(tmp_path, monkeypatch):
    toml = tmp_path / "sky_gradient.toml"
    toml.write_text(
        "[[peak]]\nsun_height = -1.0\ncolor = [0.0, 0.0, 0.0]\n"
        "[[peak]]\nsun_height = 1.0\ncolor = [1.0, 0.0, 0.0]\n"
        "[[horizon]]\nsun_height = -1.0\ncolor = [0.0, 1.0, 0.0]\n"
        "[[horizon]]\nsun_height = 1.0\ncolor = [0.0, 0.0, 1.0]\n"
    )
    monkeypatch.setattr(assets, "data_file", lambda *_: toml)
    g = sky_gradient(8).astype(int)
    # Left texel centres u = 1/16 .. 7/16 -> sun heights -0.75 .. 0.75, red ramps linearly.
    np.testing.assert_array_equal(g[:4, 0], np.floor(255 * np.array([1, 3, 5, 7]) / 8 + 0.5))
    assert np.all(g[:4, 1:3] == 0)
    # Right half: u = 9/16 -> sun height 0.75 (mostly blue), u = 15/16 -> -0.75 (mostly green).
    assert g[4, 2] > g[4, 1] and g[7, 1] > g[7, 2] and np.all(g[4:, 0] == 0)


# --- height fields ---------------------------------------------------------------------------


BUMP_STD = 0.20
BUMP_RANGE = (-0.65, 0.62)
BUMP_RANGE_TOLERANCE = 0.07
BUMP_AUTOCORRELATION, BUMP_AUTOCORRELATION_TOLERANCE = 0.83, 0.03  # at a lag of 12 texels


def test_noise_heightmap_has_the_originals_spread_and_smoothness():
    h = noise_heightmap()
    assert h.shape == (512, 512) and h.dtype == np.float32
    n = h.astype(np.float64) * 2.0 - 1.0  # as the shader maps it
    assert abs(n.mean()) < 1e-6 and abs(n.std() - BUMP_STD) < 1e-6
    assert abs(n.min() - BUMP_RANGE[0]) < BUMP_RANGE_TOLERANCE and abs(n.max() - BUMP_RANGE[1]) < BUMP_RANGE_TOLERANCE
    lag12 = np.mean([np.corrcoef(n.ravel(), np.roll(n, 12, axis=a).ravel())[0, 1] for a in (0, 1)])
    assert abs(lag12 - BUMP_AUTOCORRELATION) < BUMP_AUTOCORRELATION_TOLERANCE
    # Power by whole cycles per tile (radial): its peak at 2 to 4, and most of it from 1.5 to 4.5.
    power = np.abs(np.fft.fft2(n)) ** 2
    k = np.fft.fftfreq(512) * 512
    radius = np.hypot(*np.meshgrid(k, k))
    rings = np.array([power[np.abs(radius - r) < 0.5].sum() for r in range(1, 33)])
    assert 2 <= np.argmax(rings) + 1 <= 4
    assert power[(radius >= 1.5) & (radius < 4.5)].sum() > 0.6 * power[radius > 0.5].sum()


def test_noise_heightmap_tiles():
    h = noise_heightmap(64, seed=3)
    for axis in (0, 1):
        interior = np.mean(np.abs(np.diff(h, axis=axis)))
        wrap = np.mean(np.abs(np.take(h, 0, axis=axis) - np.take(h, -1, axis=axis)))
        assert wrap < 1.5 * interior
        # ... and not trivially: opposite edges are not copies of each other.
        assert wrap > 0.3 * interior


def test_terrain_heightfield_is_an_island():
    n = 129
    t = terrain_heightfield(n, seed=7)
    assert t.shape == (n, n) and t.dtype == np.float32
    assert t.max() == np.float32(1.0)
    border = np.concatenate([t[0], t[-1], t[:, 0], t[:, -1]])
    assert border.max() < 0 and abs(border.mean() + 0.35) < 0.03
    c = n // 2
    assert t[c, c] > 0.3
    j, i = np.unravel_index(np.argmax(t), t.shape)
    assert abs(j - c) < n // 4 and abs(i - c) < n // 4  # peak near the centre
    assert 0.30 <= np.mean(t > 0) <= 0.45


# --- cache and asset() -----------------------------------------------------------------------


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("WGPU_OCEAN_CACHE", str(folder))
    return folder


def test_cached_round_trip(cache):
    calls = []

    def build():
        calls.append(1)
        return np.arange(12, dtype=np.float32).reshape(3, 4)

    a = cached("thing", {"n": 3}, build)
    b = cached("thing", {"n": 3}, build)
    assert len(calls) == 1 and np.array_equal(a, b) and b.dtype == np.float32
    assert cache_path("thing", {"n": 3}).parent == cache
    assert cache_path("thing", {"n": 3}).is_file()
    assert cache_path("thing", {"n": 4}) != cache_path("thing", {"n": 3})
    assert sorted(p.name for p in cache.iterdir()) == [cache_path("thing", {"n": 3}).name]


def test_cache_key_includes_asset_version(cache, monkeypatch):
    before = cache_path("thing", {"n": 3})
    monkeypatch.setattr(assets, "ASSET_VERSION", assets.ASSET_VERSION + 1)
    assert cache_path("thing", {"n": 3}) != before


def test_cached_writes_atomically(cache, monkeypatch):
    seen = []
    real_replace = os.replace

    def spy(src, dst):
        # The final name must not exist until the complete temp file is moved onto it.
        assert not os.path.exists(dst)
        assert os.path.dirname(os.path.abspath(src)) == os.path.dirname(os.path.abspath(dst))
        assert np.array_equal(np.load(src), np.ones(5))
        seen.append(dst)
        real_replace(src, dst)

    monkeypatch.setattr(assets.os, "replace", spy)
    cached("atom", {}, lambda: np.ones(5))
    assert len(seen) == 1

    # A failure at the last step leaves neither a final file nor a stray temp file.
    def broken(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(assets.os, "replace", broken)
    out = cached("atom2", {}, lambda: np.zeros(3))
    assert np.array_equal(out, np.zeros(3))
    assert not cache_path("atom2", {}).exists()
    assert [p.name for p in cache.iterdir()] == [cache_path("atom", {}).name]


def test_cached_rebuilds_a_corrupt_file(cache):
    path = cache_path("bad", {})
    path.parent.mkdir(parents=True)
    path.write_bytes(b"\x93NUMPY truncated")
    out = cached("bad", {}, lambda: np.full(4, 7.0))
    assert np.array_equal(out, np.full(4, 7.0))
    assert np.array_equal(np.load(path), np.full(4, 7.0))


def test_cached_without_a_usable_folder(tmp_path, monkeypatch):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("WGPU_OCEAN_CACHE", str(blocker / "cache"))  # cannot be created
    calls = []
    for _ in range(2):
        out = cached("x", {}, lambda: calls.append(1) or np.ones(2))
        assert np.array_equal(out, np.ones(2))
    assert len(calls) == 2


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="needs a non-root POSIX user")
def test_cached_with_a_read_only_folder(cache):
    cache.mkdir()
    cache.chmod(0o555)
    try:
        out = cached("ro", {}, lambda: np.ones(2))
        assert np.array_equal(out, np.ones(2)) and list(cache.iterdir()) == []
    finally:
        cache.chmod(0o755)


def test_asset_dispatch_fills_defaults_and_caches(cache):
    a = asset("noise", size=32)
    assert np.array_equal(a, noise_heightmap(32))
    b = asset("noise", size=32, seed=3)  # the default seed: same cache file
    assert np.array_equal(a, b)
    assert len(list(cache.iterdir())) == 1
    assert np.array_equal(asset("terrain", resolution=17, seed=2), terrain_heightfield(17, 2))
    assert np.array_equal(asset("sky_gradient", width=16), sky_gradient(16))
    assert len(list(cache.iterdir())) == 2  # the gradient is not cached
    with pytest.raises(KeyError):
        asset("moon")
    with pytest.raises(TypeError):
        asset("stars", colour="red")
