//! glTF textures, samplers, COLOR_0 and alpha modes, from a file written here: imported
//! as the specification says and rendered alike on the GPU and the CPU rasteriser.

use shade_test_common as common;

use common::{b64, f32s};
use shade::scene::gltf::{GltfOptions, import};
use shade::scene::{AlphaMode, Shape};
use shade::texture::{Filter, Wrap};
use std::path::{Path, PathBuf};

/// A 16×16 PNG: red/white checker of 4-texel squares, alpha 0 on the left half.
fn png() -> Vec<u8> {
    let img = image::RgbaImage::from_fn(16, 16, |x, y| {
        let c = if (x / 4 + y / 4) % 2 == 0 { [220, 30, 30] } else { [240, 240, 240] };
        image::Rgba([c[0], c[1], c[2], if x < 8 { 0 } else { 255 }])
    });
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).expect("encodes");
    bytes
}

/// Three unit quads side by side (opaque textured, masked, blended single-sided) over a
/// vertex-coloured backdrop; `image_uri` names the PNG.
fn gltf(image_uri: &str, with_uvs: bool) -> String {
    let positions = f32s(&[-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, 0.5, 0.5, 0.0, -0.5, 0.5, 0.0]);
    let normals = f32s(&[0.0, 0.0, 1.0].repeat(4));
    let uvs = f32s(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    let colors: Vec<u8> = [[255u8, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255], [255, 255, 0, 255]].concat();
    let indices: Vec<u8> = [0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect();
    let data = [positions, normals, uvs, colors, indices].concat();
    let uv_attr = if with_uvs { r#", "TEXCOORD_0": 2"# } else { "" };
    let textured =
        format!(r#"{{ "attributes": {{ "POSITION": 0, "NORMAL": 1{uv_attr} }}, "indices": 4, "material": MAT }}"#);
    let mesh = |m: usize| textured.replace("MAT", &m.to_string());
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1, 2, 3] }} ],
  "nodes": [
    {{ "mesh": 0, "translation": [-1.2, 0, 0] }},
    {{ "mesh": 1, "translation": [0, 0, 0] }},
    {{ "mesh": 2, "translation": [1.2, 0, 0.2] }},
    {{ "mesh": 3, "translation": [0, 0, -0.5], "scale": [4, 2, 1] }}
  ],
  "meshes": [
    {{ "primitives": [ {} ] }},
    {{ "primitives": [ {} ] }},
    {{ "primitives": [ {} ] }},
    {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "COLOR_0": 3 }}, "indices": 4 }} ] }}
  ],
  "materials": [
    {{ "name": "opaque", "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 0 }}, "metallicFactor": 0 }} }},
    {{ "name": "cutout", "alphaMode": "MASK", "alphaCutoff": 0.4,
       "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 1 }}, "metallicFactor": 0 }} }},
    {{ "name": "glass", "alphaMode": "BLEND", "doubleSided": false,
       "pbrMetallicRoughness": {{ "baseColorFactor": [0.2, 0.4, 1.0, 0.5], "baseColorTexture": {{ "index": 0 }}, "metallicFactor": 0 }} }}
  ],
  "textures": [ {{ "source": 0, "sampler": 0 }}, {{ "source": 0, "sampler": 1 }} ],
  "samplers": [
    {{ "magFilter": 9728, "minFilter": 9985, "wrapS": 33071, "wrapT": 33648 }},
    {{ "magFilter": 9729, "minFilter": 9729 }}
  ],
  "images": [ {{ "uri": "{image_uri}" }} ],
  "buffers": [ {{ "byteLength": {len}, "uri": "{data_uri}" }} ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": 32 }},
    {{ "buffer": 0, "byteOffset": 128, "byteLength": 16 }},
    {{ "buffer": 0, "byteOffset": 144, "byteLength": 12 }}
  ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5,-0.5,0], "max": [0.5,0.5,0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2" }},
    {{ "bufferView": 3, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4" }},
    {{ "bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR" }}
  ]
}}"#,
        mesh(0),
        mesh(1),
        mesh(2),
        len = data.len(),
        data_uri = b64(&data),
    )
}

fn write(test: &str, text: &str) -> PathBuf {
    let d = common::output_dir("gltf_textures").join(test);
    std::fs::create_dir_all(&d).expect("folder");
    std::fs::write(d.join("checker.png"), png()).expect("png");
    let p = d.join("quads.gltf");
    std::fs::write(&p, text).expect("gltf");
    p
}

fn error_of(path: &Path) -> String {
    import(path, &GltfOptions::default()).err().map(|e| e.to_string()).unwrap_or_else(|| "imported".into())
}

#[test]
fn textures_samplers_colours_and_alpha_modes_are_imported() {
    let path = write("import", &gltf("checker.png", true));
    let (scene, report) = import(&path, &GltfOptions::default()).expect("imports");
    assert_eq!(report.textures, 3);
    let find = |n: &str| scene.materials.iter().find(|m| m.name == n).expect("material");
    let opaque = find("opaque");
    let map = opaque.maps.base_color.as_ref().expect("base colour texture");
    assert_eq!(map.texture.size(), (16, 16));
    assert_eq!(map.texture.levels.len(), 5, "16, 8, 4, 2, 1");
    let s = map.sampler;
    assert_eq!((s.mag, s.min, s.mipmap), (Filter::Nearest, Filter::Linear, Some(Filter::Nearest)));
    assert_eq!((s.wrap_u, s.wrap_v), (Wrap::ClampToEdge, Wrap::MirroredRepeat));
    let cutout = find("cutout");
    assert_eq!(cutout.alpha, AlphaMode::Mask { cutoff: 0.4f32 as f64 });
    assert_eq!(cutout.maps.base_color.as_ref().map(|m| m.sampler.mipmap), Some(None), "LINEAR min: no mipmaps");
    assert!(
        std::sync::Arc::ptr_eq(&cutout.maps.base_color.as_ref().expect("map").texture, &map.texture),
        "decoded once"
    );
    let glass = find("glass");
    assert_eq!((glass.alpha, glass.opacity, glass.double_sided), (AlphaMode::Blend, 0.5, false));
    let Shape::Mesh { mesh, .. } = &scene.objects[3].shape else { panic!("mesh") };
    assert_eq!(mesh.colors[2], glam::Vec4::new(0.0, 0.0, 1.0, 1.0));
    let Shape::Mesh { mesh, .. } = &scene.objects[0].shape else { panic!("mesh") };
    assert_eq!(mesh.uvs.len(), 4);
}

#[test]
fn textured_gltf_renders_alike_on_gpu_and_cpu() {
    let path = write("render", &gltf("checker.png", true));
    let mut scene = shade::Scene::load(&path).expect("loads");
    scene.output.width = 200;
    scene.output.height = 120;
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let cpu = shade::reference::rasterize(&scene, shade::reference::Precision::F64).expect("prepares");
    let tol = common::Tolerance { mean_steps: 0.25, p99_steps: 2, max_steps: 255, over_fraction: 0.005, threshold: 3 };
    let stats = common::assert_close("gltf_textures_render", &gpu, &cpu, None, tol);
    println!("{stats}");
    gpu.save(common::output_dir("gltf_textures").join("render.png")).expect("saves");
    assert_eq!(gpu.non_finite_counts(), (0, 0));
}

#[test]
fn broken_images_and_missing_coordinates_are_clear_errors() {
    let p = write("no_uv", &gltf("checker.png", false));
    assert_eq!(
        error_of(&p),
        format!("{}: mesh 0 primitive 0: its material is textured but TEXCOORD_0 is missing", p.display())
    );
    let p = write("bad_png", &gltf("broken.png", true));
    std::fs::write(p.with_file_name("broken.png"), b"\x89PNG\r\n\x1a\n truncated").expect("write");
    let e = error_of(&p);
    assert!(e.starts_with(&format!("{}: image 0: cannot decode the image: ", p.display())), "{e}");
    let p = write("escape", &gltf("../checker.png", true));
    assert_eq!(
        error_of(&p),
        format!(
            "{}: refusing URI \"../checker.png\": only relative paths inside the model's folder are allowed",
            p.display()
        )
    );
    let p = write("missing", &gltf("absent.png", true));
    let e = error_of(&p);
    assert!(e.starts_with(&format!("{}: ", p.with_file_name("absent.png").display())), "{e}");
}

/// Found by cargo-fuzz: `gltf::Image::source` unwraps a bufferView image's mimeType and
/// an image's uri; both are checked first and reported.
#[test]
fn fuzz_regression_image_without_mime_type_or_source() {
    let base = gltf("checker.png", true);
    let cases = [
        (r#"{ "bufferView": 0 }"#, "image 0 is stored in a bufferView but has no mimeType"),
        (r#"{ "name": "nothing" }"#, "image 0 has neither a uri nor a bufferView"),
    ];
    for (k, (image, expected)) in cases.iter().enumerate() {
        let text = base.replace(r#"{ "uri": "checker.png" }"#, image);
        let p = write(&format!("fuzz_image_{k}"), &text);
        assert_eq!(error_of(&p), format!("{}: {expected}", p.display()));
    }
    let text = base.replace(r#"{ "uri": "checker.png" }"#, r#"{ "bufferView": 99, "mimeType": "image/png" }"#);
    let p = write("fuzz_image_view", &text);
    assert!(error_of(&p).starts_with(&format!("{}: ", p.display())), "a clear error, not a panic");
}

/// `KHR_texture_transform` (offset, rotation, scale) is baked into the texture coordinates
/// exactly as the extension defines the affine map, and the file (which lists it in
/// `extensionsRequired`) renders alike on GPU and CPU, and unlike the untransformed one.
#[test]
fn texture_transforms_are_baked_into_the_coordinates() {
    let plain = gltf("checker.png", true);
    let transform = r#""baseColorTexture": { "index": 0, "extensions": { "KHR_texture_transform":
        { "offset": [0.25, 0.5], "rotation": 1.5707964, "scale": [2.0, 0.5] } } }, "metallicFactor": 0 } }"#;
    let text = plain.replacen(r#""baseColorTexture": { "index": 0 }, "metallicFactor": 0 } }"#, transform, 1).replacen(
        r#""asset": { "version": "2.0" },"#,
        r#""asset": { "version": "2.0" }, "extensionsUsed": ["KHR_texture_transform"],
               "extensionsRequired": ["KHR_texture_transform"],"#,
        1,
    );
    assert_ne!(text, plain, "the test's edit applies");
    let path = write("transform", &text);
    let (scene, report) = import(&path, &GltfOptions::default()).expect("imports");
    assert_eq!(report.ignored_transforms, 0);
    let Shape::Mesh { mesh, .. } = &scene.objects[0].shape else { panic!("mesh") };
    let (s, c) = 1.5707964f32.sin_cos();
    for (uv, (u, v)) in mesh.uvs.iter().zip([(0.0f32, 1.0f32), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]) {
        let expected = glam::Vec2::new(0.25 + c * 2.0 * u + s * 0.5 * v, 0.5 - s * 2.0 * u + c * 0.5 * v);
        assert!((*uv - expected).abs().max_element() < 1e-6, "uv {uv} for ({u}, {v}), expected {expected}");
    }
    let mut scene = shade::Scene::load(&path).expect("loads");
    (scene.output.width, scene.output.height) = (200, 120);
    let gpu = common::gpu(&mut common::renderer(), &scene);
    let cpu = shade::reference::rasterize(&scene, shade::reference::Precision::F64).expect("prepares");
    let tol = common::Tolerance { mean_steps: 0.25, p99_steps: 2, max_steps: 255, over_fraction: 0.005, threshold: 3 };
    common::assert_close("gltf_texture_transform", &gpu, &cpu, None, tol);
    let mut untransformed = shade::Scene::load(write("untransformed", &plain)).expect("loads");
    (untransformed.output.width, untransformed.output.height) = (200, 120);
    let other = common::gpu(&mut common::renderer(), &untransformed);
    assert!(gpu.pixels != other.pixels, "the transform changed nothing");
    // A scale past f32's range is refused, naming the material.
    let bad = write("transform_overflow", &text.replacen("[2.0, 0.5]", "[1e39, 0.5]", 1));
    let expected = format!("{}: material 0: KHR_texture_transform has a non-finite value", bad.display());
    assert_eq!(error_of(&bad), expected);
}
