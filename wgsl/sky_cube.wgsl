// Sky cube: the original's four blended layers, composed in one fragment per cube texel.
// The layers blend display values, as in the original's 8-bit framebuffer, each layer's colour
// clamped to 0..1 as that framebuffer clamps every draw before blending it, and the face stores
// them (rgba16float: finer steps than 8 bits, so the magnified cube does not band).
#include "common.wgsl"

struct SkyLayers {
    sun_dir: vec4<f32>,
    fog_color: vec4<f32>,       // a = density
    cloud_proportion: f32,
    overcast: f32,
    horizon_darkness: f32,
    sun_shininess: f32,
    sun_strength: f32,
    face: u32,                  // cube face 0..5 in the order +X, -X, +Y, -Y, +Z, -Z
    face_size: f32,
    pad0: f32,
}

{{BINDINGS}}

// One piecewise-linear gradient over u in [0, 1]; the clamp-to-edge sampler holds its end colours.
fn gradient_at(u: f32) -> vec3<f32> {
    return textureSampleLevel(gradient, sky_sampler, vec2<f32>(u, 0.5), 0.0).rgb;
}

// The atmosphere and the sun from the gradient (the second layer, over the stars): the sun-peak colour at a1 = (L.y + 1) / 4 (u up to
// 0.5), the horizon colour at 1 - a1 (u from 0.5), both read from the same ramp, as the original.
fn atmosphere(n: vec3<f32>, l: vec3<f32>) -> vec4<f32> {
    let a1 = 0.25 * (l.y + 1.0);
    let peak = gradient_at(a1);
    let horizon = mix(gradient_at(1.0 - a1), vec3<f32>(0.0), sky.horizon_darkness);
    let d = dot(n, l);
    var color: vec3<f32>;
    if (d >= 0.0) {
        color = mix(horizon, peak, d);
    } else {
        color = mix(horizon, vec3<f32>(0.0), abs(d) * (1.0 - abs(l.y)));
    }
    if (d > 0.0) {
        color += vec3<f32>(sky.sun_strength * pow(d, sky.sun_shininess));
    }
    let night = select(1.0, (l.y + 1.0) / 1.1, l.y < 0.1);
    // The sun's lobe goes past 1; the original's 8-bit face held it as white, so the clouds over the
    // sun grey it as they grey any white (a low sun behind the veil is a grey disc, not a white one).
    return vec4<f32>(min(color, vec3<f32>(1.0)), max(night, (d + 1.0) / 2.0));
}

// The clouds (the third layer, fog the fourth) where the nebula's grey intensity exceeds 1 - proportion; overcast greys the rest.
// The intensity is the original's: the Rec.709 luma of the texel's display values, sRGB-encoded.
fn clouds(n: vec3<f32>, l: vec3<f32>) -> vec4<f32> {
    let texel = textureSampleLevel(nebula, sky_sampler, n, 0.0).rgb;
    let c = linear_to_srgb(vec3<f32>(dot(texel, vec3<f32>(0.2126, 0.7152, 0.0722)))).x;
    let p = sky.cloud_proportion;
    let daylight = clamp(l.y, 0.0, 1.0) * sky.overcast;
    if (p > 0.0 && c > 1.0 - p) {
        let grey = vec3<f32>(clamp(l.y, 0.2, 1.0));
        return vec4<f32>(mix(grey, vec3<f32>(c), daylight), (c - (1.0 - p)) / p);
    }
    return vec4<f32>(vec3<f32>(0.5), daylight);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let n = cube_direction(sky.face, position.xy / sky.face_size);
    let l = sky.sun_dir.xyz;
    var color = textureSampleLevel(stars, sky_sampler, n, 0.0).rgb;
    let atm = atmosphere(n, l);
    color = mix(color, atm.rgb, clamp(atm.a, 0.0, 1.0));
    let cloud = clouds(n, l);
    color = mix(color, cloud.rgb, clamp(cloud.a, 0.0, 1.0));
    color = mix(color, sky.fog_color.rgb, sky.fog_color.a);
    return vec4<f32>(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
