//! Error models: the error one object's pixels are predicted to have, in 8-bit steps of the
//! final image, for one configuration (tessellation and shading frequency).
//!
//! **What is predicted.** The largest channel's unquantised difference from the analytic
//! ray-caster at the object's 99th-percentile pixel, away from silhouettes. The model is
//! the worst case of a closed-form error over the surface, scaled by one constant per shading
//! frequency fitted on the accuracy study ([`CALIBRATION`]).
//!
//! **The maths.** A mesh of `N` segments spans `h = 2π/N` radians of its surface per facet
//! (a sphere's rings span `π/rings`, a torus's tube `2π/rings`: `h` is the larger). Its facets
//! are chords, `s = r h²/8` inside the surface (the sagitta), so a pixel sees a point of the
//! chord whose radial direction is off the true hit's by `δ_g = (h²/8) tan θ_v`, `θ_v` the view
//! angle: at the pixels 1.5 px from a silhouette of a sphere `R` pixels in radius,
//! `tan θ_v ≈ √(R/3)`. Per shading frequency, the normal (or the value) then errs by
//!
//! - **per-pixel Phong** (interpolated normals): `δ = (h²/8)(1 + √(R/3))` — second order in
//!   `1/N` (interpolating unit normals across a facet errs by `h²/8` too);
//! - **Gouraud**: the same `δ_g`, plus the interpolation of the value across a facet, whose
//!   error is `h²/8` times the value's second derivative: `D` for the diffuse term and
//!   `S α (2h)²/8` for the lobe, capped at the whole lobe `S` once the facet is wider than the
//!   highlight (`≈ 1/√α`): there Gouraud misses the highlight;
//! - **flat**: `δ = 0.6 h + δ_g` (the facet normal is off by up to half a facet's diagonal:
//!   first order);
//! - **ray-cast** spheres: exact (the floor [`FLOOR_STEPS`] only).
//!
//! A normal off by `δ` moves the diffuse term `D cos θ` by `D δ sin θ`, and the Phong lobe
//! `S cos^α ψ` by `2 δ S α cos^{α−1}ψ sin ψ` (the reflected ray turns by `2δ`; Blinn-Phong's
//! half vector by `δ`, counted as Phong's), where `D = Σ R_d L` and `S = Σ R_s L` over the
//! lights at the object's nearest point (falloff `1/d²`, cones and windows ≤ 1). The value
//! error becomes steps through the sRGB curve at the value it sits on: `255 (srgb(v + Δ) −
//! srgb(v))` with `v` the ambient and emitted floor plus the term, maximised over `θ` and `ψ`.

use crate::output::linear_to_srgb;
use crate::scene::Shading;

/// The error of a perfect configuration: f32 shading, vertex snapping to 1/256 pixel and
/// the rasteriser's interpolation, in steps (measured: ray-cast spheres and planes against
/// the f64 ray-caster stay under it at the 99th percentile).
pub const FLOOR_STEPS: f64 = 0.02;

/// Measured p99 over predicted worst case, per shading frequency (flat, Gouraud, Phong),
/// the largest ratio over the calibration scenes of `shade bench budget --calibrate` (the
/// accuracy study's grid on seeded scenes kept apart from the proof's) times a margin of 1.25.
pub const CALIBRATION: [f64; 3] = [0.34, 0.26, 0.24];

/// The pixels left to the 99th percentile: the worst 1 % of an object's pixels may lie in its
/// highlight's core, along its terminator and on discontinuities ([`BAND_LIMIT`]), 0.3 % each
/// (0.1 % kept for the rest). A pixel's `ψ` (between `v` and `r`) is under `Ψ` where its normal
/// is within `Ψ/2` of the half vector: a cap whose projection is `≈ (Ψ/2)²` of the object's
/// disc, so `ψ < Ψ = 2√0.003` is 0.3 % of the pixels and the lobe is sampled from there.
pub const HIGHLIGHT_PSI: f64 = 0.109_544_5;

/// `n·l < c` is a band of angular width `c` along the terminator, at most `2c/π` of the
/// disc (seen face-on): `c = 0.3 % · π/2` and the diffuse term is sampled from there.
pub const TERMINATOR_COS: f64 = 0.004_712_4;

/// The light an object receives, per channel at its brightest, in linear radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exposure {
    /// `Σ R_d L` over the lights (the diffuse term at `n·l = 1`).
    pub diffuse: f64,
    /// `Σ R_s L` over the lights (the lobe's peak).
    pub specular: f64,
    /// The value everywhere: `R_a L_a` + emission.
    pub base: f64,
    /// The material's shininess `α`.
    pub shininess: f64,
    /// The largest step in the shading across the surface, linear: the lobe cut off where
    /// `n·l` turns negative (`S max(−v·l, 0)^α` along the terminator, where `r = −l`) and a
    /// spot cone's hard edge (`L cos^e(cutoff) (R_d + R_s)`).
    pub jump: f64,
}

/// The share of an object's pixels a discontinuity may sweep before it reaches their 99th
/// percentile: 0.3 % of the 1 % the percentile leaves out (see [`HIGHLIGHT_PSI`]).
pub const BAND_LIMIT: f64 = 0.003;

/// The share of an object's pixels on the wrong side of a discontinuity (terminator, cone
/// edge): the edge moves by the angle the shading errs by — `δ` for per-pixel shading, a
/// whole facet `h` for Gouraud (the gate is per vertex, interpolated across a facet) and
/// flat (the facet normal decides) — and sweeps `δ R` pixels of an edge `≈ π R` long, of
/// `π R²`: a share `δ`, whatever the size.
pub fn band(shading: Shading, h: f64, radius_px: f64) -> f64 {
    match shading {
        Shading::Raycast => 0.0,
        Shading::Phong => h * h / 8.0 * (1.0 + (radius_px.max(1.0) / 3.0).sqrt()),
        Shading::Flat | Shading::Gouraud => h,
    }
}

/// The facet angle `h` of a shape tessellated with `segments` around and `rings` across;
/// `sphere` says whether rings span `π` (a sphere) or `2π` (a torus's tube).
pub fn facet_angle(segments: u32, rings: u32, sphere: bool) -> f64 {
    let across = if sphere { std::f64::consts::PI } else { std::f64::consts::TAU };
    (std::f64::consts::TAU / segments.max(1) as f64).max(across / rings.max(1) as f64)
}

/// `255 (srgb(v + Δ) − srgb(v))`, both clamped to `[0, 1]`: a linear error `Δ` at value `v`, in steps.
pub fn steps(v: f64, delta: f64) -> f64 {
    let enc = |x: f64| linear_to_srgb(x.clamp(0.0, 1.0));
    255.0 * (enc(v + delta.abs()) - enc(v)).abs()
}

/// The worst case over `θ` of a diffuse error: `D δ sin θ` (plus `D c cos θ`, the Gouraud
/// interpolation term) at the value `base + D cos θ`.
fn diffuse_worst(e: &Exposure, delta: f64, curvature: f64) -> f64 {
    (0..=64)
        .map(|k| {
            let c = TERMINATOR_COS + (1.0 - TERMINATOR_COS) * k as f64 / 64.0;
            let s = (1.0 - c * c).sqrt();
            steps(e.base + e.diffuse * c, e.diffuse * (delta * s + curvature * c))
        })
        .fold(0.0, f64::max)
}

/// The worst case over `ψ` of the lobe's error for a normal off by `δ`:
/// `2 δ S α cos^{α−1}ψ sin ψ` at the value `base + S cos^α ψ`.
fn lobe_worst(e: &Exposure, delta: f64) -> f64 {
    let alpha = e.shininess.max(0.0);
    // ψ is sampled over [ψ_min, max(4/√α, 2ψ_min)] (past 4/√α the lobe is e^{-8} of its peak).
    let width = (4.0 / alpha.max(1e-6).sqrt()).clamp(2.0 * HIGHLIGHT_PSI, std::f64::consts::FRAC_PI_2);
    (0..=128)
        .map(|k| {
            let psi = HIGHLIGHT_PSI + (width - HIGHLIGHT_PSI) * k as f64 / 128.0;
            let lobe = psi.cos().max(0.0).powf(alpha);
            let slope = alpha * psi.cos().max(0.0).powf((alpha - 1.0).max(0.0)) * psi.sin();
            // The lobe's change is at most what is on either side of it: the peak and 0.
            let change = (2.0 * delta * e.specular * slope).min(e.specular);
            steps(e.base + e.specular * lobe, change)
        })
        .fold(0.0, f64::max)
}

/// The predicted error, in steps, of a mesh with facet angle `h` drawn `R` pixels in radius
/// with `shading` (ray-cast: the floor). The model of the module's table, before calibration.
pub fn raw_error(e: &Exposure, shading: Shading, h: f64, radius_px: f64) -> f64 {
    let graze = h * h / 8.0 * (radius_px.max(1.0) / 3.0).sqrt();
    match shading {
        Shading::Raycast => 0.0,
        Shading::Phong => {
            let delta = h * h / 8.0 + graze;
            diffuse_worst(e, delta, 0.0).max(lobe_worst(e, delta))
        }
        Shading::Flat => {
            let delta = 0.6 * h + graze;
            diffuse_worst(e, delta, 0.0).max(lobe_worst(e, delta))
        }
        Shading::Gouraud => {
            // The lobe interpolated across a facet: S α (2h)²/8, the whole lobe once h ≥ 1/√α.
            let missed = (e.shininess * h * h / 2.0).min(1.0);
            let lobe = steps(e.base, e.specular * missed).max(lobe_worst(e, graze));
            diffuse_worst(e, graze, h * h / 8.0).max(lobe)
        }
    }
}

/// The calibrated prediction: `CALIBRATION[shading] × raw + FLOOR_STEPS`, and at least the
/// discontinuity's step (doubled: the step is estimated from the object's centre, and a
/// non-convex torus sees it from more sides) where it sweeps more than [`BAND_LIMIT`] of the pixels.
pub fn predicted(e: &Exposure, shading: Shading, h: f64, radius_px: f64) -> f64 {
    let jump = if band(shading, h, radius_px) > BAND_LIMIT { steps(e.base, 2.0 * e.jump) } else { 0.0 };
    (scale(shading) * raw_error(e, shading, h, radius_px) + FLOOR_STEPS).max(jump)
}

/// The calibration constant of `shading` ([`CALIBRATION`]; ray-cast: 0).
fn scale(shading: Shading) -> f64 {
    match shading {
        Shading::Flat => CALIBRATION[0],
        Shading::Gouraud => CALIBRATION[1],
        Shading::Phong => CALIBRATION[2],
        Shading::Raycast => 0.0,
    }
}

/// The floor of f16 reflectance, in steps: its ~3·10⁻³ relative error through the sRGB
/// curve, whose `v · srgb'(v)` is at most `1.055/2.4 ≈ 0.44` (at `v = 1`).
pub const HALF_FLOOR_STEPS: f64 = 255.0 * 0.44 * 3e-3;
