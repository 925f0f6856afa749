// The Fresnel layer (Schlick, F0 = 0.02): transmission at normal incidence, reflection at grazing.
fn layer_fresnel(w: ptr<function, WaterPixel>) {
    let c = 1.0 - clamp(dot((*w).n, (*w).v), 0.0, 1.0);
    (*w).fresnel = 0.02 + 0.98 * (c * c) * (c * c) * c;
    (*w).color = mix((*w).transmission, (*w).reflection, (*w).fresnel);
}
