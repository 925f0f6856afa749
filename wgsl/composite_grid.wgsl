// The composite's entries where the projected grid drew the water (water.geometry = grid): its
// G-buffer holds each pixel's rest position and depth, the main depth (attached read-only) picks
// the pixels: fs_sky where it is still cleared (0), fs_water where anything was drawn.

@fragment
fn fs_water(@builtin(position) position: vec4<f32>, @location(0) to_near: vec3<f32>) -> @location(0) vec4<f32> {
    let surface = textureLoad(water_surface, vec2<i32>(position.xy), 0);
    if (surface.x == NO_WATER) {
        // An object, already shaded by the main pass (the depth test says something is here, even
        // where the pre-pass saw none: a wireframe's line); under water, veiled by what lies in front.
        return background(position.xy, vec3<f32>(0.0), max(scene_depth_at(position.xy), 1e-30));
    }
    // to_near ends at view depth near; the water lies at view depth near / depth along it.
    let point = frame.eye.xyz + to_near / surface.z;
    let to_eye = frame.eye.xyz - point;
    let distance = length(to_eye);
    let v = to_eye / max(distance, 1e-6);
    var n: vec3<f32>;
    if (shading.vertex_normals == 1u) {
        let xz = unpack_normal_xz(surface.w);
        n = vec3<f32>(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y);
    } else {
        n = shading_normal(surface.xy, distance, v);
    }
    var pixel_state = water_pixel(position.xy, surface.xy, point, distance, v, n, scene_depth_at(position.xy), true);
    let shaded = shade_water(&pixel_state);
    return finish_water(shaded, position.xy, view_distance(frame, surface.z));
}

@fragment
fn fs_sky(@builtin(position) position: vec4<f32>, @location(0) to_near: vec3<f32>) -> @location(0) vec4<f32> {
    return background(position.xy, sky(to_near), 0.0);
}
