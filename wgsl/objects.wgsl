{{CLIP_ENABLE}}
// Scene objects (terrain and OBJ meshes): half-Lambert lit by the sun, fogged like the water, in
// display values as the original.
// One shader for all four draws (main, local reflection, local refraction, depth pre-pass): the
// ObjectPass uniform scales the world position (mirror or refraction squash) and says which side
// of the water plane to keep, by a hardware clip distance or, without that feature, a discard.
#include "common.wgsl"

// One scene mesh (terrain or OBJ): world = anchor + rotation * (scale * local), made
// camera-relative on the CPU.
struct Model {
    offset: vec4<f32>,          // anchor - camera origin (float64 on the CPU), w unused
    scale: vec4<f32>,           // per-axis scale of the local vertices, w unused
    color: vec4<f32>,           // a = 1: flat colour rgb, a = 0: terrain bands by height and slope
    terrain_height: f32,        // world height the bands are fractions of
    pad0: f32,
    pad1: f32,
    pad2: f32,
    rotation: mat4x4<f32>,      // a floating object's pitch and roll (identity otherwise)
}

// One variant of the scene-object draw: main, local reflection, local refraction, depth pre-pass.
struct ObjectPass {
    scale: vec4<f32>,           // applied to world positions: (1, -1, 1) mirror, (1, 0.75, 1) refraction
    clip_side: f32,             // keep side * world y >= 0 (before the scale); 0 keeps everything
    sink_border: f32,           // 1: the terrain's border band sinks away (the passes whose depth the water reads)
    pad1: f32,
    pad2: f32,
    pad3: f32,
}

{{BINDINGS}}

// The heightfield ends at its square's border, 4 m under the water, where the open sea has no
// floor: the water's tint and clarity, which read the depth of what lies behind it, would step
// there from a shallow shelf to the bottomless deep. So the shelf's outer ring sinks away: its
// depth is pushed out by far x TERRAIN_SINK s / (1 - s), s rising from 0 to 1 across the band, to
// infinity at the ring's rim (reversed-Z 0, what the open sea's depth is cleared to), as if the shelf
// fell off into the deep: the tint turns deep over the band's first third (the depth behind
// reaches tint_depth there) and the refracted seabed fades over the rest, so the water's colour is
// continuous across the border. Only the depth moves, only under the water (the band is never
// seen but through it), in the passes whose depth the water reads (pass_info.sink_border).
const TERRAIN_BORDER_BAND: f32 = 0.4;      // of the heightfield's half side
const TERRAIN_SINK: f32 = 0.1;             // of far, at s = 1/2
const TERRAIN_SINK_BELOW: vec2<f32> = vec2<f32>(-0.5, -2.0);  // world y over which sinking starts

// The band's s: 0 near the island, rising to 1 on the circle inscribed in the heightfield's square
// (local x, z in [-0.5, 0.5]; the corners beyond it sunk away whole, so no square shows), 0
// above TERRAIN_SINK_BELOW.
fn terrain_border(local: vec3<f32>, world_y: f32) -> f32 {
    let reach = 2.0 * length(local.xz);
    return smoothstep(1.0 - TERRAIN_BORDER_BAND, 1.0, reach) * smoothstep(TERRAIN_SINK_BELOW.x, TERRAIN_SINK_BELOW.y, world_y);
}

// Clip z of a point at view depth clip.w moved further by far x TERRAIN_SINK s / (1 - s):
// reversed-Z depth is near / distance, so clip.z scales by w / (w + added).
fn sunk_clip_z(clip: vec4<f32>, s: f32) -> f32 {
    let kept = clip.w * (1.0 - s);
    return clip.z * kept / max(kept + frame.far * TERRAIN_SINK * s, 1e-30);
}

// True where the adapter lacks clip-distances: the fragment discards instead.
override discard_clip: bool = false;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    {{CLIP_FIELD}}
    @location(0) position: vec3<f32>,   // camera-relative, after the pass's scale
    @location(1) normal: vec3<f32>,     // the object's own world normal (unmirrored)
    @location(2) world_y: f32,          // before the pass's scale
    @location(3) kept: f32,             // >= 0 on the side of the water this pass keeps
}

// VertexOut as the fragment sees it (clip distances are a vertex output only).
struct FragmentIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) world_y: f32,
    @location(3) kept: f32,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world = model.offset.xyz + (model.rotation * vec4<f32>(model.scale.xyz * in.position, 0.0)).xyz;
    let p = world * pass_info.scale.xyz;
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    let terrain = select(0.0, 1.0, model.color.a == 0.0);
    // From under the water the seabed is seen directly, not through the water: it stays where it is.
    let above = select(0.0, 1.0, frame.eye.y > 0.0);
    out.clip.z = sunk_clip_z(out.clip, terrain * above * pass_info.sink_border * terrain_border(in.position, world.y));
    out.position = p;
    // Normals of a scaled mesh follow the inverse scale. Written as its cofactor (the inverse times
    // the determinant, signed back), so a zero scale component, a flattened object, gives the
    // flattened surface's normal instead of a division by zero. The reflection shades with the
    // object's own normal (the mirrored normal flipped back), so a mirrored face shows the face's colour.
    let s = model.scale.xyz;
    let cofactor = vec3<f32>(s.y * s.z, s.x * s.z, s.x * s.y);
    out.normal = (model.rotation * vec4<f32>(in.normal * cofactor * select(1.0, -1.0, s.x * s.y * s.z < 0.0), 0.0)).xyz;
    out.world_y = world.y;
    out.kept = pass_info.clip_side * world.y;
    {{CLIP_WRITE}}
    return out;
}

// Terrain bands by height (fractions of the terrain's height) and slope: sand, grass, rock, snow,
// and a dark seabed deeper down, so the mesh's border does not show through the water.
fn terrain_color(height: f32, up: f32) -> vec3<f32> {
    let sand = vec3<f32>(0.76, 0.70, 0.50);
    let grass = vec3<f32>(0.30, 0.45, 0.18);
    let rock = vec3<f32>(0.42, 0.38, 0.34);
    let snow = vec3<f32>(0.95, 0.95, 0.97);
    let seabed = vec3<f32>(0.22, 0.24, 0.22);
    var c = mix(sand, seabed, smoothstep(-0.04, -0.25, height));
    c = mix(c, grass, smoothstep(0.04, 0.10, height));
    c = mix(c, rock, smoothstep(0.80, 0.65, up) * smoothstep(0.0, 0.06, height));
    c = mix(c, snow, smoothstep(0.62, 0.72, height) * smoothstep(0.55, 0.75, up));
    return c;
}

@fragment
fn fs_main(in: FragmentIn) -> @location(0) vec4<f32> {
    if (discard_clip && in.kept < 0.0) {
        discard;
    }
    // Zero only on faces a zero scale flattened to nothing, which cover no pixel; kept finite anyway.
    let n = select(vec3<f32>(0.0, 1.0, 0.0), normalize(in.normal), dot(in.normal, in.normal) > 0.0);
    var base = model.color.rgb;
    if (model.color.a == 0.0) {
        base = terrain_color(in.world_y / max(model.terrain_height, 1e-6), n.y);
    }
    let sun = frame.sun_dir.xyz;
    let lit = base * (dot(n, sun) + 1.0) * 0.5;
    let distance = length(in.position - frame.eye.xyz);
    let color = mix(lit, frame.fog_color.rgb, fog_amount(frame, distance));
    return vec4<f32>(dithered(color, in.clip.xy, frame.dither), 1.0);
}
