// Composite: the water's shading layers from the G-buffer the water geometry wrote, and the sky
// cube where nothing was drawn; two full-screen draws over the main pass's colour (objects show
// through the soft edges), so each pixel is shaded once, whatever the density of the grid.
// The main depth is attached read-only and the depth test picks each draw's pixels: fs_sky where
// it is still cleared (0), fs_water where something was drawn. A branch would not do: a software
// rasteriser runs both sides of it for every pixel. With the eye under the water, everything is
// seen through it: colours fade with distance towards the deep tint, and "nothing" is deep water.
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
    underwater: u32,                // 1: the eye is below the surface
    pad0: u32,
    foam_color: vec4<f32>,          // foam in full sunlight (display values)
    foam_origin: vec2<f32>,         // the render origin modulo the shore foam pattern's period
    whitecaps: f32,                 // opacity of the whitecaps
    shore: f32,                     // opacity of the shoreline foam
    shore_depth: f32,               // depth difference over which the shoreline foam fades out
    pad1: f32,
    pad2: f32,
    pad3: f32,
}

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
    tint: vec3<f32>,
    refraction: vec4<f32>,
    transmission: vec3<f32>,        // what comes through the water
    r: vec3<f32>,                   // reflected view direction
    reflection: vec3<f32>,          // what the water mirrors
    fresnel: f32,
    color: vec3<f32>,
    foam: f32,                      // foam coverage 0..1 (whitecaps and shoreline)
    alpha: f32,
}

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"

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

// View distance of whatever the depth pre-pass drew behind this pixel.
fn scene_distance(pixel: vec2<f32>) -> f32 {
    let size = vec2<f32>(textureDimensions(scene_depth));
    let texel = vec2<i32>(clamp(pixel * frame.viewport.zw * size, vec2<f32>(0.0), size - 1.0));
    return view_distance(frame, textureLoad(scene_depth, texel, 0));
}

fn sky(direction: vec3<f32>) -> vec3<f32> {
    return textureSampleLevel(sky_cube, sky_sampler, direction, 0.0).rgb;
}

// Foam is diffuse: half-Lambert lit by the sun, as the objects.
fn foam_lit(w: ptr<function, WaterPixel>) -> vec3<f32> {
    return shading.foam_color.rgb * (dot((*w).n, frame.sun_dir.xyz) + 1.0) * 0.5;
}

{{LAYERS}}

// What every layer starts from: the surface point, the view, the normal, what lies behind.
fn water_pixel(pixel: vec2<f32>, surface: vec4<f32>, depth: f32) -> WaterPixel {
    var w: WaterPixel;
    w.pixel = pixel;
    w.rest = surface.xy;
    let clip = frame.inv_view_proj * vec4<f32>(ndc_of(pixel), depth, 1.0);
    w.position = clip.xyz / clip.w;
    let to_eye = frame.eye.xyz - w.position;
    w.distance = length(to_eye);
    w.v = to_eye / max(w.distance, 1e-6);
    w.footprint = w.distance * frame.pixel_angle / max(abs(w.v.y), 1e-3);
    if (shading.vertex_normals == 1u) {
        let xz = unpack_normal_xz(surface.w);
        w.n = vec3<f32>(xz.x, sqrt(max(1.0 - dot(xz, xz), 0.0)), xz.y);
    } else {
        w.n = surface_normal(surface.xy, w.footprint);
    }
    // Seen from below, the surface faces the eye downwards. Above the water a normal facing away
    // from the eye is a slope seen edge-on (the Fresnel term takes it as grazing): not flipped.
    if (shading.underwater == 1u) {
        w.n = -w.n;
    }
    w.daylight = clamp(frame.sun_dir.y, 0.0, 1.0);
    // Depth behind the water, as view depth along the camera axis, in fractions of far.
    w.depth_delta = max(scene_distance(pixel) - view_distance(frame, depth), 0.0) / frame.far;
    // The local targets are sampled at the point at height 0 below the surface point, bent by the
    // yaw-space normal, less with distance.
    w.n_yaw = (frame.yaw_view * vec4<f32>(w.n, 0.0)).xyz;
    w.strength = 0.1 * (1.0 - clamp(w.distance / frame.far, 0.0, 1.0));
    let flat_clip = frame.view_proj * vec4<f32>(surface.x, 0.0, surface.y, 1.0);
    w.flat_uv = ndc_to_uv(flat_clip.xy / max(flat_clip.w, 1e-6));
    return w;
}

// The layers, mixing display values as the original did; then what this pixel shows.
fn shade_water(pixel: vec2<f32>, surface: vec4<f32>, depth: f32) -> vec4<f32> {
    var pixel_state = water_pixel(pixel, surface, depth);
    let w = &pixel_state;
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

@fragment
fn fs_water(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let surface = textureLoad(water_surface, vec2<i32>(position.xy), 0);
    if (surface.x == NO_WATER) {
        // An object, already shaded by the main pass; under water, veiled by what lies in front.
        if (shading.underwater == 1u) {
            return vec4<f32>(underwater_color(), underwater_amount(scene_distance(position.xy)));
        }
        return vec4<f32>(0.0);
    }
    var shaded = shade_water(position.xy, surface, surface.z);
    if (shading.view != VIEW_SHADED) {
        return shaded;
    }
    if (shading.underwater == 1u) {
        shaded = vec4<f32>(mix(shaded.rgb, underwater_color(), underwater_amount(view_distance(frame, surface.z))),
                           shaded.a);
    }
    return vec4<f32>(dithered(shaded.rgb, position.xy, frame.dither), shaded.a);
}

@fragment
fn fs_sky(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let far_point = frame.inv_view_proj * vec4<f32>(ndc_of(position.xy), 1e-6, 1.0);
    let direction = normalize(far_point.xyz / far_point.w - frame.eye.xyz);
    let color = select(sky(direction), underwater_color(), shading.underwater == 1u);
    return vec4<f32>(dithered(color, position.xy, frame.dither), 1.0);
}
