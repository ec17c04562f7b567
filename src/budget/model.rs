//! Error models: the error one object's pixels are predicted to have, in 8-bit steps of the
//! final image, for one configuration (tessellation and shading frequency).
//!
//! **What is predicted.** The largest channel's unquantised difference from the analytic
//! ray-caster at the object's `(1 − spare)` quantile pixel, away from silhouettes
//! ([`Exposure::spare`]: the share of its pixels the frame's 99th percentile lets the object
//! leave out). The model evaluates the error at samples of the visible surface and takes that
//! quantile, so a highlight's core, a terminator or a cone edge counts only where it covers
//! more than the spare share, by as much as it covers.
//!
//! **The samples.** A sphere seen from `v` shows its normals uniformly over the projected disc:
//! the point `(x, y)` of the unit disc has the normal `x t₁ + y t₂ + √(1 − x² − y²) v`. The
//! samples are the centres of a [`GRID`]² grid over the disc, up to 1.5 px from the silhouette
//! of `R` pixels (the promise leaves the outer pixel out), each at the point of the object's
//! bounding sphere with that normal. A torus does not show a sphere's normals (seen edge-on it
//! shows almost only those facing the eye), so it is sampled on its own surface
//! ([`Samples::torus`]): the centres of a [`GRID`]² grid over its two angles, where the
//! surface faces the eye and lies over 1.5 px inside the tube's silhouette, each weighted by
//! the pixels it covers, `dA (n·v) / d²` (the inner half's self-occlusion is not modelled).
//! At each sample the shading is the lighting maths itself ([`crate::lighting::f64::shade`],
//! per channel: falloff, cones and windows where the sample is, the viewer where the eye is;
//! shadows left out).
//!
//! **The maths.** A mesh of `N` segments spans `h = 2π/N` radians of its surface per facet
//! (a sphere's rings span `π/rings`, a torus's tube `2π/rings`: `h` is the larger). Its facets
//! are chords, `r h²/8` inside the surface (the sagitta), so a pixel at view angle `θ_v` sees a
//! point of the chord whose radial direction is off the true hit's by `g = (h²/8) tan θ_v`,
//! towards the rim (`tan θ_v ≈ √(R/3)` at the outermost sample, `R` the radius in pixels of the
//! curvature the facets span: a torus's tube is `R r/(R₀ + r)` of its outline's; [`Facets`]).
//! Per shading frequency:
//!
//! - **per-pixel Phong** (interpolated normals): the normal errs by `δ = h²/8 + g` — second
//!   order in `1/N` (interpolating unit normals across a facet errs by `h²/8`); the pixel's
//!   error is the largest change of the encoded shading over normals `δ` away (four directions);
//! - **flat**: `δ = 0.6 h + g` (the facet normal is off by up to half a facet's diagonal:
//!   first order);
//! - **Gouraud**: the shading interpolated between vertices `h/2` either side — their normals
//!   turned by `h/2` and their points moved along the surface by as much (`ρ h/2`, `ρ` the
//!   surface's world length per radian of facet angle, so a near light's falloff and a near
//!   eye's view vector change across the facet too) — against its value at the midpoint
//!   (`(f(x₋, n₋) + f(x₊, n₊))/2 − f(x, n)`, the larger of two directions), plus the
//!   grazing change over `g`; a highlight narrower than a facet (`≈ 1/√α`) is missed whole;
//! - **ray-cast** spheres: exact (the floor [`FLOOR_STEPS`] only).
//!
//! The terminator's gate (`n·l > 0` cuts the lobe off) needs no rule of its own: a sample
//! within `δ` of the terminator sees the step. A spot cone's hard edge depends on the position,
//! not the normal: the chord moves it by the sagitta, a share `h²/8` of the pixels (Gouraud: the
//! cone is evaluated per vertex, a share `h`), each off by the whole step
//! ([`Exposure::cone`]) — a mass added to the samples' distribution.

use crate::lighting::f64::{LightSet, Material, shade};
use crate::output::linear_to_srgb;
use crate::scene::Shading;
use glam::{DMat3, DMat4, DVec3};

/// The error of a perfect configuration: f32 shading, vertex snapping to 1/256 pixel and
/// the rasteriser's interpolation, in steps (measured: ray-cast spheres and planes against
/// the f64 ray-caster stay under it at the 99th percentile).
pub const FLOOR_STEPS: f64 = 0.02;

/// Samples per side of the grid over the projected disc (about 1 260 inside it; fewer with
/// many lights, see [`crate::budget`]).
pub const GRID: usize = 40;

/// The models' scale on the normal's error `δ` (Gouraud: on the interpolation's), per surface
/// (sphere, torus) and shading frequency (flat, Gouraud, Phong): `δ` above is the worst over a
/// facet, most pixels see less. Fitted by `shade bench budget --calibrate` on seeded scenes kept
/// apart from the proof's (seeds 1000 … 1039, shadows off): per object and grid configuration
/// with a measured p99 between 0.1 and 8 steps, the scale at which the model's p99 equals the
/// measured one; these are the 95th percentiles (medians 0.55 / 0.60 / 0.71 and, on the
/// torus's own samples, 0.41 / 0.44 / 0.50: the spread the quantile model leaves is under 3×).
/// No frame-level factor: the frame's share of pixels is handled by the spare
/// ([`crate::budget::spare_shares`]).
pub const CALIBRATION: [[f64; 3]; 2] = [[0.74, 1.26, 1.09], [0.57, 0.86, 0.91]];

/// The coarsest facet the models are used for, radians: the calibration's errors fall as
/// `h²` from there on, and grow faster on coarser meshes (a 16-segment torus's tube has
/// facets of `π/4`), so coarser tessellations are not candidates (a sphere keeps 16 segments
/// and more, a torus 32).
pub const MAX_FACET_ANGLE: f64 = 0.4;

/// The largest sagitta, in pixels, the models are used for: a facet's chord lies `R h²/8`
/// pixels inside the silhouette of a surface `R` pixels in radius; past a quarter of a pixel
/// the polygonal outline puts pixels near the rim on flattened facets, which the second-order
/// model does not describe. With [`MAX_FACET_ANGLE`] this is where the projected size enters
/// the choice most: a sphere 60 px in radius needs 48 segments at least, 300 px 96, 10 px 16.
pub const MAX_SAGITTA_PX: f64 = 0.25;

/// A tessellated surface the models know.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    /// A UV sphere: `segments` around, `rings` over π.
    Sphere,
    /// A torus: `segments` around the ring, `rings` around the tube (2π).
    Torus,
}

/// The share of an object's pixels its prediction may leave out, by default: the frame's
/// 99th percentile leaves 1 % of its pixels; the curved objects share 0.8 % of the frame
/// ([`crate::budget::spare_shares`]), 0.2 % kept.
pub const DEFAULT_SPARE: f64 = 0.008;

/// What an object is lit by and how it is seen: what its shading is evaluated from.
#[derive(Clone, Debug, PartialEq)]
pub struct Exposure {
    /// Its material.
    pub material: Material,
    /// The lights reaching it (shadows are not modelled: they only darken).
    pub lights: LightSet,
    /// Where the eye is.
    pub eye: DVec3,
    /// Its bounding sphere, `(centre, radius)`, world units.
    pub bounds: (DVec3, f64),
    /// The Blinn-Phong lobe instead of Phong's.
    pub blinn: bool,
    /// The largest hard spot-cone edge across the object, linear, largest channel:
    /// `L cos^e(cutoff) (R_d + R_s)` at its nearest point.
    pub cone: f64,
    /// The share of the object's pixels the prediction may leave out ([`DEFAULT_SPARE`]).
    pub spare: f64,
}

impl Exposure {
    /// The value everywhere, linear: `R_a L_a` + emission.
    pub fn base(&self) -> DVec3 {
        self.material.ambient * self.lights.ambient + self.material.emissive
    }
}

/// A tessellation as the models see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Facets {
    /// The largest facet angle `h`, radians.
    pub h: f64,
    /// The grazing normal error at the outermost sample, radians: the larger over the two
    /// directions of `(h_i²/8) √(R_i/3)`.
    pub graze: f64,
    /// The largest sagitta in pixels, `R_i h_i²/8`.
    pub sagitta_px: f64,
}

impl Facets {
    /// `segments` around (spanning the outline of `radius_px`) and `rings` across (a sphere's
    /// span `π` of the same outline, a torus's `2π` of its tube, `tube_px` in radius).
    pub fn of(surface: Surface, (segments, rings): (u32, u32), radius_px: f64, tube_px: f64) -> Self {
        let (across, across_px) = match surface {
            Surface::Sphere => (std::f64::consts::PI, radius_px),
            Surface::Torus => (std::f64::consts::TAU, tube_px),
        };
        let spans =
            [(std::f64::consts::TAU / segments.max(1) as f64, radius_px), (across / rings.max(1) as f64, across_px)];
        let fold = |f: &dyn Fn(f64, f64) -> f64| spans.iter().map(|&(h, r)| f(h, r.max(1.0))).fold(0.0, f64::max);
        Self {
            h: fold(&|h, _| h),
            graze: fold(&|h, r| h * h / 8.0 * (r / 3.0).sqrt()),
            sagitta_px: fold(&|h, r| r * h * h / 8.0),
        }
    }

    /// Whether the models describe it ([`MAX_FACET_ANGLE`], [`MAX_SAGITTA_PX`]).
    pub fn modelled(&self) -> bool {
        self.h <= MAX_FACET_ANGLE && self.sagitta_px <= MAX_SAGITTA_PX
    }
}

/// The share of an object's pixels on the wrong side of a spot cone's hard edge: the chord
/// moves the surface by its sagitta, `R h²/8` px along an edge `≈ 2R` long, of `π R²` (per-pixel
/// shading, flat or Phong: a share `≈ h²/8`); Gouraud evaluates the cone per vertex and spreads
/// the edge over a facet (a share `h`).
pub fn cone_band(shading: Shading, h: f64) -> f64 {
    match shading {
        Shading::Raycast => 0.0,
        Shading::Phong | Shading::Flat => h * h / 8.0,
        Shading::Gouraud => h,
    }
}

/// `255 |srgb(v ± Δ) − srgb(v)|`, the larger side, all clamped to `[0, 1]`: a linear error `Δ`
/// at value `v`, in steps.
pub fn steps(v: f64, delta: f64) -> f64 {
    let enc = |x: f64| linear_to_srgb(x.clamp(0.0, 1.0));
    let d = delta.abs();
    255.0 * (enc(v + d) - enc(v)).max(enc(v) - enc(v - d))
}

/// One sample of the visible surface (see the module's text), as the error model sees it.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Where it is, world units.
    pub x: DVec3,
    /// The surface's unit normal there.
    pub n: DVec3,
    /// The unit tangent towards the rim: in the plane of `n` and `v`, away from the eye.
    pub rim: DVec3,
    /// The other unit tangent, `n × rim`.
    pub across: DVec3,
    /// The unit vector towards the eye.
    pub v: DVec3,
    /// `tan θ_v`, `θ_v` the angle between `n` and `v`.
    pub tan_view: f64,
    /// The shading there, linear, per channel.
    pub value: DVec3,
    /// The share of the object's pixels it stands for, unnormalised: a sphere's 1 (its grid is
    /// uniform over the projected disc), a torus's the solid angle `dA (n·v) / d²` of its cell
    /// over the cell's `dφ dθ`.
    pub weight: f64,
    /// The surface's world length per radian of facet angle here (`ρ`: a sphere's radius; on a
    /// torus the longer of a facet's two sides over the facet angle).
    pub spread: f64,
}

/// A torus as [`Samples::torus`] samples it: local to world, the ring's and the tube's radii
/// (the ring in the local xz plane about y, as `geometry::shapes::torus` builds it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    /// Local to world.
    pub to_world: DMat4,
    /// The ring's radius, local units.
    pub major: f64,
    /// The tube's radius, local units.
    pub minor: f64,
}

/// An object's samples (see the module's text), evaluated once for all its configurations.
#[derive(Clone, Debug)]
pub struct Samples {
    exposure: Exposure,
    samples: Vec<Sample>,
    /// `tan θ_v` at the outermost sample.
    tan_reach: f64,
}

impl Samples {
    /// The samples of `exposure`'s object drawn `R` pixels in radius, on a `grid`² grid.
    pub fn new(exposure: Exposure, radius_px: f64, grid: usize) -> Self {
        let (centre, radius) = exposure.bounds;
        let view = (exposure.eye - centre).normalize_or(DVec3::Z);
        let (t1, t2) = view.any_orthonormal_pair();
        let reach = (1.0 - 1.5 / radius_px.max(1.5)).max(0.0);
        let cell = 2.0 / grid as f64;
        let at = |i: usize| -1.0 + (i as f64 + 0.5) * cell;
        let disc = (0..grid).flat_map(|i| (0..grid).map(move |j| (at(i), at(j))));
        let inside = disc.filter(|&(x, y)| x * x + y * y <= reach * reach);
        let samples = inside
            .map(|(x, y)| {
                let rho = (x * x + y * y).sqrt();
                let z = (1.0 - rho * rho).sqrt();
                let n = t1 * x + t2 * y + view * z;
                let radial = (t1 * x + t2 * y).try_normalize().unwrap_or(t1);
                // Towards the rim in the surface's tangent plane.
                let rim = (radial * z - view * rho).normalize_or(t1);
                let p = centre + n * radius;
                let v = (exposure.eye - p).normalize_or(view);
                let value = shade_at(&exposure, p, n, v);
                Sample {
                    x: p,
                    n,
                    rim,
                    across: n.cross(rim),
                    v,
                    tan_view: rho / z.max(1e-9),
                    value,
                    weight: 1.0,
                    spread: radius,
                }
            })
            .collect();
        Self { exposure, samples, tan_reach: reach / (1.0 - reach * reach).sqrt().max(1e-9) }
    }

    /// The samples of a torus whose tube is drawn `tube_px` pixels in radius, on a `grid`² grid
    /// over its angles: the point `x = M (R (sin φ, 0, cos φ) + r d)`, `d = (sin φ cos θ, sin θ,
    /// cos φ cos θ)`, its normal `M⁻ᵀ d`, kept where `n·v` is at least the cosine at 1.5 px inside
    /// the tube's silhouette, weighted by `|M ∂p/∂φ × M ∂p/∂θ| (n·v) / |x − eye|²` (the pixels a
    /// grid cell covers, up to a constant).
    pub fn torus(exposure: Exposure, torus: Torus, tube_px: f64, grid: usize) -> Self {
        let m = DMat3::from_mat4(torus.to_world);
        let normals = m.inverse().transpose();
        let reach = (1.0 - 1.5 / tube_px.max(1.5)).max(0.0);
        let min_facing = (1.0 - reach * reach).sqrt();
        let angle = |i: usize| std::f64::consts::TAU * (i as f64 + 0.5) / grid as f64;
        let cells = (0..grid).flat_map(|i| (0..grid).map(move |j| (angle(i), angle(j))));
        let samples = cells
            .filter_map(|(phi, theta)| {
                let ((sp, cp), (st, ct)) = (phi.sin_cos(), theta.sin_cos());
                let d = DVec3::new(sp * ct, st, cp * ct);
                let local = DVec3::new(sp, 0.0, cp) * torus.major + d * torus.minor;
                let along = DVec3::new(cp, 0.0, -sp) * (torus.major + torus.minor * ct);
                let across = DVec3::new(-sp * st, ct, -cp * st) * torus.minor;
                let x = torus.to_world.transform_point3(local);
                let n = (normals * d).try_normalize()?;
                let to_eye = exposure.eye - x;
                let v = to_eye.try_normalize()?;
                let facing = n.dot(v);
                if facing < min_facing.max(1e-6) {
                    return None;
                }
                let weight = (m * along).cross(m * across).length() * facing / to_eye.length_squared();
                let rim = (n * facing - v).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
                let tan_view = (1.0 - facing * facing).max(0.0).sqrt() / facing;
                let value = shade_at(&exposure, x, n, v);
                // Segments around span h/2 of the ring (rings = segments/2 span h of the tube).
                let spread = ((m * along).length() / 2.0).max((m * across).length());
                Some(Sample { x, n, rim, across: n.cross(rim), v, tan_view, value, weight, spread })
            })
            .collect();
        Self { exposure, samples, tan_reach: reach / min_facing.max(1e-9) }
    }

    /// The exposure sampled.
    pub fn exposure(&self) -> &Exposure {
        &self.exposure
    }

    /// The samples (for reports and tests).
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// `tan θ_v` at the outermost sample: where the grazing error reaches [`Facets::graze`].
    pub fn tan_reach(&self) -> f64 {
        self.tan_reach
    }

    /// The mean cosine `n·v` between the surface's normal and the view over the object's
    /// pixels (the samples' weighted mean; a torus seen along its axis from afar: π/4, edge-on:
    /// π²/16).
    pub fn mean_facing(&self) -> f64 {
        let total: f64 = self.samples.iter().map(|s| s.weight).sum();
        self.samples.iter().map(|s| s.weight * s.n.dot(s.v)).sum::<f64>() / total
    }

    /// The error at one sample, in steps, of `facets` shaded `shading` (`scale`: the calibration).
    fn error(&self, s: &Sample, shading: Shading, facets: Facets, scale: f64) -> f64 {
        let e = &self.exposure;
        let f = |n: DVec3| shade_at(e, s.x, n, s.v);
        let h = facets.h;
        let graze = scale * facets.graze * s.tan_view / self.tan_reach;
        let normal_error = |own: f64| {
            let (along, across) = (own + graze, own);
            let turns = [(s.rim, along), (-s.rim, along), (s.across, across), (-s.across, across)];
            turns.iter().map(|&(t, a)| encoded_gap(f(turned(s.n, t, a)), s.value)).fold(0.0, worst)
        };
        match shading {
            Shading::Raycast => 0.0,
            Shading::Phong => normal_error(scale * h * h / 8.0),
            Shading::Flat => normal_error(scale * 0.6 * h),
            Shading::Gouraud => {
                let vertex = |t: DVec3| {
                    let x = s.x + t * (s.spread * h / 2.0);
                    shade_at(e, x, turned(s.n, t, h / 2.0), (e.eye - x).normalize_or(s.v))
                };
                let mid = |t: DVec3| (vertex(t) + vertex(-t)) / 2.0;
                let interp = (mid(s.rim) - s.value).abs().max((mid(s.across) - s.value).abs()) * scale;
                let grazing = (f(turned(s.n, s.rim, graze)) - s.value).abs();
                steps3(s.value, interp + grazing)
            }
        }
    }

    /// The predicted error, in steps, of `facets` shaded `shading` at `scale` times the normal
    /// error: the `(1 − spare)` quantile of the samples' errors and the cone edge's band.
    pub fn raw_error(&self, shading: Shading, facets: Facets, scale: f64) -> f64 {
        if shading == Shading::Raycast {
            return 0.0;
        }
        let e = &self.exposure;
        // The cone edge's share of the pixels, each off by the whole step; the samples share the rest.
        let band = if e.cone > 0.0 { cone_band(shading, scale * facets.h).min(1.0) } else { 0.0 };
        let total: f64 = self.samples.iter().map(|s| s.weight).sum();
        let each = (1.0 - band) / if total > 0.0 { total } else { 1.0 };
        let errors = self.samples.iter().map(|s| (self.error(s, shading, facets, scale), s.weight * each));
        let mut weighted: Vec<(f64, f64)> = errors.collect();
        weighted.push((steps3(e.base(), DVec3::splat(e.cone)), band));
        quantile(weighted, e.spare)
    }

    /// The calibrated prediction: [`Self::raw_error`] at the [`CALIBRATION`] scale, plus [`FLOOR_STEPS`].
    pub fn predicted(&self, surface: Surface, shading: Shading, facets: Facets) -> f64 {
        self.raw_error(shading, facets, scale(surface, shading)) + FLOOR_STEPS
    }
}

/// The shading at `x` with normal `n` seen along `v`, linear, per channel: the lighting maths.
fn shade_at(e: &Exposure, x: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    shade(&e.material, &e.lights, x, n, v, e.blinn)
}

/// `n` turned by `angle` towards the unit tangent `t`.
fn turned(n: DVec3, t: DVec3, angle: f64) -> DVec3 {
    n * angle.cos() + t * angle.sin()
}

/// The largest channel's `255 |srgb(a) − srgb(b)|` (∞ where a value is NaN).
fn encoded_gap(a: DVec3, b: DVec3) -> f64 {
    let enc = |x: f64| linear_to_srgb(x.clamp(0.0, 1.0));
    (0..3).map(|c| 255.0 * (enc(a[c]) - enc(b[c])).abs()).fold(0.0, worst)
}

/// The largest channel's [`steps`] of the linear errors `delta` at `v` (∞ where one is NaN).
fn steps3(v: DVec3, delta: DVec3) -> f64 {
    (0..3).map(|c| steps(v[c], delta[c])).fold(0.0, worst)
}

/// The larger error, a NaN counted as ∞ (`f64::max` would drop it and read it as no error).
fn worst(a: f64, b: f64) -> f64 {
    if b.is_nan() { f64::INFINITY } else { a.max(b) }
}

/// The `(1 − spare)` quantile of a distribution given as weighted `(error, weight)` pairs
/// (weights summing to 1): the largest error with more than `spare` of the weight at or above it.
fn quantile(mut weighted: Vec<(f64, f64)>, spare: f64) -> f64 {
    weighted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut above = 0.0;
    weighted
        .into_iter()
        .find(|&(_, w)| {
            above += w;
            above > spare
        })
        .map_or(0.0, |(x, _)| x)
}

/// The calibration constant of `surface` shaded `shading` ([`CALIBRATION`]; ray-cast: 0).
pub fn scale(surface: Surface, shading: Shading) -> f64 {
    let row = &CALIBRATION[(surface == Surface::Torus) as usize];
    match shading {
        Shading::Flat => row[0],
        Shading::Gouraud => row[1],
        Shading::Phong => row[2],
        Shading::Raycast => 0.0,
    }
}

/// The floor of f16 reflectance, in steps: its ~3·10⁻³ relative error through the sRGB
/// curve, whose `v · srgb'(v)` is at most `1.055/2.4 ≈ 0.44` (at `v = 1`).
pub const HALF_FLOOR_STEPS: f64 = 255.0 * 0.44 * 3e-3;

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn a_nan_is_the_worst_error_not_none() {
        assert_eq!(super::worst(1.0, f64::NAN), f64::INFINITY);
        assert_eq!(super::worst(f64::INFINITY, 2.0), f64::INFINITY);
        assert_eq!(super::worst(1.0, 2.0), 2.0);
        let nan = glam::DVec3::new(0.5, f64::NAN, 0.5);
        assert_eq!(super::encoded_gap(nan, glam::DVec3::splat(0.5)), f64::INFINITY);
    }

    #[test]
    fn the_quantile_is_the_largest_error_with_more_than_the_spare_at_or_above_it() {
        let d = vec![(1.0, 0.5), (5.0, 0.2), (3.0, 0.3)];
        // Above 5: 0.2; at or above 3: 0.5; at or above 1: 1.
        assert_eq!(quantile(d.clone(), 0.1), 5.0);
        assert_eq!(quantile(d.clone(), 0.2), 3.0);
        assert_eq!(quantile(d.clone(), 0.25), 3.0);
        assert_eq!(quantile(d.clone(), 0.6), 1.0);
        assert_eq!(quantile(d, 1.0), 0.0);
    }
}
