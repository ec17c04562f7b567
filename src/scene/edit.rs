//! Editing a scene by field path (`materials.red.shininess`, `lights[1].exponent`) —
//! the one code path the viewer's sliders and `shade view --set` share — and
//! writing a scene back out as TOML that loads to the same image.

use super::{Light, Scene, Shading, SpecularModel};
use crate::error::{Error, FieldError, Result};
use crate::output::ToneMap;
use glam::DVec3;

fn invalid(path: &str, message: impl Into<String>) -> Error {
    Error::InvalidScene { file: "--set".into(), errors: vec![FieldError::new(path, message)] }
}

/// A value written as TOML: a number, a string or an array of three numbers.
enum Value {
    Number(f64),
    Bool,
    Vector(DVec3),
    Text(String),
}

fn parse_value(path: &str, text: &str) -> Result<Value> {
    let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match toml_value(path, text)? {
        toml::Value::Array(a) if a.len() == 3 => {
            let n: Vec<f64> = a.iter().filter_map(number).collect();
            (n.len() == 3)
                .then(|| Value::Vector(DVec3::new(n[0], n[1], n[2])))
                .ok_or_else(|| invalid(path, "expected [x, y, z]"))
        }
        toml::Value::String(s) => Ok(Value::Text(s)),
        toml::Value::Boolean(_) => Ok(Value::Bool),
        v => number(&v)
            .map(Value::Number)
            .ok_or_else(|| invalid(path, format!("\"{text}\" is not a number or [x, y, z]"))),
    }
}

fn number(path: &str, v: &Value) -> Result<f64> {
    match v {
        Value::Number(x) => Ok(*x),
        _ => Err(invalid(path, "expected a number")),
    }
}

/// A whole number in `u32`'s range.
fn whole(path: &str, v: &Value) -> Result<u32> {
    let n = number(path, v)?;
    (n >= 0.0 && n.fract() == 0.0 && n <= u32::MAX as f64)
        .then_some(n as u32)
        .ok_or_else(|| invalid(path, "expected a whole number"))
}

fn vector(path: &str, v: &Value) -> Result<DVec3> {
    match v {
        Value::Vector(x) => Ok(*x),
        _ => Err(invalid(path, "expected [x, y, z]")),
    }
}

/// `"lights[2]"` → `("lights", Some(2))`.
fn indexed(segment: &str) -> (&str, Option<usize>) {
    match segment.split_once('[') {
        Some((name, rest)) => (name, rest.trim_end_matches(']').parse().ok()),
        None => (segment, None),
    }
}

/// Sets one field by its path, then validates the scene. Errors name the path.
pub fn set(scene: &mut Scene, path: &str, text: &str) -> Result<()> {
    let value = parse_value(path, text)?;
    let parts: Vec<&str> = path.split('.').collect();
    let unknown = || invalid(path, "no such field");
    match parts.as_slice() {
        ["materials", name, field] => {
            let named = scene
                .materials
                .iter_mut()
                .find(|m| m.name == *name)
                .ok_or_else(|| invalid(path, format!("no material named \"{name}\"")))?;
            if *field == "opacity" {
                named.opacity = number(path, &value)?;
                return scene.validate();
            }
            let m = &mut named.material;
            match *field {
                "ambient" => m.ambient = vector(path, &value)?,
                "diffuse" => m.diffuse = vector(path, &value)?,
                "specular" => m.specular = vector(path, &value)?,
                "emissive" => m.emissive = vector(path, &value)?,
                "shininess" => m.shininess = number(path, &value)?,
                _ => return Err(unknown()),
            }
        }
        [light, field] if indexed(light).0 == "lights" => {
            let i = indexed(light).1.ok_or_else(unknown)?;
            let count = scene.lights.len();
            let l = scene.lights.get_mut(i).ok_or_else(|| invalid(path, format!("there are {count} lights")))?;
            set_light(l, i, field, text)?;
        }
        ["camera", field] => {
            let c = &mut scene.camera;
            match *field {
                "eye" => c.eye = vector(path, &value)?,
                "target" => c.target = vector(path, &value)?,
                "up" => c.up = vector(path, &value)?,
                "fov_y" => c.fov_y_deg = number(path, &value)?,
                "near" => c.near = number(path, &value)?,
                "far" => c.far = number(path, &value)?,
                _ => return Err(unknown()),
            }
        }
        ["output", field] => {
            let whole = whole(path, &value);
            match *field {
                "width" => scene.output.width = whole?,
                "height" => scene.output.height = whole?,
                "msaa" => scene.output.msaa = whole?,
                "background" => scene.output.background = vector(path, &value)?,
                "light_error" => scene.output.light_error = number(path, &value)?,
                "max_error" => scene.output.max_error = number(path, &value)?,
                "exposure" => scene.output.exposure = number(path, &value)?,
                "tone_map" => {
                    let names: Vec<&str> = ToneMap::ALL.iter().map(|t| t.name()).collect();
                    let expected = || invalid(path, format!("expected one of {}", names.join(", ")));
                    scene.output.tone_map = match &value {
                        Value::Text(t) => ToneMap::from_name(t).ok_or_else(expected)?,
                        _ => return Err(expected()),
                    }
                }
                _ => return Err(unknown()),
            }
        }
        ["specular_model"] => {
            scene.specular_model = match &value {
                Value::Text(t) if t == "phong" => SpecularModel::Phong,
                Value::Text(t) if t == "blinn-phong" => SpecularModel::BlinnPhong,
                _ => return Err(invalid(path, "expected \"phong\" or \"blinn-phong\"")),
            }
        }
        [object, "segments"] if indexed(object).0 == "objects" => {
            let i = indexed(object).1.ok_or_else(unknown)?;
            let count = scene.objects.len();
            let o = scene.objects.get_mut(i).ok_or_else(|| invalid(path, format!("there are {count} objects")))?;
            let n = whole(path, &value)?;
            // Rings follow, pole to pole or around the tube: half the segments, at least 2.
            match &mut o.shape {
                super::Shape::Sphere { segments, rings, .. } | super::Shape::Torus { segments, rings, .. } => {
                    (*segments, *rings) = (n, (n / 2).max(2));
                }
                _ => return Err(invalid(path, "only spheres and tori have segments")),
            }
        }
        [object, "shading"] if indexed(object).0 == "objects" => {
            let i = indexed(object).1.ok_or_else(unknown)?;
            let count = scene.objects.len();
            let o = scene.objects.get_mut(i).ok_or_else(|| invalid(path, format!("there are {count} objects")))?;
            o.shading = match &value {
                Value::Text(t) if t == "flat" => Shading::Flat,
                Value::Text(t) if t == "gouraud" => Shading::Gouraud,
                Value::Text(t) if t == "phong" => Shading::Phong,
                Value::Text(t) if t == "raycast" => Shading::Raycast,
                _ => return Err(invalid(path, "expected \"flat\", \"gouraud\", \"phong\" or \"raycast\"")),
            }
        }
        _ => return Err(unknown()),
    }
    scene.validate()
}

/// Sets one field of a light through its TOML form ([`super::raw::RawLight`], the one place
/// that knows a light's fields): the field is written into the light's raw table and the
/// table read back as a scene file's light would be, so `--set` accepts and refuses exactly
/// what a scene file does, with the same messages.
fn set_light(light: &mut Light, index: usize, field: &str, text: &str) -> Result<()> {
    let path = format!("lights[{index}].{field}");
    let value = toml_value(&path, text)?;
    let mut table = toml::Table::try_from(super::save::raw_light(light)).map_err(|e| invalid(&path, e.to_string()))?;
    // A light turning from a point to a sphere or back (its radius crossing 0) keeps its shadows
    // on, with the map and filter defaults of what it becomes (a sphere's penumbra is its radius's).
    let sized = |v: Option<&toml::Value>| v.and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))) > Some(0.0);
    if field == "radius" && sized(Some(&value)) != sized(table.get("radius")) {
        table.remove("shadow_softness");
        table.remove("shadow_resolution");
    }
    table.insert(field.to_owned(), value);
    let raw: super::raw::RawLight = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let message = e.inner().to_string();
        // One line: toml adds where ("in `field`"), which the path already says.
        let message = message.lines().next().unwrap_or_default().trim();
        if message.starts_with("unknown field") { invalid(&path, "no such field") } else { invalid(&path, message) }
    })?;
    *light = super::file::light_from_raw(index, raw)
        .map_err(|errors| Error::InvalidScene { file: "--set".into(), errors })?;
    Ok(())
}

/// `text` as a TOML value (what follows `=` in a scene file); a bare word that is no TOML
/// value (`flat`, `blinn-phong`, `aces`) is taken as the string it spells, so
/// `--set objects[0].shading=flat` works without shell-quoted TOML quotes.
fn toml_value(path: &str, text: &str) -> Result<toml::Value> {
    let bare = !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    match toml::from_str::<toml::Table>(&format!("v = {text}")) {
        Ok(doc) => doc.get("v").cloned().ok_or_else(|| invalid(path, "no value")),
        Err(_) if bare => Ok(toml::Value::String(text.to_owned())),
        Err(_) => Err(invalid(path, format!("\"{text}\" is not a TOML value"))),
    }
}

pub use super::save::to_toml;
