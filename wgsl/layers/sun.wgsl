// The sun highlight layer: a Phong lobe around the reflected direction (pow(0, 0) is undefined in
// WGSL: the base stays above 0 for shininess 0).
fn layer_sun(w: ptr<function, WaterPixel>) {
    let highlight = frame.sun_strength * pow(clamp(dot((*w).r, frame.sun_dir.xyz), 1e-6, 1.0), frame.sun_shininess);
    (*w).reflection = (*w).reflection + vec3<f32>(highlight);
}
