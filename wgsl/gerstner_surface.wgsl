// The Gerstner surface model (wgpu_ocean/surface/gerstner.py): the water as a function of the rest
// position, Gerstner waves, heightmap bumps and the vertical bounce. Every pass that needs the
// surface includes this chunk (the grid, the composite, the read-back), so the tests check the very
// code that draws. Its bindings (surface, bump_sampler, heightmap) are declared by the model.

struct GerstnerSurface {
    wave_a: array<vec4<f32>, MAX_WAVES>,    // direction x, direction z, amplitude, frequency
    wave_b: array<vec4<f32>, MAX_WAVES>,    // uploaded steepness Q / (w A N), phase at the origin (rad), 0, 0
    bump: vec4<f32>,                        // uv offset of the origin (2), sample scale, displacement scale
    bounce: f32,                            // vertical offset this frame
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

// The active waves (surface.wave_a/b[0..wave_count]), a pipeline constant rather than a uniform: a
// loop bound read from a uniform makes lavapipe (Mesa 22.3) compile a new copy of the shader with
// the value inlined at every draw, and never free it (about 0.3 MB a frame for the water grid).
override wave_count: u32;

fn wave_theta(i: u32, xz: vec2<f32>) -> f32 {
    let a = surface.wave_a[i];
    return a.w * dot(a.xy, xz) + surface.wave_b[i].y;
}

// Gerstner displacement (GPU Gems 1, ch. 1) of the camera-relative rest position xz.
fn gerstner(xz: vec2<f32>) -> vec3<f32> {
    var p = vec3<f32>(xz.x, 0.0, xz.y);
    for (var i = 0u; i < wave_count; i++) {
        let a = surface.wave_a[i];
        let theta = wave_theta(i, xz);
        let horizontal = surface.wave_b[i].x * a.z * cos(theta);
        p += vec3<f32>(horizontal * a.x, a.z * sin(theta), horizontal * a.y);
    }
    return p;
}

// How much of a ripple of the given wavelength a pixel of the given world footprint can show:
// 1 while the pixel is under a quarter wavelength, 0 once it spans a whole one. Normals whose
// detail falls between pixels only sparkle (the horizon's aliasing); fading them leaves the mean.
fn resolvable(wavelength: f32, footprint: f32) -> f32 {
    return 1.0 - smoothstep(0.25 * wavelength, wavelength, footprint);
}

// d(position)/dx and d(position)/dz of the Gerstner surface, exact, each wave's slope faded by
// how well a pixel of `footprint` world units resolves it.
fn gerstner_tangents(xz: vec2<f32>, footprint: f32) -> array<vec3<f32>, 2> {
    var dx = vec3<f32>(1.0, 0.0, 0.0);
    var dz = vec3<f32>(0.0, 0.0, 1.0);
    for (var i = 0u; i < wave_count; i++) {
        let a = surface.wave_a[i];
        let theta = wave_theta(i, xz);
        let wa = a.w * a.z * resolvable(2.0 * PI / a.w, footprint);
        let qs = surface.wave_b[i].x * wa * sin(theta);
        let c = wa * cos(theta);
        dx += vec3<f32>(-qs * a.x * a.x, c * a.x, -qs * a.x * a.y);
        dz += vec3<f32>(-qs * a.x * a.y, c * a.y, -qs * a.y * a.y);
    }
    return array<vec3<f32>, 2>(dx, dz);
}

fn bump_uv(xz: vec2<f32>) -> vec2<f32> {
    return surface.bump.xy + surface.bump.z * vec2<f32>(xz.x, -xz.y);
}

// Heightmap bump: the noise texture's red channel mapped to [-1, 1], times the displacement scale.
fn bump_height(xz: vec2<f32>) -> f32 {
    return surface.bump.w * (textureSampleLevel(heightmap, bump_sampler, bump_uv(xz), 0.0).r * 2.0 - 1.0);
}

fn surface_position(xz: vec2<f32>) -> vec3<f32> {
    return gerstner(xz) + vec3<f32>(0.0, bump_height(xz) + surface.bounce, 0.0);
}

// Upward unit normal at rest position xz, for a pixel covering `footprint` world units: exact
// Gerstner tangents plus the bump slope, whose derivative is taken over one heightmap texel
// (the noise's finest detail is a few texels across).
fn surface_normal(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    let t = gerstner_tangents(xz, footprint);
    let texel = 1.0 / (f32(textureDimensions(heightmap).x) * max(surface.bump.z, 1e-6));
    let h0 = bump_height(xz);
    let fade = resolvable(4.0 * texel, footprint);
    let hx = fade * (bump_height(xz + vec2<f32>(texel, 0.0)) - h0) / texel;
    let hz = fade * (bump_height(xz + vec2<f32>(0.0, texel)) - h0) / texel;
    let dx = t[0] + vec3<f32>(0.0, hx, 0.0);
    let dz = t[1] + vec3<f32>(0.0, hz, 0.0);
    return normalize(cross(dz, dx));
}

// Whitecap coverage: none. The original's waves carry no foam (the steepness scaling keeps their
// crests at the looping limit at most: they never fold over).
fn surface_whitecaps(xz: vec2<f32>, footprint: f32) -> f32 {
    return 0.0;
}
