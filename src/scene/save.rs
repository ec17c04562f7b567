//! A scene back into its TOML form ([`super::raw`]), serialised by serde: the file the
//! viewer's "save scene" writes and that loads back to the same scene. Floats keep their
//! shortest exact form; fields at their defaults are still written where the loader would
//! otherwise read another default (a material's ambient colour, say).

use super::raw::{RawCamera, RawLight, RawMaterial, RawObject, RawOutput, RawScale, RawScene, V3};
use super::{
    AlphaMode, Cascades, DEFAULT_SOFT_SHADOW_RESOLUTION, Light, NamedMaterial, Scene, Shading, Shadow, Shape,
    SpecularModel,
};
use crate::error::{Error, Result};
use crate::texture::{Filter, TextureMap, Wrap};
use glam::DVec3;

fn v(x: DVec3) -> Option<V3> {
    Some(x.to_array())
}

/// The scene as a TOML scene file. glTF meshes and embedded textures cannot be written.
pub fn to_toml(scene: &Scene) -> Result<String> {
    let raw = raw_scene(scene)?;
    let text = toml::to_string(&raw)?;
    Ok(format!("# Written by shade.\n{text}"))
}

/// The scene's raw form.
pub(super) fn raw_scene(scene: &Scene) -> Result<RawScene> {
    let model = match scene.specular_model {
        SpecularModel::Phong => "phong",
        SpecularModel::BlinnPhong => "blinn-phong",
    };
    let o = &scene.output;
    let c = &scene.camera;
    let materials = scene.materials.iter().map(|m| Ok((m.name.clone(), raw_material(m)?))).collect::<Result<_>>()?;
    let objects = scene.objects.iter().enumerate().map(|(i, o)| raw_object(scene, i, o)).collect::<Result<_>>()?;
    Ok(RawScene {
        shading: None,
        specular_model: Some(model.into()),
        output: Some(RawOutput {
            width: Some(o.width),
            height: Some(o.height),
            msaa: Some(o.msaa),
            background: v(o.background),
            light_error: (o.light_error != 0.0).then_some(o.light_error),
            max_error: (o.max_error != 0.0).then_some(o.max_error),
            exposure: (o.exposure != 0.0).then_some(o.exposure),
            tone_map: (o.tone_map != crate::output::ToneMap::None).then(|| o.tone_map.name().to_owned()),
        }),
        camera: Some(RawCamera {
            eye: v(c.eye),
            target: v(c.target),
            up: v(c.up),
            fov_y: Some(c.fov_y_deg),
            near: Some(c.near),
            far: Some(c.far),
        }),
        materials,
        lights: scene.lights.iter().map(raw_light).collect(),
        objects,
    })
}

/// A light's raw form: the fields its kind uses; shadow settings where they differ from the defaults.
pub(super) fn raw_light(light: &Light) -> RawLight {
    let shadow = light.shadow().filter(|&&s| s != Shadow::default());
    let mut raw = RawLight {
        shadows: shadow.map(|s| s.enabled),
        shadow_resolution: shadow.map(|s| s.resolution),
        shadow_softness: shadow.map(|s| s.softness),
        ..Default::default()
    };
    match *light {
        Light::Ambient { color, intensity } => {
            raw = RawLight { kind: "ambient".into(), color: v(color), intensity: Some(intensity), ..raw };
        }
        Light::Point { position, color, intensity, range, .. } => {
            raw = RawLight {
                kind: "point".into(),
                position: v(position),
                color: v(color),
                intensity: Some(intensity),
                range,
                ..raw
            };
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
            radius,
            shadow,
        } => {
            if radius > 0.0 {
                raw = RawLight { radius: Some(radius), ..soft_shadow(shadow, raw) };
            }
            raw = RawLight {
                kind: "spot".into(),
                position: v(position),
                direction: v(direction),
                cutoff: Some(cutoff_deg),
                inner_cutoff: inner_cutoff_deg,
                exponent: Some(exponent),
                color: v(color),
                intensity: Some(intensity),
                range,
                ..raw
            };
        }
        Light::Directional { direction, color, intensity, cascades, .. } => {
            let defaults = Cascades::default();
            raw = RawLight {
                kind: "directional".into(),
                cascades: (cascades.count != defaults.count).then_some(cascades.count),
                cascade_far: cascades.far,
                cascade_split_lambda: (cascades.split_lambda != defaults.split_lambda).then_some(cascades.split_lambda),
                direction: v(direction),
                color: v(color),
                intensity: Some(intensity),
                ..raw
            };
        }
        Light::Sphere { position, radius, color, intensity, shadow } => {
            raw = RawLight {
                kind: "point".into(),
                position: v(position),
                radius: Some(radius),
                color: v(color),
                intensity: Some(intensity),
                ..soft_shadow(shadow, raw)
            };
        }
        Light::Rect { position, direction, tangent, width, height, color, intensity, shadow } => {
            raw = RawLight {
                kind: "rect".into(),
                position: v(position),
                direction: v(direction),
                tangent: v(tangent),
                width: Some(width),
                height: Some(height),
                color: v(color),
                intensity: Some(intensity),
                ..soft_shadow(shadow, raw)
            };
        }
        Light::Disc { position, direction, radius, color, intensity, shadow } => {
            raw = RawLight {
                kind: "disc".into(),
                position: v(position),
                direction: v(direction),
                radius: Some(radius),
                color: v(color),
                intensity: Some(intensity),
                ..soft_shadow(shadow, raw)
            };
        }
    }
    raw
}

/// An area light's shadow fields: its softness is not a setting, its map's default side its own.
fn soft_shadow(shadow: Shadow, raw: RawLight) -> RawLight {
    let resolution = (shadow.resolution != DEFAULT_SOFT_SHADOW_RESOLUTION).then_some(shadow.resolution);
    RawLight { shadows: shadow.enabled.then_some(true), shadow_resolution: resolution, shadow_softness: None, ..raw }
}

fn raw_material(named: &NamedMaterial) -> Result<RawMaterial> {
    let m = &named.material;
    let file = |field: &str, map: &Option<TextureMap>| -> Result<Option<String>> {
        let Some(map) = map else { return Ok(None) };
        match &map.texture.source {
            Some(source) => Ok(Some(source.display().to_string())),
            None => Err(Error::NotSavable {
                field: format!("materials.{}.{field}", named.name),
                reason: format!("is the embedded image {}", map.texture.name),
            }),
        }
    };
    // One sampler serves both maps in a TOML scene.
    let sampler = named.maps.base_color.as_ref().or(named.maps.emissive.as_ref()).map(|map| map.sampler);
    let wrap = sampler.map(|s| match s.wrap_u {
        Wrap::Repeat => "repeat",
        Wrap::MirroredRepeat => "mirror",
        Wrap::ClampToEdge => "clamp",
    });
    let filter = sampler.map(|s| match (s.min, s.mipmap) {
        (Filter::Nearest, _) => "nearest",
        (_, Some(Filter::Linear)) => "trilinear",
        _ => "bilinear",
    });
    let (alpha, alpha_cutoff) = match named.alpha {
        AlphaMode::Opaque => (None, None),
        AlphaMode::Mask { cutoff } => (Some("mask"), Some(cutoff)),
        AlphaMode::Blend => (Some("blend"), None),
    };
    Ok(RawMaterial {
        ambient: v(m.ambient),
        diffuse: v(m.diffuse),
        specular: v(m.specular),
        shininess: Some(m.shininess),
        emissive: v(m.emissive),
        texture: file("texture", &named.maps.base_color)?,
        emissive_texture: file("emissive_texture", &named.maps.emissive)?,
        texture_wrap: wrap.map(Into::into),
        texture_filter: filter.map(Into::into),
        opacity: Some(named.opacity),
        alpha: alpha.map(Into::into),
        alpha_cutoff,
        double_sided: Some(named.double_sided),
    })
}

fn raw_object(scene: &Scene, i: usize, object: &super::Object) -> Result<RawObject> {
    let t = &object.transform;
    if t.base != glam::DMat4::IDENTITY {
        return Err(Error::NotSavable {
            field: format!("objects[{i}]"),
            reason: "has an imported base transform".into(),
        });
    }
    let shading = match object.shading {
        Shading::Flat => "flat",
        Shading::Gouraud => "gouraud",
        Shading::Phong => "phong",
        Shading::Raycast => "raycast",
    };
    let mut raw = RawObject {
        material: Some(scene.materials[object.material].name.clone()),
        shading: Some(shading.into()),
        translate: v(t.translate),
        rotate: v(t.rotate_deg),
        scale: Some(RawScale::Axes(t.scale.to_array())),
        ..Default::default()
    };
    match object.shape {
        Shape::Sphere { radius, segments, rings } => {
            raw = RawObject {
                shape: "sphere".into(),
                radius: Some(radius),
                segments: Some(segments),
                rings: Some(rings),
                ..raw
            };
        }
        Shape::Plane { size } => raw = RawObject { shape: "plane".into(), size: Some(size), ..raw },
        Shape::Cube { size } => raw = RawObject { shape: "cube".into(), size: Some(size), ..raw },
        Shape::Torus { major, minor, segments, rings } => {
            raw = RawObject {
                shape: "torus".into(),
                major: Some(major),
                minor: Some(minor),
                segments: Some(segments),
                rings: Some(rings),
                ..raw
            };
        }
        Shape::Mesh { ref name, .. } => {
            return Err(Error::NotSavable {
                field: format!("objects[{i}]"),
                reason: format!("is the glTF mesh {name}"),
            });
        }
    }
    Ok(raw)
}
