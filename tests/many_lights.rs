//! Thousands of lights: clustered light lists, the storage light arrays, and light reach
//! with a stated error bound.
//!
//! - 4 096 ranged point lights (and 1 024 spots) render on the GPU and the CPU rasteriser,
//!   agreeing on the interior;
//! - no light is missing where it reaches: for ranged lights a culled light contributes
//!   exactly 0, so the clustered frame equals the frame that evaluates every light, bit for
//!   bit — checked on the hard cases (a light on a cluster boundary, range 10⁶, the camera
//!   inside a light's range, lights behind the camera and past the far plane, a spot whose
//!   cone grazes a cluster, scene scales 10⁻⁴ and 10⁵);
//! - the error bound: with `light_error = E`, the frame differs from the one with every
//!   light evaluated by less than E steps of the 8-bit image (before rounding), on scenes
//!   with 1 024 and 4 096 lights without a range;
//! - only where asked: scenes within the uniform arrays keep them and hold no cluster code.

use shade_test_common as common;

use common::{Tolerance, assert_close};
use glam::DVec3;
use shade::lighting::f64::Material;
use shade::plan::{Assignment, Capabilities, FramePlan, PlanOptions};
use shade::prepare::Prepared;
use shade::reference::Precision;
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Frame, Scene};

/// One floor of `side × side` with `n × n` point lights of `range` just above it on a grid,
/// seen from above at `width × height`.
fn floor_with_lights(n: u32, side: f64, range: Option<f64>, width: u32, height: u32) -> Scene {
    lights_over_floor(n, side, 0.25, 0.06, range, width, height)
}

/// `n × n` point lights of `intensity` and `range` at `height` over a floor of `side`.
fn lights_over_floor(n: u32, side: f64, height: f64, intensity: f64, range: Option<f64>, width: u32, h: u32) -> Scene {
    let mut scene = Scene::new("floor", Camera::looking_at(DVec3::new(0.0, side * 0.9, side * 0.6), DVec3::ZERO));
    scene.camera.far = side * 4.0;
    scene.output.width = width;
    scene.output.height = h;
    scene.output.msaa = 1;
    let m = scene.add_material("floor", Material::phong(DVec3::splat(0.7), DVec3::splat(0.3), 24.0));
    scene.objects.push(Object::new(Shape::Plane { size: side }, m, Transform::default()));
    for i in 0..n {
        for j in 0..n {
            let (u, v) = ((i as f64 + 0.5) / n as f64 - 0.5, (j as f64 + 0.5) / n as f64 - 0.5);
            let colour = DVec3::new(0.5 + 0.5 * (i as f64).sin(), 0.5 + 0.5 * (j as f64).cos(), 0.8);
            scene.lights.push(Light::Point {
                position: DVec3::new(u * side, height, v * side),
                color: colour,
                intensity,
                range,
                shadow: Default::default(),
            });
        }
    }
    scene
}

fn render(scene: &Scene, options: PlanOptions) -> Frame {
    let mut r = common::renderer();
    r.render_with(scene, &options.into(), &Default::default()).unwrap_or_else(|e| panic!("{}: {e}", scene.name)).frame
}

fn plan(scene: &Scene) -> FramePlan {
    let frame = Prepared::new(scene, &Default::default(), &Capabilities::CPU).expect("prepares");
    frame.plan().clone()
}

/// Every light evaluated at every pixel: no culling, no clusters.
fn every_light() -> PlanOptions {
    PlanOptions { cull_lights: false, clusters: false, ..Default::default() }
}

#[test]
fn four_thousand_ranged_lights_render_on_both_backends_and_agree() {
    let mut scene = floor_with_lights(64, 30.0, Some(1.0), 320, 200);
    // And 1 024 narrow spots, ranged too, pointing down.
    for k in 0..1024 {
        let (u, v) = ((k % 32) as f64 / 32.0 - 0.5, (k / 32) as f64 / 32.0 - 0.5);
        scene.lights.push(Light::Spot {
            position: DVec3::new(u * 30.0 + 0.2, 1.0, v * 30.0 + 0.2),
            direction: DVec3::NEG_Y,
            cutoff_deg: 20.0,
            exponent: 2.0,
            color: DVec3::new(1.0, 0.8, 0.5),
            intensity: 0.15,
            range: Some(1.5),
            // A soft edge: a hard one is a discontinuity, where f32 and f64 pick sides.
            inner_cutoff_deg: Some(14.0),
            radius: 0.0,
            shadow: Default::default(),
        });
    }
    let p = plan(&scene);
    assert!(p.features.storage_lights && p.features.clustered, "{}", p.features);
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &scene);
    assert_eq!(gpu.non_finite_counts(), (0, 0));
    let reference = common::Reference::new(&renderer, &scene, Precision::F64);
    let stats = reference.assert_within("many_lights_4096", &gpu, None);
    println!("4096 point + 1024 spot lights, GPU vs CPU: {stats}");
    // The lights are really there: the floor is lit in a pattern of thousands of pools.
    let lit = gpu.pixels.iter().filter(|p| p[0] > 0.02).count();
    assert!(lit > 10_000, "only {lit} lit pixels");
    // And culling found every light that reaches a pixel: exactly the frame of every light.
    assert!(render(&scene, every_light()).pixels == gpu.pixels, "a light is missing where it reaches");
}

#[test]
fn clustering_and_per_object_lists_draw_the_same_pixels() {
    // 100 ranged lights on one floor: the plan clusters them (one object would see them all).
    let scene = floor_with_lights(10, 12.0, Some(1.5), 240, 160);
    let p = plan(&scene);
    assert!(p.features.clustered && !p.features.storage_lights, "{}", p.features);
    let clustered = render(&scene, PlanOptions::default());
    let listed = render(&scene, PlanOptions { clusters: false, ..Default::default() });
    let every = render(&scene, every_light());
    assert!(clustered.pixels == listed.pixels, "clustered vs per-object lists");
    assert!(clustered.pixels == every.pixels, "clustered vs every light");
    // A cluster lists only what reaches it: the mean list is a small part of the lights.
    let grid = p.clusters.as_ref().expect("clustered");
    let (listed, all) = grid.evaluations(&p.lights);
    assert!(listed * 10 < all, "clusters list {listed} of {all} light-cluster pairs");
}

#[test]
fn per_object_lists_hold_storage_lights_on_a_tiled_floor() {
    // The bench floor's 1 024 ranged lights (past the uniform arrays: storage) over its floor
    // split into 16 × 16 tiles: each tile's own list holds the lights near it, far fewer than
    // an object's 128 slots, so the per-object baseline keeps lists instead of clustering.
    let floor = shade::bench::lights::floor_scene(1024, 320, 180);
    let scene = shade::scene::generate::tiled_floor(floor.clone(), 16);
    assert_eq!(scene.objects.len(), 256);
    let options = PlanOptions { clusters: false, ..Default::default() };
    let prepared = Prepared::new(&scene, &options.into(), &Capabilities::CPU).expect("prepares");
    let p = prepared.plan();
    assert!(p.features.storage_lights && p.features.object_lists && !p.features.clustered, "{}", p.features);
    // Each tile lists exactly the lights whose range meets its bounding sphere: centre at its
    // translation, radius half its diagonal (side 30/16).
    let radius = 30.0 / 16.0 / 2.0 * 2f64.sqrt();
    for (o, object) in p.objects.iter().zip(&scene.objects) {
        let centre = object.transform.translate;
        let near = |l: &&shade::lighting::f64::PointLight| l.position.distance(centre) < l.range + radius;
        let expected: Vec<u32> = (0..1024u32).filter(|&i| near(&&p.lights.points[i as usize])).collect();
        assert_eq!(o.lights.points, expected, "the tile at {centre}");
        assert!(expected.len() < 40, "{} lights at {centre}", expected.len());
    }
    // The shader loops over the object's list, not over the storage arrays (the same image,
    // at the cost of every light).
    let source = shade::shader::forward_source(&p.features, &p.objects[0].variant);
    assert!(source.contains("let i = object.point_lights[k / 4u][k % 4u];"), "no list read:\n{source}");
    assert!(!source.contains("cluster_cell"), "cluster code in a per-object shader");
    // A culled light adds exactly 0: the per-object frame is the clustered one and the one
    // of every light, bit for bit.
    let listed = render(&scene, options);
    assert!(listed.pixels == render(&scene, PlanOptions::default()).pixels, "per-object vs clustered");
    assert!(listed.pixels == render(&scene, every_light()).pixels, "per-object vs every light");
    // The CPU rasteriser reads the same lists: within the bound a conformant driver must meet.
    let reference = common::Reference::with(&common::renderer(), &scene, &options.into(), Precision::F64);
    let stats = reference.assert_within("tiled_floor_object_lists", &listed, None);
    println!("tiled floor, per-object lists over storage lights, GPU vs CPU: {stats}");
    // The one floor would list all 1 024, past its 128 slots: clustered instead, no list cut short.
    let one = Prepared::new(&floor, &options.into(), &Capabilities::CPU).expect("prepares");
    let f = &one.plan().features;
    assert!(f.clustered && !f.object_lists, "{f}");
}

/// A scene for the hard cases: a floor and a sphere, `lights` as given, seen by `camera`.
fn hard(name: &str, camera: Camera, lights: Vec<Light>, scale: f64) -> Scene {
    let mut scene = Scene::new(name, camera);
    scene.output.width = 200;
    scene.output.height = 150;
    scene.output.msaa = 1;
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::splat(0.4), 16.0));
    let t =
        |translate: DVec3| Transform { translate: translate * scale, scale: DVec3::splat(scale), ..Default::default() };
    scene.objects.push(Object::new(Shape::Plane { size: 40.0 }, m, t(DVec3::ZERO)));
    scene.objects.push(Object::new(
        Shape::Sphere { radius: 1.0, segments: 48, rings: 24 },
        m,
        t(DVec3::new(0.0, 1.0, 0.0)),
    ));
    scene.lights = lights;
    // Enough ranged filler lights far from the view that the plan clusters the scene.
    for k in 0..20 {
        let a = k as f64 * 0.7;
        scene.lights.push(point(
            DVec3::new(3.0 * a.cos(), 0.4, 3.0 * a.sin()) * scale,
            Some(1.2 * scale),
            1.0 * scale * scale,
        ));
    }
    scene
}

fn point(position: DVec3, range: Option<f64>, intensity: f64) -> Light {
    Light::Point { position, color: DVec3::ONE, intensity, range, shadow: Default::default() }
}

#[test]
fn no_light_is_missing_where_it_reaches_in_the_hard_cases() {
    let cam = |eye: DVec3, target: DVec3| Camera { far: 60.0, ..Camera::looking_at(eye, target) };
    let view = cam(DVec3::new(0.0, 6.0, 8.0), DVec3::ZERO);
    // Where the first tile boundary and a slice boundary of this view lie, for a light on them.
    let plan0 = plan(&hard("probe", view, vec![], 1.0));
    let grid = plan0.clusters.expect("clustered");
    let slice_depth = grid.near * (grid.slice_log() * 10.0).exp();
    let on_boundary = view.eye + (view.target - view.eye).normalize() * slice_depth;
    let spot = |position: DVec3, direction: DVec3, cutoff_deg: f64, range: Option<f64>| Light::Spot {
        position,
        direction,
        cutoff_deg,
        exponent: 1.0,
        color: DVec3::new(1.0, 0.9, 0.6),
        intensity: 8.0,
        range,
        inner_cutoff_deg: None,
        radius: 0.0,
        shadow: Default::default(),
    };
    let cases: Vec<(&str, Camera, Vec<Light>, f64)> = vec![
        ("on_a_slice_boundary", view, vec![point(on_boundary, Some(2.0), 3.0)], 1.0),
        ("range_1e6", view, vec![point(DVec3::new(1.0, 3.0, 1.0), Some(1e6), 6.0)], 1.0),
        ("camera_inside_the_range", view, vec![point(view.eye + DVec3::new(0.3, -0.5, -0.5), Some(8.0), 6.0)], 1.0),
        ("behind_the_camera", view, vec![point(view.eye + DVec3::new(0.0, 1.0, 3.0), Some(9.0), 20.0)], 1.0),
        (
            "past_the_far_plane",
            Camera { far: 14.0, ..view },
            vec![point(DVec3::new(0.0, 1.0, -8.0), Some(20.0), 40.0)],
            1.0,
        ),
        (
            "a_cone_grazing_a_cluster",
            view,
            vec![spot(DVec3::new(-2.0, 3.0, 0.0), DVec3::new(1.0, -1.2, 0.2), 15.0, Some(6.0))],
            1.0,
        ),
        ("a_wide_cone", view, vec![spot(DVec3::new(0.0, 4.0, 0.0), DVec3::NEG_Y, 89.0, Some(8.0))], 1.0),
        (
            "scale_1e-4",
            Camera { eye: view.eye * 1e-4, target: view.target * 1e-4, near: 1e-5, far: 6e-3, ..view },
            vec![point(DVec3::new(1.0, 2.0, 1.0) * 1e-4, Some(4e-4), 6e-8)],
            1e-4,
        ),
        (
            "scale_1e5",
            Camera { eye: view.eye * 1e5, target: view.target * 1e5, near: 1e4, far: 6e6, ..view },
            vec![point(DVec3::new(1.0, 2.0, 1.0) * 1e5, Some(4e5), 6e10)],
            1e5,
        ),
    ];
    for (name, camera, lights, scale) in cases {
        let scene = hard(name, camera, lights, scale);
        let p = plan(&scene);
        assert!(p.features.clustered, "{name}: not clustered");
        let clustered = render(&scene, PlanOptions::default());
        assert_eq!(clustered.non_finite_counts(), (0, 0), "{name}");
        let every = render(&scene, every_light());
        let differ = clustered.pixels.iter().zip(&every.pixels).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{name}: {differ} pixels differ from the frame of every light");
        // And the CPU rasteriser's clustered frame equals its frame with lists per object.
        let lit = clustered.pixels.iter().filter(|p| p[0] > 0.01).count();
        assert!(lit > 1000, "{name}: only {lit} lit pixels");
    }
}

/// The largest difference between two frames in steps of their displayed 8-bit images,
/// before rounding, through `display` (exposure, tone map, sRGB encode).
fn max_displayed_steps(a: &Frame, b: &Frame, display: &shade::output::Display) -> f64 {
    let shown = |p: &[f32; 4]| {
        let d = display.apply(glam::Vec3::new(p[0], p[1], p[2]));
        [d.x, d.y, d.z].map(|v| shade::output::linear_to_srgb((v as f64).clamp(0.0, 1.0)) * 255.0)
    };
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| {
            let (p, q) = (shown(p), shown(q));
            (0..3).map(move |c| (p[c] - q[c]).abs())
        })
        .fold(0.0, f64::max)
}

/// The case that comes closest to the bound: a white floor (`R_d = 1 = ρ`) seen from above,
/// nine lights without a range 100 apart, each 10 above the floor and dim enough that it
/// delivers 0.8 ε where `n·l = 1` below it (its worst case over the clusters there, whose
/// boxes reach 0.35 above the floor, is 0.86 ε; the others add under 0.05 ε: the clusters
/// drop all nine); the floor glows at the display chain's steepest point, in the colour and
/// with the lights' colour that make it steepest ([`shade::output::slope::steepest_point`]).
fn closest_to_the_bound(tone_map: shade::output::ToneMap, exposure: f64, e: f64) -> Scene {
    let (_, glow, colour) = shade::output::slope::steepest_point(tone_map);
    let scale = exposure.exp2();
    let display = shade::output::Display { exposure, tone_map };
    let epsilon = e / shade::output::slope::steps_per_unit(&display);
    let mut scene = Scene::new("adversarial", Camera::looking_at(DVec3::new(0.0, 350.0, 0.0), DVec3::ZERO));
    scene.camera.up = DVec3::Z;
    (scene.camera.fov_y_deg, scene.camera.far) = (60.0, 800.0);
    // 256 px across 404 units: a group of clusters spans 16 px, 25 units.
    (scene.output.width, scene.output.height, scene.output.msaa) = (256, 256, 1);
    (scene.output.exposure, scene.output.tone_map, scene.output.light_error) = (exposure, tone_map, e);
    let mut m = Material::phong(DVec3::ONE, DVec3::ZERO, 1.0);
    (m.ambient, m.emissive) = (DVec3::ZERO, glow.as_dvec3() / scale);
    let m = scene.add_material("white", m);
    scene.objects.push(Object::new(Shape::Plane { size: 400.0 }, m, Transform::default()));
    for i in 0..3 {
        for j in 0..3 {
            let position = DVec3::new(-100.0 + 100.0 * i as f64, 10.0, -100.0 + 100.0 * j as f64);
            // ρ L / 10² = 0.8 ε below it.
            let intensity = 0.8 * epsilon * 100.0;
            let light =
                Light::Point { position, color: colour.as_dvec3(), intensity, range: None, shadow: Default::default() };
            scene.lights.push(light);
        }
    }
    scene
}

/// Culling keeps its promise and comes close to it: where the culled lights deliver the most
/// they can (the case above), the displayed frames differ from every light evaluated by less
/// than E steps, and by more than E/4, at exposure 0 and +10 EV, under every tone map, on the
/// GPU; and a sparse field of 1 024 lights culled at E = 1 and 0.25 stays under E.
#[test]
fn the_culling_error_stays_within_the_bound_and_near_it() {
    use shade::output::{Display, ToneMap};
    let mut renderer = common::renderer();
    for tone_map in ToneMap::ALL {
        for exposure in [0.0, 10.0] {
            let e = 1.0;
            let scene = closest_to_the_bound(tone_map, exposure, e);
            let p = plan(&scene);
            let listed: usize = p.clusters.as_ref().map_or(usize::MAX, |g| g.indices.len());
            assert_eq!(
                listed, 0,
                "{tone_map:?} at {exposure} EV: every dim light is dropped where it lights ({:?})",
                p.features
            );
            let culled = common::gpu(&mut renderer, &scene);
            let mut exact = scene.clone();
            exact.output.light_error = 0.0;
            let exact = common::gpu(&mut renderer, &exact);
            let err = max_displayed_steps(&culled, &exact, &Display { exposure, tone_map });
            eprintln!("{tone_map:?} at {exposure} EV: culled {err:.3} steps off (E = {e})");
            assert!(err < e && err > e / 4.0, "{tone_map:?} at {exposure} EV: {err} steps off, E = {e}");
        }
    }
    // A sparse field of 1 024 lights (each far from the others against what it delivers):
    // most of each cluster's lists dropped, the frame within E.
    let (n, intensity) = (32u32, 2.0);
    let side = 6.0 * ((n * n) as f64 * intensity * 255.0 * 12.92 / 0.25).sqrt();
    let mut field = lights_over_floor(n, side, side / 200.0, intensity, None, 160, 100);
    field.camera =
        Camera { far: side * 3.0, ..Camera::looking_at(DVec3::new(0.0, side * 0.45, side * 0.35), DVec3::ZERO) };
    let exact = render(&field, every_light());
    for e in [1.0, 0.25] {
        field.output.light_error = e;
        let p = plan(&field);
        let grid = p.clusters.as_ref().expect("clustered");
        let (listed, all) = grid.evaluations(&p.lights);
        let culled = render(&field, PlanOptions::default());
        let err = max_displayed_steps(&culled, &exact, &Display::default());
        eprintln!("1024 sparse lights at E = {e}: {err:.4} steps off; clusters keep {listed} of {all} evaluations");
        assert!(err < e && err > 0.0, "E = {e}: {err} steps off");
        assert!(listed * 2 < all, "culling kept {listed} of {all} evaluations");
    }
}

#[test]
fn scenes_within_the_uniform_arrays_hold_no_cluster_code() {
    use shade::shader::reach::{reachable_functions, specialized_module};
    let few = Scene::default_scene();
    let p = plan(&few);
    assert!(!p.features.clustered && !p.features.storage_lights && p.clusters.is_none());
    let (module, _) = specialized_module(&p.features, &p.objects[0].variant).expect("validates");
    assert!(!reachable_functions(&module, "fs_main").contains("cluster_cell"));
    assert!(module.global_variables.iter().all(|(_, g)| !g.name.as_deref().unwrap_or_default().starts_with("cluster")));
    // A clustered scene's shader reaches the lookup.
    let many = floor_with_lights(10, 12.0, Some(1.5), 240, 160);
    let p = plan(&many);
    let (module, _) = specialized_module(&p.features, &p.objects[0].variant).expect("validates");
    assert!(reachable_functions(&module, "fs_main").contains("cluster_cell"));
}

#[test]
fn storage_lights_that_nothing_culls_are_looped_without_lists() {
    // 144 point lights without a range: past the uniform arrays, and none can be culled.
    let scene = lights_over_floor(12, 8.0, 1.0, 0.01, None, 96, 64);
    let p = plan(&scene);
    assert!(p.features.storage_lights && !p.features.clustered && p.clusters.is_none(), "{}", p.features);
    assert!(p.objects.iter().all(|o| o.lights.points.len() == 144), "every object lists every light (the CPU's view)");
    assert!(p.light_report()[1].starts_with("light lists: none, every fragment loops over the storage arrays"));
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &scene);
    assert_eq!(gpu.non_finite_counts(), (0, 0));
    let reference = common::Reference::new(&renderer, &scene, Precision::F64);
    reference.assert_within("storage_unclustered", &gpu, None);
    let lit = gpu.pixels.iter().filter(|p| p[0] > 0.02 && p[0] < 0.9).count();
    assert!(lit > 2000, "only {lit} pixels lit and unsaturated");
    // Lights of unlimited reach would be listed in every cluster that holds geometry: where
    // those lists would pass the budget, the plan loops over the arrays instead (1280×720:
    // the floor occupies 35 698 of the 4-px tiles' clusters, × 588 unlimited lights =
    // 21.0 M indices > 2^24).
    let mut mixed = floor_with_lights(60, 30.0, Some(1.0), 1280, 720);
    for side in [30.0, 20.0, 10.0] {
        mixed.lights.extend(lights_over_floor(14, side, 2.0, 0.01, None, 1, 1).lights);
    }
    let p = plan(&mixed);
    assert!(p.features.storage_lights && p.clusters.is_none(), "{}", p.features);
    // The shader loops over the arrays: no object list (it holds 128 lights), no cluster.
    let source = shade::shader::forward_source(&p.features, &p.objects[0].variant);
    assert!(!source.contains("object.point_lights") && !source.contains("cluster_cell("), "{source}");
    assert!(source.contains("let light = lights.points[i];"));
    assert!(p.objects.iter().all(|o| o.lights.points.len() == 3600 + 588));
    // With fewer of them the lists fit and the ranged lights are clustered.
    mixed.lights.truncate(3600 + 100);
    assert!(plan(&mixed).clusters.is_some());
}

/// A small floor under `n` unranged point lights at one place, at 8 × 8 pixels.
fn lights_at_one_place(n: usize) -> Scene {
    let mut scene = Scene::new("one place", Camera::looking_at(DVec3::new(0.0, 3.0, 3.0), DVec3::ZERO));
    (scene.output.width, scene.output.height, scene.output.msaa) = (8, 8, 1);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::ZERO, 8.0));
    scene.objects.push(Object::new(Shape::Plane { size: 4.0 }, m, Transform::default()));
    let light = point(DVec3::Y, None, 1e-5);
    scene.lights.extend(std::iter::repeat_n(light, n));
    scene
}

/// A fragment that would loop past the driver's limit is refused, never summed in part:
/// llvmpipe ends an invocation's loops after 65 535 iterations, and 70 000 unranged lights
/// (nothing culls them: every fragment loops over all) summed 65 535 of them, silently. The
/// plan bounds the loops (70 064, by hand: one list of every light, no shadow, 64 for loops of
/// fixed count); where the
/// adapter has the limit the frame is one clear error, elsewhere it renders, and 70 000
/// lights at one place give twice the light of 35 000 (within 3 %: f32 sums).
#[test]
fn fragments_never_loop_past_the_drivers_limit() {
    let scene = lights_at_one_place(70_000);
    // 70 000 lights, and the 64 iterations allowed for the loops of fixed count.
    assert_eq!(plan(&scene).fragment_loops(), (70_064, 70_000));
    let mut renderer = common::renderer();
    let half = renderer.render(&lights_at_one_place(35_000)).expect("35 000 lights render");
    match (renderer.capabilities().loop_limit, renderer.render(&scene)) {
        (Some(limit), Err(e)) => assert_eq!(
            e.to_string(),
            format!(
                "a fragment of this frame loops up to 70064 times (70000 lights), more than the {limit} loop \
                 iterations this driver runs a shader invocation (llvmpipe ends its loops there): give the lights \
                 a range or use fewer of them"
            )
        ),
        (None, Ok(whole)) => {
            let centre = |f: &Frame| f.pixels[4 * 8 + 4][0] as f64;
            let ratio = centre(&whole) / centre(&half);
            assert!((ratio - 2.0).abs() < 0.06, "70 000 lights give {ratio} times the light of 35 000");
        }
        (limit, result) => panic!("limit {limit:?}: {:?}", result.map(|_| "rendered")),
    }
    // Ranged, so clustered: one cluster's list holds all 70 000 (the GPU's lists: tests/gpu_lists.rs).
    let mut ranged = scene.clone();
    for light in &mut ranged.lights {
        if let Light::Point { range, .. } = light {
            *range = Some(12.0);
        }
    }
    let request = PlanOptions { assignment: Assignment::Cpu, ..Default::default() }.into();
    match (renderer.capabilities().loop_limit, renderer.render_with(&ranged, &request, &Default::default())) {
        (Some(limit), Err(e)) => {
            let start =
                format!("a fragment of this frame loops up to 70064 times (70000 lights), more than the {limit} ");
            assert!(e.to_string().starts_with(&start), "{e}");
        }
        (None, Ok(r)) => assert_eq!(r.frame.non_finite_counts(), (0, 0)),
        (limit, result) => panic!("limit {limit:?}: {:?}", result.map(|_| "rendered")),
    }
}

/// The capacity comes from the device's storage binding. On a device offering 1 MiB (the
/// arrays: 32 B a point light, 64 B a spot, 16 × 32 B directionals): 16 384 point lights fit
/// (16 384 · 32 + 1 024 · 64 + 512 = 590 336 B, and the next power of two, 32 768, would take
/// 1 114 624 B) or 8 192 spots (4 096 · 32 + 8 192 · 64 + 512 = 655 872 B); 16 384 point lights
/// render, one more is one clear error naming both sizes in KiB (1 114 624 B = 1 089 KiB).
#[test]
fn the_light_capacity_is_the_devices_storage_and_past_it_one_clear_error() {
    let mut small = common::renderer_with_storage(1 << 20);
    assert_eq!(small.light_capacity(), (16384, 8192));
    let mut scene = floor_with_lights(128, 30.0, Some(1.0), 64, 48); // 16 384 point lights
    assert_eq!(scene.lights.len(), 16384);
    let frame = small.render(&scene).expect("16 384 point lights fit 1 MiB");
    assert_eq!(frame.non_finite_counts(), (0, 0));
    scene.lights.push(scene.lights[0].clone());
    let e = small.render(&scene).expect_err("one more does not");
    assert_eq!(
        e.to_string(),
        "16385 point and 0 spot lights need 1089 KiB of storage arrays, more than this device's storage binding \
         of 1024 KiB (max_storage_buffer_binding_size): use fewer lights"
    );
}

/// A cluster grid that would overflow the device's storage is never silent: the plan says
/// why it does not cluster, every fragment loops over every light, and the frame is the one
/// the clustered plan draws. 4 096 lights whose range (40) covers the whole 30-unit floor
/// reach every occupied cluster: ≥ 4 096 × 192 (the 16 × 12 tiles of 4 px at 64 × 48, one
/// slice at least) = 786 432 indices, past the 262 144 of a 1 MiB binding.
#[test]
fn cluster_lists_past_the_devices_storage_are_never_silent() {
    let scene = floor_with_lights(64, 30.0, Some(40.0), 64, 48);
    let mut small = common::renderer_with_storage(1 << 20);
    let mut full = common::renderer();
    let request = shade::prepare::Request::default();
    let refused = small.prepare(&scene, &request).expect("prepares");
    let clustered = full.prepare(&scene, &request).expect("prepares");
    assert!(clustered.plan().clusters.is_some(), "{:?}", clustered.plan().light_report());
    assert!(refused.plan().clusters.is_none());
    assert_eq!(refused.plan().unclustered, Some(shade::plan::Unclustered::TooManyIndices(262144)));
    let report = refused.plan().light_report();
    assert!(
        report.contains(
            &"light lists: none, every fragment loops over the storage arrays (the cluster lists would hold more \
              than the 262144 light indices the device's storage allows)"
                .to_string()
        ),
        "{report:?}"
    );
    let looped = small.draw(&refused, &Default::default()).expect("draws").frame;
    let listed = full.draw(&clustered, &Default::default()).expect("draws").frame;
    let tol = Tolerance { mean_steps: 0.01, p99_steps: 1, max_steps: 1, over_fraction: 0.0, threshold: 1 };
    assert_close("cluster_overflow", &looped, &listed, None, tol);
}

/// Brute force, the oracle of the assignment: every light whose range sphere holds `p`
/// (and, for a spot, whose cone holds it) is listed in `p`'s cluster — at `p` and at `p`
/// moved by a few f32 ulps, as the GPU's f32 lookup may see it.
fn assert_listed(grid: &shade::plan::ClusterGrid, set: &shade::lighting::f64::LightSet, p: DVec3) {
    for q in [p, p * (1.0 + 3.0 * f32::EPSILON as f64), p * (1.0 - 3.0 * f32::EPSILON as f64)] {
        let (points, spots) = grid.lights_at(q);
        for (i, l) in set.points.iter().enumerate() {
            if l.position.distance(p) < l.range {
                assert!(points.contains(&(i as u32)), "point light {i} reaches {p} but is not listed");
            }
        }
        for (i, l) in set.spots.iter().enumerate() {
            let to = p - l.position;
            let inside = to.length() < l.range && to.normalize().dot(l.axis) > l.cos_cutoff;
            if inside {
                assert!(spots.contains(&(i as u32)), "spot light {i} reaches {p} but is not listed");
            }
        }
    }
}

/// The world-space triangles of `frame`'s objects, as drawn.
fn triangles(frame: &Prepared) -> Vec<[DVec3; 3]> {
    let mut out = Vec::new();
    for (o, drawn) in frame.scene().objects.iter().zip(frame.meshes()) {
        let m = o.transform.matrix();
        let at = |i: u32| m.transform_point3(drawn.mesh.positions[i as usize].as_dvec3());
        out.extend(drawn.mesh.indices.chunks_exact(3).map(|t| [at(t[0]), at(t[1]), at(t[2])]));
    }
    out
}

/// The nearest hit of the ray `o + t d` on `triangles` (Möller–Trumbore), where there is one.
fn nearest_hit(triangles: &[[DVec3; 3]], o: DVec3, d: DVec3) -> Option<DVec3> {
    let hit = |[a, b, c]: &[DVec3; 3]| {
        let (e1, e2) = (*b - *a, *c - *a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            return None;
        }
        let s = o - *a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
    };
    triangles.iter().filter_map(hit).min_by(f64::total_cmp).map(|t| o + d * t)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 48, ..Default::default() })]

    /// Random cameras (any direction, fields of view 20–110°, any aspect) over a ball of
    /// radius 4 drawn as a 16-segment mesh, 300 point and 60 spot lights of random range
    /// around it: every point where a fragment can be shaded — random points on the mesh's
    /// triangles (their corners and edges too) and the points seen through tile edges —
    /// finds every light that reaches it in its cluster.
    #[test]
    fn a_cluster_lists_every_light_that_reaches_its_points(
        seed in 0u64..u64::MAX,
        (yaw, pitch, distance) in (0.0..std::f64::consts::TAU, -1.4..1.4f64, 4.5..30.0f64),
        fov in 20.0..110.0f64,
        (width, height) in (16u32..1400, 16u32..900),
    ) {
        let mut rng = shade::random::Rng::new(seed);
        let mut next = move || rng.unit();
        let eye = DVec3::new(pitch.cos() * yaw.cos(), pitch.sin(), pitch.cos() * yaw.sin()) * distance;
        let mut scene = Scene::new("ball", Camera::looking_at(eye, DVec3::ZERO));
        scene.camera.fov_y_deg = fov;
        scene.output.width = width;
        scene.output.height = height;
        let m = scene.add_material("m", Material::phong(DVec3::splat(0.5), DVec3::ZERO, 1.0));
        scene.objects.push(Object::new(Shape::Sphere { radius: 4.0, segments: 16, rings: 8 }, m, Transform::default()));
        let mut random_point = |spread: f64| DVec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * spread;
        for _ in 0..300 {
            let position = random_point(12.0);
            scene.lights.push(point(position, Some(0.05 + 3.0 * (position.x + 6.0) / 12.0), 1.0));
        }
        for k in 0..60 {
            let position = random_point(12.0);
            let direction = random_point(2.0) - position * 0.1;
            scene.lights.push(Light::Spot {
                position,
                direction,
                cutoff_deg: 5.0 + k as f64,
                exponent: 1.0,
                color: DVec3::ONE,
                intensity: 1.0,
                range: Some(1.0 + (k % 7) as f64),
                inner_cutoff_deg: None,
                radius: 0.0,
                shadow: Default::default(),
            });
        }
        let frame = Prepared::new(&scene, &Default::default(), &Capabilities::CPU).expect("prepares");
        let grid = frame.plan().clusters.as_ref().expect("360 lights are clustered");
        let tris = triangles(&frame);
        let view_proj = scene.camera.view_projection(width, height);
        let inverse = view_proj.inverse();
        let mut checked = 0;
        for k in 0..4000 {
            // Half on random triangles (a tenth of those on a corner or an edge), half seen
            // through tile edges.
            let p = if k % 2 == 0 {
                let t = tris[((random_point(1.0).x + 0.5) * tris.len() as f64) as usize % tris.len()];
                let (mut u, mut v) = (random_point(1.0).y + 0.5, random_point(1.0).z + 0.5);
                if u + v > 1.0 {
                    (u, v) = (1.0 - u, 1.0 - v);
                }
                match k % 20 {
                    0 => t[0],
                    10 => t[1] + (t[2] - t[1]) * u,
                    _ => t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v,
                }
            } else {
                let t = grid.tile_px as f64;
                let px = (random_point(1.0).x + 0.5) * width as f64;
                let py = (random_point(1.0).y + 0.5) * height as f64;
                let (px, py) = if k % 4 == 1 { ((px / t).round() * t, py) } else { (px, (py / t).round() * t) };
                let ndc = DVec3::new(px / width as f64 * 2.0 - 1.0, 1.0 - py / height as f64 * 2.0, 0.0);
                let (a, b) = (inverse.project_point3(ndc), inverse.project_point3(ndc.with_z(1.0)));
                match nearest_hit(&tris, a, (b - a).normalize()) {
                    Some(p) => p,
                    None => continue,
                }
            };
            let clip = view_proj * p.extend(1.0);
            let in_view = clip.w > 0.0 && clip.x.abs() <= clip.w && clip.y.abs() <= clip.w && clip.z >= 0.0 && clip.z <= clip.w;
            if in_view {
                assert_listed(grid, &frame.plan().lights, p);
                checked += 1;
            }
        }
        proptest::prop_assert!(checked > 50, "only {checked} points checked");
    }
}

/// Runs the `shade` binary; returns its exit status, stdout and stderr.
fn shade_cli(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shade")).args(args).output().expect("shade runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// `shade info` says how the plan evaluates the lights (arrays, clusters and what culling
/// saves, the bound, each light's reach) and `render -v` logs the same report. The reach
/// of a light without a range is derived here from the rule of `plan/reach.rs`:
/// r = √(L ρ / ε), ε = E / (N · 255 · 12.92), N the lights without a range.
#[test]
fn shade_info_and_render_v_report_each_lights_reach() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/many_lights.toml");
    let (ok, out, err) = shade_cli(&["info", example]);
    assert!(ok, "{err}");
    assert!(out.contains("\n  lights: 1024 point, 0 spot, 0 directional (storage arrays)\n"), "{out}");
    // The driver's loop limit, where it has one (llvmpipe's).
    let limited = common::renderer().capabilities().loop_limit.is_some();
    let line = "\nloop limit:           65535 loop iterations per shader invocation (llvmpipe): frames whose fragments";
    assert_eq!(out.contains(line), limited, "{out}");
    assert!(out.contains("\n  light lists: clustered, 320x180 tiles of 4 px x 24 depth slices, "), "{out}");
    assert!(out.contains(" clusters hold geometry; a cluster lists "), "{out}");
    assert!(out.contains(" light-cluster evaluations, ") && out.contains(": it saves "), "{out}");
    // The first 16 one by one, the rest in one line.
    assert_eq!(out.matches("): reach 1.2000 (its range)\n").count(), 16);
    assert!(out.contains("\n  … and 1008 more point lights: reach 1.2000 to 1.2000\n"), "{out}");

    let dir = std::env::temp_dir().join(format!("shade_reach_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("reach.toml");
    let toml = r#"
        [output]
        width = 64
        height = 48
        light_error = 0.5
        [camera]
        eye = [0.0, 3.0, 4.0]
        [materials.m]
        diffuse = [0.8, 0.5, 0.5]
        specular = [0.1, 0.2, 0.3]
        [[lights]]
        kind = "point"
        position = [1.0, 1.0, 0.0]
        color = [1.0, 0.5, 0.2]
        intensity = 3.0
        [[lights]]
        kind = "point"
        position = [-1.0, 1.0, 0.0]
        intensity = 0.5
        [[lights]]
        kind = "point"
        position = [0.0, 1.0, 1.0]
        range = 2.5
        [[objects]]
        shape = "plane"
        material = "m"
        size = 4.0
    "#;
    std::fs::write(&path, toml).expect("scene written");
    let path = path.to_str().expect("utf-8 path");
    let (ok, out, err) = shade_cli(&["info", path]);
    assert!(ok, "{err}");
    // E = 0.5 steps, no tone map, exposure 0: ε = 0.5 / (255 · 12.92) = 1.518e-4 at any
    // point; ρ = max(R_d + R_s) = 0.9 (the red channel).
    let unlimited = "reach ∞ (unlimited; culled where the error bound allows)";
    assert!(out.contains(&format!("point light 0 at (1.000, 1.000, 0.000): {unlimited}")), "{out}");
    assert!(out.contains(&format!("point light 1 at (-1.000, 1.000, 0.000): {unlimited}")), "{out}");
    assert!(out.contains("point light 2 at (0.000, 1.000, 1.000): reach 2.5000 (its range)"), "{out}");
    assert!(
        out.contains("light error bound: 0.5 steps of the displayed image, 1.518e-4 in linear light at a point"),
        "{out}"
    );
    assert!(out.contains("largest R_d + R_s 0.900)"), "{out}");
    // Three lights over one object: per-object lists, all three reach the plane.
    assert!(out.contains("light lists: per object; an object lists 3.0 lights on average"), "{out}");

    let png = dir.join("reach.png");
    let (ok, _, err) = shade_cli(&["render", path, "-o", png.to_str().expect("utf-8"), "-v"]);
    assert!(ok, "{err}");
    assert!(
        err.contains("light lists: per object") && err.contains("light error bound: 0.5 steps of the displayed"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The WGSL cluster lookup the GPU runs (`cluster_cell`, `shaders/fragments/clusters.wgsl`),
/// in a compute pass over `points`: per point, its cell as the GPU reads it.
fn gpu_cells(frame: &Prepared, points: &[DVec3]) -> Vec<[u32; 4]> {
    use shade::gpu::layout::{CameraRaw, ClustersRaw};
    use wgpu::util::DeviceExt;
    let grid = frame.plan().clusters.as_ref().expect("clustered");
    let scene = frame.scene();
    let harness = "@group(0) @binding(0) var<uniform> camera: Camera;\n\
        @group(0) @binding(7) var<storage, read> points: array<vec4<f32>>;\n\
        @group(0) @binding(8) var<storage, read_write> found: array<vec4<u32>>;\n\
        @compute @workgroup_size(64)\n\
        fn lookup(@builtin(global_invocation_id) id: vec3<u32>) {\n\
            if id.x < arrayLength(&points) { found[id.x] = cluster_cell(points[id.x].xyz); }\n\
        }\n";
    let source = [shade::shader::library_source().as_str(), shade::shader::fragments::CLUSTERS, harness].join("\n");
    shade::shader::validate("cluster lookup", &source).expect("the lookup harness validates");
    let renderer = common::renderer();
    let device = &renderer.context().device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("cluster lookup"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("cluster lookup"),
        layout: None,
        module: &module,
        entry_point: Some("lookup"),
        compilation_options: Default::default(),
        cache: None,
    });
    let (w, h) = (scene.output.width, scene.output.height);
    let camera =
        CameraRaw::new(scene.camera.view_projection(w, h).as_mat4(), scene.camera.eye.as_vec3(), 0, glam::Vec3::ZERO);
    let buffer = |bytes: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents: bytes, usage })
    };
    let (uniform, storage) = (wgpu::BufferUsages::UNIFORM, wgpu::BufferUsages::STORAGE);
    let xs: Vec<[f32; 4]> = points.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32, 1.0]).collect();
    let size = (points.len() * 16) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: storage | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let buffers = [
        (0, buffer(bytemuck::bytes_of(&camera), uniform)),
        (4, buffer(bytemuck::bytes_of(&ClustersRaw::new(grid)), uniform)),
        (5, buffer(bytemuck::cast_slice(&grid.gpu_cells()), storage)),
        (7, buffer(bytemuck::cast_slice(&xs), storage)),
    ];
    let mut entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(b, buf)| wgpu::BindGroupEntry { binding: *b, resource: buf.as_entire_binding() })
        .collect();
    entries.push(wgpu::BindGroupEntry { binding: 8, resource: output.as_entire_binding() });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((points.len() as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
    renderer.context().queue.submit([encoder.finish()]);
    readback.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("readback maps"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("device alive");
    let bytes = readback.slice(..).get_mapped_range().expect("mapped").to_vec();
    bytemuck::pod_collect_to_vec(&bytes)
}

/// Random points where fragments are shaded: on random triangles (a tenth on corners and
/// edges) and seen through random pixels and tile edges; each with whether it was put on a
/// tile's edge.
fn shaded_points(frame: &Prepared, n: usize, seed: u64) -> Vec<(DVec3, bool)> {
    let mut rng = shade::random::Rng::new(seed);
    let tris = triangles(frame);
    let scene = frame.scene();
    let (w, h) = (scene.output.width as f64, scene.output.height as f64);
    let inverse = scene.camera.view_projection(scene.output.width, scene.output.height).inverse();
    let tile = frame.plan().clusters.as_ref().map_or(8.0, |g| g.tile_px as f64);
    let view_proj = scene.camera.view_projection(scene.output.width, scene.output.height);
    let in_view = |p: DVec3| {
        let c = view_proj * p.extend(1.0);
        c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w && c.z >= 0.0 && c.z <= c.w
    };
    let mut out = Vec::with_capacity(n);
    let mut k = 0usize;
    while out.len() < n {
        k += 1;
        if k % 2 == 0 {
            let t = tris[(rng.unit() * tris.len() as f64) as usize % tris.len()];
            let (mut u, mut v) = (rng.unit(), rng.unit());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let p = match k % 20 {
                0 => t[0],
                10 => t[1] + (t[2] - t[1]) * u,
                _ => t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v,
            };
            if in_view(p) {
                out.push((p, false));
            }
        } else {
            let (mut px, mut py) = (rng.unit() * w, rng.unit() * h);
            let edge = k % 4 == 1 || k % 8 == 3;
            if k % 4 == 1 {
                px = (px / tile).round() * tile;
            } else if k % 8 == 3 {
                py = (py / tile).round() * tile;
            }
            let ndc = DVec3::new(px / w * 2.0 - 1.0, 1.0 - py / h * 2.0, 0.0);
            let (a, b) = (inverse.project_point3(ndc), inverse.project_point3(ndc.with_z(1.0)));
            if let Some(p) = nearest_hit(&tris, a, (b - a).normalize()).filter(|&p| in_view(p)) {
                out.push((p, edge));
            }
        }
    }
    out
}

/// The GPU's own cluster lookup, run in a compute pass over 10⁵ shaded points of two scenes
/// (the bench floor under 1 024 ranged lights, and a ball under ranged points and spots seen
/// from an oblique camera), finds at each every light that reaches it (brute force), and the
/// cell the Rust twin finds on all but boundary points.
#[test]
fn the_gpu_cluster_lookup_finds_every_light_that_reaches_a_shaded_point() {
    let floor = shade::bench::lights::floor_scene(1024, 640, 360);
    let mut ball = Scene::new("ball", Camera::looking_at(DVec3::new(7.0, 5.0, -9.0), DVec3::ZERO));
    (ball.output.width, ball.output.height, ball.camera.fov_y_deg) = (500, 420, 70.0);
    let m = ball.add_material("m", Material::phong(DVec3::splat(0.5), DVec3::ZERO, 1.0));
    ball.objects.push(Object::new(Shape::Sphere { radius: 4.0, segments: 24, rings: 12 }, m, Transform::default()));
    let mut rng = shade::random::Rng::new(7);
    for k in 0..400 {
        let position = DVec3::new(rng.range(-6.0, 6.0), rng.range(-6.0, 6.0), rng.range(-6.0, 6.0));
        ball.lights.push(if k % 5 == 0 {
            let cutoff_deg = 5.0 + (k % 50) as f64;
            let (direction, range) = (-position + rng.direction(), Some(rng.range(1.0, 6.0)));
            let (exponent, inner_cutoff_deg, shadow) = (1.0, None, Default::default());
            Light::Spot {
                position,
                direction,
                cutoff_deg,
                exponent,
                color: DVec3::ONE,
                intensity: 1.0,
                range,
                inner_cutoff_deg,
                radius: 0.0,
                shadow,
            }
        } else {
            point(position, Some(rng.range(0.2, 3.0)), 1.0)
        });
    }
    let mut checked = 0;
    for (scene, seed) in [(floor, 1), (ball, 2)] {
        let frame = Prepared::new(&scene, &Default::default(), &Capabilities::CPU).expect("prepares");
        let grid = frame.plan().clusters.as_ref().expect("clustered");
        let sampled = shaded_points(&frame, 50_000, seed);
        let points: Vec<DVec3> = sampled.iter().map(|s| s.0).collect();
        let cells = gpu_cells(&frame, &points);
        let set = &frame.plan().lights;
        let (mut differ, mut reaching, mut interior) = (0, 0, 0);
        for ((p, edge), cell) in sampled.iter().zip(&cells) {
            let [offset, n_points, n_spots, _] = cell.map(|v| v as usize);
            let (listed_points, listed_spots) = (
                &grid.indices[offset..offset + n_points],
                &grid.indices[offset + n_points..offset + n_points + n_spots],
            );
            for (i, _) in set.points.iter().enumerate().filter(|(_, l)| l.position.distance(*p) < l.range) {
                assert!(
                    listed_points.contains(&(i as u32)),
                    "{}: point light {i} reaches {p} but the GPU's cluster {cell:?} does not list it",
                    scene.name
                );
                reaching += 1;
            }
            for (i, l) in set.spots.iter().enumerate() {
                let to = *p - l.position;
                if to.length() < l.range && to.normalize().dot(l.axis) > l.cos_cutoff {
                    assert!(
                        listed_spots.contains(&(i as u32)),
                        "{}: spot light {i} reaches {p} but is not listed",
                        scene.name
                    );
                    reaching += 1;
                }
            }
            if !edge {
                let rust = grid.cluster_of(*p).map(|c| grid.cells[c]);
                differ += usize::from(rust != Some(*cell) && !(rust.is_none() && cell[1] + cell[2] == 0));
                interior += 1;
            }
        }
        assert!(reaching > points.len(), "{}: only {reaching} reaching lights checked", scene.name);
        // Off the tiles' edges the f32 and f64 lookups agree but where a point sits within
        // rounding of a slice boundary.
        assert!(
            differ * 1000 < interior,
            "{}: the GPU and the Rust lookups differ on {differ} of {interior} points",
            scene.name
        );
        eprintln!(
            "{}: {} points, {reaching} reaching lights all listed; lookups differ on {differ}",
            scene.name,
            points.len()
        );
        checked += points.len();
    }
    assert!(checked >= 100_000);
}

/// Lists close to what reaches: on the bench floor under 1 024 ranged lights at 1280×720, and
/// on the 1 024-light example, a shaded pixel evaluates at most 1.5 times the lights that
/// reach its point — counted here by brute force at the floor points seen through every 8th
/// pixel (the ray meets the plane y = 0), and reported the same by `Prepared::list_stats`.
#[test]
fn cluster_lists_hold_little_more_than_what_reaches() {
    let scene = shade::bench::lights::floor_scene(1024, 1280, 720);
    let frame = Prepared::new(&scene, &Default::default(), &Capabilities::CPU).expect("prepares");
    let grid = frame.plan().clusters.as_ref().expect("clustered");
    let set = &frame.plan().lights;
    let inverse = scene.camera.view_projection(1280, 720).inverse();
    let half = shade::bench::lights::FLOOR / 2.0;
    let (mut listed, mut reaching, mut pixels) = (0usize, 0usize, 0usize);
    for y in (0..720).step_by(8) {
        for x in (0..1280).step_by(8) {
            let ndc = DVec3::new((x as f64 + 0.5) / 640.0 - 1.0, 1.0 - (y as f64 + 0.5) / 360.0, 0.0);
            let (a, b) = (inverse.project_point3(ndc), inverse.project_point3(ndc.with_z(1.0)));
            let t = a.y / (a.y - b.y);
            let p = a + (b - a) * t;
            if !(t > 0.0 && p.x.abs() < half && p.z.abs() < half) {
                continue;
            }
            pixels += 1;
            listed += grid.lights_at(p).0.len();
            reaching += set.points.iter().filter(|l| l.position.distance(p) < l.range).count();
        }
    }
    let ratio = listed as f64 / reaching as f64;
    eprintln!("bench floor: {pixels} pixels, {listed} listed, {reaching} reaching: {ratio:.3}x");
    assert!(pixels > 8_000 && ratio <= 1.5, "the floor's lists hold {ratio:.3}x what reaches ({pixels} pixels)");
    let stats = frame.list_stats(8).expect("lights are listed");
    assert!((stats.listed / stats.reaching - ratio).abs() < 0.02, "{stats:?} vs {ratio}");
    let example = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/many_lights.toml")).expect("loads");
    let frame = Prepared::new(&example, &Default::default(), &Capabilities::CPU).expect("prepares");
    let stats = frame.list_stats(8).expect("lights are listed");
    assert!(stats.listed <= 1.5 * stats.reaching, "many_lights.toml: {stats:?}");
}

/// Clusters hold geometry only where it is drawn: on the bench floor (a 30 × 30 plane seen at
/// an angle: a trapezoid on screen) at 320 × 180, every tile holding a point of the floor's
/// projected quad is occupied, and every occupied tile lies within 1.5 px of it (the
/// occupancy's bound widens the footprint by a pixel and the tile by 1/16 px). The quad is
/// the floor's corners through the camera's matrix; points are sampled every ¼ px.
#[test]
fn clusters_are_occupied_only_within_a_pixel_of_the_drawn_floor() {
    let (w, h) = (320u32, 180u32);
    let scene = shade::bench::lights::floor_scene(1024, w, h);
    let grid = plan(&scene).clusters.expect("clustered");
    let view_proj = scene.camera.view_projection(w, h);
    let half = shade::bench::lights::FLOOR / 2.0;
    let quad = [(-half, -half), (half, -half), (half, half), (-half, half)].map(|(x, z)| {
        let ndc = view_proj.project_point3(DVec3::new(x, 0.0, z));
        ((ndc.x * 0.5 + 0.5) * w as f64, (0.5 - ndc.y * 0.5) * h as f64)
    });
    // Convex: inside where every edge's cross product has the sign of the quad's turn.
    let cross = |k: usize, (x, y): (f64, f64)| {
        let ((ax, ay), (bx, by)) = (quad[k], quad[(k + 1) % 4]);
        (bx - ax) * (y - ay) - (by - ay) * (x - ax)
    };
    let turn = cross(0, quad[2]).signum();
    let inside = |p: (f64, f64)| (0..4).all(|k| cross(k, p) * turn >= 0.0);
    let t = grid.tile_px as f64;
    let near = |(tx, ty): (u32, u32), r: f64| {
        let steps = ((t + 2.0 * r) / 0.25) as u32;
        let at = |i: u32, base: u32| base as f64 * t - r + i as f64 * 0.25;
        (0..=steps).any(|i| (0..=steps).any(|j| inside((at(i, tx), at(j, ty)))))
    };
    let (mut occupied, mut drawn) = (0, 0);
    for ty in 0..grid.tiles.1 {
        for tx in 0..grid.tiles.0 {
            let held = grid.tile_cells[(ty * grid.tiles.0 + tx) as usize][1] != 0;
            let on = near((tx, ty), 0.0);
            assert!(held || !on, "tile ({tx}, {ty}) holds floor but no cluster");
            assert!(!held || near((tx, ty), 1.5), "tile ({tx}, {ty}) is occupied, more than 1.5 px from the floor");
            occupied += held as u32;
            drawn += on as u32;
        }
    }
    let tiles = grid.tiles.0 * grid.tiles.1;
    eprintln!("{occupied} of {tiles} tiles occupied, {drawn} hold floor");
    assert!(drawn > tiles / 2 && drawn < tiles, "the floor covers part of the frame: {drawn} of {tiles}");
}

/// Under an error bound a cluster lists little more than a shaded point needs: on a 600 × 600
/// floor under 1 024 dim lights without a range (E = 1), the point's own greedy accounting —
/// drop its weakest lights, by their bound `ρ L / d²` at the point, while they sum to at most
/// ε — keeps `need` lights; its cluster lists at most 1.5 times that, on average over the
/// floor points seen through every 8th pixel.
#[test]
fn error_bounded_lists_hold_close_to_the_per_point_need() {
    let mut scene = lights_over_floor(32, 600.0, 3.0, 0.05, None, 640, 360);
    scene.output.light_error = 1.0;
    let frame = Prepared::new(&scene, &Default::default(), &Capabilities::CPU).expect("prepares");
    let grid = frame.plan().clusters.as_ref().expect("clustered");
    let set = &frame.plan().lights;
    let epsilon = 1.0 / (255.0 * 12.92);
    let rho = 1.0; // the floor's R_d + R_s = 0.7 + 0.3 (lights_over_floor's material)
    let inverse = scene.camera.view_projection(640, 360).inverse();
    let (mut listed, mut need, mut points) = (0usize, 0usize, 0usize);
    for y in (0..360).step_by(8) {
        for x in (0..640).step_by(8) {
            let ndc = DVec3::new((x as f64 + 0.5) / 320.0 - 1.0, 1.0 - (y as f64 + 0.5) / 180.0, 0.0);
            let (a, b) = (inverse.project_point3(ndc), inverse.project_point3(ndc.with_z(1.0)));
            let t = a.y / (a.y - b.y);
            let p = a + (b - a) * t;
            if !(t > 0.0 && p.x.abs() < 300.0 && p.z.abs() < 300.0) {
                continue;
            }
            let mut w: Vec<f64> =
                set.points.iter().map(|l| rho * l.radiance.max_element() / l.position.distance_squared(p)).collect();
            w.sort_by(f64::total_cmp);
            let (mut sum, mut dropped) = (0.0, 0);
            while dropped < w.len() && sum + w[dropped] <= epsilon {
                sum += w[dropped];
                dropped += 1;
            }
            need += w.len() - dropped;
            listed += grid.lights_at(p).0.len();
            points += 1;
        }
    }
    let ratio = listed as f64 / need as f64;
    eprintln!(
        "600 x 600 floor, 1024 dim lights, E = 1: {points} points; listed {:.1}, needed {:.1} on average: {ratio:.3}x",
        listed as f64 / points as f64,
        need as f64 / points as f64
    );
    assert!(points > 1000 && need > points, "{points} points, {need} needed");
    assert!(ratio <= 1.5, "clusters list {ratio:.3}x what the points need");
}

/// The grid's last depth slice: a floor cut by the far plane, so that fragments reach the far
/// end of the grid's depths ([0.5, 8]: the floor's bounds pass both planes), and among the
/// 100 ranged lights one of range 0.6 at view depth 7.8 on the view axis, just above the
/// floor. Its depths [7.2, 8.4] start past the last slice's start 8 · (0.5 / 8)^(1/24) =
/// 7.127, so only the last slice lists it, and the fragments it lights (depths 7.2 to 8) are
/// lit only if they read that slice: clustered = every light, bit for bit.
#[test]
fn the_last_depth_slice_lists_its_own_lights() {
    let mut scene = floor_with_lights(10, 12.0, Some(1.5), 240, 160);
    let (eye, target) = (DVec3::new(0.0, 1.0, 6.0), DVec3::new(0.0, 0.0, -2.0));
    scene.camera = Camera { near: 0.5, far: 8.0, ..Camera::looking_at(eye, target) };
    let forward = (target - eye).normalize();
    let light = eye + forward * 7.8;
    scene.lights.push(point(light, Some(0.6), 4.0));
    let p = plan(&scene);
    let grid = p.clusters.as_ref().expect("101 ranged lights over one floor are clustered");
    assert_eq!((grid.near, grid.far, grid.slices), (0.5, 8.0, 24));
    let last_start = 8.0 * (0.5f64 / 8.0).powf(1.0 / 24.0);
    assert!((last_start - 7.127).abs() < 1e-3, "{last_start}");
    // On the floor below the light (depth ≈ 7.8): the last slice lists it, the one before
    // (the same tile, just nearer than its start) does not.
    let index = 100u32;
    let below = DVec3::new(light.x, 0.0, light.z);
    let nearer = eye + (below - eye) * ((last_start - 0.05) / (below - eye).dot(forward));
    assert_eq!(grid.slice_of((below - eye).dot(forward)), 23);
    assert!(grid.lights_at(below).0.contains(&index), "the last slice lists the light");
    assert_eq!(grid.slice_of((nearer - eye).dot(forward)), 22);
    assert!(!grid.lights_at(nearer).0.contains(&index), "the slice before does not");
    let clustered = render(&scene, PlanOptions::default());
    let every = render(&scene, every_light());
    assert!(clustered.pixels == every.pixels, "clustered vs every light");
}

/// The error bound's drop rule worked by hand: the weakest go first while their sum stays at
/// or under ε, weights tied with the threshold stay, lights inside the region (∞) always stay,
/// lights that deliver nothing (0) always go, and every finite light goes where all of them
/// sum under ε.
#[test]
fn the_drop_threshold_drops_the_weakest_within_epsilon() {
    use shade::plan::reach::drop_threshold;
    let inf = f64::INFINITY;
    // 0.1 + 0.2 = 0.3 ≤ 0.35, + 0.3 = 0.6 > 0.35: lights of 0.3 and more stay.
    assert_eq!(drop_threshold(&[0.3, inf, 0.1, 0.4, 0.2], 0.35), 0.3);
    // Exactly ε (sums exact in binary): 1/8 + 1/4 + 3/8 = 3/4 goes, 1/2 stays.
    assert_eq!(drop_threshold(&[0.5, 0.125, 0.375, 0.25], 0.75), 0.5);
    // Ties: two of three 0.2s would fit, but a threshold cannot split them: all three stay.
    assert_eq!(drop_threshold(&[0.2, 0.2, 0.2], 0.45), 0.2);
    // Zeros go for free, even at ε = 0; the first positive weight stays.
    assert_eq!(drop_threshold(&[0.0, 0.0, 1e-9], 0.0), 1e-9);
    // Everything finite fits: the threshold is ∞ (only ∞ stays, as w ≥ ∞).
    assert_eq!(drop_threshold(&[1.0, 2.0, inf], 3.5), inf);
    // Across binary exponents and within one: 2⁻³⁰ · (1, 1.5) and 2⁻¹⁰ · (1, 1.9).
    let w = [2f64.powi(-10) * 1.9, 2f64.powi(-30), 2f64.powi(-10), 2f64.powi(-30) * 1.5];
    assert_eq!(drop_threshold(&w, 2f64.powi(-30) * 2.5 + 2f64.powi(-10)), 2f64.powi(-10) * 1.9);
}

/// Two 100 000-light scenes render on the GPU and agree with the CPU rasteriser: the bench
/// floor under 99 856 lights at the lights per pixel of its 1 024 (range √(1024 / 99 856) =
/// 0.101, so N π r² is the same), and the twin of Bevy's `many_lights` (100 000 lights of
/// range 0.3 just inside a sphere of radius 50, seen from its centre). At 64 pixels on an
/// 8 × 8 grid the surface point seen (ray against the triangles drawn) lists every light
/// whose range holds it (brute force over all 100 000), and the frame is lit in pools.
#[test]
fn a_hundred_thousand_lights_render_and_agree_with_the_cpu_rasteriser() {
    use shade::scene::generate::{light_sphere, lit_floor};
    let mut renderer = common::renderer();
    let floor = lit_floor(100_000, (1024.0f64 / 99_856.0).sqrt(), 1280, 720);
    for (name, scene, least_lit) in
        [("lit_floor_100k", floor, 100_000), ("light_sphere", light_sphere(100_000, 1), 100_000)]
    {
        let frame = renderer.prepare(&scene, &Default::default()).expect("prepares");
        let plan = frame.plan();
        assert!(plan.features.storage_lights && plan.features.clustered, "{name}: {}", plan.features);
        assert!(plan.lights.points.len() >= 99_856, "{name}");
        let grid = plan.clusters.as_ref().expect("clustered");
        let (w, h) = (scene.output.width as f64, scene.output.height as f64);
        let inverse = scene.camera.view_projection(scene.output.width, scene.output.height).inverse();
        let tris = triangles(&frame);
        let mut seen = 0;
        for k in 0..64 {
            let (px, py) = (((k % 8) as f64 + 0.37) * w / 8.0, ((k / 8) as f64 + 0.61) * h / 8.0);
            let ndc = DVec3::new(px / w * 2.0 - 1.0, 1.0 - py / h * 2.0, 0.0);
            let (a, b) = (inverse.project_point3(ndc), inverse.project_point3(ndc.with_z(1.0)));
            if let Some(p) = nearest_hit(&tris, a, (b - a).normalize()) {
                assert_listed(grid, &plan.lights, p);
                seen += 1;
            }
        }
        assert!(seen >= 30, "{name}: only {seen} of 64 sample rays see a surface");
        let gpu = renderer.draw(&frame, &Default::default()).expect("draws").frame;
        assert_eq!(gpu.non_finite_counts(), (0, 0), "{name}");
        let lit = gpu.pixels.iter().filter(|p| p[0].max(p[1]).max(p[2]) > 0.05).count();
        assert!(lit > least_lit, "{name}: only {lit} lit pixels");
        let reference = common::Reference::new(&renderer, &scene, Precision::F64);
        let stats = reference.assert_within(name, &gpu, None);
        println!("{name}: {} lights, GPU vs CPU: {stats}", plan.lights.points.len());
    }
}

/// The tiled (2-D) Forward+ baseline of `shade bench lights` draws the clustered frame bit
/// for bit: its one slice per tile lists a superset of the clusters' lights, in the same
/// ascending order, and a light past its range adds exactly 0 (its window is 0 there).
#[test]
fn the_tiled_forward_plus_baseline_draws_the_clustered_frame() {
    let scene = shade::bench::lights::floor_scene(1024, 320, 180);
    let tiled = PlanOptions { depth_slices: false, ..Default::default() };
    let plan_of = |options: PlanOptions| {
        let frame = Prepared::new(&scene, &options.into(), &Capabilities::CPU).expect("prepares");
        frame.plan().clusters.clone().expect("clustered")
    };
    let (sliced, flat) = (plan_of(PlanOptions::default()), plan_of(tiled));
    assert_eq!((sliced.slices, flat.slices), (24, 1));
    // On the floor, each point's cluster lists a subset of its tile's lights, and fewer overall.
    let (mut in_slices, mut in_tiles) = (0, 0);
    for i in 0..57 {
        for j in 0..57 {
            let p = DVec3::new(-14.0 + 0.5 * i as f64, 0.0, -14.0 + 0.5 * j as f64);
            let (a, b) = (sliced.lights_at(p).0, flat.lights_at(p).0);
            assert!(a.iter().all(|l| b.contains(l)), "at {p}: {a:?} not within {b:?}");
            (in_slices, in_tiles) = (in_slices + a.len(), in_tiles + b.len());
        }
    }
    assert!(in_tiles > in_slices, "{in_tiles} vs {in_slices}");
    assert!(render(&scene, tiled).pixels == render(&scene, PlanOptions::default()).pixels);
}
