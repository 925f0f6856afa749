// Composite: the water's shading layers and the sky, once per pixel, over the main pass's colour
// (objects show through the soft edges). Where the water is comes from one of two sources (the
// scene's water.geometry), each an include that holds the fragment entries:
// - grid (composite_grid.wgsl): the projected grid's G-buffer; the main depth is attached
//   read-only and the depth test picks each draw's pixels, fs_sky where nothing was drawn,
//   fs_water where something was;
// - pixel (composite_pixel.wgsl): each pixel's view ray solved against the surface
//   (ray_surface.wgsl), in the rows that can see the water; the objects' depth is sampled.
// A branch would not do for picking sky or water: a software rasteriser runs both sides of it for
// every pixel. With the eye under the water, everything is seen through it: colours fade with
// distance towards the deep tint, and "nothing" is deep water.
#include "common.wgsl"

// The water's shading parameters (display colours, fractions of Frame.far), packed by composite.py.
struct Shading {
    deep_color: vec4<f32>,
    shallow_color: vec4<f32>,
    clarity: f32,
    tint_depth: f32,
    soft_edge_depth: f32,
    visibility: f32,                // under water: distance light falls to 1/e
    view: u32,                      // 0 shades the water; k shows the k-th water view (views.py)
    vertex_normals: u32,            // 1: the original's per-vertex normals, packed in the G-buffer
    foam_color: vec4<f32>,          // foam in full sunlight (display values)
    foam_origin: vec2<f32>,         // the render origin modulo the foam lace's period
    whitecaps: f32,                 // opacity of the whitecaps
    shore: f32,                     // opacity of the shoreline foam
    shore_depth: f32,               // depth difference over which the shoreline foam fades out
    subsurface: f32,                // strength of the light through the crests
    crest_height: f32,              // height above the rest level where a crest is thinnest (m)
    whitecap_origin: vec2<f32>,     // the render origin modulo the whitecaps' coarse lace's period
    slab_plane_drop: f32,           // pixel, eye above the water: the level plane over the slab that
                                    // the depth-tested water draw lies on, its height less the eye's
}

// Whether the eye is below the surface: a pipeline constant, not a uniform, so that the view from
// above carries none of the fades and veils of the view from below (a select pays for both on
// every pixel: 2 to 3 ms of lavapipe's CPU time a 1024x1024 frame). The composite compiles once
// more the first time the eye goes under.
override eye_underwater: bool;

// One water pixel as the layers see it: what the composite worked out first, and what each layer
// adds for the ones after it (in the order of composite.LAYERS).
struct WaterPixel {
    pixel: vec2<f32>,
    rest: vec2<f32>,                // rest position xz on the plane (camera-relative)
    position: vec3<f32>,            // the displaced surface point
    distance: f32,                  // from the eye
    footprint: f32,                 // the pixel's size on the water, stretched by the grazing angle
    v: vec3<f32>,                   // unit, towards the eye
    n: vec3<f32>,                   // unit surface normal, facing the eye's side of the water
    n_yaw: vec3<f32>,               // the normal in the yaw-only view space (the distortions)
    depth_delta: f32,               // depth of what lies behind the water, fractions of far
    daylight: f32,                  // clamp(sun.y, 0, 1)
    flat_uv: vec2<f32>,             // screen uv of the rest point at height 0
    strength: f32,                  // the local targets' distortion strength
    r: vec3<f32>,                   // the direction the pixel's one sky sample looks along: the
                                    // reflected view ray, or where no water is, the view ray
    sky: vec3<f32>,                 // the sky cube along r
    tint: vec3<f32>,
    refraction: vec4<f32>,
    transmission: vec3<f32>,        // what comes through the water
    reflection: vec3<f32>,          // what the water mirrors
    fresnel: f32,
    color: vec3<f32>,
    foam: f32,                      // foam coverage 0..1 (whitecaps and shoreline)
    alpha: f32,
}

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"
{{WATER_SOURCE_CHUNKS}}

fn ndc_to_uv(ndc: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
}

fn sample_local(target_texture: texture_2d<f32>, uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<f32>(textureDimensions(target_texture));
    let texel = vec2<i32>(clamp(uv, vec2<f32>(0.0), vec2<f32>(1.0)) * size - 0.5);
    return textureLoad(target_texture, clamp(texel, vec2<i32>(0), vec2<i32>(size) - 1), 0);
}

// The objects' depth behind this pixel (reversed-Z, 0: none): the depth pre-pass's, or the main
// pass's where it drew only the objects.
fn scene_depth_at(pixel: vec2<f32>) -> f32 {
    let size = vec2<f32>(textureDimensions(scene_depth));
    let texel = vec2<i32>(clamp(pixel * frame.viewport.zw * size, vec2<f32>(0.0), size - 1.0));
    return textureLoad(scene_depth, texel, 0);
}

fn sky(direction: vec3<f32>) -> vec3<f32> {
    return textureSampleLevel(sky_cube, sky_sampler, direction, 0.0).rgb;
}

// Foam is diffuse: half-Lambert lit by the sun, as the objects.
fn foam_lit(w: ptr<function, WaterPixel>) -> vec3<f32> {
    return shading.foam_color.rgb * (dot((*w).n, frame.sun_dir.xyz) + 1.0) * 0.5;
}

// The lace foam breaks into: value noise fixed in the world (the render origin reduced modulo
// its period on the CPU, composite.FOAM_LACE_PERIOD), two octaves, 0..1. FOAM_LACE_CELLS noise cells
// a period, FOAM_LACE_CELL world units a cell, WHITECAP_LACE_CELL for the whitecaps (composite.py).
{{LACE_CONSTANTS}}

fn foam_lace_hash(cell: vec2<i32>) -> f32 {
    let c = vec2<u32>(((cell % FOAM_LACE_CELLS) + FOAM_LACE_CELLS) % FOAM_LACE_CELLS);
    var h = c.x * 1597334677u ^ c.y * 3812015801u;
    h = (h ^ (h >> 16u)) * 2246822519u;
    h = h ^ (h >> 13u);
    return f32(h & 0xffffu) / 65535.0;
}

// Smoothly interpolated value noise 0..1 at p cells, repeating every FOAM_LACE_CELLS.
fn foam_lace_noise(p: vec2<f32>) -> f32 {
    let i = vec2<i32>(floor(p));
    let f = p - floor(p);
    let s = f * f * (3.0 - 2.0 * f);
    let a = mix(foam_lace_hash(i), foam_lace_hash(i + vec2<i32>(1, 0)), s.x);
    let b = mix(foam_lace_hash(i + vec2<i32>(0, 1)), foam_lace_hash(i + vec2<i32>(1, 1)), s.x);
    return mix(a, b, s.y);
}

fn foam_lace(rest: vec2<f32>) -> f32 {
    let cells = (rest + shading.foam_origin) / FOAM_LACE_CELL;
    return 0.65 * foam_lace_noise(cells) + 0.35 * foam_lace_noise(cells * 2.0 + vec2<f32>(17.0, 5.0));
}

// The same noise WHITECAP_LACE_CELL world units a cell (its period composite.WHITECAP_LACE_PERIOD):
// the patches a whitecap breaks into, between its texels (metres) and the lace (a quarter metre).

fn whitecap_lace(rest: vec2<f32>) -> f32 {
    return foam_lace_noise((rest + shading.whitecap_origin) / WHITECAP_LACE_CELL);
}

{{LAYERS}}

// A pixel's size on the water at `distance` along the view `v`, stretched by the grazing angle.
fn water_footprint(distance: f32, v: vec3<f32>) -> f32 {
    return distance * frame.pixel_angle / max(abs(v.y), 1e-3);
}

// The shading normal at rest position xz seen from a pixel at `distance` along `v`: the model's,
// with what the pixel's footprint on the water cannot resolve faded.
fn shading_normal(xz: vec2<f32>, distance: f32, v: vec3<f32>) -> vec3<f32> {
    return surface_normal(xz, water_footprint(distance, v));
}

// What every layer starts from: the surface point (rest position and displaced point) at
// `distance` from the eye along `v` (unit, towards the eye), the upward normal `n`, the objects'
// depth behind (as the callers have them already: each costs a pixel something on lavapipe).
// `water` says whether the water is there at all: the pixel's one sky sample looks along the
// reflected ray where it is, along the view ray where it is not (what the caller then shows).
fn water_pixel(pixel: vec2<f32>, rest: vec2<f32>, position: vec3<f32>, distance: f32, v: vec3<f32>, n: vec3<f32>,
               object_depth: f32, water: bool) -> WaterPixel {
    var w: WaterPixel;
    w.pixel = pixel;
    w.rest = rest;
    w.position = position;
    w.distance = distance;
    w.v = v;
    w.footprint = water_footprint(w.distance, w.v);
    // Seen from below, the surface faces the eye downwards. Above the water a normal facing away
    // from the eye is a slope seen edge-on (the Fresnel term takes it as grazing): not flipped.
    w.n = select(n, -n, eye_underwater);
    w.r = select(-v, reflect(-v, w.n), water);
    w.sky = sky(w.r);
    w.daylight = clamp(frame.sun_dir.y, 0.0, 1.0);
    // Depth behind the water, as view depth along the camera axis, in fractions of far.
    w.depth_delta = max(view_distance(frame, object_depth) - view_depth(position), 0.0) / frame.far;
    // The local targets are sampled at the point at height 0 below the surface point, bent by the
    // yaw-space normal, less with distance.
    w.n_yaw = (frame.yaw_view * vec4<f32>(w.n, 0.0)).xyz;
    w.strength = 0.1 * (1.0 - clamp(w.distance / frame.far, 0.0, 1.0));
    let flat_clip = frame.view_proj * vec4<f32>(rest.x, 0.0, rest.y, 1.0);
    w.flat_uv = ndc_to_uv(flat_clip.xy / max(flat_clip.w, 1e-6));
    return w;
}

// View depth (distance along the camera axis) of a camera-relative point.
fn view_depth(position: vec3<f32>) -> f32 {
    return (frame.view_proj * vec4<f32>(position, 1.0)).w;
}

// The layers, mixing display values as the original did; then what this pixel shows.
fn shade_water(w: ptr<function, WaterPixel>) -> vec4<f32> {
{{LAYER_CALLS}}
{{VIEW_SWITCH}}
}

// Seen from under the water: the deep tint lit by the sun, and how much of it lies in front of
// something at view depth `distance` (Beer-Lambert over shading.visibility).
fn underwater_color() -> vec3<f32> {
    return shading.deep_color.rgb * clamp(frame.sun_dir.y, 0.0, 1.0);
}

fn underwater_amount(distance: f32) -> f32 {
    return 1.0 - exp(-distance / max(shading.visibility * frame.far, 1e-6));
}

// The full-screen triangle of common.wgsl's vs_fullscreen, with each pixel's view ray: from the
// eye to the pixel's point on the near plane. Points on a plane are affine in screen position, so
// the rasteriser's interpolation of the corners' rays is exact and costs the fragments nothing
// (two matrix products and a normalisation per pixel cost the composite about 5 ms at 1024x1024
// on lavapipe).
struct RayVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) to_near: vec3<f32>,
}

@vertex
fn vs_view_rays(@builtin(vertex_index) vertex_index: u32) -> RayVertex {
    return view_ray_vertex(vertex_index);
}

fn view_ray_vertex(vertex_index: u32) -> RayVertex {
    var out: RayVertex;
    out.clip = fullscreen_position(vertex_index);
    // Reversed-Z: ndc z 1 is the near plane. Relative to the eye, so a ray keeps its precision
    // however high the eye is (eye + a near-plane offset would round it away at y = 1e6).
    let near_clip = frame.inv_eye_view_proj * vec4<f32>(out.clip.xy, 1.0, 1.0);
    out.to_near = near_clip.xyz / near_clip.w;
    return out;
}

// The view ray through a pixel: its unit direction and the near plane's distance along it.
struct ViewRay {
    dir: vec3<f32>,
    t_near: f32,
}

fn view_ray(to_near: vec3<f32>) -> ViewRay {
    var ray: ViewRay;
    ray.t_near = length(to_near);
    ray.dir = to_near / ray.t_near;
    return ray;
}

// What a pixel shows where no water is in front: the sky (`sky_color`, sampled along the view ray;
// deep water from below), or an object the main pass drew (alpha 0 keeps it; from below, veiled by
// the water in front of it).
fn background(pixel: vec2<f32>, sky_color: vec3<f32>, object_depth: f32) -> vec4<f32> {
    let open = vec4<f32>(dithered(select(sky_color, underwater_color(), eye_underwater), pixel, frame.dither), 1.0);
    let veil = select(vec4<f32>(0.0), vec4<f32>(underwater_color(), underwater_amount(view_distance(frame, object_depth))),
                      eye_underwater);
    return select(open, veil, object_depth > 0.0);
}

// The shaded water as the frame shows it: dithered, and from below faded with its distance.
fn finish_water(shaded: vec4<f32>, pixel: vec2<f32>, distance: f32) -> vec4<f32> {
    let faded = select(shaded.rgb, mix(shaded.rgb, underwater_color(), underwater_amount(distance)), eye_underwater);
    return select(vec4<f32>(dithered(faded, pixel, frame.dither), shaded.a), shaded, shading.view != VIEW_SHADED);
}

#include "{{WATER_SOURCE}}"
