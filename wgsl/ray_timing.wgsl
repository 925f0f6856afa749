// The per-pixel water solve alone: one full-screen triangle whose fragment solves its pixel's view
// ray and writes what a G-buffer would hold (t, rest xz, hit), so solver_bench.py can time
// surface_hit() at a given resolution and pipeline constants, and fs_rays the pass without it.
#include "common.wgsl"

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> water: Water;
@group(0) @binding(2) var bump_sampler: sampler;
@group(0) @binding(3) var heightmap: texture_2d<f32>;

#include "surface.wgsl"
#include "ray_surface.wgsl"

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_position(vertex_index);
}

struct ViewRay {
    dir: vec3<f32>,
    t_near: f32,    // the near plane's distance along it
}

fn view_ray(pixel: vec2<f32>) -> ViewRay {
    let ndc = vec2<f32>(pixel.x * frame.viewport.z * 2.0 - 1.0, 1.0 - pixel.y * frame.viewport.w * 2.0);
    // Reversed-Z: ndc z 1 is the near plane, a tiny z a point far along the same ray.
    let near_clip = frame.inv_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    let far_clip = frame.inv_view_proj * vec4<f32>(ndc, 1e-6, 1.0);
    var ray: ViewRay;
    ray.dir = normalize(far_clip.xyz / far_clip.w - frame.eye.xyz);
    ray.t_near = length(near_clip.xyz / near_clip.w - frame.eye.xyz);
    return ray;
}

@fragment
fn fs_solve(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let ray = view_ray(position.xy);
    let hit = surface_hit(frame.eye.xyz, ray.dir, ray.t_near);
    return vec4<f32>(hit.t, hit.rest, select(0.0, 1.0, hit.hit));
}

// The same pass without the solve: what the view ray and the target write cost alone.
@fragment
fn fs_rays(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let ray = view_ray(position.xy);
    return vec4<f32>(ray.dir, ray.t_near);
}
