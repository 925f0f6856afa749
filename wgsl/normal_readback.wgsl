// Read-back of the surface's shading normal: surface_normal() for given rest positions and pixel
// footprints (inputs: x, z, footprint, 0), so tests compare the GPU's own normals with the surface
// model's float64 twin.
#include "common.wgsl"

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"

@compute @workgroup_size(WORKGROUP_SIZE)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= arrayLength(&inputs)) {
        return;
    }
    let q = inputs[id.x];
    outputs[id.x] = vec4<f32>(surface_normal(q.xy, q.z), 0.0);
}
