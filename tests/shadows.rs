//! Shadows: GPU against the CPU rasteriser (which renders the same shadow maps and reads
//! them through the same lookup) and against exact shadow rays; no acne on lit surfaces,
//! no light leaking at contact points, and no shadow work for lights that do not ask.

use shade_test_common as common;

use common::{Tolerance, assert_close};
use shade::compare::{compare, interior_mask};
use shade::reference::{Precision, rasterize_with_ids, raycast};
use shade::scene::{Light, Shadow};
use shade::{Frame, Scene};
use std::path::Path;

/// GPU vs CPU rasteriser with shadows: differences come from f32 against f64 in the lookup
/// (a filter tap's comparison can flip where a receiver meets its occluder) and at the
/// rims of objects.
const MIRRORED: Tolerance =
    Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 0.002, threshold: 3 };

fn example(kind: &str, width: u32, height: u32) -> Scene {
    let path = format!("{}/assets/scenes/shadows_{kind}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    scene.output.width = width;
    scene.output.height = height;
    scene
}

fn with_shadows(mut scene: Scene, on: bool) -> Scene {
    for light in &mut scene.lights {
        if let Some(s) = light.shadow_mut() {
            s.enabled = on;
        }
    }
    scene
}

/// Pixels away from object silhouettes in both images (by object id, 2 px).
fn interior(frame: &Frame, ids: &[u32]) -> Vec<bool> {
    let mut mask = interior_mask(frame, frame, 2);
    shade::compare::exclude_id_edges(&mut mask, ids, frame.width, 2);
    mask
}

#[test]
fn gpu_matches_the_cpu_rasteriser_for_each_light_kind() {
    let mut renderer = common::renderer();
    for kind in ["directional", "spot", "point"] {
        let scene = example(kind, 400, 250);
        let gpu = common::gpu(&mut renderer, &scene);
        let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
        let stats = assert_close(&format!("shadows_{kind}"), &gpu, &cpu, Some(&interior(&cpu, &ids)), MIRRORED);
        println!("{kind}: {stats}");
    }
}

/// The floor alone, lit at a steep angle by each kind of light with shadows on: nothing
/// occludes it, so every lookup must find it lit and the image must be the unshadowed
/// one to the bit. Acne (the floor shadowing itself) would darken pixels here.
#[test]
fn unoccluded_surfaces_are_exactly_unshadowed_no_acne() {
    let mut renderer = common::renderer();
    for kind in ["directional", "spot", "point"] {
        for softness in [0, 1, 3] {
            let mut scene = example(kind, 320, 200);
            scene.objects.truncate(1);
            for light in &mut scene.lights {
                match light {
                    Light::Directional { direction, .. } => *direction = glam::DVec3::new(-1.0, -0.3, -0.4),
                    Light::Spot { position, .. } => position.y = 1.2,
                    Light::Point { position, .. } => *position = glam::DVec3::new(3.0, 0.6, 1.0),
                    Light::Ambient { .. } | Light::Rect { .. } | Light::Disc { .. } | Light::Sphere { .. } => {}
                }
                if let Some(s) = light.shadow_mut() {
                    s.softness = softness;
                }
            }
            let shadowed = common::gpu(&mut renderer, &scene);
            let plain = common::gpu(&mut renderer, &with_shadows(scene.clone(), false));
            let differ = shadowed.pixels.iter().zip(&plain.pixels).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "{kind}, softness {softness}: {differ} pixels of the lone floor are shadowed (acne)");
        }
    }
}

/// GPU shadow maps against exact shadow rays (the analytic ray-caster) on the example
/// scenes: away from silhouettes, pixels differ only along shadow edges (the filter's
/// width, a texel or two), and nowhere is the GPU much brighter than the exact image
/// where that is in shadow: light does not leak at contact points.
#[test]
fn shadow_maps_agree_with_exact_shadow_rays_without_leaks() {
    let mut renderer = common::renderer();
    for kind in ["directional", "spot", "point"] {
        let mut scene = example(kind, 400, 250);
        for o in &mut scene.objects {
            if let shade::scene::Shape::Sphere { segments, rings, .. } = &mut o.shape {
                (*segments, *rings) = (256, 128);
            }
        }
        let gpu = common::gpu(&mut renderer, &scene);
        let exact = raycast(&scene);
        let (_, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
        let mask = interior(&gpu, &ids);
        let stats = compare(&gpu, &exact, Some(&mask), 8);
        // Leaks: exact is in shadow (dark) where the GPU is lit, by more than a quarter of the light.
        let leaks = leaks(&gpu, &exact, &mask);
        println!("{kind}: {stats}\nleaks {leaks}");
        let over = stats.pixels_over_threshold as f64 / stats.pixels as f64;
        assert!(over < 0.01, "{kind}: {:.2} % of pixels differ from exact shadows by > 8 steps", over * 100.0);
        assert!(leaks < 20, "{kind}: {leaks} pixels lit on the GPU are in exact shadow");
    }
}

/// Pixels where `gpu` is brighter than `exact` by more than a quarter of `exact`'s
/// brightest neighbourhood step: light where exact shadow rays find an occluder.
fn leaks(gpu: &Frame, exact: &Frame, mask: &[bool]) -> usize {
    let w = gpu.width as usize;
    let luma = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    (0..gpu.pixels.len())
        .filter(|&i| mask[i])
        .filter(|&i| {
            // Brighter than every exact pixel within 2 px: not a filter-width shift of an edge.
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            let g = luma(&gpu.pixels[i]);
            let neighbourhood = (-2..=2).flat_map(|dy| (-2..=2).map(move |dx| (x + dx, y + dy)));
            let brightest = neighbourhood
                .filter(|&(x, y)| x >= 0 && y >= 0 && x < w as i64 && y < gpu.height as i64)
                .map(|(x, y)| luma(&exact.pixels[y as usize * w + x as usize]))
                .fold(0.0f32, f32::max);
            g > brightest * 1.25 + 0.02
        })
        .count()
}

/// A scene without shadowed lights encodes no shadow pass; shadowed lights encode one
/// pass per view: 1 for a directional or narrow spot light, 6 for a point light.
#[test]
fn shadow_passes_only_for_lights_that_ask() {
    let mut renderer = common::renderer();
    let plain = with_shadows(example("directional", 64, 40), false);
    common::gpu(&mut renderer, &plain);
    common::gpu(&mut renderer, &Scene::default_scene());
    assert_eq!(renderer.shadow_passes(), 0, "no light casts shadows, yet shadow passes were encoded");
    for (kind, views) in [("directional", 1), ("spot", 1), ("point", 6)] {
        let before = renderer.shadow_passes();
        common::gpu(&mut renderer, &example(kind, 64, 40));
        assert_eq!(renderer.shadow_passes() - before, views, "{kind}");
    }
    // The shader of a scene without shadows holds no shadow code at all.
    let f = shade::plan::FeatureSet::of(&plain);
    let (module, _) = shade::shader::reach::specialized_module(&f, &Default::default()).expect("validates");
    let reachable = shade::shader::reach::reachable_functions(&module, "fs_main");
    assert!(!reachable.iter().any(|f| f.contains("shadow") || f.contains("visibility")), "{reachable:?}");
    assert!(module.global_variables.iter().all(|(_, g)| !g.name.as_deref().unwrap_or("").contains("shadow")));
    let f = shade::plan::FeatureSet::of(&example("point", 64, 40));
    let (module, _) = shade::shader::reach::specialized_module(&f, &Default::default()).expect("validates");
    assert!(shade::shader::reach::reachable_functions(&module, "fs_main").contains("view_visibility"));
}

#[test]
fn default_shadow_settings() {
    assert_eq!(Shadow::default(), Shadow { enabled: false, resolution: 2048, softness: 1 });
}

/// Every path at once: two shadowed point lights (one with a range, so light lists are
/// culled) beside an unshadowed one, a spot wider than 60° (a cube of views) beside a
/// narrow one, two directional lights of which one casts; flat, Gouraud and ray-cast
/// objects; a blended object (which casts no shadow) and a mirrored one.
#[test]
fn every_shadow_path_matches_the_cpu_rasteriser() {
    let text = r#"
[output]
width = 360
height = 240

[camera]
eye = [0.5, 3.0, 7.0]
target = [0.0, 0.5, 0.0]

[materials.floor]
diffuse = [0.7, 0.7, 0.7]
[materials.shiny]
diffuse = [0.6, 0.4, 0.3]
specular = [0.5, 0.5, 0.5]
shininess = 30.0
[materials.glass]
diffuse = [0.3, 0.5, 0.8]
alpha = "blend"
opacity = 0.5

[[lights]]
kind = "ambient"
color = [0.05, 0.05, 0.05]
[[lights]]
kind = "point"
position = [2.0, 3.0, 1.0]
intensity = 8.0
shadows = true
shadow_resolution = 512
[[lights]]
kind = "point"
position = [-2.0, 2.5, 2.0]
intensity = 6.0
range = 9.0
shadows = true
shadow_resolution = 512
shadow_softness = 0
[[lights]]
kind = "point"
position = [0.0, 4.0, -2.0]
intensity = 3.0
[[lights]]
kind = "spot"
position = [0.0, 3.5, 0.5]
direction = [0.0, -1.0, 0.0]
cutoff = 70.0
intensity = 6.0
shadows = true
shadow_resolution = 512
shadow_softness = 2
[[lights]]
kind = "spot"
position = [-3.0, 3.0, -1.0]
direction = [1.0, -1.0, 0.4]
cutoff = 25.0
inner_cutoff = 15.0
intensity = 10.0
range = 12.0
shadows = true
shadow_resolution = 1024
[[lights]]
kind = "directional"
direction = [0.3, -1.0, -0.5]
intensity = 0.3
shadows = true
shadow_resolution = 1024
shadow_softness = 3
[[lights]]
kind = "directional"
direction = [-0.5, -1.0, 0.2]
intensity = 0.2

[[objects]]
shape = "plane"
size = 8.0
material = "floor"
[[objects]]
shape = "sphere"
radius = 0.7
material = "shiny"
shading = "raycast"
translate = [-1.2, 0.7, 0.3]
[[objects]]
shape = "torus"
major = 0.5
minor = 0.2
material = "shiny"
shading = "gouraud"
translate = [1.3, 0.2, 0.8]
[[objects]]
shape = "cube"
size = 0.8
material = "shiny"
shading = "flat"
translate = [0.6, 0.4, -0.9]
rotate = [0.0, 25.0, 0.0]
scale = [-1.0, 1.0, 1.0]
[[objects]]
shape = "sphere"
radius = 0.4
material = "glass"
translate = [0.0, 1.8, 0.6]
"#;
    let scene =
        Scene::from_toml_str(text, "<every_shadow_path>", "every_shadow_path").unwrap_or_else(|e| panic!("{e}"));
    let f = shade::plan::FeatureSet::of(&scene);
    assert_eq!((f.shadowed_points, f.shadowed_spots, f.shadowed_directionals), (2, 2, 1));
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &scene);
    let (cpu, ids) = rasterize_with_ids(&scene, Precision::F64).expect("prepares");
    let stats = assert_close("shadows_every_path", &gpu, &cpu, Some(&interior(&cpu, &ids)), MIRRORED);
    println!("{stats}");
    // 6 + 6 point views, 6 for the wide spot, 1 narrow spot, 1 directional.
    assert_eq!(renderer.shadow_passes(), 20);
}

/// `shade render --shadows` turns shadows on for every light that can cast (glTF lights
/// carry no shadow setting), `--set lights[N].shadows=false` off for one (after it): each
/// writes the image the library renders for the edited scene.
#[test]
fn the_cli_turns_shadows_on_and_off() {
    let dir = common::output_dir("shadows_cli");
    std::fs::create_dir_all(&dir).expect("output folder");
    let source = format!("{}/assets/scenes/shadows_spot.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&source).expect("reads the example");
    // The same scene without its shadow setting, as a glTF file would come.
    let path = dir.join("unshadowed.toml").display().to_string();
    std::fs::write(&path, text.replace("shadows = true", "")).expect("writes the copy");
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_shade"))
            .args(["render", &path, "-q", "--width", "160", "--height", "100", "-o"])
            .arg(&out)
            .args(extra)
            .output()
            .expect("shade runs");
        assert!(run.status.success(), "shade render {extra:?} failed: {}", String::from_utf8_lossy(&run.stderr));
        image::open(&out).expect("decodes").to_rgb8()
    };
    let expected = |on: bool| {
        let scene = with_shadows(example("spot", 160, 100), on);
        let frame = common::gpu(&mut common::renderer(), &scene);
        let png = dir.join(format!("expected_{on}.png"));
        frame.save(&png).expect("saves");
        image::open(&png).expect("decodes").to_rgb8()
    };
    let off = render("off.png", &[]);
    assert!(off == expected(false), "the scene without `shadows` is not the unshadowed image");
    let on = render("on.png", &["--shadows"]);
    assert!(on == expected(true), "--shadows is not the shadowed image");
    // --set edits come after --shadows: they have the last word.
    let set_off = render("set_off.png", &["--shadows", "--set", "lights[1].shadows=false"]);
    assert!(set_off == off && on != off);
}

/// Alpha-masked casters cast the shadow of what their mask keeps: the textured example's
/// stencil panel (a cut-out texture) with shadows on, GPU against the CPU rasteriser
/// (which decides a masked caster's coverage per texel as the shadow pass does), and its
/// shadow lets light through the cut-outs (more light than an opaque panel's).
#[test]
fn masked_casters_cast_the_shadow_of_their_mask() {
    let path = format!("{}/assets/scenes/textured.toml", env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    (scene.output.width, scene.output.height) = (320, 200);
    // The point light behind the panel, so that its shadow falls towards the camera.
    if let Light::Point { position, .. } = &mut scene.lights[1] {
        *position = glam::DVec3::new(0.3, 3.0, -3.5);
    }
    let scene = with_shadows(scene, true);
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, &scene);
    let reference = common::Reference::new(&renderer, &scene, Precision::F64);
    let (cpu, ids) = (reference.frame().clone(), reference.traced.objects.clone());
    // Texture filtering adds its own rounding (8-bit sub-texel weights), as in tests/textures.rs.
    let textured = Tolerance { mean_steps: 0.25, p99_steps: 2, max_steps: 255, over_fraction: 0.004, threshold: 3 };
    let mut mask = interior(&cpu, &ids);
    mask.iter_mut().zip(reference.interior(&gpu, 0)).for_each(|(m, i)| *m &= i);
    let stats = assert_close("shadows_masked", &gpu, &cpu, Some(&mask), reference.texture_tolerance(textured));
    println!("{stats}");
    // Light on the floor (object 0) where the floor is seen in both images.
    let mut opaque = scene.clone();
    let stencil = opaque.materials.iter_mut().find(|m| m.name == "stencil").expect("the stencil material");
    stencil.alpha = shade::scene::AlphaMode::Opaque;
    let (_, opaque_ids) = rasterize_with_ids(&opaque, Precision::F64).expect("prepares");
    let floor: Vec<bool> = ids.iter().zip(&opaque_ids).map(|(a, b)| *a == 0 && *b == 0).collect();
    let light = |frame: &Frame| {
        frame.pixels.iter().zip(&floor).filter(|(_, f)| **f).map(|(p, _)| (p[0] + p[1] + p[2]) as f64).sum::<f64>()
    };
    let unshadowed = light(&common::gpu(&mut renderer, &with_shadows(scene.clone(), false)));
    let (masked, solid) = (light(&gpu), light(&common::gpu(&mut renderer, &opaque)));
    println!("floor light: unshadowed {unshadowed:.0}, masked panel {masked:.0}, opaque panel {solid:.0}");
    assert!(masked > solid * 1.01 && masked < unshadowed, "floor light: masked {masked}, opaque panel {solid}");
}

/// The last frame's shadow maps serve while lights and casters are unchanged: moving the
/// camera or changing a colour encodes no shadow pass and draws what a fresh renderer
/// draws; moving a light or a caster, or changing a masked caster's cutoff, renders them again.
#[test]
fn shadow_maps_are_reused_while_lights_and_casters_are_unchanged() {
    let mut renderer = common::renderer();
    let scene = example("spot", 200, 125);
    common::gpu(&mut renderer, &scene);
    let passes = |r: &shade::Renderer| r.shadow_passes();
    assert_eq!(passes(&renderer), 1);
    let mut moved_camera = scene.clone();
    moved_camera.camera.eye.x += 0.7;
    moved_camera.materials[1].material.diffuse = glam::DVec3::new(0.2, 0.8, 0.3);
    let reused = common::gpu(&mut renderer, &moved_camera);
    assert_eq!(passes(&renderer), 1, "a camera move or a colour change re-rendered the shadow maps");
    let fresh = common::gpu(&mut common::renderer(), &moved_camera);
    assert!(reused.pixels == fresh.pixels, "reused shadow maps draw a different image");
    let mut moved_light = moved_camera.clone();
    if let Light::Spot { position, .. } = &mut moved_light.lights[1] {
        position.x += 0.1;
    }
    common::gpu(&mut renderer, &moved_light);
    assert_eq!(passes(&renderer), 2, "a moved light kept stale maps");
    let mut moved_object = moved_light.clone();
    moved_object.objects[2].transform.translate.y += 0.05;
    common::gpu(&mut renderer, &moved_object);
    assert_eq!(passes(&renderer), 3, "a moved caster kept stale maps");
    let recording = shade::gpu::Recording { reuse_shadows: false, ..Default::default() };
    renderer.render_with(&moved_object, &Default::default(), &recording).expect("renders");
    assert_eq!(passes(&renderer), 4, "reuse_shadows = false must render the maps");
    // A masked caster's cutoff decides its shadow's coverage.
    let path = format!("{}/assets/scenes/textured.toml", env!("CARGO_MANIFEST_DIR"));
    let mut textured = with_shadows(Scene::load(Path::new(&path)).unwrap_or_else(|e| panic!("{e}")), true);
    (textured.output.width, textured.output.height) = (96, 64);
    common::gpu(&mut renderer, &textured);
    let before = passes(&renderer);
    let stencil = textured.materials.iter_mut().find(|m| m.name == "stencil").expect("the stencil");
    stencil.alpha = shade::scene::AlphaMode::Mask { cutoff: 0.9 };
    common::gpu(&mut renderer, &textured);
    assert!(passes(&renderer) > before, "a changed alpha cutoff kept stale maps");
}

/// The method is scale-free (bias in device depth, offsets in texels): the lone floor
/// scaled by 10⁻⁴ and 10⁵ under each example light with shadows on, is still
/// exactly the unshadowed image, and a caster's shadow is still there.
#[test]
fn shadows_hold_at_extreme_scene_scales() {
    let mut renderer = common::renderer();
    for kind in ["directional", "spot", "point"] {
        for k in [1e-4, 1e5] {
            let mut scene = example(kind, 160, 100);
            let scale = |p: &mut glam::DVec3| *p *= k;
            scale(&mut scene.camera.eye);
            scale(&mut scene.camera.target);
            (scene.camera.near, scene.camera.far) = (scene.camera.near * k, scene.camera.far * k);
            for light in &mut scene.lights {
                match light {
                    Light::Point { position, intensity, .. } | Light::Spot { position, intensity, .. } => {
                        scale(position);
                        *intensity *= k * k;
                    }
                    _ => {}
                }
            }
            for o in &mut scene.objects {
                scale(&mut o.transform.translate);
                o.transform.scale *= k;
            }
            let shadowed = common::gpu(&mut renderer, &scene);
            let plain = common::gpu(&mut renderer, &with_shadows(scene.clone(), false));
            let darker = shadowed.pixels.iter().zip(&plain.pixels).filter(|(a, b)| a[0] < b[0] * 0.8).count();
            assert!(darker > 200, "{kind} at scale {k:e}: only {darker} pixels in shadow");
            let mut floor = scene.clone();
            floor.objects.truncate(1);
            let shadowed = common::gpu(&mut renderer, &floor);
            let plain = common::gpu(&mut renderer, &with_shadows(floor, false));
            let differ = shadowed.pixels.iter().zip(&plain.pixels).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "{kind} at scale {k:e}: {differ} pixels of the lone floor shadowed (acne)");
        }
    }
}
