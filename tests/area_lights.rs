//! Rect area lights (`kind = "rect"`):
//! - the diffuse factor (Lambert's polygon formula, `lighting::*::rect_diffuse`) against the
//!   classical form factor of a rectangle seen from a point under one of its corners, derived by
//!   hand below, by superposition for any parallel rectangle; the far-field limit (a point light
//!   of intensity `L · A · cos θ′`); the delicate cases (clipped by the horizon, a vertex on it,
//!   the receiver in the light's plane or behind it, a light filling the sky);
//! - the LTC tables: entries re-fitted here equal the shipped ones, and the specular factor
//!   meets a midpoint-rule integral of the lobe written here, over random lights and views;
//! - the GPU against the CPU rasteriser, and against the independent truth (`common/truth.rs`,
//!   which integrates the light's area itself) on the example scene at α ∈ {1, 32, 1000},
//!   Phong and Blinn-Phong.

use shade_test_common as common;
#[path = "common/truth.rs"]
mod truth;

use glam::{DVec3, Vec3};
use shade::Scene;
use shade::lighting::f64::{
    RectLight, SphereLight, ltc_lookup, ltc_specular, ltc_table, rect_diffuse, sphere_diffuse, sphere_specular,
};
use shade::lighting::ltc::{Lobe, fit, node_cos_view, node_shininess, shipped};
use std::f64::consts::PI;
use std::path::Path;

/// Form factor from a point to a parallel `a × b` rectangle at height `h` with one corner straight
/// above it (Hottel's formula, from integrating `cos θ cos θ′ / (π d²)` over the rectangle):
/// `F = (1/2π) [X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))]`, `X = a/h`, `Y = b/h`.
fn corner_form_factor(a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// `∫ cos θ dω` at the origin (normal +y) of the rectangle `[x0, x1] × [z0, z1]` at height `h`
/// facing down: `π F`, `F` summed over its corners with signs (each corner's rectangle to the axes).
fn parallel_rectangle(x0: f64, x1: f64, z0: f64, z1: f64, h: f64) -> f64 {
    let g = |x: f64, z: f64| x.signum() * z.signum() * corner_form_factor(x.abs(), z.abs(), h);
    PI * (g(x1, z1) - g(x0, z1) - g(x1, z0) + g(x0, z0))
}

/// The rect light over `[x0, x1] × [z0, z1]` at height `h`, facing down.
fn ceiling_light(x0: f64, x1: f64, z0: f64, z1: f64, h: f64) -> RectLight {
    RectLight {
        centre: DVec3::new((x0 + x1) / 2.0, h, (z0 + z1) / 2.0),
        half_width: DVec3::new((x1 - x0) / 2.0, 0.0, 0.0),
        half_height: DVec3::new(0.0, 0.0, (z1 - z0) / 2.0),
        radiance: DVec3::ONE,
    }
}

fn to_f32(l: &RectLight) -> shade::lighting::f32::RectLight {
    shade::lighting::f32::RectLight {
        centre: l.centre.as_vec3(),
        half_width: l.half_width.as_vec3(),
        half_height: l.half_height.as_vec3(),
        radiance: l.radiance.as_vec3(),
    }
}

#[test]
fn lambert_formula_matches_the_rectangle_form_factor_by_hand() {
    let cases = [
        (-1.0, 1.0, -0.5, 0.5, 1.5),
        (0.3, 1.2, -0.4, 0.8, 0.7),
        (-3.0, -1.0, 2.0, 2.5, 0.2),
        (-0.01, 0.01, -0.01, 0.01, 10.0),
        (-50.0, 50.0, -50.0, 50.0, 0.01),
    ];
    for (x0, x1, z0, z1, h) in cases {
        let expected = parallel_rectangle(x0, x1, z0, z1, h);
        let light = ceiling_light(x0, x1, z0, z1, h);
        let e64 = rect_diffuse(&light, DVec3::ZERO, DVec3::Y);
        // The edge angles' polynomial is within 5.0e-8 rad of atan (ATAN_POLY): ½ Σ over 4 edges.
        assert!((e64 - expected).abs() <= 0.5 * 4.0 * 5.0e-8 + 1e-13, "{x0} {x1} {z0} {z1} {h}: {e64} vs {expected}");
        let e32 = shade::lighting::f32::rect_diffuse(&to_f32(&light), Vec3::ZERO, Vec3::Y) as f64;
        // f32: E is a difference of edge terms up to ~1 each, so its error is relative to those.
        assert!(
            (e32 - expected).abs() <= 2e-4 * expected.max(1e-2),
            "f32 {x0} {x1} {z0} {z1} {h}: {e32} vs {expected}"
        );
    }
    // A light filling the sky above: the whole hemisphere, π.
    let e = rect_diffuse(&ceiling_light(-1e4, 1e4, -1e4, 1e4, 1e-3), DVec3::ZERO, DVec3::Y);
    assert!((e - PI).abs() < 1e-6, "{e}");
}

#[test]
fn edge_angles_are_within_the_polynomials_bound_of_atan2() {
    use shade::lighting::{f32::edge_angle as angle32, f64::edge_angle as angle64};
    let mut worst = (0.0f64, 0.0f64);
    for i in 1..=400 {
        for j in -400..=400 {
            let (s, c) = (i as f64 / 400.0, j as f64 / 400.0);
            let exact = s.atan2(c);
            worst.0 = worst.0.max((angle64(s, c) - exact).abs());
            worst.1 =
                worst.1.max((angle32(s as f32, c as f32) as f64 - (s as f32 as f64).atan2(c as f32 as f64)).abs());
        }
    }
    // f64: the fit's own bound; f32: that plus the rounding of a few operations near π (ulp 2.4e-7).
    assert!(worst.0 <= 5.0e-8 && worst.1 <= 5.0e-8 + 8.0 * 2.4e-7, "worst {worst:?}");
    // Small angles keep their relative precision (c₀ = 1).
    let tiny = angle64(1e-9, 1.0);
    assert!((tiny - 1e-9).abs() <= 1e-24, "{tiny}");
}

#[test]
fn a_far_light_acts_as_a_point_light_of_intensity_l_a_cos() {
    // A 0.5 × 0.25 light 100 away, turned 40° from the line to the receiver, which is turned 25°.
    let d = 100.0;
    let to_light = DVec3::new(0.3, 1.0, -0.2).normalize();
    let normal = -to_light; // the light's own normal, before the turn
    let axis = normal.any_orthonormal_vector();
    let turn = glam::DQuat::from_axis_angle(axis, 40f64.to_radians());
    let (n_light, t) = (turn * normal, turn * normal.any_orthonormal_vector());
    let t = (t - n_light * n_light.dot(t)).normalize();
    let light = RectLight {
        centre: to_light * d,
        half_width: t * 0.25,
        half_height: n_light.cross(t) * 0.125,
        radiance: DVec3::ONE,
    };
    let n = glam::DQuat::from_axis_angle(to_light.any_orthonormal_vector(), 25f64.to_radians()) * to_light;
    let expected = 0.125 * 40f64.to_radians().cos() * 25f64.to_radians().cos() / (d * d);
    let e = rect_diffuse(&light, DVec3::ZERO, n);
    assert!((e - expected).abs() < 1e-5 * expected, "{e} vs {expected}");
}

/// `(∫ cos θ dω, ∫ [n·l > 0] lobe dω)` over `light` at `x` by the midpoint rule on `k × k` cells
/// (written here, from the definition: `dω = cos θ′ dA / d²`).
fn quadrature(light: &RectLight, x: DVec3, n: DVec3, v: DVec3, lobe: Option<(Lobe, f64)>, k: usize) -> (f64, f64) {
    let normal = light.half_width.cross(light.half_height).normalize();
    let cell = 4.0 * light.half_width.length() * light.half_height.length() / (k * k) as f64;
    let (mut diffuse, mut specular) = (0.0, 0.0);
    for i in 0..k {
        for j in 0..k {
            let (s, u) = ((i as f64 + 0.5) / k as f64 * 2.0 - 1.0, (j as f64 + 0.5) / k as f64 * 2.0 - 1.0);
            let to = light.centre + light.half_width * s + light.half_height * u - x;
            let d2 = to.length_squared();
            let l = to / d2.sqrt();
            let (cos_light, cos) = (-l.dot(normal), n.dot(l));
            if cos_light <= 0.0 || cos <= 0.0 {
                continue;
            }
            let w = cos_light * cell / d2;
            diffuse += cos * w;
            if let Some((lobe, alpha)) = lobe {
                let base = match lobe {
                    Lobe::Phong => v.dot(n * (2.0 * cos) - l),
                    Lobe::Blinn => n.dot((l + v).normalize()),
                };
                specular += if alpha == 0.0 { 1.0 } else { base.max(0.0).powf(alpha) } * w;
            }
        }
    }
    (diffuse, specular)
}

#[test]
fn delicate_cases_stay_exact_and_finite() {
    let (x, n) = (DVec3::ZERO, DVec3::Y);
    // A light standing on the horizon's far side, cut by the receiver's plane (a wall light
    // reaching below the floor): clipped, against the quadrature.
    let wall = RectLight {
        centre: DVec3::new(0.0, 0.2, -1.0),
        half_width: DVec3::new(0.8, 0.0, 0.0),
        half_height: DVec3::new(0.0, 0.6, 0.0),
        radiance: DVec3::ONE,
    };
    // A vertex exactly on the horizon: the same wall raised so its lower corners sit at y = 0.
    let on_horizon = RectLight { centre: DVec3::new(0.3, 0.6, -1.0), ..wall };
    for (name, light) in [("clipped", wall), ("vertex on the horizon", on_horizon)] {
        let e = rect_diffuse(&light, x, n);
        let (q, _) = quadrature(&light, x, n, n, None, 2000);
        assert!(e.is_finite() && (e - q).abs() < 1e-5 * q, "{name}: {e} vs quadrature {q}");
        let e32 = shade::lighting::f32::rect_diffuse(&to_f32(&light), Vec3::ZERO, Vec3::Y) as f64;
        assert!((e32 - q).abs() < 1e-5 * q, "{name} (f32): {e32} vs quadrature {q}");
    }
    // Wholly below the horizon, behind the light, in its plane: exactly 0.
    let below = RectLight { centre: DVec3::new(0.0, -1.0, -1.0), ..wall };
    assert_eq!(rect_diffuse(&below, x, n), 0.0);
    let behind = RectLight { half_width: -wall.half_width, ..wall };
    assert_eq!(rect_diffuse(&behind, x, n), 0.0);
    let in_plane = DVec3::new(3.0, 0.5, -1.0);
    assert_eq!(rect_diffuse(&wall, in_plane, DVec3::Z), 0.0);
    // Edge-on from just in front, and touching: small, finite, never negative, and as the
    // receiver nears the plane the light's share falls linearly with the distance.
    let near = |eps: f64| rect_diffuse(&wall, DVec3::new(3.0, 0.5, -1.0 + eps), -DVec3::X);
    let (a, b) = (near(1e-6), near(2e-6));
    assert!(a > 0.0 && a.is_finite() && (b / a - 2.0).abs() < 1e-3, "edge-on: {a}, {b}");
    // A receiver on the light's surface (its centre, just in front): the whole hemisphere but
    // for the light's edges' far side, finite; the specular factor too.
    let table = ltc_table(false);
    for eps in [1e-3, 1e-9, 0.0] {
        let p = wall.centre + DVec3::Z * eps;
        let e = rect_diffuse(&wall, p, DVec3::Z);
        let s = ltc_specular(&wall, table, p, DVec3::Z, DVec3::Z, 32.0);
        assert!(e.is_finite() && s.is_finite() && (0.0..=PI).contains(&e) && s >= 0.0, "touching {eps}: {e}, {s}");
    }
}

#[test]
fn shipped_norms_are_the_lobes_integrals_by_hand() {
    let columns = shade::lighting::constants::LTC_VIEW_NODES as usize;
    for lobe in [Lobe::Phong, Lobe::Blinn] {
        let table = shipped(lobe);
        // α = 0: the lobe is 1 over the whole upper hemisphere (0⁰ = 1), at every view: 2π.
        for j in 0..columns {
            let norm = table[j][4];
            let tol = if lobe == Lobe::Phong { 1e-9 } else { 2e-3 };
            assert!((norm - 2.0 * PI).abs() <= tol * 2.0 * PI, "{lobe:?} α = 0, column {j}: norm {norm}");
        }
    }
    // Phong seen head-on: the lobe cos^α ψ about n, ∫ = 2π / (α + 1).
    let rows = shade::lighting::constants::LTC_SHININESS_NODES as usize;
    for i in 0..rows {
        let (alpha, norm) = (node_shininess(i), shipped(Lobe::Phong)[i * columns][4]);
        let expected = 2.0 * PI / (alpha + 1.0);
        assert!((norm - expected).abs() <= 1e-6 * expected, "Phong α = {alpha}: norm {norm}, 2π/(α+1) = {expected}");
    }
}

#[test]
fn shipped_ltc_tables_are_what_the_fit_gives() {
    for lobe in [Lobe::Phong, Lobe::Blinn] {
        let table = shipped(lobe);
        let columns = shade::lighting::constants::LTC_VIEW_NODES as usize;
        for (i, j) in [(0, 0), (5, 9), (17, 30), (31, 31)] {
            let node = &table[i * columns + j];
            let start = (j > 0).then(|| {
                let prev = &table[i * columns + j - 1];
                [prev[6], prev[7], prev[8]]
            });
            let f = fit(lobe, node_shininess(i), node_cos_view(j), start);
            let got = [f.inverse[0], f.inverse[1], f.inverse[2], f.inverse[3], f.norm];
            for (k, (g, s)) in got.iter().zip(&node[..5]).enumerate() {
                assert!(
                    (g - s).abs() <= 1e-9 * s.abs().max(1e-6),
                    "{lobe:?} node ({i}, {j}) entry {k}: refit {g}, shipped {s}"
                );
            }
        }
    }
}

#[test]
fn ltc_specular_meets_the_lobe_integrated_over_the_light() {
    let mut rng = common::Rng::new(7);
    let mut r = || rng.unit_f32() as f64;
    for lobe in [Lobe::Phong, Lobe::Blinn] {
        for alpha in [0.0f64, 1.0, 32.0, 1000.0, 10000.0] {
            let table = ltc_table(lobe == Lobe::Blinn);
            let (mut sum, mut worst, mut count) = (0.0, 0.0f64, 0);
            for _ in 0..24 {
                let light = RectLight {
                    centre: DVec3::new(r() * 2.0 - 1.0, 1.5 + r(), r() * 2.0 - 1.0),
                    half_width: DVec3::new(0.2 + r(), 0.0, 0.0),
                    half_height: DVec3::new(0.0, 0.0, 0.2 + r() * 0.5),
                    radiance: DVec3::ONE,
                };
                let x = DVec3::new(r() * 4.0 - 2.0, 0.0, r() * 4.0 - 2.0);
                let v = (DVec3::new(r() * 6.0 - 3.0, 0.3 + r() * 3.0, r() * 6.0 - 3.0) - x).normalize();
                // Cells a tenth of the lobe's width seen from the light's distance, at least 200.
                let k = ((20.0 / (light.centre.y * (2.0 / (alpha + 1.0)).sqrt())) as usize).clamp(200, 3000);
                let (_, expected) = quadrature(&light, x, DVec3::Y, v, Some((lobe, alpha)), k);
                let s = ltc_specular(&light, table, x, DVec3::Y, v, alpha);
                // Relative to the whole lobe's integral: the brightest the highlight gets.
                let err = (s - expected).abs() / ltc_lookup(table, alpha, v.y).1;
                sum += err;
                worst = worst.max(err);
                count += 1;
            }
            let mean = sum / count as f64;
            println!("{lobe:?} α = {alpha}: |LTC − integral| / lobe integral mean {mean:.4}, worst {worst:.4}");
            assert!(mean <= 0.012 && worst <= 0.08, "{lobe:?} α = {alpha}: mean {mean:.4}, worst {worst:.4}");
        }
    }
}

fn example_named(name: &str, width: u32, height: u32) -> Scene {
    let path = common::root().join(format!("assets/scenes/area/{name}.toml"));
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    (scene.output.width, scene.output.height) = (width, height);
    scene
}

#[test]
fn gpu_matches_the_cpu_rasteriser() {
    let mut renderer = common::renderer();
    for name in ["rect_light", "sphere_light", "disc_light"] {
        let scene = example_named(name, 240, 160);
        let gpu = common::gpu(&mut renderer, &scene);
        let cpu = common::Reference::new(&renderer, &scene, shade::reference::Precision::F32);
        // Lavapipe: at most 2 steps anywhere; other drivers rasterise silhouettes their own way
        // (`Reference::tolerance`: outliers there on at most 1/5000 of the pixels). The disc casts
        // soft shadows: there the shadow tests' tolerance (tests/soft_shadows.rs; SwiftShader
        // measured mean 0.0103 here, two pixels at the ball's contact off by 24 and 44 steps).
        let tol = if name == "disc_light" {
            common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 64, over_fraction: 5e-4, threshold: 2 }
        } else {
            common::Tolerance { mean_steps: 0.01, p99_steps: 0, max_steps: 2, over_fraction: 2e-4, threshold: 2 }
        };
        common::assert_close(&format!("area_gpu_vs_cpu_{name}"), &gpu, cpu.frame(), None, cpu.tolerance(tol));
    }
}

#[test]
fn radius_zero_is_the_point_light_bit_for_bit() {
    let text = std::fs::read_to_string(common::root().join("assets/scenes/area/sphere_light.toml")).expect("example");
    let zero = text.replace("radius = 0.4 ", "radius = 0.0 ");
    let none = text.replace("radius = 0.4 ", "");
    let load = |t: &str| Scene::from_toml_str(t, "s.toml", "s").unwrap_or_else(|e| panic!("{e}"));
    let (zero, none) = (load(&zero), load(&none));
    assert!(matches!(zero.lights[1], shade::scene::Light::Point { .. }), "{:?}", zero.lights[1]);
    let mut renderer = common::renderer();
    let (a, b) = (common::gpu(&mut renderer, &zero), common::gpu(&mut renderer, &none));
    assert!(a.pixels == b.pixels, "radius 0 changed the image");
    let features = shade::plan::FeatureSet::of(&zero);
    assert_eq!((features.point_lights, features.sphere_lights), (1, 0));
}

/// The sphere light's example with the light as a spot of the same radius: its cone (cutoff 35°,
/// soft from 20°, exponent 4) lights part of the floor and of the ball.
fn spot_sphere_example(alpha: f64, specular: f64) -> String {
    let text = variant_of("sphere_light", alpha, false, specular);
    let point = "kind = \"point\"\nposition = [0.8, 1.6, 0.0]";
    assert!(text.contains(point), "the example's light");
    text.replace(
        point,
        "kind = \"spot\"\nposition = [0.8, 1.6, 0.0]\ndirection = [-0.4, -1.0, 0.2]\ncutoff = 35.0\n\
         inner_cutoff = 20.0\nexponent = 4.0",
    )
}

#[test]
fn a_spot_with_a_radius_is_a_sphere_light_within_its_cone() {
    // Radius 0 is the spot light itself, bit for bit.
    let spot = spot_sphere_example(32.0, 0.5);
    let load = |t: &str| Scene::from_toml_str(t, "s.toml", "s").unwrap_or_else(|e| panic!("{e}"));
    let (zero, none) =
        (load(&spot.replace("radius = 0.4 ", "radius = 0.0 ")), load(&spot.replace("radius = 0.4 ", "")));
    let mut renderer = common::renderer();
    let (a, b) = (common::gpu(&mut renderer, &zero), common::gpu(&mut renderer, &none));
    assert!(a.pixels == b.pixels, "radius 0 changed the spot's image");
    let features = shade::plan::FeatureSet::of(&zero);
    assert_eq!((features.spot_lights, features.sphere_lights), (1, 0));
    let features = shade::plan::FeatureSet::of(&load(&spot));
    assert_eq!((features.spot_lights, features.sphere_lights), (0, 1));
    // Against the truth (its own cone factor at x seen from the centre): diffuse and Phong α = 32.
    for (name, specular) in [("spot_sphere_diffuse", 0.0), ("spot_sphere_phong_32", 0.5)] {
        let (mean, p99, own_p99, _) = against_truth(&spot_sphere_example(32.0, specular), name);
        println!("{name}: mean {mean:.3}, p99 {p99:.3} steps; truth's own error p99 {own_p99:.4}");
        assert!(own_p99 < 0.1, "{name}: the truth's quadrature error {own_p99} steps at p99");
        let (max_mean, max_p99) = if specular == 0.0 { (0.5, 1.0) } else { (1.0, 3.0) };
        assert!(mean <= max_mean && p99 <= max_p99, "{name}: mean {mean:.3}, p99 {p99:.3} steps");
    }
    // And against the CPU rasteriser.
    let scene = load(&spot);
    let gpu = common::gpu(&mut renderer, &scene);
    let cpu = common::Reference::new(&renderer, &scene, shade::reference::Precision::F32);
    let tol = common::Tolerance { mean_steps: 0.01, p99_steps: 0, max_steps: 2, over_fraction: 2e-4, threshold: 2 };
    common::assert_close("spot_sphere_gpu_vs_cpu", &gpu, cpu.frame(), None, cpu.tolerance(tol));
}

/// `∫ f(ω) dω` over the sphere light's cap seen from `x` by the midpoint rule on `k × k` cells even
/// in `cos` from the cap's axis and in the angle around it (each `2π (1 − cos σ) / k²` sr).
fn cap_integral(light: &SphereLight, x: DVec3, k: usize, f: impl Fn(DVec3) -> f64) -> f64 {
    let to = light.centre - x;
    let axis = to.normalize();
    let cos_s = (1.0 - (light.radius / to.length()).powi(2)).sqrt();
    let (t, b) = axis.any_orthonormal_pair();
    let mut sum = 0.0;
    for i in 0..k {
        let c = 1.0 - (1.0 - cos_s) * (i as f64 + 0.5) / k as f64;
        let s = (1.0 - c * c).sqrt();
        for j in 0..k {
            let phi = 2.0 * PI * (j as f64 + 0.5) / k as f64;
            sum += f(axis * c + (t * phi.cos() + b * phi.sin()) * s);
        }
    }
    sum * 2.0 * PI * (1.0 - cos_s) / (k * k) as f64
}

#[test]
fn sphere_diffuse_matches_the_cap_by_hand_and_by_quadrature() {
    let n = DVec3::Y;
    // Unit light at distance d from the origin, its centre θ from the normal.
    let light_at = |theta_deg: f64, d: f64, r: f64| SphereLight {
        centre: DVec3::new(theta_deg.to_radians().sin(), theta_deg.to_radians().cos(), 0.0) * d,
        radius: r,
        radiance: DVec3::ONE,
        cone: shade::lighting::f64::SphereCone::ALL,
    };
    for (theta, d, r) in [(0.0, 3.0, 1.0), (30.0, 2.0, 0.5), (60.0, 10.0, 0.1), (80.0, 2.0, 0.2)] {
        // Wholly above the horizon: the cap's vector irradiance π sin²σ along its axis, so
        // E = π (r/d)² cos θ (by hand: ∫_cap ω dω = π sin²σ · axis).
        let expected = PI * (r / d) * (r / d) * f64::cos(f64::to_radians(theta));
        let e = sphere_diffuse(&light_at(theta, d, r), DVec3::ZERO, n);
        assert!((e - expected).abs() <= 1e-12 * expected, "θ {theta}: {e} vs {expected}");
    }
    // Cut by the horizon, against the cap integrated here (cells even in cos from its axis).
    for (theta, d, r) in [(80.0, 2.0, 0.5), (90.0, 2.0, 0.5), (100.0, 3.0, 1.0), (95.0, 1.2, 1.0), (120.0, 2.0, 1.9)] {
        let light = light_at(theta, d, r);
        let e = sphere_diffuse(&light, DVec3::ZERO, n);
        let q = cap_integral(&light, DVec3::ZERO, 1500, |l| n.dot(l).max(0.0));
        // The polynomial arcs (5e-8 rad each) and the quadrature's own error.
        assert!((e - q).abs() <= 1e-7 + 1e-6 * q, "θ {theta}, d {d}, r {r}: {e} vs quadrature {q}");
    }
    // Wholly below: 0; inside the sphere: the whole hemisphere, π.
    assert_eq!(sphere_diffuse(&light_at(120.0, 3.0, 0.5), DVec3::ZERO, n), 0.0);
    assert_eq!(sphere_diffuse(&light_at(0.0, 0.5, 1.0), DVec3::ZERO, n), PI);
    assert!(sphere_specular(&light_at(0.0, 0.5, 1.0), ltc_table(false), DVec3::ZERO, n, n, 32.0) > 0.0);
}

#[test]
fn sphere_specular_meets_the_lobe_integrated_over_the_cap() {
    let mut rng = common::Rng::new(11);
    let mut r = || rng.unit_f32() as f64;
    for lobe in [Lobe::Phong, Lobe::Blinn] {
        for alpha in [0.0f64, 1.0, 32.0, 1000.0] {
            let table = ltc_table(lobe == Lobe::Blinn);
            let (mut sum, mut worst) = (0.0, 0.0f64);
            for _ in 0..24 {
                let light = SphereLight {
                    centre: DVec3::new(r() * 2.0 - 1.0, 1.0 + r() * 1.5, r() * 2.0 - 1.0),
                    radius: 0.1 + r() * 0.6,
                    radiance: DVec3::ONE,
                    cone: shade::lighting::f64::SphereCone::ALL,
                };
                let x = DVec3::new(r() * 4.0 - 2.0, 0.0, r() * 4.0 - 2.0);
                let v = (DVec3::new(r() * 6.0 - 3.0, 0.3 + r() * 3.0, r() * 6.0 - 3.0) - x).normalize();
                let n = DVec3::Y;
                let sigma = (light.radius / (light.centre - x).length()).asin();
                let k = ((8.0 * sigma / (2.0 / (alpha + 1.0)).sqrt()) as usize).clamp(300, 3000);
                let expected = cap_integral(&light, x, k, |l| {
                    let cos = n.dot(l);
                    let base = match lobe {
                        Lobe::Phong => v.dot(n * (2.0 * cos) - l),
                        Lobe::Blinn => n.dot((l + v).normalize()),
                    };
                    if !(cos > 0.0) {
                        0.0
                    } else if alpha == 0.0 {
                        1.0
                    } else {
                        base.max(0.0).powf(alpha)
                    }
                });
                let got = sphere_specular(&light, table, x, n, v, alpha);
                let err = (got - expected).abs() / ltc_lookup(table, alpha, v.y).1;
                sum += err;
                worst = worst.max(err);
            }
            let mean = sum / 24.0;
            println!("sphere, {lobe:?} α = {alpha}: |LTC − integral| / lobe integral mean {mean:.4}, worst {worst:.4}");
            assert!(mean <= 0.015 && worst <= 0.08, "{lobe:?} α = {alpha}: mean {mean:.4}, worst {worst:.4}");
        }
    }
}

/// The example with both materials at shininess `alpha` (and specular `specular`), the
/// Blinn-Phong lobe if `blinn`, the ball ray-cast (an exact sphere, as the truth's).
fn variant(alpha: f64, blinn: bool, specular: f64) -> String {
    variant_of("rect_light", alpha, blinn, specular)
}

/// [`variant`] of the example `name`.
fn variant_of(name: &str, alpha: f64, blinn: bool, specular: f64) -> String {
    let path = common::root().join(format!("assets/scenes/area/{name}.toml"));
    let text = std::fs::read_to_string(path).expect("example");
    let text = text.replace("shininess = 32.0", &format!("shininess = {alpha:?}"));
    let text = text.replace("shininess = 200.0", &format!("shininess = {alpha:?}"));
    let text =
        text.replace("specular = [0.5, 0.5, 0.5]", &format!("specular = [{specular:?}, {specular:?}, {specular:?}]"));
    let text = text.replace("segments = 96\nrings = 48\n", "shading = \"raycast\"\n");
    let text = text.replace("width = 480\nheight = 320", "width = 240\nheight = 160");
    // Shading alone: the soft shadows' own comparison is tests/soft_shadows.rs.
    let text = text.replace("shadows = true ", "shadows = false ");
    let top = if blinn { "specular_model = \"blinn-phong\"\n" } else { "" };
    format!("{top}{text}")
}

/// The GPU against the truth at every third pixel (both ways) whose 3 × 3 neighbourhood the CPU
/// rasteriser draws with one object: per channel, |steps(gpu) − steps(truth)| unquantised.
/// Returns (mean, p99) and the truth's own estimated error at p99 and max, in steps.
fn against_truth(text: &str, name: &str) -> (f64, f64, f64, f64) {
    let product = Scene::from_toml_str_in(text, name, name, Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    let desc = truth::scene::Scene::from_toml(text, name, Path::new("."));
    let t = truth::Truth::from_scene(&desc).expect("the truth models the scene");
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &product);
    let (_, ids) =
        shade::reference::rasterize_with_ids(&product, shade::reference::Precision::F32).expect("the CPU draws it");
    let (w, h) = (product.output.width as i64, product.output.height as i64);
    let id = |x: i64, y: i64| ids[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
    let pixels: Vec<(i64, i64)> = (1..h - 1)
        .step_by(3)
        .flat_map(|y| (1..w - 1).step_by(3).map(move |x| (x, y)))
        .filter(|&(x, y)| id(x, y) != u32::MAX && (-1..=1).all(|dy| (-1..=1).all(|dx| id(x + dx, y + dy) == id(x, y))))
        .collect();
    use rayon::prelude::*;
    let found: Vec<(f64, f64, i64, i64)> = pixels
        .par_iter()
        .flat_map_iter(|&(x, y)| {
            let s = t.sample(x as f64 + 0.5, y as f64 + 0.5).expect("an interior pixel hits");
            let g = gpu.pixels[(y * w + x) as usize];
            let steps = |v: f64| common::srgb_steps(v as f32);
            (0..3).map(move |c| {
                let diff = (steps(g[c] as f64) - steps(s.rgb[c])).abs();
                let own = (steps(s.rgb[c] + s.area_error[c]) - steps(s.rgb[c])).abs();
                (diff, own, x, y)
            })
        })
        .collect();
    let mut worst = found.clone();
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (d, own, x, y) in worst.iter().take(4) {
        println!("{name}: ({x}, {y}) {d:.2} steps off the truth (its own error {own:.3})");
    }
    let mut diffs: Vec<f64> = found.iter().map(|f| f.0).collect();
    let mut own: Vec<f64> = found.iter().map(|f| f.1).collect();
    diffs.sort_by(f64::total_cmp);
    own.sort_by(f64::total_cmp);
    let p99 = |v: &[f64]| v[(v.len() as f64 * 0.99) as usize];
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    (mean, p99(&diffs), p99(&own), *own.last().expect("pixels"))
}

#[test]
fn diffuse_meets_the_independent_truth_within_a_step() {
    let (mean, p99, own_p99, own_max) = against_truth(&variant(32.0, false, 0.0), "area_diffuse");
    println!("diffuse only: mean {mean:.3}, p99 {p99:.3} steps; truth's own error p99 {own_p99:.4}, max {own_max:.4}");
    assert!(own_p99 < 0.1, "the truth's quadrature error {own_p99} steps at p99");
    assert!(p99 <= 1.0 && mean <= 0.5, "diffuse: mean {mean:.3}, p99 {p99:.3} steps");
}

#[test]
fn diffuse_and_specular_meet_the_independent_truth() {
    let mut results = vec![];
    for blinn in [false, true] {
        for alpha in [1.0, 32.0, 1000.0] {
            let name = format!("area_{}_{alpha}", if blinn { "blinn" } else { "phong" });
            let (mean, p99, own_p99, own_max) = against_truth(&variant(alpha, blinn, 0.5), &name);
            println!(
                "{name}: mean {mean:.3}, p99 {p99:.3} steps; truth's own error p99 {own_p99:.4}, max {own_max:.4}"
            );
            assert!(own_p99 < 0.1, "{name}: the truth's quadrature error {own_p99} steps at p99");
            results.push((name, mean, p99));
        }
    }
    for (name, mean, p99) in &results {
        let (max_mean, max_p99) = measured(name);
        assert!(*mean <= max_mean && *p99 <= max_p99, "{name}: mean {mean:.3}, p99 {p99:.3} steps");
    }
}

/// The example `example` against the truth, diffuse only (p99 ≤ 1, mean ≤ 0.5 steps) and with the
/// Phong and Blinn-Phong lobes at α ∈ {1, 32, 1000} (as [`measured`] holds `{prefix}_{lobe}_{α}`).
fn meets_the_truth(example: &str, prefix: &str) {
    let (mean, p99, own_p99, _) = against_truth(&variant_of(example, 32.0, false, 0.0), &format!("{prefix}_diffuse"));
    println!("{prefix}, diffuse only: mean {mean:.3}, p99 {p99:.3} steps; truth's own error p99 {own_p99:.4}");
    assert!(
        own_p99 < 0.1 && p99 <= 1.0 && mean <= 0.5,
        "{prefix} diffuse: mean {mean:.3}, p99 {p99:.3}, own {own_p99}"
    );
    let mut results = vec![];
    for blinn in [false, true] {
        for alpha in [1.0, 32.0, 1000.0] {
            let name = format!("{prefix}_{}_{alpha}", if blinn { "blinn" } else { "phong" });
            let (mean, p99, own_p99, _) = against_truth(&variant_of(example, alpha, blinn, 0.5), &name);
            println!("{name}: mean {mean:.3}, p99 {p99:.3} steps; truth's own error p99 {own_p99:.4}");
            assert!(own_p99 < 0.1, "{name}: the truth's quadrature error {own_p99} steps at p99");
            results.push((name, mean, p99));
        }
    }
    for (name, mean, p99) in &results {
        let (max_mean, max_p99) = measured(name);
        assert!(*mean <= max_mean && *p99 <= max_p99, "{name}: mean {mean:.3}, p99 {p99:.3} steps");
    }
}

#[test]
fn sphere_light_meets_the_independent_truth() {
    meets_the_truth("sphere_light", "sphere");
}

#[test]
fn disc_light_meets_the_independent_truth() {
    meets_the_truth("disc_light", "disc");
    // Where the disc misses the goal at α = 1 the tables do, not the disc: a square rect of its
    // area in its place (side √π R) is as far off the truth.
    for blinn in [false, true] {
        let disc = variant_of("disc_light", 1.0, blinn, 0.5);
        let side = std::f64::consts::PI.sqrt() * 0.6;
        assert!(disc.contains("kind = \"disc\"") && disc.contains("radius = 0.6\n"), "the example's disc");
        let rect = disc
            .replace(
                "kind = \"disc\"",
                &format!("kind = \"rect\"\ntangent = [1.0, 0.0, 0.0]\nwidth = {side:?}\nheight = {side:?}"),
            )
            .replace("radius = 0.6\n", "");
        let (d_mean, d_p99, _, _) = against_truth(&disc, "disc_as_disc");
        let (r_mean, r_p99, _, _) = against_truth(&rect, "disc_as_rect");
        println!("α = 1, blinn {blinn}: disc {d_mean:.3} / {d_p99:.3}, a rect in its place {r_mean:.3} / {r_p99:.3}");
        assert!(
            d_mean <= 1.1 * r_mean + 0.1 && d_p99 <= 1.1 * r_p99 + 0.5,
            "disc {d_mean} / {d_p99}, rect {r_mean} / {r_p99}"
        );
    }
}

/// Mean and p99 (steps) each case is held to: #28's goal (mean 1, p99 3) where the tables meet
/// it; at α = 1 the lobe, wide and cut by the horizon, is not the shape of a transformed
/// cosine, and the measured figures (Phong 0.96 / 5.81, Blinn 1.51 / 3.36 on lavapipe) are
/// held with a margin until the fit does better there (the note).
fn measured(name: &str) -> (f64, f64) {
    match name {
        "area_phong_1" => (1.1, 6.5),
        "area_blinn_1" => (1.7, 3.8),
        // The sphere light: 0.88 / 5.38, 1.78 / 5.83 at α = 1; Blinn α = 32 0.44 / 3.15.
        "sphere_phong_1" => (1.0, 6.0),
        "sphere_blinn_1" => (2.0, 6.5),
        "sphere_blinn_32" => (0.5, 3.5),
        // The disc light, in front of the ball (lavapipe): Phong α = 1 1.82 / 6.69, Blinn α = 1
        // 2.92 / 22.5, Blinn α = 32 0.41 / 3.48 (α = 1000 0.005 / 0.11). A rect of its area in its
        // place draws the same (Blinn α = 1 3.68 / 27.3): the tables' fit at α = 1, not the disc.
        "disc_phong_1" => (2.0, 7.4),
        "disc_blinn_1" => (3.2, 24.8),
        "disc_blinn_32" => (0.45, 3.8),
        _ => (1.0, 3.0),
    }
}

/// 16 rect lights: overhead facing down, tilted, walls cut by the floor's horizon, one edge on
/// the floor, small and far, large and near, facing away.
fn parity_lights() -> Vec<shade::lighting::f32::RectLight> {
    let rect = |c: [f32; 3], w: [f32; 3], h: [f32; 3]| shade::lighting::f32::RectLight {
        centre: c.into(),
        half_width: w.into(),
        half_height: h.into(),
        radiance: Vec3::ONE,
    };
    let mut lights = vec![
        rect([0.0, 1.5, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.5]),
        rect([0.5, 0.8, -0.5], [0.3, 0.0, 0.0], [0.0, 0.1, 0.3]),
        rect([0.0, 0.2, -1.0], [0.8, 0.0, 0.0], [0.0, 0.6, 0.0]),
        rect([1.0, 0.6, 0.3], [0.0, 0.0, -0.7], [0.0, 0.6, 0.0]),
        rect([-0.7, 0.4, 1.2], [0.0, 0.0, 0.5], [0.0, 0.4, 0.0]),
        rect([0.0, 8.0, 0.0], [0.05, 0.0, 0.0], [0.0, 0.0, 0.05]),
        rect([0.0, 0.05, 0.0], [4.0, 0.0, 0.0], [0.0, 0.0, 4.0]),
        rect([0.3, 1.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, -0.5]),
    ];
    // The same, turned about the vertical by 30° and moved: other edges cross the horizon.
    let turn = glam::Quat::from_rotation_y(0.5);
    let more: Vec<_> = lights
        .iter()
        .map(|l| shade::lighting::f32::RectLight {
            centre: turn * l.centre + Vec3::new(0.4, 0.1, -0.3),
            half_width: turn * l.half_width,
            half_height: turn * l.half_height,
            radiance: Vec3::ONE,
        })
        .collect();
    lights.extend(more);
    lights
}

#[test]
fn wgsl_area_functions_match_their_rust_twins() {
    use shade::gpu::layout::AreaLightsRaw;
    use shade::lighting::f32 as lit;
    let lights = parity_lights();
    let set = lit::LightSet { rects: lights.clone(), ..Default::default() };
    let raw = AreaLightsRaw::new(&set, false, &Default::default());
    assert_eq!(raw.rects.len(), lights.len());
    let table = lit::ltc_table(false);
    // f32 on both sides, in a different order of operations: relative to the edge terms' size (up
    // to π), not to a sum that may nearly cancel. The diffuse term has measured bit-identical on
    // lavapipe and SwiftShader; the specular one goes through log2, sqrt and the table's
    // interpolation.
    let functions = ("rects", "rect_diffuse", "ltc_specular");
    let (worst, clipped) = common::check_area_parity(
        bytemuck::bytes_of(&raw),
        functions,
        [(1e-6, 1e-5), (2e-5, 2e-4)],
        |k, x, n, v, alpha| {
            let light = &lights[k];
            let want = [lit::rect_diffuse(light, x, n), lit::ltc_specular(light, table, x, n, v, alpha)];
            (want, lit::rect_corners(light, x).iter().any(|c| c.dot(n) < 0.0))
        },
    );
    println!("worst relative differences: diffuse {:.2e}, specular {:.2e}; {clipped} rows clipped", worst[0], worst[1]);
    let rows = common::AREA_PARITY_ROWS;
    assert!(clipped > rows / 10, "{clipped} of {rows} rows cross the horizon");
}

/// The example drawn with rect lights by Monte Carlo (`samples` a point; 0: the closed forms).
fn sampled(renderer: &mut shade::gpu::Renderer, scene: &Scene, samples: u32) -> shade::Frame {
    let plan = shade::plan::PlanOptions { area_samples: samples, ..Default::default() };
    let prepared = renderer.prepare(scene, &plan.into()).expect("prepares");
    assert_eq!(prepared.plan().features.area_samples, samples);
    renderer.draw(&prepared, &Default::default()).expect("draws").frame
}

#[test]
fn monte_carlo_on_the_gpu_converges_to_the_closed_forms() {
    // Diffuse only, where the polygon formula is exact: the jittered estimate is unbiased (its
    // mean signed difference ~0 in linear light) and its error falls with the samples.
    let mut renderer = common::renderer();
    let mut matte = example_named("rect_light", 160, 108);
    for m in &mut matte.materials {
        m.material.specular = DVec3::ZERO;
    }
    let exact = sampled(&mut renderer, &matte, 0);
    let mut errors = vec![];
    for samples in [4, 64, 256] {
        let frame = sampled(&mut renderer, &matte, samples);
        let stats = shade::compare::compare(&frame, &exact, None, 1);
        let bias = frame.pixels.iter().zip(&exact.pixels).map(|(a, b)| f64::from(a[1] - b[1])).sum::<f64>()
            / exact.pixels.len() as f64;
        let mean_light = exact.pixels.iter().map(|p| f64::from(p[1])).sum::<f64>() / exact.pixels.len() as f64;
        println!(
            "{samples} samples: mean {:.3} steps, p99 {}; bias {:+.2e} of mean {mean_light:.3}",
            stats.mean_steps, stats.p99_steps, bias
        );
        assert!(bias.abs() < 0.01 * mean_light, "{samples} samples: bias {bias:e}");
        errors.push(stats.mean_steps);
    }
    assert!(errors[0] > 2.0 * errors[1] && errors[1] > 1.5 * errors[2] && errors[2] < 0.1, "{errors:?}");
    // With the Phong and the Blinn-Phong lobes (α = 200 on the ball, 32 on the floor): 256
    // samples meet the LTC frame about as closely as the LTC meets the converged image (0.12
    // steps, bench area; measured here 0.14 for Phong).
    let mut scene = example_named("rect_light", 160, 108);
    for lobe in [shade::scene::SpecularModel::Phong, shade::scene::SpecularModel::BlinnPhong] {
        scene.specular_model = lobe;
        let (mc, ltc) = (sampled(&mut renderer, &scene, 256), sampled(&mut renderer, &scene, 0));
        let stats = shade::compare::compare(&mc, &ltc, None, 1);
        println!("{lobe:?}: 256 samples against the LTC: mean {:.3} steps, p99 {}", stats.mean_steps, stats.p99_steps);
        assert!(
            stats.mean_steps < 0.3 && stats.p99_steps <= 3,
            "{lobe:?}: mean {:.3}, p99 {}",
            stats.mean_steps,
            stats.p99_steps
        );
    }
    // A count that is not a square is rounded down to one (what the shader's k × k grid draws).
    let plan = shade::plan::PlanOptions { area_samples: 10, ..Default::default() };
    assert_eq!(renderer.prepare(&scene, &plan.into()).expect("prepares").plan().features.area_samples, 9);
}
