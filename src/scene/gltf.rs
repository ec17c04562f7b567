//! glTF 2.0 import (`.gltf` with external or base64 buffers, and `.glb`).
//!
//! What is read, and how it maps onto shade's model:
//! - the default scene (or `scene`), its node hierarchy with matrix or TRS
//!   transforms, every triangle primitive (strips and fans converted; points and
//!   lines skipped with one warning), indexed or not, sparse accessors and
//!   normalised integer attributes (through the `gltf` crate's reader);
//! - normals: used as given, renormalised, zero/NaN ones repaired and counted;
//!   missing normals give flat normals, as the glTF specification requires;
//! - materials, metallic-roughness → Phong: `R_d = R_a = base · (1 − metallic)`,
//!   `R_s = mix(0.04, base, metallic)`, `α = 2/r⁴ − 2` (the Blinn-Phong exponent
//!   matching a GGX roughness r), clamped to [1, 10 000]; emission = emissive factor;
//!   the base colour texture (sRGB, with its sampler's wrap and filters, trilinear
//!   where the file names no sampler) and `COLOR_0` multiply `R_d` and `R_a` per pixel,
//!   the emissive texture multiplies `E` (the specular colour keeps the factor's
//!   metallic tint); base colour alpha × texture alpha × vertex alpha is the opacity,
//!   used as `alphaMode` says (`MASK` with `alphaCutoff`, `BLEND` sorted back to front);
//!   `doubleSided: false` culls back faces;
//! - `KHR_lights_punctual`: point and spot intensity (candela) and directional
//!   intensity (lux) become `L = colour · intensity · light_scale`; `range` is kept;
//!   a spot's outer cone angle becomes the cutoff and its inner angle the inner
//!   cutoff, with the specification's falloff between them (`t²`, t linear in cos φ)
//!   and spot exponent 0; with no lights, a
//!   default rig (ambient 0.15 and a key light from the camera's upper left);
//! - cameras: perspective ones (`camera`); with none, a camera framing the bounds.
//!
//! Security: external URIs resolve only inside the model's folder (absolute paths,
//! `..` and schemes are refused); data URIs and files are bounded in size; every
//! accessor must lie inside its buffer; indices must be in range; positions finite.
//! - `KHR_texture_transform`: offset, rotation, scale and `texCoord` of the base colour
//!   texture (or the emissive one where there is no base texture) are baked into the
//!   mesh's texture coordinates (exact: the map is affine, as interpolation is); a
//!   different transform on the emissive texture of the same material cannot share them
//!   and is counted in the report.
//!
//! Not supported: normal, occlusion and metallic-roughness textures (the Phong model
//! has no place for them; counted in the report).

use super::{AlphaMode, Camera, Light, MaterialMaps, NamedMaterial, Object, Scene, Shape, Transform, default_material};
use crate::error::{Error, Result};
use crate::geometry::{CpuMesh, NormalReport, flat_mesh, normals::repair_normals};
use crate::lighting::f64::Material;
use crate::texture::{Filter, Sampler, Texture, TextureMap, Wrap};
use glam::{DMat4, DVec3, Vec2, Vec3, Vec4};
use std::path::{Component, Path};
use std::sync::Arc;

/// Largest model file, buffer or data URI accepted (bytes).
pub const MAX_BYTES: usize = 512 << 20;
/// Extensions shade understands; a file requiring any other is refused.
const SUPPORTED_EXTENSIONS: &[&str] = &["KHR_lights_punctual", "KHR_texture_transform"];

/// How to import a glTF file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GltfOptions {
    /// Which glTF scene (default: the file's default scene, else the first).
    pub scene: Option<usize>,
    /// Which camera (default: the first camera in the scene, else one framing the bounds).
    pub camera: Option<usize>,
    /// Scale on every light's intensity.
    pub light_scale: f64,
}

impl Default for GltfOptions {
    fn default() -> Self {
        Self { scene: None, camera: None, light_scale: 1.0 }
    }
}

/// What the import did that a user should know.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportReport {
    /// Primitives skipped because they are points or lines.
    pub skipped_primitives: usize,
    /// Normal repairs over all primitives.
    pub normals: NormalReport,
    /// Textures the Phong mapping has no use for (normal, occlusion, metallic-roughness).
    pub ignored_textures: usize,
    /// Base colour and emissive textures read.
    pub textures: usize,
    /// Emissive-texture transforms left out: they differ from the base colour texture's,
    /// whose transform the shared texture coordinates carry.
    pub ignored_transforms: usize,
}

fn fail(path: &Path, message: impl Into<String>) -> Error {
    Error::Gltf { path: path.to_owned(), message: message.into() }
}

impl Scene {
    /// Loads a `.gltf` or `.glb` file as a scene (camera, lights and objects).
    pub fn load_gltf(path: impl AsRef<Path>, options: &GltfOptions) -> Result<Scene> {
        Ok(import(path.as_ref(), options)?.0)
    }
}

/// Imports a glTF file, returning the scene and what was skipped or repaired.
pub fn import(path: &Path, options: &GltfOptions) -> Result<(Scene, ImportReport)> {
    let bytes = read_bounded(path, path)?;
    import_bytes(&bytes, path, options)
}

/// Imports glTF or GLB bytes as if read from `path` (external URIs resolve beside it).
pub fn import_bytes(bytes: &[u8], path: &Path, options: &GltfOptions) -> Result<(Scene, ImportReport)> {
    let (document, buffers) = read_document(bytes, path)?;
    let mut report = ImportReport::default();
    let gltf_scene = match options.scene {
        Some(i) => document
            .scenes()
            .nth(i)
            .ok_or_else(|| fail(path, format!("--scene {i}: the file has {} scenes", document.scenes().len())))?,
        None => document
            .default_scene()
            .or_else(|| document.scenes().next())
            .ok_or_else(|| fail(path, "the file has no scene"))?,
    };
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let mut scene = Scene::new(name, Camera::looking_at(DVec3::Z * 5.0, DVec3::ZERO));
    let materials = import_materials(&document, &buffers, path, &mut scene, &mut report)?;
    let mut cameras = Vec::new();
    {
        let mut walk = Walk {
            path,
            buffers: &buffers,
            scene: &mut scene,
            materials: &materials,
            cameras: &mut cameras,
            report: &mut report,
            options,
        };
        for node in gltf_scene.nodes() {
            walk.node(&node, DMat4::IDENTITY, 0)?;
        }
    }
    if scene.objects.is_empty() {
        return Err(fail(path, "the scene has no triangles to draw"));
    }
    place_camera(path, &mut scene, &cameras, options)?;
    if !scene.lights.iter().any(|l| !matches!(l, Light::Ambient { .. })) {
        add_default_rig(&mut scene);
    }
    if report.skipped_primitives > 0 {
        log::warn!("{}: skipped {} point or line primitives", path.display(), report.skipped_primitives);
    }
    Ok((scene, report))
}

fn read_document(bytes: &[u8], path: &Path) -> Result<(gltf::Document, Vec<Vec<u8>>)> {
    // Required extensions first, so an unsupported one gets its own clear message.
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| fail(path, format!("not a valid glTF file: {e}")))?;
    for ext in unchecked.document.extensions_required() {
        if !SUPPORTED_EXTENSIONS.contains(&ext) {
            return Err(fail(path, format!("requires the unsupported extension {ext}")));
        }
    }
    check_primitive_references(path, unchecked.document.as_json())?;
    // gltf-json's validation indexes some arrays before checking them; the check above
    // covers the case known to panic, and catching keeps any other one from crashing us.
    let parsed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| gltf::Gltf::from_slice(bytes)))
        .map_err(|_| fail(path, "not a valid glTF file: the glTF parser failed on it"))?;
    let gltf = parsed.map_err(|e| fail(path, format!("not a valid glTF file: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut buffers = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf
                .blob
                .clone()
                .ok_or_else(|| fail(path, format!("buffer {} refers to a missing GLB binary chunk", buffer.index())))?,
            gltf::buffer::Source::Uri(uri) => read_uri(path, dir, uri)?,
        };
        if data.len() < buffer.length() {
            return Err(fail(
                path,
                format!("buffer {} holds {} bytes but declares {}", buffer.index(), data.len(), buffer.length()),
            ));
        }
        buffers.push(data);
    }
    Ok((gltf.document, buffers))
}

/// Every accessor a primitive names must exist (checked before gltf-json's own
/// validation, which indexes the POSITION accessor unchecked).
fn check_primitive_references(path: &Path, root: &gltf::json::Root) -> Result<()> {
    let accessors = root.accessors.len();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let named = primitive.attributes.values().chain(primitive.indices.as_ref());
            if let Some(bad) = named.map(|i| i.value()).find(|&i| i >= accessors) {
                return Err(fail(
                    path,
                    format!("mesh {m} primitive {p} names accessor {bad}, but there are {accessors}"),
                ));
            }
        }
    }
    Ok(())
}

fn read_bounded(path: &Path, shown: &Path) -> Result<Vec<u8>> {
    crate::input::read_bounded(path, MAX_BYTES as u64).map_err(|e| match e {
        crate::input::ReadError::Io(source) => Error::Io { path: shown.to_owned(), source },
        other => fail(shown, other.to_string()),
    })
}

/// A buffer URI: a base64 data URI, or a relative path inside the model's folder.
fn read_uri(model: &Path, dir: &Path, uri: &str) -> Result<Vec<u8>> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) =
            rest.split_once(";base64,").ok_or_else(|| fail(model, "a data URI must be base64-encoded"))?;
        if payload.len() / 4 * 3 > MAX_BYTES {
            return Err(fail(model, format!("a data URI exceeds the limit of {MAX_BYTES} bytes")));
        }
        use base64::Engine;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| fail(model, format!("a data URI is not valid base64: {e}")));
    }
    let decoded = percent_decode(uri);
    let relative = Path::new(&decoded);
    let has_scheme = uri
        .split_once(':')
        .is_some_and(|(s, _)| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)));
    let escapes = relative.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
    if has_scheme || relative.is_absolute() || escapes {
        return Err(fail(
            model,
            format!("refusing URI \"{uri}\": only relative paths inside the model's folder are allowed"),
        ));
    }
    read_bounded(&dir.join(relative), &dir.join(relative))
}

fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let Some(v) = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok())
        {
            out.push(v);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A glTF material as imported: its index in the scene, the texture coordinate set its
/// maps read and the `KHR_texture_transform` to bake into them.
#[derive(Clone, Copy)]
struct ImportedMaterial {
    index: usize,
    uv_set: Option<u32>,
    uv_transform: Option<UvTransform>,
}

/// `KHR_texture_transform` as a 2×3 affine map, `uv' = T(offset) · R(rotation) · S(scale) · uv`:
/// `u' = o_x + cos θ s_x u + sin θ s_y v`, `v' = o_y − sin θ s_x u + cos θ s_y v`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct UvTransform([[f32; 3]; 2]);

impl UvTransform {
    fn of(t: &gltf::texture::TextureTransform<'_>) -> Option<Self> {
        let ([ox, oy], r, [sx, sy]) = (t.offset(), t.rotation(), t.scale());
        let (s, c) = r.sin_cos();
        let m = [[c * sx, s * sy, ox], [-s * sx, c * sy, oy]];
        m.iter().flatten().all(|v| v.is_finite()).then_some(Self(m))
    }

    fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.0;
        Vec2::new(a[0] * uv.x + a[1] * uv.y + a[2], b[0] * uv.x + b[1] * uv.y + b[2])
    }
}

/// The images of a file, decoded on first use (an image shared by several textures is decoded once).
struct Images<'a> {
    path: &'a Path,
    root: &'a gltf::json::Root,
    buffers: &'a [Vec<u8>],
    decoded: Vec<Option<std::sync::Arc<Texture>>>,
}

impl Images<'_> {
    fn get(&mut self, image: &gltf::Image<'_>) -> Result<std::sync::Arc<Texture>> {
        let i = image.index();
        if let Some(Some(t)) = self.decoded.get(i) {
            return Ok(t.clone());
        }
        let what = format!("image {i}");
        self.check_source(i)?;
        let bytes = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let data = &self.buffers[view.buffer().index()];
                let (start, len) = (view.offset(), view.length());
                data.get(start..start.saturating_add(len))
                    .ok_or_else(|| fail(self.path, format!("{what} lies outside its buffer")))?
                    .to_vec()
            }
            gltf::image::Source::Uri { uri, .. } => {
                let dir = self.path.parent().unwrap_or(Path::new("."));
                read_uri(self.path, dir, uri)?
            }
        };
        let texture = Texture::decode(what.clone(), &bytes).map_err(|e| match e {
            Error::Image { message, .. } => fail(self.path, format!("{what}: {message}")),
            other => other,
        })?;
        let texture = std::sync::Arc::new(texture);
        if self.decoded.len() <= i {
            self.decoded.resize(i + 1, None);
        }
        self.decoded[i] = Some(texture.clone());
        Ok(texture)
    }

    /// What `gltf::Image::source` unwraps (found by cargo-fuzz): a bufferView image needs
    /// a mimeType and an existing view, any other image a uri.
    fn check_source(&self, i: usize) -> Result<()> {
        let json = self.root.images.get(i).ok_or_else(|| fail(self.path, format!("image {i} does not exist")))?;
        match (&json.buffer_view, &json.uri) {
            (Some(_), _) if json.mime_type.is_none() => {
                Err(fail(self.path, format!("image {i} is stored in a bufferView but has no mimeType")))
            }
            (Some(v), _) if v.value() >= self.root.buffer_views.len() => Err(fail(
                self.path,
                format!("image {i} names bufferView {}, but there are {}", v.value(), self.root.buffer_views.len()),
            )),
            (None, None) => Err(fail(self.path, format!("image {i} has neither a uri nor a bufferView"))),
            _ => Ok(()),
        }
    }

    fn map(&mut self, texture: &gltf::Texture<'_>) -> Result<TextureMap> {
        Ok(TextureMap { texture: self.get(&texture.source())?, sampler: sampler(&texture.sampler()) })
    }
}

/// The glTF sampler as shade's: wrap per axis, filters; trilinear where unspecified.
fn sampler(s: &gltf::texture::Sampler<'_>) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
    };
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mipmap) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler { wrap_u: wrap(s.wrap_s()), wrap_v: wrap(s.wrap_t()), mag, min, mipmap }
}

fn import_materials(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
    path: &Path,
    scene: &mut Scene,
    report: &mut ImportReport,
) -> Result<Vec<ImportedMaterial>> {
    let mut images = Images { path, root: document.as_json(), buffers, decoded: Vec::new() };
    let mut imported = Vec::new();
    for m in document.materials() {
        let pbr = m.pbr_metallic_roughness();
        report.ignored_textures +=
            [m.normal_texture().is_some(), m.occlusion_texture().is_some(), pbr.metallic_roughness_texture().is_some()]
                .into_iter()
                .filter(|&b| b)
                .count();
        let (base_info, emissive_info) = (pbr.base_color_texture(), m.emissive_texture());
        let maps = MaterialMaps {
            base_color: base_info.as_ref().map(|i| images.map(&i.texture())).transpose()?,
            emissive: emissive_info.as_ref().map(|i| images.map(&i.texture())).transpose()?,
        };
        report.textures += maps.base_color.is_some() as usize + maps.emissive.is_some() as usize;
        // The maps share one set of coordinates: the base texture's, else the emissive one's.
        let info = base_info.as_ref().or(emissive_info.as_ref());
        let transform = info.and_then(|i| i.texture_transform());
        let uv_set = info.map(|i| transform.as_ref().and_then(|t| t.tex_coord()).unwrap_or(i.tex_coord()));
        let uv_transform = match &transform {
            Some(t) => Some(UvTransform::of(t).ok_or_else(|| {
                fail(path, format!("material {}: KHR_texture_transform has a non-finite value", m.index().unwrap_or(0)))
            })?),
            None => None,
        };
        if let (Some(_), Some(e)) = (&base_info, &emissive_info) {
            let emissive = e.texture_transform().as_ref().and_then(UvTransform::of);
            report.ignored_transforms += usize::from(emissive != uv_transform);
        }
        let [r, g, b, opacity] = pbr.base_color_factor();
        let base = DVec3::new(r as f64, g as f64, b as f64);
        let metallic = pbr.metallic_factor() as f64;
        let rough = (pbr.roughness_factor() as f64).clamp(0.01, 1.0);
        let diffuse = base * (1.0 - metallic);
        let material = Material {
            ambient: diffuse,
            diffuse,
            specular: DVec3::splat(0.04).lerp(base, metallic),
            shininess: (2.0 / rough.powi(4) - 2.0).clamp(1.0, 10_000.0),
            emissive: DVec3::from_array(m.emissive_factor().map(|v| v as f64)),
        };
        let name = m.name().map(str::to_owned).unwrap_or_else(|| format!("material{}", m.index().unwrap_or(0)));
        let alpha = match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask { cutoff: m.alpha_cutoff().unwrap_or(0.5) as f64 },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        };
        scene.materials.push(NamedMaterial {
            maps,
            opacity: (opacity as f64).clamp(0.0, 1.0),
            alpha,
            double_sided: m.double_sided(),
            ..NamedMaterial::new(name, material)
        });
        imported.push(ImportedMaterial { index: scene.materials.len() - 1, uv_set, uv_transform });
    }
    Ok(imported)
}

/// A perspective camera found on a node.
struct CameraNode {
    index: usize,
    world: DMat4,
    yfov: f64,
    znear: f64,
    zfar: Option<f64>,
}

struct Walk<'a> {
    path: &'a Path,
    buffers: &'a [Vec<u8>],
    scene: &'a mut Scene,
    materials: &'a [ImportedMaterial],
    cameras: &'a mut Vec<CameraNode>,
    report: &'a mut ImportReport,
    options: &'a GltfOptions,
}

impl Walk<'_> {
    fn node(&mut self, node: &gltf::Node<'_>, parent: DMat4, depth: usize) -> Result<()> {
        if depth > 256 {
            return Err(fail(self.path, "the node hierarchy is deeper than 256 (a cycle?)"));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(|v| v as f64)));
        let world = parent * local;
        if !world.is_finite() {
            return Err(fail(self.path, format!("node {} has a non-finite transform", node.index())));
        }
        if let Some(mesh) = node.mesh() {
            self.mesh(&mesh, world)?;
        }
        if let Some(camera) = node.camera()
            && let gltf::camera::Projection::Perspective(p) = camera.projection()
        {
            self.cameras.push(CameraNode {
                index: camera.index(),
                world,
                yfov: p.yfov() as f64,
                znear: p.znear() as f64,
                zfar: p.zfar().map(|f| f as f64),
            });
        }
        if let Some(light) = node.light() {
            self.light(&light, world);
        }
        for child in node.children() {
            self.node(&child, world, depth + 1)?;
        }
        Ok(())
    }

    fn mesh(&mut self, mesh: &gltf::Mesh<'_>, world: DMat4) -> Result<()> {
        for primitive in mesh.primitives() {
            let what = format!("mesh {} primitive {}", mesh.index(), primitive.index());
            let imported = primitive.material().index().map(|i| self.materials[i]);
            let uv_set = imported.and_then(|m| m.uv_set);
            let Some(mut cpu) = self.primitive(&primitive, &what, uv_set)? else { continue };
            if let Some(t) = imported.and_then(|m| m.uv_transform) {
                cpu.uvs.iter_mut().for_each(|uv| *uv = t.apply(*uv));
            }
            let material = match imported {
                Some(m) => m.index,
                None => self.default_material(),
            };
            let shape = Shape::Mesh { name: what, mesh: Arc::new(cpu) };
            self.scene.objects.push(Object::new(shape, material, Transform { base: world, ..Default::default() }));
        }
        Ok(())
    }

    fn default_material(&mut self) -> usize {
        if let Some(i) = self.scene.materials.iter().position(|m| m.name == "gltf default") {
            return i;
        }
        self.scene.materials.push(NamedMaterial::new("gltf default", default_material()));
        self.scene.materials.len() - 1
    }

    fn primitive(
        &mut self,
        primitive: &gltf::Primitive<'_>,
        what: &str,
        uv_set: Option<u32>,
    ) -> Result<Option<CpuMesh>> {
        use gltf::mesh::Mode;
        let mode = primitive.mode();
        if matches!(mode, Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
            self.report.skipped_primitives += 1;
            return Ok(None);
        }
        let buffers = self.buffers;
        let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
        let positions_acc = primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| fail(self.path, format!("{what} has no POSITION")))?;
        self.check_types(primitive, what, uv_set)?;
        let count = positions_acc.count();
        let positions: Vec<Vec3> = reader
            .read_positions()
            .filter(|_| count > 0)
            .ok_or_else(|| fail(self.path, format!("{what}: POSITION lies outside its buffer")))?
            .map(Vec3::from)
            .collect();
        if positions.len() != count {
            return Err(fail(self.path, format!("{what}: POSITION lies outside its buffer")));
        }
        if let Some(k) = positions.iter().position(|p| !p.is_finite()) {
            return Err(fail(self.path, format!("{what}: vertex {k} has a non-finite position")));
        }
        let indices: Vec<u32> = match primitive.indices() {
            Some(acc) => {
                let read: Vec<u32> = reader
                    .read_indices()
                    .filter(|_| acc.count() > 0)
                    .ok_or_else(|| fail(self.path, format!("{what}: indices lie outside their buffer")))?
                    .into_u32()
                    .collect();
                if read.len() != acc.count() {
                    return Err(fail(self.path, format!("{what}: indices lie outside their buffer")));
                }
                if let Some(bad) = read.iter().find(|&&i| i as usize >= count) {
                    return Err(fail(self.path, format!("{what}: index {bad} is out of range for {count} vertices")));
                }
                read
            }
            None => (0..count as u32).collect(),
        };
        let indices = triangle_list(mode, &indices);
        let normals: Option<Vec<Vec3>> = match primitive.get(&gltf::Semantic::Normals) {
            Some(acc) => {
                let read: Vec<Vec3> = reader.read_normals().map(|n| n.map(Vec3::from).collect()).unwrap_or_default();
                if read.len() != acc.count() || read.len() != count {
                    return Err(fail(
                        self.path,
                        format!("{what}: NORMAL lies outside its buffer or has the wrong count"),
                    ));
                }
                Some(read)
            }
            None => None,
        };
        let uvs: Vec<Vec2> = match uv_set {
            Some(set) => match reader.read_tex_coords(set) {
                Some(read) => read.into_f32().map(Vec2::from).collect(),
                None => {
                    return Err(fail(
                        self.path,
                        format!("{what}: its material is textured but TEXCOORD_{set} is missing"),
                    ));
                }
            },
            None => Vec::new(),
        };
        let colors: Vec<Vec4> =
            reader.read_colors(0).map(|c| c.into_rgba_f32().map(Vec4::from).collect()).unwrap_or_default();
        for (name, n) in [("TEXCOORD", uvs.len()), ("COLOR_0", colors.len())] {
            if n != 0 && n != count {
                return Err(fail(self.path, format!("{what}: {name} lies outside its buffer or has the wrong count")));
            }
        }
        if let Some(k) = uvs.iter().position(|t| !t.is_finite()) {
            return Err(fail(self.path, format!("{what}: vertex {k} has non-finite texture coordinates")));
        }
        if let Some(k) = colors.iter().position(|c| !c.is_finite()) {
            return Err(fail(self.path, format!("{what}: vertex {k} has a non-finite colour")));
        }
        let mesh = match normals {
            Some(mut normals) => {
                // Repaired normals fall back to +Y; counted in the report.
                self.report.normals += repair_normals(&mut normals, |_| Vec3::Y);
                CpuMesh { positions, normals, indices, uvs, colors }
            }
            None => {
                let unlit = CpuMesh { positions, normals: vec![Vec3::Y; count], indices, uvs, colors };
                let (mesh, r) = flat_mesh(&unlit);
                self.report.normals += r;
                mesh
            }
        };
        Ok((!mesh.indices.is_empty()).then_some(mesh))
    }

    /// Accessor types the reader relies on: float VEC3 positions and normals, unsigned
    /// integer scalar indices (the `gltf` reader reaches `unreachable!` on float indices),
    /// VEC2 texture coordinates and VEC3/VEC4 colours of float or unsigned normalised types.
    fn check_types(&self, primitive: &gltf::Primitive<'_>, what: &str, uv_set: Option<u32>) -> Result<()> {
        use gltf::accessor::{DataType, Dimensions};
        let unorm_or_float = |a: &gltf::Accessor<'_>| {
            a.data_type() == DataType::F32 || (matches!(a.data_type(), DataType::U8 | DataType::U16) && a.normalized())
        };
        let uv = uv_set.and_then(|set| primitive.get(&gltf::Semantic::TexCoords(set)));
        if let Some(acc) = &uv
            && (acc.dimensions() != Dimensions::Vec2 || !unorm_or_float(acc))
        {
            return Err(fail(
                self.path,
                format!("{what}: TEXCOORD must be VEC2 of float or normalised unsigned integers"),
            ));
        }
        let color = primitive.get(&gltf::Semantic::Colors(0));
        if let Some(acc) = &color
            && (!matches!(acc.dimensions(), Dimensions::Vec3 | Dimensions::Vec4) || !unorm_or_float(acc))
        {
            return Err(fail(
                self.path,
                format!("{what}: COLOR_0 must be VEC3 or VEC4 of float or normalised unsigned integers"),
            ));
        }
        for (semantic, name) in [(gltf::Semantic::Positions, "POSITION"), (gltf::Semantic::Normals, "NORMAL")] {
            if let Some(acc) = primitive.get(&semantic)
                && (acc.data_type() != DataType::F32 || acc.dimensions() != Dimensions::Vec3)
            {
                return Err(fail(self.path, format!("{what}: {name} must be float VEC3")));
            }
        }
        if let Some(acc) = primitive.indices()
            && (!matches!(acc.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
                || acc.dimensions() != Dimensions::Scalar)
        {
            return Err(fail(self.path, format!("{what}: indices must be unsigned integer scalars")));
        }
        // A byteStride below the element size makes the reader split elements apart (it asserts).
        let read = [
            primitive.get(&gltf::Semantic::Positions),
            primitive.get(&gltf::Semantic::Normals),
            primitive.indices(),
            uv,
            color,
        ];
        for acc in read.into_iter().flatten() {
            if let Some(stride) = acc.view().and_then(|v| v.stride())
                && stride < acc.size()
            {
                return Err(fail(
                    self.path,
                    format!(
                        "{what}: accessor {} has a byteStride of {stride}, below its {}-byte elements",
                        acc.index(),
                        acc.size()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn light(&mut self, light: &gltf::khr_lights_punctual::Light<'_>, world: DMat4) {
        use gltf::khr_lights_punctual::Kind;
        let color = DVec3::from_array(light.color().map(|v| v as f64));
        let intensity = light.intensity() as f64 * self.options.light_scale;
        let position = world.transform_point3(DVec3::ZERO);
        let direction = world.transform_vector3(DVec3::NEG_Z).normalize_or(DVec3::NEG_Z);
        let range = light.range().map(|r| r as f64);
        self.scene.lights.push(match light.kind() {
            Kind::Directional => Light::Directional {
                cascades: Default::default(),
                shadow: Default::default(),
                direction,
                color,
                intensity,
            },
            Kind::Point => Light::Point { shadow: Default::default(), position, color, intensity, range },
            Kind::Spot { inner_cone_angle, outer_cone_angle } => {
                let outer = (outer_cone_angle as f64).clamp(1e-3, std::f64::consts::FRAC_PI_2);
                let inner = (inner_cone_angle as f64).clamp(0.0, outer);
                // KHR_lights_punctual's falloff: full inside the inner cone, t² to the outer one.
                Light::Spot {
                    shadow: Default::default(),
                    position,
                    direction,
                    cutoff_deg: outer.to_degrees(),
                    exponent: 0.0,
                    color,
                    intensity,
                    range,
                    inner_cutoff_deg: Some(inner.to_degrees()),
                    radius: 0.0,
                }
            }
        });
    }
}

/// Triangle-list indices for a triangle, strip or fan primitive.
fn triangle_list(mode: gltf::mesh::Mode, idx: &[u32]) -> Vec<u32> {
    use gltf::mesh::Mode;
    match mode {
        Mode::TriangleStrip => (2..idx.len())
            .flat_map(|i| if i % 2 == 0 { [idx[i - 2], idx[i - 1], idx[i]] } else { [idx[i - 1], idx[i - 2], idx[i]] })
            .collect(),
        Mode::TriangleFan => (2..idx.len()).flat_map(|i| [idx[0], idx[i - 1], idx[i]]).collect(),
        _ => idx[..idx.len() / 3 * 3].to_vec(),
    }
}

/// World bounds of every object: (centre, radius).
fn scene_bounds(scene: &Scene) -> (DVec3, f64) {
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for o in &scene.objects {
        if let Shape::Mesh { mesh, .. } = &o.shape {
            let m = o.transform.matrix();
            for p in &mesh.positions {
                let w = m.transform_point3(p.as_dvec3());
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
    }
    let centre = (lo + hi) * 0.5;
    (centre, ((hi - lo).length() * 0.5).max(1e-6))
}

fn place_camera(path: &Path, scene: &mut Scene, cameras: &[CameraNode], options: &GltfOptions) -> Result<()> {
    let (centre, radius) = scene_bounds(scene);
    let chosen = match options.camera {
        Some(i) => Some(cameras.iter().find(|c| c.index == i).ok_or_else(|| {
            fail(path, format!("--camera {i}: the scene has no perspective camera {i} ({} in it)", cameras.len()))
        })?),
        None => cameras.first(),
    };
    if let Some(c) = chosen {
        let eye = c.world.transform_point3(DVec3::ZERO);
        let forward = c.world.transform_vector3(DVec3::NEG_Z).normalize_or(DVec3::NEG_Z);
        let up = c.world.transform_vector3(DVec3::Y).normalize_or(DVec3::Y);
        let distance = (centre - eye).length().max(1e-3);
        scene.camera = Camera {
            eye,
            target: eye + forward * distance,
            up,
            fov_y_deg: c.yfov.to_degrees().clamp(1.0, 179.0),
            near: c.znear.max(1e-6),
            far: c.zfar.unwrap_or(c.znear * 1e4).max(c.znear * 2.0),
        };
        return Ok(());
    }
    // Frame the bounds: the bounding sphere fills the vertical field of view.
    let fov = 45f64;
    let distance = radius / (fov.to_radians() / 2.0).sin() * 1.1;
    let eye = centre + DVec3::new(0.35, 0.45, 1.0).normalize() * distance;
    scene.camera =
        Camera { eye, target: centre, up: DVec3::Y, fov_y_deg: fov, near: distance * 0.01, far: distance * 10.0 };
    Ok(())
}

/// Ambient 0.15 and a key light from the camera's upper left, so a bare model is visible.
fn add_default_rig(scene: &mut Scene) {
    let cam = scene.camera;
    let view = (cam.target - cam.eye).normalize_or(DVec3::NEG_Z);
    let right = view.cross(cam.up).normalize_or(DVec3::X);
    let up = right.cross(view);
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.15), intensity: 1.0 });
    let direction = (view - right * 0.5 - up * 0.6).normalize();
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow: Default::default(),
        direction,
        color: DVec3::ONE,
        intensity: 1.0,
    });
}
