// Where a view ray first meets the displaced water surface: the per-pixel solve that stands in for
// the projected grid. Include after the surface model's chunk; it asks only the contract every
// model keeps (surface/__init__.py): surface_probe(rest, footprint), and the Frame's surface_bounds
// and pixel_angle. Each probe passes the ray's footprint on the water where it is (a pixel at that
// distance, stretched by the grazing angle, as the shading's, but at most by 1/RAY_FACE_SLOPE), so a
// model whose detail goes below a pixel in the distance (the spectrum sea) is met at the detail the
// pixel can show: solved at full detail, neighbouring rays there met crests finer than a pixel at
// random, a field of speckles.
//
// The surface lies between surface_bounds.x and .y (camera-relative heights), so only the ray's
// stretch inside that slab is searched. One loop of probes: each evaluates the surface once at a
// rest position near the point below the ray (carried from the probe before by its tangents),
// giving the ray's clearance above the surface there, to first order, and its tangent plane.
// - March (no crossing seen yet): step towards where the ray meets the tangent plane, but at most
//   the clearance over an assumed approach rate (ray_slope: the surface is taken to rise towards a
//   grazing ray no faster than that) and at least a fixed fraction of the distance (so the steps
//   grow with it, the same on screen), unless that crossing is nearer: then onto it (from where
//   Newton on the near side often ends the solve). The first change of side brackets the first
//   crossing, so a crest hides the water behind it. Where the ray leaves the slab on the other
//   side of the surface from where it started (always, from outside), the march's last probe goes
//   to the slab's far side, where the ray is past the surface: every such ray brackets. From inside the
//   slab (an eye low enough for crests to rise above it), a probe that sees the ray past the
//   surface but is not trusted (a grazing ray under a crest tip, where the rest position carried
//   by the tangents slips) is repeated once at the same distance from its corrected rest position,
//   instead of marching on past a crossing it cannot confirm.
// - Refine: Newton on the tangent plane (t and the rest position together, the model's exact
//   tangents) while it stays inside the bracket, else the bracket's secant; done when a step is
//   below ray_tolerance pixels at that distance, or when what it leaves is predicted to be (from
//   how much the step shrank since the last: a probe that would only confirm it is saved).
// Every loop bound is a pipeline constant and no branch depends on uniforms alone: lavapipe
// compiles a shader afresh for every draw whose loop bounds or branches read a uniform. The loop
// exits early per pixel, which pays where neighbours agree: lavapipe shades neighbouring pixels
// in lock step (blocks 4 pixels wide, measured), and runs both sides of an `if` for all of them.

// Probes in all, marching and refining (the composite sets water.ray_steps).
override ray_steps: u32 = 64u;
// Probes kept for refining: the march gives up and jumps to the slab's far side this many probes
// before the end.
override ray_refine_steps: u32 = 4u;
// The march's optimism: it steps as if the surface rose towards the ray no faster than this slope,
// the clearance over that rate (sphere tracing with a guessed bound). Lower steps farther and
// risks stepping over a crest tip the ray grazes.
override ray_slope: f32 = 0.2;
// Rays steeper than this (down over across) start where they meet the surface's mean level, near
// their one crossing, instead of where they enter the slab.
override ray_steep: f32 = 0.4;
// Converged: a refining step below this many pixels' footprint at the distance reached.
override ray_tolerance: f32 = 0.8;
// Whether the march steps onto a crossing its tangent plane predicts nearer than the least step
// (off: the least step past it, and the refine back; the saving `bench --savings` times). The
// least step overshot such a crossing by a median 33 tolerances in the calm scene's near water
// (its eye 0.19 m above the slab, so a least step is 3.4 % of the distance), where Newton from the
// far side of the bracket converged in 2 to 3 more probes; off, breeze's 4x4 blocks take 7.45 M
// probes at 1024x1024, on 6.17 M.
override ray_newton_near: bool = true;
// The march covers the slab, from outside it, in at most this many of its least steps (each a
// fixed fraction of the distance travelled).
const RAY_MARCH_COVER: f32 = 96.0;
// From inside the slab, the march's least step is at most this fraction of the distance travelled.
// A ray grazing a crest that stands a pixel or two above it stays beneath the crest for a few
// percent of its distance only (issue 20, the storm from its 6 m deck at t = 120: rays -2 to +3
// mrad from level first cross the 7.33 m crest 353-364 m away): least steps of 0.25 (60-80 m there)
// stepped over it.
const RAY_MAX_GROWTH: f32 = 0.06;
// A grazing ray meets the faces that turn towards it, not the mean plane: the probe's footprint is
// stretched by the grazing angle as on the mean plane, but no more than on faces this steep. Stretched
// to 1/1e-3, a level ray's footprint at 360 m from the storm's deck was 690 m, which filtered flat
// crests standing 1.3 m (two pixels) above the eye.
const RAY_FACE_SLOPE: f32 = 0.1;
// A first-order clearance is trusted where it is this many slips of the rest position (times the
// surface's slope bound) clear of zero: the bilinear bumps' slope jumps at texel edges.
const RAY_TRUST: f32 = 2.0;
// A Newton step's predicted error must be this many times below the tolerance to end the solve
// (at 1, rays 128+ rows below the horizon in the default view end up to 0.78 px off: the bilinear
// bumps' slope jumps at texel edges, where Newton converges only linearly; at 2, 0.09 px, against
// 0.02 px without the prediction; the p90 over the view 0.0055 px, against 0.0011).
const RAY_PREDICT_SAFETY: f32 = 2.0;
// RAY_FAR (constants.py): beyond it along the ray nothing is searched. RAY_SLAB_MARGIN (constants.py):
// the slab is this much thicker than the surface's reach, relative to the eye's height over it.

struct SurfaceHit {
    hit: bool,
    t: f32,             // distance along the (unit) ray
    rest: vec2<f32>,    // camera-relative rest position of the hit: shade surface_normal(rest, ...)
    normal: vec3<f32>,  // the upward unit normal of the surface the solve meets, at its last probe
                        // (within a Newton step of the hit), exact: nothing faded
    probes: u32,        // the probes it took (the read-back's: tests hold the solve to its cost)
}

// The rest position `along` (horizontally) from the surface point of a probe, to first order: the
// inverse of the horizontal Jacobian [dx.x dz.x; dx.z dz.z] applied to `along`.
fn rest_step(dx: vec3<f32>, dz: vec3<f32>, along: vec2<f32>) -> vec2<f32> {
    let det = dx.x * dz.z - dz.x * dx.z;
    let safe = select(det, 1e-6, abs(det) < 1e-6);
    return vec2<f32>(dz.z * along.x - dz.x * along.y, dx.x * along.y - dx.z * along.x) / safe;
}

// The first crossing of the surface along eye + t dir (dir unit), t_near < t < t_far (t_far: what
// lies in front of the water, say an object; RAY_FAR for none).
fn surface_hit(eye: vec3<f32>, dir: vec3<f32>, t_near: f32, t_far: f32) -> SurfaceHit {
    var result: SurfaceHit;
    result.hit = false;
    result.t = RAY_FAR;
    result.rest = eye.xz + RAY_FAR * dir.xz;
    result.normal = vec3<f32>(0.0, 1.0, 0.0);
    result.probes = 0u;

    // The stretch of the ray inside the slab (a hair thicker, so flat water is a slab too); a
    // level ray is kept off zero so the bounds stay finite.
    let low = frame.surface_bounds.x;
    let high = frame.surface_bounds.y;
    let margin = RAY_SLAB_MARGIN * (1.0 + abs(eye.y - 0.5 * (low + high)));
    let dy = select(dir.y, select(-1e-30, 1e-30, dir.y >= 0.0), abs(dir.y) < 1e-30);
    let t_low = (low - margin - eye.y) / dy;
    let t_high = (high + margin - eye.y) / dy;
    let t_start = max(min(t_low, t_high), max(t_near, 1e-6));
    let slab_end = min(max(t_low, t_high), RAY_FAR);
    let t_end = min(slab_end, t_far);
    // Only where the search ends at the slab's far side (not at t_far: an object in front) is the
    // ray known to be past the surface there.
    let ends_past = slab_end <= t_far;
    if (!(t_start < t_end)) {
        return result;
    }

    // Outside the slab the start's side is known; inside it, the first trusted probe at the start
    // tells it.
    let inside = eye.y >= low - margin && eye.y <= high + margin;
    var side = select(select(-1.0, 1.0, eye.y > high), 0.0, inside);
    // The march's least step, a fraction of the distance: from outside RAY_MARCH_COVER of them
    // reach t_end; inside, where the slab may be thousands of units long, at most RAY_MAX_GROWTH.
    let cover = exp2(log2(t_end / t_start) / RAY_MARCH_COVER) - 1.0;
    let grow = select(cover, min(cover, RAY_MAX_GROWTH), inside);
    let across = length(dir.xz);
    // Half the ray's own climb or descent: a step onto a level tangent plane is never cut short.
    let approach = 0.5 * abs(dy) + ray_slope * across;
    let steep = !inside && abs(dy) >= ray_steep * across;
    let mean_level = (0.5 * (low + high) - eye.y) / dy;
    var t = select(t_start, clamp(mean_level, t_start, t_end), steep);
    var rest = eye.xz + t * dir.xz;
    // The bracket: t_a on the start's side, t_b past the surface (t_end, from outside).
    // Its clearances start as guesses of the order of the slab's thickness, with the right signs.
    var t_a = t_start;
    var f_a = side * (high - low);
    var t_b = t_end;
    var f_b = -f_a;
    var bracketed = false;
    var converged = false;
    var n = vec3<f32>(0.0, 1.0, 0.0);
    // The Newton step that brought the solve to this probe (0 where the last step was not one).
    var last_newton = 0.0;
    // Whether this probe repeats the one before (an untrusted crossing is probed again once).
    var held = false;
    let trust = RAY_TRUST * frame.surface_bounds.z;
    let footprint_per_t = frame.pixel_angle / max(abs(dir.y), RAY_FACE_SLOPE);
    for (var k = 0u; k < ray_steps; k++) {
        let s = surface_probe(rest, t * footprint_per_t);
        result.probes += 1u;
        let point = eye + t * dir;
        // The rest position under the ray point, and the clearance there, to first order.
        let slide = rest_step(s.dx, s.dz, point.xz - s.position.xz);
        let clearance = point.y - (s.position.y + s.dx.y * slide.x + s.dz.y * slide.y);
        let slip = length(slide);
        let trusted = abs(clearance) > trust * slip;
        side = select(side, sign(clearance), side == 0.0 && trusted);
        // At the slab's far side the ray is above the surface going up, below it going down,
        // whatever a poor probe there says.
        let heads_out = side * dy < 0.0;
        let past = (trusted && clearance * side < 0.0) || (heads_out && ends_past && t >= t_end);
        let before = trusted && !past;
        t_b = select(t_b, t, past);
        f_b = select(f_b, clearance, past && trusted);
        t_a = select(t_a, t, before);
        f_a = select(f_a, clearance, before);
        bracketed = bracketed || past;
        n = cross(s.dz, s.dx);
        if (!bracketed && t >= t_end && trusted) {
            break;  // the search's end reached on the start's side: no crossing (untrusted: probe again)
        }

        let dn = dot(dir, n);
        let newton = t - clearance * n.y / select(dn, -1e-30, dn == 0.0);
        let in_bracket = newton > t_a && newton < t_b;
        // Refine: Newton inside the bracket, else its secant (f_a and f_b have opposite signs).
        let secant = mix(t_a, t_b, select(clamp(f_a / (f_a - f_b), 0.0, 1.0), 0.5, f_a == f_b));
        // March: towards the tangent plane's crossing, at least the least step (unless onto that
        // crossing), at most the cap; on its last probe, to the slab's far side.
        let cap = max(abs(clearance) / approach, grow * t);
        let least = select(grow * t, 0.0, ray_newton_near);
        let forward = select(cap, clamp(newton - t, least, cap), newton > t);
        let give_up = heads_out && k + 1u + ray_refine_steps >= ray_steps;
        let marched = select(min(t + forward, t_end), t_end, give_up);
        // Done where Newton's step is below the tolerance from a probe that was where the ray is:
        // also on the near side, where the crossing is then closer ahead than the tolerance (a
        // ray passing that close over a crest top counts as meeting it).
        let close = ray_tolerance * t * frame.pixel_angle;
        // Steps shrinking by r each leave about r times this step after it (less where Newton
        // converges quadratically, near a crossing), so the probe that would confirm a step below
        // the tolerance is saved where that is below it already: 5 % fewer probes a 4x4 block.
        let step = abs(newton - t);
        let left = select(step, step * step / last_newton, last_newton > step);
        converged = in_bracket && min(step, left * RAY_PREDICT_SAFETY) <= close && slip <= close;
        let doubted = inside && !bracketed && !converged && !give_up && !trusted && clearance * side < 0.0 && !held;
        held = doubted;
        // Until a probe tells the start's side (inside the slab), or while an untrusted one says
        // the ray is past the surface, the same point is probed again from the better rest position.
        let t_next = select(select(select(marched, select(secant, newton, in_bracket), bracketed), newton, converged),
                            t, side == 0.0 || doubted);
        let newton_taken = select(newton > t && !give_up && newton - t >= least && newton - t <= cap && newton < t_end,
                                  in_bracket, bracketed) && side != 0.0 && !doubted;
        last_newton = select(0.0, step, newton_taken);
        rest += slide + rest_step(s.dx, s.dz, (t_next - t) * dir.xz);
        let settled = bracketed && abs(t_next - t) <= close;
        t = t_next;
        if (converged || settled) {
            converged = true;
            break;
        }
    }
    let found = converged || bracketed;
    result.hit = found;
    result.t = select(RAY_FAR, t, found);
    result.rest = select(result.rest, rest, found);
    result.normal = select(result.normal, normalize(n), found);
    return result;
}
