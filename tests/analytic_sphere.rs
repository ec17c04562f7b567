//! A sphere lit by each light kind: GPU interior pixels against the analytic f64
//! ray-caster, within a few times the measured tessellation error.

use shade_test_common as common;

use common::{Tolerance, assert_close, gpu, renderer};
use glam::DVec3;
use shade::compare::covered_interior_mask;
use shade::lighting::f64::Material;
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Scene, reference};

fn sphere_scene(name: &str, light: Light) -> Scene {
    let mut scene = Scene::new(name, Camera::looking_at(DVec3::new(0.5, 1.0, 4.0), DVec3::ZERO));
    scene.output.width = 256;
    scene.output.height = 256;
    scene.output.msaa = 1;
    let m = Material {
        ambient: DVec3::new(0.2, 0.3, 0.8),
        diffuse: DVec3::new(0.2, 0.3, 0.8),
        specular: DVec3::splat(0.6),
        shininess: 24.0,
        emissive: DVec3::ZERO,
    };
    let m = scene.add_material("blue", m);
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.05), intensity: 1.0 });
    scene.lights.push(light);
    scene.objects.push(Object::new(Shape::Sphere { radius: 1.0, segments: 128, rings: 64 }, m, Transform::default()));
    scene
}

fn check(name: &str, light: Light) {
    let scene = sphere_scene(name, light);
    let actual = gpu(&mut renderer(), &scene);
    let expected = reference::raycast(&scene);
    let mask = covered_interior_mask(&expected, &actual, 1);
    // A few times what lavapipe measures (mean ≤ 0.035 step, p99 1, max 2, ≤ 0.1 % of
    // pixels with a channel over 1 step): the tessellation's error at 128 segments.
    let tol = Tolerance { mean_steps: 0.1, p99_steps: 1, max_steps: 3, over_fraction: 5e-3, threshold: 1 };
    let stats = assert_close(name, &actual, &expected, Some(&mask), tol);
    assert!(stats.pixels > 10_000, "{name}: too few interior pixels ({})", stats.pixels);
    // The whole frame: the sphere is drawn where the ray-caster sees it (outline aside).
    let differs = actual.pixels.iter().zip(&expected.pixels).filter(|(a, e)| (a[3] > 0.0) != (e[3] > 0.0)).count();
    assert!(differs < 400, "{name}: coverage differs at {differs} pixels");
    eprintln!(
        "{name}: mean {:.3} p99 {} max {}, {} of {} pixels over 1 step",
        stats.mean_steps, stats.p99_steps, stats.max_steps, stats.pixels_over_threshold, stats.pixels
    );
}

#[test]
fn point_light_matches_analytic() {
    check(
        "analytic_point",
        Light::Point {
            shadow: Default::default(),
            position: DVec3::new(2.0, 2.0, 2.0),
            color: DVec3::ONE,
            intensity: 12.0,
            range: None,
        },
    );
}

#[test]
fn spot_light_matches_analytic() {
    let light = Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(0.0, 3.0, 2.0),
        direction: DVec3::new(0.0, -3.0, -2.0),
        cutoff_deg: 25.0,
        exponent: 8.0,
        color: DVec3::ONE,
        intensity: 20.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    };
    check("analytic_spot", light);
}

#[test]
fn directional_light_matches_analytic() {
    let light = Light::Directional {
        cascades: Default::default(),
        shadow: Default::default(),
        direction: DVec3::new(-1.0, -1.0, -1.0),
        color: DVec3::ONE,
        intensity: 1.2,
    };
    check("analytic_directional", light);
}

#[test]
fn ambient_only_matches_analytic() {
    check("analytic_ambient", Light::Ambient { color: DVec3::splat(0.5), intensity: 1.0 });
}
