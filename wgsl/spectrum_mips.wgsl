// One mip level of the spectrum texels from the level above: the mean of each 2x2 block, for every
// cascade. The fields are linear in the spectrum, so a block's mean is the sea with its shortest
// waves filtered out: distant water samples a coarser level instead of aliasing.
// The levels live in the buffers spectrum_fft.wgsl writes level 0 of, each level at its own offset
// with rows padded for the copy into the textures (SpectrumMipLevel, one block per level). The
// level's numbers are used only in arithmetic: lavapipe compiles a fresh shader whenever a uniform
// steers a branch, so invocations past the level's edge redo its last texel instead of returning.

struct SpectrumMipLevel {
    source_offset: u32,   // Texel index of the level above, layer 0, texel (0, 0)
    source_pitch: u32,    // Texels per row of the level above
    target_offset: u32,
    target_pitch: u32,
    size: u32,            // this level's texels per side
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

{{TEXEL_CODEC}}

@group(0) @binding(0) var<uniform> level: SpectrumMipLevel;
@group(0) @binding(1) var<storage, read_write> displacement: array<Texel>;
@group(0) @binding(2) var<storage, read_write> derivatives: array<Texel>;
@group(0) @binding(3) var<storage, read_write> foam: array<Texel>;  // spectrum_foam.wgsl's, when there is foam

fn mean4(a: Texel, b: Texel, c: Texel, d: Texel) -> Texel {
    return pack_texel(0.25 * (unpack_texel(a) + unpack_texel(b) + unpack_texel(c) + unpack_texel(d)));
}

// Where texel `id` of this level and its 2x2 source block live: (destination, s00, s01); the
// block is s00, s00 + 1, s01, s01 + 1.
fn block(id: vec3<u32>) -> vec3<u32> {
    let texel = min(id.xy, vec2<u32>(level.size - 1u));
    let layer = id.z;
    let source_rows = 2u * level.size;
    let s00 = level.source_offset + (layer * source_rows + 2u * texel.y) * level.source_pitch + 2u * texel.x;
    let destination = level.target_offset + (layer * level.size + texel.y) * level.target_pitch + texel.x;
    return vec3<u32>(destination, s00, s00 + level.source_pitch);
}

@compute @workgroup_size({{MIP_WORKGROUP}}, {{MIP_WORKGROUP}})
fn downsample(@builtin(global_invocation_id) id: vec3<u32>) {
    let b = block(id);
    displacement[b.x] = mean4(displacement[b.y], displacement[b.y + 1u], displacement[b.z], displacement[b.z + 1u]);
    derivatives[b.x] = mean4(derivatives[b.y], derivatives[b.y + 1u], derivatives[b.z], derivatives[b.z + 1u]);
}

@compute @workgroup_size({{MIP_WORKGROUP}}, {{MIP_WORKGROUP}})
fn downsample_foam(@builtin(global_invocation_id) id: vec3<u32>) {
    let b = block(id);
    foam[b.x] = mean4(foam[b.y], foam[b.y + 1u], foam[b.z], foam[b.z + 1u]);
}
