// Layer 8, whitecaps: foam where the sea's crests fold and in the trail they leave behind
// (the surface model's surface_whitecaps: the spectrum sea's foam textures; none on the Gerstner
// waves), over the water's colour. foam_whitecaps is a pipeline constant: off, the layer compiles
// to nothing (a uniform-steered branch would cost both sides on lavapipe).
override foam_whitecaps: bool;

fn layer_whitecaps(w: ptr<function, WaterPixel>) {
    if (foam_whitecaps) {
        (*w).foam = shading.whitecaps * surface_whitecaps((*w).rest, (*w).footprint);
        (*w).color = mix((*w).color, foam_lit(w), (*w).foam);
    }
}
