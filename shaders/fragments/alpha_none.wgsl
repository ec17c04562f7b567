// Opaque and blended draws discard nothing.
fn alpha_test(alpha: f32) {}
