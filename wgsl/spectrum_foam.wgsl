// Whitecaps of the spectrum sea (wgpu_ocean/passes/spectrum_fft.py): where a cascade's crests fold
// (its Jacobian below foam.threshold), and the trail they leave, as a pure function of time.
//
// The trail is a history kept per texel in fixed point: on a lattice of times (lattice_step
// apart), h_n = max(h_(n-1) - decay, fold_n), which is exactly max over j <= n of
// (fold_j - (n - j) decay) clamped at 0. In integers this recurrence has no rounding, and
// samples older than FOAM_ONE / decay steps have decayed to 0: started from zero that many steps
// back or carried over from earlier frames, it gives the same bits (a render at time t equals an
// animation's frame at t, byte for byte). fold_step advances it by one lattice time (whose fields
// the FFT has just written into level 0 of the texel buffers); compose writes the frame's foam:
// the history decayed since its last lattice time, or the folding now, whichever is more.

const FOAM_ONE: f32 = 65536.0;     // spectrum_fft.FOAM_ONE
const WORKGROUP: u32 = 64u;         // spectrum_fft.FOAM_WORKGROUP

struct SpectrumFoam {
    threshold: f32,     // Jacobian below which foam forms
    ramp: f32,          // the Jacobian drop from the threshold to full foam
    decay_now: f32,     // the history's decay since its last lattice time, in FOAM_ONE units
    decay_step: u32,    // decay per lattice step, in FOAM_ONE units
    texels: u32,        // cascades x N x N: the level-0 texels updated
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

{{TEXEL_CODEC}}

@group(0) @binding(0) var<uniform> foam: SpectrumFoam;
@group(0) @binding(1) var<storage, read> displacement: array<Texel>;
@group(0) @binding(2) var<storage, read> derivatives: array<Texel>;
@group(0) @binding(3) var<storage, read_write> history: array<u32>;
@group(0) @binding(4) var<storage, read_write> foam_texels: array<Texel>;

// The folding at level-0 texel i, 0..1 in FOAM_ONE units: the cascade's own Jacobian
// (1 + dDx/dx)(1 + dDz/dz) - (dDx/dz)^2 below the threshold, over the ramp.
fn fold(i: u32) -> f32 {
    let d = unpack_texel(derivatives[i]);
    let cross_term = unpack_texel(displacement[i]).w;
    let jacobian = (1.0 + d.z) * (1.0 + d.w) - cross_term * cross_term;
    return round(clamp((foam.threshold - jacobian) / foam.ramp, 0.0, 1.0) * FOAM_ONE);
}

// Invocations past the texels redo the last one (same value): a uniform in a branch would make
// lavapipe compile a new shader at every dispatch.
@compute @workgroup_size(WORKGROUP)
fn fold_step(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = min(id.x, foam.texels - 1u);
    let h = history[i];
    history[i] = max(h - min(h, foam.decay_step), u32(fold(i)));
}

@compute @workgroup_size(WORKGROUP)
fn compose(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = min(id.x, foam.texels - 1u);
    let trail = max(f32(history[i]) - foam.decay_now, 0.0);
    foam_texels[i] = pack_texel(vec4<f32>(max(trail, fold(i)) / FOAM_ONE, 0.0, 0.0, 0.0));
}
