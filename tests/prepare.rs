//! The one way in: every frame is validated, planned and prepared exactly once — its light
//! set built once and each object's bounds computed once — whichever front end draws it
//! (the GPU renderer, the CPU rasteriser, a batch), and the CLI's exit status says what kind
//! of failure stopped it.

use shade_test_common as common;

use shade::counters::{self, Counts};
use shade::plan::Capabilities;
use shade::prepare::{Prepared, Request};
use shade::reference::{Precision, raster};
use shade::{Error, Scene};
use std::path::Path;

fn example(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes").join(format!("{name}.toml"));
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    (scene.output.width, scene.output.height) = (96, 64);
    scene
}

/// What `work` adds to this thread's counts.
fn counted(work: impl FnOnce()) -> Counts {
    let before = counters::read();
    work();
    counters::read() - before
}

/// Once per frame: one preparation, one validation, one plan, one light set, one bounding
/// sphere per object.
fn assert_once(what: &str, scene: &Scene, frames: u64, counts: Counts) {
    let objects = scene.objects.len() as u64;
    let expected =
        Counts { validated: frames, light_sets: frames, bounds: frames * objects, plans: frames, prepared: frames };
    assert_eq!(counts, expected, "{what}: {} frames of {} objects", frames, objects);
}

#[test]
fn a_gpu_frame_is_validated_planned_and_prepared_once() {
    let mut renderer = common::renderer();
    for name in ["default", "all_lights", "shadows_point", "textured", "many_lights", "shapes"] {
        let scene = example(name);
        let counts = counted(|| {
            renderer.render(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        });
        assert_once(name, &scene, 1, counts);
    }
}

#[test]
fn a_cpu_frame_is_validated_planned_and_prepared_once() {
    for name in ["default", "shadows_spot", "spot_soft"] {
        let scene = example(name);
        let counts = counted(|| {
            raster::rasterize(&scene, Precision::F64).unwrap_or_else(|e| panic!("{name}: {e}"));
        });
        assert_once(name, &scene, 1, counts);
    }
}

/// A frame prepared once can be drawn again and again (benchmarks, the viewer): drawing it
/// prepares, validates and plans nothing.
#[test]
fn drawing_a_prepared_frame_again_prepares_nothing() {
    let mut renderer = common::renderer();
    let scene = example("all_lights");
    let frame = renderer.prepare(&scene, &Request::default()).expect("prepares");
    let counts = counted(|| {
        for _ in 0..3 {
            renderer.draw(&frame, &Default::default()).expect("draws");
            raster::draw(&frame, Precision::F64);
        }
    });
    assert_eq!(counts, Counts::default());
}

#[test]
fn a_batch_prepares_each_frame_once() {
    let mut renderer = common::renderer();
    let scene = example("spot");
    let dir = common::output_dir("prepare_batch");
    std::fs::create_dir_all(&dir).expect("output folder");
    let jobs = shade::batch::orbit_jobs(&scene, 4, &dir, shade::output::FileFormat::Png);
    let counts = counted(|| {
        let report = shade::batch::run(&mut renderer, &jobs, 2, true, |_| {});
        assert_eq!(report.written, 4, "{:?}", report.failed);
    });
    assert_once("a 4-frame turntable", &scene, 4, counts);
}

/// With an error budget the planner shades samples with the light set it is handed: still one
/// light set and one validation per frame.
#[test]
fn a_budgeted_frame_is_still_prepared_once() {
    let mut scene = example("shapes");
    scene.output.max_error = 1.0;
    let counts = counted(|| {
        let frame = Prepared::new(&scene, &Request::default(), &Capabilities::CPU).expect("prepares");
        assert!(frame.budget().is_some());
        assert_eq!(frame.scene().output.max_error, 0.0, "the scene as drawn is drawn as written");
    });
    assert_once("shapes at E = 1", &scene, 1, counts);
}

/// What the device cannot do is refused while preparing, as a typed error.
#[test]
fn preparing_refuses_what_the_device_cannot_draw() {
    let scene = example("default");
    let small = Capabilities { max_texture_side: 64, ..Capabilities::CPU };
    let e = Prepared::new(&scene, &Request::default(), &small).expect_err("96 px wide on a 64 px device");
    assert!(matches!(e, Error::TextureSide { limit: 64, .. }), "{e:?}");
    assert_eq!(e.to_string(), "output 96x64 exceeds this adapter's largest texture side of 64");
    let half = Request { plan: shade::plan::PlanOptions { half: true, ..Default::default() }, ..Default::default() };
    let e = Prepared::new(&scene, &half, &Capabilities::CPU).expect_err("f16 without shader-f16");
    assert_eq!(e.to_string(), "f16 shading needs an adapter with shader-f16");
    assert_eq!(e.exit_code(), 3);
}

fn shade(args: &[&str], env: &[(&str, &str)]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shade"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("shade runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Exit 2 for usage, 1 for input, 3 for the device; one line each, naming what is wrong.
#[test]
fn the_exit_status_says_what_kind_of_failure_it_was() {
    let dir = common::output_dir("prepare_exit");
    std::fs::create_dir_all(&dir).expect("output folder");
    let out = dir.join("x.png");
    let out = out.to_string_lossy();
    let spot = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/spot.toml");
    let (code, err) = shade(&["render", "--set", "shininess", "-o", &out], &[]);
    assert_eq!(
        (code, err.trim()),
        (2, "error: --set shininess: expected PATH=VALUE, e.g. materials.red.shininess=200")
    );
    let (code, err) = shade(&["render", spot, spot, "--backend", "cpu", "-o", &out], &[]);
    assert_eq!((code, err.trim()), (2, "error: batches render on the GPU backend only"));
    let (code, _) = shade(&["render", "--no-such-flag"], &[]);
    assert_eq!(code, 2, "clap's own usage errors");
    let (code, err) = shade(&["render", spot, "--set", "lights[0].intensity=-1", "-o", &out], &[]);
    assert_eq!((code, err.trim()), (1, "error: <spot>: lights[0].intensity: -1 is out of range [0, ∞)"));
    let (code, err) = shade(&["render", "--width", "0", "-o", &out], &[]);
    assert_eq!((code, err.trim()), (1, "error: <default>: output.width: 0 is out of range [1, 8192]"));
    let (code, err) = shade(&["render", "-o", &out], &[("VK_DRIVER_FILES", "/nonexistent/icd.json")]);
    assert_eq!(code, 3, "{err}");
    assert!(err.starts_with("error: no GPU adapter found"), "{err}");
}
