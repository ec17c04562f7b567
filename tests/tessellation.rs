//! GPU against the analytic ray-caster as a function of tessellation: the error
//! must shrink as segments grow, and stay under a stated bound at each level.

use shade_test_common as common;

use glam::DVec3;
use shade::compare::{compare, covered_interior_mask};
use shade::lighting::f64::Material;
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Scene, reference};

/// Interior RMSE in linear light is bounded by `C / N²` for `N` segments (rings = N/2):
/// flat facets approximate the sphere to second order. Measured on lavapipe:
/// 6.5e-2, 1.5e-2, 4.0e-3, 1.0e-3, 2.5e-4 for N = 8 … 128, so C = 5 leaves margin.
const C: f64 = 5.0;
const SEGMENTS: [u32; 5] = [8, 16, 32, 64, 128];

fn scene(segments: u32) -> Scene {
    let mut scene = Scene::new(format!("tess{segments}"), Camera::looking_at(DVec3::new(0.0, 0.5, 3.5), DVec3::ZERO));
    scene.output.width = 160;
    scene.output.height = 160;
    scene.output.msaa = 1;
    let c = DVec3::new(0.6, 0.5, 0.4);
    let m = scene.add_material("m", Material::phong(c, DVec3::splat(0.5), 20.0));
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::new(2.0, 2.0, 3.0),
        color: DVec3::ONE,
        intensity: 14.0,
        range: None,
    });
    scene.objects.push(Object::new(
        Shape::Sphere { radius: 1.0, segments, rings: segments / 2 },
        m,
        Transform::default(),
    ));
    scene
}

#[test]
fn error_against_the_analytic_sphere_shrinks_with_tessellation() {
    let mut renderer = common::renderer();
    let mut previous = f64::INFINITY;
    let mut report = Vec::new();
    for segments in SEGMENTS {
        let bound = C / (segments * segments) as f64;
        let scene = scene(segments);
        let gpu = common::gpu(&mut renderer, &scene);
        let truth = reference::raycast(&scene);
        let mut mask = covered_interior_mask(&truth, &gpu, 1);
        // The mesh's error is the measure; on drivers that snap differently from the CPU
        // rasteriser, pixels on facet edges may belong to either triangle (see common).
        let reference = common::Reference::new(&renderer, &scene, reference::Precision::F64);
        if !reference.exact_raster {
            mask.iter_mut().zip(reference.interior(&gpu, 0)).for_each(|(m, i)| *m &= i);
        }
        let stats = compare(&gpu, &truth, Some(&mask), 2);
        report.push(format!("{segments:4} segments: rmse {:.3e}, max {} steps", stats.rmse_linear, stats.max_steps));
        assert!(stats.rmse_linear <= bound, "{segments} segments: rmse {:.3e} > bound {bound:e}", stats.rmse_linear);
        // Second order: doubling the segments divides the error by about 4 (at least 3).
        assert!(
            stats.rmse_linear * 3.0 < previous,
            "error did not shrink as N⁻² at {segments}:\n{}",
            report.join("\n")
        );
        previous = stats.rmse_linear;
    }
    eprintln!("{}", report.join("\n"));
}
