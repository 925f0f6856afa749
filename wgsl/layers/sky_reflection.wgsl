// Layer 4, global reflection: the sky cube in the reflected view direction.
fn layer_sky_reflection(w: ptr<function, WaterPixel>) {
    (*w).r = reflect(-(*w).v, (*w).n);
    (*w).reflection = sky((*w).r);
}
