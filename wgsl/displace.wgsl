// Read-back of the surface the water geometry draws: surface_position() for given rest positions,
// so tests compare the GPU's own displacement with the float64 reference in waves.py.
#include "common.wgsl"

@group(0) @binding(0) var<uniform> water: Water;
@group(0) @binding(1) var bump_sampler: sampler;
@group(0) @binding(2) var heightmap: texture_2d<f32>;
@group(0) @binding(3) var<storage, read> rest: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read_write> displaced: array<vec4<f32>>;

#include "surface.wgsl"

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= arrayLength(&rest)) {
        return;
    }
    displaced[id.x] = vec4<f32>(surface_position(rest[id.x]), 1.0);
}
