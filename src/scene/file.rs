//! The TOML scene file: raw serde structs and their conversion into a [`Scene`].
//!
//! Deserialisation catches syntax and type errors (with line, column and field
//! path); conversion catches kinds, references and per-kind fields; then
//! [`Scene::validate`] checks values. Every error names the field.

use super::DEFAULT_SOFT_SHADOW_RESOLUTION;
use super::raw::{RawCamera, RawLight, RawMaterial, RawObject, RawOutput, RawScale, RawScene, V3};
use super::{
    AlphaMode, Camera, Cascades, Light, MaterialMaps, NamedMaterial, Object, Output, Scene, Shading, Shadow, Shape,
    SpecularModel, Transform, default_material,
};
use crate::error::{Error, FieldError, Result};
use crate::lighting::constants::SOFT_SHADOW_REACH;
use crate::lighting::f64 as lit;
use crate::output::ToneMap;
use crate::texture::{Filter, Sampler, Texture, TextureMap, Wrap};
use glam::DVec3;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

const LIGHT_KINDS: &[&str] = &["ambient", "point", "spot", "directional", "rect", "disc"];
const ALPHA_MODES: &[&str] = &["opaque", "mask", "blend"];
const TEXTURE_WRAPS: &[&str] = &["repeat", "mirror", "clamp"];
const TEXTURE_FILTERS: &[&str] = &["trilinear", "bilinear", "nearest"];
const SHAPES: &[&str] = &["sphere", "plane", "cube", "torus", "gltf"];
const SHADINGS: &[&str] = &["flat", "gouraud", "phong", "raycast"];
const SPECULAR_MODELS: &[&str] = &["phong", "blinn-phong"];

fn parse_shading(path: &str, word: &str, errors: &mut Vec<FieldError>) -> Option<Shading> {
    match word {
        "flat" => Some(Shading::Flat),
        "gouraud" => Some(Shading::Gouraud),
        "phong" => Some(Shading::Phong),
        "raycast" => Some(Shading::Raycast),
        other => {
            errors.push(unknown_choice(path.to_owned(), "shading", other, SHADINGS));
            None
        }
    }
}

impl Scene {
    /// Loads and validates a scene file: TOML, or glTF (`.gltf`, `.glb`) with default
    /// import options.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        if matches!(ext.as_deref(), Some("gltf" | "glb")) {
            return Scene::load_gltf(path, &super::gltf::GltfOptions::default());
        }
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_owned(), source })?;
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        Self::from_toml_str_in(&text, &path.display().to_string(), &name, dir)
    }

    /// Parses and validates a TOML scene; `source` names it in errors, and glTF
    /// models it places are found relative to the current folder.
    pub fn from_toml_str(text: &str, source: &str, name: &str) -> Result<Scene> {
        Self::from_toml_str_in(text, source, name, Path::new("."))
    }

    /// [`Scene::from_toml_str`] with glTF model paths relative to `dir`.
    pub fn from_toml_str_in(text: &str, source: &str, name: &str, dir: &Path) -> Result<Scene> {
        let raw = parse(text, source)?;
        let mut errors = Vec::new();
        let scene = convert(raw, name, dir, &mut errors);
        if let Some(scene) = &scene {
            errors.extend(scene.check());
        }
        match scene {
            Some(scene) if errors.is_empty() => Ok(scene),
            _ => Err(Error::InvalidScene { file: source.to_owned(), errors }),
        }
    }
}

fn parse(text: &str, source: &str) -> Result<RawScene> {
    parse_toml(text, source)
}

/// `text` (read from `source`) as a `T`: an error names the line, the column and the field.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, source: &str) -> Result<T> {
    let located = |span: Option<std::ops::Range<usize>>, message: String| {
        let (line, column) = line_column(text, span.map_or(0, |s| s.start));
        Error::Parse { file: source.to_owned(), line, column, message }
    };
    let deserializer = toml::Deserializer::parse(text).map_err(|e| located(e.span(), tidy(e.message())))?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let message = tidy(inner.message());
        let message = if path == "." { message } else { format!("{path}: {message}") };
        located(inner.span(), message)
    })
}

/// One-line message with a "did you mean" hint for unknown fields.
fn tidy(message: &str) -> String {
    let message = message.trim().replace('\n', " ");
    let Some(rest) = message.strip_prefix("unknown field `") else {
        return message;
    };
    let Some((name, expected)) = rest.split_once('`') else {
        return message;
    };
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    match did_you_mean(name, &candidates) {
        Some(hint) => format!("{message} (did you mean `{hint}`?)"),
        None => message,
    }
}

/// The closest candidate to `word` by edit distance, if it is close enough to be a typo.
pub(crate) fn did_you_mean<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn v3(v: Option<V3>, default: DVec3) -> DVec3 {
    v.map_or(default, DVec3::from_array)
}

fn convert(raw: RawScene, name: &str, dir: &Path, errors: &mut Vec<FieldError>) -> Option<Scene> {
    let shading = match raw.shading.as_deref() {
        Some(word) => parse_shading("shading", word, errors).unwrap_or_default(),
        None => Shading::Phong,
    };
    let specular_model = match raw.specular_model.as_deref() {
        None | Some("phong") => SpecularModel::Phong,
        Some("blinn-phong") => SpecularModel::BlinnPhong,
        Some(other) => {
            errors.push(unknown_choice("specular_model".into(), "specular model", other, SPECULAR_MODELS));
            SpecularModel::Phong
        }
    };
    let camera = convert_camera(raw.camera, errors);
    let output = convert_output(raw.output, errors);
    let mut textures = TextureCache { dir, loaded: BTreeMap::new() };
    let mut materials: Vec<NamedMaterial> =
        raw.materials.into_iter().map(|(name, m)| convert_material(name, m, &mut textures, errors)).collect();
    let lights = raw.lights.into_iter().enumerate().filter_map(|(i, l)| convert_light(i, l, errors)).collect();
    let objects = raw
        .objects
        .into_iter()
        .enumerate()
        .flat_map(|(i, o)| convert_object(i, o, shading, dir, &mut materials, errors))
        .collect();
    Some(Scene { name: name.to_owned(), output, camera: camera?, materials, lights, objects, specular_model })
}

fn convert_camera(raw: Option<RawCamera>, errors: &mut Vec<FieldError>) -> Option<Camera> {
    let Some(raw) = raw else {
        errors.push(FieldError::new("camera", "missing: a scene needs a [camera] table with an `eye`"));
        return None;
    };
    let Some(eye) = raw.eye else {
        errors.push(FieldError::new("camera.eye", "missing: the camera needs an eye position"));
        return None;
    };
    Some(Camera {
        eye: DVec3::from_array(eye),
        target: v3(raw.target, DVec3::ZERO),
        up: v3(raw.up, DVec3::Y),
        fov_y_deg: raw.fov_y.unwrap_or(45.0),
        near: raw.near.unwrap_or(0.1),
        far: raw.far.unwrap_or(100.0),
    })
}

fn convert_output(raw: Option<RawOutput>, errors: &mut Vec<FieldError>) -> Output {
    let default = Output::default();
    let Some(raw) = raw else { return default };
    let tone_map = match raw.tone_map.as_deref() {
        None => default.tone_map,
        Some(word) => ToneMap::from_name(word).unwrap_or_else(|| {
            let names: Vec<&str> = ToneMap::ALL.iter().map(|t| t.name()).collect();
            errors.push(unknown_choice("output.tone_map".into(), "tone map", word, &names));
            default.tone_map
        }),
    };
    Output {
        exposure: raw.exposure.unwrap_or(default.exposure),
        tone_map,
        width: raw.width.unwrap_or(default.width),
        height: raw.height.unwrap_or(default.height),
        msaa: raw.msaa.unwrap_or(default.msaa),
        background: v3(raw.background, default.background),
        light_error: raw.light_error.unwrap_or(default.light_error),
        max_error: raw.max_error.unwrap_or(default.max_error),
    }
}

/// Texture files read so far, by path: a file named by several materials is read once.
struct TextureCache<'a> {
    dir: &'a Path,
    loaded: BTreeMap<std::path::PathBuf, Arc<Texture>>,
}

impl TextureCache<'_> {
    /// The texture at `file` (relative to the scene's folder), or the error naming `field`.
    fn get(&mut self, file: &str, field: String, errors: &mut Vec<FieldError>) -> Option<Arc<Texture>> {
        let path = self.dir.join(file);
        let path = std::fs::canonicalize(&path).unwrap_or(path);
        if let Some(t) = self.loaded.get(&path) {
            return Some(t.clone());
        }
        match Texture::load(&path) {
            Ok(t) => {
                let t = Arc::new(t);
                self.loaded.insert(path, t.clone());
                Some(t)
            }
            Err(e) => {
                let why = match e {
                    Error::Io { source, .. } => format!("cannot read \"{file}\": {source}"),
                    Error::Image { message, .. } => format!("\"{file}\": {message}"),
                    other => other.to_string(),
                };
                errors.push(FieldError::new(field, why));
                None
            }
        }
    }
}

fn convert_material(
    name: String,
    raw: RawMaterial,
    textures: &mut TextureCache<'_>,
    errors: &mut Vec<FieldError>,
) -> NamedMaterial {
    let d = default_material();
    let diffuse = v3(raw.diffuse, d.diffuse);
    let material = lit::Material {
        ambient: v3(raw.ambient, diffuse),
        diffuse,
        specular: v3(raw.specular, d.specular),
        shininess: raw.shininess.unwrap_or(d.shininess),
        emissive: v3(raw.emissive, d.emissive),
    };
    let path = |f: &str| format!("materials.{name}.{f}");
    let sampler = convert_sampler(&raw, &path, errors);
    let mut map = |file: Option<String>, field: &str, errors: &mut Vec<FieldError>| {
        let texture = textures.get(&file?, path(field), errors)?;
        Some(TextureMap { texture, sampler })
    };
    let maps = MaterialMaps {
        base_color: map(raw.texture, "texture", errors),
        emissive: map(raw.emissive_texture, "emissive_texture", errors),
    };
    let cutoff = raw.alpha_cutoff.unwrap_or(0.5);
    let alpha = match raw.alpha.as_deref() {
        None | Some("opaque") => AlphaMode::Opaque,
        Some("mask") => AlphaMode::Mask { cutoff },
        Some("blend") => AlphaMode::Blend,
        Some(other) => {
            errors.push(unknown_choice(path("alpha"), "alpha mode", other, ALPHA_MODES));
            AlphaMode::Opaque
        }
    };
    if raw.alpha_cutoff.is_some() && !matches!(alpha, AlphaMode::Mask { .. }) {
        errors.push(FieldError::new(path("alpha_cutoff"), "only used with alpha = \"mask\""));
    }
    NamedMaterial {
        maps,
        opacity: raw.opacity.unwrap_or(1.0),
        alpha,
        double_sided: raw.double_sided.unwrap_or(true),
        ..NamedMaterial::new(name.clone(), material)
    }
}

fn convert_sampler(raw: &RawMaterial, path: &dyn Fn(&str) -> String, errors: &mut Vec<FieldError>) -> Sampler {
    let mut sampler = Sampler::default();
    match raw.texture_wrap.as_deref() {
        None | Some("repeat") => {}
        Some("mirror") => (sampler.wrap_u, sampler.wrap_v) = (Wrap::MirroredRepeat, Wrap::MirroredRepeat),
        Some("clamp") => (sampler.wrap_u, sampler.wrap_v) = (Wrap::ClampToEdge, Wrap::ClampToEdge),
        Some(other) => errors.push(unknown_choice(path("texture_wrap"), "texture wrap", other, TEXTURE_WRAPS)),
    }
    match raw.texture_filter.as_deref() {
        None | Some("trilinear") => {}
        Some("bilinear") => sampler.mipmap = Some(Filter::Nearest),
        Some("nearest") => {
            sampler = Sampler { mag: Filter::Nearest, min: Filter::Nearest, mipmap: Some(Filter::Nearest), ..sampler }
        }
        Some(other) => errors.push(unknown_choice(path("texture_filter"), "texture filter", other, TEXTURE_FILTERS)),
    }
    sampler
}

/// Reports fields given that a light kind or shape does not use.
fn reject_unused(path: &str, what: &str, given: &[(&str, bool)], errors: &mut Vec<FieldError>) {
    for (field, present) in given {
        if *present {
            errors.push(FieldError::new(format!("{path}.{field}"), format!("not used by {what}")));
        }
    }
}

/// The value of a required field, or an error naming it.
fn required<T>(value: Option<T>, path: &str, field: &str, why: &str, errors: &mut Vec<FieldError>) -> Option<T> {
    if value.is_none() {
        errors.push(FieldError::new(format!("{path}.{field}"), format!("missing: {why}")));
    }
    value
}

fn unknown_choice(path: String, what: &str, word: &str, choices: &[&str]) -> FieldError {
    let hint = did_you_mean(word, choices).map(|c| format!(" (did you mean \"{c}\"?)")).unwrap_or_default();
    FieldError::new(path, format!("unknown {what} \"{word}\"{hint}; expected one of {}", choices.join(", ")))
}

/// The light a scene file's `[[lights]]` table `index` describes, or what is wrong with it.
pub(super) fn light_from_raw(index: usize, raw: RawLight) -> std::result::Result<Light, Vec<FieldError>> {
    let mut errors = Vec::new();
    match convert_light(index, raw, &mut errors) {
        Some(light) if errors.is_empty() => Ok(light),
        _ => Err(errors),
    }
}

/// An area light's shadow settings: its map's side as written or [`DEFAULT_SOFT_SHADOW_RESOLUTION`],
/// its softness the soft filter's reach.
fn soft_shadow(shadow: Shadow, resolution: Option<u32>) -> Shadow {
    let resolution = resolution.unwrap_or(DEFAULT_SOFT_SHADOW_RESOLUTION);
    Shadow { resolution, softness: SOFT_SHADOW_REACH, ..shadow }
}

fn convert_light(index: usize, raw: RawLight, errors: &mut Vec<FieldError>) -> Option<Light> {
    let path = format!("lights[{index}]");
    let color = v3(raw.color, DVec3::ONE);
    let intensity = raw.intensity.unwrap_or(1.0);
    let spot_fields = [
        ("cutoff", raw.cutoff.is_some()),
        ("inner_cutoff", raw.inner_cutoff.is_some()),
        ("exponent", raw.exponent.is_some()),
    ];
    let range_field = [("range", raw.range.is_some())];
    let cascade_fields = [
        ("cascades", raw.cascades.is_some()),
        ("cascade_far", raw.cascade_far.is_some()),
        ("cascade_split_lambda", raw.cascade_split_lambda.is_some()),
    ];
    let shadow_fields = [
        ("shadows", raw.shadows.is_some()),
        ("shadow_resolution", raw.shadow_resolution.is_some()),
        ("shadow_softness", raw.shadow_softness.is_some()),
    ];
    let rect_fields =
        [("tangent", raw.tangent.is_some()), ("width", raw.width.is_some()), ("height", raw.height.is_some())];
    if raw.kind != "rect" {
        reject_unused(&path, &format!("a {} light", raw.kind), &rect_fields, errors);
    }
    if !["point", "spot", "disc"].contains(&raw.kind.as_str()) {
        reject_unused(&path, &format!("a {} light", raw.kind), &[("radius", raw.radius.is_some())], errors);
    }
    let defaults = Shadow::default();
    let shadow = Shadow {
        enabled: raw.shadows.unwrap_or(false),
        resolution: raw.shadow_resolution.unwrap_or(defaults.resolution),
        softness: raw.shadow_softness.unwrap_or(defaults.softness),
    };
    match raw.kind.as_str() {
        "ambient" => {
            let unused = [("position", raw.position.is_some()), ("direction", raw.direction.is_some())];
            reject_unused(
                &path,
                "an ambient light",
                &[&unused[..], &spot_fields[..], &range_field[..], &shadow_fields[..], &cascade_fields[..]].concat(),
                errors,
            );
            Some(Light::Ambient { color, intensity })
        }
        "point" => {
            let unused = [("direction", raw.direction.is_some())];
            reject_unused(
                &path,
                "a point light",
                &[&unused[..], &spot_fields[..], &cascade_fields[..]].concat(),
                errors,
            );
            let position = required(raw.position, &path, "position", "a point light needs a position", errors)?;
            let position = DVec3::from_array(position);
            match raw.radius {
                // Radius 0 (or none) is the point light itself.
                Some(radius) if radius != 0.0 => {
                    let what = "a point light with a radius (sphere lights have no range)";
                    reject_unused(&path, what, &range_field, errors);
                    let what = "a point light with a radius (its radius sizes the penumbra)";
                    reject_unused(&path, what, &[("shadow_softness", raw.shadow_softness.is_some())], errors);
                    let shadow = soft_shadow(shadow, raw.shadow_resolution);
                    Some(Light::Sphere { position, radius, color, intensity, shadow })
                }
                _ => Some(Light::Point { shadow, position, color, intensity, range: raw.range }),
            }
        }
        "spot" => {
            let position = required(raw.position, &path, "position", "a spot light needs a position", errors);
            let direction = required(raw.direction, &path, "direction", "a spot light needs a direction", errors);
            let cutoff = required(raw.cutoff, &path, "cutoff", "a spot light needs a cutoff angle", errors);
            reject_unused(&path, "a spot light", &cascade_fields, errors);
            let radius = raw.radius.unwrap_or(0.0);
            // A spot light with a size is a sphere light within its cone.
            let shadow = if radius != 0.0 {
                let what = "a spot light with a radius (sphere lights have no range)";
                reject_unused(&path, what, &range_field, errors);
                let what = "a spot light with a radius (its radius sizes the penumbra)";
                reject_unused(&path, what, &[("shadow_softness", raw.shadow_softness.is_some())], errors);
                soft_shadow(shadow, raw.shadow_resolution)
            } else {
                shadow
            };
            Some(Light::Spot {
                shadow,
                radius,
                // Refused above with a radius: not said twice.
                range: if radius != 0.0 { None } else { raw.range },
                position: DVec3::from_array(position?),
                direction: DVec3::from_array(direction?),
                cutoff_deg: cutoff?,
                exponent: raw.exponent.unwrap_or(0.0),
                color,
                intensity,
                inner_cutoff_deg: raw.inner_cutoff,
            })
        }
        "directional" => {
            let unused = [("position", raw.position.is_some())];
            reject_unused(
                &path,
                "a directional light",
                &[&unused[..], &spot_fields[..], &range_field[..]].concat(),
                errors,
            );
            let why = "a directional light needs the direction it travels";
            let direction = required(raw.direction, &path, "direction", why, errors)?;
            let defaults = Cascades::default();
            let cascades = Cascades {
                count: raw.cascades.unwrap_or(defaults.count),
                far: raw.cascade_far,
                split_lambda: raw.cascade_split_lambda.unwrap_or(defaults.split_lambda),
            };
            Some(Light::Directional { shadow, cascades, direction: DVec3::from_array(direction), color, intensity })
        }
        "rect" => {
            let unused = [&spot_fields[..], &range_field[..], &cascade_fields[..]].concat();
            reject_unused(&path, "a rect light", &unused, errors);
            let what = "a rect light (its size sizes the penumbra)";
            reject_unused(&path, what, &[("shadow_softness", raw.shadow_softness.is_some())], errors);
            let position = required(raw.position, &path, "position", "a rect light needs its centre", errors);
            let why = "a rect light needs the direction it emits to";
            let direction = required(raw.direction, &path, "direction", why, errors);
            let why = "a rect light needs the direction of its width";
            let tangent = required(raw.tangent, &path, "tangent", why, errors);
            let width = required(raw.width, &path, "width", "a rect light needs a width", errors);
            let height = required(raw.height, &path, "height", "a rect light needs a height", errors);
            Some(Light::Rect {
                position: DVec3::from_array(position?),
                direction: DVec3::from_array(direction?),
                tangent: DVec3::from_array(tangent?),
                width: width?,
                height: height?,
                color,
                intensity,
                shadow: soft_shadow(shadow, raw.shadow_resolution),
            })
        }
        "disc" => {
            let unused = [&spot_fields[..], &range_field[..], &cascade_fields[..]].concat();
            reject_unused(&path, "a disc light", &unused, errors);
            let what = "a disc light (its size sizes the penumbra)";
            reject_unused(&path, what, &[("shadow_softness", raw.shadow_softness.is_some())], errors);
            let position = required(raw.position, &path, "position", "a disc light needs its centre", errors);
            let why = "a disc light needs the direction it emits to";
            let direction = required(raw.direction, &path, "direction", why, errors);
            let radius = required(raw.radius, &path, "radius", "a disc light needs a radius", errors);
            Some(Light::Disc {
                position: DVec3::from_array(position?),
                direction: DVec3::from_array(direction?),
                radius: radius?,
                color,
                intensity,
                shadow: soft_shadow(shadow, raw.shadow_resolution),
            })
        }
        other => {
            errors.push(unknown_choice(format!("{path}.kind"), "light kind", other, LIGHT_KINDS));
            None
        }
    }
}

fn convert_object(
    index: usize,
    raw: RawObject,
    default_shading: Shading,
    dir: &Path,
    materials: &mut Vec<NamedMaterial>,
    errors: &mut Vec<FieldError>,
) -> Vec<Object> {
    let path = format!("objects[{index}]");
    let shading = match raw.shading.as_deref() {
        Some(word) => match parse_shading(&format!("{path}.shading"), word, errors) {
            Some(s) => s,
            None => return vec![],
        },
        None => default_shading,
    };
    let scale = match raw.scale {
        None => DVec3::ONE,
        Some(RawScale::Uniform(s)) => DVec3::splat(s),
        Some(RawScale::Axes(a)) => DVec3::from_array(a),
    };
    let transform = Transform {
        translate: v3(raw.translate, DVec3::ZERO),
        rotate_deg: v3(raw.rotate, DVec3::ZERO),
        scale,
        ..Default::default()
    };
    if raw.shape == "gltf" {
        return place_gltf(&path, &raw, dir, transform, shading, materials, errors);
    }
    reject_unused(&path, "a procedural shape", &[("path", raw.path.is_some())], errors);
    let material = resolve_material(&path, raw.material.as_deref(), materials, errors);
    let shape = convert_shape(&path, &raw, errors);
    match (shape, material) {
        (Some(shape), Some(material)) => vec![Object { shape, material, transform, shading }],
        _ => vec![],
    }
}

/// The meshes of a glTF model placed by a scene file: each keeps its node matrix,
/// then the object's transform applies; `material` (if given) overrides the model's.
/// The model's own lights and cameras are not imported.
fn place_gltf(
    path: &str,
    raw: &RawObject,
    dir: &Path,
    transform: Transform,
    shading: Shading,
    materials: &mut Vec<NamedMaterial>,
    errors: &mut Vec<FieldError>,
) -> Vec<Object> {
    let unused =
        [("radius", raw.radius.is_some()), ("segments", raw.segments.is_some()), ("rings", raw.rings.is_some())];
    reject_unused(path, "a glTF model", &unused, errors);
    reject_unused(
        path,
        "a glTF model",
        &[("size", raw.size.is_some()), ("major", raw.major.is_some()), ("minor", raw.minor.is_some())],
        errors,
    );
    let Some(file) = raw.path.as_deref() else {
        errors.push(FieldError::new(format!("{path}.path"), "missing: a glTF object needs the model's path"));
        return vec![];
    };
    let model = match Scene::load_gltf(dir.join(file), &super::gltf::GltfOptions::default()) {
        Ok(m) => m,
        Err(e) => {
            errors.push(FieldError::new(format!("{path}.path"), e.to_string()));
            return vec![];
        }
    };
    let override_material = match raw.material.as_deref() {
        Some(name) => resolve_material(path, Some(name), materials, errors),
        None => None,
    };
    let offset = materials.len();
    if override_material.is_none() {
        materials
            .extend(model.materials.iter().map(|m| NamedMaterial { name: format!("{file}:{}", m.name), ..m.clone() }));
    }
    model
        .objects
        .into_iter()
        .map(|o| Object {
            material: override_material.unwrap_or(offset + o.material),
            transform: Transform { base: o.transform.matrix(), ..transform },
            shading,
            shape: o.shape,
        })
        .collect()
}

fn resolve_material(
    path: &str,
    name: Option<&str>,
    materials: &mut Vec<NamedMaterial>,
    errors: &mut Vec<FieldError>,
) -> Option<usize> {
    let Some(name) = name else {
        // Objects without a material share one default material, added on first use.
        if let Some(i) = materials.iter().position(|m| m.name == "default") {
            return Some(i);
        }
        materials.push(NamedMaterial::new("default", default_material()));
        return Some(materials.len() - 1);
    };
    if let Some(found) = materials.iter().position(|m| m.name == name) {
        return Some(found);
    }
    let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    let hint = did_you_mean(name, &names).map(|c| format!(" (did you mean \"{c}\"?)")).unwrap_or_default();
    errors.push(FieldError::new(format!("{path}.material"), format!("no material named \"{name}\"{hint}")));
    // Carry on with the default material so the object's other fields are checked too.
    resolve_material(path, None, materials, errors)
}

fn convert_shape(path: &str, raw: &RawObject, errors: &mut Vec<FieldError>) -> Option<Shape> {
    let radius = ("radius", raw.radius.is_some());
    let segments = ("segments", raw.segments.is_some());
    let rings = ("rings", raw.rings.is_some());
    let size = ("size", raw.size.is_some());
    let major = ("major", raw.major.is_some());
    let minor = ("minor", raw.minor.is_some());
    match raw.shape.as_str() {
        "sphere" => {
            reject_unused(path, "a sphere", &[size, major, minor], errors);
            Some(Shape::Sphere {
                radius: raw.radius.unwrap_or(1.0),
                segments: raw.segments.unwrap_or(64),
                rings: raw.rings.unwrap_or(32),
            })
        }
        "plane" | "cube" => {
            let what = if raw.shape == "plane" { "a plane" } else { "a cube" };
            reject_unused(path, what, &[radius, segments, rings, major, minor], errors);
            let size = raw.size.unwrap_or(2.0);
            Some(if raw.shape == "plane" { Shape::Plane { size } } else { Shape::Cube { size } })
        }
        "torus" => {
            reject_unused(path, "a torus", &[radius, size], errors);
            Some(Shape::Torus {
                major: raw.major.unwrap_or(1.0),
                minor: raw.minor.unwrap_or(0.25),
                segments: raw.segments.unwrap_or(64),
                rings: raw.rings.unwrap_or(32),
            })
        }
        other => {
            errors.push(unknown_choice(format!("{path}.shape"), "shape", other, SHAPES));
            None
        }
    }
}
