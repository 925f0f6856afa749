// The spectrum sea as a function of the camera-relative rest position: sums of the cascades'
// displacement and derivatives textures (made by spectrum_fft.wgsl, see passes/spectrum_fft.py).
// A pass that includes this chunk binds `spectrum` (SpectrumSurface, from
// SpectrumFFT.surface_uniforms), `spectrum_displacement_texture` and `spectrum_derivatives_texture`
// (texture_2d_array<f32>, SpectrumFFT.displacement_view / derivatives_view) and `spectrum_sampler`
// (SpectrumFFT.sampler: linear, repeat, linear between mips), and fills {{SPECTRUM_CASCADES}}
// (SpectrumFFT.wgsl_defines()): a constant, so the loops below read no uniform.
//
// Filtering: each cascade is sampled at the mip level whose texels match the pixel's footprint,
// so waves shorter than a pixel average out instead of aliasing; footprint 0 is full detail.

const SPECTRUM_CASCADES: u32 = {{SPECTRUM_CASCADES}}u;

struct SpectrumSurface {
    cascades: array<vec4<f32>, 4>,  // per cascade: 1 / patch side, uv offset of the origin (2), texels per m
}

fn spectrum_uv(cascade: u32, xz: vec2<f32>) -> vec2<f32> {
    let c = spectrum.cascades[cascade];
    return xz * c.x + c.yz;
}

// Mip level of a cascade for a pixel covering `footprint` world units (negative: level 0).
fn spectrum_lod(cascade: u32, footprint: f32) -> f32 {
    return log2(max(footprint * spectrum.cascades[cascade].w, 1e-6));
}

// Displacement (dx, height, dz) of rest position xz, filtered for a pixel of `footprint` units.
fn spectrum_displacement_filtered(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    var d = vec3<f32>(0.0);
    for (var i = 0u; i < SPECTRUM_CASCADES; i++) {
        d += textureSampleLevel(spectrum_displacement_texture, spectrum_sampler, spectrum_uv(i, xz), i, spectrum_lod(i, footprint)).xyz;
    }
    return d;
}

// Displacement (dx, height, dz) of rest position xz at full detail: the surface point is
// (xz.x + dx, height, xz.y + dz).
fn spectrum_displacement(xz: vec2<f32>) -> vec3<f32> {
    return spectrum_displacement_filtered(xz, 0.0);
}

// The derivative terms summed over cascades: (dh/dx, dh/dz, dDx/dx, dDz/dz) and dDx/dz (= dDz/dx).
struct SpectrumDerivatives {
    slope_dxdx_dzdz: vec4<f32>,
    dxdz: f32,
}

fn spectrum_derivatives(xz: vec2<f32>, footprint: f32) -> SpectrumDerivatives {
    var d = vec4<f32>(0.0);
    var cross_term = 0.0;
    for (var i = 0u; i < SPECTRUM_CASCADES; i++) {
        let uv = spectrum_uv(i, xz);
        let lod = spectrum_lod(i, footprint);
        d += textureSampleLevel(spectrum_derivatives_texture, spectrum_sampler, uv, i, lod);
        cross_term += textureSampleLevel(spectrum_displacement_texture, spectrum_sampler, uv, i, lod).w;
    }
    return SpectrumDerivatives(d, cross_term);
}

// Upward unit normal of the displaced surface from its derivatives: the cross product of the
// tangents d(position)/dx = (1 + dDx/dx, dh/dx, dDz/dx) and d(position)/dz = (dDx/dz, dh/dz, 1 + dDz/dz).
fn spectrum_normal_from(d: SpectrumDerivatives) -> vec3<f32> {
    let tx = vec3<f32>(1.0 + d.slope_dxdx_dzdz.z, d.slope_dxdx_dzdz.x, d.dxdz);
    let tz = vec3<f32>(d.dxdz, d.slope_dxdx_dzdz.y, 1.0 + d.slope_dxdx_dzdz.w);
    return normalize(cross(tz, tx));
}

// Jacobian of the horizontal displacement: 1 on a flat sea, below 0 where crests fold (whitecaps).
fn spectrum_jacobian_from(d: SpectrumDerivatives) -> f32 {
    return (1.0 + d.slope_dxdx_dzdz.z) * (1.0 + d.slope_dxdx_dzdz.w) - d.dxdz * d.dxdz;
}

// The normal at rest position xz for a pixel of `footprint` world units. A pass that needs the
// Jacobian too should call spectrum_derivatives once and use both *_from functions (each call
// samples two textures per cascade).
fn spectrum_normal(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    return spectrum_normal_from(spectrum_derivatives(xz, footprint));
}

fn spectrum_jacobian(xz: vec2<f32>, footprint: f32) -> f32 {
    return spectrum_jacobian_from(spectrum_derivatives(xz, footprint));
}
