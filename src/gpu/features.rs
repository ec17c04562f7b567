//! The feature set a scene calls for: what the specialised pipeline must do.

use crate::scene::Scene;
use std::fmt;

/// What a scene uses, as a small hashable key: pipelines are built and cached per key.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
pub struct FeatureSet {
    /// Number of point lights (the point-light loop's trip count).
    pub point_lights: u32,
    /// Number of spot lights.
    pub spot_lights: u32,
    /// Number of directional lights.
    pub directional_lights: u32,
    /// Blinn-Phong `n·h` instead of Phong `v·r`.
    pub blinn: bool,
    /// Samples per pixel.
    pub msaa: u32,
}

impl FeatureSet {
    /// The features `scene` calls for.
    pub fn of(scene: &Scene) -> Self {
        let set = scene.light_set();
        Self {
            point_lights: set.points.len() as u32,
            spot_lights: set.spots.len() as u32,
            directional_lights: set.directionals.len() as u32,
            blinn: scene.blinn(),
            msaa: scene.output.msaa,
        }
    }

    /// The pipeline-overridable constants of `shaders/forward.wgsl` for this set,
    /// for one draw shaded per vertex (`gouraud`) or per pixel.
    pub fn constants(&self, gouraud: bool) -> Vec<(&'static str, f64)> {
        vec![
            ("GOURAUD", if gouraud { 1.0 } else { 0.0 }),
            ("POINT_LIGHTS", self.point_lights as f64),
            ("SPOT_LIGHTS", self.spot_lights as f64),
            ("DIRECTIONAL_LIGHTS", self.directional_lights as f64),
            ("BLINN", if self.blinn { 1.0 } else { 0.0 }),
        ]
    }
}

impl fmt::Display for FeatureSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "point lights {}, spot lights {}, directional lights {}, specular model {}, MSAA {}x",
            self.point_lights,
            self.spot_lights,
            self.directional_lights,
            if self.blinn { "Blinn-Phong" } else { "Phong" },
            self.msaa
        )
    }
}
