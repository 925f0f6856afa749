// The surface beneath with components added on top (wgpu_ocean/surface/sum.py): each added
// component's chunk defines NAME_height(xz, footprint) -> (height, d/dx, d/dz) over the horizontal
// position of the surface beneath, and the contract's functions (surface_probe, surface_position,
// surface_normal, surface_whitecaps) are the beneath's, under their own names, with the heights added.

#include "{{BASE_CHUNK}}" renaming surface_ base_surface_
{{ADDED_INCLUDES}}

fn added_height(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    return {{ADDED_HEIGHTS}};
}

// The height is added at the displaced point, so its slope reaches the tangents through the
// beneath's horizontal ones (the chain rule).
fn surface_probe(xz: vec2<f32>, footprint: f32) -> SurfaceProbe {
    var out = base_surface_probe(xz, footprint);
    let added = added_height(out.position.xz, footprint);
    out.position.y += added.x;
    out.dx.y += dot(added.yz, out.dx.xz);
    out.dz.y += dot(added.yz, out.dz.xz);
    return out;
}

fn surface_position(xz: vec2<f32>) -> vec3<f32> {
    var p = base_surface_position(xz);
    p.y += added_height(p.xz, 0.0).x;
    return p;
}

// The beneath's normal n is (-dh/dx, 1, -dh/dz) n.y over its horizontal position: the added
// slope s tilts it to n - n.y (s.x, 0, s.y).
fn surface_normal(xz: vec2<f32>, footprint: f32) -> vec3<f32> {
    let n = base_surface_normal(xz, footprint);
    let slope = added_height(base_surface_position(xz).xz, footprint).yz;
    return normalize(n - n.y * vec3<f32>(slope.x, 0.0, slope.y));
}

fn surface_whitecaps(xz: vec2<f32>, footprint: f32) -> f32 {
    return base_surface_whitecaps(xz, footprint);
}
