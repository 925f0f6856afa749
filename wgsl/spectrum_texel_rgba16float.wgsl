// Spectrum texels as rgba16float stores them: four f16 in two u32 (see passes/spectrum_fft.py).
alias Texel = vec2<u32>;

fn pack_texel(v: vec4<f32>) -> Texel {
    return vec2<u32>(pack2x16float(v.xy), pack2x16float(v.zw));
}

fn unpack_texel(t: Texel) -> vec4<f32> {
    return vec4<f32>(unpack2x16float(t.x), unpack2x16float(t.y));
}
