//! Linearly transformed cosines (Heitz et al. 2016) fitted to the Phong and Blinn-Phong lobes,
//! for the specular term of area lights (`area::ltc_specular`).
//!
//! A lobe `f(ω)` (Phong `max(r·ω, 0)^α` with `r` the mirror of `v`, or Blinn-Phong
//! `max(n·h, 0)^α`, both 0 below the horizon `n·ω ≤ 0`) is approximated by `norm · D(ω)`: `norm = ∫ f dω`
//! and `D` the clamped cosine `D₀(ω₀) = max(ω₀.z, 0)/π` moved by a 3×3 matrix `M`
//! (`ω = Mω₀/|Mω₀|`), whose integral over any polygon is the clamped cosine's over `M⁻¹P`.
//!
//! **The table.** Nodes on a grid of `LTC_SHININESS_NODES × LTC_VIEW_NODES`: shininess by
//! `t = log2(1 + α) / log2(1 + 10⁴)` (the lobe's width goes as `1/√α`, so equal steps of `log α`
//! change it by equal ratios; α = 0, the flat lobe, is the first node), the view by
//! `√(1 − cos θ_v)` (denser towards grazing, where clipping changes the lobe fastest). Each node
//! stores `M⁻¹` scaled to `i11 = 1` (the LTC is the same for every multiple of `M`, and a common
//! scale keeps neighbours interpolable) and `norm`.
//!
//! **The fit.** In the frame `n = z`, `v = (sin θ_v, 0, cos θ_v)`: `M = [X Y Z] · [[a, 0, b], [0, c, 0], [0, 0, 1]]`
//! with `Z` the lobe's mean direction and `X` in the plane of `n` and `v`; `(ln a, ln c, b)` minimise
//! the triangular discrimination `∫ (D − f/norm)² / (D + f/norm) dω` (scale-free in α, at most 2)
//! with `D` taken as 0 below the horizon (where the light's polygon is clipped before the
//! transform: the LTC's own support, a half-space, cannot be the lobe's lune `n·ω > 0, r·ω > 0`;
//! a fourth parameter, `M`'s `d` tilting `X` towards `Z`, was tried and drew the example worse),
//! estimated with fixed stratified samples from both the lobe and `D` (multiple importance
//! sampling), by Nelder–Mead from the previous view angle's fit (the first from a scan of widths).
//! `cargo run --release --example fit_ltc` writes `assets/ltc/{phong,blinn}.txt`.

use glam::{DMat3, DVec3};
use std::f64::consts::PI;

use crate::lighting::constants::{LTC_MAX_SHININESS, LTC_SHININESS_NODES, LTC_VIEW_NODES};

/// Which specular lobe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lobe {
    /// `max(r·ω, 0)^α`, `r = 2(n·v)n − v`.
    Phong,
    /// `max(n·h, 0)^α`, `h = (ω + v)/|ω + v|`.
    Blinn,
}

impl Lobe {
    /// The file name of its table under `assets/ltc/`.
    pub fn file_name(self) -> &'static str {
        match self {
            Lobe::Phong => "phong.txt",
            Lobe::Blinn => "blinn.txt",
        }
    }
}

/// The shininess of table row `i`: `2^(t · log2(1 + 10⁴)) − 1`, `t = i / (rows − 1)`.
pub fn node_shininess(i: usize) -> f64 {
    let t = i as f64 / (LTC_SHININESS_NODES - 1) as f64;
    (t * (1.0 + LTC_MAX_SHININESS).log2()).exp2() - 1.0
}

/// The view cosine of table column `j`: `1 − s²`, `s = j / (columns − 1)`, kept off exact
/// grazing (`cos θ_v ≥ 10⁻³`, where the lobe's frame is still defined).
pub fn node_cos_view(j: usize) -> f64 {
    let s = j as f64 / (LTC_VIEW_NODES - 1) as f64;
    (1.0 - s * s).max(1e-3)
}

/// The lobe at direction `w` (unit) for view `v`, in the frame `n = z`.
pub fn lobe_value(lobe: Lobe, alpha: f64, v: DVec3, w: DVec3) -> f64 {
    if !(w.z > 0.0) {
        return 0.0;
    }
    let base = match lobe {
        Lobe::Phong => DVec3::new(-v.x, -v.y, v.z).dot(w),
        Lobe::Blinn => (w + v).try_normalize().map_or(0.0, |h| h.z),
    };
    power(base, alpha)
}

/// `max(x, 0)^α` with `0^0 = 1`.
fn power(x: f64, alpha: f64) -> f64 {
    if alpha == 0.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x.powf(alpha)
    }
}

/// A unit vector `(sin ψ cos φ, sin ψ sin φ, cos ψ)` about `axis`.
fn about(axis: DVec3, cos_psi: f64, phi: f64) -> DVec3 {
    let (t, b) = axis.any_orthonormal_pair();
    let sin_psi = (1.0 - cos_psi * cos_psi).max(0.0).sqrt();
    (t * phi.cos() + b * phi.sin()) * sin_psi + axis * cos_psi
}

/// A direction from the lobe's own sampler (`cos ψ = u^(1/(α+1))` about `r`, or about `n` for the
/// half vector), for `u` in `[0, 1)²`. At α = 0 the Phong lobe is 1 over the whole upper
/// hemisphere (`0⁰ = 1`, as the renderer takes it), so it is sampled uniformly about `n`.
fn lobe_sample(lobe: Lobe, alpha: f64, v: DVec3, u: (f64, f64)) -> DVec3 {
    let cos_psi = u.0.powf(1.0 / (alpha + 1.0));
    let phi = 2.0 * PI * u.1;
    match lobe {
        Lobe::Phong if alpha == 0.0 => about(DVec3::Z, cos_psi, phi),
        Lobe::Phong => about(DVec3::new(-v.x, -v.y, v.z), cos_psi, phi),
        Lobe::Blinn => {
            let h = about(DVec3::Z, cos_psi, phi);
            h * (2.0 * v.dot(h)) - v
        }
    }
}

/// The lobe sampler's density at `w` (per steradian).
fn lobe_pdf(lobe: Lobe, alpha: f64, v: DVec3, w: DVec3) -> f64 {
    let k = (alpha + 1.0) / (2.0 * PI);
    match lobe {
        Lobe::Phong if alpha == 0.0 => {
            if w.z > 0.0 {
                k
            } else {
                0.0
            }
        }
        Lobe::Phong => k * power(DVec3::new(-v.x, -v.y, v.z).dot(w), alpha),
        Lobe::Blinn => match (w + v).try_normalize() {
            Some(h) if h.z > 0.0 && v.dot(h) > 0.0 => k * power(h.z, alpha) / (4.0 * v.dot(h)),
            _ => 0.0,
        },
    }
}

/// The LTC's density at unit `w`: `D₀(M⁻¹w/|M⁻¹w|) · |det M⁻¹| / |M⁻¹w|³`.
pub fn ltc_density(inverse: &DMat3, w: DVec3) -> f64 {
    let o = *inverse * w;
    let l = o.length();
    (o.z / l).max(0.0) / PI * inverse.determinant().abs() / (l * l * l)
}

/// Stratified sample points: the midpoints of a `k × k` grid on the unit square.
fn grid(k: usize) -> Vec<(f64, f64)> {
    (0..k * k).map(|i| (((i / k) as f64 + 0.5) / k as f64, ((i % k) as f64 + 0.5) / k as f64)).collect()
}

/// Samples per side of the fit's stratified grids.
const FIT_GRID: usize = 40;
/// Samples per side of the grid that integrates a node's `norm` (finer: the horizon is a jump in
/// the lobe sampler's coordinates, which a coarse grid resolves to a side's fraction).
const NORM_GRID: usize = 400;

/// One table node's fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// `(a, c, b)` of `M`'s shape (see the module's documentation).
    pub params: [f64; 3],
    /// `[i00, i02, i20, i22]` of `M⁻¹`, scaled to `i11 = 1`.
    pub inverse: [f64; 4],
    /// `∫ f dω` (sr).
    pub norm: f64,
    /// The triangular discrimination reached (0: exact; 2: disjoint).
    pub error: f64,
}

/// What one node's fit works with: the lobe, the view, its samples, norm and mean direction.
struct Target {
    lobe: Lobe,
    alpha: f64,
    v: DVec3,
    samples: Vec<DVec3>,
    cosines: Vec<DVec3>,
    norm: f64,
    mean: DVec3,
}

impl Target {
    fn new(lobe: Lobe, alpha: f64, cos_view: f64) -> Self {
        let v = DVec3::new((1.0 - cos_view * cos_view).max(0.0).sqrt(), 0.0, cos_view);
        let points = grid(FIT_GRID);
        let samples: Vec<DVec3> = points.iter().map(|&u| lobe_sample(lobe, alpha, v, u)).collect();
        let (mut norm, mut mean) = (0.0, DVec3::ZERO);
        let fine = grid(NORM_GRID);
        for w in fine.iter().map(|&u| lobe_sample(lobe, alpha, v, u)) {
            let pdf = lobe_pdf(lobe, alpha, v, w);
            if pdf > 0.0 {
                let weight = lobe_value(lobe, alpha, v, w) / pdf;
                norm += weight;
                mean += w * weight;
            }
        }
        norm /= fine.len() as f64;
        // The mean direction, kept in the plane of n and v and above the horizon.
        let mean = DVec3::new(mean.x, 0.0, mean.z.max(1e-4)).normalize();
        let cosines = points
            .iter()
            .map(|&(u1, u2)| {
                let r = u1.sqrt();
                DVec3::new(r * (2.0 * PI * u2).cos(), r * (2.0 * PI * u2).sin(), (1.0 - u1).max(0.0).sqrt())
            })
            .collect();
        Self { lobe, alpha, v, samples, cosines, norm, mean }
    }

    /// `M` for shape `(a, c, b)`.
    fn matrix(&self, [a, c, b]: [f64; 3]) -> DMat3 {
        let z = self.mean;
        let x = DVec3::new(z.z, 0.0, -z.x);
        DMat3::from_cols(x * a, DVec3::Y * c, x * b + z)
    }

    /// The triangular discrimination between `D_M` and `f / norm` (MIS over both samplers).
    fn error(&self, params: [f64; 3]) -> f64 {
        let m = self.matrix(params);
        let inverse = m.inverse();
        if !inverse.is_finite() || self.norm <= 0.0 {
            return f64::INFINITY;
        }
        // The LTC above the horizon only: the light's polygon is clipped to it before the transform.
        let term = |w: DVec3| {
            let density = ltc_density(&inverse, w);
            let d = if w.z > 0.0 { density } else { 0.0 };
            let f = lobe_value(self.lobe, self.alpha, self.v, w) / self.norm;
            let q = 0.5 * (density + lobe_pdf(self.lobe, self.alpha, self.v, w));
            if d + f > 0.0 && q > 0.0 { (d - f) * (d - f) / (d + f) / q } else { 0.0 }
        };
        let from_lobe: f64 = self.samples.iter().map(|&w| term(w)).sum();
        let from_ltc: f64 = self.cosines.iter().map(|&o| term((m * o).normalize())).sum();
        (from_lobe + from_ltc) / (2 * self.samples.len()) as f64
    }

    fn fit(&self, start: [f64; 3]) -> Fit {
        let cost = |x: [f64; 3]| self.error([x[0].exp(), x[1].exp(), x[2]]);
        let x = nelder_mead(cost, [start[0].ln(), start[1].ln(), start[2]], [0.3, 0.3, 0.2], 600);
        let params = [x[0].exp(), x[1].exp(), x[2]];
        let inverse = self.matrix(params).inverse();
        let s = 1.0 / inverse.y_axis.y;
        let inverse = [inverse.x_axis.x * s, inverse.z_axis.x * s, inverse.x_axis.z * s, inverse.z_axis.z * s];
        Fit { params, inverse, norm: self.norm, error: self.error(params) }
    }
}

/// Fits node `(α, cos θ_v)` starting from shape `start` (`None`: the best of a scan of widths).
pub fn fit(lobe: Lobe, alpha: f64, cos_view: f64, start: Option<[f64; 3]>) -> Fit {
    let target = Target::new(lobe, alpha, cos_view);
    let start = start.unwrap_or_else(|| {
        let widths = (0..40).map(|k| 10f64.powf(-3.0 + 4.0 * k as f64 / 39.0));
        let scored = widths.map(|s| (target.error([s, s, 0.0]), s));
        let best = scored.fold((f64::INFINITY, 1.0), |a, b| if b.0 < a.0 { b } else { a });
        [best.1, best.1, 0.0]
    });
    target.fit(start)
}

/// One table row: every view angle of shininess row `i`, each fit started from the previous.
pub fn fit_row(lobe: Lobe, i: usize) -> Vec<Fit> {
    let alpha = node_shininess(i);
    let mut row: Vec<Fit> = Vec::with_capacity(LTC_VIEW_NODES as usize);
    for j in 0..LTC_VIEW_NODES as usize {
        let start = row.last().map(|f| f.params);
        row.push(fit(lobe, alpha, node_cos_view(j), start));
    }
    row
}

/// Nelder–Mead minimisation of `f` from `x0` with initial steps `step`, at most `iterations`.
fn nelder_mead(f: impl Fn([f64; 3]) -> f64, x0: [f64; 3], step: [f64; 3], iterations: usize) -> [f64; 3] {
    let mut simplex: Vec<([f64; 3], f64)> = (0..4)
        .map(|k| {
            let mut x = x0;
            if k > 0 {
                x[k - 1] += step[k - 1];
            }
            (x, f(x))
        })
        .collect();
    let lerp = |a: [f64; 3], b: [f64; 3], t: f64| {
        [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
    };
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if (simplex[3].1 - simplex[0].1).abs() <= 1e-12 * simplex[0].1.abs().max(1e-30) {
            break;
        }
        let c = (0..3).fold([0.0; 3], |s, k| lerp(s, simplex[k].0, 1.0 / (k as f64 + 1.0)));
        let worst = simplex[3];
        let reflected = lerp(worst.0, c, 2.0);
        let fr = f(reflected);
        if fr < simplex[0].1 {
            let expanded = lerp(worst.0, c, 3.0);
            let fe = f(expanded);
            simplex[3] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[2].1 {
            simplex[3] = (reflected, fr);
        } else {
            let contracted = lerp(worst.0, c, if fr < worst.1 { 1.5 } else { 0.5 });
            let fc = f(contracted);
            if fc < worst.1.min(fr) {
                simplex[3] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for p in simplex.iter_mut().skip(1) {
                    p.0 = lerp(best, p.0, 0.5);
                    p.1 = f(p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex[0].0
}

/// A table file's text: a header, then one line per node
/// `i j alpha cos_view i00 i02 i20 i22 norm error a c b`.
pub fn table_text(lobe: Lobe, rows: &[Vec<Fit>]) -> String {
    let mut s = format!(
        "# LTC table for the {lobe:?} lobe: written by `cargo run --release --example fit_ltc` (src/lighting/ltc.rs).\n\
         # {} shininess rows (log2(1 + alpha) / log2(1 + {LTC_MAX_SHININESS})) x {} view columns (sqrt(1 - cos_view)).\n\
         # i j alpha cos_view i00 i02 i20 i22 norm error a c b\n",
        LTC_SHININESS_NODES, LTC_VIEW_NODES
    );
    for (i, row) in rows.iter().enumerate() {
        for (j, f) in row.iter().enumerate() {
            let [i00, i02, i20, i22] = f.inverse;
            let [a, c, b] = f.params;
            let (alpha, cv, norm, err) = (node_shininess(i), node_cos_view(j), f.norm, f.error);
            s += &format!(
                "{i} {j} {alpha:?} {cv:?} {i00:?} {i02:?} {i20:?} {i22:?} {norm:?} {err:?} {a:?} {c:?} {b:?}\n"
            );
        }
    }
    s
}

/// A table file's nodes in row order: `[i00, i02, i20, i22, norm, error, a, c, b]` each.
pub fn parse_table(text: &str) -> Vec<[f64; 9]> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut node = [0.0; 9];
            for (slot, word) in node.iter_mut().zip(l.split_whitespace().skip(4)) {
                *slot = word.parse().unwrap_or(f64::NAN);
            }
            node
        })
        .collect()
}

/// The shipped table of `lobe` (`assets/ltc/`), as its nodes.
pub fn shipped(lobe: Lobe) -> &'static [[f64; 9]] {
    static PHONG: std::sync::OnceLock<Vec<[f64; 9]>> = std::sync::OnceLock::new();
    static BLINN: std::sync::OnceLock<Vec<[f64; 9]>> = std::sync::OnceLock::new();
    match lobe {
        Lobe::Phong => PHONG.get_or_init(|| parse_table(include_str!("../../assets/ltc/phong.txt"))),
        Lobe::Blinn => BLINN.get_or_init(|| parse_table(include_str!("../../assets/ltc/blinn.txt"))),
    }
}

/// The shipped table as the GPU holds it: per node `[i00, i02, i20, i22]` then `[norm, 0, 0, 0]`.
pub fn gpu_table(lobe: Lobe) -> Vec<[f32; 4]> {
    shipped(lobe)
        .iter()
        .flat_map(|n| [[n[0] as f32, n[1] as f32, n[2] as f32, n[3] as f32], [n[4] as f32, 0.0, 0.0, 0.0]])
        .collect()
}
