//! The truth's own reading of a scene: the TOML file parsed with the `toml` crate and glTF
//! models with the `gltf` crate (images decoded with `image`), into plain structs of this
//! module. Nothing here calls shade: every default and every mapping is written out from
//! README's "Scene format" and "glTF" sections (the value each field takes when absent, the
//! metallic-roughness → Phong mapping, KHR_lights_punctual, KHR_texture_transform), from
//! the glTF 2.0 specification (node transforms, primitive modes, flat normals where none
//! are given, samplers) and from IEC 61966-2-1 (sRGB).
#![allow(dead_code)]

use glam::{DVec2, DVec3, DVec4};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::{Table, Value};

/// A 3×3 matrix as rows.
pub type Rows = [[f64; 3]; 3];

/// An affine map `p ↦ m p + t` (object to world), written entry by entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    /// The linear part, as rows.
    pub m: Rows,
    /// The translation.
    pub t: DVec3,
}

impl Affine {
    /// The identity.
    pub const IDENTITY: Affine = Affine { m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], t: DVec3::ZERO };

    /// `self ∘ other`: `other` applied first.
    pub fn then(&self, other: &Affine) -> Affine {
        let (a, b) = (self.m, other.m);
        Affine {
            m: std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())),
            t: self.vector(other.t) + self.t,
        }
    }

    /// `m v`.
    pub fn vector(&self, v: DVec3) -> DVec3 {
        let r = self.m;
        DVec3::new(
            r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z,
        )
    }

    /// `m p + t`.
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.vector(p) + self.t
    }

    /// The determinant of `m`.
    pub fn det(&self) -> f64 {
        let m = self.m;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    /// The normal matrix, the inverse transpose of `m`: the cofactor matrix over the
    /// determinant (README: "normals go through the inverse transpose of M's 3×3").
    pub fn normal_matrix(&self) -> Rows {
        let m = self.m;
        let c = |i: usize, j: usize| {
            let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
            let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
            m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
        };
        let det = self.det();
        std::array::from_fn(|i| std::array::from_fn(|j| c(i, j) / det))
    }

    /// `T · Rz · Ry · Rx · S` (README, "Scene format": rotations in degrees about X, then
    /// Y, then Z), entry by entry.
    pub fn trs(translate: DVec3, rotate_deg: DVec3, scale: DVec3) -> Affine {
        let rot = |deg: f64, axis: usize| {
            let (s, c) = deg.to_radians().sin_cos();
            let m = match axis {
                0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
                1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
                _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            };
            Affine { m, t: DVec3::ZERO }
        };
        let s = Affine { m: [[scale.x, 0.0, 0.0], [0.0, scale.y, 0.0], [0.0, 0.0, scale.z]], t: DVec3::ZERO };
        let r = rot(rotate_deg.z, 2).then(&rot(rotate_deg.y, 1)).then(&rot(rotate_deg.x, 0));
        Affine { t: translate, ..r.then(&s) }
    }

    /// A glTF node matrix (column-major 4×4, affine).
    pub fn from_columns(c: [[f32; 4]; 4]) -> Affine {
        Affine {
            m: std::array::from_fn(|i| std::array::from_fn(|j| c[j][i] as f64)),
            t: DVec3::new(c[3][0] as f64, c[3][1] as f64, c[3][2] as f64),
        }
    }
}

/// `rows · v`.
pub fn mul(rows: &Rows, v: DVec3) -> DVec3 {
    Affine { m: *rows, t: DVec3::ZERO }.vector(v)
}

/// The IEC 61966-2-1 decoding of an sRGB value in [0, 1].
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// The IEC 61966-2-1 encoding of a linear value, clamped to [0, 1].
pub fn linear_to_srgb(v: f64) -> f64 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.0031308 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

/// One mip level: RGBA8 texels, row-major from the top, RGB sRGB-encoded, alpha linear.
#[derive(Clone, Debug)]
pub struct Level {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The texels.
    pub texels: Vec<[u8; 4]>,
}

impl Level {
    /// Texel `(i, j)` as linear RGBA (sRGB decoded before filtering, as Vulkan samples an
    /// `_SRGB` format).
    pub fn linear(&self, i: u32, j: u32) -> DVec4 {
        static DECODED: std::sync::OnceLock<[f64; 256]> = std::sync::OnceLock::new();
        let table = DECODED.get_or_init(|| std::array::from_fn(|c| srgb_to_linear(c as f64 / 255.0)));
        let t = self.texels[(j * self.width + i) as usize];
        DVec4::new(table[t[0] as usize], table[t[1] as usize], table[t[2] as usize], t[3] as f64 / 255.0)
    }
}

/// A decoded image with its mip chain, built here as README says ("a mip chain
/// box-filtered in linear light on load", each level stored as 8-bit sRGB — the GPU reads
/// `Rgba8UnormSrgb` levels): each texel of the next level is the linear mean of a 2×2
/// block, and where a side is odd its last row or column joins the block beside it.
#[derive(Debug)]
pub struct Image {
    /// Level 0 first, down to 1×1.
    pub levels: Vec<Level>,
}

impl Image {
    /// The chain of `width × height` texels.
    pub fn new(width: u32, height: u32, texels: Vec<[u8; 4]>) -> Image {
        let mut levels = vec![Level { width, height, texels }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let (w, h) = ((last.width / 2).max(1), (last.height / 2).max(1));
            // The source rows or columns block `k` of `n` output texels averages.
            let span = |k: u32, n: u32, side: u32| {
                let first = (2 * k).min(side - 1);
                let last = if k == n - 1 { side - 1 } else { 2 * k + 1 };
                first..=last
            };
            let mut texels = Vec::with_capacity((w * h) as usize);
            for y in 0..h {
                for x in 0..w {
                    let (mut sum, mut count) = (DVec4::ZERO, 0.0);
                    for j in span(y, h, last.height) {
                        for i in span(x, w, last.width) {
                            sum += last.linear(i, j);
                            count += 1.0;
                        }
                    }
                    let c = sum / count;
                    let e = |v: f64| (linear_to_srgb(v) * 255.0).round() as u8;
                    texels.push([e(c.x), e(c.y), e(c.z), (c.w.clamp(0.0, 1.0) * 255.0).round() as u8]);
                }
            }
            levels.push(Level { width: w, height: h, texels });
        }
        Image { levels }
    }

    /// Decodes PNG or JPEG bytes with the `image` crate.
    pub fn decode(bytes: &[u8]) -> Image {
        let img = image::load_from_memory(bytes).expect("the image decodes").to_rgba8();
        let (w, h) = img.dimensions();
        Image::new(w, h, img.pixels().map(|p| p.0).collect())
    }
}

/// Wrap mode per axis (Vulkan's address modes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wrap {
    Repeat,
    Mirror,
    Clamp,
}

/// Filter within a level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    Nearest,
    Linear,
}

/// How a texture is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    pub wrap: [Wrap; 2],
    pub mag: Filter,
    pub min: Filter,
    /// Between levels; `None`: level 0 only.
    pub mip: Option<Filter>,
}

/// A texture as a material uses it: the image, its sampler, the texture coordinate set and
/// KHR_texture_transform's affine map `uv' = A uv + b` as rows `[[a00, a01, b0], [a10, a11, b1]]`.
#[derive(Clone, Debug)]
pub struct Map {
    pub image: Arc<Image>,
    pub sampler: Sampler,
    pub set: usize,
    pub transform: [[f64; 3]; 2],
}

/// The identity texture transform.
pub const NO_TRANSFORM: [[f64; 3]; 2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// How a material's alpha is used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Alpha {
    Opaque,
    /// Fragments with alpha below the cutoff are discarded.
    Mask(f64),
    /// Composited over what lies behind, `c = α c_src + (1 − α) c_dst`.
    Blend,
}

/// A material.
#[derive(Clone, Debug)]
pub struct Material {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    pub shininess: f64,
    pub emissive: DVec3,
    /// Multiplies R_d and R_a (its alpha the opacity).
    pub base: Option<Map>,
    /// Multiplies E.
    pub emissive_map: Option<Map>,
    pub opacity: f64,
    pub alpha: Alpha,
    pub double_sided: bool,
}

impl Material {
    /// README: "diffuse … default [0.8, 0.8, 0.8]", ambient = diffuse, no specular, α 32.
    pub fn grey() -> Material {
        Material {
            ambient: DVec3::splat(0.8),
            diffuse: DVec3::splat(0.8),
            specular: DVec3::ZERO,
            shininess: 32.0,
            emissive: DVec3::ZERO,
            base: None,
            emissive_map: None,
            opacity: 1.0,
            alpha: Alpha::Opaque,
            double_sided: true,
        }
    }
}

/// A light's shadow map, where it asks for shadows (README, "Shadows": the side in texels,
/// default 2048, and the PCF radius r, default 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowMap {
    pub resolution: u32,
    pub softness: u32,
}

/// A light (README's light table; L = colour · intensity).
#[derive(Clone, Copy, Debug)]
pub enum Light {
    Ambient {
        radiance: DVec3,
    },
    Point {
        position: DVec3,
        radiance: DVec3,
        range: Option<f64>,
        shadows: Option<ShadowMap>,
    },
    Spot {
        position: DVec3,
        direction: DVec3,
        cutoff_deg: f64,
        inner_deg: Option<f64>,
        exponent: f64,
        radiance: DVec3,
        range: Option<f64>,
        shadows: Option<ShadowMap>,
    },
    Directional {
        direction: DVec3,
        radiance: DVec3,
        shadows: Option<ShadowMap>,
    },
    /// README's point light with a radius: a sphere of radiance L.
    Sphere {
        position: DVec3,
        radius: f64,
        radiance: DVec3,
        shadows: bool,
    },
    /// README's spot light with a radius: a sphere of radiance L within the cone.
    SpotSphere {
        position: DVec3,
        direction: DVec3,
        cutoff_deg: f64,
        inner_deg: Option<f64>,
        exponent: f64,
        radius: f64,
        radiance: DVec3,
        shadows: bool,
    },
    /// README's disc light: centre, the side it emits to, its radius.
    Disc {
        position: DVec3,
        direction: DVec3,
        radius: f64,
        radiance: DVec3,
        shadows: bool,
    },
    /// README's rect light: centre, the side it emits to, the width's direction, its size.
    Rect {
        position: DVec3,
        direction: DVec3,
        tangent: DVec3,
        width: f64,
        height: f64,
        radiance: DVec3,
        shadows: bool,
    },
}

/// How often an object is lit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shading {
    Flat,
    Gouraud,
    Phong,
    Raycast,
}

/// A triangle mesh as data: what a file holds or what the documented tessellation makes.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinate sets (u right, v down), each one per position.
    pub uvs: Vec<Vec<[f32; 2]>>,
    /// Linear RGBA vertex colours, one per position, or none.
    pub colors: Vec<[f32; 4]>,
    /// Triangles, wound counter-clockwise seen from their front.
    pub triangles: Vec<[u32; 3]>,
}

/// A shape in its own space.
#[derive(Clone, Debug)]
pub enum Shape {
    Sphere { radius: f64, segments: u32, rings: u32 },
    Plane { size: f64 },
    Cube { size: f64 },
    Torus { major: f64, minor: f64, segments: u32, rings: u32 },
    Mesh(Arc<MeshData>),
}

/// An object: shape, material, placement `M = T · Rz · Ry · Rx · S · B`.
#[derive(Clone, Debug)]
pub struct Object {
    pub shape: Shape,
    pub material: usize,
    pub place: Affine,
    /// Translate, rotate (degrees) and scale where the placement has no base matrix.
    pub trs: Option<(DVec3, DVec3, DVec3)>,
    pub shading: Shading,
}

/// The camera (README: right-handed look-at, vertical field of view).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub eye: DVec3,
    pub target: DVec3,
    pub up: DVec3,
    pub fov_y_deg: f64,
    pub near: f64,
    pub far: f64,
}

/// A whole scene as the truth reads it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub msaa: u32,
    pub background: DVec3,
    /// `[output] light_error` and `max_error`: culling lights and error budgets change what
    /// is drawn; the truth does not model them.
    pub light_error: f64,
    pub max_error: f64,
    pub camera: Camera,
    pub blinn: bool,
    pub materials: Vec<Material>,
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
}

fn num(v: &Value) -> f64 {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap_or_else(|| panic!("not a number: {v}"))
}

fn get_f(t: &Table, key: &str, default: f64) -> f64 {
    t.get(key).map_or(default, num)
}

fn get_v3(t: &Table, key: &str, default: DVec3) -> DVec3 {
    t.get(key).map_or(default, |v| {
        let a = v.as_array().unwrap_or_else(|| panic!("{key}: not an array"));
        DVec3::new(num(&a[0]), num(&a[1]), num(&a[2]))
    })
}

fn get_s<'a>(t: &'a Table, key: &str) -> Option<&'a str> {
    t.get(key).and_then(Value::as_str)
}

fn get_b(t: &Table, key: &str, default: bool) -> bool {
    t.get(key).and_then(Value::as_bool).unwrap_or(default)
}

fn empty() -> Table {
    Table::new()
}

fn shading_of(word: &str) -> Shading {
    match word {
        "flat" => Shading::Flat,
        "gouraud" => Shading::Gouraud,
        "phong" => Shading::Phong,
        "raycast" => Shading::Raycast,
        other => panic!("unknown shading {other}"),
    }
}

/// Images read so far, by path.
#[derive(Default)]
struct Images(Vec<(PathBuf, Arc<Image>)>);

impl Images {
    fn get(&mut self, path: &Path) -> Arc<Image> {
        if let Some((_, i)) = self.0.iter().find(|(p, _)| p == path) {
            return i.clone();
        }
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let image = Arc::new(Image::decode(&bytes));
        self.0.push((path.to_owned(), image.clone()));
        image
    }
}

impl Scene {
    /// The scene a TOML file describes; texture and model paths are relative to `dir`.
    pub fn from_toml(text: &str, name: &str, dir: &Path) -> Scene {
        let root: Table = toml::from_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let table = |key: &str| root.get(key).and_then(Value::as_table).cloned().unwrap_or_else(empty);
        let output = table("output");
        let cam = table("camera");
        let camera = Camera {
            eye: get_v3(&cam, "eye", DVec3::new(f64::NAN, f64::NAN, f64::NAN)),
            target: get_v3(&cam, "target", DVec3::ZERO),
            up: get_v3(&cam, "up", DVec3::Y),
            fov_y_deg: get_f(&cam, "fov_y", 45.0),
            near: get_f(&cam, "near", 0.1),
            far: get_f(&cam, "far", 100.0),
        };
        assert!(camera.eye.is_finite(), "{name}: the camera needs an eye");
        let mut images = Images::default();
        let mut names = vec![];
        let mut materials = vec![];
        for (key, value) in table("materials") {
            let m = value.as_table().expect("a material is a table");
            let diffuse = get_v3(m, "diffuse", DVec3::splat(0.8));
            let wrap = match get_s(m, "texture_wrap").unwrap_or("repeat") {
                "repeat" => Wrap::Repeat,
                "mirror" => Wrap::Mirror,
                "clamp" => Wrap::Clamp,
                other => panic!("unknown wrap {other}"),
            };
            // README: trilinear | bilinear (nearest mip level) | nearest (the nearest texel of
            // the nearest level).
            let (mag, min, mip) = match get_s(m, "texture_filter").unwrap_or("trilinear") {
                "trilinear" => (Filter::Linear, Filter::Linear, Filter::Linear),
                "bilinear" => (Filter::Linear, Filter::Linear, Filter::Nearest),
                "nearest" => (Filter::Nearest, Filter::Nearest, Filter::Nearest),
                other => panic!("unknown filter {other}"),
            };
            let sampler = Sampler { wrap: [wrap; 2], mag, min, mip: Some(mip) };
            let mut map = |field: &str| {
                get_s(m, field).map(|file| Map {
                    image: images.get(&dir.join(file)),
                    sampler,
                    set: 0,
                    transform: NO_TRANSFORM,
                })
            };
            let (base, emissive_map) = (map("texture"), map("emissive_texture"));
            let alpha = match get_s(m, "alpha").unwrap_or("opaque") {
                "opaque" => Alpha::Opaque,
                "mask" => Alpha::Mask(get_f(m, "alpha_cutoff", 0.5)),
                "blend" => Alpha::Blend,
                other => panic!("unknown alpha {other}"),
            };
            materials.push(Material {
                ambient: get_v3(m, "ambient", diffuse),
                diffuse,
                specular: get_v3(m, "specular", DVec3::ZERO),
                shininess: get_f(m, "shininess", 32.0),
                emissive: get_v3(m, "emissive", DVec3::ZERO),
                base,
                emissive_map,
                opacity: get_f(m, "opacity", 1.0),
                alpha,
                double_sided: get_b(m, "double_sided", true),
            });
            names.push(key.clone());
        }
        let lights = root
            .get("lights")
            .and_then(Value::as_array)
            .map(|a| a.iter().map(|l| light(l.as_table().expect("a light is a table"))).collect())
            .unwrap_or_default();
        let default_shading = get_s(&root, "shading").map_or(Shading::Phong, shading_of);
        let mut objects = vec![];
        let mut grey = None;
        for o in root.get("objects").and_then(Value::as_array).map(Vec::as_slice).unwrap_or(&[]) {
            let o = o.as_table().expect("an object is a table");
            let shading = get_s(o, "shading").map_or(default_shading, shading_of);
            let scale = match o.get("scale") {
                None => DVec3::ONE,
                Some(v) if v.as_array().is_some() => get_v3(o, "scale", DVec3::ONE),
                Some(v) => DVec3::splat(num(v)),
            };
            let (translate, rotate) = (get_v3(o, "translate", DVec3::ZERO), get_v3(o, "rotate", DVec3::ZERO));
            let place = Affine::trs(translate, rotate, scale);
            let mut material_of = |name: Option<&str>, materials: &mut Vec<Material>| match name {
                Some(n) => names.iter().position(|m| m == n).unwrap_or_else(|| panic!("no material {n}")),
                // README: objects without a material are grey diffuse.
                None => *grey.get_or_insert_with(|| {
                    materials.push(Material::grey());
                    materials.len() - 1
                }),
            };
            let shape = match get_s(o, "shape").expect("an object has a shape") {
                "sphere" => Shape::Sphere {
                    radius: get_f(o, "radius", 1.0),
                    segments: get_f(o, "segments", 64.0) as u32,
                    rings: get_f(o, "rings", 32.0) as u32,
                },
                "plane" => Shape::Plane { size: get_f(o, "size", 2.0) },
                "cube" => Shape::Cube { size: get_f(o, "size", 2.0) },
                "torus" => Shape::Torus {
                    major: get_f(o, "major", 1.0),
                    minor: get_f(o, "minor", 0.25),
                    segments: get_f(o, "segments", 64.0) as u32,
                    rings: get_f(o, "rings", 32.0) as u32,
                },
                "gltf" => {
                    // README: the model's meshes, each under its node matrix, then the
                    // object's transform; `material` overrides the model's; its lights and
                    // cameras are not imported.
                    let path = dir.join(get_s(o, "path").expect("a glTF object has a path"));
                    let model = Gltf::read(&path, 1.0);
                    let forced = get_s(o, "material").map(|n| material_of(Some(n), &mut materials));
                    let offset = materials.len();
                    materials.extend(model.materials.iter().cloned());
                    for m in model.objects {
                        objects.push(Object {
                            material: forced.unwrap_or(m.material + offset),
                            place: place.then(&m.place),
                            trs: None,
                            shading,
                            shape: m.shape,
                        });
                    }
                    continue;
                }
                other => panic!("unknown shape {other}"),
            };
            let material = material_of(get_s(o, "material"), &mut materials);
            objects.push(Object { shape, material, place, trs: Some((translate, rotate, scale)), shading });
        }
        Scene {
            name: name.to_owned(),
            width: get_f(&output, "width", 800.0) as u32,
            height: get_f(&output, "height", 600.0) as u32,
            msaa: get_f(&output, "msaa", 4.0) as u32,
            background: get_v3(&output, "background", DVec3::ZERO),
            light_error: get_f(&output, "light_error", 0.0),
            max_error: get_f(&output, "max_error", 0.0),
            camera,
            blinn: get_s(&root, "specular_model") == Some("blinn-phong"),
            materials,
            lights,
            objects,
        }
    }

    /// A TOML scene file.
    pub fn load(path: &Path) -> Scene {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = path.file_stem().expect("a file name").to_string_lossy();
        Scene::from_toml(&text, &name, path.parent().expect("a folder"))
    }

    /// A glTF file as a scene, as README's "glTF" section says `shade render model.gltf`
    /// draws it: its default scene, lights and first perspective camera; without a camera
    /// one that frames the bounds, without lights an ambient 0.15 and a key light from the
    /// camera's upper left; the output's defaults (800 × 600, MSAA 4, black).
    pub fn from_gltf(path: &Path) -> Scene {
        let model = Gltf::read(path, 1.0);
        let camera = model.camera.unwrap_or_else(|| frame_bounds(&model.objects));
        let mut lights = model.lights;
        if !lights.iter().any(|l| !matches!(l, Light::Ambient { .. })) {
            lights.extend(default_rig(&camera));
        }
        Scene {
            name: path.file_stem().expect("a file name").to_string_lossy().into_owned(),
            width: 800,
            height: 600,
            msaa: 4,
            background: DVec3::ZERO,
            light_error: 0.0,
            max_error: 0.0,
            camera,
            blinn: false,
            materials: model.materials,
            lights,
            objects: model.objects,
        }
    }

    /// The world-space vertices of every mesh object (tessellated shapes included).
    pub fn world_points(&self) -> Vec<DVec3> {
        let mut out = vec![];
        for o in &self.objects {
            let mesh = super::raster::mesh_of(&o.shape);
            out.extend(mesh.positions.iter().map(|p| o.place.point(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))));
        }
        out
    }
}

/// One `[[lights]]` table.
fn light(l: &Table) -> Light {
    let radiance = get_v3(l, "color", DVec3::ONE) * get_f(l, "intensity", 1.0);
    let range = l.get("range").map(num);
    let shadows = get_b(l, "shadows", false).then(|| ShadowMap {
        resolution: get_f(l, "shadow_resolution", 2048.0) as u32,
        softness: get_f(l, "shadow_softness", 1.0) as u32,
    });
    match get_s(l, "kind").expect("a light has a kind") {
        "ambient" => Light::Ambient { radiance },
        "point" if get_f(l, "radius", 0.0) > 0.0 => Light::Sphere {
            position: get_v3(l, "position", DVec3::ZERO),
            radius: get_f(l, "radius", 0.0),
            radiance,
            shadows: shadows.is_some(),
        },
        "point" => Light::Point { position: get_v3(l, "position", DVec3::ZERO), radiance, range, shadows },
        "spot" if get_f(l, "radius", 0.0) > 0.0 => Light::SpotSphere {
            position: get_v3(l, "position", DVec3::ZERO),
            direction: get_v3(l, "direction", DVec3::NEG_Y),
            cutoff_deg: get_f(l, "cutoff", f64::NAN),
            inner_deg: l.get("inner_cutoff").map(num),
            exponent: get_f(l, "exponent", 0.0),
            radius: get_f(l, "radius", 0.0),
            radiance,
            shadows: shadows.is_some(),
        },
        "spot" => Light::Spot {
            position: get_v3(l, "position", DVec3::ZERO),
            direction: get_v3(l, "direction", DVec3::NEG_Y),
            cutoff_deg: get_f(l, "cutoff", f64::NAN),
            inner_deg: l.get("inner_cutoff").map(num),
            exponent: get_f(l, "exponent", 0.0),
            radiance,
            range,
            shadows,
        },
        "directional" => Light::Directional { direction: get_v3(l, "direction", DVec3::NEG_Y), radiance, shadows },
        "rect" => Light::Rect {
            position: get_v3(l, "position", DVec3::ZERO),
            direction: get_v3(l, "direction", DVec3::NEG_Y),
            tangent: get_v3(l, "tangent", DVec3::X),
            width: get_f(l, "width", f64::NAN),
            height: get_f(l, "height", f64::NAN),
            radiance,
            shadows: shadows.is_some(),
        },
        "disc" => Light::Disc {
            position: get_v3(l, "position", DVec3::ZERO),
            direction: get_v3(l, "direction", DVec3::NEG_Y),
            radius: get_f(l, "radius", f64::NAN),
            radiance,
            shadows: shadows.is_some(),
        },
        other => panic!("unknown light kind {other}"),
    }
}

/// shade's framing of a model without a camera (README: "a camera frames the bounds"; the
/// numbers are the convention `src/scene/gltf.rs` documents — the world bounding box's
/// sphere, 45°, 1.1 times the distance at which that sphere fills the field of view, seen
/// from (0.35, 0.45, 1), near and far at 1/100 and 10 times that distance). A convention,
/// not a behaviour under test: another camera would only show another view.
fn frame_bounds(objects: &[Object]) -> Camera {
    let scene = Scene {
        name: String::new(),
        width: 1,
        height: 1,
        msaa: 1,
        background: DVec3::ZERO,
        light_error: 0.0,
        max_error: 0.0,
        camera: Camera { eye: DVec3::ZERO, target: DVec3::ZERO, up: DVec3::Y, fov_y_deg: 45.0, near: 1.0, far: 2.0 },
        blinn: false,
        materials: vec![],
        lights: vec![],
        objects: objects.to_vec(),
    };
    let points = scene.world_points();
    let lo = points.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
    let hi = points.iter().fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-6);
    let distance = radius / 22.5f64.to_radians().sin() * 1.1;
    let eye = centre + DVec3::new(0.35, 0.45, 1.0).normalize() * distance;
    Camera { eye, target: centre, up: DVec3::Y, fov_y_deg: 45.0, near: distance * 0.01, far: distance * 10.0 }
}

/// README: "without lights an ambient 0.15 plus a key light from the upper left": a
/// directional light along `view − ½ right − 0.6 up` (the camera's frame).
fn default_rig(camera: &Camera) -> [Light; 2] {
    let view = (camera.target - camera.eye).normalize();
    let right = view.cross(camera.up).normalize();
    let up = right.cross(view);
    [
        Light::Ambient { radiance: DVec3::splat(0.15) },
        Light::Directional {
            direction: (view - right * 0.5 - up * 0.6).normalize(),
            radiance: DVec3::ONE,
            shadows: None,
        },
    ]
}

/// What a glTF file holds, read by the truth.
pub struct Gltf {
    pub materials: Vec<Material>,
    pub objects: Vec<Object>,
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
}

impl Gltf {
    /// Reads `path` (`.gltf` with external or data-URI buffers and images, or `.glb`).
    pub fn read(path: &Path, light_scale: f64) -> Gltf {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(&bytes).expect("a valid glTF file");
        let dir = path.parent().expect("a folder");
        let uri = |uri: &str| -> Vec<u8> {
            match uri.strip_prefix("data:") {
                Some(rest) => {
                    use base64::Engine;
                    let payload = rest.split_once(";base64,").expect("base64 data URI").1;
                    base64::engine::general_purpose::STANDARD.decode(payload).expect("base64")
                }
                None => std::fs::read(dir.join(uri.replace("%20", " "))).expect("a buffer file"),
            }
        };
        let buffers: Vec<Vec<u8>> = document
            .buffers()
            .map(|b| match b.source() {
                gltf::buffer::Source::Bin => blob.clone().expect("a GLB binary chunk"),
                gltf::buffer::Source::Uri(u) => uri(u),
            })
            .collect();
        let mut images: Vec<Option<Arc<Image>>> = vec![None; document.images().len()];
        let mut image = |img: gltf::Image<'_>| -> Arc<Image> {
            images[img.index()]
                .get_or_insert_with(|| {
                    let bytes = match img.source() {
                        gltf::image::Source::View { view, .. } => {
                            buffers[view.buffer().index()][view.offset()..view.offset() + view.length()].to_vec()
                        }
                        gltf::image::Source::Uri { uri: u, .. } => uri(u),
                    };
                    Arc::new(Image::decode(&bytes))
                })
                .clone()
        };
        // glTF 2.0 samplers: wrap per axis; a minFilter without MIPMAP reads level 0 only;
        // none given: linear with linear mipmaps (README: "trilinear where it names none").
        let sampler = |s: gltf::texture::Sampler<'_>| {
            use gltf::texture::{MagFilter, MinFilter, WrappingMode};
            let wrap = |w| match w {
                WrappingMode::Repeat => Wrap::Repeat,
                WrappingMode::MirroredRepeat => Wrap::Mirror,
                WrappingMode::ClampToEdge => Wrap::Clamp,
            };
            let mag = if s.mag_filter() == Some(MagFilter::Nearest) { Filter::Nearest } else { Filter::Linear };
            let (min, mip) = match s.min_filter() {
                Some(MinFilter::Nearest) => (Filter::Nearest, None),
                Some(MinFilter::Linear) => (Filter::Linear, None),
                Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
                Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
                Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
                Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
            };
            Sampler { wrap: [wrap(s.wrap_s()), wrap(s.wrap_t())], mag, min, mip }
        };
        // KHR_texture_transform: uv' = T(offset) · R(rotation) · S(scale) · uv, with
        // R = [[cos, sin], [−sin, cos]] (the extension's matrices), and its texCoord.
        let map = |info: gltf::texture::Info<'_>, image: &mut dyn FnMut(gltf::Image<'_>) -> Arc<Image>| {
            let tex = info.texture();
            let (transform, set) = match info.texture_transform() {
                Some(t) => {
                    let ([ox, oy], r, [sx, sy]) = (t.offset(), t.rotation(), t.scale());
                    let (s, c) = (r as f64).sin_cos();
                    let (sx, sy) = (sx as f64, sy as f64);
                    (
                        [[c * sx, s * sy, ox as f64], [-s * sx, c * sy, oy as f64]],
                        t.tex_coord().unwrap_or(info.tex_coord()) as usize,
                    )
                }
                None => (NO_TRANSFORM, info.tex_coord() as usize),
            };
            Map { image: image(tex.source()), sampler: sampler(tex.sampler()), set, transform }
        };
        // README's mapping: R_d = R_a = base (1 − metallic), R_s = mix(0.04, base, metallic),
        // α = 2/r⁴ − 2 within [1, 10 000], E = the emissive factor; opacity = base alpha.
        let mut materials: Vec<Material> = document
            .materials()
            .map(|m| {
                let pbr = m.pbr_metallic_roughness();
                let [r, g, b, a] = pbr.base_color_factor().map(|v| v as f64);
                let base = DVec3::new(r, g, b);
                let metallic = pbr.metallic_factor() as f64;
                let rough = pbr.roughness_factor() as f64;
                let diffuse = base * (1.0 - metallic);
                Material {
                    ambient: diffuse,
                    diffuse,
                    specular: DVec3::splat(0.04) * (1.0 - metallic) + base * metallic,
                    shininess: (2.0 / rough.powi(4) - 2.0).clamp(1.0, 10_000.0),
                    emissive: DVec3::from_array(m.emissive_factor().map(|v| v as f64)),
                    base: pbr.base_color_texture().map(|i| map(i, &mut image)),
                    emissive_map: m.emissive_texture().map(|i| map(i, &mut image)),
                    opacity: a.clamp(0.0, 1.0),
                    alpha: match m.alpha_mode() {
                        gltf::material::AlphaMode::Opaque => Alpha::Opaque,
                        gltf::material::AlphaMode::Mask => Alpha::Mask(m.alpha_cutoff().unwrap_or(0.5) as f64),
                        gltf::material::AlphaMode::Blend => Alpha::Blend,
                    },
                    double_sided: m.double_sided(),
                }
            })
            .collect();
        let scene = document.default_scene().or_else(|| document.scenes().next()).expect("a scene");
        let mut out = Gltf { materials: vec![], objects: vec![], lights: vec![], camera: None };
        let mut grey = None;
        let mut stack: Vec<(gltf::Node<'_>, Affine)> = scene.nodes().map(|n| (n, Affine::IDENTITY)).collect();
        stack.reverse();
        while let Some((node, parent)) = stack.pop() {
            let world = parent.then(&Affine::from_columns(node.transform().matrix()));
            if let Some(mesh) = node.mesh() {
                for p in mesh.primitives() {
                    let Some(data) = primitive(&p, &buffers) else { continue };
                    let material = match p.material().index() {
                        Some(i) => i,
                        None => *grey.get_or_insert_with(|| {
                            materials.push(Material::grey());
                            materials.len() - 1
                        }),
                    };
                    out.objects.push(Object {
                        shape: Shape::Mesh(Arc::new(data)),
                        material,
                        place: world,
                        trs: None,
                        shading: Shading::Phong,
                    });
                }
            }
            if let Some(cam) = node.camera()
                && out.camera.is_none()
                && let gltf::camera::Projection::Perspective(p) = cam.projection()
            {
                let eye = world.point(DVec3::ZERO);
                let forward = world.vector(DVec3::NEG_Z).normalize();
                out.camera = Some(Camera {
                    eye,
                    target: eye + forward,
                    up: world.vector(DVec3::Y).normalize(),
                    fov_y_deg: (p.yfov() as f64).to_degrees().clamp(1.0, 179.0),
                    near: p.znear() as f64,
                    far: p.zfar().map_or(p.znear() as f64 * 1e4, |f| f as f64),
                });
            }
            if let Some(l) = node.light() {
                // KHR_lights_punctual: at the node's origin, shining down its −Z.
                use gltf::khr_lights_punctual::Kind;
                let radiance = DVec3::from_array(l.color().map(|v| v as f64)) * (l.intensity() as f64 * light_scale);
                let position = world.point(DVec3::ZERO);
                let direction = world.vector(DVec3::NEG_Z).normalize();
                let range = l.range().map(|r| r as f64);
                out.lights.push(match l.kind() {
                    Kind::Directional => Light::Directional { direction, radiance, shadows: None },
                    Kind::Point => Light::Point { position, radiance, range, shadows: None },
                    Kind::Spot { inner_cone_angle, outer_cone_angle } => Light::Spot {
                        position,
                        direction,
                        cutoff_deg: (outer_cone_angle as f64).to_degrees(),
                        inner_deg: Some((inner_cone_angle as f64).to_degrees()),
                        exponent: 0.0,
                        radiance,
                        range,
                        shadows: None,
                    },
                });
            }
            let mut children: Vec<_> = node.children().map(|c| (c, world)).collect();
            children.reverse();
            stack.extend(children);
        }
        out.materials = materials;
        out
    }
}

/// A triangle primitive as data (glTF 2.0, 3.7.2.1: strips `(i, i+1, i+2)` with every
/// other one reversed, fans `(i+1, i+2, 0)`); points and lines: `None`. Without normals,
/// flat normals (the specification's requirement): every triangle gets its own three
/// vertices carrying its plane normal, and zero-area triangles, which have none, go.
fn primitive(p: &gltf::Primitive<'_>, buffers: &[Vec<u8>]) -> Option<MeshData> {
    use gltf::mesh::Mode;
    let reader = p.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let positions: Vec<[f32; 3]> = reader.read_positions()?.collect();
    let count = positions.len() as u32;
    let idx: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..count).collect(),
    };
    let triangles: Vec<[u32; 3]> = match p.mode() {
        Mode::Triangles => idx.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        Mode::TriangleStrip => (0..idx.len().saturating_sub(2))
            .map(|i| if i % 2 == 0 { [idx[i], idx[i + 1], idx[i + 2]] } else { [idx[i], idx[i + 2], idx[i + 1]] })
            .collect(),
        Mode::TriangleFan => (1..idx.len().saturating_sub(1)).map(|i| [idx[i], idx[i + 1], idx[0]]).collect(),
        _ => return None,
    };
    let uvs: Vec<Vec<[f32; 2]>> =
        (0..).map_while(|set| reader.read_tex_coords(set).map(|t| t.into_f32().collect())).collect();
    let colors: Vec<[f32; 4]> = reader.read_colors(0).map(|c| c.into_rgba_f32().collect()).unwrap_or_default();
    let mesh = match reader.read_normals() {
        Some(n) => {
            // Zero or non-finite normals: +Y; others made unit.
            let normals = n
                .map(|n| {
                    let v = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                    let l = v.length();
                    if l > 0.0 && l.is_finite() { (v / l).as_vec3().to_array() } else { [0.0, 1.0, 0.0] }
                })
                .collect();
            MeshData { positions, normals, uvs, colors, triangles }
        }
        None => {
            let mut flat = MeshData { uvs: vec![vec![]; uvs.len()], ..Default::default() };
            for t in &triangles {
                let p = t.map(|i| DVec3::from_array(positions[i as usize].map(|v| v as f64)));
                let n = (p[1] - p[0]).cross(p[2] - p[0]);
                if !(n.length() > 1e-12 * (p[1] - p[0]).length() * (p[2] - p[0]).length()) {
                    continue;
                }
                let n = n.normalize().as_vec3().to_array();
                let base = flat.positions.len() as u32;
                for &i in t {
                    flat.positions.push(positions[i as usize]);
                    flat.normals.push(n);
                    for (set, uv) in uvs.iter().enumerate() {
                        flat.uvs[set].push(uv[i as usize]);
                    }
                    if !colors.is_empty() {
                        flat.colors.push(colors[i as usize]);
                    }
                }
                flat.triangles.push([base, base + 1, base + 2]);
            }
            flat
        }
    };
    (!mesh.triangles.is_empty()).then_some(mesh)
}

/// `uv` through a texture transform.
pub fn transform_uv(t: &[[f64; 3]; 2], uv: DVec2) -> DVec2 {
    DVec2::new(t[0][0] * uv.x + t[0][1] * uv.y + t[0][2], t[1][0] * uv.x + t[1][1] * uv.y + t[1][2])
}
