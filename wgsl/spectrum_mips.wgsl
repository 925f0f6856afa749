// One mip level of the spectrum textures from the level above: the mean of each 2x2 block, for every
// cascade; from level 2 (spectrum_fft.FIRST_MIP: the row transform writes levels 0 and 1). The fields are linear in the spectrum, so a block's mean is the sea with its shortest
// waves filtered out: distant water samples a coarser level instead of aliasing.
// The level above is read as a texture and this level written as a storage texture (views of one
// level each, wgpu_ocean/surface/spectrum_fft.py): on lavapipe a texel load is several times
// cheaper than a load from a storage buffer (which reads each 32-bit word in a loop over the lanes).
// No uniform steers anything (lavapipe compiles a fresh shader whenever one steers a branch):
// invocations past the level's edge redo its last texel.

// The bindings (spectrum_fft_wgsl.mip_bindings): each texture's level above (`displacement_above`,
// `derivatives_above`, `foam_above`) and this level (`displacement`, `derivatives`, `foam`).
{{BINDINGS}}

// The mean of the 2x2 block of `above` under texel `texel`, added in the order
// tests/test_spectrum.py's level_means checks.
fn block_mean(above: texture_2d_array<f32>, texel: vec2<u32>, layer: u32) -> vec4<f32> {
    let s = 2u * texel;
    let a = textureLoad(above, s, layer, 0);
    let b = textureLoad(above, s + vec2<u32>(1u, 0u), layer, 0);
    let c = textureLoad(above, s + vec2<u32>(0u, 1u), layer, 0);
    let d = textureLoad(above, s + vec2<u32>(1u, 1u), layer, 0);
    return 0.25 * (a + b + c + d);
}

fn level_texel(id: vec3<u32>) -> vec2<u32> {
    return min(id.xy, textureDimensions(displacement) - 1u);
}

@compute @workgroup_size({{MIP_WORKGROUP}}, {{MIP_WORKGROUP}})
fn downsample(@builtin(global_invocation_id) id: vec3<u32>) {
    let texel = level_texel(id);
    textureStore(displacement, texel, id.z, block_mean(displacement_above, texel, id.z));
    textureStore(derivatives, texel, id.z, block_mean(derivatives_above, texel, id.z));
}

@compute @workgroup_size({{MIP_WORKGROUP}}, {{MIP_WORKGROUP}})
fn downsample_foam(@builtin(global_invocation_id) id: vec3<u32>) {
    let texel = min(id.xy, textureDimensions(foam) - 1u);
    textureStore(foam, texel, id.z, block_mean(foam_above, texel, id.z));
}
