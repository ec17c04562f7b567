//! glTF import: small files written here (so the repository stays self-contained)
//! for each feature and each kind of bad input, and every real sample model in
//! `../shared/gltf/` rendered on the GPU and the CPU rasteriser.

use shade_test_common as common;

use common::{b64, f32s};
use glam::DVec3;
use shade::Scene;
use shade::scene::gltf::{GltfOptions, import};
use shade::scene::{Light, Shape};
use std::path::{Path, PathBuf};

fn dir(name: &str) -> PathBuf {
    let d = common::output_dir("gltf").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("folder");
    d
}

/// A glTF with one triangle (positions, optional normals, optional u16 indices).
fn triangle_gltf(
    uri: &str,
    with_normals: bool,
    extra_nodes: &str,
    extra: &str,
    mode: u32,
    indices: Option<&[u16]>,
) -> String {
    let positions = f32s(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0]);
    let normals = f32s(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]); // vertex 1: zero normal
    let idx: Vec<u8> = indices.unwrap_or(&[]).iter().flat_map(|i| i.to_le_bytes()).collect();
    let mut data = positions.clone();
    data.extend(&normals);
    data.extend(&idx);
    let uri = if uri.is_empty() { b64(&data) } else { uri.to_owned() };
    let normal_attr = if with_normals { r#", "NORMAL": 1"# } else { "" };
    let index_attr = if indices.is_some() { r#", "indices": 2"# } else { "" };
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0{extra_nodes}] }} ],
  "nodes": [ {{ "mesh": 0 }} {extra} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0{normal_attr} }}{index_attr}, "mode": {mode} }} ] }} ],
  "buffers": [ {{ "byteLength": {len}, "uri": "{uri}" }} ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": {ilen} }}
  ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5123, "count": {icount}, "type": "SCALAR" }}
  ]
}}"#,
        len = data.len(),
        ilen = idx.len().max(2),
        icount = indices.map_or(1, |i| i.len()),
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("written");
    p
}

fn error_of(path: &Path) -> String {
    match Scene::load(path) {
        Ok(_) => "loaded".into(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_triangle_without_normals_gets_flat_normals_and_a_default_rig() {
    let d = dir("flat");
    let p = write(&d, "t.gltf", &triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2])));
    let (scene, report) = import(&p, &GltfOptions::default()).expect("imports");
    let Shape::Mesh { mesh, .. } = &scene.objects[0].shape else { panic!("a mesh") };
    assert_eq!(mesh.triangle_count(), 1);
    assert!(mesh.normals.iter().all(|n| *n == glam::Vec3::Z), "flat normal of the CCW triangle is +Z");
    assert_eq!(report.normals.degenerate_triangles, 0);
    assert!(scene.lights.iter().any(|l| matches!(l, Light::Directional { .. })), "default key light");
    let frame = common::gpu(&mut common::renderer(), &scene);
    assert!(frame.pixels.iter().any(|p| p[3] > 0.0), "the triangle is visible");
}

#[test]
fn given_normals_are_repaired_and_counted() {
    let d = dir("normals");
    let p = write(&d, "t.gltf", &triangle_gltf("", true, "", "", 4, Some(&[0, 1, 2, 2, 1, 3])));
    let (scene, report) = import(&p, &GltfOptions::default()).expect("imports");
    assert_eq!(report.normals.repaired_normals, 1, "the zero normal");
    let Shape::Mesh { mesh, .. } = &scene.objects[0].shape else { panic!("a mesh") };
    assert!(mesh.normals.iter().all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-6));
}

#[test]
fn strips_fans_and_non_indexed_primitives_become_triangle_lists() {
    let d = dir("modes");
    for (mode, indices, triangles) in
        [(5u32, Some(&[0u16, 1, 2, 3][..]), 2usize), (6, Some(&[0, 1, 3, 2][..]), 2), (4, None, 1)]
    {
        let p = write(&d, &format!("m{mode}.gltf"), &triangle_gltf("", false, "", "", mode, indices));
        let scene = Scene::load(&p).unwrap_or_else(|e| panic!("mode {mode}: {e}"));
        let Shape::Mesh { mesh, .. } = &scene.objects[0].shape else { panic!("a mesh") };
        assert_eq!(mesh.triangle_count(), triangles, "mode {mode}");
    }
    let p = write(&d, "points.gltf", &triangle_gltf("", false, "", "", 0, None));
    assert_eq!(error_of(&p), format!("{}: the scene has no triangles to draw", p.display()));
}

#[test]
fn hierarchy_lights_and_cameras_are_imported() {
    let d = dir("nodes");
    let extra = r#", { "translation": [0, 0, 4], "camera": 0 },
        { "translation": [1, 2, 3], "children": [3], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
        { "rotation": [0.7071068, 0, 0, 0.7071068], "extensions": { "KHR_lights_punctual": { "light": 1 } } } ],
      "cameras": [ { "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.05, "zfar": 50 } } ],
      "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": { "KHR_lights_punctual": { "lights": [
        { "type": "point", "color": [1, 0.5, 0.25], "intensity": 20, "range": 9 },
        { "type": "spot", "intensity": 30, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.6 } } ] } },
      "ignored": [ 0"#;
    let text = triangle_gltf("", false, ", 1, 2", extra, 4, Some(&[0, 1, 2]));
    let p = write(&d, "n.gltf", &text);
    let scene = import(&p, &GltfOptions { light_scale: 0.5, ..Default::default() }).expect("imports").0;
    assert_eq!(scene.camera.eye, DVec3::new(0.0, 0.0, 4.0));
    assert!((scene.camera.fov_y_deg - 0.8f64.to_degrees()).abs() < 1e-5);
    let Light::Point { position, intensity, range, color, .. } = scene.lights[0] else {
        panic!("point first: {:?}", scene.lights)
    };
    assert_eq!((position, intensity, range), (DVec3::new(1.0, 2.0, 3.0), 10.0, Some(9.0)));
    assert_eq!(color, DVec3::new(1.0, 0.5, 0.25));
    let Light::Spot { position, direction, cutoff_deg, exponent, inner_cutoff_deg, .. } = scene.lights[1] else {
        panic!("spot")
    };
    assert_eq!(position, DVec3::new(1.0, 2.0, 3.0), "the child inherits the parent's translation");
    assert!((direction - DVec3::Y).length() < 1e-6, "rotated 90° about X, -Z points to +Y: {direction}");
    assert!((cutoff_deg - 0.6f64.to_degrees()).abs() < 1e-4);
    let inner = inner_cutoff_deg.expect("the inner cone angle is kept");
    assert!((inner - 0.2f64.to_degrees()).abs() < 1e-4 && exponent == 0.0, "glTF's falloff: {inner} {exponent}");
    assert_eq!(scene.lights.len(), 2, "no default rig when the file has lights");
}

#[test]
fn unsafe_and_malformed_files_give_clear_errors() {
    let d = dir("bad");
    std::fs::write(d.join("ok.bin"), f32s(&[0.0; 24])).expect("bin");
    let cases = [
        (
            "abs.gltf",
            "/etc/passwd",
            "refusing URI \"/etc/passwd\": only relative paths inside the model's folder are allowed",
        ),
        (
            "dotdot.gltf",
            "../secret.bin",
            "refusing URI \"../secret.bin\": only relative paths inside the model's folder are allowed",
        ),
        (
            "http.gltf",
            "http://example.com/x.bin",
            "refusing URI \"http://example.com/x.bin\": only relative paths inside the model's folder are allowed",
        ),
        (
            "file.gltf",
            "file:///etc/passwd",
            "refusing URI \"file:///etc/passwd\": only relative paths inside the model's folder are allowed",
        ),
        ("short.gltf", "ok.bin", "buffer 0 holds 96 bytes but declares 102"),
    ];
    for (name, uri, message) in cases {
        let p = write(&d, name, &triangle_gltf(uri, true, "", "", 4, Some(&[0, 1, 2])));
        assert_eq!(error_of(&p), format!("{}: {message}", p.display()), "{name}");
    }
    let missing = write(&d, "missing.gltf", &triangle_gltf("nothere.bin", true, "", "", 4, Some(&[0, 1, 2])));
    assert_eq!(
        error_of(&missing),
        format!("{}: No such file or directory (os error 2)", d.join("nothere.bin").display())
    );
    // An index past the vertices, an accessor past its buffer, a NaN position.
    let p = write(&d, "index.gltf", &triangle_gltf("", false, "", "", 4, Some(&[0, 1, 7])));
    assert_eq!(error_of(&p), format!("{}: mesh 0 primitive 0: index 7 is out of range for 4 vertices", p.display()));
    let past = triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2]))
        .replace(r#""count": 4, "type": "VEC3", "min""#, r#""count": 40, "type": "VEC3", "min""#);
    let p = write(&d, "past.gltf", &past);
    let e = error_of(&p);
    assert!(e.starts_with(&format!("{}: ", p.display())) && !e.contains("panicked"), "{e}");
    let mut nan = f32s(&[f32::NAN, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0]);
    nan.extend(vec![0u8; 54]);
    let text = triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2])).replace(
        &triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2]))
            .split("\"uri\": \"")
            .nth(1)
            .unwrap_or("")
            .split('"')
            .next()
            .unwrap_or("")
            .to_owned(),
        &b64(&nan),
    );
    let p = write(&d, "nan.gltf", &text);
    assert_eq!(error_of(&p), format!("{}: mesh 0 primitive 0: vertex 0 has a non-finite position", p.display()));
    // Truncated and corrupt binary files.
    let glb = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/gltf/Box/Box.glb")).ok();
    if let Some(glb) = glb {
        let p = d.join("truncated.glb");
        std::fs::write(&p, &glb[..glb.len() / 2]).expect("written");
        assert!(error_of(&p).starts_with(&format!("{}: not a valid glTF file", p.display())), "{}", error_of(&p));
    }
    let p = d.join("garbage.glb");
    std::fs::write(&p, b"glTF\x02\x00\x00\x00garbage").expect("written");
    assert!(error_of(&p).starts_with(&format!("{}: not a valid glTF file", p.display())), "{}", error_of(&p));
}

#[test]
fn every_shared_sample_model_renders_on_gpu_and_cpu() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/gltf"));
    let Ok(entries) = std::fs::read_dir(root) else {
        let why = format!("{} is absent", root.display());
        return common::skip::skip("gltf/every_shared_sample_model_renders_on_gpu_and_cpu", &why);
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .flat_map(|e| std::fs::read_dir(e.path()).into_iter().flatten().filter_map(|f| f.ok().map(|f| f.path())))
        .filter(|p| p.extension().is_some_and(|x| x == "gltf" || x == "glb"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "sample models found: {files:?}");
    let mut renderer = common::renderer();
    for path in files {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name == "IridescenceSuzanne.glb" {
            assert_eq!(
                error_of(&path),
                format!("{}: requires the unsupported extension KHR_materials_iridescence", path.display())
            );
            continue;
        }
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.output.width = 160;
        scene.output.height = 120;
        let gpu = common::gpu(&mut renderer, &scene);
        assert_eq!(gpu.non_finite_counts(), (0, 0), "{name}: NaN/Inf");
        let covered = gpu.pixels.iter().filter(|p| p[3] > 0.0).count();
        assert!(covered > 100, "{name}: only {covered} pixels covered");
        let reference = common::Reference::new(&renderer, &scene, shade::reference::Precision::F64);
        let (cpu, mask) = (reference.frame(), reference.interior(&gpu, 1));
        // Textured models: a nearest-filtered texel edge may fall either side of a pixel
        // centre at the GPU's sub-texel precision, so single pixels can differ by a texel step.
        let textured = shade::plan::FeatureSet::of(&scene).textures;
        let interior = if textured {
            let t = common::Tolerance {
                mean_steps: 0.25,
                p99_steps: 2,
                max_steps: 255,
                over_fraction: 0.005,
                threshold: 3,
            };
            reference.texture_tolerance(t)
        } else {
            let t = common::Tolerance { mean_steps: 1.0, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
            reference.tolerance(t)
        };
        let stats = common::assert_close(&format!("gltf_{name}_interior"), &gpu, cpu, Some(&mask), interior);
        println!("{name}: interior mean {:.4} p99 {} max {}", stats.mean_steps, stats.p99_steps, stats.max_steps);
        let shots = common::output_dir("gltf_samples");
        std::fs::create_dir_all(&shots).expect("output folder");
        gpu.save(shots.join(format!("{name}.png"))).expect("saves");
        let all =
            common::Tolerance { mean_steps: 1.0, p99_steps: 2, max_steps: 255, over_fraction: 0.002, threshold: 2 };
        let all = if textured { reference.texture_tolerance(all) } else { all };
        common::assert_close(&format!("gltf_{name}_all"), &gpu, cpu, reference.whole().as_deref(), all);
    }
}

#[test]
fn scene_files_place_gltf_models_with_a_transform_and_material_override() {
    let d = dir("placed");
    write(&d, "tri.gltf", &triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2])));
    let toml = r#"
[camera]
eye = [0.0, 0.0, 5.0]

[materials.gold]
diffuse = [0.8, 0.6, 0.2]

[[lights]]
kind = "directional"
direction = [0.0, 0.0, -1.0]

[[objects]]
shape = "gltf"
path = "tri.gltf"
material = "gold"
translate = [1.0, 0.0, 0.0]
scale = 2.0

[[objects]]
shape = "gltf"
path = "tri.gltf"
"#;
    let p = write(&d, "scene.toml", toml);
    let scene = Scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.objects.len(), 2);
    assert_eq!(scene.materials[scene.objects[0].material].name, "gold");
    let m = scene.objects[0].transform.matrix();
    assert_eq!(m.transform_point3(DVec3::new(1.0, 0.0, 0.0)), DVec3::new(3.0, 0.0, 0.0));
    assert_eq!(scene.lights.len(), 1, "the model's default rig is not imported into a placed scene");
    common::gpu(&mut common::renderer(), &scene);
    let bad =
        write(&d, "bad.toml", &toml.replace("path = \"tri.gltf\"\nmaterial", "path = \"../../etc.gltf\"\nmaterial"));
    let e = Scene::load(&bad).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.starts_with(&format!("{}: objects[0].path: ", bad.display())), "{e}");
}

/// Found by the mutation corpus (tests/fuzz_corpus.rs): gltf-json's validation
/// indexed a primitive's POSITION accessor before checking it exists, and panicked.
#[test]
fn fuzz_regression_missing_position_accessor() {
    let d = dir("fuzz_regression");
    let text = r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":5}}]}],
        "accessors":[{"componentType":5126,"count":3,"type":"VEC3"}]}"#;
    let p = write(&d, "m.gltf", text);
    assert_eq!(error_of(&p), format!("{}: mesh 0 primitive 0 names accessor 5, but there are 1", p.display()));
}

/// Found by cargo-fuzz (gltf_import): float indices made the `gltf` reader hit `unreachable!`.
#[test]
fn fuzz_regression_float_indices() {
    let d = dir("fuzz_regression_indices");
    let text = triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2]))
        .replace(r#""componentType": 5123, "count": 3"#, r#""componentType": 5126, "count": 1"#);
    let p = write(&d, "m.gltf", &text);
    assert_eq!(error_of(&p), format!("{}: mesh 0 primitive 0: indices must be unsigned integer scalars", p.display()));
}

/// Found by cargo-fuzz (gltf_import): a byteStride smaller than the element made the
/// `gltf` reader assert.
#[test]
fn fuzz_regression_short_stride() {
    let d = dir("fuzz_regression_stride");
    let text = triangle_gltf("", false, "", "", 4, Some(&[0, 1, 2])).replace(
        r#"{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }"#,
        r#"{ "buffer": 0, "byteOffset": 0, "byteLength": 48, "byteStride": 4 }"#,
    );
    let p = write(&d, "m.gltf", &text);
    assert_eq!(
        error_of(&p),
        format!("{}: mesh 0 primitive 0: accessor 0 has a byteStride of 4, below its 12-byte elements", p.display())
    );
}
