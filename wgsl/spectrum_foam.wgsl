// Whitecaps of the spectrum sea (wgpu_ocean/surface/spectrum_fft.py): where the breaking cascade's
// crests break (its Jacobian below foam.threshold, see spectrum/foam.py), and the trail they leave,
// as a pure function of time. The other cascades make no foam.
// Included by spectrum_fft.wgsl, whose row transform hands each level-0 texel's fields, as it
// stores them, straight to these functions (so the foam costs no second read of the texels).
//
// The trail is a history kept per texel in fixed point: on a lattice of times (lattice_step
// apart), h_n = max(h_(n-1) - decay, fold_n), which is exactly max over j <= n of
// (fold_j - (n - j) decay) clamped at 0. In integers this recurrence has no rounding, and
// samples older than FOAM_ONE / decay steps have decayed to 0: started from zero that many steps
// back or carried over from earlier frames, it gives the same bits (a render at time t equals an
// animation's frame at t, byte for byte). advance_history folds in one lattice time (whose fields
// the transform has just made); compose_foam writes the frame's foam: the history decayed since
// its last lattice time, or the folding now, whichever is more.

const FOAM_ONE: f32 = 65536.0;     // spectrum/foam.py's FOAM_ONE

struct SpectrumFoam {
    cascade: u32,       // the cascade whose crests break (0xffffffff: none)
    threshold: f32,     // Jacobian below which foam forms
    ramp: f32,          // the Jacobian drop from the threshold to full foam
    decay_now: f32,     // the history's decay since its last lattice time, in FOAM_ONE units
    decay_step: u32,    // decay per lattice step, in FOAM_ONE units
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

// Its bindings (declared with spectrum_fft.wgsl's, spectrum_fft_wgsl.fft_bindings): the uniform block
// `foam`, `history` (a u32 per level-0 texel), `foam_texture` and `foam_texture_1` (levels 0 and 1).

// The breaking of a texel, 0..1 in FOAM_ONE units: the cascade's own Jacobian
// (1 + dDx/dx)(1 + dDz/dz) - (dDx/dz)^2 below the threshold, over the ramp; 0 but on the
// breaking cascade.
fn fold(displacement: vec4<f32>, derivatives: vec4<f32>) -> u32 {
    let jacobian = (1.0 + derivatives.z) * (1.0 + derivatives.w) - displacement.w * displacement.w;
    let breaking = u32(round(clamp((foam.threshold - jacobian) / foam.ramp, 0.0, 1.0) * FOAM_ONE));
    return select(0u, breaking, of_cascade.cascade == foam.cascade);
}

fn advance_history(i: u32, fold_now: u32) {
    let h = history[i];
    history[i] = max(h - min(h, foam.decay_step), fold_now);
}

// Level-0 texel `texel` of the cascade's foam, history index i; returns the coverage stored.
fn compose_foam(texel: vec2<u32>, i: u32, fold_now: u32) -> f32 {
    let trail = max(f32(history[i]) - foam.decay_now, 0.0);
    let coverage = max(trail, f32(fold_now)) / FOAM_ONE;
    store_foam_texture(texel, vec4<f32>(coverage, 0.0, 0.0, 0.0));
    return coverage;
}
