// Shared by every pass: the constants shared with Python, the Frame uniform struct (the host reads
// its layout from here, see shaders.py), the sRGB encode, dithering, fog, depth to distance and the
// full-screen triangle. Each other struct lives in the file of the pass (or chunk) that uses it.
// Positions are camera-relative: the render origin is the camera's (x, 0, z), see camera.py.
// Colours are display (sRGB-encoded) values everywhere, in uniforms, textures and targets, and
// every layer mixes them as they are: the original drew into a plain 8-bit framebuffer and its
// colours (tints, fog, the sky gradient) were chosen for that.

// Numbers shared with Python (wgpu_ocean/constants.py).
{{SHARED_CONSTANTS}}

struct Frame {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    inv_eye_view_proj: mat4x4<f32>,  // the inverse with the eye at the origin: view rays (composite)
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
    surface_bounds: vec4<f32>,  // the water's lowest and highest point (camera-relative y), its
                                // steepest height slope and horizontal gain over rest positions
}

// One evaluation of a surface model (its chunk's surface_probe): the displaced point of a rest
// position and its exact tangents d(position)/d(rest x), d(position)/d(rest z), what a Newton step
// of the per-pixel solve (ray_surface.wgsl) needs.
struct SurfaceProbe {
    position: vec3<f32>,
    dx: vec3<f32>,
    dz: vec3<f32>,
}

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

// One triangle that covers the whole viewport (vertex ids 0, 1, 2), at depth 0: the vertex entry
// of every full-screen pass.
fn fullscreen_position(vertex_index: u32) -> vec4<f32> {
    let uv = vec2<f32>(f32((vertex_index << 1u) & 2u), f32(vertex_index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) vertex_index: u32) -> @builtin(position) vec4<f32> {
    return fullscreen_position(vertex_index);
}

// View distance of a depth-buffer value: reversed-Z with an infinite far plane stores near / distance.
fn view_distance(frame: Frame, depth: f32) -> f32 {
    return frame.near / max(depth, 1e-30);
}

// World direction of a cube-face texel (the Vulkan/WebGPU face convention, as assets/cube.py).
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
fn pack_normal_xz(n: vec2<f32>) -> f32 {
    let q = round(clamp(n * 0.5 + 0.5, vec2<f32>(0.0), vec2<f32>(1.0)) * 4095.0);
    return q.x * 4096.0 + q.y;  // an integer below 2^24: exact in float32
}

fn unpack_normal_xz(packed: f32) -> vec2<f32> {
    let x = floor(packed / 4096.0);
    return vec2<f32>(x, packed - x * 4096.0) / 4095.0 * 2.0 - 1.0;
}
