//! GPU against the CPU rasteriser that mirrors it: every example scene and a
//! generated matrix (light kind × specular × shininess × MSAA × shape/transform).
//!
//! Tolerances: interior pixels (coverage edges ±1 px excluded) at most 1 step of
//! 8-bit sRGB; at most 0.1 % of all pixels above 2 steps; on the float frame, the
//! f32 CPU rasteriser within 5e-4 relative of the GPU on interior pixels of diffuse
//! scenes and 1e-2 where a specular lobe (α up to 1000) amplifies interpolation error.
//! Scenes with shadows: interior mean ≤ 0.05 step, p99 ≤ 1, ≤ 0.02 % of pixels over 1 step
//! (a filter tap's comparison can flip at a shadow's edge), float frames within 2e-2 relative.

use shade_test_common as common;

use common::{Tolerance, assert_close, gpu, renderer};
use glam::DVec3;
use shade::compare::covered_interior_mask;
use shade::lighting::f64::Material;
use shade::reference::{Precision, rasterize};
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Frame, Renderer, Scene};

const INTERIOR: Tolerance = Tolerance { mean_steps: 1.0, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
const ALL: Tolerance = Tolerance { mean_steps: 1.0, p99_steps: 2, max_steps: 255, over_fraction: 0.001, threshold: 2 };
/// Interior pixels of scenes with shadowed lights: a filter tap's depth comparison can
/// flip where f32 and f64 differ at a shadow's edge (a few pixels by up to a tap's weight).
const SHADOWED: Tolerance =
    Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 0.0002, threshold: 1 };

/// Largest relative difference |a − b| / max(1, |b|) on interior pixels, leaving out the
/// largest `outliers` share of pixels (0: the maximum).
fn max_relative(a: &Frame, b: &Frame, mask: &[bool], outliers: f64) -> f64 {
    let mut worst: Vec<f64> = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .zip(mask)
        .filter(|(_, m)| **m)
        .map(|((pa, pb), _)| {
            let d = (0..3).map(|c| (pa[c] as f64 - pb[c] as f64).abs() / (pb[c] as f64).abs().max(1.0));
            d.map(|d| if d.is_nan() { f64::INFINITY } else { d }).fold(0.0, f64::max)
        })
        .collect();
    worst.sort_by(f64::total_cmp);
    let skip = (worst.len() as f64 * outliers) as usize;
    worst.iter().rev().nth(skip).copied().unwrap_or(0.0)
}

fn check(renderer: &mut Renderer, name: &str, scene: &Scene) {
    let actual = gpu(renderer, scene);
    let reference = common::Reference::new(renderer, scene, Precision::F64);
    let expected = reference.frame();
    let interior = reference.interior(&actual, 1);
    let shadows = scene.lights.iter().any(|l| l.casts_shadows());
    let tolerance = if shadows { SHADOWED } else { INTERIOR };
    assert_close(&format!("{name}_interior"), &actual, expected, Some(&interior), reference.tolerance(tolerance));
    assert_close(&format!("{name}_all"), &actual, expected, reference.whole().as_deref(), ALL);
    let f32_cpu = rasterize(scene, Precision::F32).expect("prepares");
    let mut covered = covered_interior_mask(&actual, &f32_cpu, 1);
    for (c, i) in covered.iter_mut().zip(&interior) {
        *c &= *i;
    }
    // Other drivers: the outliers of `Reference::tolerance`, and 4× the bound: a sample moved
    // by 1/16 pixel changes a smooth value by its gradient over that distance (~1e-3 relative
    // under a spot of exponent 8 at this size, measured 1.07e-3 on SwiftShader).
    let (outliers, slack) = if reference.exact_raster { (0.0, 1.0) } else { (5e-4, 4.0) };
    let rel = max_relative(&actual, &f32_cpu, &covered, outliers) / slack;
    // lavapipe interpolates attributes with ~1e-4 relative error; a specular lobe
    // max(v·r, 0)^α amplifies an error in v·r by up to α.
    let specular = scene.materials.iter().any(|m| m.material.specular != DVec3::ZERO);
    // Shadow edges: where a filter tap flips, visibility moves by a part of one tap weight.
    let bound = if shadows {
        0.02
    } else if specular {
        1e-2
    } else {
        5e-4
    };
    assert!(rel <= bound, "{name}: GPU vs f32 CPU float frames differ by {rel:.3e} relative (bound {bound:e})");
}

#[test]
fn example_scenes_match_the_cpu_rasteriser() {
    let mut renderer = renderer();
    for path in &common::example_scenes() {
        let mut scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        scene.output.width = 320;
        scene.output.height = 240;
        check(&mut renderer, &format!("scene_{}", scene.name), &scene);
    }
}

fn lights() -> Vec<(&'static str, Light)> {
    vec![
        ("ambient", Light::Ambient { color: DVec3::new(0.4, 0.5, 0.6), intensity: 1.0 }),
        (
            "point",
            Light::Point {
                shadow: Default::default(),
                position: DVec3::new(1.5, 2.0, 2.5),
                color: DVec3::ONE,
                intensity: 9.0,
                range: None,
            },
        ),
        (
            "spot",
            Light::Spot {
                shadow: Default::default(),
                position: DVec3::new(0.5, 3.0, 1.0),
                direction: DVec3::new(-0.5, -3.0, -1.0),
                cutoff_deg: 20.0,
                exponent: 6.0,
                color: DVec3::ONE,
                intensity: 14.0,
                range: None,
                inner_cutoff_deg: None,
                radius: 0.0,
            },
        ),
        (
            "directional",
            Light::Directional {
                cascades: Default::default(),
                shadow: Default::default(),
                direction: DVec3::new(-1.0, -1.5, -1.0),
                color: DVec3::ONE,
                intensity: 1.0,
            },
        ),
    ]
}

fn shapes() -> Vec<(&'static str, Shape, Transform)> {
    vec![
        ("sphere", Shape::Sphere { radius: 1.0, segments: 48, rings: 24 }, Transform::default()),
        (
            "torus",
            Shape::Torus { major: 1.0, minor: 0.35, segments: 48, rings: 24 },
            Transform {
                rotate_deg: DVec3::new(50.0, 20.0, 0.0),
                scale: DVec3::new(1.0, -1.0, 1.0),
                ..Default::default()
            },
        ),
        (
            "cube",
            Shape::Cube { size: 1.3 },
            Transform {
                rotate_deg: DVec3::new(25.0, 40.0, 10.0),
                scale: DVec3::new(1.2, 0.8, 1.0),
                translate: DVec3::new(0.1, 0.0, 0.0),
                ..Default::default()
            },
        ),
    ]
}

#[test]
fn generated_matrix_matches_the_cpu_rasteriser() {
    let mut renderer = renderer();
    let mut cases = 0;
    for (light_name, light) in lights() {
        for specular in [false, true] {
            for shininess in [0.0, 1.0, 32.0, 1000.0] {
                for msaa in [1, 4] {
                    for (shape_name, shape, transform) in shapes() {
                        let name = format!("matrix_{light_name}_spec{specular}_a{shininess}_msaa{msaa}_{shape_name}");
                        let mut scene = Scene::new(&name, Camera::looking_at(DVec3::new(0.3, 0.8, 3.8), DVec3::ZERO));
                        scene.output.width = 96;
                        scene.output.height = 96;
                        scene.output.msaa = msaa;
                        scene.output.background = DVec3::new(0.05, 0.05, 0.1);
                        let colour = DVec3::new(0.7, 0.4, 0.2);
                        let specular = if specular { DVec3::splat(0.8) } else { DVec3::ZERO };
                        let m = Material::phong(colour, specular, shininess);
                        let m = scene.add_material("m", m);
                        scene.lights.push(Light::Ambient { color: DVec3::splat(0.03), intensity: 1.0 });
                        scene.lights.push(light.clone());
                        scene.objects.push(Object::new(shape.clone(), m, transform));
                        check(&mut renderer, &name, &scene);
                        cases += 1;
                    }
                }
            }
        }
    }
    assert_eq!(cases, 4 * 2 * 4 * 2 * 3);
}

#[test]
fn shading_frequencies_and_specular_models_match_the_cpu_rasteriser() {
    use shade::scene::{Shading, SpecularModel};
    let mut renderer = renderer();
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            for msaa in [1, 4] {
                for (shape_name, shape, transform) in shapes() {
                    let name = format!("shading_{shading:?}_{model:?}_msaa{msaa}_{shape_name}");
                    let mut scene = Scene::new(&name, Camera::looking_at(DVec3::new(0.3, 0.8, 3.8), DVec3::ZERO));
                    scene.output.width = 96;
                    scene.output.height = 96;
                    scene.output.msaa = msaa;
                    scene.specular_model = model;
                    let c = DVec3::new(0.3, 0.6, 0.5);
                    let m = Material {
                        ambient: c,
                        diffuse: c,
                        specular: DVec3::splat(0.7),
                        shininess: 40.0,
                        emissive: DVec3::ZERO,
                    };
                    let m = scene.add_material("m", m);
                    scene.lights.extend(lights().into_iter().map(|(_, l)| l));
                    let mut object = Object::new(shape, m, transform);
                    object.shading = shading;
                    scene.objects.push(object);
                    check(&mut renderer, &name, &scene);
                }
            }
        }
    }
}
