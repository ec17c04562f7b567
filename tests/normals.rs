//! Normals three ways — plane, implicit (∇f), parametric (∂p/∂u × ∂p/∂v) — agree
//! with each other and with the analytic normals, stay finite at degenerate input,
//! and report what they repaired.

use glam::{DVec3, Vec3};
use shade::geometry::normals::*;
use shade::geometry::{flat_mesh, plane_normal, smooth_normals, sphere, torus};
use std::f64::consts::{PI, TAU};

#[test]
fn plane_normal_follows_counter_clockwise_winding() {
    let n = plane_normal(DVec3::ZERO, DVec3::X, DVec3::Y).expect("a proper triangle");
    assert_eq!(n, DVec3::Z);
    // The (p2 − p0) × (p1 − p0) is the clockwise normal: the opposite sign.
    assert_eq!((DVec3::Y - DVec3::ZERO).cross(DVec3::X - DVec3::ZERO).normalize(), -n);
}

#[test]
fn degenerate_triangles_are_reported_not_nan() {
    let tiny = 1e-9;
    // zero area (collinear), coincident vertices, and a sliver at scene scale 1e-9
    assert_eq!(plane_normal(DVec3::ZERO, DVec3::X, DVec3::X * 2.0), None);
    assert_eq!(plane_normal(DVec3::ONE, DVec3::ONE, DVec3::ONE), None);
    let sliver = plane_normal(DVec3::ZERO, DVec3::X * tiny, DVec3::new(0.5, 1e-3, 0.0) * tiny).expect("thin but valid");
    assert!((sliver - DVec3::Z).length() < 1e-12, "sliver normal {sliver}");
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X * 2.0, Vec3::ONE];
    let indices = vec![0, 1, 2, 0, 1, 3, 4, 4, 4];
    let (flat, report) = flat_mesh(&shade::geometry::CpuMesh {
        positions: positions.clone(),
        normals: vec![Vec3::Y; 5],
        indices: indices.clone(),
        ..Default::default()
    });
    assert_eq!(report.degenerate_triangles, 2);
    assert_eq!(flat.triangle_count(), 1);
    let (smooth, report) = smooth_normals(&positions, &indices, None);
    assert_eq!(report.degenerate_triangles, 2);
    assert!(smooth.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-6));
}

#[test]
fn smooth_normals_are_angle_weighted_and_split_at_creases() {
    let cube = shade::geometry::cube(2.0);
    // Weld the cube's 24 vertices into 8 corners, then recompute.
    let mut corners: Vec<Vec3> = Vec::new();
    let indices: Vec<u32> = cube
        .indices
        .iter()
        .map(|&i| {
            let p = cube.positions[i as usize];
            let k = corners.iter().position(|c| *c == p).unwrap_or_else(|| {
                corners.push(p);
                corners.len() - 1
            });
            k as u32
        })
        .collect();
    assert_eq!(corners.len(), 8);
    let (smooth, _) = smooth_normals(&corners, &indices, None);
    // Each corner normal is the diagonal: equal angle-weighted contributions of 3 faces.
    for (p, n) in smooth.positions.iter().zip(&smooth.normals) {
        assert!((*n - p.normalize()).length() < 1e-6, "corner {p}: {n}");
    }
    let (creased, _) = smooth_normals(&corners, &indices, Some(60.0));
    assert_eq!(creased.positions.len(), 24, "a 60° crease splits every cube corner into 3");
    for n in &creased.normals {
        assert!((n.abs().max_element() - 1.0).abs() < 1e-6, "creased normals are face normals: {n}");
    }
}

#[test]
fn input_normals_are_repaired_and_counted() {
    let mut normals = vec![Vec3::ZERO, Vec3::NAN, Vec3::new(0.0, 3.0, 0.0), Vec3::Y, Vec3::INFINITY];
    let report = repair_normals(&mut normals, |_| Vec3::Z);
    assert_eq!(report.repaired_normals, 3);
    assert_eq!(report.renormalised_normals, 1);
    assert_eq!(normals, vec![Vec3::Z, Vec3::Z, Vec3::Y, Vec3::Y, Vec3::Z]);
}

#[test]
fn implicit_normals_match_the_analytic_gradient_at_any_scale() {
    for scale in [1e-4, 1.0, 1e5] {
        let h = implicit_step(scale);
        let (r, big, small) = (scale, scale, 0.3 * scale);
        let sphere_f = |p: DVec3| p.dot(p) - r * r;
        let torus_f = |p: DVec3| {
            let k = p.dot(p) + big * big - small * small;
            k * k - 4.0 * big * big * (p.x * p.x + p.z * p.z)
        };
        let plane_f = |p: DVec3| DVec3::new(0.3, 0.9, 0.1).normalize().dot(p - DVec3::splat(scale));
        for i in 0..50 {
            let (t, f) = (PI * (i as f64 + 0.5) / 50.0, TAU * i as f64 * 0.618);
            let n = sphere_parametric_normal(f, t);
            let on_sphere = n * r;
            let numeric = implicit_normal(sphere_f, on_sphere, h).expect("regular point");
            assert!((numeric - sphere_gradient(on_sphere).normalize()).length() < 1e-6, "sphere at scale {scale}");
            let on_torus = DVec3::new(f.sin(), 0.0, f.cos()) * big + torus_parametric_normal(f, t * 2.0) * small;
            let analytic = torus_gradient(on_torus, big, small).normalize();
            let numeric = implicit_normal(torus_f, on_torus, h).expect("regular point");
            assert!((numeric - analytic).length() < 1e-5, "torus at scale {scale}: {numeric} vs {analytic}");
            assert!((analytic - torus_parametric_normal(f, t * 2.0)).length() < 1e-9, "∇f and ∂u×∂v agree");
            let numeric = implicit_normal(plane_f, on_sphere, h).expect("plane");
            assert!((numeric - DVec3::new(0.3, 0.9, 0.1).normalize()).length() < 1e-6);
        }
    }
    // A singular point (∇f = 0) gives None, not NaN.
    assert_eq!(implicit_normal(|p: DVec3| p.dot(p), DVec3::ZERO, 1e-3).map(|n| n.is_nan()), None);
}

#[test]
fn parametric_normals_have_the_right_limit_at_the_poles() {
    let p = |u: f64, v: f64| DVec3::new(v.sin() * u.sin(), v.cos(), v.sin() * u.cos()); // v = θ from the pole
    for u in [0.0, 1.0, 2.5, 4.0] {
        let north = parametric_normal(p, u, 0.0, 1e-7).expect("limit exists");
        assert!((north.abs() - DVec3::Y).length() < 1e-6, "north pole at u = {u}: {north}");
        let south = parametric_normal(p, u, PI, 1e-7).expect("limit exists");
        assert!((south.abs() - DVec3::Y).length() < 1e-6, "south pole at u = {u}: {south}");
        assert_eq!(sphere_parametric_normal(u, 0.0), DVec3::Y);
        assert_eq!(sphere_parametric_normal(u, PI), -DVec3::Y);
        // Away from the poles, the numeric and analytic parametric normals agree (up to sign).
        let mid = parametric_normal(p, u, 1.0, 1e-6).expect("regular");
        assert!((mid.abs() - sphere_parametric_normal(u, 1.0).abs()).length() < 1e-6);
    }
    let cylinder = |u: f64, y: f64| DVec3::new(u.sin(), y, u.cos());
    let n = parametric_normal(cylinder, 0.7, 0.2, 1e-6).expect("regular");
    assert!((n.abs() - cylinder_parametric_normal(0.7).abs()).length() < 1e-6);
}

#[test]
fn shape_meshes_carry_unit_outward_normals_and_exact_poles() {
    for segments in [3, 4, 16, 512] {
        let m = sphere(1.0, segments, (segments / 2).max(2));
        assert!(m.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-6));
        assert!(m.positions.iter().zip(&m.normals).all(|(p, n)| p.dot(*n) > 0.0), "outward");
        assert_eq!(m.normals[0], Vec3::Y, "north pole normal is exactly +Y");
        assert_eq!(*m.normals.last().expect("vertices"), -Vec3::Y, "south pole normal is exactly -Y");
    }
    let t = torus(1.0, 0.25, 32, 16);
    assert!(t.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-6));
}
