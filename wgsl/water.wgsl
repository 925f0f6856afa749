// Water geometry: the projected grid displaced by the surface, written to the water G-buffer.
// Only the rest position (and, in the original's mode, a vertex normal) is stored here; the
// shading layers run once per pixel in composite.wgsl. The grid's triangles are a pixel or
// two across, and a rasteriser shades whole 2x2 quads (lavapipe: larger blocks) of each, so heavy
// shading here would run several times per pixel.
#include "common.wgsl"

// The projected grid (projected_grid.py): homogeneous rest-plane corners for uv (0,0) (1,0) (0,1) (1,1).
struct Grid {
    corners: array<vec4<f32>, 4>,
    grid_n: u32,                    // vertices per side
    grid_stride: u32,               // vertex ids per grid row, >= grid_n (see vertex_order.py)
    pad0: u32,
    pad1: u32,
}

{{BINDINGS}}

#include "{{SURFACE_CHUNK}}"

// Rest position of grid vertex (u, v): the homogeneous corners interpolated, then divided.
fn grid_rest_position(uv: vec2<f32>) -> vec2<f32> {
    let c = grid.corners;
    let h = mix(mix(c[0], c[1], uv.x), mix(c[2], c[3], uv.x), uv.y);
    return h.xz / h.w;
}

// The original's finite-difference vertex normals: a pipeline constant, as the surface's wave_count,
// since a branch on a uniform here would make lavapipe recompile the vertex shader at every draw.
override vertex_normals: bool;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) rest_xz: vec2<f32>,
    @location(1) normal_xz: vec2<f32>,  // the vertex normal's xz, 0 unless vertex_normals
}

fn grid_uv(column: f32, row: f32) -> vec2<f32> {
    return vec2<f32>(column, row) / f32(grid.grid_n - 1u);
}

// The original's normal: central differences of the displaced neighbours one grid step away.
fn vertex_normal(column: f32, row: f32) -> vec3<f32> {
    let left = surface_position(grid_rest_position(grid_uv(column - 1.0, row)));
    let right = surface_position(grid_rest_position(grid_uv(column + 1.0, row)));
    let back = surface_position(grid_rest_position(grid_uv(column, row - 1.0)));
    let front = surface_position(grid_rest_position(grid_uv(column, row + 1.0)));
    let n = cross(front - back, right - left);
    return normalize(n) * sign(n.y + 1e-30);
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32) -> VertexOut {
    let column = f32(vertex_index % grid.grid_stride);
    let row = f32(vertex_index / grid.grid_stride);
    let xz = grid_rest_position(grid_uv(column, row));
    var out: VertexOut;
    out.clip = frame.view_proj * vec4<f32>(surface_position(xz), 1.0);
    out.rest_xz = xz;
    out.normal_xz = vec2<f32>(0.0);
    if (vertex_normals) {
        out.normal_xz = vertex_normal(column, row).xz;
    }
    return out;
}

struct FragmentOut {
    @location(0) color: vec4<f32>,      // not written (write mask 0): the main pass's colour target
    @location(1) surface: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    var out: FragmentOut;
    out.surface = vec4<f32>(in.rest_xz, in.clip.z, pack_normal_xz(in.normal_xz));
    return out;
}
