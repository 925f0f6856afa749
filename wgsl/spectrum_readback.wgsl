// Read-back of the spectrum sea as the water sees it: spectrum_surface.wgsl's functions at given
// rest positions and footprints, so tests compare the very sampling code the water passes include
// with the float64 twin (wgpu_ocean/surface/spectrum_readback.py).

#include "common.wgsl"

// The chunk's bindings (surface/spectrum.py), then queries: (x, z, footprint, 0) camera-relative,
// and answers: per query (displacement, jacobian), (normal, whitecaps).
{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"

@compute @workgroup_size(WORKGROUP_SIZE)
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
