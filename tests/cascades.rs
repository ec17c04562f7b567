//! Cascaded shadow maps of directional lights, on the long street of shadows
//! (`shade::scene::generate::street`: 80 posts along a 400-unit floor, the camera low among
//! the first):
//! - against exact shadow rays from the independent truth (`common/truth.rs`, which shares no
//!   code with the renderer): in each third of the frame (the covered pixels by distance from
//!   the camera), pixels more than 8 steps off the truth, outside the one-pixel band at exact
//!   shadow edges and silhouettes; four cascades must keep every third within 0.5 %, and one
//!   map, whose texel spans tens of pixels at the camera's feet, must not (so the measure
//!   sees what it is for);
//! - no swimming: a sideways camera move keeps every cascade's texel grid where it was in
//!   the world (whole texels, closed form from the texel size), moves under a texel change
//!   no view at all, and the maps are then not rendered again;
//! - the split scheme and the slices' bounding spheres against values worked out by hand;
//! - the CPU rasteriser mirrors the GPU's cascades.

use shade_test_common as common;
#[path = "common/truth.rs"]
mod truth;

use common::{Tolerance, assert_close};
use glam::{DVec3, DVec4};
use shade::lighting::f64::cascade_weight;
use shade::output::encode_srgb8;
use shade::plan::{FramePlan, cascade_splits, slice_sphere};
use shade::reference::{Precision, rasterize_with_ids};
use shade::scene::generate::street;
use shade::{Frame, Scene};
use std::path::Path;

/// The independent truth of `scene` at every pixel (read from the scene's TOML by the truth's
/// own reader).
fn truth_of(scene: &Scene) -> Vec<Option<truth::Sample>> {
    let text = shade::scene::edit::to_toml(scene).expect("the street saves");
    let desc = truth::scene::Scene::from_toml(&text, &scene.name, Path::new("."));
    truth::image(&truth::Truth::from_scene(&desc).expect("the truth models the street"))
}

/// Per third of the covered pixels by distance along the camera's axis (near, middle, far):
/// the fraction of the interior ones (3 × 3 neighbourhood on one object, one shadow state)
/// more than 8 steps off the truth in some channel.
fn off_by_third(frame: &Frame, samples: &[Option<truth::Sample>], scene: &Scene) -> [f64; 3] {
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let interior = truth::interior(samples, frame.width);
    let mut covered: Vec<(f64, usize)> = samples
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.map(|s| (forward.dot(s.point - scene.camera.eye), i)))
        .collect();
    covered.sort_by(|a, b| a.0.total_cmp(&b.0));
    let third = covered.len().div_ceil(3);
    let mut out = [0.0; 3];
    for (k, part) in covered.chunks(third).enumerate() {
        let compared: Vec<usize> = part.iter().map(|&(_, i)| i).filter(|&i| interior[i]).collect();
        let off = compared
            .iter()
            .filter(|&&i| {
                let rgb = samples[i].map_or(DVec3::ZERO, |s| s.rgb);
                (0..3).any(|c| encode_srgb8(frame.pixels[i][c]).abs_diff(encode_srgb8(rgb[c] as f32)) > 8)
            })
            .count();
        out[k] = off as f64 / compared.len().max(1) as f64;
    }
    out
}

#[test]
fn four_cascades_keep_every_third_of_the_long_street_within_half_a_percent_of_exact_shadows() {
    let mut renderer = common::renderer();
    let one = street(1, 4096);
    let samples = truth_of(&one);
    let single = off_by_third(&common::gpu(&mut renderer, &one), &samples, &one);
    let cascaded_scene = street(4, 4096);
    let cascaded = off_by_third(&common::gpu(&mut renderer, &cascaded_scene), &samples, &cascaded_scene);
    let pct = |v: [f64; 3]| v.map(|f| format!("{:.2} %", f * 100.0)).join(", ");
    println!("pixels > 8 steps off exact shadow rays (near, middle, far): one map {}", pct(single));
    println!("four cascades {}", pct(cascaded));
    assert!(single[0] > 0.005, "one map over the street should miss near the camera: {}", pct(single));
    assert!(cascaded.iter().all(|&f| f <= 0.005), "four cascades: {}", pct(cascaded));
}

/// The texel grid of cascade `view` at world point `x`: its texel coordinates (continuous).
fn texel_at(view: &shade::lighting::f64::ShadowView, x: DVec3) -> (f64, f64) {
    let ndc = view.view_proj * DVec4::from((x, 1.0));
    ((ndc.x * 0.5 + 0.5) * view.resolution, (0.5 - ndc.y * 0.5) * view.resolution)
}

fn views(scene: &Scene) -> Vec<shade::lighting::f64::ShadowView> {
    plan(scene).shadows.views
}

fn plan(scene: &Scene) -> FramePlan {
    let caps = shade::plan::Capabilities::CPU;
    shade::prepare::Prepared::new(scene, &Default::default(), &caps).expect("prepares").plan().clone()
}

#[test]
fn a_sideways_camera_move_keeps_each_cascade_texel_grid_in_the_world() {
    let scene = street(4, 1024);
    let before = views(&scene);
    assert_eq!(before.len(), 4);
    let probes = [DVec3::new(0.0, 0.0, -3.0), DVec3::new(-2.0, 1.0, -40.0), DVec3::new(2.5, 0.0, -150.0)];
    for step in [0.37, 1.0, 4.3] {
        // `step` texels of the finest cascade, sideways (along the camera's right).
        let texel = before[0].texel;
        let mut moved = scene.clone();
        moved.camera.eye.x += step * texel;
        moved.camera.target.x += step * texel;
        let after = views(&moved);
        for (c, (a, b)) in before.iter().zip(&after).enumerate() {
            assert_eq!(a.texel, b.texel, "cascade {c} changed its texel size as the camera moved");
            for &x in &probes {
                let (ua, va) = texel_at(a, x);
                let (ub, vb) = texel_at(b, x);
                let (du, dv) = (ub - ua, vb - va);
                // A world point's texel coordinates change by whole texels only.
                assert!(
                    (du - du.round()).abs() < 1e-6 && (dv - dv.round()).abs() < 1e-6,
                    "cascade {c}, move {step} texels: the point {x} moved {du}, {dv} texels"
                );
            }
        }
        // Under a texel, a cascade stays or steps by one texel (where its centre's rounding
        // crosses), never more.
        if step < 1.0 {
            for (c, (a, b)) in before.iter().zip(&after).enumerate() {
                let (du, _) = (texel_at(b, probes[0]).0 - texel_at(a, probes[0]).0, 0);
                assert!(du.abs() < 1.0 + 1e-6, "cascade {c} jumped {du} texels for a move of {step}");
            }
        }
    }
}

#[test]
fn only_the_cascades_whose_view_changed_are_rendered_again() {
    let mut renderer = common::renderer();
    let mut scene = street(4, 512);
    (scene.output.width, scene.output.height) = (160, 90);
    common::gpu(&mut renderer, &scene);
    assert_eq!(renderer.shadow_passes(), 4, "one pass per cascade");
    // Small sideways moves: each re-renders exactly the cascades whose views changed.
    let mut passes = 4;
    let mut last = views(&scene);
    let mut kept = 0;
    for _ in 0..6 {
        let texel = last[0].texel;
        scene.camera.eye.x += 0.3 * texel;
        scene.camera.target.x += 0.3 * texel;
        let now = views(&scene);
        let changed = now.iter().zip(&last).filter(|(a, b)| a != b).count() as u64;
        kept += 4 - changed;
        common::gpu(&mut renderer, &scene);
        passes += changed;
        assert_eq!(renderer.shadow_passes(), passes, "{changed} cascades changed their view");
        last = now;
    }
    assert!(kept >= 18, "sub-texel moves kept only {kept} of 24 cascade maps");
    // A move down the street moves every cascade.
    scene.camera.eye.z -= 30.0;
    scene.camera.target.z -= 30.0;
    common::gpu(&mut renderer, &scene);
    assert_eq!(renderer.shadow_passes(), passes + 4, "cascades that follow the camera must be rendered again");
    // The kept maps draw what fresh ones draw.
    scene.camera.eye.x += 0.3 * last[0].texel;
    let kept_maps = common::gpu(&mut renderer, &scene);
    let fresh = common::gpu(&mut common::renderer(), &scene);
    assert!(kept_maps.pixels == fresh.pixels, "kept cascade maps draw a different image");
}

/// The split scheme, by hand: near 1, far 16, two cascades: logarithmic √16 = 4, uniform
/// 8.5; λ = 0.5 gives 6.25. Four cascades at λ = 1 are powers of 2.
#[test]
fn practical_splits_blend_logarithmic_and_uniform() {
    assert_eq!(cascade_splits(1.0, 16.0, 2, 1.0), vec![1.0, 4.0, 16.0]);
    assert_eq!(cascade_splits(1.0, 16.0, 2, 0.0), vec![1.0, 8.5, 16.0]);
    assert_eq!(cascade_splits(1.0, 16.0, 2, 0.5), vec![1.0, 6.25, 16.0]);
    let log4 = cascade_splits(1.0, 16.0, 4, 1.0);
    for (got, want) in log4.iter().zip([1.0, 2.0, 4.0, 8.0, 16.0]) {
        assert!((got - want).abs() < 1e-12, "{log4:?}");
    }
}

/// The slice's sphere, by hand: corners `s · z` off the axis. With s = 1, z ∈ [1, 3]: the
/// centre at (1 + 3)(1 + 1)/2 = 4 lies past the far end, so the sphere is the far ring's,
/// centre 3, radius 3; with s = 0.5, z ∈ [2, 4]: centre 3 · 1.25 = 3.75, radius
/// √(1.75² + 1²) = √4.0625 to both rings.
#[test]
fn slice_spheres_touch_the_slice_corners() {
    assert_eq!(slice_sphere(1.0, 3.0, 1.0), (3.0, 3.0));
    let (z, r) = slice_sphere(2.0, 4.0, 0.5);
    assert_eq!(z, 3.75);
    assert!((r - 4.0625f64.sqrt()).abs() < 1e-12, "{r}");
    assert!((r - (0.25f64.powi(2) + 4.0).sqrt()).abs() < 1e-12, "the far ring: {r}");
}

/// Every point of the street the camera sees (the floor and the posts' height, through a
/// grid of pixels) lies in the core of some cascade (weight 1): no gap between cascades
/// leaves a receiver unshadowed.
#[test]
fn cascades_cover_the_view_without_gaps() {
    let scene = street(4, 2048);
    let views = views(&scene);
    let (w, h) = (scene.output.width, scene.output.height);
    let mut checked = 0;
    for j in (0..h).step_by(6) {
        for i in (0..w).step_by(6) {
            let (eye, d) = scene.camera.ray(w, h, i as f64 + 0.5, j as f64 + 0.5);
            for height in [0.0, 1.5, 3.0] {
                let t = (height - eye.y) / d.y;
                let x = eye + d * t;
                // On the street (the floor spans x, z in [-200, 200] × [-398, 2]).
                if !(t > 0.0 && x.x.abs() <= 200.0 && x.z <= 2.0 && x.z >= -398.0) {
                    continue;
                }
                let best = views.iter().map(|v| cascade_weight(v, x)).fold(0.0, f64::max);
                assert_eq!(best, 1.0, "the street's point {x} (pixel {i}, {j}) is in no cascade's core");
                checked += 1;
            }
        }
    }
    assert!(checked > 2000, "{checked} points checked");
}

/// GPU against the CPU rasteriser, four cascades over the street: the rasteriser renders the
/// same views and blends them with the Rust twins of the WGSL lookup.
#[test]
fn the_cpu_rasteriser_mirrors_the_gpu_cascades() {
    const MIRRORED: Tolerance =
        Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 0.002, threshold: 3 };
    let mut scene = street(4, 1024);
    (scene.output.width, scene.output.height) = (320, 180);
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
    let mut mask = shade::compare::interior_mask(&cpu, &cpu, 2);
    shade::compare::exclude_id_edges(&mut mask, &ids, cpu.width, 2);
    let stats = assert_close("cascades_cpu", &gpu, &cpu, Some(&mask), MIRRORED);
    println!("{stats}");
}

/// The far cascades: the street seen from above and down its length, so that most pixels lie
/// past the first cascade's slice (26 units), against the CPU rasteriser, at most 0.05 % of
/// pixels more than 3 steps apart (a lookup in the wrong cascade, or none, misplaces the
/// shadow of every post past the first slice).
#[test]
fn the_far_cascades_mirror_the_cpu_rasteriser() {
    const FAR: Tolerance =
        Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 5e-4, threshold: 3 };
    let mut scene = street(4, 1024);
    (scene.output.width, scene.output.height) = (320, 180);
    scene.camera.eye = DVec3::new(0.4, 14.0, 1.0);
    scene.camera.target = DVec3::new(0.0, 0.0, -90.0);
    let views = views(&scene);
    let far = (0..scene.output.width * scene.output.height)
        .filter(|i| {
            let (eye, d) = scene.camera.ray(
                scene.output.width,
                scene.output.height,
                (i % 320) as f64 + 0.5,
                (i / 320) as f64 + 0.5,
            );
            let t = -eye.y / d.y;
            t > 0.0 && cascade_weight(&views[0], eye + d * t) < 1.0
        })
        .count();
    assert!(far > 320 * 180 / 3, "only {far} pixels past the first cascade");
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
    let mut mask = shade::compare::interior_mask(&cpu, &cpu, 2);
    shade::compare::exclude_id_edges(&mut mask, &ids, cpu.width, 2);
    println!("{}", assert_close("far_cascades_cpu", &gpu, &cpu, Some(&mask), FAR));
}

/// Three suns of 3, 1 and 2 cascades (each its own path: the single map, the loop), the
/// first and last ending at `cascade_far` = 40 (past it their light is unshadowed), seen from
/// above down the street, against the CPU rasteriser (at most 0.05 % of pixels > 3 steps).
#[test]
fn mixed_cascade_counts_and_a_near_far_end_mirror_the_cpu_rasteriser() {
    const STRICT: Tolerance =
        Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 5e-4, threshold: 3 };
    let mut scene = street(3, 1024);
    (scene.output.width, scene.output.height) = (320, 180);
    scene.camera.eye = DVec3::new(0.4, 14.0, 1.0);
    scene.camera.target = DVec3::new(0.0, 0.0, -90.0);
    let sun = scene.lights[1].clone();
    for (count, direction, intensity) in [(1, DVec3::new(0.8, -0.6, -0.2), 0.4), (2, DVec3::new(0.3, -0.5, 0.9), 0.3)] {
        let mut light = sun.clone();
        if let shade::scene::Light::Directional { cascades, direction: d, intensity: i, .. } = &mut light {
            (cascades.count, *d, *i) = (count, direction, intensity);
        }
        scene.lights.push(light);
    }
    for light in &mut scene.lights {
        if let shade::scene::Light::Directional { cascades, .. } = light {
            cascades.far = (cascades.count > 1).then_some(40.0);
        }
    }
    let p = plan(&scene);
    assert_eq!(p.shadows.directionals, vec![(0, 3), (3, 1), (4, 2)]);
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
    let mut mask = shade::compare::interior_mask(&cpu, &cpu, 2);
    shade::compare::exclude_id_edges(&mut mask, &ids, cpu.width, 2);
    println!("{}", assert_close("mixed_cascades_cpu", &gpu, &cpu, Some(&mask), STRICT));
}

/// A scene that does not ask for cascades plans exactly one view for its directional light.
#[test]
fn one_cascade_is_one_map_over_the_scene() {
    let scene = street(1, 1024);
    let one = plan(&scene);
    assert_eq!(one.shadows.views.len(), 1);
    assert_eq!(one.shadows.directionals, vec![(0, 1)]);
    assert!(!one.features.cascades);
    assert!(plan(&street(3, 1024)).features.cascades);
}
