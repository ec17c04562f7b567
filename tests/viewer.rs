//! The viewer through its real window and surface, under Xvfb with lavapipe:
//! `shade view --frames N --screenshot OUT.png --set …` applies settings through the
//! sliders' code path and saves the window. Skipped with a notice where `xvfb-run`
//! is missing (`.ci/test` installs it).

use shade_test_common as common;

use shade::Scene;
use shade::scene::edit::set;
use std::process::Command;

fn have_xvfb() -> bool {
    Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success())
}

/// Whether the viewer can run here: `xvfb-run` is found and the Vulkan driver presents to
/// an X11 window (SwiftShader as Debian's Chromium ships it has no `VK_KHR_xlib_surface`:
/// the viewer then says so in one line and exits, which is checked). Prints why not.
fn viewer_runs(test: &str) -> bool {
    static PRESENTS: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    if !have_xvfb() {
        common::skip::skip(&format!("viewer/{test}"), "xvfb-run not found");
        return false;
    }
    let presents = PRESENTS.get_or_init(|| {
        let out = Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 640x480x24", env!("CARGO_BIN_EXE_shade"), "view", "--frames", "1"])
            .args(["--width", "64", "--height", "64"])
            .output()
            .expect("xvfb-run runs");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        match out.status.success() {
            true => Ok(()),
            false if stderr.contains("does not support VK_KHR_xlib_surface") => {
                assert!(stderr.starts_with("error: "), "the viewer's refusal is one clear line: {stderr}");
                Err(stderr.lines().next().unwrap_or_default().to_owned())
            }
            false => panic!("the viewer failed: {stderr}"),
        }
    });
    match presents {
        Ok(()) => true,
        Err(why) => {
            common::skip::skip(
                &format!("viewer/{test}"),
                &format!("this Vulkan driver cannot present to an X11 window ({why})"),
            );
            false
        }
    }
}

/// Runs the viewer; returns the screenshot and the scene viewport `(x, y, w, h)`.
fn view(name: &str, scene: Option<&str>, sets: &[&str]) -> (image::RgbImage, (u32, u32, u32, u32)) {
    view_with(name, scene, sets, &[])
}

fn view_with(
    name: &str,
    scene: Option<&str>,
    sets: &[&str],
    flags: &[&str],
) -> (image::RgbImage, (u32, u32, u32, u32)) {
    let (img, v, _) = view_logged(name, scene, sets, flags);
    (img, v)
}

/// [`view_with`], with what the viewer wrote to stderr.
fn view_logged(
    name: &str,
    scene: Option<&str>,
    sets: &[&str],
    flags: &[&str],
) -> (image::RgbImage, (u32, u32, u32, u32), String) {
    let dir = common::output_dir("viewer");
    std::fs::create_dir_all(&dir).expect("output folder");
    let shot = dir.join(format!("{name}.png"));
    let mut cmd = Command::new("xvfb-run");
    cmd.args([
        "-a",
        "-s",
        "-screen 0 1400x900x24",
        env!("CARGO_BIN_EXE_shade"),
        "view",
        "--frames",
        "3",
        "--width",
        "960",
        "--height",
        "540",
        "--screenshot",
    ]);
    cmd.arg(&shot);
    if let Some(s) = scene {
        cmd.arg(s);
    }
    for s in sets {
        cmd.args(["--set", s]);
    }
    cmd.args(flags);
    let out = cmd.output().expect("xvfb-run runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{name}: viewer failed: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));
    let viewport: Vec<u32> = stdout
        .lines()
        .find_map(|l| l.strip_prefix("viewport "))
        .map(|l| l.split_whitespace().filter_map(|v| v.parse().ok()).collect())
        .unwrap_or_default();
    assert_eq!(viewport.len(), 4, "{name}: no viewport line in {stdout}");
    let img = image::open(&shot).expect("screenshot decodes").to_rgb8();
    (img, (viewport[0], viewport[1], viewport[2], viewport[3]), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn scene_part(img: &image::RgbImage, v: (u32, u32, u32, u32)) -> image::RgbImage {
    image::imageops::crop_imm(img, v.0, v.1, v.2, v.3).to_image()
}

fn count(img: &image::RgbImage, f: impl Fn(&image::Rgb<u8>) -> bool) -> usize {
    img.pixels().filter(|p| f(p)).count()
}

fn scene_path(name: &str) -> String {
    format!("{}/assets/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_viewer_shows_the_panel_and_follows_the_sliders() {
    if !viewer_runs("the_viewer_shows_the_panel_and_follows_the_sliders") {
        return;
    }
    // The panel is in the screenshot: a dark-grey column left of the scene, with text.
    let (img, v) = view("default", None, &[]);
    assert!(v.0 >= 150 && v.0 < 600 && v.2 + v.0 == img.width(), "viewport {v:?}");
    let panel = image::imageops::crop_imm(&img, 0, 0, v.0, img.height()).to_image();
    let grey = count(&panel, |p| p[0] == p[1] && p[1] == p[2] && (20..=40).contains(&p[0]));
    let text = count(&panel, |p| p[0] > 150 && p[1] > 150 && p[2] > 150);
    assert!(grey > panel.len() / 3 / 2 && text > 200, "panel: {grey} grey, {text} text pixels");

    // The scene part equals the headless render of the same (edited) scene.
    let sets = ["materials.red.shininess=200", "lights[1].intensity=14"];
    let (img, v) = view("edited", None, &sets);
    let mut scene = Scene::default_scene();
    for s in sets {
        let (p, value) = s.split_once('=').expect("PATH=VALUE");
        set(&mut scene, p, value).expect("valid edit");
    }
    scene.output.width = v.2;
    scene.output.height = v.3;
    let headless = common::gpu(&mut common::renderer(), &scene);
    let window = scene_part(&img, v);
    let window_frame = frame_of(&window);
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
    let stats = common::assert_close("viewer_vs_headless", &window_frame, &headless, None, tol);
    eprintln!("window vs headless: mean {:.4} max {}", stats.mean_steps, stats.max_steps);

    // The normals overlay draws yellow segments over the scene.
    let yellow = |p: &image::Rgb<u8>| p[0] > 230 && p[1] > 190 && p[1] < 240 && p[2] < 60;
    let (plain, v1) = view("no_normals", None, &[]);
    let (with, v2) = view_with("normals", None, &[], &["--normals"]);
    let (a, b) = (count(&scene_part(&plain, v1), yellow), count(&scene_part(&with, v2), yellow));
    assert!(b > a + 200, "normals overlay: {a} → {b} yellow pixels");

    // Area lights are outlined (normals off): a rect's edges, and wider as its width grows.
    let area = scene_path("area/rect_light");
    let (narrow, v3) = view("rect_narrow", Some(&area), &["lights[1].width=1.0"]);
    let (wide, v4) = view("rect_wide", Some(&area), &["lights[1].width=3.0"]);
    let (n, w) = (count(&scene_part(&narrow, v3), yellow), count(&scene_part(&wide, v4), yellow));
    assert!(n > 50 && w > n + 20, "rect light outline: width 1 → {n}, width 3 → {w} yellow pixels");
    // A disc's rim, larger as its radius grows.
    let disc = scene_path("area/disc_light");
    let (small, v5) = view("disc_small", Some(&disc), &["lights[1].radius=0.3"]);
    let (large, v6) = view("disc_large", Some(&disc), &["lights[1].radius=0.9"]);
    let (s, l) = (count(&scene_part(&small, v5), yellow), count(&scene_part(&large, v6), yellow));
    assert!(s > 30 && l > s + 20, "disc light outline: radius 0.3 → {s}, radius 0.9 → {l} yellow pixels");

    // Raising shininess shrinks the highlight.
    let highlight = |shininess: &str| {
        let (img, v) = view(&format!("shininess{shininess}"), None, &[&format!("materials.red.shininess={shininess}")]);
        count(&scene_part(&img, v), |p| p[1] > 200 && p[2] > 200)
    };
    let (wide, tight) = (highlight("8"), highlight("256"));
    assert!(tight * 2 < wide && tight > 0, "highlight area: α=8 → {wide} px, α=256 → {tight} px");

    // Raising the spotlight exponent narrows the lit spot.
    let spot = |e: &str| {
        let (img, v) = view(&format!("exponent{e}"), Some(&scene_path("spot")), &[&format!("lights[1].exponent={e}")]);
        count(&scene_part(&img, v), |p| (p[0] as u32 + p[1] as u32 + p[2] as u32) > 300)
    };
    let (broad, narrow) = (spot("1"), spot("100"));
    assert!(narrow * 2 < broad && narrow > 0, "lit spot: e=1 → {broad} px, e=100 → {narrow} px");
}

#[test]
fn the_viewer_toggles_shadows_and_their_softness() {
    if !viewer_runs("the_viewer_toggles_shadows_and_their_softness") {
        return;
    }
    // The sliders' code path: `lights[1].shadows` and `lights[1].shadow_softness`.
    let scene = scene_path("shadows_directional");
    let dark = |p: &image::Rgb<u8>| p[0] < 110 && p[1] < 110 && p[2] < 130 && p[0] > 20;
    let shot = |name: &str, sets: &[&str]| {
        let (img, v) = view(name, Some(&scene), sets);
        scene_part(&img, v)
    };
    let on = shot("shadows_on", &[]);
    let off = shot("shadows_off", &["lights[1].shadows=false"]);
    let (with, without) = (count(&on, dark), count(&off, dark));
    assert!(with > without + 2000, "shadows on: {with} dark pixels, off: {without}");
    // A softer filter widens the penumbra: more pixels between lit and shadowed.
    let penumbra = |img: &image::RgbImage| count(img, |p| (120..=185).contains(&p[0]) && p[0] == p[1]);
    let hard = shot("softness0", &["lights[1].shadow_softness=0"]);
    let soft = shot("softness8", &["lights[1].shadow_softness=8", "lights[1].shadow_resolution=512"]);
    let (h, s) = (penumbra(&hard), penumbra(&soft));
    eprintln!("dark pixels: {with} with shadows, {without} without; penumbra {h} → {s}");
    assert!(s > h * 2, "penumbra: softness 0 → {h} px, softness 8 at 512² → {s} px");
}

/// An 8-bit sRGB image as a linear frame (alpha 1), for the comparison tools.
fn frame_of(img: &image::RgbImage) -> shade::Frame {
    let lin = |v: u8| shade::output::srgb_to_linear(v as f64 / 255.0) as f32;
    shade::Frame {
        width: img.width(),
        height: img.height(),
        pixels: img.pixels().map(|p| [lin(p[0]), lin(p[1]), lin(p[2]), 1.0]).collect(),
    }
}

/// A few thousand frames through the real window with resizes: no error, and
/// resident memory after warm-up grows by less than 5 MiB.
#[test]
fn the_viewer_survives_a_soak_with_resizes() {
    if !viewer_runs("the_viewer_survives_a_soak_with_resizes") {
        return;
    }
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24", env!("CARGO_BIN_EXE_shade"), "view", "--frames", "2000"])
        .args(["--width", "360", "--height", "240", "--resize-every", "100", "--set", "output.msaa=1"])
        .output()
        .expect("xvfb-run runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "viewer soak failed: {}", String::from_utf8_lossy(&out.stderr));
    let growth: u64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("resident growth after warm-up "))
        .and_then(|l| l.trim_end_matches(" KiB").parse().ok())
        .unwrap_or(u64::MAX);
    eprintln!("viewer soak: 2000 frames with resizes, resident growth {growth} KiB");
    assert!(growth < 5 * 1024, "resident memory grew by {growth} KiB");
}

/// Lights past the uniform arrays without a restart: the panel's "+ 64 point lights" code
/// path (`--add-lights`) takes the default scene from 2 lights to 194 after its first frame,
/// and the window then shows what a headless render of that scene shows; the 1 024-light
/// example draws in the window as it does headless.
#[test]
fn the_viewer_takes_lights_past_the_uniform_arrays() {
    if !viewer_runs("the_viewer_takes_lights_past_the_uniform_arrays") {
        return;
    }
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
    let (img, v) = view_with("added_lights", None, &[], &["--add-lights", "192"]);
    let mut scene = Scene::default_scene();
    let first = scene.lights.len();
    scene.lights.extend(shade::viewer::scattered_lights(scene.camera.target, first, 192));
    assert!(scene.light_set().points.len() > shade::lighting::constants::UNIFORM_POINT_LIGHTS as usize);
    scene.output.width = v.2;
    scene.output.height = v.3;
    let headless = common::gpu(&mut common::renderer(), &scene);
    common::assert_close("viewer_added_lights", &frame_of(&scene_part(&img, v)), &headless, None, tol);

    let path = scene_path("many_lights");
    let (img, v) = view("many_lights", Some(&path), &[]);
    let mut scene = Scene::load(std::path::Path::new(&path)).expect("loads");
    scene.output.width = v.2;
    scene.output.height = v.3;
    let headless = common::gpu(&mut common::renderer(), &scene);
    common::assert_close("viewer_many_lights", &frame_of(&scene_part(&img, v)), &headless, None, tol);
}

/// Exposure and tone maps in the window: the present pass (the WGSL twins) shows what the
/// encode of a PNG (the Rust ones) writes, for each operator, and `--exposure` is the
/// exposure slider's field.
#[test]
fn the_viewer_shows_exposure_and_tone_maps_as_files_do() {
    if !viewer_runs("the_viewer_shows_exposure_and_tone_maps_as_files_do") {
        return;
    }
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
    let path = scene_path("all_lights");
    let mut changed = 0;
    for tone in ["reinhard", "aces", "neutral", "agx"] {
        let set = format!("output.tone_map={tone}");
        let (img, v) = view_with(&format!("tone_{tone}"), Some(&path), &[&set], &["--exposure", "1.5"]);
        let mut scene = Scene::load(std::path::Path::new(&path)).expect("loads");
        set_field(&mut scene, &set);
        scene.output.exposure = 1.5;
        scene.output.width = v.2;
        scene.output.height = v.3;
        let headless = common::gpu(&mut common::renderer(), &scene);
        let expected = headless.to_srgb8_displayed(&scene.output.display());
        let window = scene_part(&img, v);
        common::assert_close(&format!("viewer_tone_{tone}"), &frame_of(&window), &frame_of(&expected), None, tol);
        changed += usize::from(expected != headless.to_srgb8());
    }
    assert_eq!(changed, 4, "every operator changes the picture");
}

fn set_field(scene: &mut Scene, assignment: &str) {
    let (p, value) = assignment.split_once('=').expect("PATH=VALUE");
    set(scene, p, value).expect("valid edit");
}

/// The error view: the window shows the false-colour map of the frame against the analytic
/// ray-caster (the map computed here from a headless render and the ray-caster, 8 steps at
/// full scale), and the numbers it reports are the comparison's.
#[test]
fn the_error_view_shows_the_frames_error_against_the_ray_caster() {
    if !viewer_runs("the_error_view_shows_the_frames_error_against_the_ray_caster") {
        return;
    }
    let sets = ["objects[0].shading=flat"];
    let (img, v, stderr) = view_logged("error_view", None, &sets, &["--error-view"]);
    let mut scene = Scene::default_scene();
    for s in sets {
        set_field(&mut scene, s);
    }
    scene.output.width = v.2;
    scene.output.height = v.3;
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let truth = shade::reference::raycast(&scene);
    let stats = shade::compare::compare(&gpu, &truth, None, 1);
    let expected = shade::compare::heatmap(&gpu, &truth, shade::viewer::error_view::FULL_SCALE);
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
    common::assert_close("viewer_error_view", &frame_of(&scene_part(&img, v)), &frame_of(&expected), None, tol);
    let line =
        format!("error view: mean {:.4}, p99 {}, max {} steps", stats.mean_steps, stats.p99_steps, stats.max_steps);
    assert!(stderr.contains(&line), "expected {line:?} in {stderr}");
    // A flat-shaded sphere is visibly wrong: the map is not black.
    assert!(stats.max_steps > 8 && count(&scene_part(&img, v), |p| p[0] > 200) > 100);
}

/// `--max-error`: the window draws the planned scene (a headless render of the plan at the
/// viewport's size), logs the plan (`-v`) and shows it in the panel.
#[test]
fn the_viewer_draws_and_reports_the_scene_planned_to_an_error_budget() {
    if !viewer_runs("the_viewer_draws_and_reports_the_scene_planned_to_an_error_budget") {
        return;
    }
    let (img, v, stderr) = view_logged("budget", None, &[], &["--max-error", "1", "-v"]);
    let mut scene = Scene::default_scene();
    (scene.output.width, scene.output.height) = (v.2, v.3);
    scene.output.max_error = 1.0;
    let mut renderer = common::renderer();
    let planned = renderer.prepare(&scene, &Default::default()).expect("prepares");
    let budget = planned.budget().expect("a budget");
    for line in budget.report() {
        assert!(stderr.contains(&line), "expected {line:?} in {stderr}");
    }
    let expected = common::gpu(&mut renderer, &scene).to_srgb8();
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
    common::assert_close("viewer_budget", &frame_of(&scene_part(&img, v)), &frame_of(&expected), None, tol);
    // Planned differently from the scene as written (MSAA 4, 64 segments): the defaults drawn
    // would not match.
    let mut written = scene.clone();
    written.output.max_error = 0.0;
    assert_ne!(planned.scene(), &written);
}

/// The frames a `shade view` run prepared, of those it drew (its summary's `prepared N of M
/// frames`).
fn prepared(flags: &[&str]) -> (u32, u32) {
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1400x900x24", env!("CARGO_BIN_EXE_shade"), "view"])
        .args(["--width", "720", "--height", "360", "--set", "output.msaa=1"])
        .args(flags)
        .output()
        .expect("xvfb-run runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "viewer failed: {}", String::from_utf8_lossy(&out.stderr));
    let line = stdout.lines().find_map(|l| l.strip_prefix("prepared ")).unwrap_or_else(|| panic!("{stdout}"));
    let n: Vec<u32> = line.split_whitespace().filter_map(|w| w.parse().ok()).collect();
    (n[0], n[1])
}

/// The viewer prepares a frame only when what it draws changed: once for a still view, once
/// more when lights are added, and once per new window size in a soak.
#[test]
fn the_viewer_prepares_only_when_the_scene_or_the_view_changes() {
    if !viewer_runs("the_viewer_prepares_only_when_the_scene_or_the_view_changes") {
        return;
    }
    assert_eq!(prepared(&["--frames", "12"]), (1, 12), "a still view is prepared once");
    assert_eq!(prepared(&["--frames", "12", "--add-lights", "8"]), (2, 12), "adding lights prepares once more");
    // Resized at frames 4 and 8 (to 200×150, then back): each new size is prepared once,
    // whenever the window's resize arrives.
    let (n, frames) = prepared(&["--frames", "12", "--resize-every", "4"]);
    assert!((2..=3).contains(&n) && frames == 12, "prepared {n} of {frames} frames with two resizes");
}
