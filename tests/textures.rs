//! Textures, vertex colours and alpha modes: GPU against the CPU rasteriser (which reads
//! the same mip chain through `Texture::sample`), on scenes written by the test itself.

use shade_test_common as common;

use common::{Tolerance, assert_close};
use shade::reference::{Precision, rasterize};
use shade::{Frame, Scene};
use std::path::{Path, PathBuf};

/// Texture differences come from filtering precision (8-bit sub-texel weights on the GPU)
/// and the GPU's approximate level of detail where mip levels blend.
const TEXTURED: Tolerance =
    Tolerance { mean_steps: 0.25, p99_steps: 2, max_steps: 255, over_fraction: 0.004, threshold: 3 };

/// A 64×64 RGBA texture: 8×8 checker of saturated colours, alpha 0 in the left quarter.
fn write_texture(dir: &Path) -> PathBuf {
    let n = 64u32;
    let palette = [[230, 40, 40], [40, 200, 60], [50, 80, 230], [240, 220, 60]];
    let img = image::RgbaImage::from_fn(n, n, |x, y| {
        let c = palette[((x / 8 + y / 8) % 4) as usize];
        let a = if x < n / 4 { 0 } else { 255 };
        image::Rgba([c[0], c[1], c[2], a])
    });
    let path = dir.join("checker.png");
    img.save(&path).expect("writes the test texture");
    path
}

fn scene(test: &str, body: &str) -> Scene {
    let dir = common::output_dir(test);
    std::fs::create_dir_all(&dir).expect("output folder");
    write_texture(&dir);
    let text = format!(
        r#"
[output]
width = 192
height = 144
msaa = 4
background = [0.05, 0.05, 0.08]

[camera]
eye = [0.0, 1.6, 4.2]
target = [0.0, 0.2, 0.0]

[[lights]]
kind = "ambient"
color = [0.15, 0.15, 0.15]

[[lights]]
kind = "point"
position = [2.0, 3.0, 3.0]
intensity = 14.0

[[lights]]
kind = "directional"
direction = [-0.3, -1.0, -0.4]
intensity = 0.6
{body}"#
    );
    Scene::from_toml_str_in(&text, &format!("{test}.toml"), test, &dir).unwrap_or_else(|e| panic!("{test}: {e}"))
}

fn gpu_vs_cpu(test: &str, scene: &Scene) -> Frame {
    let mut renderer = common::renderer();
    let gpu = common::gpu(&mut renderer, scene);
    let reference = common::Reference::new(&renderer, scene, Precision::F64);
    let (cpu, mask) = (reference.frame(), reference.whole());
    let stats = assert_close(test, &gpu, cpu, mask.as_deref(), reference.texture_tolerance(TEXTURED));
    println!("{test}: {stats}");
    gpu.save(common::output_dir(test).join("gpu.png")).expect("saves");
    gpu
}

#[test]
fn textured_shapes_match_the_cpu_rasteriser() {
    let scene = scene(
        "textured_shapes",
        r#"
[materials.floor]
texture = "checker.png"
specular = [0.2, 0.2, 0.2]
shininess = 16.0

[materials.ball]
texture = "checker.png"
texture_filter = "bilinear"
specular = [0.5, 0.5, 0.5]

[materials.box]
texture = "checker.png"
texture_filter = "nearest"
texture_wrap = "clamp"

[[objects]]
shape = "plane"
size = 12.0
material = "floor"
translate = [0.0, -0.6, 0.0]
scale = [1.0, 1.0, 1.0]

[[objects]]
shape = "sphere"
radius = 0.6
material = "ball"
translate = [-0.8, 0.1, 0.0]

[[objects]]
shape = "cube"
size = 0.9
material = "box"
translate = [0.9, 0.0, 0.2]
rotate = [0.0, 30.0, 0.0]
"#,
    );
    let frame = gpu_vs_cpu("textured_shapes", &scene);
    assert!(frame.pixels.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn alpha_mask_blend_and_single_sided_match_the_cpu_rasteriser() {
    let scene = scene(
        "alpha_modes",
        r#"
[materials.cutout]
texture = "checker.png"
texture_wrap = "clamp"
alpha = "mask"
alpha_cutoff = 0.5
double_sided = false

[materials.glass]
diffuse = [0.2, 0.4, 0.9]
specular = [0.8, 0.8, 0.8]
opacity = 0.4
alpha = "blend"

[materials.tinted]
diffuse = [0.9, 0.5, 0.1]
opacity = 0.6
alpha = "blend"

[materials.solid]
diffuse = [0.7, 0.7, 0.7]

[[objects]]
shape = "cube"
size = 0.8
material = "solid"
translate = [0.0, -0.2, -1.0]

[[objects]]
shape = "plane"
size = 1.6
material = "cutout"
translate = [-0.9, 0.3, 0.4]
rotate = [70.0, 0.0, 0.0]

[[objects]]
shape = "plane"
size = 1.6
material = "cutout"
translate = [1.0, 0.3, 0.4]
rotate = [-110.0, 0.0, 0.0]

[[objects]]
shape = "sphere"
radius = 0.5
material = "glass"
translate = [0.3, 0.1, 0.8]

[[objects]]
shape = "sphere"
radius = 0.7
material = "tinted"
translate = [-0.2, 0.0, 0.0]
"#,
    );
    let frame = gpu_vs_cpu("alpha_modes", &scene);
    assert_eq!(frame.non_finite_counts(), (0, 0));
    // The plane turned away (rotate -110°) is single-sided and culled: the frame is the
    // scene's without it, bit for bit, on both backends; drawn double-sided, it shows.
    let mut without = scene.clone();
    without.objects.remove(2);
    let mut renderer = common::renderer();
    assert!(common::gpu(&mut renderer, &without).pixels == frame.pixels, "the culled plane changed the GPU frame");
    assert!(rasterize(&without, Precision::F64).ok() == rasterize(&scene, Precision::F64).ok(), "… and the CPU frame");
    let mut two_sided = scene.clone();
    two_sided.materials.iter_mut().for_each(|m| m.double_sided = true);
    let shown = common::gpu(&mut renderer, &two_sided);
    let changed = shown.pixels.iter().zip(&frame.pixels).filter(|(a, b)| a != b).count();
    assert!(changed > 500, "drawn double-sided the plane changes only {changed} pixels");
}

#[test]
fn textures_are_uploaded_once_and_released_with_the_scene() {
    let scene = scene(
        "texture_residency",
        "[materials.t]\ntexture = \"checker.png\"\n[[objects]]\nshape = \"sphere\"\nmaterial = \"t\"\n",
    );
    let mut renderer = common::renderer();
    common::gpu(&mut renderer, &scene);
    let bytes = renderer.texture_bytes();
    // 64² + 32² + … + 1 texels of 4 bytes, and the 1×1 white stand-in.
    assert_eq!(bytes, (64 * 64 + 32 * 32 + 16 * 16 + 8 * 8 + 4 * 4 + 2 * 2 + 1 + 1) * 4);
    common::gpu(&mut renderer, &scene);
    assert_eq!(renderer.texture_bytes(), bytes, "a second frame uploads nothing new");
    drop(scene);
    common::gpu(&mut renderer, &Scene::default_scene());
    assert_eq!(renderer.texture_bytes(), 4, "only the white stand-in stays");
}

#[test]
fn a_texture_budget_refuses_before_allocating_and_the_renderer_recovers() {
    let scene = scene(
        "texture_budget",
        "[materials.t]\ntexture = \"checker.png\"\n[[objects]]\nshape = \"sphere\"\nmaterial = \"t\"\n",
    );
    let mut renderer = common::renderer();
    renderer.set_texture_budget(Some(8 << 10));
    let e = renderer.render(&scene).expect_err("over budget");
    let name = common::output_dir("texture_budget").join("checker.png");
    let name = std::fs::canonicalize(&name).unwrap_or(name);
    assert!(matches!(e, shade::Error::TextureBudget { needed_kib: 22, used_kib: 0, budget_kib: 8, .. }), "{e:?}");
    assert_eq!(e.exit_code(), 1, "a scene too large for its budget is bad input");
    assert_eq!(
        e.to_string(),
        format!(
            "out of GPU memory: the textures need 22 KiB more (largest: {}), 0 KiB of the 8 KiB budget are in use",
            name.display()
        )
    );
    assert_eq!(renderer.texture_bytes(), 0, "nothing was allocated");
    // Untextured scenes still render on the same renderer, and the scene does once the budget allows.
    common::gpu(&mut renderer, &Scene::default_scene());
    renderer.set_texture_budget(Some(64 << 10));
    common::gpu(&mut renderer, &scene);
}

/// Gouraud surfaces with textures: the base texture modulates the interpolated colour and
/// the emission is added per fragment, times the emissive texture (not modulated by the
/// base texture, as per pixel) — GPU against the CPU rasteriser.
#[test]
fn gouraud_textured_emission_matches_the_cpu_rasteriser() {
    let body = |emissive_texture: &str| {
        format!(
            r#"
[materials.glow]
texture = "checker.png"
{emissive_texture}
emissive = [0.6, 0.5, 0.2]
specular = [0.3, 0.3, 0.3]

[[objects]]
shape = "sphere"
radius = 0.9
material = "glow"
shading = "gouraud"
"#
        )
    };
    let textured = scene("gouraud_emission", &body("emissive_texture = \"checker.png\""));
    let frame = gpu_vs_cpu("gouraud_emission", &textured);
    let plain = gpu_vs_cpu("gouraud_emission_plain", &scene("gouraud_emission_plain", &body("")));
    // The emissive texture's black-alpha quarter still emits (only RGB counts): the frames differ
    // where the texture's colours modulate E.
    let differ = frame.pixels.iter().zip(&plain.pixels).filter(|(a, b)| (a[0] - b[0]).abs() > 0.05).count();
    assert!(differ > 500, "the emissive texture changed only {differ} pixels under Gouraud");
}
