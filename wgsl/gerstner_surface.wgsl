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
        let fade = resolvable(2.0 * PI / a.w, footprint);
        // Faded to nothing: its sines are not worth evaluating where a GPU skips a branch no pixel
        // of a group takes (lavapipe 22.3 runs it anyway: docs/performance.md, the water's shading).
        if (fade > 0.0) {
            let theta = wave_theta(i, xz);
            let wa = a.w * a.z * fade;
            let qs = surface.wave_b[i].x * wa * sin(theta);
            let c = wa * cos(theta);
            dx += vec3<f32>(-qs * a.x * a.x, c * a.x, -qs * a.x * a.y);
            dz += vec3<f32>(-qs * a.x * a.y, c * a.y, -qs * a.y * a.y);
        }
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

// The bilinear bump and its slope d/d(rest x, rest z), from the four texels textureGather fetches
// (the texels and weights of bump_height's filtering sampler), so a Newton step sees the exact
// derivative of what it samples: (height, slope x, slope z).
fn bump_with_slope(xz: vec2<f32>) -> vec3<f32> {
    let size = vec2<f32>(textureDimensions(heightmap));
    let uv = bump_uv(xz);
    let f = fract(uv * size - 0.5);
    // Gather order: (u0, v1), (u1, v1), (u1, v0), (u0, v0).
    let g = textureGather(0, heightmap, bump_sampler, uv);
    let top = mix(g.w, g.z, f.x);
    let bottom = mix(g.x, g.y, f.x);
    let scale = 2.0 * surface.bump.w;
    let du = mix(g.z - g.w, g.y - g.x, f.y) * size.x;
    let dv = (bottom - top) * size.y;
    // uv = offset + s (x, -z).
    return vec3<f32>(scale * mix(top, bottom, f.y) - surface.bump.w, scale * surface.bump.z * du,
                     -scale * surface.bump.z * dv);
}

// The displaced point of rest position xz and its exact tangents (the contract's surface_probe), at
// full detail whatever the footprint: the tests hold the solve to the exact float64 surface, and the
// waves' and bumps' detail does not speckle at a pixel's size (their normals are faded instead).
fn surface_probe(xz: vec2<f32>, footprint: f32) -> SurfaceProbe {
    var out: SurfaceProbe;
    out.position = vec3<f32>(xz.x, 0.0, xz.y);
    out.dx = vec3<f32>(1.0, 0.0, 0.0);
    out.dz = vec3<f32>(0.0, 0.0, 1.0);
    for (var i = 0u; i < wave_count; i++) {
        let a = surface.wave_a[i];
        let theta = wave_theta(i, xz);
        let s = sin(theta);
        let c = cos(theta);
        let qa = surface.wave_b[i].x * a.z;
        out.position += vec3<f32>(qa * c * a.x, a.z * s, qa * c * a.y);
        // d(theta)/d(xz) = w D: the shift moves along D by -Q A w sin, the height by A w cos.
        let shift = -qa * a.w * s;
        let rise = a.z * a.w * c;
        out.dx += vec3<f32>(shift * a.x * a.x, rise * a.x, shift * a.x * a.y);
        out.dz += vec3<f32>(shift * a.x * a.y, rise * a.y, shift * a.y * a.y);
    }
    let bump = bump_with_slope(xz);
    out.position.y += bump.x + surface.bounce;
    out.dx.y += bump.y;
    out.dz.y += bump.z;
    return out;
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
    let fade = resolvable(4.0 * texel, footprint);
    var dx = t[0];
    var dz = t[1];
    // Faded to nothing beyond about 33 m in the default view at 1024x1024: its samples are skipped
    // where the GPU skips a branch no pixel of a group takes (not lavapipe 22.3).
    if (fade > 0.0) {
        let h0 = bump_height(xz);
        dx.y += fade * (bump_height(xz + vec2<f32>(texel, 0.0)) - h0) / texel;
        dz.y += fade * (bump_height(xz + vec2<f32>(0.0, texel)) - h0) / texel;
    }
    return normalize(cross(dz, dx));
}

// Whitecap coverage: none. The original's waves carry no foam (the steepness scaling keeps their
// crests at the looping limit at most: they never fold over).
fn surface_whitecaps(xz: vec2<f32>, footprint: f32) -> f32 {
    return 0.0;
}
