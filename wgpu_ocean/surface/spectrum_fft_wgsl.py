"""The spectrum FFT's WGSL, written for one size: spectrum_fft.wgsl with its sizes, its DFTs as
straight-line code and its unrolled lines filled in, and the constants both sides share written
from the Python side; its bindings and the mip pass's, declared once here (fft_bindings,
mip_bindings: the WGSL declarations and every step's layout and bind group come from them).

Why generated: lavapipe compiles a fresh shader at every dispatch whose loops or branches read a
uniform, and runs loops and indexed private arrays slowly, so every size is a constant and the
16- and N/16-point DFTs are butterflies with their twiddles as literals.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..bindings import COMPUTE, Bindings, storage, storage_texture, texture, uniform
from ..shaders import load_wgsl
from ..spectrum.cascades import TICKS_PER_LOOP

FIRST_RADIX = 16  # step one of each line's transform; step two has N / 16 points
# Invocations a workgroup of the transforms (one per line and place in it, no workgroup memory):
# llvmpipe runs a workgroup as SIMD groups of 8 lanes (256-bit AVX2).
WORKGROUP = 8

# spectrum_fft.wgsl's foam_step, what both transforms make: the frame without foam, the frame with it,
# a foam lattice time (the Jacobian's terms alone, folded into the history). The WGSL's constants
# (TEXELS_ONLY, ...) are written from this.
FOAM_STEPS = {"texels only": 0, "texels and foam": 1, "fold only": 2}


def fft_bindings(fmt: str) -> Bindings:
    """spectrum_fft.wgsl's bindings (spectrum_foam.wgsl's with them), declared and numbered here alone:
    the WGSL's declarations and each step's layout and bind group come from this. ``fmt``: the
    spectrum textures' format; the points between steps are stored to buffers and read, once copied
    into rgba32float textures, by textureLoad."""
    def points_in(name):
        return texture(name, "2d-array", "unfilterable-float")

    def points_out(name):  # copied into the texture points_in reads after the step (spectrum_fft.POINTS)
        return storage(name, "array<vec4<f32>>", writable=True)

    def texels(name):  # one mip level of a spectrum texture (TEXEL_LEVELS)
        if stores_texels_to_buffers(fmt):
            return storage(name, "array<vec4<f32>>", writable=True)
        return storage_texture(name, fmt, "2d-array")

    return Bindings(
        uniform("evolve", "SpectrumEvolve", dynamic_offset=True), texture("modes", "2d-array", "uint"),
        uniform("of_cascade", "SpectrumCascade"), storage("live_columns", "array<u32>"),
        points_out("stage_a_out"), points_out("stage_b_out"), points_in("stage_a"), points_in("stage_b"),
        points_out("along_z_a_out"), points_out("along_z_b_out"), points_in("along_z_a"), points_in("along_z_b"),
        texels("displacement"), texels("derivatives"), texels("displacement_1"), texels("derivatives_1"),
        uniform("foam", "SpectrumFoam"), storage("history", "array<u32>", writable=True),
        texels("foam_texture"), texels("foam_texture_1"), visibility=COMPUTE)


# The bindings the row transform's last step stores the spectrum textures' first mip levels to: the
# texture (a spectrum_fft.TEXTURES key) and level of each.
TEXEL_LEVELS = {"displacement": ("displacement", 0), "derivatives": ("derivatives", 0),
                "displacement_1": ("displacement", 1), "derivatives_1": ("derivatives", 1),
                "foam_texture": ("foam", 0), "foam_texture_1": ("foam", 1)}


def stores_texels_to_buffers(fmt: str) -> bool:
    """Whether the texels of TEXEL_LEVELS are stored to buffers (copied into the levels after the
    step) rather than to storage textures: where the texture's format is the shader's rgba32float (a
    buffer can't convert to rgba16float as the device's store does)."""
    return fmt == "rgba32float"


def texel_stores(n: int, fmt: str) -> str:
    """spectrum_fft.wgsl's ``store_NAME(texel, value)`` for each binding NAME of TEXEL_LEVELS."""
    def body(name, level):
        if not stores_texels_to_buffers(fmt):
            return f"textureStore({name}, at, of_cascade.cascade, v);"
        side = n >> level
        return f"{name}[(of_cascade.cascade * {side}u + at.y) * {side}u + at.x] = v;"
    return "\n".join(f"fn store_{name}(at: vec2<u32>, v: vec4<f32>) {{ {body(name, level)} }}"
                     for name, (_, level) in TEXEL_LEVELS.items())


# The transforms' steps in order (spectrum_fft.wgsl's entry points): whether each runs over the live
# wavenumber columns (else every row), and what it binds (of fft_bindings).
STEPS = {
    "columns_first": (True, ("evolve", "modes", "of_cascade", "live_columns", "stage_a_out", "stage_b_out")),
    "columns_second": (True, ("of_cascade", "live_columns", "stage_a", "stage_b", "along_z_a_out", "along_z_b_out")),
    "rows_first": (False, ("of_cascade", "along_z_a", "along_z_b", "stage_a_out", "stage_b_out")),
    "rows_second": (False, ("of_cascade", "stage_a", "stage_b", "displacement", "derivatives", "displacement_1",
                            "derivatives_1", "foam", "history", "foam_texture", "foam_texture_1")),
}


# The points between the transforms' steps (spectrum_fft.wgsl's stage_*, along_z_*), by the binding a
# step stores them to (a buffer) and the one the next step loads them from (a texture, which the buffer
# is copied into between them): on lavapipe a store to a storage buffer costs half one to a storage
# texture and the copy a quarter, while a texel load costs a tenth of a buffer load.
POINTS = {"stage_a_out": "stage_a", "stage_b_out": "stage_b", "along_z_a_out": "along_z_a", "along_z_b_out": "along_z_b"}
def per_line(step: str, n: int) -> int:
    """Invocations a line of transform step ``step`` (a STEPS key): one per n2 in step one, per k1 in
    step two along z, and along x one per two k1 of two rows (each writes a texel of mip level 1)."""
    if step.endswith("first"):
        return n // FIRST_RADIX
    return FIRST_RADIX // 4 if step == "rows_second" else FIRST_RADIX


def stores_to(binding: str, foam_step: str) -> bool:
    """Whether a transform step of foam step ``foam_step`` stores to ``binding`` (spectrum_fft.wgsl): a
    foam lattice time (fold only) neither half b of the points nor texels, only the foam's cascade its foam."""
    if binding.startswith("foam_texture"):
        return foam_step == "texels and foam"
    if binding.endswith("_b_out") or binding in TEXEL_LEVELS:
        return foam_step != "fold only"
    return True


def live_blocks(cascade, n: int) -> int:
    """spectrum_fft.wgsl's live_blocks for ``cascade``: how many blocks of M = n / 16 wavenumbers
    from each end of a line (FFT order: index 0 up, index n - 1 down) can hold its modes, along
    either axis; FIRST_RADIX / 2 (every block) when its band reaches that far."""
    m = n // FIRST_RADIX
    index = np.abs(np.round(np.fft.fftfreq(n, d=1.0 / n))).astype(int)  # |wavenumber index| per position
    rows, columns = np.nonzero(cascade.live)
    reach = int(max(index[rows].max(), index[columns].max())) if len(rows) else 0
    return min(reach // m + 1, FIRST_RADIX // 2)


def mode_table(model) -> np.ndarray:
    """The modes texture's texels (spectrum_fft.wgsl's Mode) of ``model``, a SpectrumModel: (cascades,
    N, N, 8) float32 per mode, [cascade][kx index][kz index] (the first transform runs along kz):
    h0(k), conj(h0(-k)), kx, kz, 1/|k|, frequency index (bits)."""
    n = model.params.resolution
    table = np.zeros((len(model.cascades), n, n, 8), dtype=np.float32)
    for c in model.cascades:
        k = np.hypot(c.kx, c.kz)
        table[c.index, ..., 0], table[c.index, ..., 1] = c.h0.real, c.h0.imag
        table[c.index, ..., 2], table[c.index, ..., 3] = c.h0_mirror.real, c.h0_mirror.imag
        table[c.index, ..., 4], table[c.index, ..., 5] = c.kx, c.kz
        table[c.index, ..., 6] = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0.0)
        table[c.index, ..., 7] = c.frequency_index.astype(np.uint32).view(np.float32)
    return np.ascontiguousarray(table.transpose(0, 2, 1, 3))  # the cascades' arrays are [kz][kx]


# spectrum_mips.wgsl's entry points and the textures each makes a level of.
MIP_TEXTURES = ("displacement", "derivatives", "foam")
MIP_ENTRIES = {"downsample": ("displacement", "derivatives"), "downsample_foam": ("foam",)}


def mip_bindings(fmt: str) -> Bindings:
    """spectrum_mips.wgsl's bindings: each texture's level above (read) and its own level (written)."""
    above = [texture(f"{name}_above", "2d-array", "unfilterable-float") for name in MIP_TEXTURES]
    return Bindings(*above, *(storage_texture(name, fmt, "2d-array") for name in MIP_TEXTURES), visibility=COMPUTE)


def mip_entry_bindings(entry: str) -> tuple[str, ...]:
    """The bindings (of mip_bindings) the mip entry point ``entry`` binds."""
    return tuple(name for texture_name in MIP_ENTRIES[entry] for name in (f"{texture_name}_above", texture_name))


def foam_step_constants() -> str:
    """FOAM_STEPS as spectrum_fft.wgsl's ``const`` declarations (``"texels only"``: TEXELS_ONLY)."""
    return "\n".join(f"const {step.upper().replace(' ', '_')}: u32 = {value}u;" for step, value in FOAM_STEPS.items())


def dft_wgsl(name: str, size: int) -> str:
    """WGSL ``fn name(x: array<vec4<f32>, size>) -> array<vec4<f32>, size>``: the inverse DFT
    X[k] = sum_n x[n] e^{+2 pi i n k / size} of the two complex sequences in (xy, zw), as
    straight-line radix-2 butterflies with the twiddles as literals (lavapipe runs loops and indexed
    private arrays slowly, straight arithmetic fast)."""
    bits = size.bit_length() - 1
    current = [f"x[{int(format(i, f'0{bits}b')[::-1], 2)}]" for i in range(size)] if bits else ["x[0]"]
    lines = []
    for stage in range(bits):
        half = 1 << stage
        following = [""] * size
        for start in range(0, size, 2 * half):
            for pos in range(half):
                i0, i1 = start + pos, start + pos + half
                product = f"p{stage}_{i1}"
                lines.append(f"    let {product} = {_twiddled(current[i1], pos, 2 * half)};")
                lines.append(f"    let s{stage}_{i0} = {current[i0]} + {product};")
                lines.append(f"    let s{stage}_{i1} = {current[i0]} - {product};")
                following[i0], following[i1] = f"s{stage}_{i0}", f"s{stage}_{i1}"
        current = following
    body = "\n".join(lines)
    return (f"fn {name}(x: array<vec4<f32>, {size}>) -> array<vec4<f32>, {size}> {{\n{body}\n"
            f"    return array<vec4<f32>, {size}>({', '.join(current)});\n}}\n")


def _twiddled(value: str, pos: int, span: int) -> str:
    """``value`` times e^{+2 pi i pos / span}, with the trivial factors 1 and i spelled out."""
    if pos == 0:
        return value
    if 4 * pos == span:
        return f"times_i2({value})"
    angle = 2.0 * math.pi * pos / span
    return f"cmul2({value}, vec2<f32>({math.cos(angle):.17g}, {math.sin(angle):.17g}))"


def fft_layout(n: int) -> dict[str, int]:
    """The transform's constants for size ``n``: M = n / 16 points in step two, invocations a workgroup."""
    return {"N": n, "M": n // FIRST_RADIX, "WORKGROUP": WORKGROUP}

_UNROLL = re.compile(r"^(\s*)//unroll (\w+): (.*)$", re.M)


def expand_unrolled(source: str, constants: dict[str, int]) -> str:
    """Each line ``//unroll COUNT: BODY`` as COUNT lines of BODY with {i} = 0, 1, ... (COUNT: a number or a constant)."""
    def expand(match):
        indent, count, body = match.groups()
        times = int(count) if count.isdigit() else constants[count]
        return "\n".join(indent + body.replace("{i}", str(i)) for i in range(times))
    return _UNROLL.sub(expand, source)


def fft_source(n: int, fmt: str) -> str:
    """spectrum_fft.wgsl for N = ``n`` and spectrum textures of format ``fmt``."""
    layout = fft_layout(n)
    functions = dft_wgsl("dft_16", FIRST_RADIX) + "\n" + dft_wgsl("dft_m", layout["M"])
    source = load_wgsl("spectrum_fft.wgsl", {**{k: str(v) for k, v in layout.items()}, "DFT_FUNCTIONS": functions,
                                              "BINDINGS": fft_bindings(fmt).wgsl(), "TEXEL_STORES": texel_stores(n, fmt),
                                              "FOAM_STEP_CONSTANTS": foam_step_constants(),
                                              "TICK_MASK": hex(TICKS_PER_LOOP - 1), "TICKS_PER_LOOP": f"{float(TICKS_PER_LOOP)!r}"})
    return expand_unrolled(source, layout)
