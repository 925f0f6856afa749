// The cone pre-pass (passes/cone.py): one cone a screen tile of CONE_TILE x CONE_TILE pixels,
// marched against the surface from above the slab, writing the distance along the tile's centre
// ray up to which the whole cone is known to be above the surface. Every pixel ray of the tile
// lies inside the cone, so it is above the surface up to that distance too: the composite's
// per-pixel solve starts its march there (composite_pixel.wgsl: water_in_front).
//
// The cone: around the centre ray, half-angle `half_angle` (cone_half_angle below). At distance t
// the tile's rays are within R(t) = t * half_angle of the centre ray's point (their chord), so
// where that point is `clearance` above the surface (vertically), the ball of radius R around it,
// and so every pixel ray's point, is clear while clearance > R * (1 + L), L the slope of the surface
// over horizontal positions (its height slope over rest positions, frame.surface_bounds.z, over
// 1 - its horizontal gain, .w: the float64 reference's bound, reference.first_crossing). The
// clearance is the solve's first-order one, so its slip (the rest position's first-order step,
// times the slope bound, RAY_TRUST of them) is taken off too, as the solve trusts a probe.
//
// The march steps as the solve's does (ray_surface.wgsl): the cone's room (what is left of the
// clearance) over an approach rate, the solve's (ray_slope, half the ray's climb) plus the rate
// the cone's room shrinks by, and no farther than where the room's tangent line reaches zero. It
// takes no least step (the solve's least step is optimism the cone does not need: a tile ends
// where its steps get shorter than the solve's least step would be), so it is no more optimistic
// than the solve. The distance written is the last probe's where the room was positive, the
// cone's entry into the slab where none was, RAY_FAR where the cone never reaches the slab.
#include "common.wgsl"

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"
#include "ray_surface.wgsl"

// Screen pixels a tile's side (passes/cone.py writes it: CONE_TILE).
override cone_tile: f32 = 8.0;
// Probes a cone takes at most.
override cone_steps: u32 = 24u;

// The half-angle of a cone holding every pixel centre's ray of a tile: pixel_angle (a pixel's size
// at unit distance at the screen's centre, where the view rays are densest in angle) times the
// half-diagonal from the tile's centre to its farthest pixel centre, (cone_tile - 1) / sqrt(2)
// pixels, rounded up to cone_tile / sqrt(2) (float32 rays and rounding included).
fn cone_half_angle() -> f32 {
    return frame.pixel_angle * cone_tile * 0.70710678;
}

// The distance along the unit `dir` from `eye` (above the slab) up to which the cone of
// `half_angle` around it is above the surface.
fn cone_clear(eye: vec3<f32>, dir: vec3<f32>, half_angle: f32) -> f32 {
    let low = frame.surface_bounds.x;
    let high = frame.surface_bounds.y;
    let margin = RAY_SLAB_MARGIN * (1.0 + abs(eye.y - 0.5 * (low + high)));
    // The cone's lowest point at t lies t * half_angle below the centre ray's.
    let descent = half_angle - dir.y;
    if (descent <= 0.0) {
        return RAY_FAR;
    }
    let t_enter = (eye.y - high - margin) / descent;
    if (!(t_enter < RAY_FAR)) {
        return RAY_FAR;
    }
    let slope = frame.surface_bounds.z / max(1.0 - frame.surface_bounds.w, 1e-3);
    let spread = half_angle * (1.0 + slope);
    let across = length(dir.xz);
    let approach = 0.5 * abs(dir.y) + ray_slope * across + spread;
    let trust = RAY_TRUST * frame.surface_bounds.z;
    let footprint_per_t = frame.pixel_angle / max(abs(dir.y), RAY_FACE_SLOPE);
    // The solve's least step from this entry (ray_surface.wgsl: cover, from outside the slab):
    // shorter steps end the cone.
    let t_bottom = select(RAY_FAR, (low - margin - eye.y) / dir.y, dir.y < 0.0);
    let least = exp2(log2(min(t_bottom, RAY_FAR) / t_enter) / RAY_MARCH_COVER) - 1.0;
    var t = t_enter;
    var t_clear = t_enter;
    var rest = eye.xz + t * dir.xz;
    // Whether this probe repeats the one before, from the rest position it corrected.
    var held = false;
    for (var k = 0u; k < cone_steps; k++) {
        let s = surface_probe(rest, t * footprint_per_t);
        let point = eye + t * dir;
        let slide = rest_step(s.dx, s.dz, point.xz - s.position.xz);
        let clearance = point.y - (s.position.y + s.dx.y * slide.x + s.dz.y * slide.y);
        let room = clearance - t * spread;
        let untrusted = room <= trust * length(slide);
        // Clear but not trusted (the rest position carried from the probe before slipped): probed
        // again once at the same distance from its corrected rest position.
        if (room <= 0.0 || (untrusted && held)) {
            break;
        }
        held = untrusted;
        rest += slide;
        if (untrusted) {
            continue;
        }
        t_clear = t;
        // The room's rate along the ray: the clearance's (the tangent plane's, as the solve's
        // Newton step) less the cone's spread.
        let n = cross(s.dz, s.dx);
        let rate = dot(dir, n) / max(n.y, 1e-6) - spread;
        let left = room - trust * length(slide);
        let forward = select(left / approach, min(left / approach, -left / rate), rate < 0.0);
        if (forward < least * t || t + forward >= RAY_FAR) {
            break;
        }
        rest += rest_step(s.dx, s.dz, forward * dir.xz);
        t += forward;
    }
    return t_clear;
}

// The tile's centre ray: from the eye through the screen point at the tile's centre.
@fragment
fn fs_cone(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let centre = (floor(position.xy) + 0.5) * cone_tile;
    let ndc = vec2<f32>(2.0 * centre.x * frame.viewport.z - 1.0, 1.0 - 2.0 * centre.y * frame.viewport.w);
    let near_clip = frame.inv_eye_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    let dir = normalize(near_clip.xyz / near_clip.w);
    return vec4<f32>(cone_clear(frame.eye.xyz, dir, cone_half_angle()), 0.0, 0.0, 0.0);
}
