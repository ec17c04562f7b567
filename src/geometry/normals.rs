//! Normals three ways — plane normals of triangles, gradients of implicit
//! surfaces, cross products of parametric derivatives — each robust where its
//! formula degenerates, plus smooth vertex normals and repair of input normals.

use super::CpuMesh;
use glam::{DVec3, Vec3};

/// What normal computation did with degenerate input.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NormalReport {
    /// Zero-area triangles (collinear or coincident vertices): dropped or skipped.
    pub degenerate_triangles: usize,
    /// Input normals that were zero, NaN or infinite, replaced by a computed normal.
    pub repaired_normals: usize,
    /// Input normals that were finite but not unit length, renormalised.
    pub renormalised_normals: usize,
}

impl std::ops::AddAssign for NormalReport {
    fn add_assign(&mut self, o: Self) {
        self.degenerate_triangles += o.degenerate_triangles;
        self.repaired_normals += o.repaired_normals;
        self.renormalised_normals += o.renormalised_normals;
    }
}

/// Unit plane normal of the triangle `p0 p1 p2` wound counter-clockwise seen from the
/// side it faces: `n = v/|v|` with `v = (p1 − p0) × (p2 − p0) = −(p2 − p0) × (p1 − p0)`
/// (the formula `(p2 − p0) × (p1 − p0)` is the normal of clockwise winding).
/// `None` for a zero-area triangle, judged relative to its edge lengths so it works
/// at any scene scale.
pub fn plane_normal(p0: DVec3, p1: DVec3, p2: DVec3) -> Option<DVec3> {
    let (e1, e2) = (p1 - p0, p2 - p0);
    let v = e1.cross(e2);
    let len = v.length();
    // Guards zero-area and sliver triangles whose cross product is rounding noise.
    if !(len > 1e-12 * e1.length() * e2.length()) || !len.is_finite() {
        return None;
    }
    Some(v / len)
}

fn vertex(mesh: &CpuMesh, tri: &[u32], k: usize) -> DVec3 {
    mesh.positions[tri[k] as usize].as_dvec3()
}

/// The mesh unwelded so each triangle carries its plane normal (flat shading);
/// zero-area triangles are dropped and counted.
pub fn flat_mesh(mesh: &CpuMesh) -> (CpuMesh, NormalReport) {
    let mut out = CpuMesh::default();
    let mut report = NormalReport::default();
    for tri in mesh.indices.chunks_exact(3) {
        let p = [0, 1, 2].map(|k| vertex(mesh, tri, k));
        let Some(n) = plane_normal(p[0], p[1], p[2]) else {
            report.degenerate_triangles += 1;
            continue;
        };
        let idx = [0, 1, 2].map(|k| out.copy_vertex(mesh, tri[k], n.as_vec3()));
        out.indices.extend_from_slice(&idx);
    }
    (out, report)
}

/// The interior angle at `a` of the triangle `a b c` (radians), 0 if degenerate.
fn corner_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (u, v) = ((b - a).normalize_or_zero(), (c - a).normalize_or_zero());
    u.dot(v).clamp(-1.0, 1.0).acos()
}

/// Smooth vertex normals for a mesh without normals: the angle-weighted average of
/// the adjacent faces' plane normals. With `crease_deg`, a vertex is split where
/// adjacent faces meet at more than that angle, so sharp edges stay sharp.
/// Zero-area triangles contribute nothing and are counted; a vertex with no usable
/// face gets +Y and counts as repaired.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32], crease_deg: Option<f64>) -> (CpuMesh, NormalReport) {
    let mut report = NormalReport::default();
    let faces: Vec<Option<DVec3>> = indices
        .chunks_exact(3)
        .map(|t| {
            let n = plane_normal(
                positions[t[0] as usize].as_dvec3(),
                positions[t[1] as usize].as_dvec3(),
                positions[t[2] as usize].as_dvec3(),
            );
            report.degenerate_triangles += n.is_none() as usize;
            n
        })
        .collect();
    // Incident (face, corner angle) lists per vertex.
    let mut incident: Vec<Vec<(usize, f64)>> = vec![Vec::new(); positions.len()];
    for (f, t) in indices.chunks_exact(3).enumerate() {
        if faces[f].is_none() {
            continue;
        }
        for k in 0..3 {
            let p = |j: usize| positions[t[(k + j) % 3] as usize].as_dvec3();
            incident[t[k] as usize].push((f, corner_angle(p(0), p(1), p(2))));
        }
    }
    let cos_crease = crease_deg.map(|d| d.to_radians().cos());
    let mut out = CpuMesh { indices: Vec::with_capacity(indices.len()), ..Default::default() };
    // Per (vertex, face): the output vertex index.
    let mut corner_vertex = vec![u32::MAX; indices.len()];
    for (v, list) in incident.iter().enumerate() {
        let mut made: Vec<(DVec3, u32)> = Vec::new();
        for &(f, _) in list {
            let nf = faces[f].unwrap_or(DVec3::Y);
            let sum: DVec3 = list
                .iter()
                .filter(|(g, _)| cos_crease.is_none_or(|c| faces[*g].unwrap_or(DVec3::Y).dot(nf) >= c))
                .map(|&(g, angle)| faces[g].unwrap_or(DVec3::Y) * angle)
                .sum();
            let n = crate::lighting::f64::normalize_or(sum, nf);
            let index = match made.iter().find(|(m, _)| m.abs_diff_eq(n, 1e-9)) {
                Some(&(_, i)) => i,
                None => {
                    let i = out.push_vertex(positions[v], n.as_vec3());
                    made.push((n, i));
                    i
                }
            };
            let k = (0..3).find(|&k| indices[f * 3 + k] as usize == v).unwrap_or(0);
            corner_vertex[f * 3 + k] = index;
        }
    }
    for (f, face) in faces.iter().enumerate() {
        if face.is_some() {
            out.indices.extend_from_slice(&corner_vertex[f * 3..f * 3 + 3]);
        }
    }
    report.repaired_normals += incident.iter().filter(|l| l.is_empty()).count();
    (out, report)
}

/// Repairs input normals in place: zero, NaN or infinite ones become `fallback(i)`
/// (counted as repaired); finite non-unit ones are renormalised (counted).
pub fn repair_normals(normals: &mut [Vec3], fallback: impl Fn(usize) -> Vec3) -> NormalReport {
    let mut report = NormalReport::default();
    for (i, n) in normals.iter_mut().enumerate() {
        let len_sq = n.length_squared();
        // Guards zero, NaN and infinite normals in input data.
        if !(len_sq > 1e-30) || !len_sq.is_finite() {
            *n = fallback(i);
            report.repaired_normals += 1;
        } else if (len_sq - 1.0).abs() > 1e-6 {
            *n /= len_sq.sqrt();
            report.renormalised_normals += 1;
        }
    }
    report
}

/// Analytic gradient of the sphere `f(p) = p·p − r²`: `∇f = 2p`.
pub fn sphere_gradient(p: DVec3) -> DVec3 {
    2.0 * p
}

/// Analytic gradient of the torus about +Y, `f(p) = (|p|² + R² − r²)² − 4R²(x² + z²)`:
/// `∇f = 4(|p|² + R² − r²) p − 8R² (x, 0, z)`.
pub fn torus_gradient(p: DVec3, major: f64, minor: f64) -> DVec3 {
    let k = p.dot(p) + major * major - minor * minor;
    p * (4.0 * k) - DVec3::new(p.x, 0.0, p.z) * (8.0 * major * major)
}

/// Central-difference step for `∇f` at scene scale `scale` (a typical length):
/// `h = scale · ∛ε_f64 ≈ scale · 6e-6`, which balances truncation and rounding error.
pub fn implicit_step(scale: f64) -> f64 {
    scale.abs().max(f64::MIN_POSITIVE) * f64::EPSILON.cbrt()
}

/// Unit normal `∇f/|∇f|` of an implicit surface `f(p) = 0` by central differences
/// with step `h` (see [`implicit_step`]); `None` where the gradient vanishes (a
/// singular point of the surface) or is not finite.
pub fn implicit_normal(f: impl Fn(DVec3) -> f64, p: DVec3, h: f64) -> Option<DVec3> {
    // 2h ∂f/∂axis: only the direction is wanted, so the common factor 1/(2h) is left out.
    let d = |axis: DVec3| f(p + axis * h) - f(p - axis * h);
    let g = DVec3::new(d(DVec3::X), d(DVec3::Y), d(DVec3::Z));
    let len = g.length();
    // Guards singular points (∇f = 0) and overflow.
    (len > 0.0 && len.is_finite()).then(|| g / len)
}

/// Unit normal `(∂p/∂u × ∂p/∂v)/|…|` of a parametric surface by central differences
/// with step `h` in parameter space. Where the cross product degenerates (a pole,
/// where `∂p/∂u = 0`), returns the limit normal approached along `v`: Richardson
/// extrapolation `2 n(v ± δ/2) − n(v ± δ)` of normals just inside the domain.
pub fn parametric_normal(p: impl Fn(f64, f64) -> DVec3, u: f64, v: f64, h: f64) -> Option<DVec3> {
    // 2h ∂p/∂u and 2h ∂p/∂v: the common factor 1/(2h) changes neither the direction of
    // their cross product nor its size relative to |du||dv|, so it is left out.
    let raw = |u: f64, v: f64| {
        let du = p(u + h, v) - p(u - h, v);
        let dv = p(u, v + h) - p(u, v - h);
        (du.cross(dv), du.length() * dv.length())
    };
    let unit = |u: f64, v: f64| {
        let (c, scale) = raw(u, v);
        let len = c.length();
        (len > 1e-10 * scale && len.is_finite()).then(|| c / len)
    };
    if let Some(n) = unit(u, v) {
        return Some(n);
    }
    // Guards poles: the limit normal, from whichever side of v is inside the domain.
    let delta = 1e3 * h;
    for side in [1.0, -1.0] {
        if let (Some(n1), Some(n2)) = (unit(u, v + side * delta), unit(u, v + side * delta / 2.0)) {
            return crate::lighting::f64::normalize_or(2.0 * n2 - n1, n2).into();
        }
    }
    None
}

/// Parametric normal of the UV sphere `p(φ, θ) = r (sin θ sin φ, cos θ, sin θ cos φ)`:
/// `∂p/∂φ × ∂p/∂θ = −r² sin θ · n̂`, so `n = (sin θ sin φ, cos θ, sin θ cos φ)` with
/// the limit `±Y` at the poles, where `sin θ = 0` and the cross product vanishes.
pub fn sphere_parametric_normal(phi: f64, theta: f64) -> DVec3 {
    let (sin_t, cos_t) = theta.sin_cos();
    // Guards the poles, where sin θ is 0 up to rounding (sin π ≈ 1.2e-16).
    if sin_t.abs() < 4.0 * f64::EPSILON {
        return DVec3::Y * cos_t.signum();
    }
    let (sin_p, cos_p) = phi.sin_cos();
    DVec3::new(sin_t * sin_p, cos_t, sin_t * cos_p)
}

/// Parametric normal of the torus `p(φ, θ) = R c(φ) + r d(φ, θ)`: `n = d(φ, θ)`.
pub fn torus_parametric_normal(phi: f64, theta: f64) -> DVec3 {
    let (sin_t, cos_t) = theta.sin_cos();
    let (sin_p, cos_p) = phi.sin_cos();
    DVec3::new(sin_p * cos_t, sin_t, cos_p * cos_t)
}

/// Parametric normal of the cylinder `p(φ, y) = (r sin φ, y, r cos φ)`: `n = (sin φ, 0, cos φ)`.
pub fn cylinder_parametric_normal(phi: f64) -> DVec3 {
    let (s, c) = phi.sin_cos();
    DVec3::new(s, 0.0, c)
}
