// Shadow pass, masked casters with a base texture: its alpha takes part in the mask.
@group(2) @binding(0) var base_texture: texture_2d<f32>;
@group(2) @binding(1) var base_sampler: sampler;

fn base_alpha(uv: vec2<f32>) -> f32 {
    return textureSample(base_texture, base_sampler, uv).a;
}
