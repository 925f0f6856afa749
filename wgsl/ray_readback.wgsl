// Read-back of the per-pixel water solve: surface_hit() for given rays, so tests and the sweep
// compare the GPU's own hits with the float64 first crossings in reference.py.
#include "common.wgsl"

@group(0) @binding(0) var<uniform> water: Water;
@group(0) @binding(1) var bump_sampler: sampler;
@group(0) @binding(2) var heightmap: texture_2d<f32>;
@group(0) @binding(3) var<storage, read> rays: array<vec4<f32>>;      // per ray: (eye, t_near), (dir, 0)
@group(0) @binding(4) var<storage, read_write> hits: array<vec4<f32>>; // per ray: (hit, t, rest x, rest z), (normal, 0)

#include "surface.wgsl"
#include "ray_surface.wgsl"

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (2u * id.x >= arrayLength(&hits)) {
        return;
    }
    let origin = rays[2u * id.x];
    let hit = surface_hit(origin.xyz, rays[2u * id.x + 1u].xyz, origin.w);
    hits[2u * id.x] = vec4<f32>(select(0.0, 1.0, hit.hit), hit.t, hit.rest);
    hits[2u * id.x + 1u] = vec4<f32>(hit.normal, 0.0);
}
