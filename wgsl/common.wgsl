// Shared by every pass: the uniform structs (the host reads their layout from this file, see
// shaders.py), the sRGB encode, dithering, fog and the full-screen triangle.
// Positions are camera-relative: the render origin is the camera's (x, 0, z), see camera.py.
// Colours are display (sRGB-encoded) values everywhere, in uniforms, textures and targets, and
// every layer mixes them as they are: the original drew into a plain 8-bit framebuffer and its
// colours (tints, fog, the sky gradient) were chosen for that.

struct Frame {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    yaw_view: mat4x4<f32>,      // rotation into a view space that follows the yaw only
    eye: vec4<f32>,             // camera position (camera-relative: (0, y, 0)), w = 1
    sun_dir: vec4<f32>,         // unit direction towards the sun
    fog_color: vec4<f32>,       // rgb already faded with the sun height; a = density
    viewport: vec4<f32>,        // width, height, 1 / width, 1 / height
    near: f32,
    far: f32,                   // the distance fog near/far are fractions of
    fog_near: f32,
    fog_far: f32,
    sun_strength: f32,
    sun_shininess: f32,
    dither: f32,                // amplitude in 8-bit steps (0 turns it off)
    pixel_angle: f32,           // world size of a pixel at unit distance: 2 tan(fov / 2) / height
}

struct SkyLayers {
    sun_dir: vec4<f32>,
    fog_color: vec4<f32>,       // a = density
    cloud_proportion: f32,
    overcast: f32,
    horizon_darkness: f32,
    sun_shininess: f32,
    sun_strength: f32,
    face: u32,                  // cube face 0..5 in the order +X, -X, +Y, -Y, +Z, -Z
    face_size: f32,
    pad0: f32,
}

struct Water {
    corners: array<vec4<f32>, 4>,   // homogeneous grid corners (x, 0, z, w) for uv (0,0) (1,0) (0,1) (1,1)
    wave_a: array<vec4<f32>, 4>,    // direction x, direction z, amplitude, frequency
    wave_b: array<vec4<f32>, 4>,    // uploaded steepness Q / (w A N), phase at the origin (rad), 0, 0
    bump: vec4<f32>,                // uv offset of the origin (2), sample scale, displacement scale
    deep_color: vec4<f32>,
    shallow_color: vec4<f32>,
    bounce: f32,                    // vertical offset this frame
    clarity: f32,
    tint_depth: f32,                // fractions of Frame.far
    soft_edge_depth: f32,
    grid_n: u32,                    // vertices per side
    view: u32,                      // what the composite writes for water: VIEW_* below
    vertex_normals: u32,            // 1: the original's per-vertex finite-difference normals (the
                                    // composite's copy; water.wgsl has it as a pipeline constant)
    underwater: u32,                // 1: the eye is below the surface
    visibility: f32,                // under water: distance (fractions of Frame.far) light falls to 1/e
    grid_stride: u32,               // vertex ids per grid row, >= grid_n (see passes/water.py)
}

// Water.view: the shaded water, or one of its inputs shown opaque (the debug views).
const VIEW_SHADED: u32 = 0u;
const VIEW_NORMALS: u32 = 1u;   // world normal as colour, n * 0.5 + 0.5
const VIEW_FRESNEL: u32 = 2u;   // the Fresnel factor as grey
const VIEW_ALPHA: u32 = 3u;     // the soft-edge alpha as grey

// One scene mesh (terrain or OBJ): world = anchor + scale * local, made camera-relative on the CPU.
struct Model {
    offset: vec4<f32>,          // anchor - camera origin (float64 on the CPU), w unused
    scale: vec4<f32>,           // per-axis scale of the local vertices, w unused
    color: vec4<f32>,           // a = 1: flat colour rgb, a = 0: terrain bands by height and slope
    terrain_height: f32,        // world height the bands are fractions of
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

// One variant of the scene-object draw: main, local reflection, local refraction, depth pre-pass.
struct ObjectPass {
    scale: vec4<f32>,           // applied to world positions: (1, -1, 1) mirror, (1, 0.75, 1) refraction
    clip_side: f32,             // keep side * world y >= 0 (before the scale); 0 keeps everything
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

const PI: f32 = 3.14159265358979;

// The sRGB encode, for the cloud layer's intensity (the original's cloud shader applies it to a luma).
fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

// A deterministic per-pixel offset of up to +-half an 8-bit step, added before the target
// quantises, so smooth gradients (sky, deep water) do not band; being a fixed hash of the pixel, it
// keeps renders byte-identical.
fn dithered(color: vec3<f32>, pixel: vec2<f32>, amplitude: f32) -> vec3<f32> {
    let p = vec2<u32>(pixel);
    var h = p.x * 1973u + p.y * 9277u + 89173u;
    h = (h << 13u) ^ h;
    h = h * (h * h * 15731u + 789221u) + 1376312589u;
    let noise = f32(h & 0xffffu) / 65535.0 - 0.5;
    return clamp(color + vec3<f32>(noise * amplitude / 255.0), vec3<f32>(0.0), vec3<f32>(1.0));
}

// Fog amount: 0 before fog_near, the fog density after fog_far, linear in distance / far between.
fn fog_amount(frame: Frame, distance: f32) -> f32 {
    let x = distance / frame.far;
    let span = frame.fog_far - frame.fog_near;
    var t = select(0.0, 1.0, x >= frame.fog_far);
    if (span > 0.0) {
        t = clamp((x - frame.fog_near) / span, 0.0, 1.0);
    }
    return t * frame.fog_color.a;
}

// One triangle that covers the whole viewport: vertex ids 0, 1, 2.
fn fullscreen_position(vertex_index: u32) -> vec4<f32> {
    let uv = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// World direction of a cube-face texel (the Vulkan/WebGPU face convention, as assets.py).
fn cube_direction(face: u32, uv: vec2<f32>) -> vec3<f32> {
    let u = uv.x * 2.0 - 1.0;
    let v = uv.y * 2.0 - 1.0;
    var d: vec3<f32>;
    switch face {
        case 0u: { d = vec3<f32>(1.0, -v, -u); }
        case 1u: { d = vec3<f32>(-1.0, -v, u); }
        case 2u: { d = vec3<f32>(u, 1.0, v); }
        case 3u: { d = vec3<f32>(u, -1.0, -v); }
        case 4u: { d = vec3<f32>(u, -v, 1.0); }
        default: { d = vec3<f32>(-u, -v, -1.0); }
    }
    return normalize(d);
}

// The water G-buffer (rgba32float): rest position xz, the water's depth, and (vertex_normals)
// the normal's xz packed in 12 bits each. A cleared texel (x = NO_WATER): no water there.
const NO_WATER: f32 = 3.0e38;

fn pack_normal_xz(n: vec2<f32>) -> f32 {
    let q = round(clamp(n * 0.5 + 0.5, vec2<f32>(0.0), vec2<f32>(1.0)) * 4095.0);
    return q.x * 4096.0 + q.y;  // an integer below 2^24: exact in float32
}

fn unpack_normal_xz(packed: f32) -> vec2<f32> {
    let x = floor(packed / 4096.0);
    return vec2<f32>(x, packed - x * 4096.0) / 4095.0 * 2.0 - 1.0;
}
