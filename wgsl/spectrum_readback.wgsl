// Read-back of the spectrum sea as the water sees it: spectrum_surface.wgsl's functions at given
// rest positions and footprints, so tests compare the very sampling code the water passes include
// with the float64 twin (wgpu_ocean/spectrum/readback.py).

#include "common.wgsl"

@group(0) @binding(0) var<uniform> spectrum: SpectrumSurface;
@group(0) @binding(1) var spectrum_displacement_texture: texture_2d_array<f32>;
@group(0) @binding(2) var spectrum_derivatives_texture: texture_2d_array<f32>;
@group(0) @binding(3) var spectrum_sampler: sampler;
@group(0) @binding(4) var<storage, read> queries: array<vec4<f32>>;   // (x, z, footprint, 0), camera-relative
@group(0) @binding(5) var<storage, read_write> answers: array<vec4<f32>>; // per query: (displacement, jacobian), (normal, whitecaps)
@group(0) @binding(6) var spectrum_foam_texture: texture_2d_array<f32>;

#include "spectrum_surface.wgsl"

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= arrayLength(&queries)) {
        return;
    }
    let q = queries[id.x];
    let displacement = select(spectrum_displacement_filtered(q.xy, q.z), spectrum_displacement(q.xy), q.z == 0.0);
    let derivatives = spectrum_derivatives(q.xy, q.z);
    answers[2u * id.x] = vec4<f32>(displacement, spectrum_jacobian_from(derivatives));
    answers[2u * id.x + 1u] = vec4<f32>(spectrum_normal_from(derivatives), surface_whitecaps(q.xy, q.z));
}
