//! The feature set a scene calls for: what the specialised pipeline must do.

use crate::lighting::constants::{MAX_DIRECTIONAL_LIGHTS, MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS};
use crate::scene::{Scene, Shading};
use glam::DVec3;
use std::fmt;

/// What a scene uses, as a small hashable key: shaders and pipelines are generated
/// and cached per key, so a scene pays only for the features it has.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
pub struct FeatureSet {
    /// Point lights in the scene (the bound of the point-light loop).
    pub point_lights: u32,
    /// Spot lights in the scene.
    pub spot_lights: u32,
    /// Directional lights in the scene.
    pub directional_lights: u32,
    /// Any ambient light.
    pub ambient: bool,
    /// Any drawn material with a specular colour.
    pub specular: bool,
    /// Any drawn material with emission.
    pub emission: bool,
    /// Blinn-Phong `n·h` instead of Phong `v·r`.
    pub blinn: bool,
    /// Any object shaded per vertex (Gouraud).
    pub gouraud: bool,
    /// Any object shaded flat.
    pub flat: bool,
    /// Samples per pixel.
    pub msaa: u32,
}

impl FeatureSet {
    /// The features `scene` calls for.
    pub fn of(scene: &Scene) -> Self {
        let set = scene.light_set();
        let used = || scene.objects.iter().map(|o| &scene.materials[o.material].material);
        Self {
            point_lights: set.points.len() as u32,
            spot_lights: set.spots.len() as u32,
            directional_lights: set.directionals.len() as u32,
            ambient: set.ambient != DVec3::ZERO,
            specular: used().any(|m| m.specular != DVec3::ZERO),
            emission: used().any(|m| m.emissive != DVec3::ZERO),
            blinn: scene.blinn(),
            gouraud: scene.objects.iter().any(|o| o.shading == Shading::Gouraud),
            flat: scene.objects.iter().any(|o| o.shading == Shading::Flat),
            msaa: scene.output.msaa,
        }
    }

    /// Every feature on and every light array looped to its capacity: the
    /// unspecialised shader that specialisation is measured against.
    pub fn everything(&self) -> Self {
        Self {
            point_lights: MAX_POINT_LIGHTS,
            spot_lights: MAX_SPOT_LIGHTS,
            directional_lights: MAX_DIRECTIONAL_LIGHTS,
            ambient: true,
            specular: true,
            emission: true,
            ..*self
        }
    }
}

impl fmt::Display for FeatureSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on = |b: bool| if b { "yes" } else { "no" };
        write!(
            f,
            "point lights {}, spot lights {}, directional lights {}, ambient {}, specular {} ({}), emission {}, \
             shading {}{}per-pixel, MSAA {}x",
            self.point_lights,
            self.spot_lights,
            self.directional_lights,
            on(self.ambient),
            on(self.specular),
            if self.blinn { "Blinn-Phong" } else { "Phong" },
            on(self.emission),
            if self.flat { "flat, " } else { "" },
            if self.gouraud { "Gouraud, " } else { "" },
            self.msaa
        )
    }
}
