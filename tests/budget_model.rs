//! The error model on the CPU, without a GPU (so the mutation harness runs it): facets'
//! angles, grazing errors and sagittas by hand, per-pixel error second order in the facet and
//! flat first order, an unlit hemisphere exact, a cone edge's band against the spare, the
//! spare's monotonicity, and a torus sampled on its own surface (closed-form mean facing).

use glam::DVec3;
use shade::budget::{Exposure, Facets, Samples, Surface};
use shade::lighting::f64::{DirectionalLight, LightSet, Material};
use shade::scene::Shading;

/// A unit sphere seen from 5 units, 100 px in radius, diffuse grey 0.5 with `specular` and
/// shininess `alpha`, ambient grey 0.5 under ambient light `ambient`, one directional light of
/// radiance 1 from `to_light`; a hard cone edge of `cone` (linear) and `spare` of its pixels
/// left out.
fn lit_sphere(to_light: DVec3, (specular, alpha): (f64, f64), (ambient, cone): (f64, f64), spare: f64) -> Samples {
    let material = Material {
        ambient: DVec3::splat(0.5),
        diffuse: DVec3::splat(0.5),
        specular: DVec3::splat(specular),
        shininess: alpha,
        emissive: DVec3::ZERO,
    };
    let light = DirectionalLight { to_light: to_light.normalize(), radiance: DVec3::ONE };
    let lights = LightSet { ambient: DVec3::splat(ambient), directionals: vec![light], ..Default::default() };
    let eye = DVec3::new(0.0, 0.0, 5.0);
    Samples::new(Exposure { material, lights, eye, bounds: (DVec3::ZERO, 1.0), blinn: false, cone, spare }, 100.0, 40)
}

fn sphere_facets(segments: u32) -> Facets {
    Facets::of(Surface::Sphere, (segments, segments / 2), 100.0, 100.0)
}

#[test]
fn facets_give_the_largest_angle_the_grazing_error_and_the_sagitta() {
    // Sphere, 64 × 32 at 100 px: h = 2π/64 = π/32; g = (h²/8)√(100/3); sagitta 100 h²/8.
    let h = std::f64::consts::PI / 32.0;
    let f = sphere_facets(64);
    assert!((f.h - h).abs() < 1e-12, "{f:?}");
    assert!((f.graze - h * h / 8.0 * (100.0f64 / 3.0).sqrt()).abs() < 1e-12, "{f:?}");
    assert!((f.sagitta_px - 100.0 * h * h / 8.0).abs() < 1e-12, "{f:?}");
    // Torus, 64 × 32, outline 100 px, tube 25 px: the tube's facets span 2π/32 = π/16 over 25 px.
    let t = Facets::of(Surface::Torus, (64, 32), 100.0, 25.0);
    let tube = std::f64::consts::PI / 16.0;
    assert!((t.h - tube).abs() < 1e-12, "{t:?}");
    assert!((t.graze - tube * tube / 8.0 * (25.0f64 / 3.0).sqrt()).abs() < 1e-12, "{t:?}");
    assert!((t.sagitta_px - 25.0 * tube * tube / 8.0).abs() < 1e-9, "{t:?}");
    assert!(f.modelled() && !Facets::of(Surface::Sphere, (16, 8), 100.0, 100.0).modelled());
}

#[test]
fn per_pixel_error_is_second_order_in_the_facet_and_flat_first_order() {
    // Lit from the side, diffuse only, over an ambient floor of 0.2 (where the sRGB curve is
    // nearly straight over small errors; near black it is not, 255 srgb(Δ) ∝ Δ^(1/2.4)): the
    // error is the shading's slope times the normal's error, h²/8 (+ the grazing h²/8 tan θ)
    // per pixel and 0.6 h (+ the same) flat. Doubling the segments divides per-pixel error by
    // 4 and flat by ≈ 2 (its grazing part by 4).
    let s = lit_sphere(DVec3::new(1.0, 1.0, 1.0), (0.0, 1.0), (0.4, 0.0), 0.01);
    let ratio = |shading| s.raw_error(shading, sphere_facets(64), 1.0) / s.raw_error(shading, sphere_facets(128), 1.0);
    let (phong, flat) = (ratio(Shading::Phong), ratio(Shading::Flat));
    assert!((3.4..4.6).contains(&phong), "per-pixel 64 → 128 segments: error ÷ {phong}");
    assert!((1.8..2.4).contains(&flat), "flat 64 → 128 segments: error ÷ {flat}");
    assert_eq!(s.raw_error(Shading::Raycast, sphere_facets(64), 1.0), 0.0);
}

#[test]
fn an_unlit_hemisphere_has_no_error_and_a_cone_edge_counts_once_its_band_exceeds_the_spare() {
    // Lit from straight behind: every visible normal has n·l ≤ −0.17 (the outermost sample is
    // 1.5 px inside a 100 px silhouette), further than any facet's error: exactly black.
    let behind = DVec3::new(0.0, 0.0, -1.0);
    let unlit = lit_sphere(behind, (0.5, 10.0), (0.0, 0.0), 0.0);
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        assert_eq!(unlit.raw_error(shading, sphere_facets(64), 1.0), 0.0, "{shading:?}");
    }
    // A cone edge of 0.5 on black: 255 srgb(0.5) = 255 (1.055 · 0.5^(1/2.4) − 0.055) = 187.5
    // steps. Gouraud spreads it over a facet, h = π/32 ≈ 0.098 of the pixels.
    let step = 255.0 * (1.055 * 0.5f64.powf(1.0 / 2.4) - 0.055);
    let within = lit_sphere(behind, (0.5, 10.0), (0.0, 0.5), 0.05).raw_error(Shading::Gouraud, sphere_facets(64), 1.0);
    assert!((within - step).abs() < 1e-9, "band 0.098 over a spare of 0.05: {within} against {step}");
    let spared = lit_sphere(behind, (0.5, 10.0), (0.0, 0.5), 0.2).raw_error(Shading::Gouraud, sphere_facets(64), 1.0);
    assert_eq!(spared, 0.0, "band 0.098 under a spare of 0.2");
}

#[test]
fn a_larger_spare_never_predicts_more() {
    let facets = sphere_facets(48);
    let mut last = f64::INFINITY;
    for spare in [0.0, 0.001, 0.01, 0.05, 0.2] {
        let e = lit_sphere(DVec3::new(0.3, 1.0, 0.8), (0.8, 200.0), (0.1, 0.0), spare).raw_error(
            Shading::Phong,
            facets,
            1.0,
        );
        assert!(e <= last, "spare {spare}: {e} after {last}");
        last = e;
    }
}

/// A torus's samples seen from `eye` (far away: nearly parallel projection), the ring of radius
/// 1 and tube 0.4 placed by `to_world`, its tube so large on screen that the silhouette band
/// the samples leave out is negligible.
fn torus_samples(to_world: glam::DMat4, eye: DVec3) -> Samples {
    let material = Material::phong(DVec3::splat(0.5), DVec3::ZERO, 1.0);
    let bounds = (to_world.transform_point3(DVec3::ZERO), 1.4);
    let e = Exposure { material, lights: LightSet::default(), eye, bounds, blinn: false, cone: 0.0, spare: 0.01 };
    let torus = shade::budget::Torus { to_world, major: 1.0, minor: 0.4 };
    Samples::torus(e, torus, 1e6, shade::budget::model::GRID)
}

#[test]
fn a_torus_is_sampled_on_its_own_surface_as_it_is_seen() {
    use glam::DMat4;
    // Weights dA (n·v) over the surface facing the eye, n = (sin φ cos θ, sin θ, cos φ cos θ),
    // dA = r (R + r cos θ) dθ dφ. The weighted mean of n·v is ∫(n·v)² dA / ∫(n·v) dA:
    // - seen along its axis (v = y, n·v = sin θ, θ ∈ (0, π)): ∫ sin θ (R + r cos θ) dθ = 2R and
    //   ∫ sin²θ (R + r cos θ) dθ = πR/2, so the mean is π/4, whatever R and r;
    // - seen edge-on (v = z, n·v = cos φ cos θ, positive where both cosines share a sign):
    //   ∫(n·v) dA = r [2 (2R + πr/2) + (−2)(−2R + πr/2)] = 8Rr and
    //   ∫(n·v)² dA = r [(π/2)(πR/2 + 4r/3) + (π/2)(πR/2 − 4r/3)] = π² R r / 2: the mean is π²/16.
    let far = 1e4;
    let face_on = torus_samples(DMat4::IDENTITY, DVec3::new(0.0, far, 0.0)).mean_facing();
    let edge_on = torus_samples(DMat4::IDENTITY, DVec3::new(0.6 * far, 0.0, 0.8 * far)).mean_facing();
    let pi = std::f64::consts::PI;
    assert!((face_on - pi / 4.0).abs() < 3e-3, "face-on {face_on} against π/4");
    assert!((edge_on - pi * pi / 16.0).abs() < 3e-3, "edge-on {edge_on} against π²/16");
    // Placed by its transform: turned so its axis is z, scaled ×2 and moved, seen along z.
    let placed = DMat4::from_translation(DVec3::new(3.0, -1.0, 2.0))
        * DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2)
        * DMat4::from_scale(DVec3::splat(2.0));
    let along_axis = torus_samples(placed, DVec3::new(3.0, -1.0, 2.0 + far)).mean_facing();
    assert!((along_axis - pi / 4.0).abs() < 3e-3, "placed, along its axis: {along_axis}");
}

/// The sRGB encoding of IEC 61966-2-1, written out here (not the crate's), clamped to [0, 1].
fn srgb(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

#[test]
fn the_base_is_the_ambient_reflectance_under_the_ambient_light_plus_emission() {
    let mut material = Material::phong(DVec3::ZERO, DVec3::ZERO, 1.0);
    (material.ambient, material.emissive) = (DVec3::new(0.5, 0.2, 0.1), DVec3::new(0.1, 0.0, 0.05));
    let lights = LightSet { ambient: DVec3::new(0.4, 0.5, 1.0), ..Default::default() };
    let e =
        Exposure { material, lights, eye: DVec3::Z, bounds: (DVec3::ZERO, 1.0), blinn: false, cone: 0.0, spare: 0.0 };
    // (0.5·0.4 + 0.1, 0.2·0.5 + 0, 0.1·1 + 0.05).
    assert!((e.base() - DVec3::new(0.3, 0.1, 0.15)).abs().max_element() < 1e-12, "{}", e.base());
}

#[test]
fn steps_take_the_larger_side_of_the_srgb_curve() {
    use shade::budget::model::steps;
    // The curve is concave: below a value it falls faster than it rises above, so the lower side
    // is the larger; the sign of the error does not matter.
    let lower = 255.0 * (srgb(0.5) - srgb(0.49));
    assert!(lower > 255.0 * (srgb(0.51) - srgb(0.5)));
    assert!((steps(0.5, 0.01) - lower).abs() < 1e-9 && (steps(0.5, -0.01) - lower).abs() < 1e-9);
    // At black the lower side is clamped away: the upper one, 255 srgb(0.01).
    assert!((steps(0.0, 0.01) - 255.0 * srgb(0.01)).abs() < 1e-9, "{}", steps(0.0, 0.01));
}

#[test]
fn a_per_pixel_cone_edge_moves_by_the_sagitta() {
    // Flat and Phong shading evaluate the cone per pixel: the chord moves its edge by the
    // sagitta, a share h²/8 = (π/32)²/8 = 1.2·10⁻³ of the pixels at 64 segments, each off by the
    // whole step, 255 srgb(0.5) on black.
    let behind = DVec3::new(0.0, 0.0, -1.0);
    let step = 255.0 * srgb(0.5);
    for shading in [Shading::Flat, Shading::Phong] {
        let at = |spare| lit_sphere(behind, (0.5, 10.0), (0.0, 0.5), spare).raw_error(shading, sphere_facets(64), 1.0);
        assert!((at(0.001) - step).abs() < 1e-9, "{shading:?}: band 1.2e-3 over a spare of 1e-3: {}", at(0.001));
        assert_eq!(at(0.0015), 0.0, "{shading:?}: band 1.2e-3 under a spare of 1.5e-3");
    }
}

/// A torus of ring 2 and tube 0.5, turned, scaled ×1.5 and moved, seen from close by (6 units),
/// its tube `tube_px` pixels in radius; a matte grey material and no lights.
fn placed_torus(tube_px: f64) -> (Samples, glam::DMat4, DVec3) {
    use glam::DMat4;
    let to_world = DMat4::from_translation(DVec3::new(1.0, -2.0, 0.5))
        * DMat4::from_rotation_x(0.7)
        * DMat4::from_rotation_y(0.3)
        * DMat4::from_scale(DVec3::splat(1.5));
    let eye = DVec3::new(1.5, 3.0, 4.0);
    let material = Material::phong(DVec3::splat(0.5), DVec3::ZERO, 1.0);
    let bounds = (to_world.transform_point3(DVec3::ZERO), 3.75);
    let e = Exposure { material, lights: LightSet::default(), eye, bounds, blinn: false, cone: 0.0, spare: 0.01 };
    let torus = shade::budget::Torus { to_world, major: 2.0, minor: 0.5 };
    (Samples::torus(e, torus, tube_px, shade::budget::model::GRID), to_world, eye)
}

#[test]
fn a_torus_sample_lies_on_the_surface_with_its_normal_tangents_and_pixel_weight() {
    // In the torus's own frame (x = M p, M = T R · 1.5): p lies on (√(p_x² + p_z²) − R)² + p_y² = r²
    // with R = 2, r = 0.5; the normal is the rotation of (p − c)/r, c = R (p_x, 0, p_z)/√(p_x² + p_z²)
    // the nearest ring point; cos θ = (√(p_x² + p_z²) − R)/r. Its cell covers
    // |∂x/∂φ × ∂x/∂θ| = s² r (R + r cos θ) (s = 1.5) of surface, seen as that × (n·v)/d²; the facet
    // spans s (R + r cos θ)/2 per radian along the ring (segments = 2 rings) and s r across.
    let (samples, to_world, eye) = placed_torus(1e6);
    let (s, big_r, r) = (1.5, 2.0, 0.5);
    let to_local = to_world.inverse();
    let rotation = glam::DMat3::from_mat4(to_world) / s;
    assert!(samples.samples().len() > 500, "{} samples", samples.samples().len());
    for q in samples.samples() {
        let p = to_local.transform_point3(q.x);
        let ring = (p.x * p.x + p.z * p.z).sqrt();
        assert!(((ring - big_r).powi(2) + p.y * p.y - r * r).abs() < 1e-9, "off the surface: {q:?}");
        let centre = DVec3::new(p.x, 0.0, p.z) * (big_r / ring);
        let n = rotation * ((p - centre) / r);
        assert!((q.n - n).length() < 1e-9, "normal {} against {n}", q.n);
        let to_eye = eye - q.x;
        let v = to_eye.normalize();
        assert!((q.v - v).length() < 1e-12 && n.dot(v) > 0.0, "{q:?}");
        let facing = n.dot(v);
        assert!((q.tan_view - (1.0 - facing * facing).sqrt() / facing).abs() < 1e-9 * (1.0 + q.tan_view), "{q:?}");
        // The rim tangent: unit, on the surface, in the plane of n and v, away from the eye.
        assert!((q.rim.length() - 1.0).abs() < 1e-12 && q.rim.dot(n).abs() < 1e-12, "{q:?}");
        assert!(q.rim.dot(n.cross(v)).abs() < 1e-9 && q.rim.dot(v) < 0.0, "{q:?}");
        assert!((q.across - n.cross(q.rim)).length() < 1e-9, "{q:?}");
        let cos_theta = (ring - big_r) / r;
        let weight = s * s * r * (big_r + r * cos_theta) * facing / to_eye.length_squared();
        assert!((q.weight - weight).abs() < 1e-9 * weight, "weight {} against {weight}", q.weight);
        let spread = (s * (big_r + r * cos_theta) / 2.0).max(s * r);
        assert!((q.spread - spread).abs() < 1e-9, "spread {} against {spread}", q.spread);
    }
}

#[test]
fn a_thin_tube_keeps_the_samples_one_and_a_half_pixels_inside_its_silhouette() {
    // A tube 3 px in radius: the samples reach 1 − 1.5/3 = 0.5 of the way out, where
    // n·v = √(1 − 0.5²) = √3/2 and tan θ_v = 0.5/(√3/2) = 1/√3; a wide tube reaches nearly the rim.
    let (thin, _, _) = placed_torus(3.0);
    let min_facing = 0.75f64.sqrt();
    assert!(thin.samples().iter().all(|q| q.n.dot(q.v) >= min_facing - 1e-12));
    assert!(thin.samples().iter().any(|q| q.n.dot(q.v) < 0.9), "the band up to 0.5 is sampled");
    assert!((thin.tan_reach() - 1.0 / 3.0f64.sqrt()).abs() < 1e-12, "{}", thin.tan_reach());
    let (wide, _, _) = placed_torus(1e6);
    assert!(wide.samples().iter().any(|q| q.n.dot(q.v) < 0.2));
}

#[test]
fn the_grazing_error_grows_with_the_view_angle_to_the_facets_graze_at_the_outermost_sample() {
    // Facets whose only error is the grazing one, g = 0.01 rad at the outermost sample: a sample
    // at view angle θ has its normal off by g tan θ / tan θ_reach towards or away from the rim.
    // Matte, lit by radiance 1 along the view's axis (turning towards the rim darkens most) or
    // across it (at the rim turning towards the centre darkens most): value 0.2 + 0.5 max(n·l, 0);
    // with no spare the prediction is the largest error of any sample, by hand from its normal
    // and rim.
    for l in [DVec3::Z, DVec3::X] {
        let s = lit_sphere(l, (0.0, 1.0), (0.4, 0.0), 0.0);
        let g = 0.01;
        let facets = Facets { h: 0.0, graze: g, sagitta_px: 0.0 };
        let value = |n: DVec3| 0.2 + 0.5 * n.dot(l).max(0.0);
        let expected = s
            .samples()
            .iter()
            .flat_map(|q| {
                let delta = g * q.tan_view / s.tan_reach();
                [q.rim, -q.rim].map(|t| 255.0 * (srgb(value(turned(q.n, t, delta))) - srgb(value(q.n))).abs())
            })
            .fold(0.0, f64::max);
        let predicted = s.raw_error(Shading::Phong, facets, 1.0);
        assert!(
            expected > 0.1 && (predicted - expected).abs() < 1e-9 * expected,
            "{l}: {predicted} against {expected}"
        );
    }
}

/// `255 |srgb(v ± d) − srgb(v)|`, the larger side (the model's [`steps`] by hand).
///
/// [`steps`]: shade::budget::model::steps
fn steps_by_hand(v: f64, d: f64) -> f64 {
    255.0 * (srgb(v + d.abs()) - srgb(v)).max(srgb(v) - srgb(v - d.abs()))
}

/// The largest error with more than `spare` of the weight at or above it, the samples sharing
/// `1 − band` equally and a cone's band weighing `band` at `band_error` (the quantile the
/// model's text defines).
fn quantile_by_hand(errors: &[f64], (band_error, band): (f64, f64), spare: f64) -> f64 {
    let each = (1.0 - band) / errors.len() as f64;
    let mut all: Vec<(f64, f64)> = errors.iter().map(|&e| (e, each)).collect();
    all.push((band_error, band));
    all.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut above = 0.0;
    all.into_iter()
        .find(|&(_, w)| {
            above += w;
            above > spare
        })
        .map_or(0.0, |(e, _)| e)
}

/// `n` turned by `angle` towards the unit tangent `t`.
fn turned(n: DVec3, t: DVec3, angle: f64) -> DVec3 {
    n * angle.cos() + t * angle.sin()
}

#[test]
fn per_pixel_and_flat_errors_turn_the_normal_by_the_facets_error_and_the_graze() {
    // Matte, lit from (1, 0.4, 0.2) by radiance 1: value 0.2 + 0.5 max(n·l, 0). At each sample
    // the normal turns by the facets' own error (per pixel h²/8, flat 0.6 h) across, plus the
    // graze g tan θ / tan θ_reach towards and away from the rim; with no spare the prediction is
    // the largest change of any sample.
    let l = DVec3::new(1.0, 0.4, 0.2).normalize();
    let s = lit_sphere(l, (0.0, 1.0), (0.4, 0.0), 0.0);
    let (h, g) = (0.2, 0.01);
    let facets = Facets { h, graze: g, sagitta_px: 0.0 };
    let value = |n: DVec3| 0.2 + 0.5 * n.dot(l).max(0.0);
    for (shading, own) in [(Shading::Phong, h * h / 8.0), (Shading::Flat, 0.6 * h)] {
        let expected = s
            .samples()
            .iter()
            .flat_map(|q| {
                let along = own + g * q.tan_view / s.tan_reach();
                [(q.rim, along), (-q.rim, along), (q.across, own), (-q.across, own)]
                    .map(|(t, a)| 255.0 * (srgb(value(turned(q.n, t, a))) - srgb(value(q.n))).abs())
            })
            .fold(0.0, f64::max);
        let predicted = s.raw_error(shading, facets, 1.0);
        assert!(
            expected > 0.1 && (predicted - expected).abs() < 1e-9 * expected,
            "{shading:?}: {predicted} against {expected}"
        );
    }
}

#[test]
fn gouraud_interpolates_between_vertices_half_a_facet_away_in_normal_and_position() {
    // Under a point light of radiance 1.5 at (0.5, 1, 2), 1.3 units off the unit sphere, seen
    // from (0, 0, 5): value(x, n) = 0.2 + 1.5 (0.5 max(n·l, 0) + 0.3 max(v·r, 0)²⁰ [n·l > 0]) / d²,
    // l and d from x to the light, v from x to the eye, r = 2 (n·l) n − l. The vertices
    // half a facet either side along a tangent t sit at x ± t ρ h/2 (ρ = 1, the radius) with
    // their normals turned by ± h/2; the pixel's error is the larger gap of their mean to the
    // value (along the rim or across) plus the change over the graze, both at the calibration's
    // scale (0.8 here), in steps, the larger side. The prediction leaves out the worst 5 % (every
    // sample weighs the same; no cone edge, so no band takes a share): the largest error with
    // more than 5 % of the samples at or above it.
    let light = DVec3::new(0.5, 1.0, 2.0);
    let mut s = lit_sphere(DVec3::Z, (0.3, 20.0), (0.4, 0.0), 0.0);
    let point = shade::lighting::f64::PointLight { position: light, radiance: DVec3::splat(1.5), range: 0.0 };
    let lights = LightSet { ambient: DVec3::splat(0.4), points: vec![point], ..Default::default() };
    let e = Exposure { lights, spare: 0.05, ..s.exposure().clone() };
    s = Samples::new(e, 100.0, 40);
    let (h, g) = (0.2, 0.01);
    let eye = DVec3::new(0.0, 0.0, 5.0);
    let value = |x: DVec3, n: DVec3| {
        let (to_light, v) = (light - x, (eye - x).normalize());
        let l = to_light.normalize();
        let n_l = n.dot(l);
        let specular = if n_l > 0.0 { 0.3 * v.dot(2.0 * n_l * n - l).max(0.0).powi(20) } else { 0.0 };
        0.2 + 1.5 * (0.5 * n_l.max(0.0) + specular) / to_light.length_squared()
    };
    let mut errors: Vec<f64> = s
        .samples()
        .iter()
        .map(|q| {
            let v = value(q.x, q.n);
            let vertex = |t: DVec3| value(q.x + t * (q.spread * h / 2.0), turned(q.n, t, h / 2.0));
            let mid = |t: DVec3| (vertex(t) + vertex(-t)) / 2.0;
            let interp = (mid(q.rim) - v).abs().max((mid(q.across) - v).abs()) * 0.8;
            let graze = 0.8 * g * q.tan_view / s.tan_reach();
            steps_by_hand(v, interp + (value(q.x, turned(q.n, q.rim, graze)) - v).abs())
        })
        .collect();
    errors.sort_by(|a, b| b.total_cmp(a));
    let n = errors.len() as f64;
    assert!((0.05 * n - (0.05 * n).round()).abs() > 0.01, "5 % of {n} samples falls between two of them");
    let expected = quantile_by_hand(&errors, (0.0, 0.0), 0.05);
    assert!(expected < errors[0], "the worst 5 % are left out");
    let facets = Facets { h, graze: g, sagitta_px: 0.0 };
    let predicted = s.raw_error(Shading::Gouraud, facets, 0.8);
    assert!(s.samples().iter().all(|q| q.spread == 1.0 && value(q.x, q.n) < 1.0));
    assert!(expected > 0.1 && (predicted - expected).abs() < 1e-9 * expected, "{predicted} against {expected}");
    // A hard cone edge of 0.3 over the base 0.2: a band of 0.8 h = 0.16 of the pixels (Gouraud
    // evaluates the cone per vertex), each off by steps(0.2, 0.3), more than any sample; the
    // samples share the other 0.84. Leaving out 20 %, the quantile falls among the samples.
    let band = (steps_by_hand(0.2, 0.3), 0.8 * h);
    assert!(band.0 > errors[0]);
    let expected = quantile_by_hand(&errors, band, 0.2);
    let banded = Samples::new(Exposure { cone: 0.3, spare: 0.2, ..s.exposure().clone() }, 100.0, 40);
    let predicted = banded.raw_error(Shading::Gouraud, facets, 0.8);
    assert!(expected < band.0 && (predicted - expected).abs() < 1e-9 * expected, "{predicted} against {expected}");
}

#[test]
fn the_prediction_is_the_raw_error_at_its_surface_and_shadings_calibration_plus_the_floor() {
    use shade::budget::model::{CALIBRATION, FLOOR_STEPS, HALF_FLOOR_STEPS, scale};
    // The table's rows are the surfaces (sphere, torus), its columns flat, Gouraud, Phong.
    let s = lit_sphere(DVec3::new(1.0, 1.0, 1.0), (0.3, 20.0), (0.4, 0.0), 0.01);
    let f = sphere_facets(32);
    let shadings = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    for (row, surface) in [Surface::Sphere, Surface::Torus].into_iter().enumerate() {
        for (column, shading) in shadings.into_iter().enumerate() {
            let k = CALIBRATION[row][column];
            assert_eq!(scale(surface, shading), k, "{surface:?} {shading:?}");
            let expected = s.raw_error(shading, f, k) + FLOOR_STEPS;
            assert!(expected > 0.1 && s.predicted(surface, shading, f) == expected, "{surface:?} {shading:?}");
        }
        assert_eq!(scale(surface, Shading::Raycast), 0.0);
        assert_eq!(s.predicted(surface, Shading::Raycast, f), FLOOR_STEPS);
    }
    // f16's floor: a relative error of 3·10⁻³ through the sRGB curve's largest v · srgb'(v),
    // 1.055/2.4 at v = 1 (rounded to 0.44 in the constant).
    assert!((HALF_FLOOR_STEPS - 255.0 * 1.055 / 2.4 * 3e-3).abs() < 1e-3, "{HALF_FLOOR_STEPS}");
}

/// A cost model that charges only the shadow maps' lookups.
fn shadow_only() -> shade::budget::CostModel {
    shade::budget::CostModel {
        ms_per_ktri: 0.0,
        ms_per_ktri_light: 0.0,
        ms_per_mpx: 0.0,
        ms_per_mpx_light: 0.0,
        raycast_factor: 0.0,
        ms_per_kvertex_light: 0.0,
        mesh_ms_per_list: 0.0,
        gouraud_ms_per_list: 0.0,
        raycast_ms_per_list: 0.0,
        ms_per_mpx_shadow: 160.0,
        raycast_ms_per_mpx_shadow: 100.0,
        half_factor: 1.0,
    }
}

#[test]
fn a_shadowed_light_costs_its_lookups_per_covered_pixel_and_nothing_under_gouraud() {
    // 20 000 pixels = 0.02 Mpx under two shadowed lights: 160 · 2 · 0.02 = 6.4 ms per pixel
    // shaded, 100 · 2 · 0.02 = 4 ray-cast (the disc's pixels, not the proxy's); Gouraud looks
    // its maps up per vertex: 0.
    let model = shadow_only();
    let cost = |s: Shading, shadows: f64| model.object_ms(s, (2000.0, 1000.0), 2e4, (3.0, 1.0, shadows));
    for s in [Shading::Flat, Shading::Phong] {
        assert!((cost(s, 2.0) - 6.4).abs() < 1e-12, "{s:?}: {}", cost(s, 2.0));
        assert_eq!(cost(s, 0.0), 0.0);
    }
    assert!((cost(Shading::Raycast, 2.0) - 4.0).abs() < 1e-12, "{}", cost(Shading::Raycast, 2.0));
    assert_eq!(cost(Shading::Gouraud, 2.0), 0.0);
    // And the lavapipe defaults carry the measured slopes (`shade bench budget --calibrate`).
    let lavapipe = shade::budget::CostModel::default();
    assert_eq!((lavapipe.ms_per_mpx_shadow, lavapipe.raycast_ms_per_mpx_shadow), (33.0, 27.0));
}

/// A unit sphere at the origin (object 0) and one of radius ½ at `other` (object 1), under
/// `light` with its shadow on where `shadowed`, seen from 8 units.
fn two_spheres(other: DVec3, light: shade::scene::Light) -> shade::scene::Scene {
    use shade::scene::{Camera, Object, Scene, Shape, Transform};
    let mut scene = Scene::new("two", Camera::looking_at(DVec3::new(0.0, 1.0, 8.0), DVec3::ZERO));
    let m = scene.add_material("m", shade::lighting::f64::Material::phong(DVec3::splat(0.5), DVec3::splat(0.5), 32.0));
    let sphere = |radius: f64| Shape::Sphere { radius, segments: 32, rings: 16 };
    scene.objects.push(Object::new(sphere(1.0), m, Transform::default()));
    let placed = Transform { translate: other, ..Default::default() };
    scene.objects.push(Object::new(sphere(0.5), m, placed));
    scene.lights.push(light);
    scene
}

fn sun(direction: DVec3, enabled: bool) -> shade::scene::Light {
    let shadow = shade::scene::Shadow { enabled, ..Default::default() };
    shade::scene::Light::Directional {
        cascades: Default::default(),
        shadow,
        direction,
        color: DVec3::ONE,
        intensity: 1.0,
    }
}

fn lamp(position: DVec3) -> shade::scene::Light {
    let shadow = shade::scene::Shadow { enabled: true, ..Default::default() };
    shade::scene::Light::Point { shadow, position, color: DVec3::ONE, intensity: 10.0, range: None }
}

#[test]
fn a_sphere_a_shadow_edge_can_fall_on_is_never_planned_gouraud() {
    use shade::budget::{object_candidates, receives_shadow_edge};
    let gouraud = |scene: &shade::scene::Scene, i: usize| {
        object_candidates(scene, i).iter().any(|c| c.shading == Shading::Gouraud)
    };
    // The small sphere 3 units above the unit one, the sun overhead: it shadows the unit
    // sphere (the ray up from its top passes through it), which shadows nothing of it (it is
    // below); a convex sphere's own shadow is its unlit side.
    let above = two_spheres(DVec3::new(0.0, 3.0, 0.0), sun(-DVec3::Y, true));
    assert!(receives_shadow_edge(&above, 0) && !receives_shadow_edge(&above, 1));
    assert!(!gouraud(&above, 0) && gouraud(&above, 1));
    // Beside it instead, 2 units off the vertical through the unit sphere's centre (more than
    // the radii's 1.5 plus two texels of the 256² map fitted to the scene): no shadow.
    let beside = two_spheres(DVec3::new(2.0, 3.0, 0.0), sun(-DVec3::Y, true));
    assert!(!receives_shadow_edge(&beside, 0) && gouraud(&beside, 0));
    // Just inside the radii's reach (1.4 off the vertical): the unit sphere's edge can be.
    let grazing = two_spheres(DVec3::new(1.4, 3.0, 0.0), sun(-DVec3::Y, true));
    assert!(receives_shadow_edge(&grazing, 0));
    // The sun's shadow off: Gouraud is a candidate again.
    let off = two_spheres(DVec3::new(0.0, 3.0, 0.0), sun(-DVec3::Y, false));
    assert!(!receives_shadow_edge(&off, 0) && gouraud(&off, 0));
    // A shadowed point light 6 units up: the small sphere, 3 units below it on the axis, stands
    // in front of the unit sphere; moved 2.5 units off the axis it is 39.8° from the light's
    // line to the unit sphere, past its own asin(0.5/3.905) = 7.4°, the unit sphere's
    // asin(1/6) = 9.6° and two texels: it hides none of it.
    let lit = two_spheres(DVec3::new(0.0, 3.0, 0.0), lamp(DVec3::new(0.0, 6.0, 0.0)));
    assert!(receives_shadow_edge(&lit, 0) && !receives_shadow_edge(&lit, 1));
    let away = two_spheres(DVec3::new(2.5, 3.0, 0.0), lamp(DVec3::new(0.0, 6.0, 0.0)));
    assert!(!receives_shadow_edge(&away, 0));
}
