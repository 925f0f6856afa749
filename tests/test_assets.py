"""Tests of the procedural assets: conventions, determinism, ranges, tiling and the cache."""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from wgpu_ocean.params import default_scene
from wgpu_ocean.assets import (
    asset,
    cache_path,
    cached,
    cube_face_directions,
    nebula_cubemap,
    noise_heightmap,
    sky_gradient,
    sky_intensity,
    star_cubemap,
    terrain_heightfield,
)
from wgpu_ocean.assets import cache as asset_cache
from wgpu_ocean.assets import sky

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


# --- the original's statistics ----------------------------------------------------------------
# The figures are the original's, measured on its own assets (REFERENCE.md, "The original's look,
# measured"); each test states its tolerance next to them.


def local_maxima(c: np.ndarray, threshold: float) -> int:
    """Texels above ``threshold`` not below any of their 8 neighbours (a flat top counts once:
    ties go to the first texel in raster order)."""
    h, w = c.shape
    p = np.pad(c, 1, constant_values=-np.inf)
    centre = p[1:-1, 1:-1]
    peak = centre > threshold
    for dy, dx in ((-1, -1), (-1, 0), (-1, 1), (0, -1)):
        peak &= centre > p[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
    for dy, dx in ((1, 1), (1, 0), (1, -1), (0, 1)):
        peak &= centre >= p[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
    return int(peak.sum())


# --- stars -----------------------------------------------------------------------------------

STAR_COUNTS = {0.3: 22000, 0.7: 3900}  # local maxima of C a 2048^2 face
STAR_COUNT_TOLERANCE = 0.10  # relative
STAR_LIT_FRACTION, STAR_LIT_TOLERANCE = 0.025, 0.003  # texels with C > 0.05


@pytest.fixture(scope="module")
def stars():
    return sky.star_catalogue(seed=1)


@pytest.mark.parametrize("face", [PX, NZ])
def test_stars_at_2048_have_the_originals_statistics(stars, face):
    c = sky_intensity(sky.star_face(stars, face, 2048))
    for threshold, count in STAR_COUNTS.items():
        assert abs(local_maxima(c, threshold) / count - 1.0) < STAR_COUNT_TOLERANCE, (threshold, local_maxima(c, threshold))
    assert abs(np.mean(c > 0.05) - STAR_LIT_FRACTION) < STAR_LIT_TOLERANCE, np.mean(c > 0.05)


def _face_light(catalogue, face, size):
    """A face's total linear light, in units of one 2048 texel (a texel of size S covers (2048/S)^2)."""
    _, linear = sky._star_light(catalogue, face, size)
    return sky._luma(linear).sum() * (sky.STAR_RESOLUTION / size) ** 2


@pytest.mark.parametrize("size", [64, 256])
def test_smaller_star_cubes_keep_the_light_per_solid_angle(stars, size):
    for face in (PX, PY, NZ):
        assert _face_light(stars, face, size) == pytest.approx(_face_light(stars, face, 2048), rel=0.02)


def test_star_cube_is_black_between_coloured_stars(stars):
    s = star_cubemap(128, seed=1)
    assert s.shape == (6, 128, 128, 4) and s.dtype == np.uint8 and np.all(s[..., 3] == 255)
    rgb = s[..., :3].astype(int)
    assert np.median(rgb) <= 2  # the faint stars' light, averaged over a texel of 16^2 of 2048's
    lit = rgb.max(-1) > 10
    r, b = rgb[..., 0][lit], rgb[..., 2][lit]
    assert np.mean(b > r + 5) > 0.05 and np.mean(r > b + 5) > 0.05  # bluish and warm stars
    per_face = lit.reshape(6, -1).sum(axis=1)  # uniform directions: a sixth of the stars each
    assert per_face.max() < 1.15 * per_face.min()


# --- nebula ----------------------------------------------------------------------------------

CLOUD_THRESHOLD = 0.4  # 1 - the default cloud proportion
FACE_MEAN_RANGE = (0.43, 0.73)  # of C, per face
FACE_ALPHA_RANGE = (0.07, 0.54)  # mean cloud alpha, per face
FACE_P90_RANGE = (0.18, 0.70)  # p90 of cloud alpha, per face
SKY_ALPHA, MAX_ALPHA = 0.27, 0.82
CORRELATION = {32: 0.90, 8: 0.61, 4: 0.34}  # at 1/32, 1/8, 1/4 of a face
RANGE_SLACK = 0.05  # the per-face figures: this far outside the original's range at most
ALPHA_TOLERANCE = 0.04
CORRELATION_TOLERANCE = 0.05


def within_face_correlation(c: np.ndarray, lag: int) -> float:
    """Pearson correlation of C with C shifted by ``lag`` texels, along rows and columns, per face, averaged."""
    rs = [np.corrcoef(a.ravel(), b.ravel())[0, 1] for f in c
          for a, b in ((f[:, :-lag], f[:, lag:]), (f[:-lag], f[lag:]))]
    return float(np.mean(rs))


def cloud_alpha(c: np.ndarray) -> np.ndarray:
    return np.clip((c - CLOUD_THRESHOLD) / (1.0 - CLOUD_THRESHOLD), 0.0, 1.0)


def inside(values, bounds, slack) -> bool:
    return bounds[0] - slack <= np.min(values) and np.max(values) <= bounds[1] + slack


def test_the_default_nebula_has_the_originals_statistics():
    size = 256  # the renderer's
    c = sky_intensity(nebula_cubemap(size, seed=default_scene().sky.seed))
    alpha = cloud_alpha(c).reshape(6, -1)
    assert inside(c.reshape(6, -1).mean(axis=1), FACE_MEAN_RANGE, RANGE_SLACK)
    assert inside(alpha.mean(axis=1), FACE_ALPHA_RANGE, RANGE_SLACK)
    assert inside(np.percentile(alpha, 90, axis=1), FACE_P90_RANGE, RANGE_SLACK)
    assert np.min(np.mean(c.reshape(6, -1) > CLOUD_THRESHOLD, axis=1)) > 0.68 - 0.1  # a veil over most of each face
    assert abs(alpha.mean() - SKY_ALPHA) < ALPHA_TOLERANCE
    assert abs(alpha.max() - MAX_ALPHA) < ALPHA_TOLERANCE  # never opaque
    for fraction, r in CORRELATION.items():
        assert abs(within_face_correlation(c, size // fraction) - r) < CORRELATION_TOLERANCE, fraction


def test_the_nebula_model_has_the_originals_statistics_on_average():
    """Over seeds: one sky's large shapes move its figures about (1/4 of a face holds a few of them),
    the model's mean must not."""
    size, seeds = 128, range(1, 7)
    skies = [sky_intensity(nebula_cubemap(size, seed=seed)) for seed in seeds]
    alpha = [cloud_alpha(c) for c in skies]
    assert abs(np.mean([a.mean() for a in alpha]) - SKY_ALPHA) < ALPHA_TOLERANCE / 2
    assert abs(np.mean([a.max() for a in alpha]) - MAX_ALPHA) < ALPHA_TOLERANCE
    for fraction, r in CORRELATION.items():
        mean = np.mean([within_face_correlation(c, size // fraction) for c in skies])
        assert abs(mean - r) < CORRELATION_TOLERANCE / 2, (fraction, mean)


def test_nebula_colour_carries_the_designed_intensity():
    n = nebula_cubemap(48, seed=1)
    assert n.shape == (6, 48, 48, 4) and n.dtype == np.uint8 and np.all(n[..., 3] == 255)
    # 8-bit colour quantisation moves C by well under 1/100.
    assert np.max(np.abs(sky_intensity(n) - sky.nebula_intensity(48, seed=1))) < 0.01
    # Tinted, not grey: blue/violet/pink means blue at least as strong as green on average.
    rgb = n[..., :3].astype(float)
    assert np.mean(np.abs(rgb[..., 2] - rgb[..., 1])) > 3
    assert np.mean(rgb[..., 2]) > np.mean(rgb[..., 1])


def test_nebula_is_seamless():
    c = sky_intensity(nebula_cubemap(64, seed=1))
    interior = np.mean(np.abs(np.diff(c[PX], axis=1)))
    seam = np.mean(np.abs(c[PX, :, -1] - c[NZ, :, 0]))  # +X right edge meets -Z left edge
    assert seam < 2.0 * interior


# --- sky gradient ----------------------------------------------------------------------------

# The original's stops (REFERENCE.md), u and hex display colour.
ORIGINAL_STOPS = [(0.0, "000000"), (0.2, "000000"), (0.25, "ff6600"), (0.275, "ff9955"), (0.3, "ffccaa"),
                  (0.325, "ffeeaa"), (0.35, "d5f6ff"), (0.5, "2ad4ff"), (0.65, "00ccff"), (0.675, "00aad4"),
                  (0.7, "0088aa"), (0.725, "006680"), (0.75, "004455"), (0.8, "000000"), (1.0, "000000")]


def sample_gradient(texture: np.ndarray, u: float) -> np.ndarray:
    """The GPU's linear filtering with clamp-to-edge, of a (width, 4) uint8 texture, in 0..1."""
    g = texture[:, :3] / 255.0
    x = min(max(u, 0.0), 1.0) * len(g) - 0.5
    i = int(np.floor(x))
    f = x - i
    return g[min(max(i, 0), len(g) - 1)] * (1 - f) + g[min(max(i + 1, 0), len(g) - 1)] * f


def test_sky_gradient_holds_the_originals_stops():
    u, colours = sky.gradient_stops()
    assert list(u) == [stop[0] for stop in ORIGINAL_STOPS]
    hexes = ["".join(f"{round(v * 255):02x}" for v in c) for c in colours]
    assert hexes == [stop[1] for stop in ORIGINAL_STOPS]


def test_sky_gradient_is_the_originals_texture():
    g = sky_gradient()
    assert g.shape == (4096, 4) and g.dtype == np.uint8 and np.all(g[:, 3] == 255)
    u, colours = sky.gradient_stops()
    centres = (np.arange(4096) + 0.5) / 4096
    expected = np.stack([np.interp(centres, u, colours[:, ch]) for ch in range(3)], axis=-1)
    assert np.max(np.abs(g[:, :3] / 255.0 - expected)) <= 0.5 / 255 + 1e-12  # piecewise linear, rounded
    # At 9 a.m. (L.y = sin 45 degrees): the original's peak and horizon colours, within 1/255.
    a1 = 0.25 * (np.sin(np.radians(45.0)) + 1.0)
    np.testing.assert_allclose(sample_gradient(g, a1), (0.494, 0.898, 1.0), atol=1.0 / 255)
    np.testing.assert_allclose(sample_gradient(g, 1.0 - a1), (0.084, 0.816, 1.0), atol=1.0 / 255)
    # Sunrise and sunset (L.y = 0): orange towards the sun; midnight black; clamped at the ends.
    np.testing.assert_allclose(sample_gradient(g, 0.25), (1.0, 0.4, 0.0), atol=1.0 / 255)
    assert np.all(g[0, :3] == 0) and np.all(g[-1, :3] == 0)
    np.testing.assert_array_equal(sample_gradient(g, -0.5), sample_gradient(g, 0.0))


def test_sky_gradient_reads_its_stops_from_the_toml(tmp_path, monkeypatch):
    toml = tmp_path / "sky_gradient.toml"
    toml.write_text('[[stop]]\nu = 0.0\ncolor = "000000"\n[[stop]]\nu = 1.0\ncolor = "ff0080"\n')
    monkeypatch.setattr(sky, "data_file", lambda *_: toml)
    g = sky_gradient(8).astype(int)
    # Texel centres u = 1/16 .. 15/16: red ramps linearly to 255, blue to 128, green stays 0.
    np.testing.assert_array_equal(g[:, 0], np.floor(255 * (np.arange(8) + 0.5) / 8 + 0.5))
    assert np.all(g[:, 1] == 0) and g[-1, 2] == round(128 * 15 / 16)
    toml.write_text('[[stop]]\nu = 0.5\ncolor = "00ff00"\n[[stop]]\nu = 0.2\ncolor = "zz0000"\n')
    with pytest.raises(ValueError, match="six hex digits"):
        sky_gradient(8)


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
    monkeypatch.setattr(asset_cache, "ASSET_VERSION", asset_cache.ASSET_VERSION + 1)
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

    monkeypatch.setattr(asset_cache.os, "replace", spy)
    cached("atom", {}, lambda: np.ones(5))
    assert len(seen) == 1

    # A failure at the last step leaves neither a final file nor a stray temp file.
    def broken(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(asset_cache.os, "replace", broken)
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


def test_cached_with_a_read_only_folder(cache, monkeypatch):
    """A folder refusing new files (read-only, or not ours): built every time, nothing left behind.
    Refused at file creation rather than by chmod, which does not stop root (as CI runs)."""
    cache.mkdir()

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    out = cached("ro", {}, lambda: np.ones(2))
    assert np.array_equal(out, np.ones(2)) and list(cache.iterdir()) == []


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


def test_the_disk_cache_keeps_its_most_recently_used_files_under_the_limit(cache, monkeypatch):
    # Three 1000-float64 files, their headers and checksum lines.
    monkeypatch.setattr(asset_cache, "CACHE_LIMIT_BYTES", 3 * (8000 + asset_cache.CHECKSUM_LINE) + 400)
    for seed in range(3):
        cached("seeded", {"seed": seed}, lambda: np.zeros(1000))
    for i, seed in enumerate(range(3)):  # seed 0 oldest
        os.utime(cache_path("seeded", {"seed": seed}), ns=(10**18 + i, 10**18 + i))
    cached("seeded", {"seed": 0}, lambda: pytest.fail("a hit must not rebuild"))  # used again: now the newest
    cached("seeded", {"seed": 3}, lambda: np.zeros(1000))  # over the limit: the least recently used goes
    left = {seed for seed in range(4) if cache_path("seeded", {"seed": seed}).exists()}
    assert left == {0, 2, 3}


def test_a_file_larger_than_the_limit_is_still_kept(cache, monkeypatch):
    monkeypatch.setattr(asset_cache, "CACHE_LIMIT_BYTES", 100)
    cached("big", {}, lambda: np.zeros(1000))
    cached("bigger", {}, lambda: np.zeros(2000))
    assert not cache_path("big", {}).exists() and cache_path("bigger", {}).exists()


def test_the_cache_folder_is_wgpu_ocean_cache_first_then_the_platforms(monkeypatch, tmp_path):
    monkeypatch.setenv("WGPU_OCEAN_CACHE", str(tmp_path / "mine"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert asset_cache.cache_dir() == tmp_path / "mine"
    monkeypatch.setenv("WGPU_OCEAN_CACHE", "")  # empty: as if unset
    if sys.platform.startswith("linux"):
        assert asset_cache.cache_dir() == tmp_path / "xdg" / "wgpu-ocean"  # XDG_CACHE_HOME honoured
        monkeypatch.delenv("XDG_CACHE_HOME")
        assert asset_cache.cache_dir() == Path.home() / ".cache" / "wgpu-ocean"
def test_a_damaged_cache_file_is_rebuilt_with_one_line(cache, capsys):
    """Half of a cached file zeroed in place (same size, still a loadable .npy): the checksum finds it."""
    cached("damaged", {}, lambda: np.arange(1000, dtype=np.float64))
    path = cache_path("damaged", {})
    data = bytearray(path.read_bytes())
    data[len(data) // 2:-asset_cache.CHECKSUM_LINE] = bytes(len(data) // 2 - asset_cache.CHECKSUM_LINE)
    path.write_bytes(bytes(data))
    assert np.load(path).shape == (1000,), "numpy alone would read the zeros as the asset"
    out = cached("damaged", {}, lambda: np.arange(1000, dtype=np.float64))
    assert np.array_equal(out, np.arange(1000))
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "does not match its checksum: rebuilding it" in err[0] and str(path) in err[0], err
    cached("damaged", {}, lambda: pytest.fail("the rebuilt file is good again"))


def test_a_fifo_in_the_cache_does_not_hang_the_reader(cache, capsys):
    cache.mkdir()
    os.mkfifo(cache_path("fifo", {}))
    out = cached("fifo", {}, lambda: np.ones(3))  # a blocking open would wait here for ever
    assert np.array_equal(out, np.ones(3)) and cache_path("fifo", {}).is_file()
    assert "is not a regular file: rebuilding it" in capsys.readouterr().err
