// Where a view ray first meets the displaced water surface: the per-pixel solve that stands in for
// the projected grid. Include after surface.wgsl; it needs the same bindings (water, heightmap,
// bump_sampler) and the wave_count constant.
//
// The surface is surface_position(rest): the rest position moved sideways by the Gerstner shift,
// at the height of the Gerstner sum, the bump and the bounce, so never farther than `reach` from
// the bounce: only the ray's stretch inside that slab is searched. One loop of probes: each
// evaluates the waves once at a rest position near the point below the ray (the horizontal shift
// inverted by one Newton step from the last probe's rest position), giving the ray's clearance
// above the surface there and the surface's tangent plane.
// - March (no crossing seen yet): step towards where the ray meets the tangent plane, at most the
//   clearance over an assumed approach rate (ray_slope: where the surface could rise to meet a
//   grazing ray) and at least a fixed fraction of the distance (so the steps grow with it, the
//   same on screen). The first change of side brackets the first crossing, so a crest hides
//   the water behind it; the march stops there.
// - Refine: Newton on the tangent plane (t, rest x, rest z together, exact Gerstner tangents and
//   the bilinear bump's exact slope) while it stays inside the bracket, else the bracket's secant;
//   done when a step is below ray_tolerance of the distance.
// Every loop bound is a pipeline constant and no branch depends on uniforms alone: lavapipe
// compiles a shader afresh for every draw whose loop bounds or branches read a uniform. The loop
// exits early per pixel, which pays where neighbours agree: lavapipe shades neighbouring pixels
// in lock step (blocks 4 pixels wide, measured), and runs both sides of an `if` for all of them.

// Probes that march across the slab at most from outside it: each step is at least the fraction
// of the distance that makes this many reach the slab's far side.
override ray_march_steps: u32 = 96u;
// Probes left for the refinement at least (Newton, or the bracket's secant).
override ray_refine_steps: u32 = 4u;
// The march's optimism: it steps as if the surface rose towards the ray no faster than this slope,
// the clearance over that rate (sphere tracing with a guessed bound). Lower steps farther and
// risks stepping over a crest tip the ray grazes.
override ray_slope: f32 = 0.1;

// Converged: a refining step below this fraction of the distance (Newton's next is far smaller).
override ray_tolerance: f32 = 1.0e-3;
// Nearer the surface than this, the first probe from inside the slab is taken again.
const RAY_NEAR_SURFACE: f32 = 0.05;
// From inside the slab, the march's least step is at most this fraction of the distance travelled.
const RAY_MAX_GROWTH: f32 = 0.25;
// The slab is this much thicker than the surface's reach, relative to the eye's height over it.
const RAY_SLAB_MARGIN: f32 = 1.0e-5;
// Beyond this distance along the ray nothing is searched: float32 positions there are coarser than
// the waves (and the slab far below a pixel for any eye the camera allows near the water).
const RAY_FAR: f32 = 1.0e7;

struct SurfaceHit {
    hit: bool,
    t: f32,             // distance along the (unit) ray
    rest: vec2<f32>,    // camera-relative rest position of the hit: shade surface_normal(rest, ...)
    normal: vec3<f32>,  // the upward unit normal of the surface the solve meets, at its last probe
                        // (within a Newton step of the hit): exact Gerstner tangents and the bilinear
                        // bump's own slope, none faded (surface_normal fades what a pixel cannot
                        // resolve and takes the bump's slope over a texel), at no extra cost
}

// The surface near the point below (or above) a ray point, from one evaluation of the waves.
struct Probe {
    clearance: f32,     // ray point height above the surface (negative: below it)
    rest: vec2<f32>,    // the rest position under the ray point
    dx: vec3<f32>,      // d(surface point)/d(rest x) there
    dz: vec3<f32>,      // d(surface point)/d(rest z)
}

// The bilinear bump and its slope d/d(rest x, rest z), from the four texels textureGather fetches
// (the texels and weights of bump_height's filtering sampler), so Newton sees its exact derivative.
fn bump_with_slope(xz: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(textureDimensions(heightmap));
    let uv = bump_uv(xz);
    let f = fract(uv * size - 0.5);
    // Gather order: (u0, v1), (u1, v1), (u1, v0), (u0, v0).
    let g = textureGather(0, heightmap, bump_sampler, uv);
    let top = mix(g.w, g.z, f.x);
    let bottom = mix(g.x, g.y, f.x);
    let scale = 2.0 * water.bump.w;
    let du = mix(g.z - g.w, g.y - g.x, f.y) * size.x;
    let dv = (bottom - top) * size.y;
    // uv = offset + s (x, -z).
    return vec3<f32>(scale * mix(top, bottom, f.y) - water.bump.w, scale * water.bump.z * du, -scale * water.bump.z * dv);
}

// The surface under ray point p, from the rest position `guess` near it: the Gerstner sum and its
// exact derivatives there, one Newton step of the horizontal shift's inversion (the Jacobian is
// symmetric, a sum of D D^T terms), the waves' height carried to that rest position to first
// order and the bump read there.
fn probe(p: vec3<f32>, guess: vec2<f32>) -> Probe {
    var shifted = guess;
    var height = 0.0;
    var slope = vec2<f32>(0.0);
    var j = vec3<f32>(1.0, 0.0, 1.0);   // the horizontal Jacobian: xx, xz (= zx), zz
    for (var i = 0u; i < wave_count; i++) {
        let a = water.wave_a[i];
        let theta = wave_theta(i, guess);
        let s = sin(theta);
        let c = cos(theta);
        let qa = water.wave_b[i].x * a.z;
        shifted += qa * c * a.xy;
        height += a.z * s;
        slope += a.z * a.w * c * a.xy;
        j -= qa * a.w * s * vec3<f32>(a.x * a.x, a.x * a.y, a.y * a.y);
    }
    let miss = p.xz - shifted;
    let det = max(j.x * j.z - j.y * j.y, 1e-6);
    let step = vec2<f32>(j.z * miss.x - j.y * miss.y, j.x * miss.y - j.y * miss.x) / det;
    var out: Probe;
    out.rest = guess + step;
    let bump = bump_with_slope(out.rest);
    out.clearance = p.y - (height + dot(slope, step) + bump.x + water.bounce);
    out.dx = vec3<f32>(j.x, slope.x + bump.y, j.y);
    out.dz = vec3<f32>(j.y, slope.y + bump.z, j.z);
    return out;
}

// The rest position under the ray point `along` further than the probe's, to first order.
fn rest_ahead(probe: Probe, along: vec2<f32>) -> vec2<f32> {
    let det = max(probe.dx.x * probe.dz.z - probe.dx.z * probe.dz.x, 1e-6);
    return probe.rest + vec2<f32>(probe.dz.z * along.x - probe.dz.x * along.y, probe.dx.x * along.y - probe.dx.z * along.x) / det;
}

// How far the surface reaches from the bounce, up or down.
fn surface_reach() -> f32 {
    var reach = water.bump.w;
    for (var i = 0u; i < wave_count; i++) {
        reach += water.wave_a[i].z;
    }
    return reach;
}

// The steepest the waves can be seen from above: their slopes over rest positions, sum A w, over
// 1 - sum Q A w, the least the horizontal shift can shrink a rest step (1 at the looping limit).
fn wave_slope() -> f32 {
    var rise = 0.0;
    var shift = 0.0;
    for (var i = 0u; i < wave_count; i++) {
        let a = water.wave_a[i];
        rise += a.z * a.w;
        shift += water.wave_b[i].x * a.z * a.w;
    }
    return rise / max(1.0 - shift, 1e-6);
}

// The first crossing of the surface along eye + t dir (dir unit), t > t_near.
fn surface_hit(eye: vec3<f32>, dir: vec3<f32>, t_near: f32) -> SurfaceHit {
    var result: SurfaceHit;
    result.hit = false;
    result.t = RAY_FAR;
    result.rest = eye.xz + RAY_FAR * dir.xz;
    result.normal = vec3<f32>(0.0, 1.0, 0.0);

    // The stretch of the ray inside the slab (a hair thicker, so flat water is a slab too); a
    // level ray is kept off zero so the bounds stay finite.
    let reach = surface_reach() + RAY_SLAB_MARGIN * (1.0 + abs(eye.y - water.bounce));
    let dy = select(dir.y, select(-1e-30, 1e-30, dir.y >= 0.0), abs(dir.y) < 1e-30);
    let t_low = (water.bounce - reach - eye.y) / dy;
    let t_high = (water.bounce + reach - eye.y) / dy;
    let t_start = max(min(t_low, t_high), max(t_near, 1e-6));
    let t_end = min(max(t_low, t_high), RAY_FAR);
    if (!(t_start < t_end)) {
        return result;
    }

    // Outside the slab the side is known; inside it, the first probe is where the ray starts and
    // tells the side, and is taken again from its own rest position where it found the surface
    // nearer than RAY_NEAR_SURFACE (its rest position, from the ray's, can be that far off).
    let inside = abs(eye.y - water.bounce) <= reach;
    var settling = inside;
    // The march's least step, a fraction of the distance, makes ray_march_steps reach t_end.
    // From outside, the last march probe goes straight to t_end, where the ray is past the
    // surface. Inside, where the slab may be thousands of units long, the least step is at most
    // RAY_MAX_GROWTH and the march may go on into the probes left for refinement.
    let cover = exp2(log2(t_end / t_start) / f32(ray_march_steps)) - 1.0;
    let grow = select(cover, min(cover, RAY_MAX_GROWTH), inside);
    // Half the ray's own climb or descent: a step onto a level tangent plane is never cut short.
    let approach = 0.5 * abs(dir.y) + ray_slope * length(dir.xz);
    var above = eye.y > water.bounce;
    var t = t_start;
    // From outside, a ray steeper than any wave (and ray_slope for the bumps) probes first where
    // it meets the mean level, near its one crossing; a flatter one where it enters the slab, as
    // a crest may reach up to it there.
    let steep = abs(dy) >= (wave_slope() + ray_slope) * length(dir.xz);
    var t_next = select(t, min(t + reach / abs(dy), t_end), steep && !inside);
    var rest_next = eye.xz + t_next * dir.xz;
    var t_a = t;
    var f_a = select(-reach, reach, above);
    var t_b = t_end;
    var f_b = 0.0;
    var bracketed = false;
    var found = false;
    var normal = vec3<f32>(0.0, 1.0, 0.0);
    for (var k = 0u; k < 2u + ray_march_steps + ray_refine_steps; k++) {
        t = t_next;
        let here = probe(eye + t * dir, rest_next);
        above = select(above, here.clearance >= 0.0, settling);
        let again = settling && k == 0u && abs(here.clearance) < RAY_NEAR_SURFACE;
        if ((here.clearance >= 0.0) != above) {
            t_b = t;
            f_b = here.clearance;
            bracketed = true;
        } else {
            t_a = t;
            f_a = here.clearance;
        }
        if (!bracketed && t >= t_end) {
            break;
        }
        // Refine: Newton on the tangent plane where it stays inside the bracket, else the
        // bracket's secant. March: towards the tangent plane's crossing, but at least the least
        // step and at most the clearance over the assumed approach rate.
        let n = cross(here.dz, here.dx);
        normal = n;
        let newton = t - here.clearance * n.y / select(dot(dir, n), -1e-30, dot(dir, n) == 0.0);
        let in_bracket = newton > t_a && newton < t_b;
        let secant = mix(t_a, t_b, select(clamp(f_a / (f_a - f_b), 0.0, 1.0), 0.5, f_a == f_b));
        let refined = select(secant, newton, in_bracket);
        let cap = max(abs(here.clearance) / approach, grow * t);
        let marched = min(t + select(cap, clamp(newton - t, grow * t, cap), newton > t), t_end);
        let last_march = !inside && k + 1u == ray_march_steps;
        // Done where Newton's next step is tiny, also still on the near side: the crossing is
        // then closer ahead than the tolerance, with no room for another (a ray passing that
        // close over a crest top counts as meeting it).
        let converged = in_bracket && abs(newton - t) <= ray_tolerance * t && !again;
        t_next = select(select(select(select(marched, t_end, last_march), t, again), refined, bracketed), newton, converged);
        settling = again;
        rest_next = rest_ahead(here, (t_next - t) * dir.xz);
        found = bracketed || converged;
        if (converged || (bracketed && abs(t_next - t) <= ray_tolerance * t)) {
            break;
        }
    }
    result.hit = found;
    result.t = select(RAY_FAR, t_next, found);
    result.rest = select(result.rest, rest_next, found);
    result.normal = select(result.normal, normalize(normal), found);
    return result;
}
