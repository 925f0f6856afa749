// The composite's entries where each pixel solves its own view ray (water.geometry = pixel): the
// main pass drew only the objects, and its depth (sampled here, not attached) says what they hide.
// The water draw covers the rows whose rays can meet the water's slab (Frame.water_rows on the
// CPU, a scissor), the sky draw the others; a ray that misses, or meets the water behind an
// object, shows what lies behind (background()).

// Screen pixels a side of the cone pre-pass's tiles (passes/cone.py: CONE_TILE).
override cone_tile: f32 = 8.0;

// The distance along the pixel's ray up to which its tile's cone is above the water (the cone
// pre-pass, passes/cone.py); 0 where the pass did not run (its 1x1 stand-in).
fn cone_clear_at(pixel: vec2<f32>) -> f32 {
    let last = vec2<i32>(textureDimensions(cone_distance)) - 1;
    return textureLoad(cone_distance, min(vec2<i32>(pixel / cone_tile), last), 0).x;
}

// The water in front of the objects, as the depth test would keep it: the search ends at the
// objects' distance along the ray, so any hit it finds is nearer than they are; it starts where
// the pixel's tile is known to be clear of the water (from above the slab, where the side the ray
// starts on is known whatever the start).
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
    out.hit = surface_hit(frame.eye.xyz, out.ray.dir, max(out.ray.t_near, cone_clear_at(pixel)), object_t);
    let point = frame.eye.xyz + out.hit.t * out.ray.dir;
    out.depth = select(0.0, frame.near / max(view_depth(point), 1e-30), out.hit.hit);
    return out;
}

// The same rays for the water draw that skips what an object hides: drawn in bands of rows, each
// triangle level at the depth where the band's lowest edge meets the level plane just over the
// water's slab (composite.slab_plane_drop), the band's nearest (with no roll a ray's drop depends
// on its row alone), so the depth test (reversed Z, greater-equal) passes every pixel where
// nothing was drawn nearer than the ray's entry into the slab, and skips most of those an object
// hides. There the solve finds nothing (its search ends at the object) and fs_water leaves the
// pixel as it is; lavapipe skips a block of pixels that fails the depth test before shading it,
// where a branch would run for all of them. A point of that plane is the near plane's point
// `to_near` scaled by drop / to_near.y, at view depth near times that, so its depth (near over
// view depth) is to_near.y / drop: clamped to 1 where the plane is nearer than the near plane, and
// to 0 in a band whose rays all rise (they cannot reach the slab from above: only where nothing was
// drawn does fs_water run, for the sky). The depth is the same over the triangle: a sloped one
// would round the rays' interpolation otherwise.
@vertex
fn vs_view_rays_over_slab(@builtin(vertex_index) vertex_index: u32,
                          @builtin(instance_index) band_end: u32) -> RayVertex {
    var out = view_ray_vertex(vertex_index);
    let edge = frame.inv_eye_view_proj * vec4<f32>(0.0, 1.0 - 2.0 * f32(band_end) * frame.viewport.w, 1.0, 1.0);
    out.clip.z = clamp(edge.y / edge.w / shading.slab_plane_drop, 0.0, 1.0);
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
