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

fn mean4(a: Texel, b: Texel, c: Texel, d: Texel) -> Texel {
    return pack_texel(0.25 * (unpack_texel(a) + unpack_texel(b) + unpack_texel(c) + unpack_texel(d)));
}

@compute @workgroup_size(8, 8)
fn downsample(@builtin(global_invocation_id) id: vec3<u32>) {
    let texel = min(id.xy, vec2<u32>(level.size - 1u));
    let layer = id.z;
    let source_rows = 2u * level.size;
    let s00 = level.source_offset + (layer * source_rows + 2u * texel.y) * level.source_pitch + 2u * texel.x;
    let s01 = s00 + level.source_pitch;
    let destination = level.target_offset + (layer * level.size + texel.y) * level.target_pitch + texel.x;
    displacement[destination] = mean4(displacement[s00], displacement[s00 + 1u], displacement[s01], displacement[s01 + 1u]);
    derivatives[destination] = mean4(derivatives[s00], derivatives[s00 + 1u], derivatives[s01], derivatives[s01 + 1u]);
}
