// Shadow pass, casters without a base texture.
fn base_alpha(uv: vec2<f32>) -> f32 {
    return 1.0;
}
