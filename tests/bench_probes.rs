//! The benchmark probes measure what they claim: the minimal Phong yardstick computes the
//! same image as the specialised shader (so comparing their per-light cost is fair), the
//! trivial shader draws the same coverage, and the empty pass draws nothing.

use shade_test_common as common;

use shade::gpu::{Probe, Recording};
use shade::plan::PlanOptions;

fn render(probe: Probe, scene: &shade::Scene) -> shade::Frame {
    let request = PlanOptions { cull_lights: false, ..Default::default() }.into();
    common::renderer().render_with(scene, &request, &Recording { probe, ..Default::default() }).expect("renders").frame
}

#[test]
fn the_minimal_phong_yardstick_draws_the_same_image() {
    let scene = shade::bench::scaling::scene(16, 240, 160, 64);
    let shaded = render(Probe::None, &scene);
    let minimal = render(Probe::MinimalPhong, &scene);
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 2, over_fraction: 0.0, threshold: 2 };
    common::assert_close("probe_minimal_phong", &minimal, &shaded, None, tol);
}

#[test]
fn the_floor_probes_cover_the_same_pixels_or_none() {
    let scene = shade::bench::scaling::scene(4, 160, 120, 32);
    let covered = |f: &shade::Frame| f.pixels.iter().filter(|p| p[3] > 0.0).count();
    let shaded = render(Probe::None, &scene);
    assert_eq!(covered(&render(Probe::Trivial, &scene)), covered(&shaded));
    assert!(covered(&shaded) > 1000);
    assert_eq!(covered(&render(Probe::EmptyPass, &scene)), 0, "the empty pass draws nothing");
}

#[test]
fn the_windowed_minimal_loop_draws_the_same_image_as_the_clustered_lists() {
    // The bench floor under 256 ranged lights (storage arrays): the hand-written loop over
    // every light, skipping those out of range and windowing the rest, against the product's
    // clustered frame — the same image, so the bench's ratio compares like with like.
    let scene = shade::bench::lights::floor_scene(256, 320, 180);
    let clustered = common::renderer().render(&scene).expect("renders");
    let minimal = render(Probe::MinimalWindowed, &scene);
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 2, over_fraction: 0.0, threshold: 2 };
    let stats = common::assert_close("probe_minimal_windowed", &minimal, &clustered, None, tol);
    println!("windowed minimal loop vs the clustered frame: {stats}");
    // And the unwindowed yardstick does not: without the window the pools have no edge.
    let unwindowed = render(Probe::MinimalPhong, &scene);
    let stats = shade::compare::compare(&unwindowed, &clustered, None, 2);
    assert!(stats.max_steps > 10, "the window is visible: {stats:?}");
}
