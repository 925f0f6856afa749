// The subsurface scattering layer: sunlight that enters the back of a wave and leaves through its
// thin crest towards the eye, the green glow of crests seen against a low sun (Crest, Atlas and
// GodotOceanWaves draw it). What it models: light scattered forward, so only views towards the
// sun's side see it (a lobe about the sun's azimuth), the more the lower and brighter the sun
// (sky.sun_strength) behind the crests (none once it has set); a crest is the thinner the higher it stands above the rest level
// (crest_height: the spectrum sea's Hs / 2), and is seen through only looking across it, not down
// into it; what comes through is what the surface does not reflect (1 - Fresnel). Seen from below there is no crest to
// look through: the layer compiles to nothing there, and off (water.subsurface 0) everywhere.
override water_subsurface: bool;

const SUBSURFACE_COLOR: vec3<f32> = vec3<f32>(0.10, 0.55, 0.45);   // display values: sea-green
const SUBSURFACE_LOBE: f32 = 4.0;                                  // exponent of the forward lobe
const SUBSURFACE_SUNSET: f32 = 0.05;                               // sun height over which the glow fades out

fn layer_subsurface(w: ptr<function, WaterPixel>) {
    if (water_subsurface && !eye_underwater) {
        let sun = frame.sun_dir.xyz;
        let along = vec2<f32>(-(*w).v.x, -(*w).v.z);
        let azimuth = dot(along * inverseSqrt(max(dot(along, along), 1e-12)),
                          sun.xz * inverseSqrt(max(dot(sun.xz, sun.xz), 1e-12)));
        let forward = pow(clamp(azimuth, 0.0, 1.0), SUBSURFACE_LOBE);
        let crest = clamp((*w).position.y / max(shading.crest_height, 1e-6), 0.0, 1.0);
        let behind = smoothstep(0.0, SUBSURFACE_SUNSET, sun.y) * (1.0 - 0.5 * clamp(sun.y, 0.0, 1.0));
        // Looking down into the water there is no crest to look through, only the water's colour.
        let across = 1.0 - clamp((*w).v.y, 0.0, 1.0);
        let amount = shading.subsurface * frame.sun_strength * forward * crest * crest * across * across
                     * (1.0 - (*w).fresnel) * behind;
        (*w).color = (*w).color + SUBSURFACE_COLOR * amount;
    }
}
