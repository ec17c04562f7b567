//! The lighting maths, written once and compiled twice: as `lighting::f64` and
//! `lighting::f32` (`super::Real` and `super::Vec3` are the scalar and vector types).
//!
//! Every function here has a twin of the same name and argument order in
//! `shaders/lighting.wgsl`; `tests/lighting_parity.rs` runs both over the same
//! table of inputs. Vectors are in world space; radiance is linear RGB.

use super::{Real, Vec3};
use crate::lighting::constants::{MAX_RADIANCE, MIN_DIST_SQ, MIN_VEC_LEN_SQ};

/// Light arriving at a point from one light: unit direction `l` towards the
/// light and the radiance it delivers there (attenuation applied).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit vector from the shaded point towards the light.
    pub l: Vec3,
    /// Attenuated radiance `att · L`, linear RGB.
    pub radiance: Vec3,
}

/// Phong material: `R_a`, `R_d`, `R_s`, shininess `α` and emission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance `R_a`.
    pub ambient: Vec3,
    /// Diffuse reflectance `R_d`.
    pub diffuse: Vec3,
    /// Specular reflectance `R_s`.
    pub specular: Vec3,
    /// Phong exponent `α ≥ 0`.
    pub shininess: Real,
    /// Emitted radiance, linear RGB.
    pub emissive: Vec3,
}

/// A point light: radiance `L` (colour × intensity) at `position`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// World-space position.
    pub position: Vec3,
    /// `L = colour · intensity`.
    pub radiance: Vec3,
    /// Range of influence (0 = unlimited): see [`range_window`].
    pub range: Real,
}

/// A spot light: a point light limited to a cone around `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// World-space position.
    pub position: Vec3,
    /// Unit axis of the cone, pointing away from the light.
    pub axis: Vec3,
    /// `cos(cutoff)`: points with `cos φ < cos_cutoff` are unlit.
    pub cos_cutoff: Real,
    /// `cos(inner angle)`: where it exceeds `cos_cutoff`, the cone's edge fades
    /// smoothly between the two (see [`spot_edge`]); otherwise the edge is hard.
    pub cos_inner: Real,
    /// Spot exponent `e ≥ 0`.
    pub exponent: Real,
    /// `L = colour · intensity`.
    pub radiance: Vec3,
    /// Range of influence (0 = unlimited): see [`range_window`].
    pub range: Real,
}

/// A directional light: radiance `L` from direction `to_light`, no falloff.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit vector towards the light (minus the travel direction).
    pub to_light: Vec3,
    /// `L = colour · intensity`.
    pub radiance: Vec3,
}

/// Every light of a scene, grouped by kind; ambient lights summed into one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet {
    /// `Σ L_a` over the ambient lights.
    pub ambient: Vec3,
    /// Point lights.
    pub points: Vec<PointLight>,
    /// Spot lights.
    pub spots: Vec<SpotLight>,
    /// Directional lights.
    pub directionals: Vec<DirectionalLight>,
    /// Rect lights (never culled).
    pub rects: Vec<super::RectLight>,
    /// How many of `rects`, from the first, cast (soft) shadows.
    pub shadowed_rects: usize,
    /// Disc lights (never culled).
    pub discs: Vec<super::DiscLight>,
    /// How many of `discs`, from the first, cast (soft) shadows.
    pub shadowed_discs: usize,
    /// Sphere lights (never culled).
    pub spheres: Vec<super::SphereLight>,
    /// How many of `spheres`, from the first, cast (soft) shadows.
    pub shadowed_spheres: usize,
    /// How many of `points`, from the first, cast shadows.
    pub shadowed_points: usize,
    /// How many of `spots`, from the first, cast shadows.
    pub shadowed_spots: usize,
    /// How many of `directionals`, from the first, cast shadows.
    pub shadowed_directionals: usize,
}

impl LightSet {
    /// Whether some point light has a range (its contribution is windowed, and lists can
    /// cull it exactly).
    pub fn has_ranged_points(&self) -> bool {
        self.points.iter().any(|p| p.range > 0.0)
    }

    /// Whether some point or spot light has no range (only an error bound can cull it).
    pub fn has_unranged(&self) -> bool {
        self.points.iter().any(|p| p.range <= 0.0) || self.spots.iter().any(|s| s.range <= 0.0)
    }

    /// Whether the point or spot lights pass the uniform arrays' capacity, so that the
    /// shaders read them from storage arrays.
    pub fn needs_storage(&self) -> bool {
        use crate::lighting::constants::{UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS};
        self.points.len() > UNIFORM_POINT_LIGHTS as usize || self.spots.len() > UNIFORM_SPOT_LIGHTS as usize
    }
}

/// `max(base, 0)^e` with `0^0 = 1`.
///
/// The base is clamped first, so `pow` of a negative base is never evaluated.
pub fn safe_pow(base: Real, e: Real) -> Real {
    // Guards shininess 0 and spot exponent 0: 0^0 = 1, and x^0 = 1 even for x ≤ 0.
    if e == 0.0 {
        return 1.0;
    }
    // Guards pow of a negative or zero base (undefined or -inf through log2).
    if base <= 0.0 {
        return 0.0;
    }
    base.powf(e)
}

/// `v / |v|`, or `fallback` where `|v|²` is below `MIN_VEC_LEN_SQ` or not finite.
pub fn normalize_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let len_sq = v.dot(v);
    // Guards zero, tiny and NaN vectors (zero-length normals, light at the point).
    if !(len_sq >= MIN_VEC_LEN_SQ as Real) || !len_sq.is_finite() {
        return fallback;
    }
    v / len_sq.sqrt()
}

/// Mirror reflection of `l` about `n`: `r = 2(n·l)n − l`.
pub fn reflect_about(n: Vec3, l: Vec3) -> Vec3 {
    n * (2.0 * n.dot(l)) - l
}

/// Phong lobe `max(v·r, 0)^α` with `r = 2(n·l)n − l`.
pub fn phong_lobe(n: Vec3, l: Vec3, v: Vec3, shininess: Real) -> Real {
    safe_pow(v.dot(reflect_about(n, l)), shininess)
}

/// Blinn-Phong lobe `max(n·h, 0)^α` with `h = (l + v)/|l + v|`.
pub fn blinn_lobe(n: Vec3, l: Vec3, v: Vec3, shininess: Real) -> Real {
    // Guards l = −v (light exactly behind the viewer's line): h falls back to n.
    let h = normalize_or(l + v, n);
    safe_pow(n.dot(h), shininess)
}

/// Reflected fraction for unit radiance from `l`:
/// `R_d max(n·l, 0) + [n·l > 0] R_s lobe(n, l, v, α)`.
pub fn reflectance(material: &Material, n: Vec3, l: Vec3, v: Vec3, blinn: bool) -> Vec3 {
    let n_dot_l = n.dot(l);
    // Guards light behind the surface: no diffuse and no specular.
    if !(n_dot_l > 0.0) {
        return Vec3::ZERO;
    }
    let lobe = if blinn { blinn_lobe(n, l, v, material.shininess) } else { phong_lobe(n, l, v, material.shininess) };
    material.diffuse * n_dot_l + material.specular * lobe
}

/// Lambert term alone, for materials without specular: `R_d max(n·l, 0)`.
pub fn lambert(material: &Material, n: Vec3, l: Vec3) -> Vec3 {
    let n_dot_l = n.dot(l);
    // Guards light behind the surface (and NaN): exactly 0, as in `reflectance`.
    if !(n_dot_l > 0.0) {
        return Vec3::ZERO;
    }
    material.diffuse * n_dot_l
}

/// Inverse-square falloff `1 / max(d², MIN_DIST_SQ)` (units: 1/length²).
pub fn inverse_square(dist_sq: Real) -> Real {
    // Guards a light at the shaded point: d² → 0 would give +inf.
    1.0 / dist_sq.max(MIN_DIST_SQ as Real)
}

/// Smooth range window `w = clamp(1 − (d²/range²)², 0, 1)²`: 1 at the light,
/// exactly 0 from `d = range` on, with zero slope there; 1 everywhere for
/// `range = 0` (unlimited).
pub fn range_window(dist_sq: Real, range: Real) -> Real {
    if range <= 0.0 {
        return 1.0;
    }
    let q = dist_sq / (range * range);
    let w = (1.0 - q * q).clamp(0.0, 1.0);
    w * w
}

/// Soft edge of a spot cone: `t²` with `t = clamp((cos φ − cos_cutoff) / (cos_inner − cos_cutoff), 0, 1)`
/// (glTF's KHR_lights_punctual falloff) where `cos_inner > cos_cutoff`, else 1 (a hard edge).
pub fn spot_edge(cos_phi: Real, cos_cutoff: Real, cos_inner: Real) -> Real {
    // Guards an inner angle at or beyond the cutoff (and NaN): no soft edge, no division by ≤ 0.
    if !(cos_inner > cos_cutoff) {
        return 1.0;
    }
    let t = ((cos_phi - cos_cutoff) / (cos_inner - cos_cutoff)).clamp(0.0, 1.0);
    t * t
}

/// Spot cone factor: `cos^e φ · spot_edge(…)` where `cos φ ≥ cos_cutoff`, else 0.
pub fn spot_cone(cos_phi: Real, cos_cutoff: Real, cos_inner: Real, exponent: Real) -> Real {
    // Points exactly on the cone's edge count as inside (closed cone).
    if cos_phi < cos_cutoff {
        return 0.0;
    }
    safe_pow(cos_phi, exponent) * spot_edge(cos_phi, cos_cutoff, cos_inner)
}

/// Incident light at `x` (unit normal `n`) from a point light: `l(x) = w(d) L / d²`.
pub fn point_incident(light: &PointLight, x: Vec3, n: Vec3) -> Incident {
    let to_light = light.position - x;
    let dist_sq = to_light.dot(to_light);
    // Guards a light at the shaded point: l falls back to n (light head-on).
    let l = normalize_or(to_light, n);
    Incident { l, radiance: light.radiance * (range_window(dist_sq, light.range) * inverse_square(dist_sq)) }
}

/// Incident light at `x` (unit normal `n`) from a point light without a range:
/// `l(x) = L / d²`, bit for bit [`point_incident`] with range 0 (the window is 1).
pub fn point_incident_unlimited(light: &PointLight, x: Vec3, n: Vec3) -> Incident {
    let to_light = light.position - x;
    let dist_sq = to_light.dot(to_light);
    // Guards a light at the shaded point: l falls back to n (light head-on).
    let l = normalize_or(to_light, n);
    Incident { l, radiance: light.radiance * inverse_square(dist_sq) }
}

/// Incident light at `x` from a spot light: `l(x) = w(d) cos^e(φ) L / d²` inside the cone.
pub fn spot_incident(light: &SpotLight, x: Vec3) -> Incident {
    let to_light = light.position - x;
    let dist_sq = to_light.dot(to_light);
    // Guards a light at the shaded point: l falls back to the axis (on-axis, lit).
    let l = normalize_or(to_light, -light.axis);
    let cone = spot_cone(-l.dot(light.axis), light.cos_cutoff, light.cos_inner, light.exponent);
    let falloff = cone * range_window(dist_sq, light.range) * inverse_square(dist_sq);
    Incident { l, radiance: light.radiance * falloff }
}

/// Incident light from a directional light: `l(x) = L`, no falloff.
pub fn directional_incident(light: &DirectionalLight) -> Incident {
    Incident { l: light.to_light, radiance: light.radiance }
}

/// Radiance leaving `x` towards the viewer:
/// `I = E + R_a Σ L_a + Σ_lights att L (R_d max(n·l,0) + [n·l>0] R_s lobe)`.
///
/// `n` and `v` are unit vectors; `n` already faces the viewer.
/// Like the specialised GPU shader, a material without specular skips the lobe
/// (`accumulate_diffuse`); the result is the same to the bit.
pub fn shade(material: &Material, lights: &LightSet, x: Vec3, n: Vec3, v: Vec3, blinn: bool) -> Vec3 {
    shade_visible(material, lights, x, n, v, blinn, |_, _| 1.0)
}

/// [`shade`] with each light's incident radiance scaled by its visibility in `[0, 1]`
/// (1: unshadowed): `I = E + R_a Σ L_a + Σ_lights V att L (…)`. `visibility` is asked
/// for every light with the incident light it delivers; lights are summed points,
/// spots, directionals, each in set order, as the GPU does; then the rect, the sphere and the disc lights,
/// each contribution `c ≠ 0` scaled by its visibility (asked with `l` towards the light's centre
/// and its radiance).
pub fn shade_visible(
    material: &Material,
    lights: &LightSet,
    x: Vec3,
    n: Vec3,
    v: Vec3,
    blinn: bool,
    visibility: impl Fn(crate::lighting::LightRef, &Incident) -> Real,
) -> Vec3 {
    use crate::lighting::LightRef;
    let specular = material.specular != Vec3::ZERO;
    let add = |light: LightRef, incident: Incident| {
        let incident = shadowed(incident, visibility(light, &incident));
        if specular { accumulate(material, incident, n, v, blinn) } else { accumulate_diffuse(material, incident, n) }
    };
    let mut sum = material.emissive + scale_radiance(lights.ambient, material.ambient);
    for (i, light) in lights.points.iter().enumerate() {
        sum += add(LightRef::Point(i), point_incident(light, x, n));
    }
    for (i, light) in lights.spots.iter().enumerate() {
        sum += add(LightRef::Spot(i), spot_incident(light, x));
    }
    for (i, light) in lights.directionals.iter().enumerate() {
        sum += add(LightRef::Directional(i), directional_incident(light));
    }
    if !lights.rects.is_empty() || !lights.spheres.is_empty() || !lights.discs.is_empty() {
        let table = super::ltc_table(blinn);
        for (i, light) in lights.rects.iter().enumerate() {
            let c = super::rect_contribution(material, light, table, x, n, v);
            if c != Vec3::ZERO {
                let l = normalize_or(light.centre - x, n);
                sum += c * visibility(LightRef::Rect(i), &Incident { l, radiance: light.radiance });
            }
        }
        for (i, light) in lights.spheres.iter().enumerate() {
            let c = super::sphere_contribution(material, light, table, x, n, v);
            if c != Vec3::ZERO {
                let l = normalize_or(light.centre - x, n);
                sum += c * visibility(LightRef::Sphere(i), &Incident { l, radiance: light.radiance });
            }
        }
        for (i, light) in lights.discs.iter().enumerate() {
            let c = super::disc_contribution(material, light, table, x, n, v);
            if c != Vec3::ZERO {
                let l = normalize_or(light.centre - x, n);
                sum += c * visibility(LightRef::Disc(i), &Incident { l, radiance: light.radiance });
            }
        }
    }
    clamp_radiance(sum)
}

/// Incident light scaled by its visibility `V ∈ [0, 1]`: `(l, V · radiance)`.
pub fn shadowed(incident: Incident, visibility: Real) -> Incident {
    Incident { l: incident.l, radiance: incident.radiance * visibility }
}

/// Whether a light's visibility can change the sum: it delivers radiance and
/// `n·l > 0` (elsewhere its contribution is exactly 0 whatever the visibility).
pub fn needs_visibility(incident: &Incident, n: Vec3) -> bool {
    n.dot(incident.l) > 0.0 && incident.radiance != Vec3::ZERO
}

/// One light's contribution: `radiance ⊙ reflectance`.
pub fn accumulate(material: &Material, incident: Incident, n: Vec3, v: Vec3, blinn: bool) -> Vec3 {
    scale_radiance(incident.radiance, reflectance(material, n, incident.l, v, blinn))
}

/// One light's diffuse-only contribution: `radiance ⊙ lambert`.
pub fn accumulate_diffuse(material: &Material, incident: Incident, n: Vec3) -> Vec3 {
    scale_radiance(incident.radiance, lambert(material, n, incident.l))
}

/// `radiance ⊙ factor`, exactly 0 where a factor component is 0.
pub fn scale_radiance(radiance: Vec3, factor: Vec3) -> Vec3 {
    // Guards lights so bright that radiance overflows to +inf: inf · 0 would be NaN.
    let product = radiance * factor;
    Vec3::new(
        if factor.x == 0.0 { 0.0 } else { product.x },
        if factor.y == 0.0 { 0.0 } else { product.y },
        if factor.z == 0.0 { 0.0 } else { product.z },
    )
}

/// Clamps outgoing radiance to `[0, MAX_RADIANCE]` (the largest finite f16).
pub fn clamp_radiance(c: Vec3) -> Vec3 {
    // Guards overflow (+inf) from extreme lights, and f16 targets that would store inf.
    c.max(Vec3::ZERO).min(Vec3::splat(MAX_RADIANCE as Real))
}
