// Read-back of the per-pixel water solve: surface_hit() for given rays (and the probes it took),
// so tests and the bench compare the GPU's own hits with the float64 first crossings (reference.py).
#include "common.wgsl"

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"
#include "ray_surface.wgsl"

@compute @workgroup_size(WORKGROUP_SIZE)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (2u * id.x >= arrayLength(&outputs)) {
        return;
    }
    let origin = inputs[2u * id.x];
    let ray = inputs[2u * id.x + 1u];  // (dir, t_far; 0: none)
    let hit = surface_hit(origin.xyz, ray.xyz, origin.w, select(RAY_FAR, ray.w, ray.w > 0.0));
    outputs[2u * id.x] = vec4<f32>(select(0.0, 1.0, hit.hit), hit.t, hit.rest);
    outputs[2u * id.x + 1u] = vec4<f32>(hit.normal, f32(hit.probes));
}
