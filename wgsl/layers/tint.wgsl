// The tint layer: shallow to deep over tint_depth of what lies behind the water, dimmed by daylight.
fn layer_tint(w: ptr<function, WaterPixel>) {
    (*w).tint = mix(shading.shallow_color.rgb, shading.deep_color.rgb,
                    clamp((*w).depth_delta / max(shading.tint_depth, 1e-6), 0.0, 1.0)) * (*w).daylight;
}
