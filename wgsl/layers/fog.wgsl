// The fog layer: towards the fog colour with the distance from the eye.
fn layer_fog(w: ptr<function, WaterPixel>) {
    (*w).color = mix((*w).color, frame.fog_color.rgb, fog_amount(frame, (*w).distance));
}
