//! Every backend against the independent ray-caster of `common/truth.rs`, which shares no
//! code with them (its own camera, transforms, intersections and lighting).
//!
//! - The analytic ray-caster (`reference::raycast`, the product's truth, which shades
//!   through `shade::lighting`) is recomputed from first principles at every interior pixel
//!   of every example scene it can judge, and of a scene built to exercise every formula.
//! - The GPU, with tessellation raised so that the mesh's own error is small, against the
//!   same truth on the same scenes: a mistake made in both backends alike shows here.

mod common;
#[path = "common/truth.rs"]
mod truth;

use common::{Tolerance, assert_close};
use shade::Scene;
use shade::scene::Shape;

/// Every example scene the truth can judge, plus the formula scene, at MSAA 1 and a width
/// of at most 320 pixels.
fn scenes() -> Vec<Scene> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir).expect("assets/scenes").map(|e| e.expect("entry").path()).collect();
    paths.sort();
    let mut scenes: Vec<Scene> = paths.iter().map(|p| Scene::load(p).unwrap_or_else(|e| panic!("{e}"))).collect();
    scenes.push(Scene::from_toml_str(FORMULAS, "formulas.toml", "formulas").expect("formula scene"));
    scenes
        .into_iter()
        .filter(|s| truth::Truth::new(s).is_some())
        .map(|mut s| {
            s.output.msaa = 1;
            let scale = (320.0 / s.output.width as f64).min(1.0);
            s.output.width = (s.output.width as f64 * scale).round() as u32;
            s.output.height = (s.output.height as f64 * scale).round() as u32;
            s
        })
        .collect()
}

/// A scene that exercises every formula at once: non-uniform scale with three rotations,
/// a torus, ranges, a soft-edged spot, Blinn-Phong, emission, ambient, shadows.
const FORMULAS: &str = r#"
specular_model = "blinn-phong"
[output]
width = 320
height = 200
background = [0.1, 0.1, 0.2]
[camera]
eye = [1.0, 4.0, 7.0]
target = [0.0, 0.5, 0.0]
fov_y = 45.0
[materials.floor]
diffuse = [0.5, 0.45, 0.4]
specular = [0.3, 0.3, 0.3]
shininess = 20.0
[materials.shiny]
ambient = [0.1, 0.2, 0.3]
diffuse = [0.2, 0.5, 0.8]
specular = [0.8, 0.8, 0.8]
shininess = 90.0
emissive = [0.05, 0.0, 0.02]
[materials.metal]
diffuse = [0.3, 0.3, 0.3]
specular = [0.9, 0.8, 0.6]
shininess = 300.0
[[lights]]
kind = "ambient"
color = [0.05, 0.05, 0.06]
[[lights]]
kind = "point"
position = [-2.0, 3.0, 2.0]
intensity = 14.0
range = 9.0
shadows = true
[[lights]]
kind = "spot"
position = [2.0, 5.0, 1.5]
direction = [-0.4, -1.0, -0.3]
cutoff = 28.0
inner_cutoff = 18.0
exponent = 3.0
intensity = 40.0
range = 12.0
[[lights]]
kind = "directional"
direction = [0.5, -1.0, -0.7]
color = [0.5, 0.5, 0.45]
intensity = 0.5
[[objects]]
shape = "plane"
size = 10.0
material = "floor"
[[objects]]
shape = "sphere"
material = "shiny"
translate = [-1.2, 1.0, 0.0]
scale = [1.4, 0.8, 0.6]
rotate = [20.0, 35.0, -15.0]
[[objects]]
shape = "cube"
size = 1.0
material = "shiny"
translate = [1.4, 0.6, 0.8]
rotate = [30.0, 20.0, 10.0]
scale = [1.0, 1.2, 0.8]
[[objects]]
shape = "torus"
major = 0.7
minor = 0.25
material = "metal"
translate = [0.8, 0.5, -1.5]
rotate = [60.0, 0.0, 30.0]
"#;

#[test]
fn the_analytic_ray_caster_matches_first_principles_on_every_scene() {
    let scenes = scenes();
    assert!(scenes.len() >= 10, "only {} scenes judged", scenes.len());
    for scene in &scenes {
        let t = truth::Truth::new(scene).expect("judged");
        let samples = truth::image(&t);
        let interior = truth::interior(&samples, scene.output.width);
        let product = shade::reference::raycast(scene);
        let (mut worst, mut at, mut checked) = (0.0f64, 0usize, 0usize);
        for (i, s) in samples.iter().enumerate() {
            let Some(s) = s.filter(|_| interior[i]) else { continue };
            let p = product.pixels[i];
            let got = glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            // f64 on both sides, stored as f32 (2⁻²⁴ relative) in the product's frame.
            let rel = ((got - s.rgb).abs() / (s.rgb.abs() + glam::DVec3::splat(1e-6))).max_element();
            checked += 1;
            if rel > worst {
                (worst, at) = (rel, i);
            }
        }
        let (x, y) = (at as u32 % scene.output.width, at as u32 / scene.output.width);
        println!("{}: {checked} interior pixels, largest relative difference {worst:.1e} at ({x}, {y})", scene.name);
        let hits = samples.iter().filter(|s| s.is_some()).count();
        assert!(hits > 5000 && checked * 2 > hits, "{}: {checked} interior pixels of {hits} hit", scene.name);
        if worst > 1e-6 {
            let expected = truth::frame(&samples, scene.output.width, scene.output.background);
            let dir = shade::compare::write_report(
                &common::output_dir(&format!("truth_{}", scene.name)),
                &product,
                &expected,
            );
            panic!(
                "{}: the analytic ray-caster is {worst:.2e} off the truth at ({x}, {y}); images: {dir:?}",
                scene.name
            );
        }
        // The whole frame: where either side sees an object the other must too, but for
        // the outline pixels (a sample a hair either side of a silhouette).
        let misses = samples.iter().zip(&product.pixels).filter(|(s, p)| s.is_some() != (p[3] > 0.0)).count();
        assert!(misses * 200 < samples.len(), "{}: coverage differs at {misses} pixels", scene.name);
    }
}

/// The scene with every sphere and torus at 256 × 128 (the mesh's own error below a step),
/// shaded per pixel (flat and Gouraud are approximations by design; `tessellation.rs` and
/// the accuracy study measure them).
fn finely_tessellated(scene: &Scene) -> Scene {
    let mut scene = scene.clone();
    for o in &mut scene.objects {
        if o.shading != shade::scene::Shading::Raycast {
            o.shading = shade::scene::Shading::Phong;
        }
        match &mut o.shape {
            Shape::Sphere { segments, rings, .. } | Shape::Torus { segments, rings, .. } => {
                (*segments, *rings) = (256, 128);
            }
            _ => {}
        }
    }
    scene
}

#[test]
fn the_gpu_matches_first_principles_on_every_scene() {
    let mut renderer = common::renderer();
    for scene in scenes() {
        let scene = finely_tessellated(&scene);
        let t = truth::Truth::new(&scene).expect("judged");
        let samples = truth::image(&t);
        let mut mask = truth::interior(&samples, scene.output.width);
        let gpu = common::gpu(&mut renderer, &scene);
        // Per-pixel shading is continuous across facet edges, so a pixel a driver gives to the
        // neighbouring triangle keeps its value; where the snapping is not lavapipe's, the steep
        // pixels are left out, as in `common::Reference::interior`.
        let exact = common::mirrors_cpu_raster(&renderer);
        let expected = truth::frame(&samples, scene.output.width, scene.output.background);
        if !exact {
            mask.iter_mut().zip(common::steep(&expected, 16)).for_each(|(m, s)| *m &= !s);
        }
        // Shadow maps are not shadow rays: their edges are the shadow tests' business.
        let shadows = scene.lights.iter().any(|l| l.casts_shadows());
        if shadows {
            let w = scene.output.width as i64;
            let near_edge = |i: usize| {
                let (x, y) = (i as i64 % w, i as i64 / w);
                (-3..=3).any(|dy: i64| {
                    (-3..=3).any(|dx: i64| {
                        let j = (y + dy) * w + x + dx;
                        j >= 0
                            && (j as usize) < samples.len()
                            && samples[j as usize].map(|s| s.shadowed) != samples[i].map(|s| s.shadowed)
                    })
                })
            };
            for i in 0..mask.len() {
                mask[i] &= !near_edge(i);
            }
        }
        // Measured on lavapipe: mean ≤ 0.01 step, max 1 (2 with shadow maps), none over.
        let tol = if shadows {
            Tolerance { mean_steps: 0.03, p99_steps: 1, max_steps: 4, over_fraction: 1e-4, threshold: 2 }
        } else {
            Tolerance { mean_steps: 0.03, p99_steps: 1, max_steps: 2, over_fraction: 1e-4, threshold: 1 }
        };
        // Elsewhere a driver's own subpixel snapping moves steep pixels (the floor under
        // 1 024 small lights at 320 px) by up to their gradient / 32: the mean allows for it.
        let snapping = if exact { 0.0 } else { common::snapping_mean(&expected, &mask) };
        let tol = if exact {
            tol
        } else {
            Tolerance { mean_steps: 0.06 + snapping, max_steps: 255, over_fraction: 5e-4, ..tol }
        };
        let stats = assert_close(&format!("truth_gpu_{}", scene.name), &gpu, &expected, Some(&mask), tol);
        println!("{}: {stats} (snapping allowance {snapping:.3})", scene.name);
        let hits = samples.iter().filter(|s| s.is_some()).count();
        // Steep pixels are left out where the driver snaps otherwise (91 % of the floor under
        // 1 024 lights): a twentieth must remain.
        let share = if exact { 2 } else { 20 };
        assert!(
            hits > 5000 && stats.pixels * share > hits,
            "{}: {} interior pixels of {hits} hit",
            scene.name,
            stats.pixels
        );
        let misses = samples.iter().zip(&gpu.pixels).filter(|(s, p)| s.is_some() != (p[3] > 0.0)).count();
        assert!(misses * 100 < samples.len(), "{}: coverage differs at {misses} pixels", scene.name);
    }
}
