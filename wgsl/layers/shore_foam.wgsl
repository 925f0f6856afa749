// The shoreline foam layer: a lace of foam where the water is shallow over an object or the shore
// (its depth delta under foam.shore_depth), over the whitecaps, breaking into composite.wgsl's
// foam lace; it moves as the waves change the depth behind the surface. foam_shore is a pipeline
// constant, as foam_whitecaps.
override foam_shore: bool;

fn layer_shore_foam(w: ptr<function, WaterPixel>) {
    if (foam_shore) {
        let lace = foam_lace((*w).rest);
        let shallow = 1.0 - smoothstep(0.0, shading.shore_depth, (*w).depth_delta);
        // Dense foam right at the edge, breaking into lace further out.
        let amount = shading.shore * smoothstep(1.0 - shallow, 1.0 - shallow + 0.25, lace);
        (*w).foam = 1.0 - (1.0 - (*w).foam) * (1.0 - amount);
        (*w).color = mix((*w).color, foam_lit(w), amount);
    }
}
