// Spectrum texels as rgba32float stores them: four f32 (see passes/spectrum_fft.py).
alias Texel = vec4<f32>;

fn pack_texel(v: vec4<f32>) -> Texel {
    return v;
}

fn unpack_texel(t: Texel) -> vec4<f32> {
    return t;
}
