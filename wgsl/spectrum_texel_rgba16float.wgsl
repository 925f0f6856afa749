// A spectrum texel's fields as an rgba16float texture holds them: each rounded to a half float
// (see passes/spectrum_fft.py).
fn as_stored(v: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(unpack2x16float(pack2x16float(v.xy)), unpack2x16float(pack2x16float(v.zw)));
}
