//! Every backend against truths written in the tests that share no code with them
//! (`common/truth*.rs`: their own reading of the scene files — TOML with the `toml` crate,
//! glTF with the `gltf` crate —, their own tessellation following the documented layout,
//! camera, transforms written entry by entry, intersections, lighting, texture sampling).
//!
//! - The analytic ray-caster (`reference::raycast`) against the analytic truth
//!   (`common/truth.rs`: exact spheres, planes, boxes, the torus by sphere tracing), at every
//!   interior pixel of every example scene it can judge and of a scene built to exercise
//!   every formula.
//! - The GPU (and the CPU rasteriser), drawing every example scene, those two scenes, a scene
//!   of every shading path and every shared glTF sample **as written** — their own
//!   tessellation, shading frequency, textures, alpha and MSAA — against the raster truth
//!   (`common/truth_raster.rs`), which ray-casts the very triangles they draw. Every pixel
//!   is compared, silhouettes included, within the bound a conformant Vulkan driver must
//!   meet there (`common::pixel_bound`): the value's change when the geometry moves by the
//!   driver's vertex snapping (`common::SNAP_PX`, 1/16 px), plus the texture lookups'
//!   allowed interval (sub-texel and LOD precision), plus one step. Left out are only shadow
//!   edges (a shadow map is not a shadow ray; `tests/shadows.rs` measures those) and masked
//!   fragments whose alpha the texture's precision may put either side of the cutoff.

use shade_test_common as common;
#[path = "common/truth.rs"]
mod truth;

use shade::Scene;
use std::path::{Path, PathBuf};
use truth::raster::Raster;
use truth::scene::Scene as Desc;

/// Frames are drawn at most this wide (the suite's time), keeping the file's aspect.
const MAX_WIDTH: u32 = 320;
/// glTF samples, which are many, at most this wide.
const GLTF_WIDTH: u32 = 160;
/// The analytic check (1e-6 relative at interior pixels, every sample sphere-traced for the
/// torus) at most this wide.
const ANALYTIC_WIDTH: u32 = 160;

/// One scene: as shade parsed it and as the truth read it, at the same size.
struct Case {
    name: String,
    product: Scene,
    desc: Desc,
}

fn shrink(width: u32, height: u32, max: u32) -> (u32, u32) {
    let scale = (max as f64 / width as f64).min(1.0);
    ((width as f64 * scale).round() as u32, (height as f64 * scale).round() as u32)
}

/// A TOML scene read by both sides, drawn at most `max` wide.
fn case_from_toml(text: &str, name: &str, dir: &Path, max: u32) -> Case {
    let mut product = Scene::from_toml_str_in(text, name, name, dir).unwrap_or_else(|e| panic!("{e}"));
    let mut desc = Desc::from_toml(text, name, dir);
    let (w, h) = shrink(desc.width, desc.height, max);
    (product.output.width, product.output.height) = (w, h);
    (desc.width, desc.height) = (w, h);
    Case { name: name.into(), product, desc }
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes")
}

/// Every example scene, the formula scene and the shading-paths scene, as written.
fn example_cases() -> Vec<Case> {
    example_cases_at(MAX_WIDTH)
}

/// [`example_cases`] at most `max` pixels wide.
fn example_cases_at(max: u32) -> Vec<Case> {
    let dir = scenes_dir();
    let paths = common::example_scenes();
    let mut cases: Vec<Case> = paths
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).expect("scene file");
            let name = p.file_stem().expect("name").to_string_lossy().into_owned();
            case_from_toml(&text, &name, &dir, max)
        })
        .collect();
    cases.push(case_from_toml(FORMULAS, "formulas", &dir, max));
    cases.push(case_from_toml(PATHS, "paths", &dir, max));
    cases
}

/// A scene that exercises every formula at once: non-uniform scale with three rotations,
/// a torus, ranges, a soft-edged spot, Blinn-Phong, emission, ambient, shadows.
const FORMULAS: &str = r#"
specular_model = "blinn-phong"
[output]
width = 320
height = 200
msaa = 1
background = [0.1, 0.1, 0.2]
[camera]
eye = [1.0, 4.0, 7.0]
target = [0.0, 0.5, 0.0]
fov_y = 45.0
[materials.floor]
diffuse = [0.5, 0.45, 0.4]
specular = [0.3, 0.3, 0.3]
shininess = 20.0
[materials.shiny]
ambient = [0.1, 0.2, 0.3]
diffuse = [0.2, 0.5, 0.8]
specular = [0.8, 0.8, 0.8]
shininess = 90.0
emissive = [0.05, 0.0, 0.02]
[materials.metal]
diffuse = [0.3, 0.3, 0.3]
specular = [0.9, 0.8, 0.6]
shininess = 300.0
[[lights]]
kind = "ambient"
color = [0.05, 0.05, 0.06]
[[lights]]
kind = "point"
position = [-2.0, 3.0, 2.0]
intensity = 14.0
range = 9.0
shadows = true
[[lights]]
kind = "spot"
position = [2.0, 5.0, 1.5]
direction = [-0.4, -1.0, -0.3]
cutoff = 28.0
inner_cutoff = 18.0
exponent = 3.0
intensity = 40.0
range = 12.0
[[lights]]
kind = "directional"
direction = [0.5, -1.0, -0.7]
color = [0.5, 0.5, 0.45]
intensity = 0.5
[[objects]]
shape = "plane"
size = 10.0
material = "floor"
[[objects]]
shape = "sphere"
material = "shiny"
translate = [-1.2, 1.0, 0.0]
scale = [1.4, 0.8, 0.6]
rotate = [20.0, 35.0, -15.0]
[[objects]]
shape = "cube"
size = 1.0
material = "shiny"
translate = [1.4, 0.6, 0.8]
rotate = [30.0, 20.0, 10.0]
scale = [1.0, 1.2, 0.8]
[[objects]]
shape = "torus"
major = 0.7
minor = 0.25
material = "metal"
translate = [0.8, 0.5, -1.5]
rotate = [60.0, 0.0, 30.0]
"#;

/// Every shading path at MSAA 4: flat, Gouraud and per-pixel surfaces, each textured with
/// another filter and wrap (trilinear repeat at a grazing angle, bilinear mirror, nearest
/// clamp), a textured Gouraud floor (two triangles whose depth varies fivefold: only a
/// perspective-correct interpolation of the vertex colours matches) and sphere (with an
/// emissive texture), an alpha-masked flat cube, a blended single-sided Gouraud sphere, a
/// mirrored flat torus, a ray-cast sphere, Phong specular.
const PATHS: &str = r#"
[output]
width = 320
height = 200
msaa = 4
background = [0.05, 0.06, 0.08]
[camera]
eye = [0.0, 2.4, 6.0]
target = [0.0, 0.3, 0.0]
fov_y = 42.0
[materials.tiles]
texture = "../textures/tiles.png"
specular = [0.2, 0.2, 0.2]
shininess = 30.0
[materials.glow]
texture = "../textures/tiles.png"
emissive = [0.3, 0.2, 0.1]
emissive_texture = "../textures/stencil.png"
texture_filter = "bilinear"
texture_wrap = "mirror"
specular = [0.6, 0.6, 0.6]
shininess = 40.0
[materials.pixels]
texture = "../textures/tiles.png"
texture_filter = "nearest"
texture_wrap = "clamp"
diffuse = [0.9, 0.7, 0.5]
[materials.stencil]
texture = "../textures/stencil.png"
alpha = "mask"
alpha_cutoff = 0.5
specular = [0.3, 0.3, 0.3]
[materials.glass]
diffuse = [0.3, 0.6, 0.9]
specular = [0.8, 0.8, 0.8]
shininess = 80.0
opacity = 0.45
alpha = "blend"
double_sided = false
[materials.red]
diffuse = [0.8, 0.15, 0.1]
specular = [0.9, 0.9, 0.9]
shininess = 120.0
[[lights]]
kind = "ambient"
color = [0.1, 0.1, 0.1]
[[lights]]
kind = "point"
position = [2.0, 4.0, 3.0]
intensity = 30.0
[[lights]]
kind = "directional"
direction = [-0.3, -1.0, -0.5]
color = [0.4, 0.4, 0.45]
[[objects]]
shape = "plane"
size = 8.0
material = "tiles"
shading = "gouraud"
translate = [0.0, -0.6, 0.0]
[[objects]]
shape = "sphere"
radius = 0.6
segments = 24
rings = 12
material = "glow"
shading = "gouraud"
translate = [-1.8, 0.1, 0.0]
rotate = [0.0, 30.0, 0.0]
[[objects]]
shape = "torus"
major = 0.5
minor = 0.2
segments = 20
rings = 10
material = "pixels"
shading = "flat"
translate = [-0.5, 0.0, 0.9]
rotate = [70.0, 0.0, 0.0]
scale = [-1.2, 1.0, 1.0]
[[objects]]
shape = "cube"
size = 0.9
material = "stencil"
shading = "flat"
translate = [0.6, 0.0, -0.4]
rotate = [0.0, 35.0, 0.0]
[[objects]]
shape = "sphere"
radius = 0.55
segments = 32
rings = 16
material = "glass"
shading = "gouraud"
translate = [1.6, 0.0, 0.8]
[[objects]]
shape = "sphere"
radius = 0.4
material = "red"
shading = "raycast"
translate = [0.4, -0.2, 1.6]
"#;

#[test]
fn the_analytic_ray_caster_matches_first_principles_on_every_scene() {
    let cases = example_cases_at(ANALYTIC_WIDTH);
    let mut judged = 0;
    for case in &cases {
        let Some(t) = truth::Truth::from_scene(&case.desc) else { continue };
        judged += 1;
        let scene = &case.product;
        let samples = truth::image(&t);
        let interior = truth::interior(&samples, scene.output.width);
        let product = shade::reference::raycast(scene);
        let (mut worst, mut at, mut checked) = (0.0f64, 0usize, 0usize);
        for (i, s) in samples.iter().enumerate() {
            let Some(s) = s.filter(|_| interior[i]) else { continue };
            let p = product.pixels[i];
            let got = glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            // f64 on both sides, stored as f32 (2⁻²⁴ relative) in the product's frame.
            let rel = ((got - s.rgb).abs() / (s.rgb.abs() + glam::DVec3::splat(1e-6))).max_element();
            checked += 1;
            if rel > worst {
                (worst, at) = (rel, i);
            }
        }
        let (x, y) = (at as u32 % scene.output.width, at as u32 / scene.output.width);
        println!("{}: {checked} interior pixels, largest relative difference {worst:.1e} at ({x}, {y})", case.name);
        let hits = samples.iter().filter(|s| s.is_some()).count();
        assert!(hits > 1000 && checked * 2 > hits, "{}: {checked} interior pixels of {hits} hit", case.name);
        if worst > 1e-6 {
            let expected = truth::frame(&samples, scene.output.width, case.desc.background);
            let dir =
                shade::compare::write_report(&common::output_dir(&format!("truth_{}", case.name)), &product, &expected);
            panic!(
                "{}: the analytic ray-caster is {worst:.2e} off the truth at ({x}, {y}); images: {dir:?}",
                case.name
            );
        }
        // The whole frame: where either side sees an object the other must too, but for
        // the outline pixels (a sample a hair either side of a silhouette).
        let misses = samples.iter().zip(&product.pixels).filter(|(s, p)| s.is_some() != (p[3] > 0.0)).count();
        assert!(misses * 200 < samples.len(), "{}: coverage differs at {misses} pixels", case.name);
    }
    assert!(judged >= 10, "only {judged} scenes judged");
}

/// Holds `frame` (drawn by `backend`) to the raster truth of `case` within the per-pixel
/// bound; prints and returns the line for the report.
fn hold(case: &Case, raster: &Raster, judged: &truth::raster::Judged, frame: &shade::Frame, backend: &str) -> String {
    let test = format!("truth_{backend}_{}", case.name);
    let stats = common::assert_within_bounds(&test, frame, &judged.frame, &judged.bound, |x, y| raster.explain(x, y));
    let compared_hits =
        judged.bound.iter().zip(&judged.frame.pixels).filter(|(b, p)| b.is_some() && p[3] > 0.0).count();
    let share = compared_hits as f64 / judged.hits.max(1) as f64;
    let line = format!(
        "{backend} {}: {}×{} MSAA {}, {} hit pixels, {:.1} % compared (shadow edges {}, mask-ambiguous {}; {} textured); {stats}",
        case.name,
        case.desc.width,
        case.desc.height,
        case.desc.msaa,
        judged.hits,
        share * 100.0,
        judged.shadow_edges,
        judged.ambiguous,
        judged.textured
    );
    println!("{line}");
    assert!(judged.hits > 0, "{}: the truth sees nothing", case.name);
    assert!(share >= 0.5, "{}: only {:.1} % of the hit pixels compared", case.name, share * 100.0);
    line
}

#[test]
fn the_gpu_and_the_cpu_rasteriser_match_the_raster_truth_on_every_scene_as_written() {
    let mut renderer = common::renderer();
    for case in example_cases() {
        let raster = Raster::new(&case.desc).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let judged = raster.judge();
        let gpu = common::gpu(&mut renderer, &case.product);
        let cpu = shade::reference::rasterize(&case.product, shade::reference::Precision::F64).expect("prepares");
        hold(&case, &raster, &judged, &gpu, "gpu");
        hold(&case, &raster, &judged, &cpu, "cpu");
    }
}

/// The shared glTF samples (`../shared/gltf`, read in place) that hold only what the
/// truth models — all but IridescenceSuzanne, which requires an extension shade refuses —
/// as `shade render model.gltf` draws them, and a file written here with what they lack:
/// COLOR_0, KHR_texture_transform, MASK and BLEND, strips and fans, a mirroring node
/// over a single-sided material, a camera and KHR_lights_punctual lights.
fn gltf_cases() -> Vec<Case> {
    let mut files = vec![];
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/gltf");
    match std::fs::read_dir(&shared) {
        Ok(dirs) => {
            for d in dirs.flatten().map(|e| e.path()).filter(|p| p.is_dir()) {
                for f in std::fs::read_dir(&d).expect("model folder").flatten().map(|e| e.path()) {
                    let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
                    if matches!(ext, "gltf" | "glb") && !f.to_string_lossy().contains("IridescenceSuzanne") {
                        files.push(f);
                    }
                }
            }
        }
        Err(e) => println!("skipped: the shared glTF samples ({}: {e})", shared.display()),
    }
    files.sort();
    files.push(written_gltf());
    files
        .iter()
        .map(|path| {
            let mut product = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
            let mut desc = Desc::from_gltf(path);
            let (w, h) = shrink(desc.width, desc.height, GLTF_WIDTH);
            (product.output.width, product.output.height) = (w, h);
            (desc.width, desc.height) = (w, h);
            // Folder and file: two samples share a file name.
            let folder = path.parent().and_then(|d| d.file_name()).map(|d| d.to_string_lossy().into_owned());
            let file = path.file_name().expect("name").to_string_lossy().into_owned();
            let name = folder.map_or(file.clone(), |d| format!("{d}/{file}"));
            Case { name, product, desc }
        })
        .collect()
}

/// A 16×16 RGBA PNG: a checker of 4-texel squares, orange and white, its alpha falling
/// from 250/255 on the left to 10/255 on the right.
fn checker_png() -> Vec<u8> {
    let img = image::RgbaImage::from_fn(16, 16, |x, y| {
        let c = if (x / 4 + y / 4) % 2 == 0 { [230, 120, 30] } else { [240, 240, 235] };
        image::Rgba([c[0], c[1], c[2], (250 - x * 16) as u8])
    });
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).expect("encodes");
    bytes
}

/// Writes the glTF of [`gltf_cases`] (and its PNG) under `target/test-output/truth_gltf/`.
fn written_gltf() -> PathBuf {
    use common::{b64, f32s};
    // Two vertex orders of the unit quad: a strip's (−−, +−, −+, ++) and a fan's (−−, +−, ++, −+).
    let strip = f32s(&[-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, -0.5, 0.5, 0.0, 0.5, 0.5, 0.0]);
    let fan = f32s(&[-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, 0.5, 0.5, 0.0, -0.5, 0.5, 0.0]);
    let normals = f32s(&[0.0, 0.0, 1.0].repeat(4));
    let strip_uv = f32s(&[0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]);
    let fan_uv = f32s(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    let colours: Vec<u8> = [[255u8, 60, 60, 255], [60, 255, 60, 255], [60, 60, 255, 255], [255, 255, 60, 255]].concat();
    let indices: Vec<u8> = [0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect();
    let data = [strip, fan, normals, strip_uv, fan_uv, colours, indices].concat();
    let view = |offset: usize, len: usize| format!(r#"{{ "buffer": 0, "byteOffset": {offset}, "byteLength": {len} }}"#);
    let views = [view(0, 48), view(48, 48), view(96, 48), view(144, 32), view(176, 32), view(208, 16), view(224, 12)];
    let text = format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "extensionsUsed": ["KHR_texture_transform", "KHR_lights_punctual"],
  "extensions": {{ "KHR_lights_punctual": {{ "lights": [
    {{ "type": "point", "color": [1.0, 0.95, 0.9], "intensity": 9.0 }},
    {{ "type": "directional", "color": [0.6, 0.7, 1.0], "intensity": 0.6 }}
  ] }} }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0, 1, 2, 3, 4, 5, 6] }} ],
  "nodes": [
    {{ "mesh": 0, "translation": [-1.1, 0.55, 0.0] }},
    {{ "mesh": 1, "translation": [0.1, 0.55, 0.0], "rotation": [0.0, 0.2588190, 0.0, 0.9659258] }},
    {{ "mesh": 2, "translation": [-0.55, 0.2, 0.45] }},
    {{ "mesh": 3, "translation": [1.15, -0.45, 0.0], "scale": [-1.5, 1.0, 1.0] }},
    {{ "camera": 0, "translation": [0.1, 0.25, 3.0] }},
    {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 0 }} }}, "translation": [1.5, 2.0, 2.5] }},
    {{ "extensions": {{ "KHR_lights_punctual": {{ "light": 1 }} }}, "rotation": [-0.3826834, 0.0, 0.0, 0.9238795] }}
  ],
  "cameras": [ {{ "type": "perspective", "perspective": {{ "yfov": 0.8, "znear": 0.1, "zfar": 50.0, "aspectRatio": 1.333 }} }} ],
  "meshes": [
    {{ "primitives": [ {{ "mode": 5, "attributes": {{ "POSITION": 0, "NORMAL": 2, "TEXCOORD_0": 3, "COLOR_0": 5 }}, "material": 0 }} ] }},
    {{ "primitives": [ {{ "mode": 6, "attributes": {{ "POSITION": 1, "NORMAL": 2, "TEXCOORD_0": 4 }}, "material": 1 }} ] }},
    {{ "primitives": [ {{ "attributes": {{ "POSITION": 1, "NORMAL": 2, "TEXCOORD_0": 4 }}, "indices": 6, "material": 2 }} ] }},
    {{ "primitives": [ {{ "mode": 6, "attributes": {{ "POSITION": 1, "NORMAL": 2, "COLOR_0": 5 }}, "material": 3 }} ] }}
  ],
  "materials": [
    {{ "name": "transformed", "emissiveFactor": [0.05, 0.02, 0.0],
       "pbrMetallicRoughness": {{ "metallicFactor": 0.3, "roughnessFactor": 0.5,
         "baseColorTexture": {{ "index": 0, "extensions": {{ "KHR_texture_transform":
           {{ "offset": [0.1, 0.2], "rotation": 0.3, "scale": [1.5, 1.5] }} }} }} }} }},
    {{ "name": "cutout", "alphaMode": "MASK", "alphaCutoff": 0.4,
       "pbrMetallicRoughness": {{ "metallicFactor": 0.0, "roughnessFactor": 0.7, "baseColorTexture": {{ "index": 1 }} }} }},
    {{ "name": "glass", "alphaMode": "BLEND",
       "pbrMetallicRoughness": {{ "baseColorFactor": [0.3, 0.5, 1.0, 0.5], "metallicFactor": 0.0, "roughnessFactor": 0.3,
         "baseColorTexture": {{ "index": 0 }} }} }},
    {{ "name": "mirrored", "pbrMetallicRoughness": {{ "baseColorFactor": [0.9, 0.9, 0.9, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.4 }} }}
  ],
  "textures": [ {{ "source": 0, "sampler": 0 }}, {{ "source": 0, "sampler": 1 }} ],
  "samplers": [
    {{ "magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33648 }},
    {{ "magFilter": 9728, "minFilter": 9985, "wrapS": 33071, "wrapT": 33071 }}
  ],
  "images": [ {{ "uri": "checker.png" }} ],
  "buffers": [ {{ "byteLength": {len}, "uri": "{uri}" }} ],
  "bufferViews": [ {views} ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0] }},
    {{ "bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2" }},
    {{ "bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC2" }},
    {{ "bufferView": 5, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4" }},
    {{ "bufferView": 6, "componentType": 5123, "count": 6, "type": "SCALAR" }}
  ]
}}"#,
        len = data.len(),
        uri = b64(&data),
        views = views.join(", "),
    );
    let dir = common::output_dir("truth_gltf");
    std::fs::create_dir_all(&dir).expect("folder");
    std::fs::write(dir.join("checker.png"), checker_png()).expect("png");
    let path = dir.join("written.gltf");
    std::fs::write(&path, text).expect("gltf");
    path
}

#[test]
fn the_gpu_matches_the_raster_truth_on_every_gltf_sample_as_written() {
    let mut renderer = common::renderer();
    let cases = gltf_cases();
    for case in &cases {
        let raster = Raster::new(&case.desc).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let judged = raster.judge();
        let gpu = common::gpu(&mut renderer, &case.product);
        hold(case, &raster, &judged, &gpu, "gpu");
    }
}
