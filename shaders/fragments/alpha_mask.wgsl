// Alpha mask (masked draws only): fragments below the object's cutoff are discarded.
fn alpha_test(alpha: f32) {
    if alpha < object.surface.y {
        discard;
    }
}
