//! Editing a scene by field path (`materials.red.shininess`, `lights[1].exponent`) —
//! the one code path the viewer's sliders and `shade view --set` share — and
//! writing a scene back out as TOML that loads to the same image.

use super::{Light, Scene, Shading, Shape, SpecularModel};
use crate::error::{Error, FieldError, Result};
use glam::DVec3;
use std::fmt::Write;

fn invalid(path: &str, message: impl Into<String>) -> Error {
    Error::InvalidScene { file: "--set".into(), errors: vec![FieldError::new(path, message)] }
}

/// A value written as TOML: a number, a string or an array of three numbers.
enum Value {
    Number(f64),
    Bool(bool),
    Vector(DVec3),
    Text(String),
}

fn parse_value(path: &str, text: &str) -> Result<Value> {
    let doc: toml::Table =
        toml::from_str(&format!("v = {text}")).map_err(|_| invalid(path, format!("\"{text}\" is not a TOML value")))?;
    let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match doc.get("v") {
        Some(toml::Value::Array(a)) if a.len() == 3 => {
            let n: Vec<f64> = a.iter().filter_map(number).collect();
            (n.len() == 3)
                .then(|| Value::Vector(DVec3::new(n[0], n[1], n[2])))
                .ok_or_else(|| invalid(path, "expected [x, y, z]"))
        }
        Some(toml::Value::String(s)) => Ok(Value::Text(s.clone())),
        Some(toml::Value::Boolean(b)) => Ok(Value::Bool(*b)),
        Some(v) => number(v)
            .map(Value::Number)
            .ok_or_else(|| invalid(path, format!("\"{text}\" is not a number or [x, y, z]"))),
        None => Err(invalid(path, "no value")),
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

fn boolean(path: &str, v: &Value) -> Result<bool> {
    match v {
        Value::Bool(b) => Ok(*b),
        _ => Err(invalid(path, "expected true or false")),
    }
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
            set_light(l, path, field, &value)?;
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

fn set_light(light: &mut Light, path: &str, field: &str, value: &Value) -> Result<()> {
    use Light::{Ambient, Directional, Point, Spot};
    match (light, field) {
        (Ambient { color, .. } | Point { color, .. } | Spot { color, .. } | Directional { color, .. }, "color") => {
            *color = vector(path, value)?
        }
        (
            Ambient { intensity, .. }
            | Point { intensity, .. }
            | Spot { intensity, .. }
            | Directional { intensity, .. },
            "intensity",
        ) => *intensity = number(path, value)?,
        (Point { position, .. } | Spot { position, .. }, "position") => *position = vector(path, value)?,
        (Point { range, .. } | Spot { range, .. }, "range") => *range = Some(number(path, value)?).filter(|r| *r > 0.0),
        (Spot { direction, .. } | Directional { direction, .. }, "direction") => *direction = vector(path, value)?,
        (Spot { cutoff_deg, .. }, "cutoff") => *cutoff_deg = number(path, value)?,
        (Spot { inner_cutoff_deg, .. }, "inner_cutoff") => *inner_cutoff_deg = Some(number(path, value)?),
        (Spot { exponent, .. }, "exponent") => *exponent = number(path, value)?,
        (Point { shadow, .. } | Spot { shadow, .. } | Directional { shadow, .. }, "shadows") => {
            shadow.enabled = boolean(path, value)?
        }
        (Point { shadow, .. } | Spot { shadow, .. } | Directional { shadow, .. }, "shadow_resolution") => {
            shadow.resolution = whole(path, value)?
        }
        (Point { shadow, .. } | Spot { shadow, .. } | Directional { shadow, .. }, "shadow_softness") => {
            shadow.softness = whole(path, value)?
        }
        _ => return Err(invalid(path, "this light has no such field")),
    }
    Ok(())
}

fn v(x: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", x.x, x.y, x.z)
}

/// The scene as a TOML scene file that loads back to the same scene (floats are
/// written in their shortest exact form). glTF meshes cannot be written.
pub fn to_toml(scene: &Scene) -> Result<String> {
    let mut s = String::from("# Written by shade.\n");
    let model = if scene.blinn() { "blinn-phong" } else { "phong" };
    let _ = writeln!(s, "specular_model = \"{model}\"\n");
    let o = &scene.output;
    let _ = writeln!(
        s,
        "[output]\nwidth = {}\nheight = {}\nmsaa = {}\nbackground = {}\n",
        o.width,
        o.height,
        o.msaa,
        v(o.background)
    );
    let c = &scene.camera;
    let _ = writeln!(
        s,
        "[camera]\neye = {}\ntarget = {}\nup = {}\nfov_y = {:?}\nnear = {:?}\nfar = {:?}\n",
        v(c.eye),
        v(c.target),
        v(c.up),
        c.fov_y_deg,
        c.near,
        c.far
    );
    for named in &scene.materials {
        let name = toml::Value::String(named.name.clone()).to_string();
        let m = &named.material;
        let _ = writeln!(
            s,
            "[materials.{name}]\nambient = {}\ndiffuse = {}\nspecular = {}\nshininess = {:?}\nemissive = {}",
            v(m.ambient),
            v(m.diffuse),
            v(m.specular),
            m.shininess,
            v(m.emissive)
        );
        write_surface(&mut s, named)?;
        s.push('\n');
    }
    for light in &scene.lights {
        s.push_str("[[lights]]\n");
        match light {
            Light::Ambient { color, intensity } => {
                let _ = writeln!(s, "kind = \"ambient\"\ncolor = {}\nintensity = {intensity:?}", v(*color));
            }
            Light::Point { position, color, intensity, range, .. } => {
                let _ = writeln!(
                    s,
                    "kind = \"point\"\nposition = {}\ncolor = {}\nintensity = {intensity:?}",
                    v(*position),
                    v(*color)
                );
                if let Some(r) = range {
                    let _ = writeln!(s, "range = {r:?}");
                }
            }
            Light::Spot {
                position,
                direction,
                cutoff_deg,
                exponent,
                color,
                intensity,
                range,
                inner_cutoff_deg,
                ..
            } => {
                let _ = writeln!(
                    s,
                    "kind = \"spot\"\nposition = {}\ndirection = {}\ncutoff = {cutoff_deg:?}\nexponent = {exponent:?}\ncolor = {}\nintensity = {intensity:?}",
                    v(*position),
                    v(*direction),
                    v(*color)
                );
                if let Some(r) = range {
                    let _ = writeln!(s, "range = {r:?}");
                }
                if let Some(inner) = inner_cutoff_deg {
                    let _ = writeln!(s, "inner_cutoff = {inner:?}");
                }
            }
            Light::Directional { direction, color, intensity, .. } => {
                let _ = writeln!(
                    s,
                    "kind = \"directional\"\ndirection = {}\ncolor = {}\nintensity = {intensity:?}",
                    v(*direction),
                    v(*color)
                );
            }
        }
        if let Some(shadow) = light.shadow().filter(|&&sh| sh != crate::scene::Shadow::default()) {
            let _ = writeln!(
                s,
                "shadows = {}\nshadow_resolution = {}\nshadow_softness = {}",
                shadow.enabled, shadow.resolution, shadow.softness
            );
        }
        s.push('\n');
    }
    for (i, object) in scene.objects.iter().enumerate() {
        let t = &object.transform;
        if t.base != glam::DMat4::IDENTITY {
            return Err(Error::Unsupported(format!(
                "objects[{i}] has an imported base transform; it cannot be saved as TOML"
            )));
        }
        s.push_str("[[objects]]\n");
        match &object.shape {
            Shape::Sphere { radius, segments, rings } => {
                let _ = writeln!(s, "shape = \"sphere\"\nradius = {radius:?}\nsegments = {segments}\nrings = {rings}");
            }
            Shape::Plane { size } => {
                let _ = writeln!(s, "shape = \"plane\"\nsize = {size:?}");
            }
            Shape::Cube { size } => {
                let _ = writeln!(s, "shape = \"cube\"\nsize = {size:?}");
            }
            Shape::Torus { major, minor, segments, rings } => {
                let _ = writeln!(
                    s,
                    "shape = \"torus\"\nmajor = {major:?}\nminor = {minor:?}\nsegments = {segments}\nrings = {rings}"
                );
            }
            Shape::Mesh { name, .. } => {
                return Err(Error::Unsupported(format!(
                    "objects[{i}] is the glTF mesh {name}; it cannot be saved as TOML"
                )));
            }
        }
        let shading = match object.shading {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
            Shading::Raycast => "raycast",
        };
        let material = toml::Value::String(scene.materials[object.material].name.clone()).to_string();
        let _ = writeln!(
            s,
            "material = {material}\nshading = \"{shading}\"\ntranslate = {}\nrotate = {}\nscale = {}\n",
            v(t.translate),
            v(t.rotate_deg),
            v(t.scale)
        );
    }
    Ok(s)
}

/// The texture, alpha and sidedness fields of a material (only those that differ from the defaults).
fn write_surface(s: &mut String, m: &super::NamedMaterial) -> Result<()> {
    use crate::texture::{Filter, Wrap};
    let maps = [("texture", &m.maps.base_color), ("emissive_texture", &m.maps.emissive)];
    for (field, map) in maps {
        let Some(map) = map else { continue };
        let Some(source) = &map.texture.source else {
            return Err(Error::Unsupported(format!(
                "materials.{}.{field} is the embedded image {}; it cannot be saved as TOML",
                m.name, map.texture.name
            )));
        };
        let _ = writeln!(s, "{field} = {}", toml::Value::String(source.display().to_string()));
    }
    // One sampler serves both maps in a TOML scene.
    if let Some(map) = m.maps.base_color.as_ref().or(m.maps.emissive.as_ref()) {
        let wrap = match map.sampler.wrap_u {
            Wrap::Repeat => "repeat",
            Wrap::MirroredRepeat => "mirror",
            Wrap::ClampToEdge => "clamp",
        };
        let filter = match (map.sampler.min, map.sampler.mipmap) {
            (Filter::Nearest, _) => "nearest",
            (_, Some(Filter::Linear)) => "trilinear",
            _ => "bilinear",
        };
        let _ = writeln!(s, "texture_wrap = \"{wrap}\"\ntexture_filter = \"{filter}\"");
    }
    match m.alpha {
        super::AlphaMode::Opaque => {}
        super::AlphaMode::Mask { cutoff } => {
            let _ = writeln!(s, "alpha = \"mask\"\nalpha_cutoff = {cutoff:?}");
        }
        super::AlphaMode::Blend => s.push_str("alpha = \"blend\"\n"),
    }
    let _ = writeln!(s, "opacity = {:?}\ndouble_sided = {}", m.opacity, m.double_sided);
    Ok(())
}
