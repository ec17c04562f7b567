//! Area lights: the lighting maths of lights with a size, compiled twice like `maths.rs`.
//!
//! Every function here has a twin of the same name in `shaders/fragments/area.wgsl`
//! (included only in shaders of scenes with area lights).
//!
//! A rect light of radiance `L` (its surface's, one-sided) delivers, to a point `x` with unit
//! normal `n` seen from `v`, `L (R_d E + R_s S)`: `E = ∫_P max(n·ω, 0) dω` over the solid angle
//! `P` the light covers (Lambert's polygon formula, exact: [`polygon_cosine`]) and
//! `S = ∫_P [n·ω > 0] lobe(ω) dω` (the Phong or Blinn-Phong lobe, through linearly transformed
//! cosines fitted to it: [`ltc_specular`]). Far away, `E → A cos θ cos θ′ / d²`: the point
//! light of intensity `L · A · cos θ′`.

use super::{Real, Vec3, Vec4};

/// A one-sided rectangular light: the rectangle `centre ± half_width ± half_height`, emitting
/// radiance `L` to the side `half_width × half_height` points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RectLight {
    /// The rectangle's centre (world units).
    pub centre: Vec3,
    /// Half its width, along its tangent.
    pub half_width: Vec3,
    /// Half its height, along `normal × tangent`.
    pub half_height: Vec3,
    /// `L = colour · intensity`, the radiance of its surface.
    pub radiance: Vec3,
}

/// Vertices a rect light's polygon can have once clipped to two horizons (a quad cut twice).
pub const CLIPPED_VERTICES: usize = 6;

/// A polygon of up to [`CLIPPED_VERTICES`] vertices (directions from the shaded point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    /// The vertices, `count` of them used, in order.
    pub vertices: [Vec3; CLIPPED_VERTICES],
    /// How many there are (0: nothing above the horizon).
    pub count: usize,
}

/// The light's corners relative to `x`, wound clockwise seen from its emitting side (so that
/// Lambert's sum, [`polygon_cosine`], is positive there).
pub fn rect_corners(light: &RectLight, x: Vec3) -> [Vec3; 4] {
    let c = light.centre - x;
    let (w, h) = (light.half_width, light.half_height);
    [c - w - h, c - w + h, c + w + h, c + w - h]
}

/// Whether `x` lies on the side the light emits to (strictly: a point in its plane sees it
/// edge-on and receives nothing).
pub fn rect_faces(light: &RectLight, x: Vec3) -> bool {
    (x - light.centre).dot(light.half_width.cross(light.half_height)) > 0.0
}

/// The quad `p` as a polygon.
pub fn quad(p: &[Vec3; 4]) -> Polygon {
    Polygon { vertices: [p[0], p[1], p[2], p[3], Vec3::ZERO, Vec3::ZERO], count: 4 }
}

/// The part of the polygon `p` on or above the plane `n·ω = 0` (Sutherland–Hodgman):
/// a vertex on the plane counts as above. A quad clipped twice keeps at most 6 vertices.
pub fn clip_to_horizon(p: &Polygon, n: Vec3) -> Polygon {
    let mut out = Polygon { vertices: [Vec3::ZERO; CLIPPED_VERTICES], count: 0 };
    for i in 0..p.count {
        let (a, b) = (p.vertices[i], p.vertices[(i + 1) % p.count]);
        let (ha, hb) = (n.dot(a), n.dot(b));
        if ha >= 0.0 {
            out.vertices[out.count] = a;
            out.count += 1;
        }
        // The edge crosses the plane: its point there (the division is by a non-zero difference).
        if (ha >= 0.0) != (hb >= 0.0) {
            out.vertices[out.count] = a + (b - a) * (ha / (ha - hb));
            out.count += 1;
        }
    }
    out
}

/// One edge's term of Lambert's formula, `θ (n·(a × b)) / |a × b|` with `θ = atan2(|a × b|, a·b)`
/// the angle the edge subtends (exact for short edges, where `acos(â·b̂)` loses its digits;
/// independent of `|a|` and `|b|`). An edge through the shaded point's direction (`a × b = 0`) gives 0.
pub fn edge_integral(a: Vec3, b: Vec3, n: Vec3) -> Real {
    let c = a.cross(b);
    let s = c.length();
    // Guards a degenerate edge (a ∥ b, or a vertex at the point): it subtends no angle.
    if !(s > 0.0) {
        return 0.0;
    }
    s.atan2(a.dot(b)) * (n.dot(c) / s)
}

/// `∫ max(n·ω, 0) dω` over the spherical polygon `p` (clipped to `n·ω ≥ 0` first), in
/// steradians: Lambert's formula `½ Σ θᵢ (n·Γᵢ)` (`Γᵢ` the unit normal of edge `i`'s great
/// circle). `π` for a polygon covering the whole upper hemisphere.
pub fn polygon_cosine(p: &Polygon, n: Vec3) -> Real {
    let q = clip_to_horizon(p, n);
    let mut sum: Real = 0.0;
    for i in 0..q.count {
        sum += edge_integral(q.vertices[i], q.vertices[(i + 1) % q.count], n);
    }
    // Guards winding or rounding turning a vanishing polygon slightly negative.
    (0.5 * sum).max(0.0)
}

/// The diffuse factor `E = ∫_P max(n·ω, 0) dω` of a rect light at `x` (0 behind it).
pub fn rect_diffuse(light: &RectLight, x: Vec3, n: Vec3) -> Real {
    if !rect_faces(light, x) {
        return 0.0;
    }
    polygon_cosine(&quad(&rect_corners(light, x)), n)
}

/// A unit vector perpendicular to unit `n`.
pub fn perpendicular(n: Vec3) -> Vec3 {
    let axis = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    n.cross(axis).normalize()
}

/// The LTC table's coordinates of shininess `α` and view cosine `cos θ_v = n·v`, each in [0, 1]:
/// `log2(1 + α) / log2(1 + LTC_MAX_SHININESS)` and `√(1 − cos θ_v)` (both clamped).
pub fn ltc_coordinates(shininess: Real, cos_view: Real) -> (Real, Real) {
    use crate::lighting::constants::LTC_MAX_SHININESS;
    let a = ((1.0 + shininess.max(0.0)).log2() / (1.0 + LTC_MAX_SHININESS as Real).log2()).min(1.0);
    let v = (1.0 - cos_view.clamp(0.0, 1.0)).sqrt();
    (a, v)
}

/// The table node `(i, j)`'s two entries: `[i00, i02, i20, i22]` of `M⁻¹` (with `i11 = 1`) and `[norm, 0, 0, 0]`.
fn ltc_node(table: &[Vec4], i: usize, j: usize) -> (Vec4, Vec4) {
    use crate::lighting::constants::LTC_VIEW_NODES;
    let at = 2 * (i * LTC_VIEW_NODES as usize + j);
    (table[at], table[at + 1])
}

/// The LTC of shininess `α` seen at `cos θ_v`, bilinear between the table's nodes:
/// `([i00, i02, i20, i22], norm)`, `M⁻¹ = [[i00, 0, i02], [0, 1, 0], [i20, 0, i22]]` in the frame
/// (tangent towards `v`, bitangent, `n`), and `norm = ∫ [n·ω > 0] lobe dω`.
pub fn ltc_lookup(table: &[Vec4], shininess: Real, cos_view: Real) -> (Vec4, Real) {
    use crate::lighting::constants::{LTC_SHININESS_NODES, LTC_VIEW_NODES};
    let (a, v) = ltc_coordinates(shininess, cos_view);
    let (fa, fv) = (a * (LTC_SHININESS_NODES - 1) as Real, v * (LTC_VIEW_NODES - 1) as Real);
    let (i, j) = ((fa as usize).min(LTC_SHININESS_NODES as usize - 2), (fv as usize).min(LTC_VIEW_NODES as usize - 2));
    let (ta, tv) = (fa - i as Real, fv - j as Real);
    let (m00, n00) = ltc_node(table, i, j);
    let (m01, n01) = ltc_node(table, i, j + 1);
    let (m10, n10) = ltc_node(table, i + 1, j);
    let (m11, n11) = ltc_node(table, i + 1, j + 1);
    let m = (m00 * (1.0 - tv) + m01 * tv) * (1.0 - ta) + (m10 * (1.0 - tv) + m11 * tv) * ta;
    let norm = (n00.x * (1.0 - tv) + n01.x * tv) * (1.0 - ta) + (n10.x * (1.0 - tv) + n11.x * tv) * ta;
    (m, norm)
}

/// The specular factor `S ≈ ∫_P [n·ω > 0] lobe(ω) dω` of a rect light at `x` (0 behind it):
/// the polygon in the frame (tangent towards `v`, bitangent, `n`), clipped to the surface's
/// horizon (the lobe is 0 below it, so the fit need not shape the LTC there), transformed by
/// the table's `M⁻¹` to where the lobe is a clamped cosine, integrated there:
/// `S = norm · E(M⁻¹ (P ∩ H)) / π`.
pub fn ltc_specular(light: &RectLight, table: &[Vec4], x: Vec3, n: Vec3, v: Vec3, shininess: Real) -> Real {
    if !rect_faces(light, x) {
        return 0.0;
    }
    let cos_view = n.dot(v);
    // Guards v ∥ n: the lobe is symmetric about n, any tangent will do.
    let t = super::maths::normalize_or(v - n * cos_view, perpendicular(n));
    let b = n.cross(t);
    let (m, norm) = ltc_lookup(table, shininess, cos_view);
    let mut p = clip_to_horizon(&quad(&rect_corners(light, x)), n);
    for k in 0..p.count {
        let c = p.vertices[k];
        let (lx, ly, lz) = (c.dot(t), c.dot(b), c.dot(n));
        p.vertices[k] = Vec3::new(m.x * lx + m.y * lz, ly, m.z * lx + m.w * lz);
    }
    norm * polygon_cosine(&p, Vec3::Z) / ::core::f64::consts::PI as Real
}

/// A rect light's contribution at `x`: `L ⊙ (R_d E + R_s S)` (`S` only where the material has a
/// specular colour; `table` the lobe's LTC table).
pub fn rect_contribution(
    material: &super::maths::Material,
    light: &RectLight,
    table: &[Vec4],
    x: Vec3,
    n: Vec3,
    v: Vec3,
) -> Vec3 {
    // Guards the table lookup of materials without specular (as `accumulate_diffuse` skips the lobe).
    if material.specular == Vec3::ZERO {
        return rect_contribution_diffuse(material, light, x, n);
    }
    let reflected = material.diffuse * rect_diffuse(light, x, n)
        + material.specular * ltc_specular(light, table, x, n, v, material.shininess);
    super::maths::scale_radiance(light.radiance, reflected)
}

/// A rect light's diffuse contribution alone: `L ⊙ R_d E`.
pub fn rect_contribution_diffuse(material: &super::maths::Material, light: &RectLight, x: Vec3, n: Vec3) -> Vec3 {
    super::maths::scale_radiance(light.radiance, material.diffuse * rect_diffuse(light, x, n))
}

/// The shipped LTC table of the Phong (`blinn` false) or Blinn-Phong lobe, as the GPU holds it
/// (`f32` entries, so both twins read the same numbers).
pub fn ltc_table(blinn: bool) -> &'static [Vec4] {
    use crate::lighting::ltc::{Lobe, gpu_table};
    static PHONG: std::sync::OnceLock<Vec<Vec4>> = std::sync::OnceLock::new();
    static BLINN: std::sync::OnceLock<Vec<Vec4>> = std::sync::OnceLock::new();
    let (cell, lobe) = if blinn { (&BLINN, Lobe::Blinn) } else { (&PHONG, Lobe::Phong) };
    cell.get_or_init(|| {
        let f = |x: f32| x as Real;
        gpu_table(lobe).iter().map(|e| Vec4::new(f(e[0]), f(e[1]), f(e[2]), f(e[3]))).collect()
    })
}
