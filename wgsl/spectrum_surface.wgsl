// The spectrum surface model (wgpu_ocean/surface/spectrum.py): the FFT sea as a function of the
// camera-relative rest position, sums of the cascades' displacement, derivatives and foam textures
// (made by spectrum_fft.wgsl, see passes/spectrum_fft.py). Every pass that includes this chunk
// binds `spectrum` (SpectrumSurface, from spectrum_surface_uniforms), the three texture arrays
// (texture_2d_array<f32>, SpectrumFFT.displacement_view / derivatives_view / foam_view) and
// `spectrum_sampler` (linear, repeat, linear between mips), and sets the pipeline constant
// `spectrum_cascades` (SpectrumSurface.constants): the loops below read no uniform (lavapipe would
// compile a new shader at every draw whose loop bound reads one).
//
// Filtering: each cascade is sampled at the mip level whose texels match the pixel's footprint,
// so waves shorter than a pixel average out instead of aliasing; footprint 0 is full detail.
//
// The textures hold the linear sea; the height and its slopes gain the second-order bound waves
// (spectrum/bound.py) from the summed fields, with no texture of their own: the choppy
// displacement D is the height's quadrature field, so the term is
// (k / 2)(h^2 + q |D|^2) + level and its gradient k (h grad h + q J_D^T D), exact from the same
// samples (q = (2 lambda - 1) / lambda^2; k = 0: a linear sea).

// The cascades drawn: the leading ones whose waves a pixel can show at this camera (the others
// are not updated either, see spectrum/visibility.py).
override spectrum_cascades: u32;

struct SpectrumSurface {
    cascades: array<vec4<f32>, 4>,  // per cascade: 1 / patch side, uv offset of the origin (2), texels per m
    bound: vec4<f32>,  // the bound waves: coefficient k (rad/m), quadrature weight q, mean level (m), 0
}

fn spectrum_uv(cascade: u32, xz: vec2<f32>) -> vec2<f32> {
    let c = spectrum.cascades[cascade];
    return xz * c.x + c.yz;
}

// Mip level of a cascade for a pixel covering `footprint` world units (negative: level 0).
fn spectrum_lod(cascade: u32, footprint: f32) -> f32 {
    return log2(max(footprint * spectrum.cascades[cascade].w, 1e-6));
}

// The bound waves' height over the linear displacement d = (dx, h, dz).
fn spectrum_bound_height(d: vec3<f32>) -> f32 {
    let b = spectrum.bound;
    return 0.5 * b.x * (d.y * d.y + b.y * dot(d.xz, d.xz)) + b.z;
}

// Displacement (dx, height, dz) of rest position xz, filtered for a pixel of `footprint` units.
fn spectrum_displacement_filtered(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    var d = vec3<f32>(0.0);
    for (var i = 0u; i < spectrum_cascades; i++) {
        d += textureSampleLevel(spectrum_displacement_texture, spectrum_sampler, spectrum_uv(i, xz), i, spectrum_lod(i, footprint)).xyz;
    }
    return vec3<f32>(d.x, d.y + spectrum_bound_height(d), d.z);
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

// The slopes include the bound waves' (the displacement samples the cross term needs give the rest).
fn spectrum_derivatives(xz: vec2<f32>, footprint: f32) -> SpectrumDerivatives {
    var d = vec4<f32>(0.0);
    var displacement = vec4<f32>(0.0);
    for (var i = 0u; i < spectrum_cascades; i++) {
        let uv = spectrum_uv(i, xz);
        let lod = spectrum_lod(i, footprint);
        d += textureSampleLevel(spectrum_derivatives_texture, spectrum_sampler, uv, i, lod);
        displacement += textureSampleLevel(spectrum_displacement_texture, spectrum_sampler, uv, i, lod);
    }
    let b = spectrum.bound;
    let h = displacement.y;
    let shift = displacement.xz;
    // J_D^T D with J_D = (dDx/dx, dDx/dz; dDz/dx, dDz/dz).
    let jd = vec2<f32>(d.z * shift.x + displacement.w * shift.y, displacement.w * shift.x + d.w * shift.y);
    let bound_slope = b.x * (h * d.xy + b.y * jd);
    return SpectrumDerivatives(vec4<f32>(d.xy + bound_slope, d.zw), displacement.w);
}

// The tangents d(position)/dx = (1 + dDx/dx, dh/dx, dDz/dx) and d(position)/dz = (dDx/dz, dh/dz, 1 + dDz/dz).
fn spectrum_tangents(d: SpectrumDerivatives) -> array<vec3<f32>, 2> {
    return array<vec3<f32>, 2>(vec3<f32>(1.0 + d.slope_dxdx_dzdz.z, d.slope_dxdx_dzdz.x, d.dxdz),
                               vec3<f32>(d.dxdz, d.slope_dxdx_dzdz.y, 1.0 + d.slope_dxdx_dzdz.w));
}

// Upward unit normal of the displaced surface from its derivatives: the tangents' cross product.
fn spectrum_normal_from(d: SpectrumDerivatives) -> vec3<f32> {
    let t = spectrum_tangents(d);
    return normalize(cross(t[1], t[0]));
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

// -- the surface-model contract (surface/__init__.py) ---------------------------------------------

fn surface_position(xz: vec2<f32>) -> vec3<f32> {
    let d = spectrum_displacement(xz);
    return vec3<f32>(xz.x + d.x, d.y, xz.y + d.z);
}

fn surface_normal(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    return spectrum_normal(xz, footprint);
}

// The tangents are the derivative fields (sampled as the displacement is), not differences of
// the interpolated displacement: bilinear filtering makes those piecewise constant. Both are
// filtered to the ray's footprint: waves shorter than a pixel are not there to be met.
fn surface_probe(xz: vec2<f32>, footprint: f32) -> SurfaceProbe {
    let d = spectrum_displacement_filtered(xz, footprint);
    let t = spectrum_tangents(spectrum_derivatives(xz, footprint));
    return SurfaceProbe(vec3<f32>(xz.x + d.x, d.y, xz.y + d.z), t[0], t[1]);
}

// The one cascade that foams (spectrum/foam.py's breaking cascade; every other's foam is 0, so
// it alone is sampled): SpectrumSurface.constants.
override spectrum_foam_cascade: u32 = 0u;

// Whitecap coverage 0..1 at rest position xz for a pixel of `footprint` world units: the breaking
// cascade's foam (its crests breaking now, and the trail of those that broke in the last
// foam.lifetime seconds).
fn surface_whitecaps(xz: vec2<f32>, footprint: f32) -> f32 {
    let i = spectrum_foam_cascade;
    let foam = textureSampleLevel(spectrum_foam_texture, spectrum_sampler, spectrum_uv(i, xz), i, spectrum_lod(i, footprint)).x;
    return clamp(foam, 0.0, 1.0);
}
