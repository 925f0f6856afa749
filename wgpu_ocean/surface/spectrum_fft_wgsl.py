"""The spectrum FFT's WGSL, written for one size: spectrum_fft.wgsl with its sizes, its DFTs as
straight-line code and its unrolled lines filled in, and the constants both sides share written
from the Python side.

Why generated: lavapipe compiles a fresh shader at every dispatch whose loops or branches read a
uniform, and runs loops and indexed private arrays slowly, so every size is a constant and the
16- and N/16-point DFTs are butterflies with their twiddles as literals.
"""

from __future__ import annotations

import math
import re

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
    layout = fft_layout(n)
    functions = dft_wgsl("dft_16", FIRST_RADIX) + "\n" + dft_wgsl("dft_m", layout["M"])
    source = load_wgsl("spectrum_fft.wgsl", {**{k: str(v) for k, v in layout.items()}, "DFT_FUNCTIONS": functions,
                                              "FORMAT": fmt, "FOAM_STEP_CONSTANTS": foam_step_constants(),
                                              "TICK_MASK": hex(TICKS_PER_LOOP - 1), "TICKS_PER_LOOP": f"{float(TICKS_PER_LOOP)!r}"})
    return expand_unrolled(source, layout)
