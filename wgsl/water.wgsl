// Water pass: the projected grid displaced by the surface, shaded in the original's nine layers.
// Local reflection/refraction and scene depth come from earlier passes; when a pass did not run
// its input is a 1x1 texture that means "nothing there" (alpha 0, depth at infinity).
#include "common.wgsl"

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> water: Water;
@group(0) @binding(2) var bump_sampler: sampler;
@group(0) @binding(3) var heightmap: texture_2d<f32>;
@group(0) @binding(4) var sky_sampler: sampler;
@group(0) @binding(5) var sky_cube: texture_cube<f32>;
@group(0) @binding(6) var local_reflection: texture_2d<f32>;
@group(0) @binding(7) var local_refraction: texture_2d<f32>;
@group(0) @binding(8) var scene_depth: texture_depth_2d;

#include "surface.wgsl"

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) rest_xz: vec2<f32>,
    @location(1) position: vec3<f32>,
    @location(2) flat_ndc: vec2<f32>,   // NDC of the same point at height 0, for the distortions
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> VertexOut {
    let n = water.grid_n;
    let uv = vec2<f32>(f32(vertex_index % n), f32(vertex_index / n)) / f32(n - 1u);
    let xz = grid_rest_position(uv);
    let p = surface_position(xz);
    let flat_clip = frame.view_proj * vec4<f32>(xz.x, 0.0, xz.y, 1.0);
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.rest_xz = xz;
    out.position = p;
    out.flat_ndc = flat_clip.xy / max(flat_clip.w, 1e-6);
    return out;
}

fn ndc_to_uv(ndc: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
}

fn sample_local(target_texture: texture_2d<f32>, uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<f32>(textureDimensions(target_texture));
    let texel = vec2<i32>(clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)) * size - 0.5);
    return textureLoad(target_texture, clamp(texel, vec2<i32>(0), vec2<i32>(size) - 1), 0);
}

// View distance of whatever the depth pre-pass drew behind this pixel (reversed-Z infinite: near / z).
fn scene_distance(pixel: vec2<f32>) -> f32 {
    let size = vec2<f32>(textureDimensions(scene_depth));
    let texel = vec2<i32>(clamp(pixel * frame.viewport.zw * size, vec2<f32>(0.0), size - 1.0));
    let z = textureLoad(scene_depth, texel, 0);
    return frame.near / max(z, 1e-30);
}

struct FragmentOut {
    @location(0) color: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    let pixel = in.clip;
    let to_eye = frame.eye.xyz - in.position;
    let distance = length(to_eye);
    let v = to_eye / max(distance, 1e-6);
    // The pixel's footprint on the water, from the rest positions' screen-space derivatives.
    let footprint = length(fwidth(in.rest_xz));
    var n = surface_normal(in.rest_xz, footprint);
    if (dot(n, v) < 0.0) {
        n = -n;  // seen from under the water
    }
    let sun = frame.sun_dir.xyz;
    let daylight = clamp(sun.y, 0.0, 1.0);

    // Depth behind the water, as view depth along the camera axis, in fractions of far.
    let water_depth = frame.near / max(pixel.z, 1e-30);
    let behind = scene_distance(pixel.xy);
    let depth_delta = max(behind - water_depth, 0.0) / frame.far;

    // 1. tint, shallow to deep over tint_depth.
    let tint = mix(water.shallow_color.rgb, water.deep_color.rgb,
                   clamp(depth_delta / max(water.tint_depth, 1e-6), 0.0, 1.0)) * daylight;
    // 2. local refraction, pulled to the flat point and bent by the yaw-space normal.
    let n_yaw = (frame.yaw_view * vec4<f32>(n, 0.0)).xyz;
    let strength = 0.1 * (1.0 - clamp(distance / frame.far, 0.0, 1.0));
    let flat_uv = ndc_to_uv(in.flat_ndc);
    let refraction = sample_local(local_refraction, flat_uv + vec2<f32>(n_yaw.x, n_yaw.z) * strength);
    // 3. depth and clarity.
    let transmission = mix(tint, refraction.rgb,
                           clamp(water.clarity * refraction.a * (1.0 - clamp(depth_delta, 0.0, 1.0)), 0.0, 1.0));
    // 4. global reflection of the sky cube.
    let r = reflect(-v, n);
    let sky = textureSampleLevel(sky_cube, sky_sampler, r, 0.0).rgb;
    // 5. sun highlight.
    let highlight = frame.sun_strength * pow(clamp(dot(r, sun), 0.0, 1.0), frame.sun_shininess);
    // 6. local reflections, the same distortion mirrored in x.
    let local = sample_local(local_reflection, flat_uv + vec2<f32>(-n_yaw.x, n_yaw.z) * strength);
    let reflection = mix(sky + vec3<f32>(highlight), local.rgb, local.a);
    // 7. Fresnel (Schlick, F0 = 0.02).
    let fresnel = 0.02 + 0.98 * pow(1.0 - clamp(dot(n, v), 0.0, 1.0), 5.0);
    var color = mix(transmission, reflection, fresnel);
    // 8. soft edges where the water meets geometry; open water over the sky keeps alpha 1.
    let alpha = clamp(depth_delta / max(water.soft_edge_depth, 1e-6), 0.0, 1.0);
    // 9. fog.
    color = mix(color, frame.fog_color.rgb, fog_amount(frame, distance));

    var out: FragmentOut;
    out.color = vec4<f32>(dithered(color, pixel.xy, frame.dither), alpha);
    switch water.view {
        case VIEW_NORMALS: { out.color = vec4<f32>(srgb_to_linear(n * 0.5 + 0.5), 1.0); }
        case VIEW_FRESNEL: { out.color = vec4<f32>(srgb_to_linear(vec3<f32>(fresnel)), 1.0); }
        case VIEW_ALPHA: { out.color = vec4<f32>(srgb_to_linear(vec3<f32>(alpha)), 1.0); }
        default: {}
    }
    return out;
}
