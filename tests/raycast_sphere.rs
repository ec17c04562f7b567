//! Ray-cast spheres (`shading = "raycast"`): exact silhouette, normals and depth at any
//! distance, against the analytic f64 ray-caster and the CPU rasteriser.

use shade_test_common as common;

use common::{Tolerance, assert_close};
use glam::DVec3;
use shade::Scene;
use shade::scene::{Camera, Light, Shading};

const INTERIOR: Tolerance =
    Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };

fn sphere_scene(distance: f64, fov: f64) -> Scene {
    let mut scene = Scene::default_scene();
    scene.output = shade::scene::Output { width: 160, height: 160, msaa: 1, ..Default::default() };
    scene.camera = Camera {
        fov_y_deg: fov,
        near: distance * 0.5,
        far: distance * 2.0,
        ..Camera::looking_at(DVec3::new(0.0, 0.0, distance), DVec3::ZERO)
    };
    scene.lights = vec![
        Light::Ambient { color: DVec3::splat(0.05), intensity: 1.0 },
        Light::Directional {
            cascades: Default::default(),
            shadow: Default::default(),
            direction: DVec3::new(-1.0, -1.0, -1.0),
            color: DVec3::ONE,
            intensity: 1.0,
        },
    ];
    scene.materials[0].material.shininess = 200.0;
    scene.objects[0].shading = Shading::Raycast;
    scene
}

#[test]
fn ray_cast_spheres_match_the_analytic_ray_caster_near_and_far() {
    let mut renderer = common::renderer();
    // Near, and 10 000 radii away with the field of view narrowed to the same framing; and
    // a sphere of radius 1.25, not 1 (where r² = r / r would hide a mistake in the hit).
    for (distance, fov, r) in [(3.0, 45.0, 1.0), (1e4, 45.0 * 3.0 / 1e4, 1.0), (3.0, 45.0, 1.25)] {
        let mut scene = sphere_scene(distance, fov);
        match &mut scene.objects[0].shape {
            shade::scene::Shape::Sphere { radius, .. } => *radius = r,
            other => panic!("the default scene's object is a sphere, not {other:?}"),
        }
        let gpu = common::gpu(&mut renderer, &scene);
        let truth = shade::reference::raycast(&scene);
        // Covered interior of the truth, where the GPU covers too: no sphere drawn, no pixels.
        let mask = shade::compare::covered_interior_mask(&truth, &gpu, 1);
        let covered = mask.iter().filter(|&&m| m).count();
        assert!(covered > 8000, "distance {distance}: {covered} covered interior pixels (the sphere fills the frame)");
        // The whole frame: coverage differs only along the outline (a ring ~2 pixels wide).
        let differs = gpu.pixels.iter().zip(&truth.pixels).filter(|(g, t)| (g[3] > 0.0) != (t[3] > 0.0)).count();
        assert!(differs < 200, "distance {distance}: coverage differs at {differs} pixels");
        let stats = assert_close(&format!("raycast_sphere_{distance}_{r}"), &gpu, &truth, Some(&mask), INTERIOR);
        println!("distance {distance}, radius {r}: {stats}");
        assert_eq!(gpu.non_finite_counts(), (0, 0));
    }
}

/// Coverage sample for sample: at MSAA 1 and 4 each pixel's coverage (alpha, the resolved
/// share of its samples) is the analytic ray-caster's at the same standard sample positions:
/// `k / samples` for the `k` sample rays that hit the sphere. The outline is a circle of
/// radius ρ = f r / √(d² − r²) = 193.1 / √8 = 68.3 px about the frame's centre
/// (f = 80 / tan 22.5°: the tangent cone's half-angle θ has sin θ = r / d, ρ = f tan θ). A
/// pixel's coverage may differ only by samples within [`common::SNAP_PX`] of that circle: the
/// driver may move the proxy's vertices by that much (`subPixelPrecisionBits` ≥ 4), and with
/// them the points the sample rays pass through. On lavapipe (1/256-pixel snapping) only f32
/// rounding remains: at most 3 % of the outline's 2πρ ≈ 429 pixels, 13.
#[test]
fn ray_cast_coverage_is_the_analytic_one_sample_for_sample() {
    // Vulkan's standard sample positions (pixel units from the top-left corner).
    const STANDARD_4: [(f64, f64); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
    let rho = 80.0 / (22.5f64.to_radians().tan() * 8f64.sqrt());
    let mut renderer = common::renderer();
    let lavapipe = common::mirrors_cpu_raster(&renderer);
    for msaa in [1, 4] {
        let mut scene = sphere_scene(3.0, 45.0);
        scene.output.msaa = msaa;
        let positions: &[(f64, f64)] = if msaa == 4 { &STANDARD_4 } else { &[(0.5, 0.5)] };
        let gpu = common::gpu(&mut renderer, &scene);
        let truth = shade::reference::raycast(&scene);
        let edge = truth.pixels.iter().filter(|t| t[3] > 0.0 && t[3] < 1.0).count();
        let mut differs = 0;
        for (i, (g, t)) in gpu.pixels.iter().zip(&truth.pixels).enumerate() {
            if g[3] == t[3] {
                continue;
            }
            differs += 1;
            let (x, y) = ((i % 160) as f64, (i / 160) as f64);
            let near = positions
                .iter()
                .filter(|(sx, sy)| ((x + sx - 80.0).hypot(y + sy - 80.0) - rho).abs() < common::SNAP_PX)
                .count();
            let samples = (f64::from(g[3] - t[3]) * f64::from(msaa)).abs().round() as usize;
            assert!(
                samples <= near,
                "MSAA {msaa}, pixel ({x}, {y}): {samples} samples differ (alpha {} against {}), {near} lie within 1/16 px of the outline",
                g[3],
                t[3]
            );
        }
        println!("MSAA {msaa}: coverage differs at {differs} pixels ({edge} partly covered in the truth)");
        assert!(
            !lavapipe || differs <= 13,
            "MSAA {msaa}: coverage differs at {differs} pixels ({edge} partly covered)"
        );
    }
}

#[test]
fn ray_cast_spheres_write_their_depth_and_match_the_cpu_rasteriser() {
    let text = r#"
[output]
width = 200
height = 150
msaa = 4
[camera]
eye = [0.0, 1.5, 4.0]
target = [0.0, 0.0, 0.0]
[materials.red]
diffuse = [0.8, 0.1, 0.1]
specular = [1.0, 1.0, 1.0]
shininess = 64.0
[materials.floor]
diffuse = [0.6, 0.6, 0.6]
[[lights]]
kind = "ambient"
color = [0.1, 0.1, 0.1]
[[lights]]
kind = "point"
position = [2.0, 3.0, 2.0]
intensity = 15.0
[[objects]]
shape = "sphere"
material = "red"
shading = "raycast"
translate = [-0.6, 0.0, 0.0]
scale = [1.0, 0.7, 1.0]
[[objects]]
shape = "sphere"
material = "red"
translate = [0.7, 0.0, 0.3]
radius = 0.6
[[objects]]
shape = "plane"
size = 6.0
material = "floor"
translate = [0.0, -0.3, 0.0]
"#;
    let scene = Scene::from_toml_str(text, "raycast.toml", "raycast").expect("valid");
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &scene);
    let reference = common::Reference::new(&renderer, &scene, shade::reference::Precision::F64);
    let cpu = reference.frame();
    assert_close(
        "raycast_depth_interior",
        &gpu,
        cpu,
        Some(&reference.interior(&gpu, 1)),
        reference.tolerance(INTERIOR),
    );
    let all = Tolerance { mean_steps: 0.5, p99_steps: 2, max_steps: 255, over_fraction: 0.01, threshold: 2 };
    let stats = assert_close("raycast_depth_all", &gpu, cpu, reference.whole().as_deref(), all);
    println!("{stats}");
    let dir = common::output_dir("raycast_sphere");
    std::fs::create_dir_all(&dir).expect("folder");
    gpu.save(dir.join("depth.png")).expect("saves");
    // The plane cuts the ray-cast (squashed) sphere: below y = −0.3 the floor must win.
    let (x, y) = (60, 105);
    let under = gpu.pixels[(y * scene.output.width + x) as usize];
    assert!(under[1] > under[0] * 0.5, "the floor hides the sphere's lower part: {under:?}");
}
