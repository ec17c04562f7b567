//! The shadow atlas: many shadowed lights at once (`shade::scene::generate::shadow_yard`, 32
//! point and 64 spot lights: 256 views), tiles packed by hand-worked rule, tiles sized by
//! screen coverage past the memory budget, maps in shared layers drawing what maps in
//! layers of their own draw (bit for bit), and the GPU against the CPU rasteriser, which
//! renders every view as a map of its own.

use shade_test_common as common;

use common::{Tolerance, assert_close};
use glam::DVec3;
use shade::Scene;
use shade::lighting::constants::MAX_SHADOW_VIEWS;
use shade::plan::{Atlas, Capabilities, FramePlan, PlanOptions, SHADOW_MEMORY_BUDGET, Tile, coverage_side};
use shade::prepare::Prepared;
use shade::reference::{Precision, rasterize_with_ids};
use shade::scene::generate::shadow_yard;
use shade::scene::{Light, Shadow};

fn plan(scene: &Scene, options: PlanOptions) -> FramePlan {
    Prepared::new(scene, &options.into(), &Capabilities::CPU).expect("prepares").plan().clone()
}

/// Sides 1024, 256, 256, 512, 1000 take slots 1024, 256, 256, 512, 1024. Largest first: the
/// two 1024s fill layers 0 and 1, the 512 the first quarter of layer 2, then the 256s the
/// next cells of that layer along the Z-order at 256-texel steps: the fourth and fifth,
/// (2, 0) and (3, 0), texels (512, 0) and (768, 0). 2 · 1024² + 512² + 2 · 256² needs 3 layers.
#[test]
fn tiles_pack_largest_first_along_the_z_order() {
    let atlas = Atlas::pack(&[1024, 256, 256, 512, 1000]);
    let tile = |layer, x, y| Tile { layer, x, y };
    assert_eq!((atlas.side, atlas.layers), (1024, 3));
    assert_eq!(atlas.tiles, vec![tile(0, 0, 0), tile(2, 512, 0), tile(2, 768, 0), tile(2, 0, 0), tile(1, 0, 0)]);
    // Equal sides: a layer each, in order (the map array before the atlas).
    let same = Atlas::pack(&[512; 3]);
    assert_eq!(same.tiles, vec![tile(0, 0, 0), tile(1, 0, 0), tile(2, 0, 0)]);
    assert_eq!(same.bytes(), 3 * 512 * 512 * 4);
}

/// Any mix of sides: every tile inside its layer, no two overlapping, and no more layers than
/// the slots' total area needs (the packing leaves no gap).
#[test]
fn packed_tiles_never_overlap_and_leave_no_gap() {
    let mut rng = shade::random::Rng::new(7);
    for _ in 0..200 {
        let n = 1 + (rng.unit() * 40.0) as usize;
        let sides: Vec<u32> = (0..n).map(|_| 16 << (rng.unit() * 6.0) as u32).collect();
        let atlas = Atlas::pack(&sides);
        let slot = |i: usize| sides[i].next_power_of_two();
        for (i, a) in atlas.tiles.iter().enumerate() {
            assert!(a.x + slot(i) <= atlas.side && a.y + slot(i) <= atlas.side && a.layer < atlas.layers);
            for (j, b) in atlas.tiles.iter().enumerate().skip(i + 1) {
                let apart = a.layer != b.layer
                    || a.x + slot(i) <= b.x
                    || b.x + slot(j) <= a.x
                    || a.y + slot(i) <= b.y
                    || b.y + slot(j) <= a.y;
                assert!(apart, "{sides:?}: tiles {i} {a:?} and {j} {b:?} overlap");
            }
        }
        let area: u64 = (0..n).map(|i| u64::from(slot(i)).pow(2)).sum();
        assert_eq!(u64::from(atlas.layers), area.div_ceil(u64::from(atlas.side).pow(2)), "{sides:?}");
    }
}

/// 32 shadowed point lights and 64 shadowed spots: 256 views, the capacity. At the default
/// 2048² a view the maps would need 4 GiB; tiles sized by screen coverage fit the budget.
#[test]
fn two_hundred_fifty_six_views_fit_sized_by_coverage() {
    let scene = shadow_yard(32, 64, 2048);
    let p = plan(&scene, PlanOptions::default());
    assert_eq!(p.shadows.views.len() as u32, MAX_SHADOW_VIEWS);
    assert!(p.shadows.atlas.bytes() <= SHADOW_MEMORY_BUDGET, "{} MiB", p.shadows.atlas.bytes() >> 20);
    let sides: Vec<u32> = p.shadows.views.iter().map(|v| v.resolution as u32).collect();
    assert!(sides.iter().all(|&s| s < 2048), "{sides:?}");
    println!("{}", p.shadow_report().expect("a report"));
    // The light's tiles as its coverage rule gives them (worked for one light below).
    let bounds = (DVec3::ZERO, 1.0);
    let lights: Vec<&Light> = scene.lights_in_order().filter(|l| l.casts_shadows()).collect();
    assert_eq!(sides[0], coverage_side(&scene, lights[0], bounds).min(2048));
}

/// A ranged light of range R at distance d > R in front of the camera covers a disc of
/// radius ρ = f R / √(d² − R²) pixels, f = (h / 2) / tan(fov / 2): with h = 360, fov 45°,
/// R = 6, d = 30: f = 434.56, ρ = 88.71, π ρ² = 24 724 px, √ = 157.2: a 256² tile. The same
/// light behind the camera covers nothing (the smallest tile, 64); one around the eye the
/// whole frame (√(640 · 360) = 480: 512).
#[test]
fn coverage_sides_by_hand() {
    let mut scene = shadow_yard(1, 0, 2048);
    let eye = scene.camera.eye;
    let forward = (scene.camera.target - eye).normalize();
    let light = |position: DVec3| Light::Point {
        shadow: Shadow::on(),
        position,
        color: DVec3::ONE,
        intensity: 1.0,
        range: Some(6.0),
    };
    let bounds = (DVec3::ZERO, 30.0);
    assert_eq!(coverage_side(&scene, &light(eye + forward * 30.0), bounds), 256);
    assert_eq!(coverage_side(&scene, &light(eye - forward * 30.0), bounds), 64);
    assert_eq!(coverage_side(&scene, &light(eye + forward * 3.0), bounds), 512);
    // Without a range, the scene's bounds: seen from 10 units off a sphere of radius 30 around the eye.
    scene.camera.eye = DVec3::new(0.0, 0.0, 10.0);
    let unranged =
        Light::Point { shadow: Shadow::on(), position: DVec3::ZERO, color: DVec3::ONE, intensity: 1.0, range: None };
    assert_eq!(coverage_side(&scene, &unranged, bounds), 512);
}

/// Maps in shared layers (tiles at offsets) draw what maps in layers of their own draw, bit
/// for bit: lights asking for 1024², 512² and 256² maps, so the small ones share a layer.
#[test]
fn tiles_in_shared_layers_draw_what_a_layer_each_draws() {
    let mut scene = shadow_yard(2, 3, 1024);
    (scene.output.width, scene.output.height) = (320, 180);
    let sides = [1024, 512, 256, 512, 256];
    for (light, side) in scene.lights.iter_mut().filter_map(Light::shadow_mut).zip(sides) {
        light.resolution = side;
    }
    let shared = plan(&scene, PlanOptions::default());
    assert!(shared.shadows.atlas.tiles.iter().any(|t| t.x > 0 || t.y > 0), "no tile at an offset");
    assert!(shared.shadows.atlas.layers < shared.shadows.views.len() as u32);
    let mut renderer = common::renderer();
    let draw = |renderer: &mut shade::Renderer, options: PlanOptions| {
        let frame = renderer.prepare(&scene, &options.into()).expect("prepares");
        renderer.draw(&frame, &Default::default()).expect("draws").frame
    };
    let packed = draw(&mut renderer, PlanOptions::default());
    let alone = draw(&mut renderer, PlanOptions { shadow_atlas: false, ..Default::default() });
    let differ = packed.pixels.iter().zip(&alone.pixels).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} pixels differ between the packed atlas and a layer per map");
}

/// The yard's 256 views (tiles sized by coverage, most of them sharing layers) on the GPU
/// against the CPU rasteriser, which renders each view as a map of its own at the tile's
/// resolution and reads it with the Rust twins of the lookup.
#[test]
fn the_atlas_on_the_gpu_matches_the_cpu_rasteriser() {
    const MIRRORED: Tolerance =
        Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 0.002, threshold: 3 };
    let mut scene = shadow_yard(32, 64, 2048);
    (scene.output.width, scene.output.height) = (320, 180);
    let tiles = plan(&scene, PlanOptions::default()).shadows.atlas.tiles;
    assert!(tiles.iter().filter(|t| t.x > 0 || t.y > 0).count() > 100, "tiles at offsets in shared layers");
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
    let mut mask = shade::compare::interior_mask(&cpu, &cpu, 2);
    shade::compare::exclude_id_edges(&mut mask, &ids, cpu.width, 2);
    let stats = assert_close("atlas_cpu", &gpu, &cpu, Some(&mask), MIRRORED);
    println!("{stats}");
}

/// A map whose view is unchanged but whose tile moved in the atlas (another light's map
/// shrank, so the packing changed) is drawn again: kept maps draw what a fresh renderer
/// draws. Ten spots asking for 512, 512 and eight 256: layers Z | A | B C D E | F G H I;
/// A shrinks to 256: Z | A B C D | E F G H | I, so I moves within the last layer, which holds
/// no other map, and the atlas keeps its size (a resized atlas redraws everything anyway).
#[test]
fn a_map_that_moved_in_the_atlas_is_drawn_again() {
    let mut scene = shadow_yard(0, 10, 512);
    (scene.output.width, scene.output.height) = (160, 90);
    let set = |scene: &mut Scene, sides: &[u32]| {
        for (light, &side) in scene.lights.iter_mut().filter_map(Light::shadow_mut).zip(sides) {
            light.resolution = side;
        }
    };
    set(&mut scene, &[512, 512, 256, 256, 256, 256, 256, 256, 256, 256]);
    let before = plan(&scene, PlanOptions::default()).shadows.atlas;
    let mut renderer = common::renderer();
    common::gpu(&mut renderer, &scene);
    set(&mut scene, &[512, 256, 256, 256, 256, 256, 256, 256, 256, 256]);
    let after = plan(&scene, PlanOptions::default()).shadows.atlas;
    assert_eq!((before.side, before.layers), (after.side, after.layers));
    assert_eq!((before.tiles[9], after.tiles[9]), (Tile { layer: 3, x: 256, y: 256 }, Tile { layer: 3, x: 0, y: 0 }));
    let kept = common::gpu(&mut renderer, &scene);
    let fresh = common::gpu(&mut common::renderer(), &scene);
    assert!(kept.pixels == fresh.pixels, "a moved tile was read where its map no longer is");
}

/// Each view draws only the casters that reach into its frustum and its light's range: the
/// yard's 256 views draw a small part of 256 × 65 caster draws, and the image is the one every
/// caster in every view draws, bit for bit (here no receiver sits at a range's very end).
#[test]
fn culling_casters_per_view_changes_no_pixel() {
    let mut scene = shadow_yard(32, 64, 2048);
    (scene.output.width, scene.output.height) = (320, 180);
    let all = PlanOptions { cull_shadow_casters: false, ..Default::default() };
    let (culled, every) = (plan(&scene, PlanOptions::default()), plan(&scene, all));
    let draws = |p: &FramePlan| p.shadows.casters.iter().map(Vec::len).sum::<usize>();
    assert_eq!(draws(&every), 256 * 65);
    println!("caster draws: {} culled, {} every", draws(&culled), draws(&every));
    assert!(draws(&culled) * 5 < draws(&every), "culling kept {} of {}", draws(&culled), draws(&every));
    let mut renderer = common::renderer();
    let mut draw = |options: PlanOptions| {
        let frame = renderer.prepare(&scene, &options.into()).expect("prepares");
        renderer.draw(&frame, &Default::default()).expect("draws").frame
    };
    let (a, b) = (draw(PlanOptions::default()), draw(all));
    let differ = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| x != y).count();
    assert_eq!(differ, 0, "{differ} pixels differ with every caster drawn");
    // The long street's cascades too.
    let street = shade::scene::generate::street(4, 1024);
    let (p, q) = (plan(&street, PlanOptions::default()), plan(&street, all));
    println!("street caster draws: {} culled, {} every", draws(&p), draws(&q));
    assert!(draws(&p) < draws(&q));
}
