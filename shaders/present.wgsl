// Present pass of the viewer: the linear float frame through the display transform
// (exposure and tone map, shaders/display.wgsl, the same numbers as the encode of image
// files), then encoded to sRGB with the IEC 61966-2-1 curve (the twin of `linear_to_srgb`
// in src/output/mod.rs), drawn into the window's viewport on a non-sRGB target. shade
// encodes itself rather than trust an sRGB render target (lavapipe's is off by one step
// on ~2.5 %).

struct Present {
    origin: vec2<f32>,  // top-left of the scene viewport, in framebuffer pixels
    scale: f32,         // exposure factor 2^EV
    tone_map: u32,      // TONE_* code
}

@group(0) @binding(0) var frame: texture_2d<f32>;
@group(0) @binding(1) var<uniform> present: Present;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// 12.92 c for c ≤ 0.0031308, else 1.055 c^(1/2.4) − 0.055, on c clamped to [0, 1].
fn linear_to_srgb(c: f32) -> f32 {
    let x = clamp(c, 0.0, 1.0);
    if x <= 0.0031308 {
        return 12.92 * x;
    }
    return 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

@fragment
fn fs_present(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let texel = vec2<i32>(floor(position.xy - present.origin));
    let c = display_transform(textureLoad(frame, texel, 0).rgb, present.scale, present.tone_map);
    return vec4<f32>(linear_to_srgb(c.r), linear_to_srgb(c.g), linear_to_srgb(c.b), 1.0);
}
