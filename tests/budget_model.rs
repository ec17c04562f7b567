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
