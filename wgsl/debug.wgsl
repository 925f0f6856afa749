// Target views (views.py): one intermediate target shown full screen instead of the frame.
// fs_color: a local reflection/refraction target, its rgb over black and its alpha kept, so the
// image's alpha channel is the target's coverage. fs_depth: the depth pre-pass as grey
// 1 - distance / far: white at the eye, black at far and where nothing was drawn.
#include "common.wgsl"

{{BINDINGS}}

fn source_texel(pixel: vec2<f32>, size: vec2<u32>) -> vec2<i32> {
    let s = vec2<f32>(size);
    return vec2<i32>(clamp(pixel * frame.viewport.zw * s, vec2<f32>(0.0), s - 1.0));
}

@fragment
fn fs_color(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(color_source, source_texel(position.xy, textureDimensions(color_source)), 0);
}

@fragment
fn fs_depth(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let z = textureLoad(depth_source, source_texel(position.xy, textureDimensions(depth_source)), 0);
    let grey = 1.0 - clamp(view_distance(frame, z) / frame.far, 0.0, 1.0);
    return vec4<f32>(vec3<f32>(grey), 1.0);
}
