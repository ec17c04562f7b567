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

use super::{Real, Vec2, Vec3, Vec4};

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

/// `atan2(s, c)` for `s > 0`, in `[0, π]`: the octant's `atan t` (`t ≤ 1`) by the polynomial
/// [`ATAN_POLY`](crate::lighting::constants::ATAN_POLY), then reflected (within 5.0e-8 rad).
pub fn edge_angle(s: Real, c: Real) -> Real {
    use crate::lighting::constants::ATAN_POLY;
    let k = |i: usize| ATAN_POLY[i] as Real;
    let (small, big) = (s.min(c.abs()), s.max(c.abs()));
    let t = small / big;
    let t2 = t * t;
    let p = t * (k(0) + t2 * (k(1) + t2 * (k(2) + t2 * (k(3) + t2 * (k(4) + t2 * (k(5) + t2 * (k(6) + t2 * k(7))))))));
    let half_pi = ::core::f64::consts::FRAC_PI_2 as Real;
    let a = if s > c.abs() { half_pi - p } else { p };
    if c < 0.0 { 2.0 * half_pi - a } else { a }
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
    edge_angle(s, a.dot(b)) * (n.dot(c) / s)
}

/// Lambert's sum over a convex spherical polygon clipped to `n·ω ≥ 0`, fed one edge at a time
/// (no vertex list: each edge's part above the plane is added as it comes, and the plane's own
/// edge, from where the boundary leaves the upper side to where it comes back, at the end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSum {
    /// The clipping plane's normal (and the cosine's axis).
    pub n: Vec3,
    /// `Σ θᵢ (n·Γᵢ)` so far.
    pub sum: Real,
    /// Where the boundary went below the plane.
    pub exit: Vec3,
    /// Where it came back above.
    pub entry: Vec3,
    /// Whether it crossed the plane.
    pub crossed: bool,
}

impl EdgeSum {
    /// An empty sum for the plane `n·ω = 0`.
    pub fn new(n: Vec3) -> Self {
        Self { n, sum: 0.0, exit: Vec3::ZERO, entry: Vec3::ZERO, crossed: false }
    }
}

/// Where the edge `a → b` with heights `ha`, `hb` above a plane runs on or above it: its part
/// there, as `(start, end, crossing point, visible)` (a vertex on the plane counts as above;
/// the crossing point is `a` where the edge does not cross). Written without branches on the
/// GPU, whose lanes would otherwise run every case.
pub fn clip_edge(a: Vec3, b: Vec3, ha: Real, hb: Real) -> (Vec3, Vec3, Vec3, bool) {
    let (a_in, b_in) = (ha >= 0.0, hb >= 0.0);
    // Guards the division of an edge that does not cross (ha − hb may be 0 there).
    let t = if a_in != b_in { ha / (ha - hb) } else { 0.0 };
    let p = a + (b - a) * t;
    (if a_in { a } else { p }, if b_in { b } else { p }, p, a_in || b_in)
}

/// Adds the part of edge `a → b` on or above `acc.n`'s plane.
pub fn add_edge(acc: &mut EdgeSum, a: Vec3, b: Vec3) {
    let (ha, hb) = (acc.n.dot(a), acc.n.dot(b));
    let (start, end, p, visible) = clip_edge(a, b, ha, hb);
    if visible {
        acc.sum += edge_integral(start, end, acc.n);
    }
    track_crossing(acc, p, ha >= 0.0, hb >= 0.0);
}

/// Records where a boundary edge from a point above (`a_in`) or below leaves or enters at `p`.
pub fn track_crossing(acc: &mut EdgeSum, p: Vec3, a_in: bool, b_in: bool) {
    if a_in && !b_in {
        acc.exit = p;
    }
    if b_in && !a_in {
        acc.entry = p;
    }
    acc.crossed = acc.crossed || a_in != b_in;
}

/// `∫ max(n·ω, 0) dω` of the polygon fed to `acc`, in steradians: Lambert's formula
/// `½ Σ θᵢ (n·Γᵢ)` (`Γᵢ` the unit normal of edge `i`'s great circle), the plane's edge closed.
/// `π` for a polygon covering the whole upper hemisphere.
pub fn edge_sum_cosine(acc: &EdgeSum) -> Real {
    let closing = if acc.crossed { edge_integral(acc.exit, acc.entry, acc.n) } else { 0.0 };
    // Guards winding or rounding turning a vanishing polygon slightly negative.
    (0.5 * (acc.sum + closing)).max(0.0)
}

/// Feeds the convex polygon `q` (a quad, or a sphere light's octagon) to `acc`, clipped first
/// to the heights `h` (`h[i]` the height of `q[i]` above a second plane, which maps linearly with
/// `q`): the polygon cut by both planes (`add_clipped_quad` and `add_clipped_octagon` in WGSL).
pub fn add_clipped_polygon<const N: usize>(acc: &mut EdgeSum, q: &[Vec3; N], h: &[Real; N]) {
    let mut first = EdgeSum::new(Vec3::ZERO);
    for i in 0..N {
        let (a, b, ha, hb) = (q[i], q[(i + 1) % N], h[i], h[(i + 1) % N]);
        // An edge wholly below comes out as a point (start = end), which adds nothing.
        let (start, end, p, _) = clip_edge(a, b, ha, hb);
        add_edge(acc, start, end);
        track_crossing(&mut first, p, ha >= 0.0, hb >= 0.0);
    }
    // Without a crossing, exit = entry = 0: an empty edge.
    add_edge(acc, first.exit, first.entry);
}

/// `∫ max(n·ω, 0) dω` over the quad `p` (directions from the point) clipped to `n·ω ≥ 0`.
pub fn polygon_cosine(p: &[Vec3; 4], n: Vec3) -> Real {
    // The common case, wholly above: no clipping.
    if p.iter().all(|&c| n.dot(c) >= 0.0) {
        return unclipped_cosine(p, n);
    }
    let mut acc = EdgeSum::new(n);
    for i in 0..4 {
        add_edge(&mut acc, p[i], p[(i + 1) % 4]);
    }
    edge_sum_cosine(&acc)
}

/// Lambert's formula over the polygon `p`, wholly on or above `n·ω = 0`: `½ Σ θᵢ (n·Γᵢ)`
/// (`quad_cosine` and `octagon_cosine` in WGSL).
pub fn unclipped_cosine<const N: usize>(p: &[Vec3; N], n: Vec3) -> Real {
    let mut sum: Real = 0.0;
    for i in 0..N {
        sum += edge_integral(p[i], p[(i + 1) % N], n);
    }
    // Guards rounding turning a vanishing polygon slightly negative.
    (0.5 * sum).max(0.0)
}

/// The diffuse factor `E = ∫_P max(n·ω, 0) dω` of a rect light at `x` (0 behind it).
pub fn rect_diffuse(light: &RectLight, x: Vec3, n: Vec3) -> Real {
    if !rect_faces(light, x) {
        return 0.0;
    }
    polygon_cosine(&rect_corners(light, x), n)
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
    ltc_polygon(table, &rect_corners(light, x), n, v, shininess)
}

/// `norm · E(M⁻¹ (P ∩ H)) / π` for the convex polygon `corners` (relative to the shaded point;
/// `ltc_quad` and `ltc_octagon` in WGSL).
pub fn ltc_polygon<const N: usize>(table: &[Vec4], corners: &[Vec3; N], n: Vec3, v: Vec3, shininess: Real) -> Real {
    let cos_view = n.dot(v);
    // Guards v ∥ n: the lobe is symmetric about n, any tangent will do.
    let t = super::maths::normalize_or(v - n * cos_view, perpendicular(n));
    let b = n.cross(t);
    let (m, norm) = ltc_lookup(table, shininess, cos_view);
    let mut q = [Vec3::ZERO; N];
    let mut h: [Real; N] = [0.0; N];
    for i in 0..N {
        let c = corners[i];
        let (lx, ly, lz) = (c.dot(t), c.dot(b), c.dot(n));
        q[i] = Vec3::new(m.x * lx + m.y * lz, ly, m.z * lx + m.w * lz);
        // Clipped to the surface's horizon (heights n·c, carried through the linear map), then
        // to the clamped cosine's.
        h[i] = lz;
    }
    let pi = ::core::f64::consts::PI as Real;
    // The common case, wholly above both horizons: no clipping.
    if h.iter().all(|&h| h >= 0.0) && q.iter().all(|c| c.z >= 0.0) {
        return norm * unclipped_cosine(&q, Vec3::Z) / pi;
    }
    let mut acc = EdgeSum::new(Vec3::Z);
    add_clipped_polygon(&mut acc, &q, &h);
    norm * edge_sum_cosine(&acc) / pi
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

/// A sphere light: radiance `L` over the sphere `|p − centre| = radius`, towards `x` scaled by its
/// cone's factor at `x` ([`sphere_cone`]; a spot light with a radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereLight {
    /// Centre.
    pub centre: Vec3,
    /// Radius, > 0.
    pub radius: Real,
    /// `L`, the radiance of its surface.
    pub radiance: Vec3,
    /// The cone it shines into ([`SphereCone::ALL`]: everywhere).
    pub cone: SphereCone,
}

/// A sphere light's cone, as a spot light's: axis (unit, away from the light), cosines of the
/// cutoff and the inner angle, spot exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereCone {
    /// Unit axis.
    pub axis: Vec3,
    /// `cos` of the cutoff.
    pub cos_cutoff: Real,
    /// `cos` of the inner angle (the cutoff's: a hard edge).
    pub cos_inner: Real,
    /// Spot exponent.
    pub exponent: Real,
}

impl SphereCone {
    /// No cone: the factor is exactly 1 in every direction (`cos φ ≥ −2`, `cos⁰ φ = 1`, no edge).
    pub const ALL: Self = Self { axis: Vec3::NEG_Y, cos_cutoff: -2.0, cos_inner: -2.0, exponent: 0.0 };
}

/// The factor on a sphere light's radiance towards `x`: its cone's `spot_cone` at the direction
/// from its centre to `x` (`x` at the centre: on the axis); exactly 1 for [`SphereCone::ALL`].
pub fn sphere_cone(light: &SphereLight, x: Vec3) -> Real {
    let c = &light.cone;
    let l = super::maths::normalize_or(light.centre - x, -c.axis);
    super::maths::spot_cone(-l.dot(c.axis), c.cos_cutoff, c.cos_inner, c.exponent)
}

/// The diffuse factor `E = ∫_cap max(n·ω, 0) dω` of a sphere light at `x`, exactly: with `σ` the
/// cap's half-angle (`sin σ = r/d`) and `θ` its centre's angle from `n`, `π sin²σ cos θ` where the
/// cap is wholly above the horizon (`cos²θ > sin²σ`, `θ < π/2`), else (cut by it, Snyder 1996)
/// `sin²σ (cos θ acos y − x sin θ √(1 − y²)) + atan(sin θ √(1 − y²) / x)`, `x = cot σ`,
/// `y = −x cot θ`; `π` with `x` inside the sphere.
pub fn sphere_diffuse(light: &SphereLight, x: Vec3, n: Vec3) -> Real {
    let to = light.centre - x;
    let d2 = to.dot(to);
    let r2 = light.radius * light.radius;
    let pi = ::core::f64::consts::PI as Real;
    // Guards a receiver inside (or on) the sphere: the light fills its hemisphere.
    if !(d2 > r2) {
        return pi;
    }
    let sin2 = r2 / d2;
    let cos_t = (n.dot(to) / d2.sqrt()).clamp(-1.0, 1.0);
    if cos_t * cos_t > sin2 {
        return if cos_t > 0.0 { pi * sin2 * cos_t } else { 0.0 };
    }
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    // cot σ = √(d² − r²) / r (not √(1/sin²σ − 1), which overflows for tiny spheres).
    let cot_s = (d2 - r2).sqrt() / light.radius;
    // sin θ ≥ cos σ > 0 here, so y is finite and within [−1, 1] but for rounding.
    let y = (-cot_s * cos_t / sin_t).clamp(-1.0, 1.0);
    let root = (1.0 - y * y).max(0.0).sqrt();
    let s = sin_t * root;
    let e = sin2 * (cos_t * edge_angle(root, y) - cot_s * s) + edge_angle(s, cot_s);
    e.max(0.0)
}

/// The sphere light's cap as an octagon of the same area in the plane through its centre
/// perpendicular to the view of it (circumradius `1.0539 · d tan σ`), relative to `x` and wound
/// as [`rect_corners`], for the LTC specular.
pub fn sphere_octagon(light: &SphereLight, x: Vec3) -> [Vec3; 8] {
    let c = light.centre - x;
    let d2 = c.dot(c);
    let axis = c / d2.sqrt();
    let u = perpendicular(axis);
    let w = u.cross(axis);
    let rho = crate::lighting::constants::OCTAGON_SCALE as Real
        * light.radius
        * (d2 / (d2 - light.radius * light.radius)).sqrt();
    let k = ::core::f64::consts::FRAC_1_SQRT_2 as Real;
    let ring = [(1.0, 0.0), (k, -k), (0.0, -1.0), (-k, -k), (-1.0, 0.0), (-k, k), (0.0, 1.0), (k, k)];
    ring.map(|(a, b): (Real, Real)| c + (u * a + w * b) * rho)
}

/// The specular factor of a sphere light at `x`: the LTC over [`sphere_octagon`]; inside the
/// sphere, the lobe's whole integral.
pub fn sphere_specular(light: &SphereLight, table: &[Vec4], x: Vec3, n: Vec3, v: Vec3, shininess: Real) -> Real {
    let to = light.centre - x;
    // Guards a receiver inside (or on) the sphere: every direction sees the light.
    if !(to.dot(to) > light.radius * light.radius) {
        return ltc_lookup(table, shininess, n.dot(v)).1;
    }
    ltc_polygon(table, &sphere_octagon(light, x), n, v, shininess)
}

/// A sphere light's contribution at `x`: `L c ⊙ (R_d E + R_s S)` (`S` only with a specular colour,
/// `c` its cone's factor).
pub fn sphere_contribution(
    material: &super::maths::Material,
    light: &SphereLight,
    table: &[Vec4],
    x: Vec3,
    n: Vec3,
    v: Vec3,
) -> Vec3 {
    // Guards the table lookup of materials without specular.
    if material.specular == Vec3::ZERO {
        return sphere_contribution_diffuse(material, light, x, n);
    }
    let cone = sphere_cone(light, x);
    // Guards the work outside a cone: nothing arrives.
    if cone == 0.0 {
        return Vec3::ZERO;
    }
    let reflected = material.diffuse * sphere_diffuse(light, x, n)
        + material.specular * sphere_specular(light, table, x, n, v, material.shininess);
    super::maths::scale_radiance(light.radiance * cone, reflected)
}

/// A sphere light's diffuse contribution alone: `L c ⊙ R_d E`, `c` its cone's factor.
pub fn sphere_contribution_diffuse(material: &super::maths::Material, light: &SphereLight, x: Vec3, n: Vec3) -> Vec3 {
    let cone = sphere_cone(light, x);
    super::maths::scale_radiance(light.radiance * cone, material.diffuse * sphere_diffuse(light, x, n))
}

/// A one-sided disc light: the disc of `radius` about `centre` perpendicular to its unit
/// `normal`, emitting radiance `L` to the side `normal` points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscLight {
    /// Centre.
    pub centre: Vec3,
    /// Unit normal, towards the side it emits to.
    pub normal: Vec3,
    /// Radius, > 0.
    pub radius: Real,
    /// `L`, the radiance of its surface.
    pub radiance: Vec3,
}

/// Whether `x` lies strictly on the side the disc emits to.
pub fn disc_faces(light: &DiscLight, x: Vec3) -> bool {
    (x - light.centre).dot(light.normal) > 0.0
}

/// `atan(z) / z`, 1 at `z = 0` (its limit): through [`edge_angle`]'s polynomial (relative
/// precision kept for small `z`; no reliance on a GPU's own `atan`).
pub fn atan_ratio(z: Real) -> Real {
    let a = z.abs();
    if a == 0.0 { 1.0 } else { edge_angle(a, 1.0) / a }
}

/// `ln(1 + z) / z`, 1 at `z = 0`, `z > −1`: the series `1 − z/2 + z²/3 − z³/4` for `|z| < 1/64`
/// (within 1.2·10⁻⁸ relative; WGSL bounds `log` only absolutely, so `ln(u)/(u − 1)` would lose small `z`'s
/// digits on some GPUs), else `ln(u)/(u − 1)` with `u = 1 + z`.
pub fn log_ratio(z: Real) -> Real {
    if z.abs() < 1.0 / 64.0 {
        return 1.0 - z * (0.5 - z * (1.0 / 3.0 - z * 0.25));
    }
    let u = 1.0 + z;
    u.ln() / (u - 1.0)
}

/// The diffuse factor `E = ∫_disc max(n·ω, 0) dω` of a disc light at `x`, in closed form
/// (0 behind it). Lambert's formula along the disc's rim `r(t) = d + R (cos t u + sin t v)`
/// (`d = centre − x`, `u` along `d`'s part in the disc's plane, `v = u × N`):
/// `E = ½ ∫ n·(r × r′) / |r|² dt` over the rim's part above the horizon, plus the horizon's
/// chord `θ (n·Γ)` where the horizon cuts the disc. With `|r|² = A + B cos t`
/// (`A = |d|² + R²`, `B = 2R|d_∥|`) and `n·(r × r′) = P + Q_c cos t + Q_s sin t`
/// (`P = −R² n·N`, `Q_c = R n·(d × v)`, `Q_s = −R n·(d × u)`) the three integrals are
/// elementary: `∫ 1/(A + B cos t) = h(t)/D`, `h(t) = t + 2 atan(β sin t / (1 − β cos t))`
/// (continuous; `D = √(A² − B²)`, `β = −2B / (√(A − B) + √(A + B))²`), `∫ cos t/(A + B cos t)`
/// `= (t − A h(t)/D) / B` and `∫ sin t/(A + B cos t) = −ln(A + B cos t) / B`, each written
/// without the `1/B` that fails on the disc's axis. Unclipped, `E = (π/D)(P − Q_c B/(A + D))`:
/// `π R²/(h² + R²)` on the axis facing it.
pub fn disc_diffuse(light: &DiscLight, x: Vec3, n: Vec3) -> Real {
    if !disc_faces(light, x) {
        return 0.0;
    }
    let (r, normal) = (light.radius, light.normal);
    let d = light.centre - x;
    let height = normal.dot(d);
    // Projected twice: near the axis the first projection's rounding is as large as what is
    // left, and u must lie in the disc's plane.
    let along = d - normal * height;
    let along = along - normal * normal.dot(along);
    let rho = along.length();
    // Guards the disc's axis (no in-plane part): any u in the plane will do.
    let u = if rho > 0.0 { along / rho } else { perpendicular(normal) };
    let v = u.cross(normal);
    let (nu, nv, nd) = (n.dot(u), n.dot(v), n.dot(d));
    let m = (nu * nu + nv * nv).sqrt();
    // Wholly below the horizon (a receiver facing away, or edge-on to a disc in its plane).
    if nd <= -r * m {
        return 0.0;
    }
    let minus = (rho - r) * (rho - r) + height * height;
    let plus = (rho + r) * (rho + r) + height * height;
    let (a, b) = (d.dot(d) + r * r, 2.0 * r * rho);
    let root = (minus * plus).sqrt();
    let p = -r * r * n.dot(normal);
    let (qc, qs) = (r * n.dot(d.cross(v)), -r * n.dot(d.cross(u)));
    // The common case, wholly above the horizon: the whole rim, no trigonometry.
    if nd >= r * m {
        let pi = ::core::f64::consts::PI as Real;
        return (pi / root * (p - qc * b / (a + root))).max(0.0);
    }
    let arc = disc_arc(d, (u, v), r, n, (nd, m));
    let (sm, sp) = (minus.sqrt(), plus.sqrt());
    let kappa = 2.0 / ((sm + sp) * (sm + sp));
    let dg = disc_rim_term(arc.end, kappa, b) - disc_rim_term(arc.start, kappa, b);
    let j0 = (arc.span + 2.0 * b * dg) / root;
    let j1 = -arc.span * b / (root * (a + root)) - 2.0 * a * dg / root;
    let (c1, c2) = (arc.start.x, arc.end.x);
    let q1 = a + b * c1;
    let j2 = -(c2 - c1) / q1 * log_ratio(b * (c2 - c1) / q1);
    (0.5 * (p * j0 + qc * j1 + qs * j2 + arc.chord)).max(0.0)
}

/// `G(t) = atan(β sin t / (1 − β cos t)) / B` of [`disc_diffuse`] (`β = −κB`) at the rim's point
/// `(cos t, sin t)`, finite as `B → 0`: `atan(z)/z · (−κ sin t / q)`, `q = 1 + κ B cos t`,
/// `z = −κ B sin t / q`.
pub fn disc_rim_term(at: Vec2, kappa: Real, b: Real) -> Real {
    let q = 1.0 + kappa * b * at.x;
    atan_ratio(-kappa * b * at.y / q) * (-kappa * at.y / q)
}

/// The rim's part above the horizon ([`disc_arc`]): its ends `(cos t, sin t)` at `t₁` and `t₂`,
/// the angle `t₂ − t₁` it spans, and the horizon chord's term of Lambert's sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscArc {
    /// `(cos t₁, sin t₁)`.
    pub start: Vec2,
    /// `(cos t₂, sin t₂)`.
    pub end: Vec2,
    /// `t₂ − t₁`, in `[0, 2π]`.
    pub span: Real,
    /// The chord's term, from `r(t₂)` back to `r(t₁)`.
    pub chord: Real,
}

/// The rim's part above the horizon `n·ω ≥ 0` where the horizon cuts it (`|n·d| < R m`, `m > 0`):
/// `n·r(t) = n·d + R m cos(t − γ)` (`m = |(n·u, n·v)|`, `γ` its angle) is ≥ 0 on `[γ − b, γ + b]`,
/// `cos b = −n·d / (R m)`. The ends by angle addition from `cos γ = n·u / m`, `sin γ = n·v / m`
/// (no trigonometric call), the span `2b` through [`edge_angle`]; the chord's term of Lambert's
/// sum runs from `r(t₂)` back to `r(t₁)` along the horizon.
pub fn disc_arc(d: Vec3, (u, v): (Vec3, Vec3), r: Real, n: Vec3, (nd, m): (Real, Real)) -> DiscArc {
    let (cg, sg) = (n.dot(u) / m, n.dot(v) / m);
    let ch = (-nd / (r * m)).clamp(-1.0, 1.0);
    let sh = (1.0 - ch * ch).max(0.0).sqrt();
    let start = Vec2::new(cg * ch + sg * sh, sg * ch - cg * sh);
    let end = Vec2::new(cg * ch - sg * sh, sg * ch + cg * sh);
    let at = |e: Vec2| d + (u * e.x + v * e.y) * r;
    DiscArc { start, end, span: 2.0 * edge_angle(sh, ch), chord: edge_integral(at(end), at(start), n) }
}

/// The disc as a regular octagon of its area in its own plane (circumradius `OCTAGON_SCALE · R`,
/// its axes `u = perpendicular(N)`, `N × u`), relative to `x` and wound as [`rect_corners`], for
/// the LTC specular.
pub fn disc_octagon(light: &DiscLight, x: Vec3) -> [Vec3; 8] {
    let c = light.centre - x;
    let u = perpendicular(light.normal);
    let w = light.normal.cross(u);
    let rho = crate::lighting::constants::OCTAGON_SCALE as Real * light.radius;
    let k = ::core::f64::consts::FRAC_1_SQRT_2 as Real;
    let ring = [(1.0, 0.0), (k, -k), (0.0, -1.0), (-k, -k), (-1.0, 0.0), (-k, k), (0.0, 1.0), (k, k)];
    ring.map(|(a, b): (Real, Real)| c + (u * a + w * b) * rho)
}

/// The specular factor of a disc light at `x` (0 behind it): the LTC over [`disc_octagon`].
pub fn disc_specular(light: &DiscLight, table: &[Vec4], x: Vec3, n: Vec3, v: Vec3, shininess: Real) -> Real {
    if !disc_faces(light, x) {
        return 0.0;
    }
    ltc_polygon(table, &disc_octagon(light, x), n, v, shininess)
}

/// A disc light's contribution at `x`: `L ⊙ (R_d E + R_s S)` (`S` only with a specular colour).
pub fn disc_contribution(
    material: &super::maths::Material,
    light: &DiscLight,
    table: &[Vec4],
    x: Vec3,
    n: Vec3,
    v: Vec3,
) -> Vec3 {
    // Guards the table lookup of materials without specular.
    if material.specular == Vec3::ZERO {
        return disc_contribution_diffuse(material, light, x, n);
    }
    let reflected = material.diffuse * disc_diffuse(light, x, n)
        + material.specular * disc_specular(light, table, x, n, v, material.shininess);
    super::maths::scale_radiance(light.radiance, reflected)
}

/// A disc light's diffuse contribution alone: `L ⊙ R_d E`.
pub fn disc_contribution_diffuse(material: &super::maths::Material, light: &DiscLight, x: Vec3, n: Vec3) -> Vec3 {
    super::maths::scale_radiance(light.radiance, material.diffuse * disc_diffuse(light, x, n))
}
