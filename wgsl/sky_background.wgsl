// Sky background of the main pass: the sky cubemap seen through each pixel, at infinite depth.
#include "common.wgsl"

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var sky_sampler: sampler;
@group(0) @binding(2) var sky_cube: texture_cube<f32>;

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_position(vertex_index);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let ndc = vec2<f32>(position.x * frame.viewport.z * 2.0 - 1.0, 1.0 - position.y * frame.viewport.w * 2.0);
    let far_point = frame.inv_view_proj * vec4<f32>(ndc, 1e-6, 1.0);
    let direction = normalize(far_point.xyz / far_point.w - frame.eye.xyz);
    let color = textureSampleLevel(sky_cube, sky_sampler, direction, 0.0).rgb;
    return vec4<f32>(dithered(color, position.xy, frame.dither), 1.0);
}
