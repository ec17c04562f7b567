//! Rendering to an error budget (`max_error`): the statistic against a hand-computed value,
//! the planner's choices monotone in `E`, `E` met on a fixed seeded set on the GPU and the CPU
//! rasteriser, and the hard cases (α = 10⁶, one pixel wide, filling the screen, E = 0.01).

use shade_test_common as common;
#[path = "common/truth.rs"]
#[allow(dead_code)]
mod truth;

use glam::DVec3;
use shade::bench::budget::{self as bench, Truth, random_scene};
use shade::budget::{Budget, Capabilities, CostModel, plan};
use shade::lighting::f64::Material;
use shade::prepare::Prepared;
use shade::reference::{Precision, rasterize};
use shade::scene::{Camera, Light, Object, Scene, Shading, Shape, Transform};
use shade::{Frame, Renderer};

/// A scene prepared to a budget: the plan, and the scene as drawn.
struct Planned {
    budget: Budget,
    scene: Scene,
}

impl std::ops::Deref for Planned {
    type Target = Budget;

    fn deref(&self) -> &Budget {
        &self.budget
    }
}

/// `scene` prepared to the budget `e` (on the CPU's capabilities: f32).
fn planned(scene: &Scene, e: f64) -> Planned {
    let mut budgeted = scene.clone();
    budgeted.output.max_error = e;
    let frame = Prepared::new(&budgeted, &Default::default(), &Capabilities::default()).expect("prepares");
    Planned { budget: frame.budget().expect("a budget").clone(), scene: frame.scene().clone() }
}

/// One glossy sphere of shininess `alpha`, `radius` units at the origin, under a point light.
fn sphere_scene(alpha: f64, radius: f64, eye: DVec3) -> Scene {
    let mut scene = Scene::new("sphere", Camera::looking_at(eye, DVec3::ZERO));
    (scene.output.width, scene.output.height) = (160, 120);
    let m = scene.add_material("m", Material::phong(DVec3::new(0.7, 0.3, 0.2), DVec3::splat(0.8), alpha));
    let shape = Shape::Sphere { radius, segments: 64, rings: 32 };
    scene.objects.push(Object::new(shape, m, Transform::default()));
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.03), intensity: 1.0 });
    let position = DVec3::new(2.0, 2.5, 3.0);
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position,
        color: DVec3::ONE,
        intensity: 15.0,
        range: None,
    });
    scene
}

#[test]
fn the_statistic_is_the_p99_of_the_largest_channels_unquantised_step() {
    // A 5×5 covered frame: the truth 0.5 everywhere; the frame 0.51 in one channel of one pixel.
    let truth = Frame { width: 5, height: 5, pixels: vec![[0.5, 0.5, 0.5, 1.0]; 25] };
    let mut frame = truth.clone();
    frame.pixels[12][1] = 0.51;
    // sRGB: 1.055 c^(1/2.4) − 0.055 (IEC 61966-2-1), in steps of 1/255; 25 pixels: the p99 is the largest.
    let expected = 255.0 * 1.055 * (0.51f64.powf(1.0 / 2.4) - 0.5f64.powf(1.0 / 2.4));
    let e = shade::compare::budget_error(&frame, &truth, &[0; 25]);
    assert_eq!(e.pixels, 25);
    assert!((e.p99 - expected).abs() < 1e-4 && (e.max - expected).abs() < 1e-4, "{e:?}, expected {expected}");
    assert!((e.mean - expected / 25.0).abs() < 1e-5, "{e:?}");
    // An occlusion edge (two objects' ids) is left out with its neighbours.
    let mut ids = vec![0; 25];
    ids[13] = 1;
    let e = shade::compare::budget_error(&frame, &truth, &ids);
    assert_eq!(e.p99, 0.0, "the pixel beside the edge is out: {e:?}");
}

#[test]
fn without_a_budget_the_scene_is_drawn_as_written() {
    let scene = Scene::default_scene();
    assert_eq!(scene.output.max_error, 0.0);
    assert!(plan(&scene, &scene.light_set(), &CostModel::default(), Capabilities::default()).is_none());
}

#[test]
fn a_smaller_budget_never_picks_a_cheaper_configuration() {
    let budgets = [8.0, 4.0, 2.0, 1.0, 0.5, 0.25, 0.1, 0.03];
    for seed in 0..12 {
        let scene = random_scene(seed, 320, 240);
        let plans: Vec<Budget> = budgets.iter().map(|&e| planned(&scene, e).budget).collect();
        for pair in plans.windows(2) {
            let (looser, tighter) = (&pair[0], &pair[1]);
            for (a, b) in looser.objects.iter().zip(&tighter.objects) {
                assert!(
                    b.cost_ms >= a.cost_ms,
                    "seed {seed} object {}: E {} chose {:?} at {} ms, E {} chose {:?} at {} ms",
                    a.index,
                    looser.max_error,
                    a.config,
                    a.cost_ms,
                    tighter.max_error,
                    b.config,
                    b.cost_ms
                );
            }
            for (a, b) in looser.shadows.iter().zip(&tighter.shadows) {
                assert!(b.resolution >= a.resolution, "seed {seed}: shadow map {a:?} then {b:?}");
            }
        }
    }
}

/// What a driver's rasteriser may add to the GPU's error: 0 on lavapipe, which snaps as the CPU
/// rasteriser does; elsewhere one step — Vulkan lets a vertex snap to 1/32 pixel
/// (`subPixelPrecisionBits` ≥ 4), which moves a pixel's sample over the surface and its value by
/// its gradient / 32, under a step where neighbours differ by less than 32 steps (the CPU
/// rasteriser, lavapipe's mirror, is held to E itself).
fn driver_allowance(renderer: &Renderer) -> f64 {
    if common::mirrors_cpu_raster(renderer) { 0.0 } else { 1.0 }
}

/// The budget's error of `frame` (the planned scene's) against the ray-caster.
fn error_of(scene: &Scene, frame: &Frame) -> f64 {
    Truth::of(scene).error(frame).p99
}

#[test]
fn the_budget_is_met_on_a_seeded_set_on_the_gpu_and_the_cpu_rasteriser() {
    let mut renderer: Renderer = common::renderer();
    let allowance = driver_allowance(&renderer);
    let mut report = Vec::new();
    let mut checked = 0;
    for seed in [3, 7, 11, 21] {
        let scene = random_scene(seed, 200, 150);
        for e in [1.0, 4.0] {
            let budget = planned(&scene, e);
            let request = shade::plan::PlanOptions { half: budget.half, ..Default::default() }.into();
            let gpu = renderer.render_with(&budget.scene, &request, &Default::default()).expect("renders").frame;
            let cpu = rasterize(&budget.scene, Precision::F64).expect("prepares");
            let (g, c) = (error_of(&budget.scene, &gpu), error_of(&budget.scene, &cpu));
            report.push(format!("seed {seed} E {e}: GPU p99 {g:.3}, CPU p99 {c:.3}"));
            checked += 1;
            assert!(g <= e + allowance && c <= e, "{}\n{}", report.join("\n"), budget.report().join("\n"));
        }
    }
    assert_eq!(checked, 8);
}

#[test]
fn a_mirror_like_sphere_is_ray_cast_and_meets_the_budget() {
    // α = 10⁶: the highlight is 10⁻³ rad wide; no tessellation up to 1024 segments resolves it.
    let scene = sphere_scene(1e6, 1.0, DVec3::new(0.0, 0.4, 3.4));
    let budget = planned(&scene, 1.0);
    assert_eq!(budget.objects[0].config.shading, Shading::Raycast, "{:?}", budget.report());
    let mut renderer = common::renderer();
    let frame = renderer.render(&budget.scene).expect("renders");
    let e = error_of(&budget.scene, &frame);
    assert!(
        e <= 1.0 + driver_allowance(&renderer) && frame.pixels.iter().all(|p| p.iter().all(|c| c.is_finite())),
        "p99 {e}"
    );
}

#[test]
fn a_mirror_like_torus_gets_the_most_accurate_settings_and_a_note() {
    let mut scene = sphere_scene(1e6, 1.0, DVec3::new(0.0, 2.0, 3.5));
    scene.objects[0].shape = Shape::Torus { major: 1.0, minor: 0.4, segments: 64, rings: 32 };
    let budget = planned(&scene, 0.01);
    let torus = &budget.objects[0];
    // The finest mesh, smooth-shaded: at α = 10⁶ the highlight is 1/√α = 10⁻³ rad, under a pixel
    // and within the pixels the promise leaves out, so Gouraud and Phong differ only off it.
    assert_eq!(torus.config.segments, 1024, "{:?}", budget.report());
    assert_ne!(torus.config.shading, Shading::Flat, "{:?}", budget.report());
    assert_eq!(torus.note.as_deref(), Some("cannot meet its share: the most accurate settings"));
    assert!(
        budget.notes.iter().any(|n| n.starts_with("object 0 (torus): even its most accurate settings predict")),
        "{:?}",
        budget.notes
    );
    assert!(budget.report().iter().any(|l| l.starts_with("note: object 0 (torus)")));
}

#[test]
fn e_of_a_hundredth_takes_the_most_accurate_settings_and_says_so() {
    let scene = random_scene(5, 320, 240);
    let budget = planned(&scene, 0.01);
    for o in &budget.objects {
        match o.kind {
            // Ray-casting and exact normals sit at the floor (0.02 steps): over 0.01, said.
            "sphere" => assert_eq!(o.config.shading, Shading::Raycast),
            "torus" => assert_eq!((o.config.segments, o.config.shading), (1024, Shading::Phong)),
            _ => {}
        }
        let predicted = o.predicted.expect("modelled");
        assert!(predicted > 0.01 && o.note.is_some(), "{o:?}");
    }
    assert_eq!(budget.notes.len(), budget.objects.len(), "one note per object: {:?}", budget.notes);
}

#[test]
fn an_object_one_pixel_wide_takes_the_cheapest_settings() {
    // A sphere of radius 0.01 at distance 10 is ~0.1 px: it has no interior pixel to miss E on.
    let mut scene = sphere_scene(50.0, 1.0, DVec3::new(0.0, 0.0, 10.0));
    let m = scene.objects[0].material;
    let t = Transform { translate: DVec3::new(1.0, 0.0, 0.0), ..Default::default() };
    scene.objects.push(Object::new(Shape::Sphere { radius: 0.01, segments: 64, rings: 32 }, m, t));
    let budget = planned(&scene, 0.5);
    let tiny = &budget.objects[1];
    assert!(tiny.radius_px < 1.0, "{tiny:?}");
    assert!(tiny.note.as_deref().is_some_and(|n| n.ends_with("no interior pixel, the cheapest settings")), "{tiny:?}");
    let cheapest = budget.objects[1].cost_ms;
    assert!(planned(&scene, 4.0).objects[1].cost_ms == cheapest);
    let mut renderer = common::renderer();
    let frame = renderer.render(&budget.scene).expect("renders");
    let e = error_of(&budget.scene, &frame);
    assert!(e <= 0.5 + driver_allowance(&renderer), "p99 {e}: {:?}", budget.report());
}

#[test]
fn an_object_filling_the_screen_is_planned_and_meets_the_budget() {
    // The eye 1.3 radii from the centre of a radius-1 sphere: it spans asin(1/1.3) = 50° around
    // the view axis, more than the frame's 22.5° half-height and 29° half-width.
    let scene = sphere_scene(30.0, 1.0, DVec3::new(0.0, 0.0, 1.3));
    let budget = planned(&scene, 2.0);
    // Projected radius f/√(1.3² − 1) with f = 60/tan 22.5° = 144.9 px: 174 px, past the corners (100 px).
    let expected = 60.0 / 22.5f64.to_radians().tan() / (1.3f64 * 1.3 - 1.0).sqrt();
    assert!((budget.objects[0].radius_px - expected).abs() < 1e-6 && expected > 100.0, "{:?}", budget.objects[0]);
    let mut renderer = common::renderer();
    let frame = renderer.render(&budget.scene).expect("renders");
    let covered = frame.pixels.iter().filter(|p| p[3] == 1.0).count();
    assert_eq!(covered, frame.pixels.len(), "the sphere fills the frame");
    let e = error_of(&budget.scene, &frame);
    assert!(e <= 2.0 + driver_allowance(&renderer), "p99 {e}: {:?}", budget.report());
    // The camera inside the sphere: the projected size is unbounded; the ray-cast proxy cannot
    // draw a sphere from within (its rays start inside), so it is a mesh, and the plan holds.
    let inside = planned(&sphere_scene(30.0, 1.0, DVec3::new(0.0, 0.0, 0.5)), 2.0);
    let object = &inside.objects[0];
    assert!(object.radius_px.is_infinite() && object.config.shading != Shading::Raycast, "{:?}", inside.report());
    let frame = renderer.render(&inside.scene).expect("renders");
    let truth = shade::reference::raycast(&inside.scene);
    for (what, f) in [("the mesh", &frame), ("the truth", &truth)] {
        assert_eq!(f.pixels.iter().filter(|p| p[3] == 1.0).count(), f.pixels.len(), "{what} covers the frame");
    }
    let e = error_of(&inside.scene, &frame);
    assert!(e <= 2.0 + driver_allowance(&renderer), "inside: p99 {e}: {:?}", inside.report());
}

#[test]
fn a_small_far_sphere_needs_no_more_than_a_large_near_one() {
    let near = planned(&sphere_scene(200.0, 1.0, DVec3::new(0.0, 0.0, 2.5)), 1.0);
    let far = planned(&sphere_scene(200.0, 1.0, DVec3::new(0.0, 0.0, 25.0)), 1.0);
    let (n, f) = (&near.objects[0], &far.objects[0]);
    assert!(n.radius_px > 5.0 * f.radius_px, "{n:?} {f:?}");
    assert!(f.config.segments <= n.config.segments || n.config.shading == Shading::Raycast, "{n:?} {f:?}");
    assert!(f.predicted.unwrap_or(0.0) <= 1.0 && n.predicted.unwrap_or(0.0) <= 1.0);
}

/// Runs `shade`; returns whether it succeeded, its stdout and its stderr.
fn shade(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shade")).args(args).output().expect("shade runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn info_and_render_print_the_plan_and_refuse_a_negative_budget() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/shapes.toml");
    let (ok, out, err) = shade(&["info", scene, "--max-error", "1"]);
    assert!(ok, "{err}");
    assert!(out.contains("  budget: E = 1 steps (p99 of the covered interior pixels against the ray-caster)"), "{out}");
    let loaded = Scene::load(std::path::Path::new(scene)).expect("loads");
    for i in 0..loaded.objects.len() {
        assert!(out.contains(&format!("  object {i} ")), "object {i} missing:\n{out}");
    }
    let png = std::env::temp_dir().join(format!("shade_budget_{}.png", std::process::id()));
    let (ok, _, err) = shade(&["render", scene, "--max-error", "2", "-v", "-o", png.to_str().expect("utf-8")]);
    assert!(ok && err.contains("budget: E = 2 steps") && png.exists(), "{err}");
    let _ = std::fs::remove_file(&png);
    let (ok, _, err) = shade(&["render", "--max-error=-1", "-o", "never.png"]);
    assert!(!ok);
    assert_eq!(err.trim(), "error: <default>: output.max_error: -1 is out of range [0, ∞)");
}

#[test]
fn max_error_round_trips_through_a_scene_file_and_set() {
    let mut scene = Scene::default_scene();
    shade::scene::edit::set(&mut scene, "output.max_error", "0.5").expect("settable");
    assert_eq!(scene.output.max_error, 0.5);
    let text = shade::scene::edit::to_toml(&scene).expect("saves");
    assert!(text.contains("max_error = 0.5"), "{text}");
    let back = Scene::from_toml_str(&text, "saved.toml", "saved").expect("loads back");
    assert_eq!(back.output.max_error, 0.5);
}

#[test]
fn a_cost_model_file_round_trips_changes_the_plan_and_names_what_is_wrong() {
    let dir = std::env::temp_dir().join(format!("shade_cost_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = |name: &str| dir.join(name).to_str().expect("utf-8").to_owned();
    // Round trip: every field written, read back equal; a missing field keeps the default.
    let mut model = CostModel { raycast_ms_per_list: 50.0, ..CostModel::default() };
    std::fs::write(path("full.toml"), model.to_toml()).expect("writes");
    assert_eq!(CostModel::load(path("full.toml")).expect("loads"), model);
    std::fs::write(path("one.toml"), "raycast_factor = 1e6\n").expect("writes");
    model = CostModel { raycast_factor: 1e6, ..CostModel::default() };
    assert_eq!(CostModel::load(path("one.toml")).expect("loads"), model);
    // The default scene's sphere is ray-cast under lavapipe's model; a ray-cast fragment a
    // million times dearer makes it a mesh.
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/default.toml");
    let sphere = |out: &str| out.lines().find(|l| l.starts_with("  object 0 sphere")).unwrap_or_default().to_owned();
    let (ok, out, err) = shade(&["info", scene, "--max-error", "1"]);
    assert!(ok && sphere(&out).contains("): ray-cast"), "{out}{err}");
    let (ok, out, err) = shade(&["info", scene, "--max-error", "1", "--cost-model", &path("one.toml")]);
    assert!(ok && sphere(&out).contains(" segments, "), "{out}{err}");
    // What is wrong, one line each: the file, the field, the value.
    std::fs::write(path("bad.toml"), "ms_per_mpx = -2.0\nhalf_factor = 0.0\n").expect("writes");
    let (ok, _, err) = shade(&["info", "--cost-model", &path("bad.toml")]);
    assert!(!ok);
    let bad = path("bad.toml");
    assert_eq!(
        err.trim(),
        format!(
            "error: {bad}: ms_per_mpx: -2 is out of range [0, ∞)\nerror: {bad}: half_factor: 0 is out of range (0, ∞)"
        )
    );
    std::fs::write(path("typo.toml"), "ms_per_ktris = 0.1\n").expect("writes");
    let (ok, _, err) = shade(&["render", "--cost-model", &path("typo.toml"), "-o", "never.png"]);
    let typo = path("typo.toml");
    assert!(!ok);
    assert!(err.trim().starts_with(&format!("error: {typo}:1:1: ms_per_ktris: unknown field `ms_per_ktris`")), "{err}");
    assert!(err.trim().ends_with("(did you mean `ms_per_ktri`?)") && err.trim().lines().count() == 1, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A row of the proof with the given times (`optimum`, `grid`: `None`, none meets E).
fn proof_row(scene: &str, e: f64, (ms, met): (f64, bool), optimum: Option<f64>, grid: Option<f64>) -> bench::Row {
    let error =
        shade::compare::BudgetError { pixels: 100, p99: if met { e / 2.0 } else { 2.0 * e }, max: 0.0, mean: 0.0 };
    let opponent = |ms: f64| bench::Opponent { label: "x".into(), ms };
    let defaults = bench::Defaults { msaa: 4, ms: 6.0, ms_at_planner_msaa: 2.0, p99: 0.5 };
    bench::Row {
        scene: scene.into(),
        family: bench::Family::HandWritten,
        max_error: e,
        error,
        met,
        ms,
        optimum: optimum.map(opponent),
        grid: grid.map(opponent),
        defaults,
        notes: Vec::new(),
        raycaster: None,
    }
}

#[test]
fn bench_budget_json_prints_the_summary_overall_and_per_e() {
    let rows = vec![
        proof_row("a", 1.0, (3.0, true), Some(2.0), Some(3.0)),
        proof_row("b", 1.0, (1.0, false), Some(1.0), Some(0.5)),
        proof_row("a", 2.0, (2.0, true), None, Some(4.0)),
    ];
    let proof = bench::proof(rows, "the judge", vec!["c".into()]);
    let json: serde_json::Value = serde_json::to_value(&proof).expect("serialises");
    assert_eq!(json["judge"], "the judge");
    assert_eq!(json["unjudged"], serde_json::json!(["c"]));
    let report = bench::report(&proof);
    assert!(report.contains("from the truth of the judge,"), "{report}");
    assert!(report.contains("left out (the judge does not model them): c"), "{report}");
    let close = |v: &serde_json::Value, x: f64| (v.as_f64().expect("a number") - x).abs() < 1e-12;
    // Overall: 2 of 3 met; to the optimum 3/2 and 1/1 (mean 1.25, upper median 1.5); to the
    // grid 1, 2 and 0.5 (mean 7/6).
    let all = &json["overall"];
    assert!(close(&all["met"], 2.0 / 3.0), "{all}");
    assert!(close(&all["ratio_to_optimum_mean"], 1.25) && close(&all["ratio_to_optimum_median"], 1.5), "{all}");
    assert!(close(&all["ratio_to_grid_mean"], 7.0 / 6.0), "{all}");
    let per_e = json["per_e"].as_array().expect("per_e");
    assert_eq!(per_e.len(), 2);
    assert!(close(&per_e[0]["max_error"], 1.0) && close(&per_e[0]["met"], 0.5), "{}", per_e[0]);
    assert!(close(&per_e[0]["ratio_to_grid_mean"], 1.5), "{}", per_e[0]);
    // Faster than the defaults (6 ms at MSAA 4, 2 at MSAA 1, p99 0.5 ≤ E): 3 ms and 1 ms beat 6; only 1 ms beats 2.
    assert_eq!(per_e[0]["faster_than_defaults"], 2);
    assert_eq!(per_e[0]["faster_than_defaults_at_msaa_1"], 1);
    // E = 2 has no optimum: null, not 0.
    assert!(close(&per_e[1]["met"], 1.0) && per_e[1]["ratio_to_optimum_mean"].is_null(), "{}", per_e[1]);
    assert!(close(&per_e[1]["ratio_to_grid_mean"], 0.5), "{}", per_e[1]);
    assert_eq!(json["rows"].as_array().map(Vec::len), Some(3));
    assert!(close(&json["outside"]["met"], 2.0 / 3.0), "every row is hand-written here");
}

#[test]
fn the_independent_judge_agrees_with_the_ray_caster_and_fails_a_coarse_frame() {
    // The proof judged by the tests' own truth (`examples/budget_proof.rs`): on a seeded scene
    // and two from outside the family (a thin torus, a shadow across a torus), both exact, so
    // the product's ray-caster agrees with it; on the tori a frame of 16 flat-shaded segments
    // does not meet E = 0.5 by its judgement (random_0's cubes and floor are flat already).
    let s = bench::Settings { scenes: 1, seed: 0, size: (240, 180), reps: 1, quick: true };
    let scenes = bench::proof_scenes(&s).expect("the proof's scenes");
    let wanted = ["random_0", "thin_torus", "shadow_on_torus"];
    let picked: Vec<&Scene> = scenes.iter().map(|(_, s)| s).filter(|s| wanted.contains(&s.name.as_str())).collect();
    assert_eq!(picked.len(), 3, "{:?}", scenes.iter().map(|(_, s)| &s.name).collect::<Vec<_>>());
    let mut renderer = common::renderer();
    for scene in picked {
        let (frame, ids) = truth::judge(scene).expect("the truth models the proof scene");
        let judge = Truth::new(frame, ids);
        let agree = judge.error(Truth::of(scene).frame());
        assert!(agree.pixels > 100 && agree.p99 < 0.01, "{}: the ray-caster against the truth {agree:?}", scene.name);
        if scene.name == "random_0" {
            continue;
        }
        let coarse = bench::configured(scene, 16, Shading::Flat, None);
        let error = judge.error(&renderer.render(&coarse).expect("renders"));
        assert!(error.p99 > 0.5, "{}: 16 flat segments {error:?}", scene.name);
    }
    // What the truth does not model is left out, never judged: an error-bounded light list.
    let mut bounded = scenes[0].1.clone();
    bounded.output.light_error = 1.0;
    assert!(truth::judge(&bounded).is_none());
}

/// A 10 × 10 floor at y = 0 under a shadowed `light`, seen from (0, 6, 8) at 320 × 240, with
/// `sphere` (centre, radius) as its only other object, if any.
fn floor_under(light: Light, sphere: Option<(DVec3, f64)>) -> Scene {
    let mut scene = Scene::new("lit_floor", Camera::looking_at(DVec3::new(0.0, 6.0, 8.0), DVec3::ZERO));
    (scene.output.width, scene.output.height) = (320, 240);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::splat(0.2), 16.0));
    scene.objects.push(Object::new(Shape::Plane { size: 10.0 }, m, Transform::default()));
    if let Some((centre, radius)) = sphere {
        let t = Transform { translate: centre, ..Default::default() };
        scene.objects.push(Object::new(Shape::Sphere { radius, segments: 64, rings: 32 }, m, t));
    }
    scene.lights.push(light);
    scene
}

fn shadowed() -> shade::scene::Shadow {
    shade::scene::Shadow { enabled: true, ..Default::default() }
}

/// [`floor_under`] a point light at height 4 over the floor's centre.
fn lit_floor(sphere: Option<(DVec3, f64)>) -> Scene {
    let position = DVec3::new(0.0, 4.0, 0.0);
    floor_under(Light::Point { position, color: DVec3::ONE, intensity: 10.0, range: None, shadow: shadowed() }, sphere)
}

fn map_side(scene: &Scene) -> u32 {
    shade::budget::shadow_choices(scene)[0].resolution
}

#[test]
fn shadow_maps_are_sized_where_a_shadow_edge_can_fall() {
    // A floor alone cannot shadow itself (it is flat): nothing in view can have a shadow edge,
    // so the smallest map, however fine the pixels under the light.
    assert_eq!(map_side(&lit_floor(None)), 256);
    // Nor can a sphere below the floor, beyond every floor point seen from the light.
    assert_eq!(map_side(&lit_floor(Some((DVec3::new(0.0, -2.0, 0.0), 1.0)))), 256);
    // A sphere of radius 0.5 at height 2 under the light shadows the floor round its foot.
    // There, by hand: a cube texel of a map of side 1 spans 2 |p − l| world units across the
    // ray, and a pixel at view depth z spans z · 2 tan(22.5°) / 240 (45° field of view). At the
    // foot, |p − l| = 4 and z = (0, −6, −8)/10 · (0, −6, −8) = 10: the texel at most a pixel
    // needs N ≥ 8 / 0.03452 = 231.7. At the shadow's rim nearer the camera (asin(0.5/2) + 4/256
    // = 15.4° off the light's axis: |p − l| = 4.15, z = 9.11) N ≥ 264. So 256 or 512, as the
    // samples fall, and more than the floor alone needs only where the rim is sampled.
    let shaded = lit_floor(Some((DVec3::new(0.0, 2.0, 0.0), 0.5)));
    let at_foot = 8.0 / (10.0 * 2.0 * (22.5f64).to_radians().tan() / 240.0);
    assert!((at_foot - 231.7).abs() < 0.1, "{at_foot}");
    let n = map_side(&shaded);
    assert!(n == 256 || n == 512, "{n}");
    // Twice the pixels across: each pixel half as wide, the map twice the side (463.5 … 528:
    // 512 or 1024).
    let mut finer = shaded.clone();
    (finer.output.width, finer.output.height) = (640, 480);
    let m = map_side(&finer);
    assert!(m == 512 || m == 1024, "{m}");
}

#[test]
fn shadow_edges_are_found_for_every_kind_of_light() {
    let sphere = Some((DVec3::new(0.0, 2.0, 0.0), 0.5));
    let sun = |direction: DVec3| Light::Directional {
        direction,
        color: DVec3::ONE,
        intensity: 1.0,
        shadow: shadowed(),
        cascades: Default::default(),
    };
    // The sun from above and a sphere below the floor: nothing stands between the floor's
    // points and the sun (the sphere is on their far side): the smallest map.
    assert_eq!(map_side(&floor_under(sun(-DVec3::Y), Some((DVec3::new(0.0, -2.0, 0.0), 0.5)))), 256);
    // The sun from below: the floor stands between it and the sphere, whose points may then
    // have an edge (the test knows only bounding spheres): a finer map.
    assert!(map_side(&floor_under(sun(DVec3::Y), sphere)) > 256);
    // From above the sphere's shadow falls on the floor: a finer map. Its texel is the fitted
    // sphere's diameter over N: around the floor (radius 5√2 about the origin, the sphere's
    // proxy inside it), 14.14 units, ×1.01 and the margin (256/252): 14.51, against a pixel of
    // 10 · 0.00345 = 0.0345 at the shadow (straight below the sphere, depth 10): N ≥
    // 14.51 / 0.0345 = 421; at the padded shadow's rim nearest the camera (depth 9.5) 442: 512.
    assert_eq!(map_side(&floor_under(sun(-DVec3::Y), sphere)), 512);
    // A 55° spot straight down from height 4 (one view: tan 55° = 1.43 times a cube face's
    // texel, 2 · 4 · 1.43 / 0.0345 = 331 at the foot): 512; the same spot with the sphere
    // beside the cone, out of its light: no edge.
    let spot = |direction: DVec3| Light::Spot {
        position: DVec3::new(0.0, 4.0, 0.0),
        direction,
        cutoff_deg: 55.0,
        exponent: 1.0,
        color: DVec3::ONE,
        intensity: 10.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
        shadow: shadowed(),
    };
    assert_eq!(map_side(&floor_under(spot(-DVec3::Y), sphere)), 512);
    assert_eq!(map_side(&floor_under(spot(-DVec3::Y), Some((DVec3::new(4.0, 8.0, 0.0), 0.5)))), 256);
}
#[test]
fn a_torus_seen_from_close_by_meets_the_budget() {
    // The eye 0.2 units off the tube under a near point light: view and light directions turn
    // across a facet, which Gouraud's vertices see and its interpolation does not (p99 11.7 at
    // E = 4 when the model turned only the normals).
    let scene = shade::bench::outside::hand_written((320, 240))
        .into_iter()
        .find(|s| s.name == "screen_filling_torus")
        .expect("the hand-written scene");
    let mut renderer = common::renderer();
    for e in [2.0, 4.0] {
        let budget = planned(&scene, e);
        let gpu = renderer.render(&budget.scene).expect("renders");
        let cpu = rasterize(&budget.scene, Precision::F64).expect("prepares");
        let (g, c) = (error_of(&budget.scene, &gpu), error_of(&budget.scene, &cpu));
        assert!(g <= e + driver_allowance(&renderer) && c <= e, "E {e}: GPU {g}, CPU {c}: {:?}", budget.report());
    }
}

#[test]
fn a_uniformly_shaded_surface_takes_any_tessellation_within_a_pixel_of_its_outline() {
    // A unit sphere 4 units from the eye at 160×120, 45°: R = f tan(asin(1/4)) = f/√15 with
    // f = 60 / tan 22.5° — 37.4 px. Its sagitta R (2π/n)²/8 is under 1 px from n = 16 (0.72 px;
    // 12 gives 1.28) and under the models' quarter pixel from n = 32 (0.18 px; 24 gives 0.32).
    let f = 60.0 / 22.5f64.to_radians().tan();
    let r = f / 15f64.sqrt();
    let sagitta = |n: f64| r * (std::f64::consts::TAU / n).powi(2) / 8.0;
    assert!(sagitta(16.0) <= 1.0 && sagitta(12.0) > 1.0 && sagitta(32.0) <= 0.25 && sagitta(24.0) > 0.25);
    let mut lit = sphere_scene(50.0, 1.0, DVec3::new(0.0, 0.0, 4.0));
    lit.lights[1] = Light::Directional {
        shadow: Default::default(),
        direction: DVec3::new(-1.0, -1.0, -1.0),
        color: DVec3::ONE,
        intensity: 1.0,
        cascades: Default::default(),
    };
    let coarsest = |scene: &Scene| {
        let meshes = shade::budget::object_candidates(scene, 0).into_iter().filter(|c| c.shading != Shading::Raycast);
        meshes.map(|c| c.segments).min().expect("mesh candidates")
    };
    assert_eq!(coarsest(&lit), 32, "lit: the models' domain");
    let mut unlit = lit.clone();
    unlit.lights.truncate(1);
    assert_eq!(coarsest(&unlit), 16, "ambient light only");
    let mut black = lit.clone();
    let m = &mut black.materials[0].material;
    (m.diffuse, m.specular, m.emissive) = (DVec3::ZERO, DVec3::ZERO, DVec3::new(0.2, 0.1, 0.0));
    assert_eq!(coarsest(&black), 16, "no diffuse or specular reflectance");
    // And it meets a tight budget as drawn: interior pixels are R_a L_a + emission wherever they are.
    let mut renderer = common::renderer();
    for scene in [&unlit, &black] {
        let budget = planned(scene, 0.5);
        let frame = renderer.render(&budget.scene).expect("renders");
        let e = error_of(&budget.scene, &frame);
        assert!(e <= 0.5 + driver_allowance(&renderer), "p99 {e}: {:?}", budget.report());
    }
}

#[test]
fn a_ring_torus_is_priced_by_its_ring_not_its_bounding_disc() {
    // A torus of ring 1 and tube 0.1 seen face-on from 5 units at 160 × 120 (45°): the focal
    // length is 60 / tan 22.5° = 144.85 px, the bounding sphere (radius 1.1) f · 1.1 / √(25 −
    // 1.21) = 32.67 px in radius, so the ring 29.70 px and the tube 2.970: 4π · 29.70 · 2.970
    // = 1 108.5 px, where its disc is π · 32.67² = 3 353 and the ring's true face-on area at
    // 28.97 px per unit, 4π · 0.1 · 28.97², is 1 054.6. A cost model charging 1 000 ms per
    // megapixel and nothing else prices each of its configurations at 1.1085 ms.
    let mut scene = Scene::new("ring", Camera::looking_at(DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO));
    scene.camera.up = DVec3::Z;
    (scene.output.width, scene.output.height) = (160, 120);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.5), DVec3::splat(0.5), 32.0));
    let shape = Shape::Torus { major: 1.0, minor: 0.1, segments: 64, rings: 32 };
    scene.objects.push(Object::new(shape, m, Transform::default()));
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow: Default::default(),
        direction: DVec3::new(0.2, -1.0, 0.3),
        color: DVec3::ONE,
        intensity: 1.0,
    });
    scene.output.max_error = 1.0;
    // (No light list, no shadow: the list and shadow terms are 0 whatever they cost.)
    let pixels_only = CostModel {
        ms_per_ktri: 0.0,
        ms_per_ktri_light: 0.0,
        ms_per_mpx: 1000.0,
        ms_per_mpx_light: 0.0,
        ms_per_kvertex_light: 0.0,
        ..CostModel::default()
    };
    let request = shade::prepare::Request { cost: pixels_only, ..Default::default() };
    let frame = Prepared::new(&scene, &request, &Capabilities::default()).expect("prepares");
    let torus = &frame.budget().expect("a budget").objects[0];
    assert!((torus.radius_px - 32.67).abs() < 0.01, "{}", torus.radius_px);
    assert!((torus.cost_ms - 1.1085).abs() < 1e-3, "{torus:?}");
}
