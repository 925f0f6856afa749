// A spectrum texel's fields as an rgba32float texture holds them: as they are (see passes/spectrum_fft.py).
fn as_stored(v: vec4<f32>) -> vec4<f32> {
    return v;
}
