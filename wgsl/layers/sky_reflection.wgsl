// The global reflection layer: the sky cube in the reflected view direction (water_pixel samples it:
// the one sky sample a pixel takes, along the view ray where no water is).
fn layer_sky_reflection(w: ptr<function, WaterPixel>) {
    (*w).reflection = (*w).sky;
}
