// The composite's entries where each pixel solves its own view ray (water.geometry = pixel): the
// main pass drew only the objects, and its depth (sampled here, not attached) says what they hide.
// The water draw covers the rows whose rays can meet the water's slab (Frame.water_rows on the
// CPU, a scissor), the sky draw the others; a ray that misses, or meets the water behind an
// object, shows what lies behind (background()).

// The water in front of the objects, as the depth test would keep it: the search ends at the
// objects' distance along the ray, so any hit it finds is nearer than they are.
struct WaterInFront {
    hit: SurfaceHit,
    ray: ViewRay,
    depth: f32,             // the hit's reversed-Z depth (0 where it missed)
    object_depth: f32,
}

fn water_in_front(pixel: vec2<f32>, to_near: vec3<f32>) -> WaterInFront {
    var out: WaterInFront;
    out.ray = view_ray(to_near);
    out.object_depth = scene_depth_at(pixel);
    // Nothing is searched behind an object: the object's distance along this ray.
    let object_t = view_distance(frame, out.object_depth) * out.ray.t_near / frame.near;
    out.hit = surface_hit(frame.eye.xyz, out.ray.dir, out.ray.t_near, object_t);
    let point = frame.eye.xyz + out.hit.t * out.ray.dir;
    out.depth = select(0.0, frame.near / max(view_depth(point), 1e-30), out.hit.hit);
    return out;
}

@fragment
fn fs_water(@builtin(position) position: vec4<f32>, @location(0) to_near: vec3<f32>) -> @location(0) vec4<f32> {
    let water = water_in_front(position.xy, to_near);
    let point = frame.eye.xyz + water.hit.t * water.ray.dir;
    let v = -water.ray.dir;
    let n = shading_normal(water.hit.rest, water.hit.t, v);
    var pixel_state = water_pixel(position.xy, water.hit.rest, point, water.hit.t, v, n, water.object_depth, water.hit.hit);
    let shaded = finish_water(shade_water(&pixel_state), position.xy, view_depth(point));
    return select(background(position.xy, pixel_state.sky, water.object_depth), shaded, water.hit.hit);
}

// Above the water the sky shows only where the main pass drew nothing, which it left clear (alpha
// 0): the draw is blended by one minus that alpha (composite.SKY_OVER_CLEAR), so it reads no depth.
// From below, everything is seen through the water: the objects veiled, by their depth.
@fragment
fn fs_sky(@builtin(position) position: vec4<f32>, @location(0) to_near: vec3<f32>) -> @location(0) vec4<f32> {
    let sky_color = sky(to_near);
    let open = vec4<f32>(dithered(sky_color, position.xy, frame.dither), 1.0);
    return select(open, background(position.xy, sky_color, scene_depth_at(position.xy)), eye_underwater);
}

// The depth the frame shows, for Renderer.read_depth: the water's where it is in front, else the
// objects' (the same solve as fs_water, in the same rows).
@fragment
fn fs_depth(@builtin(position) position: vec4<f32>, @location(0) to_near: vec3<f32>) -> @location(0) vec4<f32> {
    let water = water_in_front(position.xy, to_near);
    return vec4<f32>(select(water.object_depth, water.depth, water.hit.hit), 0.0, 0.0, 0.0);
}
