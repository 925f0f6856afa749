// Ripples (wgpu_ocean/surface/ripples.py): ring waves that floating objects and the camera send
// out, a height over the horizontal position of the surface beneath, added to it by
// surface_sum.wgsl. Each ring is a packet emitted at a source's past position: a Gaussian envelope
// at the group velocity's radius under a carrier at the capillary-gravity dispersion's phase,
// thinned as 1 / sqrt(r) by its spreading. Its bindings (ripples) are declared by the component.

struct Ripples {
    ring: array<vec4<f32>, 64>,     // centre x, z (camera-relative), envelope radius, amplitude (m)
    core: array<vec4<f32>, 64>,     // x: the source's radius (the ring's r is sqrt(d.d + core^2))
    carrier: vec4<f32>,             // wavenumber k, phase omega t (mod 2 pi), envelope width sigma, 0
    reach: vec4<f32>,               // a circle (centre x, z, radius^2) beyond which every envelope is left out, 0
}

// The rings drawn (ripples.ring[0..ripple_rings]): a pipeline constant, as every loop bound; and
// the sigmas from its radius past which an envelope is left out (ripples.py: ENVELOPE_REACH). A
// uniform there crashes lavapipe (Mesa 22.3) at draw time.
override ripple_rings: u32;
override ripple_envelope_reach: f32;

// (height, d/dx, d/dz) of the rings over camera-relative horizontal position xz, faded out where a
// pixel of `footprint` world units spans a wavelength (1 up to a quarter of one).
fn ripples_height(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    let k = ripples.carrier.x;
    let fade = 1.0 - smoothstep(0.5 * PI / k, 2.0 * PI / k, footprint);
    var out = vec3<f32>(0.0);
    let outside = xz - ripples.reach.xy;
    if (fade <= 0.0 || dot(outside, outside) > ripples.reach.z) {
        return out;
    }
    let sigma = ripples.carrier.z;
    for (var i = 0u; i < ripple_rings; i++) {
        let ring = ripples.ring[i];
        let core = ripples.core[i].x;
        let d = xz - ring.xy;
        let r = sqrt(dot(d, d) + core * core);
        let u = (r - ring.z) / sigma;
        if (abs(u) > ripple_envelope_reach) {
            continue;
        }
        let theta = k * r - ripples.carrier.y;
        let c = cos(theta);
        let h = ring.w * sqrt(core / r) * exp(-0.5 * u * u);
        // d/dr of sqrt(core / r) exp(-u^2 / 2) cos(theta).
        let dr = h * ((-0.5 / r - u / sigma) * c - k * sin(theta));
        out += vec3<f32>(h * c, dr * d / r);
    }
    return fade * out;
}
