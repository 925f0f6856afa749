// The whitecaps layer: foam where the sea's crests break and in the trail they leave behind
// (the surface model's surface_whitecaps: the spectrum sea's foam textures; none on the Gerstner
// waves), over the water's colour. foam_whitecaps is a pipeline constant: off, the layer compiles
// to nothing (a uniform-steered branch would cost both sides on lavapipe).
override foam_whitecaps: bool;

// Close up a whitecap is not a smooth veil: its cover (the share of the water foaming) breaks into
// patches (whitecap_lace, metres) and those into lace (foam_lace, a quarter metre), the densest
// first, so that a larger cover whitens more of the water. Where a pixel spans a cell of either
// the noise would alias into speckle, so each fades out over footprints of WHITECAP_LACE_FADE of
// its cell: far off a whitecap is its cover itself (its mean).
const WHITECAP_LACE_EDGE: f32 = 0.12;
const WHITECAP_LACE_FADE: vec2<f32> = vec2<f32>(0.1, 0.6);

fn lace_detail(footprint: f32, cell: f32) -> f32 {
    return 1.0 - smoothstep(WHITECAP_LACE_FADE.x, WHITECAP_LACE_FADE.y, footprint / cell);
}

fn layer_whitecaps(w: ptr<function, WaterPixel>) {
    if (foam_whitecaps) {
        let cover = surface_whitecaps((*w).rest, (*w).footprint);
        let fine = mix(0.5, foam_lace((*w).rest), lace_detail((*w).footprint, FOAM_LACE_CELL));
        let pattern = 0.6 * whitecap_lace((*w).rest) + 0.4 * fine;
        let lace = smoothstep(1.0 - cover - WHITECAP_LACE_EDGE, 1.0 - cover + WHITECAP_LACE_EDGE, pattern);
        let detail = lace_detail((*w).footprint, WHITECAP_LACE_CELL);
        (*w).foam = shading.whitecaps * mix(cover, lace * step(1e-4, cover), detail);
        (*w).color = mix((*w).color, foam_lit(w), (*w).foam);
    }
}
