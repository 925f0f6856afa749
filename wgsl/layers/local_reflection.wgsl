// The local reflections layer: the reflection target, with the refraction's distortion mirrored in x,
// over the sky and sun where it holds an object.
fn layer_local_reflection(w: ptr<function, WaterPixel>) {
    let local = sample_local(local_reflection, (*w).flat_uv + vec2<f32>(-(*w).n_yaw.x, (*w).n_yaw.z) * (*w).strength);
    (*w).reflection = mix((*w).reflection, local.rgb, local.a);
}
