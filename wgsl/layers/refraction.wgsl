// The local refraction layer: the refraction target at the rest point's height-0 uv, bent by the
// yaw-space normal.
fn layer_refraction(w: ptr<function, WaterPixel>) {
    (*w).refraction = sample_local(local_refraction, (*w).flat_uv + vec2<f32>((*w).n_yaw.x, (*w).n_yaw.z) * (*w).strength);
}
