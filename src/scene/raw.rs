//! The TOML scene file as written: one serde struct per table, the one place that
//! knows each field's name. [`super::file`] turns them into a [`super::Scene`] (checking
//! kinds, references and per-kind fields), [`super::save`] turns a scene back into them.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A TOML array of three numbers.
pub(super) type V3 = [f64; 3];

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shading: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) specular_model: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) output: Option<RawOutput>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) camera: Option<RawCamera>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub(super) materials: BTreeMap<String, RawMaterial>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) lights: Vec<RawLight>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) objects: Vec<RawObject>,
}

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) width: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) height: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) msaa: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) background: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) light_error: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) max_error: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) exposure: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) tone_map: Option<String>,
}

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) eye: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) target: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) up: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) fov_y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) near: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) far: Option<f64>,
}

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) ambient: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) diffuse: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) specular: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shininess: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) emissive: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) texture: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) emissive_texture: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) texture_wrap: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) texture_filter: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) opacity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) alpha: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) alpha_cutoff: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) double_sided: Option<bool>,
}

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    pub(super) kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) position: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) direction: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cutoff: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) inner_cutoff: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) exponent: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) color: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) intensity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) range: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shadows: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shadow_resolution: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shadow_softness: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cascades: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cascade_far: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cascade_split_lambda: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) tangent: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) width: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) height: Option<f64>,
}

#[derive(Deserialize, Serialize)]
#[serde(untagged, expecting = "expected a number or an array of 3 numbers")]
pub(super) enum RawScale {
    /// One factor on every axis.
    Uniform(f64),
    /// A factor per axis.
    Axes(V3),
}

#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) shape: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) material: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) shading: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) path: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) segments: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) rings: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) size: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) major: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) minor: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) translate: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) rotate: Option<V3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) scale: Option<RawScale>,
}
