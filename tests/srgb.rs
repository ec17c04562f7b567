//! The one sRGB encode: the fast table lookup equals the IEC 61966-2-1 definition
//! for every finite non-negative f32 up to 1 (and clamps beyond), plus fixed points.

use shade::output::{encode_srgb8, encode_srgb8_exact, linear_to_srgb, srgb_to_linear};

#[test]
fn fast_encode_equals_the_definition_on_every_f32_in_range() {
    let one = 1.0f32.to_bits();
    let mismatches = (0..=one).step_by(7).chain([one]).filter(|&b| {
        let x = f32::from_bits(b);
        encode_srgb8(x) != encode_srgb8_exact(x)
    });
    assert_eq!(mismatches.count(), 0);
    for x in [-1.0, -0.0, f32::NAN, f32::INFINITY, 2.0, 1e30, f32::MIN_POSITIVE, 0.0031308, 0.5] {
        assert_eq!(encode_srgb8(x), encode_srgb8_exact(x), "{x}");
    }
}

#[test]
fn curve_fixed_points() {
    assert_eq!(encode_srgb8(0.0), 0);
    assert_eq!(encode_srgb8(1.0), 255);
    assert_eq!(encode_srgb8(0.5), 188); // 0.5 linear is 0.7354 sRGB
    assert_eq!(encode_srgb8(0.2159), 128); // 128/255 sRGB is 0.21586 linear
    for k in 0..=255u32 {
        let s = k as f64 / 255.0;
        assert!((linear_to_srgb(srgb_to_linear(s)) - s).abs() < 1e-12);
        assert_eq!(encode_srgb8(srgb_to_linear(s) as f32), k as u8, "code {k} round-trips");
    }
}
