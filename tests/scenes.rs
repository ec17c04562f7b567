//! Every scene in assets/scenes/ loads, renders on the GPU with no NaN or Inf,
//! covers pixels, and writes PNG and EXR through the output path.

use shade_test_common as common;

use shade::Scene;
use std::path::PathBuf;

fn scene_files() -> Vec<PathBuf> {
    common::example_scenes()
}

#[test]
fn every_example_scene_renders() {
    let files = scene_files();
    assert!(files.len() >= 6, "expected the example scenes, found {files:?}");
    let mut renderer = common::renderer();
    for path in files {
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.output.width = 320;
        scene.output.height = 240;
        let frame = common::gpu(&mut renderer, &scene);
        assert_eq!(frame.non_finite_counts(), (0, 0), "{}: NaN or Inf in the float image", path.display());
        let covered = frame.pixels.iter().filter(|p| p[3] > 0.0).count();
        assert!(covered > 1000, "{}: only {covered} pixels covered", path.display());
        let lit = frame.pixels.iter().filter(|p| p[0] + p[1] + p[2] > 0.05).count();
        assert!(lit > 1000, "{}: only {lit} pixels lit", path.display());
    }
}

#[test]
fn default_scene_file_equals_the_built_in_scene() {
    let file = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/default.toml")).expect("loads");
    let built_in = Scene::default_scene();
    assert_eq!(file.camera, built_in.camera);
    assert_eq!(file.lights, built_in.lights);
    assert_eq!(file.objects.len(), 1);
    assert_eq!(file.objects[0].shape, built_in.objects[0].shape);
    assert_eq!(file.materials[file.objects[0].material].material, built_in.materials[0].material);
}

#[test]
fn png_and_exr_round_trip() {
    let mut scene = Scene::default_scene();
    scene.output.width = 64;
    scene.output.height = 48;
    let frame = common::gpu(&mut common::renderer(), &scene);
    let dir = common::output_dir("png_and_exr_round_trip");
    std::fs::create_dir_all(&dir).expect("output folder");
    let (png, exr) = (dir.join("f.png"), dir.join("f.exr"));
    frame.save(&png).expect("png written");
    frame.save(&exr).expect("exr written");
    let png = image::open(&png).expect("png decodes").to_rgb8();
    assert_eq!(png, frame.to_srgb8());
    let exr = image::open(&exr).expect("exr decodes").to_rgba32f();
    let floats: Vec<f32> = frame.pixels.iter().flatten().copied().collect();
    assert_eq!(exr.as_raw(), &floats, "EXR holds the linear float frame exactly");
}
