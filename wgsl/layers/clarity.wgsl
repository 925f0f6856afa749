// The depth and clarity layer: how much of the refracted scene comes through the tint, less with the
// depth behind the water.
fn layer_clarity(w: ptr<function, WaterPixel>) {
    (*w).transmission = mix((*w).tint, (*w).refraction.rgb,
                            clamp(shading.clarity * (*w).refraction.a * (1.0 - clamp((*w).depth_delta, 0.0, 1.0)), 0.0, 1.0));
}
