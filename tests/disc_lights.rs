//! Disc lights (`kind = "disc"`):
//! - the diffuse factor's closed form (`lighting::*::disc_diffuse`) against the form factor of a
//!   parallel disc seen from a point off its axis, derived by hand below; against a quadrature over
//!   the disc's area where the horizon cuts it; the far-field limit; the delicate cases (on the
//!   axis, touching the rim, in the light's plane, behind it, a receiver on the horizon's edge);
//! - the specular factor (the LTC over the disc's octagon) against the lobe integrated over the
//!   disc itself;
//! - the WGSL twins (`shaders/fragments/area.wgsl`) against the Rust `f32` ones on a grid of inputs.

use shade_test_common as common;

use glam::{DVec3, Vec3};
use shade::lighting::f64::{DiscLight, disc_diffuse, disc_specular, ltc_lookup, ltc_table};
use shade::lighting::ltc::Lobe;
use std::f64::consts::PI;

/// The disc of radius `r` at height `h` above the origin, facing down.
fn ceiling_disc(r: f64, h: f64) -> DiscLight {
    DiscLight { centre: DVec3::new(0.0, h, 0.0), normal: DVec3::NEG_Y, radius: r, radiance: DVec3::ONE }
}

/// `∫ cos θ dω` of a disc of radius `R` over a point at height `h` and distance `ρ` off its axis,
/// the point's normal along the axis (towards the disc): `π F` with the form factor
/// `F = ½ [1 − (h² + ρ² − R²) / √((h² + ρ² + R²)² − 4R²ρ²)]`. Derived by integrating
/// `cos θ cos θ′/(π d²) = h²/(π d⁴)` over the disc in polar coordinates about the point's foot:
/// `∫₀^{2π} ∫ h² s ds dφ / (h² + s²)²` over the chords of the disc seen from the foot, whose inner
/// integral is `½ [1 − h²/(h² + s²)]` between the chord's ends; the φ-integral of
/// `1/(h² + s(φ)²)` along a circle off-centre is `2π / √((h² + ρ² + R²)² − 4R²ρ²)`
/// (the Poisson-kernel integral `∫ dφ/(a + b cos φ) = 2π/√(a² − b²)`).
fn parallel_disc(r: f64, h: f64, rho: f64) -> f64 {
    let a = h * h + rho * rho + r * r;
    PI * 0.5 * (1.0 - (h * h + rho * rho - r * r) / (a * a - 4.0 * r * r * rho * rho).sqrt())
}

/// `∫ max(n·ω, 0) f(ω) dω` over the disc from `x`, by the midpoint rule on `k` rings of equal
/// area by `4k` sectors (`dω = cos θ′ dA / d²`).
fn disc_integral(light: &DiscLight, x: DVec3, n: DVec3, k: usize, f: impl Fn(DVec3) -> f64) -> f64 {
    let (u, v) = light.normal.any_orthonormal_pair();
    let area = PI * light.radius * light.radius;
    let cells = (k * 4 * k) as f64;
    let mut sum = 0.0;
    for i in 0..k {
        let s = light.radius * ((i as f64 + 0.5) / k as f64).sqrt();
        for j in 0..4 * k {
            let phi = 2.0 * PI * (j as f64 + 0.5) / (4 * k) as f64;
            let p = light.centre + (u * phi.cos() + v * phi.sin()) * s;
            let to = p - x;
            let d2 = to.length_squared();
            let w = to / d2.sqrt();
            let cos_emit = -w.dot(light.normal);
            let cos = n.dot(w);
            if cos > 0.0 && cos_emit > 0.0 {
                sum += cos * f(w) * cos_emit / d2;
            }
        }
    }
    sum * area / cells
}

/// Whether the plane through `x` perpendicular to `n` cuts the disc's rim.
fn cut_by_horizon(light: &DiscLight, x: DVec3, n: DVec3) -> bool {
    let (u, v) = light.normal.any_orthonormal_pair();
    let heights = (0..360).map(|i| {
        let phi = (i as f64).to_radians();
        n.dot(light.centre + (u * phi.cos() + v * phi.sin()) * light.radius - x)
    });
    let (lo, hi) = heights.fold((f64::MAX, f64::MIN), |(lo, hi), h| (lo.min(h), hi.max(h)));
    lo < 0.0 && hi > 0.0
}

#[test]
fn the_closed_form_matches_the_parallel_disc_by_hand() {
    for (r, h, rho) in [(1.0, 1.0, 0.0), (0.5, 2.0, 0.3), (1.0, 0.5, 1.0), (2.0, 0.1, 5.0), (0.3, 3.0, 10.0)] {
        let light = ceiling_disc(r, h);
        let x = DVec3::new(rho * 0.6, 0.0, rho * 0.8);
        let e = disc_diffuse(&light, x, DVec3::Y);
        let want = parallel_disc(r, h, rho);
        assert!((e - want).abs() <= 1e-12 * want.max(1e-3), "R {r}, h {h}, ρ {rho}: {e} against {want}");
    }
    // On the axis: π R²/(h² + R²).
    let e = disc_diffuse(&ceiling_disc(1.0, 2.0), DVec3::ZERO, DVec3::Y);
    assert!((e - PI / 5.0).abs() < 1e-14, "{e}");
}

#[test]
fn the_closed_form_matches_the_disc_integrated_where_the_horizon_cuts_it() {
    // Tilted receivers beside and under the disc: the horizon cuts it in most of these.
    let light = DiscLight {
        centre: DVec3::new(0.2, 1.0, -0.1),
        normal: DVec3::new(0.3, -1.0, 0.2).normalize(),
        radius: 0.8,
        radiance: DVec3::ONE,
    };
    let mut clipped = 0;
    for (i, (x, n)) in [
        (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.3, 0.0)),
        (DVec3::new(1.5, 0.5, 0.0), DVec3::new(-1.0, 0.2, 0.1)),
        (DVec3::new(0.3, 0.2, 0.4), DVec3::new(0.0, 0.1, -1.0)),
        (DVec3::new(-1.0, 0.0, 1.0), DVec3::new(1.0, 1.0, -1.0)),
        (DVec3::new(0.0, 0.5, 0.0), DVec3::new(0.0, 0.0, 1.0)),
        (DVec3::new(0.9, 0.6, 0.1), DVec3::new(-1.0, 0.0, 0.0)),
        (DVec3::new(-0.2, 0.4, 0.7), DVec3::new(0.0, 0.4, -1.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let n = n.normalize();
        let e = disc_diffuse(&light, x, n);
        let want = disc_integral(&light, x, n, 1000, |_| 1.0);
        clipped += usize::from(cut_by_horizon(&light, x, n));
        assert!((e - want).abs() <= 2e-5 + 1e-4 * want, "case {i}: {e} against {want}");
    }
    assert!(clipped >= 4, "{clipped} cases cut");
}

#[test]
fn a_far_disc_acts_as_a_point_light_of_intensity_l_a_cos() {
    let light = DiscLight {
        centre: DVec3::new(3.0, 40.0, -5.0),
        normal: DVec3::new(-0.2, -1.0, 0.4).normalize(),
        radius: 0.05,
        radiance: DVec3::ONE,
    };
    let (x, n) = (DVec3::new(1.0, 0.0, 2.0), DVec3::new(0.1, 1.0, -0.2).normalize());
    let to = light.centre - x;
    let w = to.normalize();
    let point = PI * 0.05 * 0.05 * n.dot(w) * -light.normal.dot(w) / to.length_squared();
    let e = disc_diffuse(&light, x, n);
    assert!((e / point - 1.0).abs() < 1e-5, "{e} against {point}");
}

#[test]
fn delicate_cases_stay_exact_and_finite() {
    let light = ceiling_disc(1.0, 1.0);
    // In the light's plane and behind it: nothing.
    assert_eq!(disc_diffuse(&light, DVec3::new(3.0, 1.0, 0.0), DVec3::Y), 0.0);
    assert_eq!(disc_diffuse(&light, DVec3::new(0.0, 2.0, 0.0), DVec3::NEG_Y), 0.0);
    // Facing away: nothing. The horizon just touching the rim from below (n·d = −R m): nothing,
    // and continuous on the way there.
    assert_eq!(disc_diffuse(&light, DVec3::ZERO, DVec3::NEG_Y), 0.0);
    let touching = DVec3::new(1.0, -1.0, 0.0).normalize();
    assert_eq!(disc_diffuse(&light, DVec3::ZERO, touching), 0.0);
    let nearly = disc_diffuse(&light, DVec3::ZERO, DVec3::new(1.0, -0.999, 0.0).normalize());
    assert!((0.0..1e-5).contains(&nearly), "{nearly}");
    // A hair off the axis (B → 0, where the textbook antiderivatives divide by B): continuous,
    // wholly above the horizon and cut by it.
    for n in [DVec3::new(0.6, 0.8, 0.0), DVec3::new(0.8, 0.6, 0.0)] {
        assert_eq!(cut_by_horizon(&light, DVec3::ZERO, n), n.x > 0.7);
        let axis = disc_diffuse(&light, DVec3::ZERO, n);
        for eps in [1e-3, 1e-6, 1e-9, 1e-12] {
            let e = disc_diffuse(&light, DVec3::new(eps, 0.0, eps), n);
            assert!((e - axis).abs() < 10.0 * eps + 1e-14, "{eps}: {e} against {axis}");
        }
    }
    // Exactly on a tilted disc's axis (where rounding leaves the in-plane part pointing anywhere,
    // even out of the plane) as a hair off it.
    let normal = DVec3::new(-0.654, -0.393, 0.646).normalize();
    let tilted = DiscLight { centre: DVec3::ZERO, normal, radius: 1.72, radiance: DVec3::ONE };
    let n = DVec3::new(0.477, -0.472, 0.742).normalize();
    let on = disc_diffuse(&tilted, normal * 1.18, n);
    let off = disc_diffuse(&tilted, normal * 1.18 + normal.any_orthonormal_vector() * 1e-7, n);
    assert!((on - off).abs() < 1e-6, "{on} against {off}");
    // The horizon through the disc's centre: half of it above, by symmetry of the integrand's
    // sign... measured against the quadrature.
    let (x, n) = (DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0));
    let e = disc_diffuse(&light, x, n);
    let want = disc_integral(&light, x, n, 1000, |_| 1.0);
    assert!((e - want).abs() < 1e-5, "{e} against {want}");
    // A disc standing on the floor, touching it at the origin: receivers ever closer to the
    // contact point stay finite and within [0, π], and meet the quadrature while it can resolve them.
    let standing = DiscLight { centre: DVec3::new(0.0, 0.5, 0.0), normal: DVec3::X, radius: 0.5, radiance: DVec3::ONE };
    for eps in [0.3, 0.1, 0.03, 1e-2, 1e-4, 1e-6] {
        let x = DVec3::new(eps, 0.0, 0.0);
        let e = disc_diffuse(&standing, x, DVec3::Y);
        assert!(e.is_finite() && (0.0..=PI).contains(&e), "{eps}: {e}");
        if eps >= 0.03 {
            let want = disc_integral(&standing, x, DVec3::Y, 1500, |_| 1.0);
            assert!((e - want).abs() < 2e-4 * want.max(1.0), "{eps}: {e} against {want}");
        }
    }
    // A receiver on the rim's edge, in front: half the sky's cosine weight at most.
    let e = disc_diffuse(&ceiling_disc(1.0, 1e-6), DVec3::new(1.0, 0.0, 0.0), DVec3::Y);
    assert!(e.is_finite() && (e - PI / 2.0).abs() < 1e-3, "{e}");
    // Under a huge disc: the whole hemisphere, π.
    let e = disc_diffuse(&ceiling_disc(1e4, 1e-3), DVec3::ZERO, DVec3::Y);
    assert!((e - PI).abs() < 1e-6, "{e}");
}

#[test]
fn the_f32_twin_keeps_the_f64_digits() {
    let mut worst: f64 = 0.0;
    let mut rng = Rng(12345);
    let mut next = || rng.next();
    for i in 0..20_000 {
        let dir = |r: &mut dyn FnMut() -> f64| DVec3::new(r() - 0.5, r() - 0.5, r() - 0.5).normalize();
        let normal = dir(&mut next);
        let radius = 0.05 + 2.0 * next();
        // Some receivers a hair off the axis, where B is tiny.
        let offset = if i % 4 == 0 { dir(&mut next) * 1e-6 } else { dir(&mut next) * 3.0 * next() };
        let x = offset + normal * (0.01 + 3.0 * next());
        let n = dir(&mut next);
        let light = DiscLight { centre: DVec3::ZERO, normal, radius, radiance: DVec3::ONE };
        let e = disc_diffuse(&light, x, n);
        let f = shade::lighting::f32::DiscLight {
            centre: glam::Vec3::ZERO,
            normal: normal.as_vec3(),
            radius: radius as f32,
            radiance: glam::Vec3::ONE,
        };
        let e32 = f64::from(shade::lighting::f32::disc_diffuse(&f, x.as_vec3(), n.as_vec3()));
        worst = worst.max((e32 - e).abs());
    }
    println!("worst |f32 − f64| {worst:.2e}");
    // One 8-bit step of a light of radiance 1 on a white surface is 1/255 of π·(1/π) = 0.0039.
    assert!(worst < 2e-5, "worst f32 error {worst}");
}

#[test]
fn disc_specular_meets_the_lobe_integrated_over_the_disc() {
    let mut rng = Rng(99);
    for (lobe, blinn) in [(Lobe::Phong, false), (Lobe::Blinn, true)] {
        for alpha in [0.0f64, 1.0, 32.0, 1000.0, 10000.0] {
            let table = ltc_table(blinn);
            let (mut sum, mut worst, mut count) = (0.0, 0.0f64, 0);
            for _ in 0..24 {
                let tilt = DVec3::new(rng.next() - 0.5, -2.0, rng.next() - 0.5).normalize();
                let light = DiscLight {
                    centre: DVec3::new(rng.next() * 2.0 - 1.0, 1.5 + rng.next(), rng.next() * 2.0 - 1.0),
                    normal: tilt,
                    radius: 0.2 + 0.6 * rng.next(),
                    radiance: DVec3::ONE,
                };
                let x = DVec3::new(rng.next() * 4.0 - 2.0, 0.0, rng.next() * 4.0 - 2.0);
                let eye = DVec3::new(rng.next() * 6.0 - 3.0, 0.3 + rng.next() * 3.0, rng.next() * 6.0 - 3.0);
                let v = (eye - x).normalize();
                // Rings a tenth of the lobe's width seen from the light's distance, at least 200.
                let k = ((20.0 / (light.centre.y * (2.0 / (alpha + 1.0)).sqrt())) as usize).clamp(200, 2000);
                // The lobes written here from their definitions (n = +y).
                let value = |l: DVec3| {
                    let base = match lobe {
                        Lobe::Phong => v.dot(DVec3::Y * (2.0 * l.y) - l),
                        Lobe::Blinn => (l + v).normalize().y,
                    };
                    if alpha == 0.0 { 1.0 } else { base.max(0.0).powf(alpha) }
                };
                let expected = disc_integral(&light, x, DVec3::Y, k, |l| value(l) / l.y);
                let s = disc_specular(&light, table, x, DVec3::Y, v, alpha);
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

/// A small deterministic generator (PCG's LCG step), uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 16 disc lights: overhead facing down, tilted, upright ones cut by the floor's horizon, one
/// touching the floor, small and far, large and near, facing away, and the same turned and moved.
fn parity_lights() -> Vec<shade::lighting::f32::DiscLight> {
    let disc = |c: [f32; 3], n: [f32; 3], r: f32| shade::lighting::f32::DiscLight {
        centre: c.into(),
        normal: Vec3::from(n).normalize(),
        radius: r,
        radiance: Vec3::ONE,
    };
    let mut lights = vec![
        disc([0.0, 1.5, 0.0], [0.0, -1.0, 0.0], 0.8),
        disc([0.5, 0.8, -0.5], [0.3, -1.0, 0.2], 0.3),
        disc([0.0, 0.2, -1.0], [0.0, 0.0, 1.0], 0.6),
        disc([1.0, 0.6, 0.3], [-1.0, 0.0, 0.0], 0.6),
        disc([-0.7, 0.4, 1.2], [0.0, 0.0, -1.0], 0.4),
        disc([0.0, 8.0, 0.0], [0.0, -1.0, 0.0], 0.05),
        disc([0.0, 0.05, 0.0], [0.0, -1.0, 0.0], 4.0),
        disc([0.3, 1.0, 0.0], [0.0, 1.0, 0.0], 0.5),
    ];
    let turn = glam::Quat::from_rotation_y(0.5);
    let more: Vec<_> = lights
        .iter()
        .map(|l| shade::lighting::f32::DiscLight {
            centre: turn * l.centre + Vec3::new(0.4, 0.1, -0.3),
            normal: turn * l.normal,
            ..*l
        })
        .collect();
    lights.extend(more);
    lights
}

#[test]
fn wgsl_disc_functions_match_their_rust_twins() {
    use shade::gpu::layout::AreaLightsRaw;
    use shade::lighting::f32 as lit;
    let lights = parity_lights();
    let set = lit::LightSet { discs: lights.clone(), ..Default::default() };
    let raw = AreaLightsRaw::new(&set, false, &Default::default());
    let table = lit::ltc_table(false);
    // f32 on both sides, the GPU's own log and sqrt: relative to the terms' size (up to π).
    let functions = ("discs", "disc_diffuse", "disc_specular");
    let (worst, clipped) =
        common::check_area_parity(bytemuck::bytes_of(&raw), functions, [(2e-5, 2e-4); 2], |k, x, n, v, alpha| {
            let light = &lights[k];
            let want = [lit::disc_diffuse(light, x, n), lit::disc_specular(light, table, x, n, v, alpha)];
            (want, lit::disc_octagon(light, x).iter().any(|c| c.dot(n) < 0.0))
        });
    println!("worst relative differences: diffuse {:.2e}, specular {:.2e}; {clipped} rows clipped", worst[0], worst[1]);
    let rows = common::AREA_PARITY_ROWS;
    assert!(clipped > rows / 10, "{clipped} of {rows} rows cross the horizon");
}

#[test]
fn the_soft_filter_of_a_disc_is_the_ellipse_in_its_quad() {
    use glam::DVec2;
    use shade::lighting::f64::{SoftLight, ellipse_distance, quad_coordinates, soft_radius};
    // A square of half-side 3 about (1, 2): its inscribed circle has radius 3, so the distance
    // inside is 3 − |d − c| exactly, and the coordinates are (d − c)/3.
    let square = [DVec2::new(-2.0, -1.0), DVec2::new(-2.0, 5.0), DVec2::new(4.0, 5.0), DVec2::new(4.0, -1.0)];
    for d in [DVec2::new(1.5, 2.5), DVec2::new(-1.0, 2.0), DVec2::new(5.0, 6.0), DVec2::new(1.0, 2.0 + 1e-9)] {
        let r = (d - DVec2::new(1.0, 2.0)).length();
        assert!((ellipse_distance(&square, d) - (3.0 - r)).abs() < 1e-12, "{d}");
        let q = quad_coordinates(&square, d);
        assert!((q.truncate().length() - r / 3.0).abs() < 1e-12 && q.z != 0.0, "{d}");
    }
    assert_eq!(ellipse_distance(&square, DVec2::new(1.0, 2.0)), 3.0);
    // Squashed to half-axes 3 along x and 1 along y (an ellipse x²/9 + y² = 1 about the origin):
    // on the axes the distance to the rim is exact, and a point on the rim is at ρ = 1.
    let flat = [DVec2::new(-3.0, -1.0), DVec2::new(-3.0, 1.0), DVec2::new(3.0, 1.0), DVec2::new(3.0, -1.0)];
    assert!((ellipse_distance(&flat, DVec2::new(1.0, 0.0)) - 2.0).abs() < 1e-12);
    assert!((ellipse_distance(&flat, DVec2::new(0.0, 0.5)) - 0.5).abs() < 1e-12);
    assert!(ellipse_distance(&flat, DVec2::new(0.0, 1.5)) < 0.0);
    let disc = SoftLight { centre: DVec3::ZERO, radius: 0.0, half_width: DVec3::X, half_height: DVec3::Z, round: true };
    let rect = SoftLight { round: false, ..disc };
    let rim = DVec2::new(3.0 * 0.6, 0.8);
    assert!((soft_radius(&disc, &flat, 0.0, 1.0, rim) - 1.0).abs() < 1e-12);
    // The rect's Chebyshev radius puts the same point inside its quad.
    assert!((soft_radius(&rect, &flat, 0.0, 1.0, rim) - 0.8).abs() < 1e-12);
    // Scaled to a depth by k: d / k is what lies in the shape.
    assert!((soft_radius(&disc, &flat, 0.0, 2.0, rim * 2.0) - 1.0).abs() < 1e-12);
    // Seen edge-on (no area): minus the distance from the centre, and at its edge.
    let line = [DVec2::new(-1.0, 0.0), DVec2::new(-1.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 0.0)];
    assert_eq!(ellipse_distance(&line, DVec2::new(0.0, 2.0)), -2.0);
    assert_eq!(soft_radius(&disc, &line, 0.0, 1.0, DVec2::new(0.0, 2.0)), 1.0);
}

#[test]
fn a_disc_light_survives_saving_and_loading() {
    let path = common::root().join("assets/scenes/area/disc_light.toml");
    let scene = shade::Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let text = shade::scene::edit::to_toml(&scene).expect("saves");
    let again = shade::Scene::from_toml_str_in(&text, "saved", "saved", std::path::Path::new(".")).expect("loads");
    assert_eq!(again.lights, scene.lights);
    assert!(matches!(
        again.lights[1],
        shade::scene::Light::Disc {
            radius: 0.6,
            shadow: shade::scene::Shadow { enabled: true, resolution: 512, .. },
            ..
        }
    ));
}
