//! Property tests over random lights, materials, normals and view vectors: the
//! `f32` lighting agrees with `f64` within a stated bound and never yields NaN or
//! Inf. 100 000 cases (set PROPTEST_CASES to change).
//!
//! Bound: |c32 − c64| ≤ 16 ε · gain · max(1, |c64|) per channel (ε = 2⁻²⁴): f32 rounding
//! amplified by the lobe's exponent α (d(x^α)/x^α = α dx/x), a spot's exponent and soft
//! edge, and the cancellation in x − p near a light (see `rounding_bound`).

use glam::DVec3;
use proptest::prelude::*;
use shade::lighting::f32 as lit32;
use shade::lighting::f64::{DirectionalLight, LightSet, Material, PointLight, SpotLight, shade};

fn unit() -> impl Strategy<Value = DVec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("not near zero", |(x, y, z)| x * x + y * y + z * z > 1e-4)
        .prop_map(|(x, y, z)| DVec3::new(x, y, z).normalize())
}

fn colour() -> impl Strategy<Value = DVec3> {
    (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(|(r, g, b)| DVec3::new(r, g, b))
}

fn position() -> impl Strategy<Value = DVec3> {
    (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn material() -> impl Strategy<Value = Material> {
    let shininess = prop_oneof![Just(0.0), 0.0f64..2.0, 1.0f64..200.0, 200.0f64..2000.0];
    (colour(), colour(), shininess, colour()).prop_map(|(diffuse, specular, shininess, emissive)| Material {
        ambient: diffuse,
        diffuse,
        specular,
        shininess,
        emissive: emissive * 0.1,
    })
}

fn lights() -> impl Strategy<Value = LightSet> {
    let point = (position(), colour(), 0.0f64..50.0).prop_map(|(p, c, i)| PointLight {
        position: p,
        radiance: c * i,
        range: 0.0,
    });
    let spot = (position(), unit(), 0.0f64..1.0, 0.0f64..1.0, 0.0f64..200.0, colour(), 0.0f64..50.0).prop_map(
        |(p, a, cc, soft, e, c, i)| SpotLight {
            position: p,
            axis: a,
            cos_cutoff: cc,
            cos_inner: cc + (1.0 - cc) * soft,
            exponent: e,
            radiance: c * i,
            range: 0.0,
        },
    );
    let dir = (unit(), colour(), 0.0f64..3.0).prop_map(|(d, c, i)| DirectionalLight { to_light: d, radiance: c * i });
    (colour(), prop::collection::vec(point, 0..3), prop::collection::vec(spot, 0..3), prop::collection::vec(dir, 0..2))
        .prop_map(|(ambient, points, spots, directionals)| LightSet {
            ambient: ambient * 0.2,
            points,
            spots,
            directionals,
            ..Default::default()
        })
}

/// The f32 rounding a shaded value can carry, relative to max(1, |value|): a few ulps (ε =
/// 2⁻²⁴) per input and operation, amplified by what the model does with them: the lobe's
/// x^α and a spot's cos^e φ multiply a relative error by their exponents (d(x^α)/x^α = α
/// dx/x); a soft spot edge divides cos φ's error by its width cos θᵢ − cos θ; and x − p
/// loses |x| + |p| over d of relative precision when a light is close to the point.
fn rounding_bound(m: &Material, set: &LightSet, x: DVec3) -> f64 {
    let eps = f32::EPSILON as f64 / 2.0;
    let near = |p: DVec3| (x.length() + p.length()) / p.distance(x).max(1e-9);
    let mut gain: f64 = 1.0 + m.shininess;
    for p in &set.points {
        gain = gain.max((1.0 + m.shininess) * near(p.position));
    }
    for s in &set.spots {
        let edge = if s.cos_inner > s.cos_cutoff { 2.0 / (s.cos_inner - s.cos_cutoff) } else { 0.0 };
        gain = gain.max((1.0 + m.shininess + s.exponent + edge) * near(s.position));
    }
    16.0 * eps * gain
}

fn away_from_discontinuities(m: &Material, set: &LightSet, x: DVec3, n: DVec3, v: DVec3) -> bool {
    let mut ls: Vec<DVec3> = set.points.iter().map(|p| (p.position - x).normalize()).collect();
    ls.extend(set.directionals.iter().map(|d| d.to_light));
    for s in &set.spots {
        let l = (s.position - x).normalize();
        if (-l.dot(s.axis) - s.cos_cutoff).abs() < 1e-5 {
            return false;
        }
        ls.push(l);
    }
    ls.iter().all(|l| {
        let r = 2.0 * n.dot(*l) * n - *l;
        let h = (*l + v).normalize();
        n.dot(*l).abs() > 1e-5 && (m.shininess > 0.0 || (v.dot(r).abs() > 1e-5 && n.dot(h).abs() > 1e-5))
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 100_000,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5EED_0F_5A4DE),
        ..ProptestConfig::default()
    })]

    #[test]
    fn f32_agrees_with_f64_and_stays_finite(
        m in material(), set in lights(), x in position(), n in unit(), v in unit(), blinn in any::<bool>()
    ) {
        // The model is discontinuous at n·l = 0 (the specular gate), at the cone edge,
        // and at v·r = 0 or n·h = 0 when α = 0 (0⁰ = 1): f32 and f64 may fall on either
        // side there, so cases within 1e-5 of a discontinuity are skipped.
        prop_assume!(away_from_discontinuities(&m, &set, x, n, v));
        let c64 = shade(&m, &set, x, n, v, blinn);
        let c32 = lit32::shade(&m.to_f32(), &set.to_f32(), x.as_vec3(), n.as_vec3(), v.as_vec3(), blinn).as_dvec3();
        prop_assert!(c64.is_finite() && c32.is_finite(), "non-finite: {c64} / {c32}");
        let bound = rounding_bound(&m, &set, x) * c64.abs().max_element().max(1.0);
        let err = (c32 - c64).abs().max_element();
        prop_assert!(err <= bound, "f32 {c32} vs f64 {c64}: error {err:e} > {bound:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]
    /// The unlimited point light is the ranged one with range 0, bit for bit, in both precisions.
    #[test]
    fn unlimited_point_light_equals_range_zero(p in position(), x in position(), n in unit(), c in colour()) {
        let light = PointLight { position: p, radiance: c * 10.0, range: 0.0 };
        let lit = |l: &PointLight| shade::lighting::f64::point_incident(l, x, n);
        prop_assert_eq!(lit(&light), shade::lighting::f64::point_incident_unlimited(&light, x, n));
        let l32 = lit32::PointLight { position: p.as_vec3(), radiance: (c * 10.0).as_vec3(), range: 0.0 };
        let (x, n) = (x.as_vec3(), n.as_vec3());
        prop_assert_eq!(lit32::point_incident(&l32, x, n), lit32::point_incident_unlimited(&l32, x, n));
    }
}
