// Composite: the water's nine shading layers from the G-buffer the water geometry wrote, and the
// sky cube where nothing was drawn; two full-screen draws over the main pass's colour (objects
// show through the soft edges), so each pixel is shaded once, whatever the density of the grid.
// The main depth is attached read-only and the depth test picks each draw's pixels: fs_sky where
// it is still cleared (0), fs_water where something was drawn. A branch would not do: a software
// rasteriser runs both sides of it for every pixel. With the eye under the water, everything is
// seen through it: colours fade with distance towards the deep tint, and "nothing" is deep water.
#include "common.wgsl"

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> water: Water;
@group(0) @binding(2) var bump_sampler: sampler;
@group(0) @binding(3) var heightmap: texture_2d<f32>;
@group(0) @binding(4) var sky_sampler: sampler;
@group(0) @binding(5) var sky_cube: texture_cube<f32>;
@group(0) @binding(6) var local_reflection: texture_2d<f32>;
@group(0) @binding(7) var local_refraction: texture_2d<f32>;
@group(0) @binding(8) var scene_depth: texture_depth_2d;     // depth pre-pass: what lies behind the water
@group(0) @binding(9) var water_surface: texture_2d<f32>;    // the G-buffer

#include "surface.wgsl"

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_position(vertex_index);
}

fn ndc_of(pixel: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(pixel.x * frame.viewport.z * 2.0 - 1.0, 1.0 - pixel.y * frame.viewport.w * 2.0);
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
    return frame.near / max(textureLoad(scene_depth, texel, 0), 1e-30);
}

fn sky(direction: vec3<f32>) -> vec3<f32> {
    return textureSampleLevel(sky_cube, sky_sampler, direction, 0.0).rgb;
}

// The nine layers of the original, mixing display values as it did; returns colour and soft-edge alpha.
fn shade_water(pixel: vec2<f32>, surface: vec4<f32>, depth: f32) -> vec4<f32> {
    let clip = frame.inv_view_proj * vec4<f32>(ndc_of(pixel), depth, 1.0);
    let position = clip.xyz / clip.w;
    let to_eye = frame.eye.xyz - position;
    let distance = length(to_eye);
    let v = to_eye / max(distance, 1e-6);
    var n: vec3<f32>;
    if (water.vertex_normals == 1u) {
        let xz = unpack_normal_xz(surface.w);
        n = vec3<f32>(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y);
    } else {
        // A pixel's footprint on the water, stretched by the grazing angle.
        let footprint = distance * frame.pixel_angle / max(abs(v.y), 1e-3);
        n = surface_normal(surface.xy, footprint);
    }
    // Seen from below, the surface faces the eye downwards. Above the water a normal facing away
    // from the eye is a slope seen edge-on (the Fresnel term takes it as grazing): not flipped.
    if (water.underwater == 1u) {
        n = -n;
    }
    let sun = frame.sun_dir.xyz;
    let daylight = clamp(sun.y, 0.0, 1.0);

    // Depth behind the water, as view depth along the camera axis, in fractions of far.
    let water_depth = frame.near / max(depth, 1e-30);
    let depth_delta = max(scene_distance(pixel) - water_depth, 0.0) / frame.far;

    // 1. tint, shallow to deep over tint_depth.
    let tint = mix(water.shallow_color.rgb, water.deep_color.rgb,
                   clamp(depth_delta / max(water.tint_depth, 1e-6), 0.0, 1.0)) * daylight;
    // 2. local refraction, pulled to the point at height 0 and bent by the yaw-space normal.
    let n_yaw = (frame.yaw_view * vec4<f32>(n, 0.0)).xyz;
    let strength = 0.1 * (1.0 - clamp(distance / frame.far, 0.0, 1.0));
    let flat_clip = frame.view_proj * vec4<f32>(surface.x, 0.0, surface.y, 1.0);
    let flat_uv = ndc_to_uv(flat_clip.xy / max(flat_clip.w, 1e-6));
    let refraction = sample_local(local_refraction, flat_uv + vec2<f32>(n_yaw.x, n_yaw.z) * strength);
    // 3. depth and clarity.
    let transmission = mix(tint, refraction.rgb,
                           clamp(water.clarity * refraction.a * (1.0 - clamp(depth_delta, 0.0, 1.0)), 0.0, 1.0));
    // 4. global reflection of the sky cube.
    let r = reflect(-v, n);
    // 5. sun highlight (pow(0, 0) is undefined in WGSL: keep the base above 0 for shininess 0).
    let highlight = frame.sun_strength * pow(clamp(dot(r, sun), 1e-6, 1.0), frame.sun_shininess);
    // 6. local reflections, the same distortion mirrored in x.
    let local = sample_local(local_reflection, flat_uv + vec2<f32>(-n_yaw.x, n_yaw.z) * strength);
    let reflection = mix(sky(r) + vec3<f32>(highlight), local.rgb, local.a);
    // 7. Fresnel (Schlick, F0 = 0.02).
    let c = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    let fresnel = 0.02 + 0.98 * (c * c) * (c * c) * c;
    var color = mix(transmission, reflection, fresnel);
    // 8. soft edges where the water meets geometry; open water over the sky keeps alpha 1.
    let alpha = clamp(depth_delta / max(water.soft_edge_depth, 1e-6), 0.0, 1.0);
    // 9. fog.
    color = mix(color, frame.fog_color.rgb, fog_amount(frame, distance));

    switch water.view {
        case VIEW_NORMALS: { return vec4<f32>(n * 0.5 + 0.5, 1.0); }
        case VIEW_FRESNEL: { return vec4<f32>(vec3<f32>(fresnel), 1.0); }
        case VIEW_ALPHA: { return vec4<f32>(vec3<f32>(alpha), 1.0); }
        default: { return vec4<f32>(color, alpha); }
    }
}

// Seen from under the water: the deep tint lit by the sun, and how much of it lies in front of
// something at view depth `distance` (Beer-Lambert over water.visibility).
fn underwater_color() -> vec3<f32> {
    return water.deep_color.rgb * clamp(frame.sun_dir.y, 0.0, 1.0);
}

fn underwater_amount(distance: f32) -> f32 {
    return 1.0 - exp(-distance / max(water.visibility * frame.far, 1e-6));
}

@fragment
fn fs_water(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let surface = textureLoad(water_surface, vec2<i32>(position.xy), 0);
    if (surface.x == NO_WATER) {
        // An object, already shaded by the main pass; under water, veiled by what lies in front.
        if (water.underwater == 1u) {
            return vec4<f32>(underwater_color(), underwater_amount(scene_distance(position.xy)));
        }
        return vec4<f32>(0.0);
    }
    var shaded = shade_water(position.xy, surface, surface.z);
    if (water.view != VIEW_SHADED) {
        return shaded;
    }
    if (water.underwater == 1u) {
        let distance = frame.near / max(surface.z, 1e-30);
        shaded = vec4<f32>(mix(shaded.rgb, underwater_color(), underwater_amount(distance)), shaded.a);
    }
    return vec4<f32>(dithered(shaded.rgb, position.xy, frame.dither), shaded.a);
}

@fragment
fn fs_sky(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let far_point = frame.inv_view_proj * vec4<f32>(ndc_of(position.xy), 1e-6, 1.0);
    let direction = normalize(far_point.xyz / far_point.w - frame.eye.xyz);
    let color = select(sky(direction), underwater_color(), water.underwater == 1u);
    return vec4<f32>(dithered(color, position.xy, frame.dither), 1.0);
}
