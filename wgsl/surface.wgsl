// The water surface as a function of the rest position: Gerstner waves, heightmap bumps and the
// vertical bounce. Shared by the water geometry, the composite and the read-back (displace.wgsl), so
// the tests check the very code that draws. Needs `water`, `heightmap` and `bump_sampler`.

// The active waves (water.wave_a/b[0..wave_count]), a pipeline constant rather than a uniform: a
// loop bound read from a uniform makes lavapipe (Mesa 22.3) compile a new copy of the shader with
// the value inlined at every draw, and never free it (about 0.3 MB a frame for the water grid).
override wave_count: u32;

fn wave_theta(i: u32, xz: vec2<f32>) -> f32 {
    let a = water.wave_a[i];
    return a.w * dot(a.xy, xz) + water.wave_b[i].y;
}

// Gerstner displacement (GPU Gems 1, ch. 1) of the camera-relative rest position xz.
fn gerstner(xz: vec2<f32>) -> vec3<f32> {
    var p = vec3<f32>(xz.x, 0.0, xz.y);
    for (var i = 0u; i < wave_count; i++) {
        let a = water.wave_a[i];
        let theta = wave_theta(i, xz);
        let horizontal = water.wave_b[i].x * a.z * cos(theta);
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
        let a = water.wave_a[i];
        let theta = wave_theta(i, xz);
        let wa = a.w * a.z * resolvable(2.0 * PI / a.w, footprint);
        let qs = water.wave_b[i].x * wa * sin(theta);
        let c = wa * cos(theta);
        dx += vec3<f32>(-qs * a.x * a.x, c * a.x, -qs * a.x * a.y);
        dz += vec3<f32>(-qs * a.x * a.y, c * a.y, -qs * a.y * a.y);
    }
    return array<vec3<f32>, 2>(dx, dz);
}

fn bump_uv(xz: vec2<f32>) -> vec2<f32> {
    return water.bump.xy + water.bump.z * vec2<f32>(xz.x, -xz.y);
}

// Heightmap bump: the noise texture's red channel mapped to [-1, 1], times the displacement scale.
fn bump_height(xz: vec2<f32>) -> f32 {
    return water.bump.w * (textureSampleLevel(heightmap, bump_sampler, bump_uv(xz), 0.0).r * 2.0 - 1.0);
}

fn surface_position(xz: vec2<f32>) -> vec3<f32> {
    return gerstner(xz) + vec3<f32>(0.0, bump_height(xz) + water.bounce, 0.0);
}

// Upward unit normal at rest position xz, for a pixel covering `footprint` world units: exact
// Gerstner tangents plus the bump slope, whose derivative is taken over one heightmap texel
// (the noise's finest detail is a few texels across).
fn surface_normal(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    let t = gerstner_tangents(xz, footprint);
    let texel = 1.0 / (f32(textureDimensions(heightmap).x) * max(water.bump.z, 1e-6));
    let h0 = bump_height(xz);
    let fade = resolvable(4.0 * texel, footprint);
    let hx = fade * (bump_height(xz + vec2<f32>(texel, 0.0)) - h0) / texel;
    let hz = fade * (bump_height(xz + vec2<f32>(0.0, texel)) - h0) / texel;
    let dx = t[0] + vec3<f32>(0.0, hx, 0.0);
    let dz = t[1] + vec3<f32>(0.0, hz, 0.0);
    return normalize(cross(dz, dx));
}

// Rest position of grid vertex (u, v): the homogeneous corners interpolated, then divided.
fn grid_rest_position(uv: vec2<f32>) -> vec2<f32> {
    let c = water.corners;
    let h = mix(mix(c[0], c[1], uv.x), mix(c[2], c[3], uv.x), uv.y);
    return h.xz / h.w;
}
