"""The spectrum sea (issue 12): physics, cascades, the float64 twin, and the GPU FFT against it.

Sizes are small (N = 64 or 128) so the file stays fast; the GPU checks read back the very textures
the water samples (every mip level) and the sampling chunk (spectrum_surface.wgsl) through a compute
read-back.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from wgpu_ocean.params import FoamParams, ParamError, SpectrumParams, apply_overrides, default_scene, param_specs
from wgpu_ocean.spectrum.foam import Foam
from wgpu_ocean.surface.spectrum_fft import SpectrumFFT
from wgpu_ocean.surface.spectrum_fft_wgsl import STEPS, expand_unrolled, fft_bindings, fft_source, live_blocks
from wgpu_ocean.spectrum import SpectrumModel, band_edges, jacobian, surface_normals, tick
from wgpu_ocean.spectrum.cascades import patch_lengths
from wgpu_ocean.bench import spectrum as spectrum_bench
from wgpu_ocean.spectrum import physics
from wgpu_ocean.surface.spectrum_readback import SpectrumReadback

SMALL = dict(resolution=64)
# GPU float32 FFT against the float64 twin: the error of sums of N^2 float32 products, ~1e-7 of
# the field's scale; these leave an order of magnitude of room.
HEIGHT_TOLERANCE = 1e-5  # of the significant wave height (the issue asks 1e-3)
SLOPE_TOLERANCE = 1e-5  # slopes and Jacobian terms are dimensionless
# Half floats (the fallback format): lavapipe truncates, so up to one unit in the last place.
HALF_ULP = 2.0 ** -10
# Texture filtering weights have 8 fractional bits on lavapipe (Vulkan's subTexelPrecisionBits).
FILTER_WEIGHT_STEP = 2.0 ** -8


def spectrum(**changes) -> SpectrumParams:
    return dataclasses.replace(SpectrumParams(), **{**SMALL, **changes})


@pytest.fixture(scope="module")
def fft(gpu):
    return SpectrumFFT(gpu.device)


def update(fft, params, t):
    encoder = fft.device.create_command_encoder()
    recorded = fft.record(encoder, params, t)
    fft.device.queue.submit([encoder.finish()])
    return recorded


def read_level(fft, texture, level: int) -> np.ndarray:
    """(cascades, size, size, 4) float64 of one mip level of a spectrum texture."""
    n, cascades = fft.resolution, fft.cascade_count
    size = n >> level
    dtype, channel_bytes = (np.float32, 4) if fft.format == "rgba32float" else (np.float16, 2)
    pitch = -(-size * 4 * channel_bytes // 256) * 256
    data = fft.device.queue.read_texture({"texture": texture, "mip_level": level},
                                         {"bytes_per_row": pitch, "rows_per_image": size}, (size, size, cascades))
    rows = np.frombuffer(data, dtype=np.uint8).reshape(cascades, size, pitch)[:, :, :size * 4 * channel_bytes]
    return np.ascontiguousarray(rows).view(dtype).reshape(cascades, size, size, 4).astype(np.float64)


def gpu_fields(fft, level: int = 0) -> np.ndarray:
    """(cascades, size, size, 8) in the twin's FIELDS order."""
    return np.concatenate([read_level(fft, fft.displacement, level), read_level(fft, fft.derivatives, level)], -1)


def block_means(fields: np.ndarray, level: int) -> np.ndarray:
    b = 1 << level
    c, n, _, f = fields.shape
    return fields.reshape(c, n // b, b, n // b, b, f).mean(axis=(2, 4))


def bilinear(model, grids, xz, level: int = 0) -> np.ndarray:
    """Sum over cascades of the bilinear interpolation of level-``level`` grids (cascades, s, s, 8) at
    rest positions, the bound waves added as the chunk adds them."""
    out = np.zeros((len(xz), grids.shape[-1]))
    for c in model.cascades:
        size = grids.shape[1]
        spacing = c.length / size
        # Texel i of level l covers level-0 texels 2^l i ..., so it sits at (2^l i + (2^l - 1) / 2) texels.
        u = (np.asarray(xz) - 0.5 * (c.texel * ((1 << level) - 1))) / spacing
        i0 = np.floor(u).astype(int)
        f = u - i0
        g = grids[c.index]

        def at(dx, dz):
            return g[(i0[:, 1] + dz) % size, (i0[:, 0] + dx) % size]

        wx, wz = f[:, 0:1], f[:, 1:2]
        out += at(0, 0) * (1 - wx) * (1 - wz) + at(1, 0) * wx * (1 - wz) + at(0, 1) * (1 - wx) * wz + at(1, 1) * wx * wz
    return model.bound_waves().add_to(out)


# -- physics -----------------------------------------------------------------------------------


def test_jonswap_shape_at_its_parameters():
    """S(omega) is the JONSWAP form at the wind sea's (alpha, omega_p, gamma): written out here."""
    u, fetch = 12.0, 5e4
    sea = physics.wind_sea(u, fetch, 3.3)
    w = np.linspace(0.3 * sea.omega_p, 3.0 * sea.omega_p, 20001)
    s = physics.jonswap(w, u, fetch, 3.3, depth=1e4)
    sigma = np.where(w <= sea.omega_p, 0.07, 0.09)
    expected = (sea.alpha * 9.81**2 * w**-5 * np.exp(-1.25 * (sea.omega_p / w) ** 4)
                * sea.gamma ** np.exp(-((w - sea.omega_p) ** 2) / (2 * sigma**2 * sea.omega_p**2)))
    assert s == pytest.approx(expected, rel=1e-9)
    assert w[np.argmax(s)] == pytest.approx(sea.omega_p, rel=1e-3)
    # Shallow water takes energy out (TMA): a 2 m deep sea is lower than the open ocean.
    shallow = physics.jonswap(w, u, fetch, 3.3, depth=2.0)
    assert np.all(shallow <= s) and shallow.sum() < 0.5 * s.sum()


def integral(y, x) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def test_spreading_functions_integrate_to_one():
    theta = np.linspace(-math.pi, math.pi, 200001)
    for beta in (0.1, 0.4, 1.24, 2.6, 25.0):
        assert integral(physics.sech2_spreading(theta, beta), theta) == pytest.approx(1.0, abs=1e-6)
    for s in (1.0, 10.0, 200.0):
        assert integral(physics.cos2s_spreading(theta, s), theta) == pytest.approx(1.0, abs=1e-6)
    ratios = np.array([0.3, 0.56, 0.95, 1.6, 5.0])
    beta = physics.donelan_beta(ratios * 2.0, 2.0)
    assert beta[0] == beta[1] == pytest.approx(2.61 * 0.56**1.3), "below Donelan's fit the value at 0.56 is kept"
    assert beta.argmax() == 2, "narrowest at the peak, widening on either side"


def test_dispersion_limits_and_derivative():
    k = np.array([1e-3, 0.1, 1.0, 10.0])
    deep = physics.omega(k, 1e4)
    assert deep == pytest.approx(np.sqrt(physics.GRAVITY * k))
    shallow = physics.omega(np.array([1e-4]), 1.0)
    assert shallow[0] == pytest.approx(1e-4 * math.sqrt(physics.GRAVITY), rel=1e-6), "shallow water: omega = k sqrt(g d)"
    for depth in (1e4, 3.0, 0.1):
        step = 1e-6 * k
        numeric = (physics.omega(k + step, depth) - physics.omega(k - step, depth)) / (2 * step)
        assert physics.omega_derivative(k, depth) == pytest.approx(numeric, rel=1e-6)
    assert physics.omega_derivative(np.array([0.0]), 2.0)[0] == pytest.approx(math.sqrt(physics.GRAVITY * 2.0))


@pytest.mark.parametrize("depth", [1e4, 4.0])
def test_wavenumber_spectrum_keeps_the_variance(depth):
    """Sum of S(kx, kz) dk^2 over a fine grid equals the 1-D integral of S(omega): the Jacobian
    (d omega / d k) / k and the spreading's normalisation, in deep and finite depth."""
    sea = physics.SeaState(spectrum(depth=depth))
    k_high = 2.0
    dk = k_high / 600
    axis = (np.arange(-600, 600) + 0.5) * dk
    kx, kz = np.meshgrid(axis, axis)
    density = sea.wavenumber_spectrum(kx, kz)
    inside = np.hypot(kx, kz) < k_high
    assert np.sum(density[inside]) * dk * dk == pytest.approx(sea.band_variance(0.0, k_high), rel=5e-3)


# -- cascades and the twin ---------------------------------------------------------------------------


def test_cascades_partition_the_wavenumbers_and_sum_to_the_total():
    params = spectrum(resolution=128, cascades=4)
    model = SpectrumModel(params)
    edges = band_edges(patch_lengths(params), params.resolution)
    assert all(a < b for a, b in zip(edges, edges[1:]))
    for c in model.cascades:
        assert c.band == (edges[c.index], edges[c.index + 1]), "each band starts where the previous one ends"
        k = np.hypot(c.kx, c.kz)[c.live]
        assert k.min() >= c.band[0] and k.max() < c.band[1], "no live mode outside its cascade's annulus"
        assert np.all(c.h0[~c.live] == 0)
    total = model.sea.band_variance(0.0, edges[-1])
    per_cascade = [model.sea.band_variance(*c.band) for c in model.cascades]
    assert sum(per_cascade) == pytest.approx(total, rel=1e-6)
    discrete = sum(c.variance for c in model.cascades)
    assert discrete == pytest.approx(total, rel=0.05), "the modes' S dk^2 sample the continuous spectrum (a 128 lattice)"
    realised = [float(np.sum(np.abs(c.h0) ** 2 + np.abs(c.h0_mirror) ** 2)) for c in model.cascades]
    assert realised == pytest.approx(per_cascade, rel=1e-9), "each cascade holds its band's variance, at any seed"


def test_significant_wave_height_of_the_generated_field():
    """4 sqrt(m0) of the generated heights against the spectrum's integral over the band.

    One 1000 m patch (N = 128) puts about 17 modes between k = 0 and the peak; the sample variance
    of one seed at one time scatters by ~2 %, so the mean over 8 seeds and 3 times is used (~0.6 %).
    """
    variances = []
    for seed in range(8):
        params = spectrum(resolution=128, cascades=1, patch_lengths=(1000.0, 35.0, 5.0, 0.75), seed=seed)
        model = SpectrumModel(params)
        variances += [model.grid_fields(t)[0, :, :, 1].var() for t in (0.0, 37.0, 411.0)]
    generated = 4.0 * math.sqrt(np.mean(variances))
    assert generated == pytest.approx(model.significant_wave_height(), rel=0.02)


def single_component(params, n_x: int, n_z: int, amplitude: float) -> SpectrumModel:
    """A model whose first cascade holds only the wavenumber (n_x, n_z) 2 pi / L: a cosine of ``amplitude``."""
    model = SpectrumModel(params)
    for c in model.cascades:
        c.h0[:] = 0.0
        c.h0_mirror[:] = 0.0
    c = model.cascades[0]
    n = params.resolution
    c.h0[n_z % n, n_x % n] = amplitude / 2.0
    c.h0_mirror[-n_z % n, -n_x % n] = amplitude / 2.0  # conj(h0(-(-k))) = conj(h0(k)) at index -k
    for cascade in model.cascades:  # only the wave and its mirror stay live (the point sums skip the rest)
        cascade.frequency_index[(cascade.h0 == 0) & (cascade.h0_mirror == 0)] = 0
    return model


@pytest.mark.parametrize("depth", [1e4, 3.0])
def test_a_single_wave_moves_at_its_dispersion_speed(depth):
    params = spectrum(cascades=1, patch_lengths=(64.0, 35.0, 5.0, 0.75), depth=depth, choppiness=0.0)
    model = single_component(params, 3, 4, amplitude=0.5)
    c = model.cascades[0]
    k_vec = np.array([3.0, 4.0]) * 2.0 * math.pi / c.length
    k = np.linalg.norm(k_vec)
    direction = k_vec / k
    omega_q = c.frequency_index[4, 3] * 2.0 * math.pi / params.loop_period
    # The quantised frequency is within half a step of the physical one.
    assert abs(omega_q - physics.omega(k, depth)) <= math.pi / params.loop_period
    # The crest found along the wave's direction after dt has moved by c dt.
    s = np.linspace(0.0, 2.0 * math.pi / k, 4001)
    line = s[:, None] * direction
    dt = 0.37
    h0 = model.displacement_at(line, 0.0)[:, 1]
    h1 = model.displacement_at(line, dt)[:, 1]
    assert np.max(np.abs(h0)) == pytest.approx(0.5, rel=1e-6)
    moved = (s[np.argmax(h1)] - s[np.argmax(h0)]) % (2.0 * math.pi / k)
    assert moved == pytest.approx(omega_q / k * dt, abs=2 * s[1])


def test_point_sums_match_the_grid_and_invert_the_displacement():
    model = SpectrumModel(spectrum())
    t = 5.5
    grid = model.grid_fields(t)
    texels = np.array([[3, 7], [60, 1], [31, 32]])
    for cascade in model.cascades:  # a texel of one cascade is not a texel of the others: one at a time
        alone = SpectrumModel(spectrum())
        alone.cascades = [cascade]
        exact = alone.linear_fields_at(texels * cascade.texel, t)
        assert np.allclose(exact, grid[cascade.index, texels[:, 1], texels[:, 0]], atol=1e-9)
    rest = np.array([[1.0, 2.0], [-40.0, 17.5]])
    d = model.displacement_at(rest, t)
    world = rest + d[:, [0, 2]]
    assert model.height_at(world, t) == pytest.approx(d[:, 1], abs=1e-6)
    n = model.normal_at(world, t)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0) and np.all(n[:, 1] > 0)


def test_bounds_hold_over_the_loop():
    model = SpectrumModel(spectrum(resolution=128, choppiness=1.5))
    vertical, horizontal = model.bounds()
    bound = model.bound_waves()
    for t in np.linspace(0.0, model.params.loop_period, 13):
        f = bound.add_to(model.grid_fields(t).sum(axis=0).reshape(-1, 8))
        assert np.abs(f[..., 1]).max() <= vertical
        assert np.hypot(f[..., 0], f[..., 2]).max() <= horizontal
    assert vertical < 3.0 * model.significant_wave_height(), "the bound is useful, not only safe"
    one = single_component(spectrum(cascades=1, choppiness=1.0, bound_waves=0.0), 2, 0, amplitude=0.3)
    assert one.bounds() == pytest.approx((0.3, 0.3)), "a single linear wave's bound is its amplitude"


def test_time_ticks_repeat_with_the_loop():
    period = 1000.0
    assert tick(1e7, period) == tick(1e7 + period, period) == tick(0.0, period)
    assert tick(0.25 * period, period) == 1 << 22
    assert tick(period * (1 - 1e-12), period) == 0, "the end of a loop is its start"


def test_parameter_rules_are_one_line_errors():
    with pytest.raises(ParamError, match="spectrum.resolution = 100 is not a power of two"):
        apply_overrides(default_scene(), ["spectrum.resolution=100"])
    with pytest.raises(ParamError, match="spectrum.patch_lengths .* do not decrease"):
        apply_overrides(default_scene(), ["spectrum.patch_lengths=10,20,5,1"])
    scene = apply_overrides(default_scene(), ["spectrum.cascades=2", "spectrum.patch_lengths=300,40,50,60"])
    assert scene.spectrum.patch_lengths[:2] == (300.0, 40.0), "only the cascades in use must decrease"


def spectrum_range_ends():
    """SpectrumParams with each parameter at each end of its range (patch lengths kept decreasing)."""
    for spec in param_specs(default_scene()):
        if not spec.key.startswith("spectrum."):
            continue
        name = spec.key.split(".", 1)[1]
        for end in (spec.lo, spec.hi):
            if end is None:
                continue
            if name == "patch_lengths":
                value = tuple(end * 8.0 ** -i for i in range(4)) if end == spec.hi else tuple(end * 8.0 ** (3 - i) for i in range(4))
            else:
                value = spec.type(end)
            yield f"{name}={end}", dataclasses.replace(SpectrumParams(), **{**SMALL, name: value})


@pytest.mark.parametrize("case", ["calm", "flat", "shallow"])
def test_no_nan_in_the_edge_seas(fft, case):
    params = {"calm": spectrum(wind_speed=0.0), "flat": spectrum(wind_speed=0.0, swell_height=0.0),
              "shallow": spectrum(depth=0.1)}[case]
    update(fft, params, 1e7)
    fields = gpu_fields(fft)
    assert np.all(np.isfinite(fields)) and np.all(np.isfinite(fft.model.grid_fields(1e7)))
    assert np.all(np.isfinite(fft.model.bounds()))
    if case == "flat":
        assert np.all(fields == 0.0)
    else:
        assert np.abs(fields[..., 1]).max() > 0.0


def test_no_nan_at_the_ends_of_every_range(fft):
    tried = 0
    for label, params in spectrum_range_ends():
        update(fft, params, 123.0)
        for level in (0, fft.resolution.bit_length() - 1):
            assert np.all(np.isfinite(gpu_fields(fft, level))), label
        assert np.all(np.isfinite(fft.model.displacement_at([[1.0, 2.0]], 123.0))), label
        assert np.all(np.isfinite(fft.model.bounds())), label
        tried += 1
    assert tried >= 30


# -- the GPU against the twin --------------------------------------------------------------------------


@pytest.mark.parametrize("n", [64, 128])
def test_gpu_fields_match_the_twin(fft, n):
    params = spectrum(resolution=n, cascades=3, choppiness=1.2)
    for t in (0.0, 12.5, 1e7 + 0.25):
        update(fft, params, t)
        gpu, twin = gpu_fields(fft), fft.model.grid_fields(t)
        hs = fft.model.significant_wave_height()
        error = np.abs(gpu - twin).max(axis=(0, 1, 2))
        assert error[1] <= HEIGHT_TOLERANCE * hs, f"height at t={t}"
        assert np.all(error[[0, 2]] <= HEIGHT_TOLERANCE * hs), f"displacement at t={t}"
        assert np.all(error[3:] <= SLOPE_TOLERANCE), f"slopes and Jacobian terms at t={t}"


def drawn_heights(fft, params, t: float) -> np.ndarray:
    """The first cascade's height texture (N, N), [z texel, x texel], as the GPU drew it at ``t``."""
    update(fft, params, t)
    return read_level(fft, fft.displacement, 0)[0, :, :, 1]


def travel_direction(before: np.ndarray, after: np.ndarray, dt: float, length: float) -> float:
    """The energy-weighted mean direction of travel (degrees, 0 = +X, 90 = +Z) of a height field
    drawn twice, ``dt`` apart, on a periodic patch of side ``length``.

    A snapshot cannot tell k from -k (a real field's spectrum is symmetric); its time derivative
    can. With H(k) = A e^{-i w t} + B e^{i w t}, A the wave travelling along +k and B the one along
    -k, Im(conj(H) dH/dt) = -w (|A|^2 - |B|^2): the energy flux along +k over w, with the deep-water
    w = sqrt(g k) (the cascades' patches are far shallower than the 1000 m depth). Summed over k
    with the unit vectors k / |k|, it points the way the sea travels."""
    n = before.shape[0]
    spectrum_now = np.fft.fft2(0.5 * (before + after))
    rate = np.fft.fft2(after - before) / dt
    axis = 2.0 * math.pi * np.fft.fftfreq(n, d=length / n)
    kx, kz = np.meshgrid(axis, axis)  # [z, x] as the texture
    k = np.hypot(kx, kz)
    k[0, 0] = 1.0  # the mean: no wave, and no flux below
    flux = -np.imag(np.conj(spectrum_now) * rate) / np.sqrt(physics.GRAVITY * k)
    return math.degrees(math.atan2(np.sum(flux * kz / k), np.sum(flux * kx / k)))


# The wind sea (U10 = 10 m/s, peak wavelength about 57 m) on a 400 m patch of 64^2, the swell (10 s,
# 156 m) on a 4000 m patch of 128^2: each patch holds its sea's peak with room to spare, one cascade.
WIND_SEA = dict(cascades=1, patch_lengths=(400.0, 35.0, 5.0, 0.75), resolution=64, wind_speed=10.0, swell_height=0.0)
SWELL_ONLY = dict(cascades=1, patch_lengths=(4000.0, 35.0, 5.0, 0.75), resolution=128, wind_speed=0.0,
                  swell_height=2.0, swell_period=10.0, choppiness=0.0)


@pytest.mark.parametrize("sea, key, degrees", [(WIND_SEA, "wind_direction", 30.0), (WIND_SEA, "wind_direction", -120.0),
                                               (SWELL_ONLY, "swell_direction", 200.0)],
                         ids=["wind 30", "wind -120", "swell 200"])
def test_the_drawn_sea_travels_where_its_direction_says(fft, sea, key, degrees):
    """The drawn heights' mean direction of travel is the wind's (or the swell's) direction: the
    spreading is symmetric about it. Random amplitudes put the one-seed estimate within 1.7 degrees
    (one standard deviation over 32 seeds, the wind sea; 0.5 the swell): the mean of two seeds is
    held to 5. A degrees-for-radians slip moves these seas by 84 to 111 degrees."""
    angles = []
    for seed in (1, 2):
        params = spectrum(**sea, seed=seed, **{key: degrees})
        length = params.patch_lengths[0]
        angles.append(travel_direction(drawn_heights(fft, params, 19.98), drawn_heights(fft, params, 20.02), 0.04, length))
    mean = math.degrees(math.atan2(np.mean(np.sin(np.radians(angles))), np.mean(np.cos(np.radians(angles)))))
    assert abs((mean - degrees + 180.0) % 360.0 - 180.0) < 5.0, angles


def test_the_drawn_swell_has_the_significant_height_asked_for(fft):
    """Hs = 4 sqrt(m0) of the swell's drawn heights is swell_height: m0 the heights' variance over
    the periodic patch, averaged over 8 seeds and 2 times. The patch's modes sample the swell's
    peak finely (their S dk^2 sum to its m0 within 1e-12), so what scatters is the random draw:
    energies spread over about 230 modes' worth of Gaussian amplitudes, 7.8 % of m0 for one seed
    at one time; over 64 seeds the 8-seed Hs has a standard deviation of 0.9 %: 3 % is asked."""
    variances = [drawn_heights(fft, spectrum(**SWELL_ONLY, seed=seed), t).var() for seed in range(8) for t in (0.0, 250.0)]
    assert 4.0 * math.sqrt(np.mean(variances)) == pytest.approx(SWELL_ONLY["swell_height"], rel=0.03)


def test_mip_levels_are_block_means(fft):
    params = spectrum(resolution=64, cascades=2)
    update(fft, params, 3.0)
    twin = fft.model.grid_fields(3.0)
    scale = np.abs(twin).max()
    for level in range(1, 7):
        assert np.abs(gpu_fields(fft, level) - block_means(twin, level)).max() <= 1e-6 * scale, f"level {level}"


@pytest.mark.parametrize("resolution", [64, 128, 256, 512])
def test_the_blocks_the_transforms_skip_hold_no_mode(resolution):
    # spectrum_fft.wgsl neither evolves nor loads a block of M wavenumbers past live_blocks from
    # either end of a line: every mode of the band must lie in the blocks it keeps.
    m = resolution // 16
    for lengths in [(250.0, 35.0, 5.0, 0.75), (700.0, 110.0, 18.0, 3.0), (120.0, 18.0, 3.0, 0.5)]:
        model = SpectrumModel(spectrum(resolution=resolution, cascades=4, patch_lengths=lengths))
        blocks = [live_blocks(c, resolution) for c in model.cascades]
        for c, kept in zip(model.cascades, blocks):
            rows, columns = np.nonzero(c.live)
            for block in (rows // m, columns // m):
                assert np.all((block < kept) | (block >= 16 - kept)), (lengths, c.index)
        assert blocks[-1] == 8, "the finest patch reaches its Nyquist circle: nothing to skip"
        if resolution >= 128:
            assert max(blocks[:-1]) <= 4, "the coarser patches' bands end well inside their lines"


def level_means(level: np.ndarray) -> np.ndarray:
    """Means of the 2x2 blocks of (cascades, s, s, 4), added in the shader's order."""
    return 0.25 * (((level[:, 0::2, 0::2] + level[:, 0::2, 1::2]) + level[:, 1::2, 0::2]) + level[:, 1::2, 1::2])


def test_every_mip_level_of_every_texture_is_the_mean_of_the_level_above(fft):
    # The foam has a mip chain of its own (spectrum_mips.wgsl's downsample_foam).
    resolution = 64
    params = spectrum(resolution=resolution, cascades=2, wind_speed=20.0, choppiness=1.5)
    fft.update(params)
    fft.record(encoder := fft.device.create_command_encoder(), params, 3.0, foam=Foam.of(FoamParams(), fft.model))
    fft.device.queue.submit([encoder.finish()])
    for texture in (fft.displacement, fft.derivatives, fft.foam):
        above = read_level(fft, texture, 0).astype(np.float32)
        assert np.abs(above).max() > 0.0, texture.label
        for level in range(1, resolution.bit_length()):
            stored = read_level(fft, texture, level).astype(np.float32)
            assert np.array_equal(stored, level_means(above)), f"{texture.label} level {level}"
            above = stored


def test_the_transforms_bindings_are_declared_once(fft):
    # Every @binding line of the FFT's WGSL is fft_bindings', and each step's layout and groups bind
    # a subset of it (a binding a step names that the WGSL lacks would fail here, not at a dispatch).
    declared = fft_bindings(fft.format)
    source = fft_source(64, fft.format)
    assert [line for line in source.splitlines() if "@binding(" in line] == declared.wgsl().splitlines()
    assert set(declared.names) == {name for _, names in STEPS.values() for name in names}


def test_half_float_fallback_matches_within_its_precision(gpu):
    half = SpectrumFFT(gpu.device, fmt="rgba16float")
    params = spectrum(cascades=2)
    update(half, params, 7.0)
    twin = half.model.grid_fields(7.0)
    # A half float's last place, plus the float32 transform's own error near zero.
    assert np.all(np.abs(gpu_fields(half) - twin) <= HALF_ULP * np.abs(twin) + 1e-6 * np.abs(twin).max())
    assert np.abs(gpu_fields(half, 1) - block_means(twin, 1)).max() <= 2 * HALF_ULP * np.abs(twin).max()


def test_the_sea_repeats_bit_for_bit_after_a_loop(fft):
    params = spectrum(cascades=2)
    update(fft, params, 1e7)
    levels = range(fft.resolution.bit_length())
    first = [gpu_fields(fft, level) for level in levels]
    update(fft, params, 1e7 + params.loop_period)
    assert not update(fft, params, 1e7 + params.loop_period), "same tick: nothing to do"
    update(fft, params, 1e7 + 0.5)
    assert not np.array_equal(gpu_fields(fft), first[0]), "half a second later the sea has moved"
    update(fft, params, 1e7 + params.loop_period)
    for level, before in zip(levels, first):
        assert np.array_equal(gpu_fields(fft, level), before), f"level {level}"


class CountingEncoder:
    """A command encoder that counts what is recorded into it."""

    def __init__(self, encoder):
        self.encoder, self.passes, self.dispatches, self.copies = encoder, 0, 0, 0

    def begin_compute_pass(self, **kwargs):
        self.passes += 1
        inner = self.encoder.begin_compute_pass(**kwargs)
        outer = self

        class Pass:
            def __getattr__(self, name):
                return getattr(inner, name)

            def dispatch_workgroups(self, *args):
                outer.dispatches += 1
                inner.dispatch_workgroups(*args)

        return Pass()

    def copy_buffer_to_texture(self, *args):
        self.copies += 1
        self.encoder.copy_buffer_to_texture(*args)

    def __getattr__(self, name):  # the rest, uncounted (clear_buffer)
        return getattr(self.encoder, name)


def test_a_still_frame_records_nothing_and_h0_is_made_only_on_change(fft):
    params = spectrum(cascades=3)
    counts = []
    for t, p in [(1.0, params), (1.0, params), (2.0, params), (2.0, dataclasses.replace(params, choppiness=0.5)),
                 (2.0, dataclasses.replace(params, choppiness=0.5))]:
        encoder = CountingEncoder(fft.device.create_command_encoder())
        fft.record(encoder, p, t)
        fft.device.queue.submit([encoder.finish()])
        counts.append((encoder.passes, encoder.dispatches, encoder.copies))
    # Two steps of each transform per cascade (the last writes mip levels 0 and 1), then the 5 further
    # mip levels of 64^2; a pass ends at each step that stores to buffers, each copied after it into
    # what the next step or the mips load (every cascade's layer in one copy): the three points
    # steps' halves a and b (POINTS), then the levels 0 and 1 of both textures (TEXEL_LEVELS).
    moving = (5, 4 * 3 + 5, 3 * 2 + 4)
    assert counts == [moving, (0, 0, 0), moving, moving, (0, 0, 0)]
    assert fft.update(dataclasses.replace(params, choppiness=0.9)) is False, "choppiness is a uniform, not a new h0"
    assert fft.update(dataclasses.replace(params, wind_speed=7.0)) is True


@pytest.mark.parametrize("fmt, texel_copies", [("rgba32float", 2 * 2 + 2), ("rgba16float", 0)])
def test_each_step_copies_what_it_stored_to_buffers(gpu, fmt, texel_copies):
    # A foam lattice time's transform (fold only) copies half a of its points alone; the frame's its
    # points' both halves and, where the textures are rgba32float, the levels 0 and 1 of displacement,
    # derivatives and foam (with rgba16float the texels are storage-texture stores, the device converting).
    fft = SpectrumFFT(gpu.device, fmt=fmt)
    params = spectrum(resolution=64, cascades=2, wind_speed=20.0, choppiness=1.5)
    fft.update(params)
    foam = Foam.of(FoamParams(), fft.model)
    assert foam.breaking.cascade is not None
    lattice_times = len(foam.lattice.steps_to(3.0, None)[1])
    encoder = CountingEncoder(fft.device.create_command_encoder())
    fft.record(encoder, params, 3.0, foam=foam)
    fft.device.queue.submit([encoder.finish()])
    passes = 3 * lattice_times + 3 + (2 if texel_copies else 1)  # the last step's pass is the mips' without copies
    assert (encoder.passes, encoder.copies) == (passes, 3 * lattice_times + 3 * 2 + texel_copies)


def test_choppiness_scales_the_horizontal_displacement(fft):
    params = spectrum()
    update(fft, dataclasses.replace(params, choppiness=1.0), 4.0)
    one = gpu_fields(fft)
    update(fft, dataclasses.replace(params, choppiness=2.0), 4.0)
    two = gpu_fields(fft)
    assert np.allclose(two[..., [0, 2, 3, 6, 7]], 2.0 * one[..., [0, 2, 3, 6, 7]], atol=1e-6)
    # Heights and slopes share transforms with displacements (packed pairs): equal to rounding.
    assert np.allclose(two[..., [1, 4, 5]], one[..., [1, 4, 5]], atol=1e-6)
    assert jacobian(two.sum(0)).min() < jacobian(one.sum(0)).min(), "choppier crests fold further"


def test_a_single_wave_on_the_gpu_moves_like_the_twin(fft):
    params = spectrum(cascades=1, patch_lengths=(64.0, 35.0, 5.0, 0.75), depth=3.0)
    model = single_component(params, 3, 4, amplitude=0.5)
    fft.upload(model)
    for t in (0.0, 0.37, 1e7 + 0.37):
        update(fft, params, t)
        assert np.abs(gpu_fields(fft) - model.grid_fields(t)).max() <= HEIGHT_TOLERANCE * 0.5


# -- the sampling chunk ----------------------------------------------------------------------------


def filter_tolerance(grids) -> float:
    """What 8-bit filtering weights can move a bilinear sample by: a weight step times the largest texel difference."""
    step = sum(max(np.abs(np.diff(g, axis=a)).max() for a in (0, 1)) for g in grids)
    return FILTER_WEIGHT_STEP * step + 1e-6


def test_sampling_chunk_matches_the_twin(fft):
    params = spectrum(cascades=3)
    t = 9.0
    update(fft, params, t)
    readback = SpectrumReadback(fft)
    rng = np.random.default_rng(5)
    points = rng.uniform(-400.0, 400.0, (64, 2)) + [1e6, -3e5]
    origin = (1e6 + 7.3, -3e5 - 2.1)  # camera-relative positions, as the water gives them
    sampled = readback.sample(points, 0.0, origin)
    twin_grid = fft.model.grid_fields(t)
    expected = bilinear(fft.model, twin_grid, points)
    tolerance = filter_tolerance([twin_grid[c, ..., :3] for c in range(3)])
    assert np.abs(sampled["displacement"] - expected[:, :3]).max() <= tolerance
    assert np.abs(sampled["jacobian"] - jacobian(expected)).max() <= 4 * filter_tolerance(list(twin_grid[..., 3:]))
    assert np.abs(sampled["normal"] - surface_normals(expected)).max() <= 4 * filter_tolerance(list(twin_grid[..., 3:]))


def test_sampling_chunk_filters_by_footprint(fft):
    params = spectrum(cascades=1, patch_lengths=(100.0, 35.0, 5.0, 0.75))
    t = 2.0
    update(fft, params, t)
    readback = SpectrumReadback(fft)
    texel = fft.model.cascades[0].texel
    points = np.random.default_rng(6).uniform(0.0, 100.0, (32, 2))
    level_one = block_means(fft.model.grid_fields(t), 1)
    sampled = readback.sample(points, 2.0 * texel)  # two texels a pixel: exactly mip level 1
    expected = bilinear(fft.model, level_one, points, level=1)
    assert np.abs(sampled["displacement"] - expected[:, :3]).max() <= filter_tolerance([level_one[0, ..., :3]])
    far = readback.sample(points, 1e4)  # a pixel larger than the patch: the mean of a zero-mean sea
    level = fft.model.bound_waves().mean_level
    assert np.abs(far["displacement"] - [0.0, level, 0.0]).max() < 1e-5
    assert np.allclose(far["normal"], [0.0, 1.0, 0.0], atol=1e-5) and np.allclose(far["jacobian"], 1.0, atol=1e-5)


def test_unroll_directive_expands_with_constant_indices():
    source = "a\n    //unroll M: x[{i}] = y[{i} * 2];\nb"
    assert expand_unrolled(source, {"M": 3}) == "a\n    x[0] = y[0 * 2];\n    x[1] = y[1 * 2];\n    x[2] = y[2 * 2];\nb"


# -- bench ------------------------------------------------------------------------------------------


def test_bench_times_the_update_and_a_still_frame(tmp_path):
    out = tmp_path / "spectrum.json"
    assert spectrum_bench.main(["--set", "spectrum.resolution=64", "--updates", "3", "--warmup", "1",
                                "--json", str(out)]) == 0
    update_report = json.loads(out.read_text())["update"]
    assert update_report["still_frame"] == {**update_report["still_frame"], "compute_passes": 0, "gpu_ms": 0.0}
    assert update_report["cpu_ms"]["median"] > 0
    assert update_report["gpu_ms"] is None or update_report["gpu_ms"]["median"] > 0


def test_bench_times_the_renderers_pass_with_the_scenes_foam(gpu):
    scene = apply_overrides(default_scene(), ["water.surface=spectrum", "spectrum.resolution=64", "foam.whitecaps=1"])
    timed = spectrum_bench.time_pass(gpu, scene, (48, 32), updates=3, warmup=1)
    assert timed["updates"] == 3 and timed["cpu_ms"]["median"] > 0
    assert timed["gpu_ms"] is None or timed["gpu_ms"]["median"] > 0


def test_bench_sweep_rows(gpu):
    rows = spectrum_bench.sweep(gpu, spectrum(), resolutions=(64, 128), cascade_counts=(1, 2), updates=2)
    assert [(r["resolution"], r["cascades"]) for r in rows] == [(64, 1), (64, 2), (128, 1), (128, 2)]
    finest = rows[-1]
    assert finest["height_rms_m"] == 0.0 and finest["missing_rms_m"] == 0.0, "the finest setting is the reference"
    assert all(r["height_rms_m"] > 0 and r["sampling_rms_m"] > 0 for r in rows[:-1])
    assert rows[0]["missing_rms_m"] > rows[1]["missing_rms_m"], "a second cascade holds the shorter waves"


def test_bench_image_sweep_rows(gpu):
    scene = apply_overrides(default_scene(), ["terrain.enabled=false", "sky.cubemap_size=128", "water.grid=129",
                                              "camera.pitch=-10", "time=3"])
    rows = spectrum_bench.image_sweep(gpu, scene, (48, 32), resolutions=(64, 128), cascade_counts=(1, 2), frames=2)
    assert [(r["resolution"], r["cascades"]) for r in rows] == [(64, 1), (64, 2), (128, 1), (128, 2)]
    assert rows[-1]["image_mean_levels"] == 0.0, "the finest setting is the reference"
    assert all(r["image_mean_levels"] > 0.0 for r in rows[:-1])
    assert all(r["frame_ms"] > r["fft_ms"] > 0.0 and 1 <= r["visible_cascades"] <= 2 for r in rows)


@pytest.mark.parametrize("argv", [["--set", "spectrum.resolution=100"], ["--json", "out.txt"]])
def test_bench_bad_input_is_one_line(argv, capsys):
    assert spectrum_bench.main(argv) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_updates_do_not_grow_memory(fft):
    """lavapipe compiles (and keeps) a new shader at every dispatch whose control flow reads a uniform:
    ten dispatches an update would grow the process by megabytes over these updates."""
    params = spectrum(cascades=3)
    update(fft, params, 0.0)
    before = spectrum_bench.resident_mb()
    for i in range(40):
        update(fft, params, 1.0 + i / 60.0)
    spectrum_bench.wait_for_gpu(fft)
    if before is not None:
        assert spectrum_bench.resident_mb() - before < 8.0
