//! Editing by field path (what the viewer's sliders and `--set` use) and saving
//! scenes as TOML that load back to the same image.

use shade_test_common as common;

use shade::Scene;
use shade::scene::edit::{set, to_toml};

#[test]
fn set_changes_the_named_field_and_validates() {
    let mut scene = Scene::default_scene();
    set(&mut scene, "materials.red.shininess", "200").expect("valid");
    assert_eq!(scene.materials[0].material.shininess, 200.0);
    set(&mut scene, "lights[1].intensity", "3.5").expect("valid");
    set(&mut scene, "materials.red.diffuse", "[0.1, 0.2, 0.3]").expect("valid");
    set(&mut scene, "camera.fov_y", "30").expect("valid");
    set(&mut scene, "specular_model", "\"blinn-phong\"").expect("valid");
    assert!(scene.blinn());
    set(&mut scene, "lights[1].shadows", "true").expect("valid");
    set(&mut scene, "lights[1].shadow_softness", "3").expect("valid");
    set(&mut scene, "lights[1].shadow_resolution", "1024").expect("valid");
    assert_eq!(scene.lights[1].shadow(), Some(&shade::scene::Shadow { enabled: true, resolution: 1024, softness: 3 }));
    // Bare words stand for the strings they spell, as the quoted TOML does.
    set(&mut scene, "specular_model", "phong").expect("bare word");
    assert!(!scene.blinn());
    set(&mut scene, "specular_model", "blinn-phong").expect("bare word with a dash");
    assert!(scene.blinn());
    set(&mut scene, "objects[0].shading", "flat").expect("bare word");
    assert_eq!(scene.objects[0].shading, shade::scene::Shading::Flat);
    set(&mut scene, "objects[0].shading", "\"gouraud\"").expect("quoted");
    assert_eq!(scene.objects[0].shading, shade::scene::Shading::Gouraud);
    set(&mut scene, "lights[1].shadows", "false").expect("true and false stay booleans");
    // Tessellation (the viewer's segments slider): rings follow at half.
    set(&mut scene, "objects[0].segments", "12").expect("a sphere's segments");
    assert!(matches!(scene.objects[0].shape, shade::scene::Shape::Sphere { segments: 12, rings: 6, .. }));
    // The display transform: set, saved and loaded back.
    set(&mut scene, "output.tone_map", "agx").expect("a tone map");
    set(&mut scene, "output.exposure", "-1.5").expect("an exposure");
    let text = to_toml(&scene).expect("saves");
    assert!(text.contains("tone_map = \"agx\"") && text.contains("exposure = -1.5"), "{text}");
    let back = Scene::from_toml_str(&text, "saved.toml", "saved").expect("loads back");
    assert_eq!(back.output, scene.output);
    let cases = [
        // Light fields go through the scene file's own light table: the same messages as a file's.
        ("lights[0].shadows", "true", "--set: lights[0].shadows: not used by an ambient light"),
        ("lights[1].shadows", "1", "--set: lights[1].shadows: invalid type: integer `1`, expected a boolean"),
        ("lights[1].shadow_resolution", "8", "--set: lights[1].shadow_resolution: 8 is out of range [16, 8192]"),
        (
            "lights[1].shadow_softness",
            "1.5",
            "--set: lights[1].shadow_softness: invalid type: floating point `1.5`, expected u32",
        ),
        ("lights[1].colour", "[1, 1, 1]", "--set: lights[1].colour: no such field"),
        ("materials.red.shininess", "-1", "--set: materials.red.shininess: -1 is out of range [0, ∞)"),
        ("materials.blue.shininess", "1", "--set: materials.blue.shininess: no material named \"blue\""),
        ("lights[7].intensity", "1", "--set: lights[7].intensity: there are 2 lights"),
        ("lights[1].exponent", "1", "--set: lights[1].exponent: not used by a point light"),
        ("camera.eye", "5", "--set: camera.eye: expected [x, y, z]"),
        ("nothing.here", "5", "--set: nothing.here: no such field"),
        ("camera.near", "[1,", "--set: camera.near: \"[1,\" is not a TOML value"),
        // A bare word is a string: where the field wants a number, that is the complaint.
        ("camera.near", "far", "--set: camera.near: expected a number"),
        (
            "objects[0].shading",
            "smooth",
            "--set: objects[0].shading: expected \"flat\", \"gouraud\", \"phong\" or \"raycast\"",
        ),
        ("camera.near", "1 2", "--set: camera.near: \"1 2\" is not a TOML value"),
        ("output.tone_map", "filmic", "--set: output.tone_map: expected one of none, reinhard, aces, neutral, agx"),
        ("output.exposure", "21", "--set: output.exposure: 21 is out of range [-20, 20]"),
        ("objects[0].segments", "2", "--set: objects[0].segments: 2 is out of range [3, 4096]"),
        ("objects[0].segments", "1.5", "--set: objects[0].segments: expected a whole number"),
    ];
    for (path, value, expected) in cases {
        let mut s = Scene::default_scene();
        let e = set(&mut s, path, value).err().map(|e| e.to_string());
        let e = e.map(|e| e.replace("<default>", "--set"));
        assert_eq!(e.as_deref(), Some(expected), "{path} = {value}");
    }
}

#[test]
fn saved_scenes_load_back_to_the_same_image() {
    let mut renderer = common::renderer();
    for path in common::example_scenes() {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.output.width = 96;
        scene.output.height = 64;
        let text = to_toml(&scene).expect("procedural scenes can be saved");
        let back = Scene::from_toml_str(&text, "saved.toml", &scene.name).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let (a, b) = (common::gpu(&mut renderer, &scene), common::gpu(&mut renderer, &back));
        assert!(a.pixels == b.pixels, "{}: the saved scene renders differently", path.display());
    }
}
