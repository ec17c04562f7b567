//! Simulate only the effects a scene calls for: specialised shaders contain no
//! code for unused features (checked through naga), culling and specialisation
//! leave every pixel unchanged (bit-exact), and pipelines are cached per feature set.

use shade_test_common as common;

use glam::DVec3;
use shade::bench::{all_kinds, directional_only, many_lights_with_range, point_only};
use shade::plan::PlanOptions;
use shade::plan::{FeatureSet, Variant};
use shade::scene::Light;
use shade::shader::reach::{reachable_functions, specialized_module};
use shade::{Frame, Scene};

fn reachable(scene: &Scene) -> std::collections::BTreeSet<String> {
    let (module, _) = specialized_module(&FeatureSet::of(scene), &Variant::default()).expect("validates");
    reachable_functions(&module, "fs_main")
}

const SPOT_WORK: [&str; 2] = ["spot_incident", "spot_cone"];
const POINT_WORK: [&str; 2] = ["point_incident", "point_incident_unlimited"];
const SPECULAR_WORK: [&str; 4] = ["phong_lobe", "blinn_lobe", "reflectance", "accumulate"];

fn assert_absent(scene: &Scene, work: &[&str]) {
    let reach = reachable(scene);
    for f in work {
        assert!(!reach.contains(*f), "{}: the specialised shader still reaches {f}: {reach:?}", scene.name);
    }
}

fn assert_present(scene: &Scene, work: &[&str]) {
    let reach = reachable(scene);
    for f in work {
        assert!(reach.contains(*f), "{}: the specialised shader lost {f}: {reach:?}", scene.name);
    }
}

#[test]
fn specialised_shaders_contain_only_the_features_used() {
    let directional = directional_only();
    assert_absent(&directional, &SPOT_WORK);
    assert_absent(&directional, &POINT_WORK);
    assert_absent(&directional, &SPECULAR_WORK);
    assert_present(&directional, &["directional_incident", "accumulate_diffuse", "lambert"]);
    let point = point_only();
    assert_absent(&point, &SPOT_WORK);
    assert_absent(&point, &["directional_incident"]);
    // Without a range no point light is culled: a direct loop, no range window, no light list.
    assert_present(&point, &["point_incident_unlimited"]);
    assert_absent(&point, &["point_incident", "range_window"]);
    let source = shade::shader::forward_source(&FeatureSet::of(&point), &Variant::default());
    assert!(!source.contains("object.point_lights["), "no light-list indirection without ranges");
    let ranged = many_lights_with_range(4, 16);
    assert_present(&ranged, &["point_incident", "range_window"]);
    assert_absent(&ranged, &["point_incident_unlimited"]);
    let all = all_kinds();
    assert_present(&all, &SPOT_WORK);
    assert_present(&all, &POINT_WORK[1..]);
    assert_present(&all, &["phong_lobe", "reflectance", "directional_incident"]);
    // The generated source says so too: no spot loop at all without spot lights.
    let source = shade::shader::forward_source(&FeatureSet::of(&directional), &Variant::default());
    assert!(!source.contains("lights.spots[") && !source.contains("lights.points["));
}

/// Texture bindings and samples the specialised module holds.
fn texture_work(variant: &Variant) -> (usize, usize) {
    let (module, _) = specialized_module(&FeatureSet::of(&Scene::default_scene()), variant).expect("validates");
    let images = module
        .global_variables
        .iter()
        .filter(|(_, g)| matches!(module.types[g.ty].inner, naga::TypeInner::Image { .. }))
        .count();
    let samples = module
        .functions
        .iter()
        .flat_map(|(_, f)| f.expressions.iter())
        .filter(|(_, e)| matches!(e, naga::Expression::ImageSample { .. }))
        .count();
    (images, samples)
}

#[test]
fn untextured_draws_bind_and_sample_no_texture() {
    assert_eq!(texture_work(&Variant::default()), (0, 0), "plain variant");
    assert_eq!(texture_work(&Variant::gouraud()), (0, 0), "Gouraud variant");
    let colours = Variant { vertex_colors: true, ..Default::default() };
    assert_eq!(texture_work(&colours), (0, 0), "vertex colours alone sample nothing");
    let base = Variant { base_texture: true, ..Default::default() };
    assert_eq!(texture_work(&base), (1, 1), "base colour texture");
    let both = Variant { base_texture: true, emissive_texture: true, ..Default::default() };
    assert_eq!(texture_work(&both), (2, 2), "base and emissive textures");
    // Without vertex colours or textures, the vertex stage passes no extra attributes.
    let source = shade::shader::forward_source(&FeatureSet::of(&Scene::default_scene()), &Variant::default());
    assert!(!source.contains("@location(2) uv") && !source.contains("@location(3) color"));
    // Only masked draws may discard: the others hold no `discard` at all (naga's Kill).
    let kills = |variant: &Variant| {
        let (module, _) = specialized_module(&FeatureSet::of(&Scene::default_scene()), variant).expect("validates");
        module.functions.iter().map(|(_, f)| kill_statements(&f.body)).sum::<usize>()
            + module.entry_points.iter().map(|e| kill_statements(&e.function.body)).sum::<usize>()
    };
    assert_eq!(kills(&Variant::default()), 0, "an opaque draw discards nothing");
    assert_eq!(kills(&Variant { alpha: shade::plan::Alpha::Blend, ..Default::default() }), 0, "nor a blended one");
    assert_eq!(kills(&Variant { alpha: shade::plan::Alpha::Mask, ..Default::default() }), 1, "a masked draw discards");
}

/// `discard` statements in a naga block, nested blocks included.
fn kill_statements(block: &naga::Block) -> usize {
    block
        .iter()
        .map(|s| match s {
            naga::Statement::Kill => 1,
            naga::Statement::Block(b) => kill_statements(b),
            naga::Statement::If { accept, reject, .. } => kill_statements(accept) + kill_statements(reject),
            naga::Statement::Loop { body, continuing, .. } => kill_statements(body) + kill_statements(continuing),
            naga::Statement::Switch { cases, .. } => cases.iter().map(|c| kill_statements(&c.body)).sum(),
            _ => 0,
        })
        .sum()
}

fn render(scene: &Scene, options: PlanOptions) -> Frame {
    let mut r = common::renderer();
    r.render_with(scene, &options.into(), &Default::default()).unwrap_or_else(|e| panic!("{}: {e}", scene.name)).frame
}

fn assert_bit_exact(what: &str, a: &Frame, b: &Frame) {
    let differing = a.pixels.iter().zip(&b.pixels).filter(|(x, y)| x != y).count();
    assert_eq!(differing, 0, "{what}: {differing} pixels differ");
}

#[test]
fn specialisation_and_culling_leave_the_image_unchanged() {
    let mut scenes = vec![directional_only(), point_only(), all_kinds(), many_lights_with_range(8, 40)];
    for s in &mut scenes {
        s.output.width = 160;
        s.output.height = 120;
    }
    for scene in &scenes {
        let culled = render(scene, PlanOptions::default());
        let unculled = render(scene, PlanOptions { cull_lights: false, ..Default::default() });
        let everything = render(scene, PlanOptions { everything: true, cull_lights: false, ..Default::default() });
        assert_bit_exact(&format!("{}: culled vs not", scene.name), &culled, &unculled);
        assert_bit_exact(&format!("{}: specialised vs everything", scene.name), &culled, &everything);
        let unspecialised = render(scene, PlanOptions { unspecialised: true, ..Default::default() });
        assert_bit_exact(&format!("{}: specialised vs unspecialised", scene.name), &culled, &unspecialised);
    }
}

/// The unspecialised baseline is what a renderer without specialisation runs: its loops
/// are bounded by counts read at run time and the lobe sits behind a run-time branch.
#[test]
fn the_unspecialised_baseline_reads_counts_and_branches_at_run_time() {
    let f = FeatureSet::of(&point_only()).unspecialised();
    let source = shade::shader::forward_source(&f, &Variant::default());
    assert!(source.contains("min(camera.directionals, "), "directional loop bounded by the uploaded count");
    assert!(source.contains("k < min(object.light_counts.x, "), "point loop bounded by the list's count");
    assert!(source.contains("if has_specular {"), "the lobe behind a run-time branch");
    specialized_module(&f, &Variant::default()).expect("validates");
}

#[test]
fn culling_really_drops_lights() {
    let scene = many_lights_with_range(8, 40);
    let frame = shade::prepare::Prepared::new(&scene, &Default::default(), &Default::default()).expect("prepares");
    let plan = frame.plan();
    let lists: Vec<_> = plan.objects.iter().map(|o| &o.lights).collect();
    let mean = lists.iter().map(|l| l.points.len()).sum::<usize>() as f64 / lists.len() as f64;
    assert!(mean < 8.0, "each tile should see a few of the 40 lights, sees {mean:.1} on average");
    assert!(lists.iter().any(|l| !l.points.is_empty()));
}

#[test]
fn pipelines_are_cached_per_feature_set() {
    let mut r = common::renderer();
    let mut scene = all_kinds();
    scene.output.width = 64;
    scene.output.height = 48;
    r.render(&scene).expect("renders");
    assert_eq!(r.pipelines_compiled(), 1);
    // Changing values (a slider) never recompiles.
    if let Light::Point { intensity, .. } = &mut scene.lights[1] {
        *intensity = 3.0;
    }
    scene.materials[0].material.shininess = 200.0;
    scene.camera.eye = DVec3::new(1.0, 2.0, 5.0);
    r.render(&scene).expect("renders");
    assert_eq!(r.pipelines_compiled(), 1, "a value change recompiled");
    // A new feature compiles once, and going back costs nothing.
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::Y * 3.0,
        color: DVec3::ONE,
        intensity: 1.0,
        range: None,
    });
    r.render(&scene).expect("renders");
    r.render(&scene).expect("renders");
    assert_eq!(r.pipelines_compiled(), 2);
    scene.lights.pop();
    r.render(&scene).expect("renders");
    assert_eq!(r.pipelines_compiled(), 2);
}

#[test]
fn meshes_are_built_once_while_their_shape_is_unchanged() {
    let mut r = common::renderer();
    let mut scene = Scene::default_scene();
    (scene.output.width, scene.output.height) = (64, 48);
    let first = r.render(&scene).expect("renders");
    r.render(&scene).expect("renders");
    assert_eq!((r.meshes_built(), r.meshes_cached()), (1, 1), "the second frame builds nothing");
    // Values change, geometry does not: nothing is rebuilt, and the image follows the values.
    scene.materials[0].material.shininess = 200.0;
    scene.objects[0].transform.translate = DVec3::new(0.2, 0.0, 0.0);
    let moved = r.render(&scene).expect("renders");
    assert_eq!(r.meshes_built(), 1);
    assert_ne!(first.pixels, moved.pixels);
    // A new tessellation is a new mesh; the old one is let go after the frame.
    scene.objects[0].shape = shade::scene::Shape::Sphere { radius: 1.0, segments: 32, rings: 16 };
    r.render(&scene).expect("renders");
    assert_eq!((r.meshes_built(), r.meshes_cached()), (2, 1));
    // And the cached frame is the frame a fresh renderer draws.
    let fresh = common::renderer().render(&scene).expect("renders");
    assert_bit_exact("cached vs fresh", &r.render(&scene).expect("renders"), &fresh);
}

/// A floor (per pixel), a Gouraud sphere, a ray-cast sphere and a Gouraud torus under a
/// shadowed spot aimed at the ray-cast sphere (its cone misses the torus), a point light of
/// range 1.2 beside the Gouraud sphere (out of the others' reach), an unranged point light and
/// a directional one: every list culls something, by range or cone only.
fn ranged_gouraud_and_raycast() -> Scene {
    use shade::lighting::f64::Material;
    use shade::scene::{Camera, Object, Shading, Shadow, Shape, Transform};
    let mut scene = Scene::new("ranged", Camera::looking_at(DVec3::new(0.0, 3.0, 7.0), DVec3::ZERO));
    (scene.output.width, scene.output.height, scene.output.msaa) = (160, 120, 1);
    let m = scene.add_material("m", Material::phong(DVec3::new(0.6, 0.4, 0.3), DVec3::splat(0.5), 40.0));
    let at = |x: f64, y: f64| Transform { translate: DVec3::new(x, y, 0.0), ..Default::default() };
    scene.objects.push(Object::new(Shape::Plane { size: 10.0 }, m, at(0.0, -1.0)));
    let sphere = Shape::Sphere { radius: 0.8, segments: 32, rings: 16 };
    for (x, shading) in [(-2.2, Shading::Gouraud), (0.0, Shading::Raycast)] {
        let mut o = Object::new(sphere.clone(), m, at(x, 0.0));
        o.shading = shading;
        scene.objects.push(o);
    }
    let mut torus = Object::new(Shape::Torus { major: 0.7, minor: 0.25, segments: 32, rings: 16 }, m, at(2.3, 0.0));
    torus.shading = Shading::Gouraud;
    scene.objects.push(torus);
    let (shadow, color) = (Shadow::default(), DVec3::ONE);
    let near = DVec3::new(-2.6, 1.2, 0.6);
    scene.lights.push(Light::Point { shadow, position: near, color, intensity: 3.0, range: Some(1.2) });
    scene.lights.push(Light::Point {
        shadow,
        position: DVec3::new(1.0, 4.0, 3.0),
        color,
        intensity: 20.0,
        range: None,
    });
    scene.lights.push(Light::Spot {
        shadow: Shadow::on(),
        position: DVec3::new(0.0, 4.0, 1.0),
        direction: DVec3::new(0.0, -4.0, -1.0),
        cutoff_deg: 14.0,
        exponent: 2.0,
        color,
        intensity: 25.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    });
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow,
        direction: DVec3::new(-1.0, -1.0, -0.5),
        color,
        intensity: 0.4,
    });
    scene
}

/// The light-list fix: a Gouraud or ray-cast object whose list drops only exact zeros (range
/// windows of 0, spot factors of 0) reads the whole uniform arrays instead — a planning
/// decision (`Variant::light_arrays`, its list every light) that leaves every pixel's bits as
/// they are; a per-pixel object keeps its list.
#[test]
fn gouraud_and_raycast_objects_read_the_arrays_for_exact_lists_with_the_same_bits() {
    let scene = ranged_gouraud_and_raycast();
    let without = PlanOptions { arrays_for_exact_lists: false, ..Default::default() };
    let plan = |options: PlanOptions| {
        let request = options.into();
        shade::prepare::Prepared::new(&scene, &request, &Default::default()).expect("prepares").plan().clone()
    };
    let (fixed, listed) = (plan(PlanOptions::default()), plan(without));
    // Without the fix the lists cull: the ranged light reaches only the Gouraud sphere (and the
    // floor), the spot's cone misses the torus.
    let counts =
        |p: &shade::plan::FramePlan, i: usize| (p.objects[i].lights.points.len(), p.objects[i].lights.spots.len());
    assert_eq!(counts(&listed, 1), (2, 0), "Gouraud sphere: both points, the spot's cone misses it");
    assert_eq!(counts(&listed, 2), (1, 1), "ray-cast sphere: the unranged point and the spot");
    assert_eq!(counts(&listed, 3), (1, 0), "torus: the unranged point only");
    assert!(listed.objects.iter().all(|o| !o.variant.light_arrays));
    let arrays: Vec<bool> = fixed.objects.iter().map(|o| o.variant.light_arrays).collect();
    assert_eq!(arrays, [false, true, true, true], "the floor (per pixel) keeps its list");
    for i in 1..4 {
        assert_eq!(counts(&fixed, i), (2, 1), "object {i} evaluates every light");
    }
    let source = shade::shader::forward_source(&fixed.features, &fixed.objects[1].variant);
    assert!(!source.contains("object.point_lights[") && !source.contains("object.spot_lights["), "no list read");
    let source = shade::shader::forward_source(&listed.features, &listed.objects[1].variant);
    assert!(source.contains("object.point_lights[") && source.contains("object.spot_lights["), "without: lists read");
    assert!(fixed.light_report().iter().any(|l| l.starts_with("whole arrays instead of lists: objects 1, 2, 3 ")));
    let a = render(&scene, PlanOptions::default());
    let b = render(&scene, without);
    assert_bit_exact("arrays vs lists", &a, &b);
    assert!(a.pixels.iter().any(|p| p[0] > 0.05), "lit");
}

/// A list that leaves out a light reaching the sphere does not drop only zeros; the list
/// culled by range and cone does.
#[test]
fn a_list_drops_only_zeros_when_it_is_the_range_and_cone_list() {
    use shade::plan::{LightList, LightReach};
    let scene = ranged_gouraud_and_raycast();
    let set = scene.light_set();
    let (centre, radius) = (DVec3::new(2.3, 0.0, 0.0), 0.95);
    let exact = LightList::reaching(&set, &LightReach::ranges(&set), centre, radius);
    assert_eq!((exact.points.len(), exact.spots.len()), (1, 0), "the unranged point only");
    assert!(exact.drops_only_zeros(&set, centre, radius));
    let short = LightList::new(&set, Vec::new(), Vec::new());
    assert!(!short.drops_only_zeros(&set, centre, radius), "the unranged point reaches it");
}
