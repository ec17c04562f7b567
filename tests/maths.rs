//! Closed-form oracles on the library's maths alone, no GPU: the lighting functions (in f64
//! and f32: one source file compiled twice), the shadow lookup, the normals, the camera and
//! the transform. Every expected value is worked out by hand here from the formula in the
//! function's documentation or README's "The shading model"; nothing is computed with the
//! code under test. These are the tests `scripts/mutants.sh` runs its mutants against.

use glam::{DMat4, DVec2, DVec3, DVec4, Vec3};
use shade::lighting::f32 as l32;
use shade::lighting::f64::{self as lit, DirectionalLight, Incident, LightSet, Material, PointLight, SpotLight};
use shade::lighting::{LightRef, constants};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(close(got, want, tol), "{what}: {got} (expected {want})");
}

fn assert_vec(what: &str, got: DVec3, want: DVec3, tol: f64) {
    assert!(
        (got - want).abs().max_element() <= tol * (1.0 + want.abs().max_element()),
        "{what}: {got} (expected {want})"
    );
}

// ------------------------------------------------------------------ scalar helpers

#[test]
fn safe_pow_is_max_base_0_to_the_e_with_0_to_the_0_equal_1() {
    assert_eq!(lit::safe_pow(0.5, 2.0), 0.25);
    assert_eq!(lit::safe_pow(2.0, 3.0), 8.0);
    assert_close("0.81^0.5", lit::safe_pow(0.81, 0.5), 0.9, 1e-15);
    for base in [-1.0, -0.5, 0.0, 0.3, 7.0] {
        assert_eq!(lit::safe_pow(base, 0.0), 1.0, "{base}^0");
        assert_eq!(l32::safe_pow(base as f32, 0.0), 1.0, "{base}^0 (f32)");
    }
    assert_eq!(lit::safe_pow(0.0, 1.0), 0.0);
    assert_eq!(lit::safe_pow(-0.5, 3.0), 0.0, "a negative base is clamped to 0");
    assert_eq!(lit::safe_pow(-0.5, 2.0), 0.0, "… also for even exponents");
    assert_eq!(l32::safe_pow(0.5, 3.0), 0.125);
}

#[test]
fn normalize_or_divides_by_the_length_or_falls_back() {
    let fb = DVec3::new(0.0, 0.0, 1.0);
    assert_vec("(3, 4, 0)", lit::normalize_or(DVec3::new(3.0, 4.0, 0.0), fb), DVec3::new(0.6, 0.8, 0.0), 1e-15);
    assert_vec("(0, -2, 0)", lit::normalize_or(DVec3::new(0.0, -2.0, 0.0), fb), DVec3::NEG_Y, 0.0);
    assert_eq!(lit::normalize_or(DVec3::ZERO, fb), fb);
    assert_eq!(lit::normalize_or(DVec3::splat(1e-20), fb), fb, "|v|² = 3e-40 < MIN_VEC_LEN_SQ");
    assert_eq!(lit::normalize_or(DVec3::new(f64::NAN, 0.0, 0.0), fb), fb);
    assert_eq!(lit::normalize_or(DVec3::new(f64::INFINITY, 0.0, 0.0), fb), fb);
    assert_eq!(lit::normalize_or(DVec3::new(1e200, 0.0, 0.0), fb), fb, "|v|² overflows to inf");
    // Just above the threshold |v|² = 1e-30: normalised, not the fallback.
    assert_vec("tiny", lit::normalize_or(DVec3::new(2e-15, 0.0, 0.0), fb), DVec3::X, 1e-15);
    assert_vec("f32", l32::normalize_or(Vec3::new(0.0, 3.0, 4.0), Vec3::X).as_dvec3(), DVec3::new(0.0, 0.6, 0.8), 1e-7);
    assert_eq!(l32::normalize_or(Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::X), Vec3::X);
}

#[test]
fn reflection_is_2_n_dot_l_n_minus_l() {
    let l = DVec3::new(1.0, 1.0, 0.0) / 2f64.sqrt();
    assert_vec("r", lit::reflect_about(DVec3::Y, l), DVec3::new(-1.0, 1.0, 0.0) / 2f64.sqrt(), 1e-15);
    // Not unit n: 2 (n·l) n − l with n = (0, 2, 0), l = (1, 1, 0): (−1, 7, 0).
    assert_vec(
        "scaled n",
        lit::reflect_about(DVec3::new(0.0, 2.0, 0.0), DVec3::new(1.0, 1.0, 0.0)),
        DVec3::new(-1.0, 7.0, 0.0),
        0.0,
    );
}

// ------------------------------------------------------------------ lobes and reflectance

/// `r` turned by `angle` about Z (both in the XY plane).
fn turned(r: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    DVec3::new(r.x * c - r.y * s, r.x * s + r.y * c, r.z)
}

#[test]
fn the_phong_lobe_is_cos_to_the_alpha_of_the_angle_from_the_mirror_direction() {
    let n = DVec3::Y;
    let l = DVec3::new(0.6, 0.8, 0.0);
    let r = DVec3::new(-0.6, 0.8, 0.0);
    for (alpha, delta) in [(1.0, 0.3), (8.0, 0.2), (100.0, 0.05)] {
        let v = turned(r, delta);
        assert_close(&format!("α = {alpha}"), lit::phong_lobe(n, l, v, alpha), delta.cos().powf(alpha), 1e-12);
    }
    assert_close("at the mirror", lit::phong_lobe(n, l, r, 50.0), 1.0, 1e-12);
    // Beyond 90° from r: 0 (the base is clamped), and 1 for α = 0.
    let away = turned(r, 2.0);
    assert_eq!(lit::phong_lobe(n, l, away, 4.0), 0.0);
    assert_eq!(lit::phong_lobe(n, l, away, 0.0), 1.0);
}

#[test]
fn the_blinn_lobe_is_n_dot_h_to_the_alpha_with_h_the_half_vector() {
    let n = DVec3::Y;
    // l and v at ±30° from the normal in the XY plane: h = n, n·h = 1.
    let (l, v) = (DVec3::new(0.5, 0.75f64.sqrt(), 0.0), DVec3::new(-0.5, 0.75f64.sqrt(), 0.0));
    assert_close("h = n", lit::blinn_lobe(n, l, v, 20.0), 1.0, 1e-12);
    // l along n, v at 60° from it: h at 30°, n·h = cos 30°.
    let v60 = DVec3::new(0.75f64.sqrt(), 0.5, 0.0);
    assert_close("h at 30°", lit::blinn_lobe(n, DVec3::Y, v60, 4.0), (30f64.to_radians().cos()).powi(4), 1e-12);
    // l = −v: h falls back to n.
    assert_close("l = −v", lit::blinn_lobe(n, l, -l, 7.0), 1.0, 1e-12);
}

fn material(specular: f64, shininess: f64) -> Material {
    Material {
        ambient: DVec3::new(0.1, 0.2, 0.3),
        diffuse: DVec3::new(0.5, 0.25, 0.125),
        specular: DVec3::splat(specular),
        shininess,
        emissive: DVec3::new(0.01, 0.02, 0.03),
    }
}

#[test]
fn reflectance_is_diffuse_n_dot_l_plus_the_gated_lobe() {
    let m = material(0.5, 10.0);
    let n = DVec3::Y;
    let l = DVec3::new(0.6, 0.8, 0.0);
    let v = turned(DVec3::new(-0.6, 0.8, 0.0), 0.1);
    let lobe = 0.1f64.cos().powf(10.0);
    let want = m.diffuse * 0.8 + DVec3::splat(0.5 * lobe);
    assert_vec("Phong", lit::reflectance(&m, n, l, v, false), want, 1e-12);
    // Blinn: h = normalize(l + v).
    let h = (l + v).normalize();
    let want_blinn = m.diffuse * 0.8 + DVec3::splat(0.5 * h.y.powf(10.0));
    assert_vec("Blinn", lit::reflectance(&m, n, l, v, true), want_blinn, 1e-12);
    // n·l ≤ 0: exactly zero, lobe included (v placed where the ungated lobe is 1).
    let below = DVec3::new(0.6, -0.8, 0.0);
    assert_eq!(lit::reflectance(&m, n, below, lit::reflect_about(n, below), false), DVec3::ZERO);
    assert_eq!(lit::reflectance(&m, n, DVec3::X, DVec3::Y, true), DVec3::ZERO, "n·l = 0 is unlit");
    assert_eq!(lit::lambert(&m, n, below), DVec3::ZERO);
    assert_eq!(lit::lambert(&m, n, DVec3::X), DVec3::ZERO);
    assert_vec("Lambert", lit::lambert(&m, n, l), m.diffuse * 0.8, 1e-15);
}

// ------------------------------------------------------------------ falloff and cones

#[test]
fn inverse_square_is_one_over_d_squared_capped_at_min_dist_sq() {
    assert_eq!(lit::inverse_square(4.0), 0.25);
    assert_close("1/0.01", lit::inverse_square(0.01), 100.0, 1e-15);
    assert_eq!(lit::inverse_square(0.0), 1e12);
    assert_eq!(lit::inverse_square(1e-13), 1e12, "below the cap");
    assert_eq!(constants::MIN_DIST_SQ, 1e-12);
}

#[test]
fn the_range_window_is_clamp_1_minus_q_squared_squared() {
    // q = d²/range²: d = range/2 → q = 1/4, w = (1 − 1/16)² = 225/256.
    assert_eq!(lit::range_window(1.0, 2.0), 225.0 / 256.0);
    // d² = 0.5 range² → w = (1 − 1/4)² = 9/16.
    assert_eq!(lit::range_window(2.0, 2.0), 9.0 / 16.0);
    assert_eq!(lit::range_window(0.0, 3.0), 1.0);
    assert_eq!(lit::range_window(4.0, 2.0), 0.0, "d = range");
    assert_eq!(lit::range_window(9.0, 2.0), 0.0, "past the range");
    assert_eq!(lit::range_window(1e6, 0.0), 1.0, "range 0: unlimited");
    assert_eq!(lit::range_window(1e6, -1.0), 1.0, "a non-positive range is unlimited");
}

#[test]
fn the_spot_edge_is_t_squared_between_the_inner_and_outer_cosines() {
    let (outer, inner) = (0.8, 0.9);
    // t = (cos φ − cos θo)/(cos θi − cos θo), s = t².
    assert_close("t = ½", lit::spot_edge(0.85, outer, inner), 0.25, 1e-12);
    assert_close("t = ¼", lit::spot_edge(0.825, outer, inner), 0.0625, 1e-12);
    assert_eq!(lit::spot_edge(0.95, outer, inner), 1.0, "inside the inner cone");
    assert_eq!(lit::spot_edge(0.7, outer, inner), 0.0, "outside the outer cone");
    assert_eq!(lit::spot_edge(0.85, outer, outer), 1.0, "no soft edge");
    assert_eq!(lit::spot_edge(0.85, outer, 0.7), 1.0, "an inner angle past the cutoff: no soft edge");
    assert_eq!(lit::spot_edge(0.85, outer, f64::NAN), 1.0);
}

#[test]
fn the_spot_cone_is_cos_to_the_e_inside_the_closed_cone_and_0_outside() {
    let c = 0.8;
    assert_close("inside", lit::spot_cone(0.9, c, c, 3.0), 0.729, 1e-12);
    assert_close("on the edge: inside (closed cone)", lit::spot_cone(c, c, c, 2.0), 0.64, 1e-15);
    assert_eq!(lit::spot_cone(0.79, c, c, 2.0), 0.0, "outside");
    assert_eq!(lit::spot_cone(0.9, c, c, 0.0), 1.0, "exponent 0");
    // With a soft edge: cos^e φ · t², t = (0.85 − 0.8)/(0.9 − 0.8) = ½.
    assert_close("soft", lit::spot_cone(0.85, c, 0.9, 2.0), 0.85 * 0.85 * 0.25, 1e-12);
}

// ------------------------------------------------------------------ incident light

#[test]
fn a_point_light_delivers_window_times_l_over_d_squared_towards_it() {
    let light = PointLight { position: DVec3::new(0.0, 3.0, 4.0), radiance: DVec3::new(10.0, 20.0, 5.0), range: 0.0 };
    let inc = lit::point_incident(&light, DVec3::ZERO, DVec3::Y);
    assert_vec("l", inc.l, DVec3::new(0.0, 0.6, 0.8), 1e-15);
    assert_vec("L/d²", inc.radiance, DVec3::new(0.4, 0.8, 0.2), 1e-15);
    assert_eq!(lit::point_incident_unlimited(&light, DVec3::ZERO, DVec3::Y), inc);
    // With range 10: d = 5, q = 1/4, w = 225/256.
    let ranged = PointLight { range: 10.0, ..light };
    let inc = lit::point_incident(&ranged, DVec3::ZERO, DVec3::Y);
    assert_vec("w L/d²", inc.radiance, DVec3::new(0.4, 0.8, 0.2) * (225.0 / 256.0), 1e-15);
    // A light at the point: l is the normal, the falloff capped.
    let at = PointLight { position: DVec3::ONE, radiance: DVec3::ONE, range: 0.0 };
    let inc = lit::point_incident(&at, DVec3::ONE, DVec3::Z);
    assert_eq!(inc.l, DVec3::Z);
    assert_eq!(inc.radiance, DVec3::splat(1e12));
    assert_eq!(lit::point_incident_unlimited(&at, DVec3::ONE, DVec3::X).l, DVec3::X);
}

#[test]
fn a_spot_light_delivers_cone_times_window_times_l_over_d_squared() {
    let cos_cutoff = 0.5f64; // 60°
    let spot = SpotLight {
        position: DVec3::new(0.0, 2.0, 0.0),
        axis: DVec3::NEG_Y,
        cos_cutoff,
        cos_inner: cos_cutoff,
        exponent: 2.0,
        radiance: DVec3::splat(8.0),
        range: 0.0,
    };
    // Straight below at distance 2: cos φ = 1, L/d² = 2.
    let inc = lit::spot_incident(&spot, DVec3::ZERO);
    assert_vec("l", inc.l, DVec3::Y, 1e-15);
    assert_vec("on axis", inc.radiance, DVec3::splat(2.0), 1e-15);
    // At (2, 0, 0): d² = 8, cos φ = 2/√8, cone = cos² φ = ½: L/d² · ½ = ½.
    let inc = lit::spot_incident(&spot, DVec3::new(2.0, 0.0, 0.0));
    assert_vec("45°", inc.radiance, DVec3::splat(0.5), 1e-12);
    // At (4, 0, 0): φ > 60°: nothing.
    assert_eq!(lit::spot_incident(&spot, DVec3::new(4.0, 0.0, 0.0)).radiance, DVec3::ZERO);
    // With range 4: d = 2, q = 1/4 → 225/256 on the axis.
    let ranged = SpotLight { range: 4.0, ..spot };
    assert_vec("ranged", lit::spot_incident(&ranged, DVec3::ZERO).radiance, DVec3::splat(2.0 * 225.0 / 256.0), 1e-12);
    // At the light: l falls back to −axis (on axis, lit), capped falloff.
    let inc = lit::spot_incident(&spot, spot.position);
    assert_eq!(inc.l, DVec3::Y);
    assert_eq!(inc.radiance, DVec3::splat(8e12));
}

#[test]
fn a_directional_light_delivers_l_unattenuated() {
    let d = DirectionalLight { to_light: DVec3::new(0.0, 0.6, 0.8), radiance: DVec3::new(1.0, 2.0, 3.0) };
    assert_eq!(lit::directional_incident(&d), Incident { l: d.to_light, radiance: d.radiance });
}

// ------------------------------------------------------------------ the sum

fn one_of_each() -> LightSet {
    LightSet {
        ambient: DVec3::new(0.5, 0.5, 0.5),
        points: vec![PointLight { position: DVec3::new(0.0, 2.0, 0.0), radiance: DVec3::splat(4.0), range: 0.0 }],
        spots: vec![SpotLight {
            position: DVec3::new(0.0, 1.0, 0.0),
            axis: DVec3::NEG_Y,
            cos_cutoff: 0.5,
            cos_inner: 0.5,
            exponent: 1.0,
            radiance: DVec3::splat(2.0),
            range: 0.0,
        }],
        directionals: vec![DirectionalLight { to_light: DVec3::new(0.6, 0.8, 0.0), radiance: DVec3::splat(1.0) }],
        ..Default::default()
    }
}

#[test]
fn shade_is_emission_plus_ambient_plus_every_light() {
    let m = material(0.0, 10.0);
    let (x, n, v) = (DVec3::ZERO, DVec3::Y, DVec3::Y);
    // Point: l = +Y, L/d² = 1, n·l = 1. Spot: on axis at d = 1, cone 1: 2. Directional: n·l = 0.8.
    let want = m.emissive + m.ambient * 0.5 + m.diffuse * (1.0 + 2.0 + 0.8);
    assert_vec("sum", lit::shade(&m, &one_of_each(), x, n, v, false), want, 1e-12);
    let f32 = l32::shade(&m.to_f32(), &one_of_each().to_f32(), x.as_vec3(), n.as_vec3(), v.as_vec3(), false);
    assert_vec("f32", f32.as_dvec3(), want, 1e-6);
    // With specular: each light adds R_s lobe; v = +Y: the point's and spot's r = +Y (lobe 1),
    // the directional's r = (−0.6, 0.8, 0), v·r = 0.8.
    let s = material(0.25, 2.0);
    let want = s.emissive + s.ambient * 0.5 + s.diffuse * (1.0 + 2.0 + 0.8) + DVec3::splat(0.25 * (1.0 + 2.0 + 0.64));
    assert_vec("specular", lit::shade(&s, &one_of_each(), x, n, v, false), want, 1e-12);
}

#[test]
fn a_sphere_lights_visibility_scales_its_whole_contribution() {
    // A sphere of radius ½ two units over a matte point: its cap's irradiance is
    // π sin²σ cos θ = π (½ / 2)² = π/16, so the point reflects L R_d π/16, scaled by V = ¼.
    let m = lit::Material { specular: DVec3::ZERO, emissive: DVec3::ZERO, ambient: DVec3::ZERO, ..material(0.0, 1.0) };
    let above = lit::SphereLight {
        centre: DVec3::new(0.0, 2.0, 0.0),
        radius: 0.5,
        radiance: DVec3::splat(3.0),
        cone: lit::SphereCone::ALL,
    };
    let below = lit::SphereLight { centre: DVec3::new(0.0, -2.0, 0.0), ..above };
    let set = lit::LightSet { spheres: vec![above, below], shadowed_spheres: 2, ..Default::default() };
    let asked = std::cell::RefCell::new(Vec::new());
    let (x, n, v) = (DVec3::ZERO, DVec3::Y, DVec3::Y);
    let c = lit::shade_visible(&m, &set, x, n, v, false, |light, incident| {
        asked.borrow_mut().push((light, incident.l));
        0.25
    });
    // The sphere below the horizon delivers nothing: it is not asked about.
    assert_eq!(*asked.borrow(), vec![(LightRef::Sphere(0), DVec3::Y)]);
    assert_vec("quarter", c, m.diffuse * 3.0 * (std::f64::consts::PI / 16.0) * 0.25, 1e-12);
}

#[test]
fn visibility_scales_each_light_it_is_asked_about() {
    let m = material(0.0, 1.0);
    let (x, n, v) = (DVec3::ZERO, DVec3::Y, DVec3::Y);
    let asked = std::cell::RefCell::new(Vec::new());
    let c = lit::shade_visible(&m, &one_of_each(), x, n, v, false, |light, _| {
        asked.borrow_mut().push(light);
        match light {
            LightRef::Point(_) => 0.5,
            LightRef::Spot(_) => 0.0,
            LightRef::Directional(_) => 1.0,
            LightRef::Sphere(_) | LightRef::Rect(_) | LightRef::Disc(_) => unreachable!("no area light in the set"),
        }
    });
    assert_eq!(*asked.borrow(), vec![LightRef::Point(0), LightRef::Spot(0), LightRef::Directional(0)]);
    let want = m.emissive + m.ambient * 0.5 + m.diffuse * (0.5 + 0.0 + 0.8);
    assert_vec("visible", c, want, 1e-12);
    let inc = Incident { l: DVec3::Y, radiance: DVec3::splat(2.0) };
    assert_eq!(lit::shadowed(inc, 0.25), Incident { l: DVec3::Y, radiance: DVec3::splat(0.5) });
    assert!(lit::needs_visibility(&inc, DVec3::Y));
    assert!(!lit::needs_visibility(&inc, DVec3::NEG_Y), "behind the surface");
    assert!(!lit::needs_visibility(&inc, DVec3::X), "n·l = 0");
    assert!(!lit::needs_visibility(&Incident { l: DVec3::Y, radiance: DVec3::ZERO }, DVec3::Y), "no radiance");
}

#[test]
fn contributions_are_radiance_times_reflectance_and_the_sum_is_clamped() {
    let m = material(0.5, 1.0);
    let inc = Incident { l: DVec3::new(0.6, 0.8, 0.0), radiance: DVec3::new(2.0, 4.0, 8.0) };
    let v = DVec3::new(-0.6, 0.8, 0.0); // the mirror direction: lobe 1
    let want = DVec3::new(2.0, 4.0, 8.0) * (m.diffuse * 0.8 + DVec3::splat(0.5));
    assert_vec("accumulate", lit::accumulate(&m, inc, DVec3::Y, v, false), want, 1e-12);
    assert_vec(
        "diffuse only",
        lit::accumulate_diffuse(&m, inc, DVec3::Y),
        DVec3::new(2.0, 4.0, 8.0) * m.diffuse * 0.8,
        1e-12,
    );
    // inf · 0 is 0, not NaN.
    let inf = DVec3::new(f64::INFINITY, 1.0, 2.0);
    assert_eq!(lit::scale_radiance(inf, DVec3::new(0.0, 3.0, 0.0)), DVec3::new(0.0, 3.0, 0.0));
    assert_eq!(lit::scale_radiance(DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 0.5, 1.0)), DVec3::new(2.0, 1.0, 3.0));
    let max = constants::MAX_RADIANCE;
    assert_eq!(lit::clamp_radiance(DVec3::new(-1.0, 0.5, 1e9)), DVec3::new(0.0, 0.5, max));
    assert_eq!(max, 65504.0);
}

// ------------------------------------------------------------------ shadow lookup

#[test]
fn cube_faces_follow_the_largest_component() {
    use lit::cube_face;
    assert_eq!(cube_face(DVec3::new(2.0, 1.0, -1.0)), 0);
    assert_eq!(cube_face(DVec3::new(-2.0, 1.0, 1.0)), 1);
    assert_eq!(cube_face(DVec3::new(0.5, 2.0, 1.0)), 2);
    assert_eq!(cube_face(DVec3::new(0.5, -2.0, 1.0)), 3);
    assert_eq!(cube_face(DVec3::new(0.5, 1.0, 2.0)), 4);
    assert_eq!(cube_face(DVec3::new(0.5, 1.0, -2.0)), 5);
    // Ties go to x, then y; zero components count as positive.
    assert_eq!(cube_face(DVec3::new(1.0, 1.0, 1.0)), 0);
    assert_eq!(cube_face(DVec3::new(0.0, -1.0, 1.0)), 3);
    assert_eq!(cube_face(DVec3::new(0.0, 0.0, 0.0)), 0);
    assert_eq!(cube_face(DVec3::new(0.0, 0.0, -0.0)), 0);
    assert_eq!(cube_face(DVec3::new(-0.0, 2.0, 0.0)), 2);
    assert_eq!(cube_face(DVec3::new(0.0, 0.0, 3.0)), 4);
}

#[test]
fn the_receiver_slope_is_minus_a_b_over_c_per_texel_limited() {
    // (∂z/∂u, ∂z/∂v) = (−a, b) · (2/res) / c for the plane a x + b y + c z + d = 0.
    let s = lit::receiver_slope(DVec4::new(0.1, 0.05, 2.0, 7.0), 100.0);
    assert_close("u", s.x, -0.1 * 0.02 / 2.0, 1e-15);
    assert_close("v", s.y, 0.05 * 0.02 / 2.0, 1e-15);
    // Limited to ±SHADOW_MAX_SLOPE.
    let s = lit::receiver_slope(DVec4::new(100.0, -100.0, 1.0, 0.0), 4.0);
    assert_eq!(s, DVec2::new(-constants::SHADOW_MAX_SLOPE, -constants::SHADOW_MAX_SLOPE));
    let s = lit::receiver_slope(DVec4::new(-100.0, 0.0, -2.0, 0.0), 4.0);
    assert_eq!(s, DVec2::new(-constants::SHADOW_MAX_SLOPE, 0.0), "a negative c divides through");
    assert_eq!(lit::receiver_slope(DVec4::new(1.0, 1.0, 0.0, 1.0), 64.0), DVec2::ZERO, "edge-on");
    assert_eq!(lit::receiver_slope(DVec4::new(1.0, 1.0, f64::NAN, 1.0), 64.0), DVec2::ZERO);
}

#[test]
fn pcf_weights_are_one_minus_frac_ones_then_frac() {
    assert_eq!(lit::pcf_weight(0, 3, 0.25), 0.75);
    assert_eq!(lit::pcf_weight(1, 3, 0.25), 1.0);
    assert_eq!(lit::pcf_weight(2, 3, 0.25), 1.0);
    assert_eq!(lit::pcf_weight(3, 3, 0.25), 0.25);
    assert_eq!(lit::pcf_weight(0, 1, 0.5), 0.5);
    assert_eq!(lit::pcf_weight(1, 1, 0.5), 0.5);
}

/// An orthographic view straight down −Y over [−1, 1]², depth z = (2 − y)/4 (y = 2 → 0,
/// y = −2 → 1), `res` texels, softness `r`.
fn down_view(res: f64, r: u32) -> lit::ShadowView {
    // clip = (x, −z_world... ): rows: x → x, y_ndc = −z (v down = +z), z_ndc = (2 − y)/4.
    let view_proj = DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -0.25, 0.0),
        DVec4::new(0.0, -1.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 0.5, 1.0),
    );
    lit::ShadowView { view_proj, inverse: view_proj.inverse(), texel: 2.0 / res, resolution: res, softness: r }
}

#[test]
fn view_visibility_is_one_minus_the_occluded_pcf_weight() {
    let view = down_view(8.0, 1);
    // A point on the floor y = 0 (depth ½), normal +Y, at a texel centre: the normal offset
    // moves it up one texel (0.25 world units: depth ½ − 1/16); a map of depth 1 lights it,
    // a map of depth 0.1 occludes every tap.
    let x = DVec3::new(0.125, 0.0, 0.125);
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, |_, _| 1.0), 1.0);
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, |_, _| 0.1), 0.0);
    // Occluders in the texel columns left of the point's (u = 4): at a texel centre the
    // footprint reads columns 3..=6 with weights (1 − 0, 1, 1, 0) over (2r+1)² = 9 taps per
    // row; columns 0..=3 occluded → 1 of 3 columns' weight: visibility 2/3.
    let left = |c: u32, _: u32| if c <= 3 { 0.1 } else { 1.0 };
    assert_close("two thirds", lit::view_visibility(&view, x, DVec3::Y, left), 2.0 / 3.0, 1e-12);
    // Half a texel to the right (u = 4.5): weights (½, 1, 1, ½): column 3 weighs ½ → 1 − ½/3.
    let x2 = DVec3::new(0.25, 0.0, 0.125);
    assert_close("five sixths", lit::view_visibility(&view, x2, DVec3::Y, left), 5.0 / 6.0, 1e-12);
    // Softness 0: one bilinear tap over columns 4, 5 at u = 4.5: occluded column 4 → ½.
    let hard = down_view(8.0, 0);
    let col4 = |c: u32, _: u32| if c == 4 { 0.1 } else { 1.0 };
    assert_close("bilinear", lit::view_visibility(&hard, x2, DVec3::Y, col4), 0.5, 1e-12);
    // Outside the view: 1 whatever the map says.
    assert_eq!(lit::view_visibility(&view, DVec3::new(3.0, 0.0, 0.0), DVec3::Y, |_, _| 0.0), 1.0);
    assert_eq!(lit::view_visibility(&view, DVec3::new(0.0, 0.0, -1.5), DVec3::Y, |_, _| 0.0), 1.0);
    assert_eq!(
        lit::view_visibility(&view, DVec3::new(0.0, 2.5, 0.0), DVec3::Y, |_, _| 0.0),
        1.0,
        "in front of the near plane"
    );
    assert_eq!(
        lit::view_visibility(&view, DVec3::new(0.0, -2.5, 0.0), DVec3::Y, |_, _| 0.0),
        1.0,
        "past the far plane"
    );
    // The stored depth a hair above the receiver plane at the tap (within the bias): lit.
    let z = 0.5 - 0.0625; // the offset point's depth
    let bias = constants::SHADOW_DEPTH_BIAS;
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, |_, _| z - 0.5 * bias), 1.0);
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, |_, _| z - 2.0 * bias), 0.0);
    // Reads are clamped to the map: a point at the map's corner reads column and row 0.
    let corner = DVec3::new(-0.999, 0.0, -0.999);
    let max_index = std::cell::Cell::new(0u32);
    lit::view_visibility(&view, corner, DVec3::Y, |c, r| {
        max_index.set(max_index.get().max(c).max(r));
        assert!(c < 8 && r < 8, "read ({c}, {r}) outside the map");
        1.0
    });
}

#[test]
fn a_perspective_view_ignores_points_behind_its_eye() {
    let proj = glam::dcamera::rh::proj::directx::perspective(1.0, 1.0, 0.1, 10.0);
    let view = glam::dcamera::rh::view::look_at_mat4(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
    let vp = proj * view;
    let v = lit::ShadowView { view_proj: vp, inverse: vp.inverse(), texel: 0.01, resolution: 64.0, softness: 1 };
    assert_eq!(lit::view_visibility(&v, DVec3::new(0.0, 0.0, 2.0), DVec3::Z, |_, _| 0.0), 1.0, "behind");
    assert_eq!(lit::view_visibility(&v, DVec3::new(0.0, 0.0, -2.0), DVec3::Z, |_, _| 0.0), 0.0, "in front, occluded");
}

#[test]
fn facing_light_turns_the_normal_to_the_light() {
    assert_eq!(lit::facing_light(DVec3::Y, DVec3::new(0.0, 1.0, 1.0)), DVec3::Y);
    assert_eq!(lit::facing_light(DVec3::Y, DVec3::new(0.0, -1.0, 1.0)), DVec3::NEG_Y);
    assert_eq!(lit::facing_light(DVec3::Y, DVec3::X), DVec3::Y, "n·l = 0 keeps it");
}

// ------------------------------------------------------------------ normals

use shade::geometry::{CpuMesh, NormalReport, flat_mesh, normals, plane_normal, smooth_normals};

#[test]
fn plane_normals_follow_counter_clockwise_winding_and_refuse_zero_area() {
    let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
    assert_eq!(plane_normal(a, b, c), Some(DVec3::Z));
    assert_eq!(plane_normal(a, c, b), Some(DVec3::NEG_Z));
    // Any scale: a 1e-9 triangle and a 1e9 one.
    assert_eq!(plane_normal(a, b * 1e-9, c * 1e-9), Some(DVec3::Z));
    assert_eq!(plane_normal(a, DVec3::new(0.0, 0.0, 1e9), DVec3::new(1e9, 0.0, 0.0)), Some(DVec3::Y));
    assert_eq!(plane_normal(a, b, b * 2.0), None, "collinear");
    assert_eq!(plane_normal(a, a, c), None, "coincident");
    assert_eq!(plane_normal(a, b, DVec3::new(f64::NAN, 0.0, 0.0)), None);
    assert_eq!(plane_normal(a, DVec3::new(1e200, 0.0, 0.0), DVec3::new(0.0, 1e200, 0.0)), None, "overflow");
}

fn quad() -> CpuMesh {
    // Two triangles of the unit square in the XY plane, facing +Z, plus a degenerate one.
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
    CpuMesh { positions, normals: vec![Vec3::Y; 4], indices: vec![0, 1, 2, 0, 2, 3, 0, 1, 1], ..Default::default() }
}

#[test]
fn flat_meshes_carry_each_triangles_plane_normal() {
    let (flat, report) = flat_mesh(&quad());
    assert_eq!(report, NormalReport { degenerate_triangles: 1, ..Default::default() });
    assert_eq!(flat.indices, vec![0, 1, 2, 3, 4, 5], "unwelded: three vertices a triangle");
    assert_eq!(
        flat.positions,
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0), Vec3::Y]
    );
    assert!(flat.normals.iter().all(|&n| n == Vec3::Z), "{:?}", flat.normals);
}

#[test]
fn smooth_normals_are_angle_weighted_and_split_at_creases() {
    // A corner of a cube: three faces meeting at the origin, each a right triangle with its
    // right angle there (π/2 each): the average is (1, 1, 1)/√3 for every face.
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
    // Faces facing −Z (0, 2, 1), −X (0, 3, 2), −Y (0, 1, 3).
    let indices = vec![0, 2, 1, 0, 3, 2, 0, 1, 3];
    let (mesh, report) = smooth_normals(&positions, &indices, None);
    assert_eq!(report, NormalReport::default());
    let at_origin = mesh.normals[mesh.indices[0] as usize].as_dvec3();
    assert_vec("corner", at_origin, -DVec3::ONE / 3f64.sqrt(), 1e-7);
    // Vertex X is shared by two faces (−Z and −Y), each with a 45° corner: (0, −1, −1)/√2.
    let x_index = (0..mesh.indices.len()).find(|&k| mesh.positions[mesh.indices[k] as usize] == Vec3::X).unwrap();
    assert_vec(
        "edge",
        mesh.normals[mesh.indices[x_index] as usize].as_dvec3(),
        DVec3::new(0.0, -1.0, -1.0) / 2f64.sqrt(),
        1e-7,
    );
    // Unequal angles weigh: a fan of two triangles at the origin in planes z = 0 and x = 0,
    // with corner angles 90° (−Z face) and 45° (−X face).
    let fan = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 1.0, 1.0)];
    let (m, _) = smooth_normals(&fan, &[0, 2, 1, 0, 3, 2], None);
    let n = m.normals[m.indices[0] as usize].as_dvec3();
    let want = (DVec3::NEG_Z * std::f64::consts::FRAC_PI_2 + DVec3::NEG_X * std::f64::consts::FRAC_PI_4).normalize();
    assert_vec("weighted", n, want, 1e-7);
    // A crease of 60°: the corner's faces meet at 90°, so each keeps its own normal.
    let (sharp, _) = smooth_normals(&positions, &indices, Some(60.0));
    let firsts: Vec<DVec3> = (0..3).map(|f| sharp.normals[sharp.indices[f * 3] as usize].as_dvec3()).collect();
    assert_vec("−Z face", firsts[0], DVec3::NEG_Z, 1e-7);
    assert_vec("−X face", firsts[1], DVec3::NEG_X, 1e-7);
    assert_vec("−Y face", firsts[2], DVec3::NEG_Y, 1e-7);
    assert_eq!(sharp.positions.iter().filter(|&&p| p == Vec3::ZERO).count(), 3, "the corner vertex split in three");
    // A crease of 100°: smooth again, one vertex at the corner.
    let (soft, _) = smooth_normals(&positions, &indices, Some(100.0));
    assert_eq!(soft.positions.iter().filter(|&&p| p == Vec3::ZERO).count(), 1);
    // Degenerate faces contribute nothing; a vertex with none is +Y and counts as repaired.
    let lone = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(5.0, 5.0, 5.0)];
    let (m, report) = smooth_normals(&lone, &[0, 1, 2, 0, 1, 1], None);
    assert_eq!(report, NormalReport { degenerate_triangles: 1, repaired_normals: 1, ..Default::default() });
    assert_eq!(m.indices.len(), 3);
    assert!(m.normals.iter().all(|&n| n == Vec3::Z));
}

#[test]
fn input_normals_are_repaired_or_renormalised_and_counted() {
    let mut n =
        vec![Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::new(0.0, 2.0, 0.0), Vec3::Z, Vec3::splat(f32::INFINITY)];
    let report = normals::repair_normals(&mut n, |i| Vec3::splat(i as f32));
    assert_eq!(report, NormalReport { repaired_normals: 3, renormalised_normals: 1, ..Default::default() });
    assert_eq!(n, vec![Vec3::ZERO, Vec3::ONE, Vec3::Y, Vec3::Z, Vec3::splat(4.0)]);
    // Within 1e-6 of unit length: left as it is.
    let mut almost = vec![Vec3::new(0.0, 1.0 + 4e-7, 0.0)];
    assert_eq!(normals::repair_normals(&mut almost, |_| Vec3::X), NormalReport::default());
    assert_eq!(almost[0].y, 1.0 + 4e-7);
}

#[test]
fn implicit_gradients_match_the_closed_forms() {
    use normals::{implicit_normal, implicit_step, sphere_gradient, torus_gradient};
    assert_eq!(sphere_gradient(DVec3::new(1.0, -2.0, 3.0)), DVec3::new(2.0, -4.0, 6.0));
    // Torus R = 2, r = 1 at p = (3, 0, 0) (outer equator): k = 9 + 4 − 1 = 12,
    // ∇f = 4·12·(3, 0, 0) − 8·4·(3, 0, 0) = (144 − 96, 0, 0) = (48, 0, 0).
    assert_eq!(torus_gradient(DVec3::new(3.0, 0.0, 0.0), 2.0, 1.0), DVec3::new(48.0, 0.0, 0.0));
    // At the top of the tube p = (2, 1, 0): k = 5 + 4 − 1 = 8: ∇f = 32 (2, 1, 0) − 32 (2, 0, 0) = (0, 32, 0).
    assert_eq!(torus_gradient(DVec3::new(2.0, 1.0, 0.0), 2.0, 1.0), DVec3::new(0.0, 32.0, 0.0));
    assert_close("step", implicit_step(2.0), 2.0 * f64::EPSILON.cbrt(), 1e-15);
    assert_close("step of a negative scale", implicit_step(-3.0), 3.0 * f64::EPSILON.cbrt(), 1e-15);
    assert!(implicit_step(0.0) > 0.0);
    let f = |p: DVec3| p.dot(p) - 4.0;
    let p = DVec3::new(0.0, 1.2, 1.6);
    assert_vec(
        "sphere by differences",
        implicit_normal(f, p, implicit_step(2.0)).unwrap(),
        DVec3::new(0.0, 0.6, 0.8),
        1e-9,
    );
    // f = x² + y² − z²: the cone's apex is singular (∇f = 0).
    assert_eq!(implicit_normal(|p: DVec3| p.x * p.x + p.y * p.y - p.z * p.z, DVec3::ZERO, 1e-6), None);
    assert_eq!(implicit_normal(|_| f64::NAN, DVec3::ZERO, 1e-6), None);
}

#[test]
fn parametric_normals_are_the_cross_product_and_its_limit_at_poles() {
    use normals::{cylinder_parametric_normal, parametric_normal, sphere_parametric_normal, torus_parametric_normal};
    let sphere = |phi: f64, theta: f64| DVec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos());
    // ∂p/∂φ × ∂p/∂θ points inwards (−sin θ n̂): at φ = 0, θ = π/2, n = −(0, 0, 1).
    let n = parametric_normal(sphere, 0.0, std::f64::consts::FRAC_PI_2, 1e-5).unwrap();
    assert_vec("equator", n, DVec3::NEG_Z, 1e-8);
    // At the north pole ∂p/∂φ = 0: the limit along θ, −(0, 1, 0).
    let pole = parametric_normal(sphere, 0.3, 0.0, 1e-6).unwrap();
    assert_vec("pole", pole, DVec3::NEG_Y, 1e-5);
    let south = parametric_normal(sphere, 0.3, std::f64::consts::PI, 1e-6).unwrap();
    assert_vec("south pole", south, DVec3::Y, 1e-5);
    assert_eq!(parametric_normal(|_, _| DVec3::ZERO, 0.0, 0.0, 1e-6), None, "a point is no surface");
    // The closed forms.
    assert_vec(
        "sphere",
        sphere_parametric_normal(0.5, 1.0),
        DVec3::new(1f64.sin() * 0.5f64.sin(), 1f64.cos(), 1f64.sin() * 0.5f64.cos()),
        1e-15,
    );
    assert_eq!(sphere_parametric_normal(0.7, 0.0), DVec3::Y);
    assert_eq!(sphere_parametric_normal(0.7, std::f64::consts::PI), DVec3::NEG_Y);
    assert_vec(
        "torus",
        torus_parametric_normal(0.5, 0.25),
        DVec3::new(0.5f64.sin() * 0.25f64.cos(), 0.25f64.sin(), 0.5f64.cos() * 0.25f64.cos()),
        1e-15,
    );
    assert_vec("cylinder", cylinder_parametric_normal(1.0), DVec3::new(1f64.sin(), 0.0, 1f64.cos()), 1e-15);
}

// ------------------------------------------------------------------ camera and transform

use shade::scene::{Camera, Transform};

#[test]
fn the_camera_looks_down_minus_z_and_maps_depth_to_0_1() {
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 5.0),
        target: DVec3::ZERO,
        up: DVec3::Y,
        fov_y_deg: 90.0,
        near: 1.0,
        far: 9.0,
    };
    let view = cam.view();
    assert_vec("eye → origin", view.transform_point3(cam.eye), DVec3::ZERO, 1e-15);
    assert_vec("target on −Z", view.transform_point3(DVec3::ZERO), DVec3::new(0.0, 0.0, -5.0), 1e-15);
    assert_vec("up stays up", view.transform_vector3(DVec3::Y), DVec3::Y, 1e-15);
    // fov 90°, aspect 2: x_ndc = x / (2 · depth), y_ndc = y / depth; depth 1 → 0, 9 → 1.
    let proj = cam.projection(2.0);
    let ndc = |p: DVec3| {
        let c = proj * p.extend(1.0);
        c.truncate() / c.w
    };
    assert_vec("near", ndc(DVec3::new(0.0, 0.0, -1.0)), DVec3::ZERO, 1e-15);
    assert_vec("far", ndc(DVec3::new(0.0, 0.0, -9.0)), DVec3::Z, 1e-15);
    assert_vec("corner", ndc(DVec3::new(4.0, 2.0, -2.0)), DVec3::new(1.0, 1.0, (1.0 - 1.0 / 2.0) * 9.0 / 8.0), 1e-14);
    let vp = cam.view_projection(200, 100);
    assert_vec(
        "view-projection",
        (vp * DVec4::new(4.0, 2.0, 3.0, 1.0)).truncate() / (vp * DVec4::new(4.0, 2.0, 3.0, 1.0)).w,
        DVec3::new(1.0, 1.0, 0.5625),
        1e-14,
    );
    // Rays: the image centre looks at the target; pixel (0, 0)'s corner at (−1, 1) in NDC.
    let (o, d) = cam.ray(200, 100, 100.0, 50.0);
    assert_eq!(o, cam.eye);
    assert_vec("centre", d, DVec3::NEG_Z, 1e-12);
    let (_, d) = cam.ray(200, 100, 0.0, 0.0);
    assert_vec("top-left corner", d, DVec3::new(-2.0, 1.0, -1.0).normalize(), 1e-12);
    let (_, d) = cam.ray(200, 100, 200.0, 100.0);
    assert_vec("bottom-right corner", d, DVec3::new(2.0, -1.0, -1.0).normalize(), 1e-12);
    let default = Camera::looking_at(DVec3::ONE, DVec3::ZERO);
    assert_eq!((default.up, default.fov_y_deg, default.near, default.far), (DVec3::Y, 45.0, 0.1, 100.0));
    assert_eq!((default.eye, default.target), (DVec3::ONE, DVec3::ZERO));
}

#[test]
fn transforms_compose_translate_rotate_z_y_x_scale_base() {
    // Rotations worked on the axes: R = Rz(90°) Ry(90°) Rx(0) takes X → −Z, Y → −X, Z → Y.
    let t = Transform { rotate_deg: DVec3::new(0.0, 90.0, 90.0), ..Default::default() };
    for (axis, image) in [(DVec3::X, DVec3::NEG_Z), (DVec3::Y, DVec3::NEG_X), (DVec3::Z, DVec3::Y)] {
        assert_vec(&format!("R {axis}"), t.matrix().transform_vector3(axis), image, 1e-15);
    }
    // Rx(90°) alone: Y → Z.
    let rx = Transform { rotate_deg: DVec3::new(90.0, 0.0, 0.0), ..Default::default() };
    assert_vec("Rx", rx.matrix().transform_vector3(DVec3::Y), DVec3::Z, 1e-15);
    // T · S · B on a point: B = translate (1, 0, 0), S = (2, 3, 4), T = (10, 20, 30):
    // (1, 1, 1) → B (2, 1, 1) → S (4, 3, 4) → T (14, 23, 34).
    let full = Transform {
        translate: DVec3::new(10.0, 20.0, 30.0),
        scale: DVec3::new(2.0, 3.0, 4.0),
        base: DMat4::from_translation(DVec3::X),
        ..Default::default()
    };
    assert_vec("T S B", full.matrix().transform_point3(DVec3::ONE), DVec3::new(14.0, 23.0, 34.0), 1e-15);
    // Normals through the inverse transpose: S = (2, 1, 1) takes the normal (1, 1, 0) to
    // (½, 1, 0), not (2, 1, 0).
    let s = Transform { scale: DVec3::new(2.0, 1.0, 1.0), ..Default::default() };
    assert_vec("S⁻ᵀ n", s.normal_matrix() * DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.5, 1.0, 0.0), 1e-15);
    assert!(!s.mirrors());
    assert!(Transform { scale: DVec3::new(-1.0, 1.0, 1.0), ..Default::default() }.mirrors());
    assert!(
        !Transform { scale: DVec3::new(-1.0, -1.0, 1.0), ..Default::default() }.mirrors(),
        "two flips are a rotation"
    );
    assert_eq!(Transform::default().matrix(), DMat4::IDENTITY);
}

// ------------------------------------------------------------------ what mutation testing asked for

#[test]
fn normal_reports_add_up() {
    let mut a = NormalReport { degenerate_triangles: 1, repaired_normals: 2, renormalised_normals: 3 };
    a += NormalReport { degenerate_triangles: 10, repaired_normals: 20, renormalised_normals: 30 };
    assert_eq!(a, NormalReport { degenerate_triangles: 11, repaired_normals: 22, renormalised_normals: 33 });
}

#[test]
fn plane_normals_and_smooth_normals_do_not_depend_on_where_the_mesh_is() {
    // The same triangles as above, moved to (5, −3, 2): edges are differences of corners.
    let o = DVec3::new(5.0, -3.0, 2.0);
    assert_vec("moved", plane_normal(o, o + DVec3::X, o + DVec3::Y).unwrap(), DVec3::Z, 1e-12);
    assert_vec("moved, reversed", plane_normal(o, o + DVec3::Y, o + DVec3::X).unwrap(), DVec3::NEG_Z, 1e-12);
    assert_eq!(plane_normal(o, o + DVec3::X, o + DVec3::X * 3.0), None);
    // The weighted fan moved away from the origin: the corner angles (90°, 45°) still weigh.
    let off = Vec3::new(5.0, -3.0, 2.0);
    let fan = vec![off, off + Vec3::X, off + Vec3::Y, off + Vec3::new(0.0, 1.0, 1.0)];
    let (m, _) = smooth_normals(&fan, &[0, 2, 1, 0, 3, 2], None);
    let n = m.normals[m.indices[0] as usize].as_dvec3();
    let want = (DVec3::NEG_Z * std::f64::consts::FRAC_PI_2 + DVec3::NEG_X * std::f64::consts::FRAC_PI_4).normalize();
    assert_vec("weighted, moved", n, want, 1e-6);
}

#[test]
fn smooth_normals_keep_every_triangle_and_its_corners() {
    // The cube corner, with and without a crease: each output triangle has the input's
    // corners in order, and every index names a vertex.
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
    let indices = vec![0, 2, 1, 0, 3, 2, 0, 1, 3];
    for crease in [None, Some(60.0)] {
        let (m, _) = smooth_normals(&positions, &indices, crease);
        assert_eq!(m.indices.len(), indices.len());
        for (k, &i) in m.indices.iter().enumerate() {
            assert!((i as usize) < m.positions.len(), "index {i} of {} vertices", m.positions.len());
            assert_eq!(m.positions[i as usize], positions[indices[k] as usize], "corner {k} (crease {crease:?})");
        }
    }
}

#[test]
fn repair_thresholds_are_exact() {
    // Repaired where |n|² ≤ 1e-30: exactly 1e-30 (the f32 square of 0x26901d7d) is replaced…
    let x = f32::from_bits(0x2690_1d7d);
    assert_eq!(x * x, 1e-30f32);
    let mut n = vec![Vec3::new(x, 0.0, 0.0)];
    assert_eq!(
        normals::repair_normals(&mut n, |_| Vec3::Y),
        NormalReport { repaired_normals: 1, ..Default::default() }
    );
    assert_eq!(n[0], Vec3::Y);
    // … one ulp above is kept and renormalised.
    let mut n = vec![Vec3::new(f32::from_bits(0x2690_1d7e), 0.0, 0.0)];
    let report = normals::repair_normals(&mut n, |_| Vec3::Y);
    assert_eq!(report, NormalReport { renormalised_normals: 1, ..Default::default() });
    assert_vec("renormalised", n[0].as_dvec3(), DVec3::X, 1e-6);
}

#[test]
fn the_torus_gradient_uses_both_radii() {
    // R = 2, r = 0.5 at the outer equator p = (2.5, 0, 0): k = 6.25 + 4 − 0.25 = 10,
    // ∇f = 4·10·(2.5, 0, 0) − 8·4·(2.5, 0, 0) = (100 − 80, 0, 0) = (20, 0, 0).
    assert_eq!(normals::torus_gradient(DVec3::new(2.5, 0.0, 0.0), 2.0, 0.5), DVec3::new(20.0, 0.0, 0.0));
    // At p = (0, 0.5, 2) (top of the tube above +Z): k = 4.25 + 4 − 0.25 = 8,
    // ∇f = 32 (0, 0.5, 2) − 32 (0, 0, 2) = (0, 16, 0).
    assert_eq!(normals::torus_gradient(DVec3::new(0.0, 0.5, 2.0), 2.0, 0.5), DVec3::new(0.0, 16.0, 0.0));
    // R = 3, r = 0.5 at (3.5, 0, 0): k = 12.25 + 9 − 0.25 = 21, ∇f = (4·21·3.5 − 8·9·3.5, 0, 0) = (42, 0, 0).
    assert_eq!(normals::torus_gradient(DVec3::new(3.5, 0.0, 0.0), 3.0, 0.5), DVec3::new(42.0, 0.0, 0.0));
}

#[test]
fn parametric_normals_near_degenerate_and_at_one_sided_poles() {
    use normals::parametric_normal;
    // du ∥ dv up to 1e-6: still a surface (|du × dv| = 1e-6 |du||dv| > 1e-10 |du||dv|).
    let sliver = |u: f64, v: f64| DVec3::new(u + v, 1e-6 * v, 0.0);
    assert_vec("sliver", parametric_normal(sliver, 0.3, 0.2, 1e-6).unwrap(), DVec3::Z, 1e-9);
    // A hemisphere defined only for θ ≤ π/2 … and the cap of the sphere only for θ ≥ 0:
    // each pole's limit must come from the side where the surface exists.
    let sphere = |phi: f64, theta: f64| DVec3::new(theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos());
    let nan = DVec3::splat(f64::NAN);
    let north_only = |phi: f64, theta: f64| if theta < 0.0 { nan } else { sphere(phi, theta) };
    assert_vec("north, one side", parametric_normal(north_only, 0.3, 0.0, 1e-6).unwrap(), DVec3::NEG_Y, 1e-5);
    let south_only = |phi: f64, theta: f64| if theta > std::f64::consts::PI { nan } else { sphere(phi, theta) };
    let s = parametric_normal(south_only, 0.3, std::f64::consts::PI, 1e-6).unwrap();
    assert_vec("south, one side", s, DVec3::Y, 1e-5);
    // The closed form's pole test is exact: at θ = 4ε (sin θ = 4ε exactly) it is no pole.
    let theta = 4.0 * f64::EPSILON;
    assert_eq!(theta.sin(), theta);
    assert_ne!(normals::sphere_parametric_normal(0.5, theta), DVec3::Y);
    assert_eq!(normals::sphere_parametric_normal(0.5, theta / 2.0), DVec3::Y);
}

#[test]
fn a_degenerate_transform_does_not_mirror() {
    assert!(!Transform { scale: DVec3::new(0.0, 1.0, 1.0), ..Default::default() }.mirrors());
}

/// [`down_view`] sampled where rows decide: occluders in the rows above the point's.
#[test]
fn view_visibility_weighs_rows_as_it_weighs_columns() {
    let view = down_view(8.0, 1);
    let x = DVec3::new(0.125, 0.0, 0.125); // u = v = 4 (a texel centre)
    let above = |_: u32, r: u32| if r <= 3 { 0.1 } else { 1.0 };
    assert_close("rows", lit::view_visibility(&view, x, DVec3::Y, above), 2.0 / 3.0, 1e-12);
    // Half a texel down (v = 4.5): row 3 weighs ½ → 1 − ½/3.
    let x2 = DVec3::new(0.125, 0.0, 0.25);
    assert_close("rows, half a texel", lit::view_visibility(&view, x2, DVec3::Y, above), 5.0 / 6.0, 1e-12);
    // Both: columns ≤ 3 and rows ≤ 3 occluded at (4.5, 4.5): the occluded weight is the
    // column's ½·3 plus the row's 3·½ minus their shared ½·½, over 9: 1 − 2.75/9.
    let x3 = DVec3::new(0.25, 0.0, 0.25);
    let corner = |c: u32, r: u32| if c <= 3 || r <= 3 { 0.1 } else { 1.0 };
    assert_close("both", lit::view_visibility(&view, x3, DVec3::Y, corner), 1.0 - 2.75 / 9.0, 1e-12);
}

#[test]
fn view_visibility_clamps_reads_to_the_far_edge_of_the_map() {
    let view = down_view(8.0, 1);
    // At (0.999, 0, 0.999): u = v = 7.496, the footprint spans texels 6..=9, read as 6, 7, 7, 7.
    let far = DVec3::new(0.999, 0.0, 0.999);
    let reads = std::cell::RefCell::new(Vec::new());
    lit::view_visibility(&view, far, DVec3::Y, |c, r| {
        reads.borrow_mut().push((c, r));
        1.0
    });
    let reads = reads.into_inner();
    assert!(reads.iter().all(|&(c, r)| c <= 7 && r <= 7), "{reads:?}");
    assert_eq!(reads.iter().filter(|&&(c, r)| c == 7 && r == 7).count(), 9, "texels 7, 8, 9 all read texel 7");
    // The last texel occluded: 9 of the 16 taps read it, weights (≈½, 1, 1, ≈½) on each axis.
    let last = |c: u32, r: u32| if c == 7 && r == 7 { 0.1 } else { 1.0 };
    let frac = 7.496f64 - 7.0;
    let w = 1.0 + 1.0 + frac; // columns 7, 8, 9 → texel 7: weights 1, 1, frac
    assert_close("last texel", lit::view_visibility(&view, far, DVec3::Y, last), 1.0 - w * w / 9.0, 1e-9);
}

/// A surface tilted at 45° under [`down_view`] (y = x): its own depth map must light it
/// fully — the receiver plane follows the tilt, tap by tap — and the slope-scaled bias must
/// be the one documented.
#[test]
fn a_tilted_receiver_is_not_shadowed_by_itself() {
    let (res, r) = (8.0, 2);
    let view = down_view(res, r);
    // Depth of the surface y = x at the centre of texel column c: x = 2 (c + ½)/res − 1.
    let surface = |c: u32, _: u32| {
        let x = 2.0 * (c as f64 + 0.5) / res - 1.0;
        0.5 - 0.25 * x
    };
    let g = DVec3::new(-1.0, 1.0, 0.0).normalize(); // facing the light above
    for x in [-0.3, 0.0, 0.1, 0.4] {
        let p = DVec3::new(x, x, 0.0);
        assert_eq!(lit::view_visibility(&view, p, g, surface), 1.0, "at x = {x}");
    }
    // The bias at a texel centre, softness 0 (one tap at the point itself): the offset point
    // p = x + g·texel sits 0.25·texel/√2 deeper... nearer: its depth is the surface's minus
    // 0.25 · (texel/√2); the slope is −0.25 · 2/res per texel in u; bias = 2⁻²⁰ + ½ · 0.0625.
    let hard = down_view(res, 0);
    let x = 0.125; // u = 4: a texel centre (u of the offset point shifts by −texel/√2 · res/2)
    let p = DVec3::new(x, x, 0.0);
    let texel = 2.0 / res;
    let q = p + g * texel; // the offset point
    let depth = 0.5 - 0.25 * q.y;
    let u = (q.x * 0.5 + 0.5) * res - 0.5;
    let slope = -0.25 * 2.0 / res;
    let bias = constants::SHADOW_DEPTH_BIAS + constants::SHADOW_SLOPE_BIAS * slope.abs();
    // The map holds, at the tap's column, the receiver plane's depth there minus 0.9 or 1.1
    // biases (a tap reads column u0 = ⌊u⌋ with weight 1 − frac, and u0 + 1 with frac).
    let (u0, frac) = (u.floor(), u - u.floor());
    let plane = |c: f64| depth + slope * (c - u);
    for (k, lit_expected) in [(0.9, 1.0), (1.1, 0.0)] {
        let map = |c: u32, _: u32| plane(c as f64) - k * bias;
        let got = lit::view_visibility(&hard, p, g, map);
        assert_close(&format!("{k} biases"), got, lit_expected, 1e-9);
    }
    let _ = (u0, frac);
}

/// A perspective view from above: the normal offset is one texel at the point's distance
/// (texel · w), so a floor that is its own occluder stays lit only with that offset.
#[test]
fn the_normal_offset_scales_with_the_distance_in_perspective() {
    let proj = glam::dcamera::rh::proj::directx::perspective(1.0, 1.0, 0.5, 20.0);
    let look = glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 4.0, 0.0), DVec3::ZERO, DVec3::NEG_Z);
    let vp = proj * look;
    let res = 64.0;
    // World size of a texel per unit of w: the view is 2 tan(½) wide at w = 1.
    let texel = 2.0 * 0.5f64.tan() / res;
    let view = lit::ShadowView { view_proj: vp, inverse: vp.inverse(), texel, resolution: res, softness: 0 };
    let x = DVec3::new(0.01, 0.0, 0.02); // on the floor y = 0, w = 4
    let depth = |p: DVec3| {
        let c = vp * p.extend(1.0);
        c.z / c.w
    };
    // The offset point is texel · 4 above the floor; store the floor's depth minus half of
    // what that offset gains (a map a little nearer than the floor): lit with the right
    // offset, shadowed with a quarter of it.
    let gain = depth(x) - depth(x + DVec3::Y * texel * 4.0);
    let map = |_: u32, _: u32| depth(x) - 0.5 * gain;
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, map), 1.0);
    let closer = |_: u32, _: u32| depth(x) - 1.5 * gain;
    assert_eq!(lit::view_visibility(&view, x, DVec3::Y, closer), 0.0);
}

/// A receiver tilted along both map axes (y = x + z under [`down_view`]): lit by its own
/// depth map through a PCF footprint of radius 2, and its slope-scaled bias counts both slopes.
#[test]
fn a_receiver_tilted_both_ways_is_not_shadowed_by_itself() {
    let res = 8.0;
    let centre = |k: u32| 2.0 * (k as f64 + 0.5) / res - 1.0; // texel centre → world x (columns) or z (rows)
    let surface = |c: u32, r: u32| 0.5 - 0.25 * (centre(c) + centre(r));
    let g = DVec3::new(-1.0, 1.0, -1.0).normalize();
    let view = down_view(res, 2);
    for (x, z) in [(0.0, 0.0), (-0.3, 0.2), (0.37, -0.11)] {
        let p = DVec3::new(x, x + z, z);
        assert_eq!(lit::view_visibility(&view, p, g, surface), 1.0, "at ({x}, {z})");
    }
    // The bias: 2⁻²⁰ + ½ (|∂z/∂u| + |∂z/∂v|) with both slopes −0.25 · 2/res. One tap at the
    // offset point (softness 0, at the tap's own texel coordinates): the map holds the
    // receiver plane's depth there minus 0.9 or 1.1 biases.
    let hard = down_view(res, 0);
    let p = DVec3::new(0.125, 0.25, 0.125);
    let q = p + g * (2.0 / res);
    let depth = 0.5 - 0.25 * q.y;
    let (u, v) = ((q.x * 0.5 + 0.5) * res - 0.5, (q.z * 0.5 + 0.5) * res - 0.5);
    let slope = -0.25 * 2.0 / res;
    let bias = constants::SHADOW_DEPTH_BIAS + constants::SHADOW_SLOPE_BIAS * 2.0 * slope.abs();
    let plane = |c: u32, r: u32| depth + slope * (c as f64 - u) + slope * (r as f64 - v);
    assert_eq!(lit::view_visibility(&hard, p, g, |c, r| plane(c, r) - 0.9 * bias), 1.0);
    assert_eq!(lit::view_visibility(&hard, p, g, |c, r| plane(c, r) - 1.1 * bias), 0.0);
}

/// A tilted receiver in a perspective view: its plane maps to a plane in device
/// coordinates (π' = P⁻ᵀ π), so its own depth map, read through PCF, lights it fully.
#[test]
fn a_tilted_receiver_in_perspective_is_not_shadowed_by_itself() {
    let proj = glam::dcamera::rh::proj::directx::perspective(1.2, 1.0, 0.5, 20.0);
    let look = glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 4.0, 0.0), DVec3::ZERO, DVec3::NEG_Z);
    let vp = proj * look;
    let inv = vp.inverse();
    let res = 64.0;
    let texel = 2.0 * 0.6f64.tan() / res;
    let view = lit::ShadowView { view_proj: vp, inverse: inv, texel, resolution: res, softness: 2 };
    // The plane y = 0.6 x − 0.3 z + 0.4, normal (−0.6, 1, 0.3) (facing the light above).
    let n = DVec3::new(-0.6, 1.0, 0.3);
    let on_plane = |x: f64, z: f64| DVec3::new(x, 0.6 * x - 0.3 * z + 0.4, z);
    // The map: the plane's depth where each texel centre's ray meets it.
    let map = |c: u32, r: u32| {
        let ndc = DVec2::new(2.0 * (c as f64 + 0.5) / res - 1.0, 1.0 - 2.0 * (r as f64 + 0.5) / res);
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        let d = far - near;
        let s = (on_plane(0.0, 0.0) - near).dot(n) / d.dot(n);
        vp.project_point3(near + d * s).z
    };
    for (x, z) in [(0.0, 0.0), (0.5, -0.4), (-0.7, 0.3), (1.1, 0.9)] {
        assert_eq!(lit::view_visibility(&view, on_plane(x, z), n.normalize(), map), 1.0, "at ({x}, {z})");
    }
}

/// The bias in perspective, pinned: the offset point q = x + g · texel · w, the receiver
/// plane through q with normal g, its depth slopes per texel (its depth at neighbouring
/// texel centres, by ray–plane intersection), and the bias 2⁻²⁰ + ½ (|∂z/∂u| + |∂z/∂v|):
/// a map 0.9 biases nearer than that plane lights the point, 1.1 biases shadows it.
#[test]
fn the_perspective_receiver_plane_and_its_bias_are_the_documented_ones() {
    let proj = glam::dcamera::rh::proj::directx::perspective(1.2, 1.0, 0.5, 20.0);
    let look = glam::dcamera::rh::view::look_at_mat4(DVec3::new(0.0, 4.0, 0.0), DVec3::ZERO, DVec3::NEG_Z);
    let vp = proj * look;
    let inv = vp.inverse();
    let res = 64.0;
    let texel = 2.0 * 0.6f64.tan() / res;
    let view = lit::ShadowView { view_proj: vp, inverse: inv, texel, resolution: res, softness: 1 };
    let g = DVec3::new(-0.6, 1.0, 0.3).normalize();
    let x = DVec3::new(0.5, 0.82, -0.4);
    let w = (vp * x.extend(1.0)).w;
    let q = x + g * (constants::SHADOW_NORMAL_OFFSET * texel * w);
    // Depth of the plane through q (normal g) where the ray of texel coordinates (tu, tv) meets it.
    let depth_at = |tu: f64, tv: f64| {
        let ndc = DVec2::new(2.0 * (tu + 0.5) / res - 1.0, 1.0 - 2.0 * (tv + 0.5) / res);
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        let d = far - near;
        vp.project_point3(near + d * ((q - near).dot(g) / d.dot(g))).z
    };
    let (su, sv) = (depth_at(11.0, 20.0) - depth_at(10.0, 20.0), depth_at(10.0, 21.0) - depth_at(10.0, 20.0));
    let bias = constants::SHADOW_DEPTH_BIAS + constants::SHADOW_SLOPE_BIAS * (su.abs() + sv.abs());
    let nearer = |k: f64| move |c: u32, r: u32| depth_at(c as f64, r as f64) - k * bias;
    assert_eq!(lit::view_visibility(&view, x, g, nearer(0.9)), 1.0);
    assert_eq!(lit::view_visibility(&view, x, g, nearer(1.1)), 0.0);
}
