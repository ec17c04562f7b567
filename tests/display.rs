//! The display transform (exposure and tone maps, `src/output/display.rs`): closed forms
//! worked out here from each operator's source, coloured inputs at several exposures against
//! each operator's published definition re-implemented here in f64 (matrices, curves and
//! constants written out from the sources cited), the hard cases (0, the largest radiance at
//! the exposure limits, monotone and continuous along grey ramps), the WGSL twins in a
//! compute pass, the identity leaving images bit-identical, and the encode of files.

use shade_test_common as common;

use glam::Vec3;
use shade::output::display::{self, Display, MAX_DISPLAY_INPUT, MAX_EXPOSURE_EV, ToneMap};
use shade::{Frame, Scene};

fn grey(x: f32) -> Vec3 {
    Vec3::splat(x)
}

fn close(a: f32, b: f32, tol: f32, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

#[test]
fn each_operator_matches_its_closed_form() {
    let at = |t: ToneMap, x: f32| Display { exposure: 0.0, tone_map: t }.apply(grey(x)).x;
    // Reinhard 2002, L/(1 + L): 1 → 1/2, 3 → 3/4.
    close(at(ToneMap::Reinhard, 1.0), 0.5, 1e-7, "reinhard(1)");
    close(at(ToneMap::Reinhard, 3.0), 0.75, 1e-7, "reinhard(3)");
    // Narkowicz 2016: f(1) = (2.51 + 0.03) / (2.43 + 0.59 + 0.14) = 2.54 / 3.16.
    close(at(ToneMap::Aces, 1.0), 2.54 / 3.16, 1e-6, "aces(1)");
    // f(0.5) = 0.5 (1.255 + 0.03) / (0.5 (1.215 + 0.59) + 0.14) = 0.6425 / 1.0425 (away from 1,
    // where 2.43 x and 2.43 / x agree).
    close(at(ToneMap::Aces, 0.5), 0.6425 / 1.0425, 1e-6, "aces(0.5)");
    // f(x) → 2.51 / 2.43 > 1 at large x: clamped to 1.
    assert_eq!(at(ToneMap::Aces, 1e6), 1.0);
    // Khronos PBR Neutral on grey: 0.5 loses the 0.04 offset and is below 0.76, so 0.46;
    // 0.05 loses 0.05 − 6.25 · 0.05² = 0.034375; 10 → 1 − 0.24² / (9.96 + 0.24 − 0.76).
    close(at(ToneMap::Neutral, 0.5), 0.46, 1e-6, "neutral(0.5)");
    close(at(ToneMap::Neutral, 0.05), 0.05 - 0.034375, 1e-7, "neutral(0.05)");
    close(at(ToneMap::Neutral, 10.0), 1.0 - 0.0576 / 9.44, 1e-6, "neutral(10)");
    // Neutral keeps the hue below the knee: a colour moves by one offset on every channel.
    let c = Display { exposure: 0.0, tone_map: ToneMap::Neutral }.apply(Vec3::new(0.6, 0.3, 0.1));
    assert!((c - Vec3::new(0.56, 0.26, 0.06)).abs().max_element() < 1e-6, "{c}");
    // Neutral above the knee on a colour (on grey the desaturation mixes grey with grey):
    // (3, 1, 0.5) loses 0.04 → (2.96, 0.96, 0.46); the peak 2.96 compresses to
    // p' = 1 − 0.24² / (2.96 + 0.24 − 0.76) = 1 − 0.0576 / 2.44, the colour scales by p' / 2.96
    // and mixes towards p' white by g = 1 − 1 / (0.15 · (2.96 − p') + 1).
    let c = Display { exposure: 0.0, tone_map: ToneMap::Neutral }.apply(Vec3::new(3.0, 1.0, 0.5));
    let p = 1.0 - 0.0576 / 2.44;
    let g = 1.0 - 1.0 / (0.15 * (2.96 - p) + 1.0);
    let mixed = |x: f64| (x * p / 2.96 + (p - x * p / 2.96) * g) as f32;
    let expected = Vec3::new(mixed(2.96), mixed(0.96), mixed(0.46));
    assert!((c - expected).abs().max_element() < 1e-6, "neutral(3, 1, 0.5) = {c}, not {expected}");
    // AgX on 0.18 grey: the inset's rows sum to 1 (to 1e-4), so log₂ 0.18 = −2.4739 maps
    // to t = (−2.4739 + 12.47393) / 16.5 = 0.60606; the fit there, through the outset
    // (rows summing to 1) and the 2.2 power.
    let t: f64 = (0.18f64.log2() + 12.47393) / (4.026069 + 12.47393);
    let fit =
        15.5 * t.powi(6) - 40.14 * t.powi(5) + 31.96 * t.powi(4) - 6.868 * t.powi(3) + 0.4298 * t * t + 0.1191 * t
            - 0.00232;
    close(at(ToneMap::Agx, 0.18), fit.powf(2.2) as f32, 2e-4, "agx(0.18)");
    // Exposure: 2^EV before the operator.
    let d = Display { exposure: 1.0, tone_map: ToneMap::Reinhard };
    close(d.apply(grey(1.5)).x, 0.75, 1e-7, "reinhard(2 · 1.5)");
    let d = Display { exposure: -2.0, tone_map: ToneMap::None };
    assert_eq!(d.apply(grey(2.0)).x, 0.5);
    // The input is clamped to [0, MAX_DISPLAY_INPUT] before the operator: the largest
    // radiance at the largest exposure, 65504 · 2²⁰ = 68 685 922 304 (exact in f32).
    assert_eq!(MAX_DISPLAY_INPUT, 68_685_922_304.0);
    let d = Display { exposure: 0.0, tone_map: ToneMap::None };
    assert_eq!(d.apply(Vec3::new(1e30, -1.0, 0.5)), Vec3::new(68_685_922_304.0, 0.0, 0.5));
}

/// The names scene files and `--set` use, and the codes `shaders/display.wgsl` switches on,
/// as documented (in the order of `ToneMap::ALL`).
#[test]
fn tone_maps_have_their_documented_names_and_codes() {
    let documented = [
        (ToneMap::None, "none", 0),
        (ToneMap::Reinhard, "reinhard", 1),
        (ToneMap::Aces, "aces", 2),
        (ToneMap::Neutral, "neutral", 3),
        (ToneMap::Agx, "agx", 4),
    ];
    for (t, name, code) in documented {
        assert_eq!((t.name(), ToneMap::from_name(name), t.code()), (name, Some(t), code));
    }
    assert_eq!(ToneMap::ALL.map(|t| t.code()), [0, 1, 2, 3, 4]);
    assert_eq!((ToneMap::from_name("ACES"), ToneMap::from_name("")), (None, None));
}

/// f32's unit roundoff, 2⁻²⁴: the tolerances below count roundings in its units.
const U: f64 = 1.0 / 16_777_216.0;

/// Coloured linear Rec. 709 inputs: a saturated orange, a sky blue, a leaf green, a magenta, a
/// near-pure red (smallest channel ≈ 0: Neutral's toe branch) and a pale bright yellow.
const COLOURS: [[f32; 3]; 6] =
    [[1.0, 0.35, 0.05], [0.1, 0.3, 0.9], [0.2, 0.8, 0.1], [0.7, 0.05, 0.6], [1.0, 0.002, 0.0], [0.9, 0.85, 0.6]];
/// Exposures taking each colour through every operator's toe, middle and shoulder (whole EVs:
/// the factor `2^EV` is exact in f32, so the reference sees the very input shade does).
const EXPOSURES: [f64; 6] = [-3.0, -1.0, 0.0, 1.0, 3.0, 6.0];

/// Every colour at every exposure through `tone` (shade, f32) against `published` (f64, on
/// the same exposed input); `tolerance` is given the exposed input. Returns the worst error.
fn check_against_published(tone: ToneMap, published: fn([f64; 3]) -> [f64; 3], tolerance: fn([f64; 3]) -> f64) -> f64 {
    let mut worst = 0.0f64;
    for c in COLOURS {
        for ev in EXPOSURES {
            let shown = Display { exposure: ev, tone_map: tone }.apply(Vec3::from_array(c));
            let x = c.map(|v| v as f64 * ev.exp2());
            let (want, tol) = (published(x), tolerance(x));
            for i in 0..3 {
                let err = (shown[i] as f64 - want[i]).abs();
                assert!(
                    err <= tol,
                    "{tone:?}, EV {ev}, {c:?}: channel {i} {} vs published {} ({err:.2e} > {tol:.2e})",
                    shown[i],
                    want[i]
                );
                worst = worst.max(err);
            }
        }
    }
    worst
}

/// Reinhard, Stark, Shirley & Ferwerda 2002, "Photographic Tone Reproduction for Digital
/// Images", eq. 3 (the simple global operator `L / (1 + L)`), per channel.
fn reinhard_published(x: [f64; 3]) -> [f64; 3] {
    x.map(|v| v / (1.0 + v))
}

/// K. Narkowicz 2016, "ACES Filmic Tone Mapping Curve" (knarkowicz.wordpress.com/2016/01/06/
/// aces-filmic-tone-mapping-curve): `saturate(x (a x + b) / (x (c x + d) + e))` per channel,
/// a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14. (His data was pre-exposed so that 1 maps
/// to ~0.8; the post's "multiply by 0.6" recovers the original ACES curve: shade, like most
/// users, takes the fit as published.)
fn aces_published(x: [f64; 3]) -> [f64; 3] {
    let (a, b, c, d, e) = (2.51, 0.03, 2.43, 0.59, 0.14);
    x.map(|x| ((x * (a * x + b)) / (x * (c * x + d) + e)).clamp(0.0, 1.0))
}

/// Khronos PBR Neutral, the reference GLSL of KhronosGroup/ToneMapping
/// (PBR_Neutral/pbrNeutral.glsl, 2024), line by line.
fn neutral_published(color: [f64; 3]) -> [f64; 3] {
    let start_compression = 0.8 - 0.04;
    let desaturation = 0.15;
    let x = color[0].min(color[1].min(color[2]));
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let color = color.map(|c| c - offset);
    let peak = color[0].max(color[1].max(color[2]));
    if peak < start_compression {
        return color;
    }
    let d = 1.0 - start_compression;
    let new_peak = 1.0 - d * d / (peak + d - start_compression);
    let color = color.map(|c| c * (new_peak / peak));
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    color.map(|c| c * (1.0 - g) + new_peak * g) // GLSL mix(color, newPeak, g)
}

/// B. Wrensch 2023, "Minimal AgX Implementation" (iolite-engine.com/blog_posts/
/// minimal_agx_implementation), after T. Sobotka's AgX: `agx_mat` as written in the GLSL
/// `mat3(...)` constructor, i.e. column by column.
#[allow(clippy::excessive_precision)]
const WRENSCH_INSET: [f64; 9] = [
    0.842479062253094,
    0.0423282422610123,
    0.0423756549057051,
    0.0784335999999992,
    0.878468636469772,
    0.0784336,
    0.0792237451477643,
    0.0791661274605434,
    0.879142973793104,
];
/// Wrensch's `agx_mat_inv`, column by column.
#[allow(clippy::excessive_precision)]
const WRENSCH_OUTSET: [f64; 9] = [
    1.19687900512017,
    -0.0528968517574562,
    -0.0529716355144438,
    -0.0980208811401368,
    1.15190312990417,
    -0.0980434501171241,
    -0.0990297440797205,
    -0.0989611768448433,
    1.15107367264116,
];
/// Wrensch's `min_ev`, `max_ev`.
const WRENSCH_EV: (f64, f64) = (-12.47393, 4.026069);
/// Wrensch's `agxDefaultContrastApprox` coefficients of x⁰ … x⁶ (mean error² 3.67 · 10⁻⁶
/// against AgX's sigmoid).
const WRENSCH_CURVE: [f64; 7] = [-0.00232, 0.1191, 0.4298, -6.868, 31.96, -40.14, 15.5];

/// `m v` for `m` given column by column.
fn mul_columns(m: &[f64; 9], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i] * v[0] + m[3 + i] * v[1] + m[6 + i] * v[2])
}

/// AgX's log₂ window: `t = (clamp(log₂(inset · c), min_ev, max_ev) − min_ev) / (max_ev − min_ev)`.
fn agx_window(c: [f64; 3]) -> [f64; 3] {
    let (lo, hi) = WRENSCH_EV;
    mul_columns(&WRENSCH_INSET, c).map(|v| (v.log2().clamp(lo, hi) - lo) / (hi - lo))
}

/// Wrensch's `agx` then `agxEotf`: window, contrast fit (his x², x⁴ form), outset, then
/// `pow(·, 2.2)` back to linear display light. The `max(·, 0)` first is shade's guard where
/// GLSL's `pow` of a negative is undefined (only the fit's −0.00232 toe, near black).
fn agx_published(c: [f64; 3]) -> [f64; 3] {
    let curve = |x: f64| {
        let (x2, x4) = (x * x, x * x * x * x);
        15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232
    };
    mul_columns(&WRENSCH_OUTSET, agx_window(c).map(curve)).map(|y| y.max(0.0).powf(2.2))
}

/// The rounding bound of shade's f32 AgX at input `c`. Horner's rule on the sixth-order fit
/// errs by at most 12 U · Σ|c_k| t^k (Higham, "Accuracy and Stability of Numerical
/// Algorithms", §5.1), plus U · Σ|c_k| t^k for the coefficients' own rounding; the window's t
/// is off by a few U (log₂ of an f32 matrix product, 16.5 EV wide), times the fit's slope
/// (< 3); the outset's rows sum to at most 1.35 in absolute value, and `y^2.2` multiplies an
/// error by at most 2.2 on [0, 1]. At the shoulder (t = 1, Σ|c_k| = 95.4) this is 2.2 · 10⁻⁴,
/// in the middle (t ≈ 0.6, Σ|c_k| t^k ≈ 9.7) 2.4 · 10⁻⁵.
fn agx_tolerance(c: [f64; 3]) -> f64 {
    let magnitude = |t: f64| WRENSCH_CURVE.iter().rev().fold(0.0, |acc, k| acc * t + k.abs());
    let worst = agx_window(c).map(magnitude).into_iter().fold(0.0, f64::max);
    2.2 * 1.35 * (13.0 * worst + 9.0) * U
}

/// Reinhard on colours at EV −3 … 6 against the paper's operator: one add and one divide
/// on f32, each correctly rounded, so at most 2 U relative of a value below 1 (4 U allowed).
#[test]
fn reinhard_on_colours_matches_the_paper() {
    let worst = check_against_published(ToneMap::Reinhard, reinhard_published, |_| 4.0 * U);
    println!("reinhard: worst {worst:.2e}");
}

/// ACES (Narkowicz's fit) on colours against his published HLSL: three roundings in the
/// numerator and four in the denominator (no cancellation: every term is ≥ 0), one divide,
/// and the five constants' own f32 rounding: ≤ 13 U relative of a ratio ≤ 1.033 (16 U allowed).
#[test]
fn aces_on_colours_matches_narkowicz() {
    let worst = check_against_published(ToneMap::Aces, aces_published, |_| 16.0 * U);
    println!("aces: worst {worst:.2e}");
}

/// Khronos PBR Neutral on colours against the reference GLSL: both offset branches (smallest
/// channel under and over 0.08), below the 0.76 knee (hue kept, only the offset taken) and
/// far above it (peak compressed, desaturated towards white). About twenty f32 roundings, none
/// cancelling beyond the offset's (≤ 0.04) own, on values the compression scales back below
/// 1; 0.76 itself is 10⁻⁸ off in f32: 32 U allowed.
#[test]
fn neutral_on_colours_matches_the_khronos_reference() {
    let worst = check_against_published(ToneMap::Neutral, neutral_published, |_| 32.0 * U);
    println!("neutral: worst {worst:.2e}");
    // The colours do go through both sides of the knee and both offsets.
    let peaks: Vec<f64> =
        COLOURS.iter().flat_map(|c| EXPOSURES.map(|ev| c[0].max(c[1]).max(c[2]) as f64 * ev.exp2())).collect();
    assert!(peaks.iter().any(|&p| p < 0.5) && peaks.iter().any(|&p| p > 2.0));
}

/// AgX on colours against Wrensch's published matrices and fit: not hue-preserving, so
/// unlike the grey check it sees every matrix entry and their orientation (columns, as GLSL
/// builds them). Tolerance: the rounding bound of [`agx_tolerance`] at each input.
#[test]
fn agx_on_colours_matches_wrenschs_minimal_agx() {
    let worst = check_against_published(ToneMap::Agx, agx_published, agx_tolerance);
    println!("agx: worst {worst:.2e}");
}

/// shade's AgX constants are Wrensch's published digits rounded to f32, and his outset is
/// the inset's inverse (to the 15 digits published: 10⁻¹³).
#[test]
fn agx_constants_are_the_published_ones() {
    for i in 0..9 {
        assert_eq!(display::AGX_INSET[i], WRENSCH_INSET[i] as f32, "inset entry {i}");
        assert_eq!(display::AGX_OUTSET[i], WRENSCH_OUTSET[i] as f32, "outset entry {i}");
    }
    assert_eq!(display::AGX_CURVE, WRENSCH_CURVE.map(|c| c as f32));
    assert_eq!((display::AGX_MIN_EV, display::AGX_MAX_EV), (WRENSCH_EV.0 as f32, WRENSCH_EV.1 as f32));
    for j in 0..3 {
        let column = [0, 1, 2].map(|i| WRENSCH_INSET[3 * j + i]);
        let back = mul_columns(&WRENSCH_OUTSET, column);
        for (i, v) in back.iter().enumerate() {
            let identity = if i == j { 1.0 } else { 0.0 };
            assert!((v - identity).abs() < 1e-13, "outset · inset [{i}][{j}] = {v}");
        }
    }
}

#[test]
fn operators_are_finite_monotone_and_continuous_on_the_hard_cases() {
    for t in ToneMap::ALL {
        let show = |ev: f64, x: f32| Display { exposure: ev, tone_map: t }.apply(grey(x));
        // Black stays black (AgX's toe of −0.00232 is clamped).
        assert!(show(0.0, 0.0).max_element().abs() < 1e-6, "{t:?}(0) = {}", show(0.0, 0.0));
        // The largest radiance at both exposure limits, and the smallest positive value.
        for ev in [-MAX_EXPOSURE_EV, 0.0, MAX_EXPOSURE_EV] {
            for x in [0.0, f32::MIN_POSITIVE, 1e-30, 1.0, 65504.0] {
                let y = show(ev, x);
                assert!(y.is_finite(), "{t:?} at EV {ev}, {x}: {y}");
                if t != ToneMap::None {
                    assert!(y.min_element() >= 0.0 && y.max_element() <= 1.01, "{t:?} at EV {ev}, {x}: {y}");
                }
            }
        }
        // Non-decreasing along a grey ramp from 1e-6 to the largest input, and continuous:
        // a 0.1 % step in the input moves the output by at most 0.2 % of the range.
        let mut x = 1e-6f32;
        let mut last = show(0.0, x).x;
        while x < MAX_DISPLAY_INPUT {
            let next = x * 1.001;
            let y = show(0.0, next).x;
            assert!(y >= last - 1e-7, "{t:?} decreases at {x}: {last} → {y}");
            if t != ToneMap::None {
                assert!(y - last <= 2e-3, "{t:?} jumps at {x}: {last} → {y}");
            }
            (x, last) = (next, y);
        }
    }
    // Negative and NaN inputs (never in a frame) still give black, not NaN.
    let d = Display { exposure: 0.0, tone_map: ToneMap::Aces };
    assert_eq!(d.apply(Vec3::new(-1.0, f32::NAN, 0.0)), Vec3::ZERO);
}

#[test]
fn the_identity_leaves_8_bit_images_bit_identical() {
    let pixels = vec![[0.0, 0.001, 0.5, 1.0], [1.0, 2.0, 65504.0, 1.0], [-0.5, 0.0031308, 0.2, 0.0]];
    let frame = Frame { width: 3, height: 1, pixels };
    assert_eq!(frame.to_srgb8_displayed(&Display::default()), frame.to_srgb8());
    assert!(Display::default().is_identity());
    assert!(Scene::default_scene().output.display().is_identity());
    let tone = Display { exposure: 0.0, tone_map: ToneMap::Reinhard };
    assert_ne!(frame.to_srgb8_displayed(&tone), frame.to_srgb8());
}

/// Inputs for the WGSL twins: grey ramps, colours and the hard cases, each with every
/// operator at several exposures.
fn parity_rows() -> Vec<[f32; 4]> {
    let mut colours: Vec<Vec3> = vec![Vec3::ZERO, grey(65504.0), Vec3::new(65504.0, 0.0, 1e-6)];
    // Past the input's clamp on both sides (never in a frame, but the transform's contract):
    // negative light and values beyond MAX_DISPLAY_INPUT, up to overflow under exposure.
    colours.extend([Vec3::new(-1.0, -0.5, 0.25), Vec3::new(1e30, 3e38, 0.5)]);
    colours.extend((0..60).map(|k| grey(1e-4 * 1.25f32.powi(k))));
    let mut rng = common::Rng::new(0x2545_F491_4F6C_DD1D);
    colours.extend((0..200).map(|_| Vec3::new(rng.unit_f32(), rng.unit_f32(), rng.unit_f32()) * 8.0));
    let mut rows = Vec::new();
    for c in colours {
        for t in ToneMap::ALL {
            for ev in [-4.0f32, 0.0, 2.5] {
                // Input colour, and the exposure factor with the operator's code in one lane.
                rows.push([c.x, c.y, c.z, ev.exp2()]);
                rows.push([f32::from_bits(t.code()), 0.0, 0.0, 0.0]);
            }
        }
    }
    rows
}

const PARITY_MAIN: &str = r#"
@group(0) @binding(0) var<storage, read> inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> outputs: array<vec4<f32>>;

@compute @workgroup_size(64)
fn display_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 2u * i + 1u >= arrayLength(&inputs) {
        return;
    }
    let c = inputs[2u * i];
    let op = bitcast<u32>(inputs[2u * i + 1u].x);
    outputs[i] = vec4<f32>(display_transform(c.rgb, c.w, op), 0.0);
}
"#;

#[test]
fn wgsl_display_transform_matches_rust() {
    let rows = parity_rows();
    let n = rows.len() / 2;
    let source = [shade::shader::display_source().as_str(), PARITY_MAIN].join("\n");
    shade::shader::validate("display parity", &source).expect("the parity harness validates");
    let bytes = common::run_compute(&source, "display_main", bytemuck::cast_slice(&rows), n, n * 16);
    let gpu: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
    // Bounds: a few ulps of a value ≤ 1 (or of the value, for 'none'); AgX evaluates a
    // sixth-order polynomial whose terms cancel (Σ|c_k| = 95.4 on [0, 1]): its rounding,
    // 95.4 · 2⁻²³ (GPU and CPU may fuse differently), grows 2.2× through the power.
    let agx_bound = 2.2 * display::AGX_CURVE.iter().map(|c| c.abs()).sum::<f32>() * 2f32.powi(-23);
    let mut worst = [(0.0f32, String::new()), (0.0f32, String::new())];
    for (i, out) in gpu.iter().enumerate() {
        let (c, op) = (rows[2 * i], rows[2 * i + 1][0].to_bits());
        let rust = display::display_transform(Vec3::new(c[0], c[1], c[2]), c[3], op);
        let gpu = Vec3::new(out[0], out[1], out[2]);
        let err = ((gpu - rust).abs() / rust.abs().max(Vec3::ONE)).max_element();
        let slot = &mut worst[usize::from(op == ToneMap::Agx.code())];
        if err > slot.0 || err.is_nan() {
            *slot = (err, format!("op {op}, input {c:?}: GPU {gpu}, Rust {rust}"));
        }
    }
    println!("display parity: worst {:.2e} ({}); AgX {:.2e} ({})", worst[0].0, worst[0].1, worst[1].0, worst[1].1);
    assert!(worst[0].0 <= 5e-7, "display parity: {:.2e} at {}", worst[0].0, worst[0].1);
    assert!(worst[1].0 <= agx_bound, "AgX parity: {:.2e} > {agx_bound:.2e} at {}", worst[1].0, worst[1].1);
}
