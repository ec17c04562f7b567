//! The display transform: exposure and tone mapping, applied where a frame is encoded
//! for a screen (8-bit image files and the viewer's present pass), after all lighting and
//! before the sRGB encode. EXR files stay linear, before it; comparisons with references
//! stay in linear light. Mirrored function by function in `shaders/display.wgsl`, whose
//! constants are generated from this file ([`wgsl_constants`]).
//!
//! `display(c) = T(clamp(2^EV · c, 0, MAX_DISPLAY_INPUT))` per pixel, `T` one of:
//! - `none`: the identity; the encode then clamps to `[0, 1]` (shade's display until now);
//! - `reinhard`: `x / (1 + x)` per channel (Reinhard et al. 2002, "Photographic Tone
//!   Reproduction for Digital Images", the simple global operator; three.js's Reinhard);
//! - `aces`: `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)`, clamped to `[0, 1]`
//!   (K. Narkowicz 2016, "ACES Filmic Tone Mapping Curve": a fit of the ACES RRT + ODT);
//! - `neutral`: Khronos PBR Neutral (Khronos 3D Commerce, 2024), hue-preserving: below a
//!   peak of 0.76 the colour passes through (minus a small toe offset), above it the peak is
//!   compressed towards 1 and the colour desaturated towards white;
//! - `agx`: Troy Sobotka's AgX with Benjamin Wrensch's polynomial fit ("Minimal AgX",
//!   2023): an inset matrix, log₂ encoding over [−12.47, 4.03] EV, a sixth-order
//!   sigmoid, the outset matrix, and `x^2.2` back to linear display light.
//!
//! Every operator maps 0 to 0 (AgX to within its fit's −0.00232 toe, clamped to 0), is
//! finite for every input the frame can hold (radiance is capped at
//! [`MAX_RADIANCE`](crate::lighting::constants::MAX_RADIANCE) and the exposure at
//! ±[`MAX_EXPOSURE_EV`]), continuous, and non-decreasing along a grey ramp.

use glam::{Mat3, Vec3};

/// The exposure range accepted, in EV (a factor `2^EV`).
pub const MAX_EXPOSURE_EV: f64 = 20.0;
/// The largest value the operators are given: `MAX_RADIANCE · 2^MAX_EXPOSURE_EV`.
pub const MAX_DISPLAY_INPUT: f32 = 65504.0 * 1048576.0;
/// AgX's log₂ window, in EV around 1.
pub const AGX_MIN_EV: f32 = -12.47393;
/// AgX's log₂ window, in EV around 1.
pub const AGX_MAX_EV: f32 = 4.026069;
/// AgX's sigmoid fit, coefficients of x⁰ … x⁶.
pub const AGX_CURVE: [f32; 7] = [-0.00232, 0.1191, 0.4298, -6.868, 31.96, -40.14, 15.5];
/// AgX's inset matrix, column by column (digits as published, past f32's precision).
#[allow(clippy::excessive_precision)]
pub const AGX_INSET: [f32; 9] = [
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
/// AgX's outset matrix (the inverse of the inset), column by column.
#[allow(clippy::excessive_precision)]
pub const AGX_OUTSET: [f32; 9] = [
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
/// Khronos PBR Neutral: where compression starts (0.8 − the 0.04 toe offset).
pub const NEUTRAL_START: f32 = 0.76;
/// Khronos PBR Neutral: how much a compressed colour is desaturated.
pub const NEUTRAL_DESATURATION: f32 = 0.15;

/// A tone-mapping operator (see the module's formulas).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ToneMap {
    /// The identity: the encode clamps.
    #[default]
    None,
    /// `x / (1 + x)`.
    Reinhard,
    /// Narkowicz's ACES fit.
    Aces,
    /// Khronos PBR Neutral.
    Neutral,
    /// AgX (minimal fit).
    Agx,
}

impl ToneMap {
    /// Every operator, in the order of their codes.
    pub const ALL: [ToneMap; 5] = [Self::None, Self::Reinhard, Self::Aces, Self::Neutral, Self::Agx];

    /// The name scene files and `--set` use.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Reinhard => "reinhard",
            Self::Aces => "aces",
            Self::Neutral => "neutral",
            Self::Agx => "agx",
        }
    }

    /// The operator named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The code `shaders/display.wgsl` switches on.
    pub fn code(self) -> u32 {
        self as u32
    }
}

/// How a frame is shown: exposure, then a tone map.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Display {
    /// Exposure in EV: linear values are multiplied by `2^exposure`.
    pub exposure: f64,
    /// The operator.
    pub tone_map: ToneMap,
}

impl Display {
    /// Whether the transform changes nothing (exposure 0, no tone map): the encode is then
    /// exactly the clamp-and-encode it always was.
    pub fn is_identity(&self) -> bool {
        self.exposure == 0.0 && self.tone_map == ToneMap::None
    }

    /// The exposure factor `2^EV`.
    pub fn scale(&self) -> f32 {
        self.exposure.exp2() as f32
    }

    /// The displayed linear value of `c`.
    pub fn apply(&self, c: Vec3) -> Vec3 {
        display_transform(c, self.scale(), self.tone_map.code())
    }
}

/// `T(clamp(scale · c, 0, MAX_DISPLAY_INPUT))` with `T` the operator of code `op`.
pub fn display_transform(c: Vec3, scale: f32, op: u32) -> Vec3 {
    let x = (c * scale).max(Vec3::ZERO).min(Vec3::splat(MAX_DISPLAY_INPUT));
    match op {
        1 => tone_reinhard(x),
        2 => tone_aces(x),
        3 => tone_neutral(x),
        4 => tone_agx(x),
        _ => x,
    }
}

/// Reinhard: `x / (1 + x)` per channel, for `x ≥ 0`.
pub fn tone_reinhard(x: Vec3) -> Vec3 {
    x / (Vec3::ONE + x)
}

/// Narkowicz's ACES fit `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)`, clamped to
/// `[0, 1]`; increasing for `x ≥ 0` (the numerator of its derivative is
/// `1.408 x² + 0.7028 x + 0.0042`).
pub fn tone_aces(x: Vec3) -> Vec3 {
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(Vec3::ZERO, Vec3::ONE)
}

/// Khronos PBR Neutral: subtract the toe offset (`m − 6.25 m²` for a smallest channel
/// `m < 0.08`, else 0.04); where the largest channel `p` exceeds 0.76 scale the colour to
/// the compressed peak `p' = 1 − d² / (p + d − 0.76)`, `d = 0.24`, and mix it towards
/// `p'` white by `g = 1 − 1 / (0.15 (p − p') + 1)`.
pub fn tone_neutral(c: Vec3) -> Vec3 {
    let m = c.min_element();
    let offset = if m < 0.08 { m - 6.25 * m * m } else { 0.04 };
    let c = c - offset;
    let peak = c.max_element();
    if peak < NEUTRAL_START {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    let c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak) + 1.0);
    c.lerp(Vec3::splat(new_peak), g)
}

/// AgX's sigmoid fit at `x ∈ [0, 1]` (Horner form of [`AGX_CURVE`]).
pub fn agx_curve(x: Vec3) -> Vec3 {
    let mut y = Vec3::splat(AGX_CURVE[6]);
    for k in (0..6).rev() {
        y = y * x + AGX_CURVE[k];
    }
    y
}

/// AgX: `v = INSET · c`, `t = (clamp(log₂ max(v, 10⁻¹⁰), MIN, MAX) − MIN) / (MAX − MIN)`,
/// `y = OUTSET · curve(t)`, shown as `max(y, 0)^2.2` (the fit's display encoding undone,
/// so the sRGB encode that follows applies as for the other operators).
pub fn tone_agx(c: Vec3) -> Vec3 {
    let inset = Mat3::from_cols_array(&AGX_INSET);
    let outset = Mat3::from_cols_array(&AGX_OUTSET);
    let v = inset * c;
    let log = |x: f32| x.max(1e-10).log2().clamp(AGX_MIN_EV, AGX_MAX_EV);
    let t = (Vec3::new(log(v.x), log(v.y), log(v.z)) - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
    let y = (outset * agx_curve(t)).max(Vec3::ZERO);
    Vec3::new(y.x.powf(2.2), y.y.powf(2.2), y.z.powf(2.2))
}

/// The WGSL `const` declarations `shaders/display.wgsl` reads, generated from the
/// constants above.
pub fn wgsl_constants() -> String {
    let floats = |v: &[f32]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
    let mut out = String::from("// Generated from src/output/display.rs: do not edit.\n");
    out += &format!("const MAX_DISPLAY_INPUT: f32 = {MAX_DISPLAY_INPUT:e};\n");
    out += &format!("const AGX_MIN_EV: f32 = {AGX_MIN_EV:?};\nconst AGX_MAX_EV: f32 = {AGX_MAX_EV:?};\n");
    out += &format!("const AGX_CURVE: array<f32, 7> = array<f32, 7>({});\n", floats(&AGX_CURVE));
    out += &format!("const AGX_INSET: mat3x3<f32> = mat3x3<f32>({});\n", floats(&AGX_INSET));
    out += &format!("const AGX_OUTSET: mat3x3<f32> = mat3x3<f32>({});\n", floats(&AGX_OUTSET));
    out += &format!("const NEUTRAL_START: f32 = {NEUTRAL_START:?};\n");
    out += &format!("const NEUTRAL_DESATURATION: f32 = {NEUTRAL_DESATURATION:?};\n");
    for t in ToneMap::ALL {
        out += &format!("const TONE_{}: u32 = {}u;\n", t.name().to_uppercase(), t.code());
    }
    out
}
