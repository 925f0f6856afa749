// Layer 9, shoreline foam: a lace of foam where the water is shallow over an object or the shore
// (its depth delta under foam.shore_depth), over the whitecaps. The lace is value noise fixed in
// the world (the render origin reduced modulo its period on the CPU); it moves as the waves change
// the depth behind the surface. foam_shore is a pipeline constant, as foam_whitecaps.
override foam_shore: bool;

const SHORE_LACE_CELLS: i32 = 64;      // noise cells per period (composite.SHORE_LACE_PERIOD)
const SHORE_LACE_CELL: f32 = 0.25;     // world units per cell

fn shore_lace_hash(cell: vec2<i32>) -> f32 {
    let c = vec2<u32>(((cell % SHORE_LACE_CELLS) + SHORE_LACE_CELLS) % SHORE_LACE_CELLS);
    var h = c.x * 1597334677u ^ c.y * 3812015801u;
    h = (h ^ (h >> 16u)) * 2246822519u;
    h = h ^ (h >> 13u);
    return f32(h & 0xffffu) / 65535.0;
}

// Smoothly interpolated value noise 0..1 at p cells, repeating every SHORE_LACE_CELLS.
fn shore_lace_noise(p: vec2<f32>) -> f32 {
    let i = vec2<i32>(floor(p));
    let f = p - floor(p);
    let s = f * f * (3.0 - 2.0 * f);
    let a = mix(shore_lace_hash(i), shore_lace_hash(i + vec2<i32>(1, 0)), s.x);
    let b = mix(shore_lace_hash(i + vec2<i32>(0, 1)), shore_lace_hash(i + vec2<i32>(1, 1)), s.x);
    return mix(a, b, s.y);
}

fn layer_shore_foam(w: ptr<function, WaterPixel>) {
    if (foam_shore) {
        let cells = ((*w).rest + shading.foam_origin) / SHORE_LACE_CELL;
        let lace = 0.65 * shore_lace_noise(cells) + 0.35 * shore_lace_noise(cells * 2.0 + vec2<f32>(17.0, 5.0));
        let shallow = 1.0 - smoothstep(0.0, shading.shore_depth, (*w).depth_delta);
        // Dense foam right at the edge, breaking into lace further out.
        let amount = shading.shore * smoothstep(1.0 - shallow, 1.0 - shallow + 0.25, lace);
        (*w).foam = 1.0 - (1.0 - (*w).foam) * (1.0 - amount);
        (*w).color = mix((*w).color, foam_lit(w), amount);
    }
}
