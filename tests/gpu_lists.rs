//! Cluster lists built on the GPU (`shaders/assign.wgsl`, `PlanOptions::assignment`): every
//! light that reaches a shaded point is in its cluster's GPU list (brute force, by hand:
//! `|x − p| < range`, and inside a spot's cone), the lists are the CPU's plus at most a few
//! lights on a margin, each ascending with its shadowed count, and the frame is the
//! CPU-assigned one bit for bit (a light outside its range or cone adds an exact 0). Lists
//! that outgrow their room are drawn again, never silently short.

use shade_test_common as common;

use glam::DVec3;
use shade::lighting::f64::Material;
use shade::plan::{Assignment, ClusterGrid, PlanOptions};
use shade::prepare::{Prepared, Request};
use shade::scene::{Camera, Light, Object, Shadow, Shape, Transform};
use shade::{Renderer, Scene};

fn request(assignment: Assignment) -> Request {
    Request::from(PlanOptions { assignment, ..Default::default() })
}

/// A floor, a sphere and a box under 300 ranged point lights and 150 ranged spots of cutoffs
/// 2° to 80° in every direction (past the uniform arrays, so storage lights, clustered), two
/// spots and a point light casting shadows.
fn spots_and_points() -> Scene {
    let mut scene = Scene::new("spots", Camera::looking_at(DVec3::new(0.0, 9.0, 12.0), DVec3::ZERO));
    scene.camera.far = 60.0;
    (scene.output.width, scene.output.height, scene.output.msaa) = (320, 200, 1);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::splat(0.4), 16.0));
    scene.objects.push(Object::new(Shape::Plane { size: 24.0 }, m, Transform::default()));
    let at = |t: DVec3| Transform { translate: t, ..Default::default() };
    scene.objects.push(Object::new(Shape::Sphere { radius: 1.5, segments: 48, rings: 24 }, m, at(DVec3::Y * 1.5)));
    scene.objects.push(Object::new(Shape::Cube { size: 2.0 }, m, at(DVec3::new(4.0, 1.0, -2.0))));
    let shadow = Shadow { enabled: true, resolution: 256, softness: 1 };
    // A deterministic scatter (golden-angle spiral), heights 0.3 … 3.
    let spiral = |k: usize, n: usize| {
        let (a, r) = (k as f64 * 2.399_963, 11.0 * ((k as f64 + 0.5) / n as f64).sqrt());
        DVec3::new(r * a.cos(), 0.3 + 2.7 * ((k * 7) % 10) as f64 / 10.0, r * a.sin())
    };
    for k in 0..300 {
        let shadow = Shadow { enabled: k == 0, ..shadow };
        let (position, color) = (spiral(k, 300), DVec3::new(1.0, 0.8, 0.6));
        scene.lights.push(Light::Point { position, color, intensity: 0.6, range: Some(1.0 + (k % 5) as f64), shadow });
    }
    for k in 0..150 {
        let direction = DVec3::new((k as f64 * 1.3).sin(), -1.0 - (k % 3) as f64, (k as f64 * 0.7).cos());
        scene.lights.push(Light::Spot {
            position: spiral(k * 2 + 1, 300) + DVec3::Y,
            direction,
            cutoff_deg: 2.0 + (k % 8) as f64 * 11.0,
            exponent: 2.0,
            color: DVec3::new(0.6, 0.8, 1.0),
            intensity: 1.5,
            range: Some(2.0 + (k % 4) as f64),
            inner_cutoff_deg: (k % 2 == 0).then_some(1.0),
            shadow: Shadow { enabled: k < 2, ..shadow },
            radius: 0.0,
        });
    }
    scene
}

/// A sphere seen from close by and a box behind it, no floor (so the grid's first depth slice
/// holds the sphere's front): 40 ranged point lights around it and 200 ranged spots aimed at it
/// (more spots than points in a cluster), a light between the eye and the sphere whose reach
/// crosses the near plane, and one past the box whose reach crosses the grid's far end.
fn close_spots() -> Scene {
    let mut scene = Scene::new("close spots", Camera::looking_at(DVec3::new(0.0, 3.0, 5.0), DVec3::ZERO));
    scene.camera.far = 20.0;
    (scene.output.width, scene.output.height, scene.output.msaa) = (240, 180, 1);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::splat(0.4), 16.0));
    scene.objects.push(Object::new(Shape::Sphere { radius: 1.5, segments: 48, rings: 24 }, m, Transform::default()));
    let at = Transform { translate: DVec3::new(2.5, 0.0, -3.0), ..Default::default() };
    scene.objects.push(Object::new(Shape::Cube { size: 2.0 }, m, at));
    let point = |position: DVec3, range: f64| Light::Point {
        position,
        color: DVec3::ONE,
        intensity: 0.5,
        range: Some(range),
        shadow: Shadow::default(),
    };
    for k in 0..40 {
        let a = k as f64 * 0.157;
        scene.lights.push(point(DVec3::new(2.0 * a.cos(), -1.0 + (k % 5) as f64 * 0.6, 2.0 * a.sin()), 1.5));
    }
    scene.lights.push(point(DVec3::new(0.0, 2.6, 4.3), 3.5));
    scene.lights.push(point(DVec3::new(2.5, 1.5, -3.8), 2.5));
    for k in 0..200 {
        let a = k as f64 * 2.399_963;
        let position = DVec3::new(2.4 * a.cos(), 1.8 * ((k % 7) as f64 / 6.0) - 0.6, 2.4 * a.sin());
        scene.lights.push(Light::Spot {
            position,
            direction: -position + DVec3::new(0.3 * a.sin(), 0.0, 0.3 * a.cos()),
            cutoff_deg: 5.0 + (k % 6) as f64 * 12.0,
            exponent: 1.0,
            color: DVec3::new(0.8, 0.7, 1.0),
            intensity: 0.8,
            range: Some(2.0 + (k % 3) as f64),
            inner_cutoff_deg: None,
            shadow: Shadow::default(),
            radius: 0.0,
        });
    }
    scene
}

/// The floor of `shade bench lights` under 1 024 lights (4-px tiles) and under 99 856 (2-px
/// tiles, the density sweep's last), the spots scene and the close one.
fn scenes() -> Vec<Scene> {
    use shade::scene::generate::lit_floor;
    let floor = lit_floor(99_856, (1024.0f64 / 99_856.0).sqrt(), 1280, 720);
    vec![lit_floor(1024, 1.0, 320, 180), floor, spots_and_points(), close_spots()]
}

/// Light `i` (a spot where `spot`) reaches `x`: by hand from the scene's own light.
fn reaches(set: &shade::lighting::f64::LightSet, spot: bool, i: usize, x: DVec3) -> bool {
    if spot {
        let l = &set.spots[i];
        let to = x - l.position;
        to.length() < l.range && to.normalize().dot(l.axis) > l.cos_cutoff
    } else {
        let l = &set.points[i];
        x.distance(l.position) < l.range
    }
}

/// Per occupied cluster, its GPU point and spot lists and shadowed counts.
type Lists = Vec<(Vec<u32>, Vec<u32>, u32)>;

fn gpu_lists(renderer: &mut Renderer, frame: &Prepared, grid: &ClusterGrid) -> Lists {
    let (cells, indices) = renderer.read_gpu_lists(frame).expect("reads back").expect("the GPU builds the lists");
    let tiles = (grid.tiles.0 * grid.tiles.1) as usize;
    let cpu_tiles: Vec<[u32; 4]> = grid.tile_cells.iter().map(|&[f, m]| [f, m, 0, 0]).collect();
    assert_eq!(&cells[..tiles], &cpu_tiles[..], "the tiles' records are the CPU's");
    cells[tiles..tiles + grid.occupied.len()]
        .iter()
        .map(|&[offset, points, spots, shadowed]| {
            let (o, p, s) = (offset as usize, points as usize, spots as usize);
            (indices[o..o + p].to_vec(), indices[o + p..o + p + s].to_vec(), shadowed)
        })
        .collect()
}

#[test]
fn gpu_lists_hold_every_light_that_reaches_and_draw_the_cpu_frame_bit_for_bit() {
    let mut renderer = common::renderer();
    for scene in scenes() {
        let name = format!("{} ({} lights)", scene.name, scene.lights.len());
        let cpu = renderer.prepare(&scene, &request(Assignment::Cpu)).expect("prepares");
        let gpu = renderer.prepare(&scene, &request(Assignment::Gpu)).expect("prepares");
        let (cpu_grid, grid) =
            (cpu.plan().clusters.as_ref().expect("clustered"), gpu.plan().clusters.as_ref().expect("clustered"));
        assert!(cpu_grid.gpu.is_none() && grid.gpu.is_some(), "{name}: the CPU's plan assigns, the GPU's leaves it");
        assert!(grid.indices.is_empty(), "{name}: no lists on the CPU");
        let set = &gpu.plan().lights;
        let lists = gpu_lists(&mut renderer, &gpu, grid);
        assert_eq!(lists.len(), cpu_grid.cells.len(), "{name}");
        // Each GPU list: ascending, the CPU's lights and a few more, its shadowed count right.
        let (mut cpu_total, mut extra) = (0, 0);
        for (c, (points, spots, shadowed)) in lists.iter().enumerate() {
            let (cpu_points, cpu_spots) = cpu_grid.lights_of(c);
            for (gpu_list, cpu_list, n) in [(points, cpu_points, set.points.len()), (spots, cpu_spots, set.spots.len())]
            {
                assert!(gpu_list.windows(2).all(|w| w[0] < w[1]), "{name}: cluster {c}'s list is not ascending");
                assert!(
                    gpu_list.last().is_none_or(|&i| (i as usize) < n),
                    "{name}: cluster {c} lists a light past {n}"
                );
                let lost: Vec<&u32> = cpu_list.iter().filter(|i| gpu_list.binary_search(i).is_err()).collect();
                assert!(
                    lost.is_empty(),
                    "{name}: cluster {c} ({:?}) lost lights {lost:?} of {n}",
                    cpu_grid.occupied[c]
                );
                cpu_total += cpu_list.len();
                extra += gpu_list.len() - cpu_list.len();
            }
            let below = |l: &[u32], n: usize| l.iter().filter(|&&i| (i as usize) < n).count() as u32;
            let expected = below(points, set.shadowed_points) | below(spots, set.shadowed_spots) << 16;
            assert_eq!(*shadowed, expected, "{name}: cluster {c}'s shadowed count");
        }
        assert!(extra * 100 <= cpu_total, "{name}: {extra} lights past the CPU's {cpu_total}");
        // Truth by brute force at shaded points: every light that reaches is listed.
        let mut checked = 0;
        for hit in shade::reference::raycast::sample_hits(gpu.scene(), 8) {
            let Some(c) = grid.cluster_of(hit.point) else { panic!("{name}: a shaded point in no cluster") };
            let (points, spots, _) = &lists[c];
            for (spot, listed, n) in [(false, points, set.points.len()), (true, spots, set.spots.len())] {
                for i in (0..n).filter(|&i| reaches(set, spot, i, hit.point)) {
                    assert!(
                        listed.binary_search(&(i as u32)).is_ok(),
                        "{name}: light {i} (spot {spot}) reaches {} unlisted",
                        hit.point
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{name}: only {checked} reaching lights checked");
        let a = renderer.draw(&cpu, &Default::default()).expect("draws").frame;
        let b = renderer.draw(&gpu, &Default::default()).expect("draws").frame;
        let differ = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| x != y).count();
        assert_eq!(differ, 0, "{name}: pixels differ between the CPU's and the GPU's lists");
        println!(
            "{name}: {} clusters, {cpu_total} listed by the CPU, {extra} more by the GPU, {checked} reaching lights checked",
            lists.len()
        );
    }
}

#[test]
fn lists_go_to_the_gpu_only_where_asked_or_the_device_is_a_gpu_and_every_light_has_a_range() {
    let mut renderer = common::renderer();
    let caps = renderer.capabilities();
    let info = renderer.context().adapter.get_info();
    assert_eq!(caps.gpu_assignment, info.device_type != wgpu::DeviceType::Cpu, "{info:?}");
    let scene = shade::scene::generate::lit_floor(1024, 1.0, 160, 90);
    let on_gpu = |r: &mut Renderer, scene: &Scene, a| {
        let frame = r.prepare(scene, &request(a)).expect("prepares");
        frame.plan().clusters.as_ref().expect("clustered").gpu.is_some()
    };
    assert_eq!(on_gpu(&mut renderer, &scene, Assignment::Auto), caps.gpu_assignment);
    assert!(!on_gpu(&mut renderer, &scene, Assignment::Cpu));
    assert!(on_gpu(&mut renderer, &scene, Assignment::Gpu));
    // One light without a range reaches every cluster: the CPU assigns (and decides).
    let mut unranged = scene.clone();
    let ranges = unranged.lights.iter_mut().filter_map(|l| match l {
        Light::Point { range, .. } => Some(range),
        _ => None,
    });
    ranges.take(1).for_each(|range| *range = None);
    assert!(!on_gpu(&mut renderer, &unranged, Assignment::Gpu));
    // `shade info`'s lines say where the lists are built, and what they hold: the CPU's count.
    let mut report = |a| renderer.prepare(&scene, &request(a)).expect("prepares").plan().light_report().join("\n");
    let (gpu, cpu) = (report(Assignment::Gpu), report(Assignment::Cpu));
    // 17 472 listed in the 2 762 clusters that hold the floor: 6.33 a cluster.
    assert!(
        gpu.contains("2762 clusters hold geometry; built on the GPU; a cluster lists 6.3 lights on average"),
        "{gpu}"
    );
    assert_eq!(gpu.replace("built on the GPU; ", ""), cpu);
}

#[test]
fn gpu_lists_past_their_room_are_drawn_again_with_room_for_them() {
    let mut renderer = common::renderer();
    let scene = shade::scene::generate::lit_floor(1024, 1.0, 320, 180);
    let cpu = renderer.prepare(&scene, &request(Assignment::Cpu)).expect("prepares");
    let gpu = renderer.prepare(&scene, &request(Assignment::Gpu)).expect("prepares");
    let reference = renderer.draw(&cpu, &Default::default()).expect("draws").frame;
    renderer.set_first_list_room(Some(64));
    let short = renderer.draw(&gpu, &Default::default()).expect("draws").frame;
    assert_eq!(renderer.list_redraws(), 1, "the short lists' frame is drawn again");
    assert!(short.pixels == reference.pixels, "the frame drawn again is the CPU-assigned one");
    // The room they needed is kept: the next frame fits at once.
    let again = renderer.draw(&gpu, &Default::default()).expect("draws").frame;
    assert_eq!(renderer.list_redraws(), 1);
    assert!(again.pixels == reference.pixels);
}

/// A small floor under 1 500 point lights that each reach all of it: every cluster lists them
/// all, so its list is far longer than any of the other scenes' (lavapipe ends an invocation's
/// loops after 65 535 iterations, which a per-cluster insertion sort of 1 500 passes).
#[test]
fn crowded_clusters_get_their_whole_lists_in_order() {
    let mut renderer = common::renderer();
    let mut scene = Scene::new("crowded", Camera::looking_at(DVec3::new(0.0, 3.0, 3.0), DVec3::ZERO));
    (scene.output.width, scene.output.height, scene.output.msaa) = (64, 48, 1);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.6), DVec3::splat(0.3), 8.0));
    scene.objects.push(Object::new(Shape::Plane { size: 4.0 }, m, Transform::default()));
    for k in 0..1500 {
        let a = k as f64 * 2.399_963;
        let position = DVec3::new(3.0 * a.cos(), 1.0 + (k % 11) as f64 * 0.1, 3.0 * a.sin());
        let color = DVec3::new(1.0, 0.9, 0.8);
        let shadow = Shadow::default();
        scene.lights.push(Light::Point { position, color, intensity: 0.001, range: Some(12.0), shadow });
    }
    let cpu = renderer.prepare(&scene, &request(Assignment::Cpu)).expect("prepares");
    let gpu = renderer.prepare(&scene, &request(Assignment::Gpu)).expect("prepares");
    let grid = gpu.plan().clusters.as_ref().expect("clustered");
    let cpu_grid = cpu.plan().clusters.as_ref().expect("clustered");
    let lists = gpu_lists(&mut renderer, &gpu, grid);
    let all: Vec<u32> = (0..1500).collect();
    for (c, (points, spots, shadowed)) in lists.iter().enumerate() {
        assert_eq!(cpu_grid.lights_of(c).0, &all[..], "cluster {c}: the CPU lists every light");
        assert!(
            points == &all && spots.is_empty() && *shadowed == 0,
            "cluster {c}: {} points, not in order",
            points.len()
        );
    }
    let a = renderer.draw(&cpu, &Default::default()).expect("draws").frame;
    let b = renderer.draw(&gpu, &Default::default()).expect("draws").frame;
    assert!(a.pixels == b.pixels, "the GPU's lists draw the CPU's frame");
    // Under a driver's loop limit of 1 000 iterations a fragment cannot loop over a cluster of
    // 1 500: the CPU's lists are refused as they are planned, the GPU's when their longest
    // lists are read back with the frame (1 500 lights and 64 for the loops of fixed count).
    // Never a frame that summed part of them.
    renderer.set_loop_limit(Some(1000));
    let message = |what: &str| {
        format!(
            "a fragment of this frame loops up to 1564 times ({what}), more than the 1000 loop iterations this driver \
             runs a shader invocation (llvmpipe ends its loops there): give the lights a range or use fewer of them"
        )
    };
    let refused = renderer.prepare(&scene, &request(Assignment::Cpu)).map(|_| ()).expect_err("refused");
    assert_eq!(refused.to_string(), message("1500 lights"));
    let refused = renderer.draw(&gpu, &Default::default()).map(|_| ()).expect_err("refused");
    assert_eq!(refused.to_string(), message("cluster lists of 1500 point and 0 spot lights built on the GPU, 0 more"));
    renderer.set_loop_limit(None);
    assert!(renderer.draw(&gpu, &Default::default()).expect("draws").frame.pixels == a.pixels);
}
