// The soft edges layer: alpha fades out where the water meets geometry; open water over the sky
// keeps alpha 1.
fn layer_soft_edges(w: ptr<function, WaterPixel>) {
    (*w).alpha = clamp((*w).depth_delta / max(shading.soft_edge_depth, 1e-6), 0.0, 1.0);
}
