//! The feature set a scene calls for: what the specialised pipeline must do.

use crate::lighting::constants::{
    MAX_DIRECTIONAL_LIGHTS, STORAGE_POINT_LIGHTS, STORAGE_SPOT_LIGHTS, UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS,
    storage_capacity,
};
use crate::lighting::f64::LightSet;
use crate::scene::{AlphaMode, Light, Object, Scene, Shading, Shape};
use glam::DVec3;
use std::fmt;

/// What a scene uses, as a small hashable key: shaders and pipelines are generated
/// and cached per key, so a scene pays only for the features it has.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
pub struct FeatureSet {
    /// Point lights in the scene (the bound of the point-light loop).
    pub point_lights: u32,
    /// Any point light with a range (else every point light reaches every object, and
    /// the shader loops over the array directly, without light lists or range windows).
    pub point_ranges: bool,
    /// Spot lights in the scene.
    pub spot_lights: u32,
    /// Directional lights in the scene.
    pub directional_lights: u32,
    /// Rect lights in the scene (each evaluated at every shaded point: `fragments/area.wgsl`).
    pub rect_lights: u32,
    /// Sphere lights (point lights with a radius) in the scene, evaluated as rect lights are.
    pub sphere_lights: u32,
    /// Disc lights in the scene, evaluated as rect lights are.
    pub disc_lights: u32,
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
    /// Any drawn material with a base colour or emissive texture.
    pub textures: bool,
    /// Any drawn mesh with vertex colours.
    pub vertex_colors: bool,
    /// Any material with alpha masking.
    pub alpha_mask: bool,
    /// Any material with alpha blending (a second, sorted pass of blended draws).
    pub alpha_blend: bool,
    /// Samples per pixel.
    pub msaa: u32,
    /// Reflectance evaluated in f16 (a render option, where the adapter has shader-f16).
    pub half: bool,
    /// Rect lights by Monte Carlo, this many samples a point (a render option for `shade bench
    /// area`, a square; 0: the polygon formula and the LTC).
    pub area_samples: u32,
    /// Point lights that cast shadows (the first of the point-light array).
    pub shadowed_points: u32,
    /// Spot lights that cast shadows (the first of the spot-light array).
    pub shadowed_spots: u32,
    /// Directional lights that cast shadows (the first of the directional array).
    pub shadowed_directionals: u32,
    /// Sphere lights that cast (soft) shadows (the first of the sphere-light array).
    pub shadowed_spheres: u32,
    /// Rect lights that cast (soft) shadows (the first of the rect-light array).
    pub shadowed_rects: u32,
    /// Disc lights that cast (soft) shadows (the first of the disc-light array).
    pub shadowed_discs: u32,
    /// Any shadowed directional light with more than one cascade (the lookup then blends
    /// cascades, `shaders/fragments/cascades.wgsl`).
    pub cascades: bool,
    /// More point or spot lights than the uniform arrays hold: the light arrays are a
    /// read-only storage buffer (capacity `MAX_…_LIGHTS`) instead of a uniform one.
    pub storage_lights: bool,
    /// Point and spot lights are read from the clustered light lists of the view (the plan
    /// decides, where the per-object lists would evaluate many lights a pixel).
    pub clustered: bool,
    /// Storage lights read through each object's own list, not looped over whole: the plan's
    /// per-object baseline ([`crate::plan::PlanOptions::clusters`] off) where every object's
    /// list fits the slots of its uniform (a tiled floor, as an engine without clusters culls).
    pub object_lists: bool,
    /// The unspecialised baseline (a render option for `shade bench specialize`): one shader
    /// for every scene, light counts read at run time from uniforms, the specular lobe
    /// behind a run-time branch on the material — what a renderer without specialisation runs.
    pub runtime: bool,
}

/// How a draw treats alpha: its pipeline's blend state and whether fragments may be discarded.
#[derive(Clone, Copy, Debug, Default, Hash, PartialEq, Eq)]
pub enum Alpha {
    /// Alpha ignored.
    #[default]
    Opaque,
    /// Fragments below the cutoff discarded.
    Mask,
    /// Blended over the frame, no depth writes.
    Blend,
}

/// What one object's draw needs beyond the scene's [`FeatureSet`]: each variant is its
/// own generated shader and pipeline, so an untextured object samples nothing even in
/// a scene where others are textured.
#[derive(Clone, Copy, Debug, Default, Hash, PartialEq, Eq)]
pub struct Variant {
    /// Lit per vertex (Gouraud) rather than per pixel.
    pub gouraud: bool,
    /// Samples a base colour texture.
    pub base_texture: bool,
    /// Samples an emissive texture.
    pub emissive_texture: bool,
    /// Reads vertex colours.
    pub vertex_colors: bool,
    /// Alpha treatment.
    pub alpha: Alpha,
    /// Back faces culled (single-sided material).
    pub cull_back: bool,
    /// A ray-cast sphere drawn over its proxy cube (`shading = "raycast"`).
    pub raycast: bool,
    /// Point and spot lights read from the whole uniform arrays instead of the object's list
    /// (the plan decides: [`super::lights::reads_arrays`]; [`Variant::of`] leaves it off).
    pub light_arrays: bool,
}

impl Variant {
    /// The variant `object` of `scene` is drawn with.
    pub fn of(scene: &Scene, object: &Object) -> Self {
        let m = &scene.materials[object.material];
        Self {
            gouraud: object.shading == Shading::Gouraud,
            base_texture: m.maps.base_color.is_some(),
            emissive_texture: m.maps.emissive.is_some(),
            vertex_colors: matches!(&object.shape, Shape::Mesh { mesh, .. } if !mesh.colors.is_empty()),
            alpha: match m.alpha {
                AlphaMode::Opaque => Alpha::Opaque,
                AlphaMode::Mask { .. } => Alpha::Mask,
                AlphaMode::Blend => Alpha::Blend,
            },
            cull_back: !m.double_sided,
            raycast: object.shading == Shading::Raycast,
            light_arrays: false,
        }
    }

    /// Per-vertex lighting, nothing else.
    pub fn gouraud() -> Self {
        Self { gouraud: true, ..Self::default() }
    }

    /// Whether the draw binds textures (group 2).
    pub fn textured(&self) -> bool {
        self.base_texture || self.emissive_texture
    }
}

impl FeatureSet {
    /// The features `scene` calls for.
    pub fn of(scene: &Scene) -> Self {
        let variants: Vec<Variant> = scene.objects.iter().map(|o| Variant::of(scene, o)).collect();
        Self::from_parts(scene, &scene.light_set(), &variants)
    }

    /// The features of `scene` with its light set and its objects' variants already known.
    pub fn from_parts(scene: &Scene, set: &LightSet, variants: &[Variant]) -> Self {
        let used = || scene.objects.iter().map(|o| &scene.materials[o.material].material);
        let variants = || variants.iter();
        Self {
            point_lights: set.points.len() as u32,
            point_ranges: set.has_ranged_points(),
            spot_lights: set.spots.len() as u32,
            directional_lights: set.directionals.len() as u32,
            rect_lights: set.rects.len() as u32,
            sphere_lights: set.spheres.len() as u32,
            disc_lights: set.discs.len() as u32,
            ambient: set.ambient != DVec3::ZERO,
            specular: used().any(|m| m.specular != DVec3::ZERO),
            emission: used().any(|m| m.emissive != DVec3::ZERO),
            blinn: scene.blinn(),
            gouraud: scene.objects.iter().any(|o| o.shading == Shading::Gouraud),
            flat: scene.objects.iter().any(|o| o.shading == Shading::Flat),
            textures: variants().any(|v| v.textured()),
            vertex_colors: variants().any(|v| v.vertex_colors),
            alpha_mask: variants().any(|v| v.alpha == Alpha::Mask),
            alpha_blend: variants().any(|v| v.alpha == Alpha::Blend),
            msaa: scene.output.msaa,
            half: false,
            area_samples: 0,
            shadowed_points: set.shadowed_points as u32,
            shadowed_spots: set.shadowed_spots as u32,
            shadowed_directionals: set.shadowed_directionals as u32,
            shadowed_spheres: set.shadowed_spheres as u32,
            shadowed_rects: set.shadowed_rects as u32,
            shadowed_discs: set.shadowed_discs as u32,
            cascades: scene.lights.iter().any(|l| l.shadow_views() > 1 && matches!(l, Light::Directional { .. })),
            storage_lights: set.needs_storage(),
            clustered: false,
            object_lists: false,
            runtime: false,
        }
    }

    /// The point and spot capacities of the light arrays: the uniform ones, or the storage
    /// ones for this many lights ([`storage_capacity`]).
    pub fn light_capacity(&self) -> (u32, u32) {
        if self.storage_lights {
            (
                storage_capacity(self.point_lights, STORAGE_POINT_LIGHTS),
                storage_capacity(self.spot_lights, STORAGE_SPOT_LIGHTS),
            )
        } else {
            (UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS)
        }
    }

    /// Whether point and spot lights not read through clusters are looped over the whole storage
    /// arrays: storage lights without per-object lists ([`FeatureSet::object_lists`]).
    pub fn unlisted_storage(&self) -> bool {
        self.storage_lights && !self.object_lists
    }

    /// Whether the scene has area lights (rect, sphere or disc: the frame binds them and the LTC table).
    pub fn area_lights(&self) -> bool {
        self.rect_lights + self.sphere_lights + self.disc_lights > 0
    }

    /// Whether any light casts shadows (the frame then has shadow passes and maps).
    pub fn shadows(&self) -> bool {
        self.shadowed_points
            + self.shadowed_spots
            + self.shadowed_directionals
            + self.shadowed_spheres
            + self.shadowed_rects
            + self.shadowed_discs
            > 0
    }

    /// The unspecialised renderer's shader: every light kind and term present, each loop
    /// bounded by the count the frame uploads (per-object lists for point and spot lights,
    /// `camera.directionals`), the lobe behind a run-time test of the material's specular.
    pub fn unspecialised(&self) -> Self {
        let (points, spots) = self.light_capacity();
        Self {
            point_lights: points,
            point_ranges: true,
            spot_lights: spots,
            directional_lights: MAX_DIRECTIONAL_LIGHTS,
            ambient: true,
            specular: true,
            emission: true,
            runtime: true,
            ..*self
        }
    }

    /// Every feature on and every light array looped to its capacity, empty slots
    /// included: an upper bound, not a renderer anyone runs (`unspecialised` is that).
    pub fn everything(&self) -> Self {
        let (points, spots) = self.light_capacity();
        Self {
            point_lights: points,
            point_ranges: true,
            spot_lights: spots,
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
            "point lights {}, spot lights {}, directional lights {}, rect lights {}, sphere lights {}, disc lights {}, ambient {}, specular {} ({}), emission {}, \
             shading {}{}per-pixel, textures {}, vertex colours {}, alpha {}, shadows {}, MSAA {}x, \
             {} light arrays, {} light lists",
            self.point_lights,
            self.spot_lights,
            self.directional_lights,
            self.rect_lights,
            self.sphere_lights,
            self.disc_lights,
            on(self.ambient),
            on(self.specular),
            if self.blinn { "Blinn-Phong" } else { "Phong" },
            on(self.emission),
            if self.flat { "flat, " } else { "" },
            if self.gouraud { "Gouraud, " } else { "" },
            on(self.textures),
            on(self.vertex_colors),
            match (self.alpha_mask, self.alpha_blend) {
                (false, false) => "opaque",
                (true, false) => "mask",
                (false, true) => "blend",
                (true, true) => "mask and blend",
            },
            if self.shadows() {
                let area = |n: u32, kind: &str| if n == 0 { String::new() } else { format!(", {n} {kind}") };
                let spheres = area(self.shadowed_spheres, "sphere")
                    + &area(self.shadowed_rects, "rect")
                    + &area(self.shadowed_discs, "disc");
                format!(
                    "{} point, {} spot, {} directional{spheres}",
                    self.shadowed_points, self.shadowed_spots, self.shadowed_directionals
                )
            } else {
                "none".into()
            },
            self.msaa,
            if self.storage_lights { "storage" } else { "uniform" },
            if self.clustered { "clustered" } else { "per-object" }
        )?;
        if self.area_samples > 0 {
            write!(f, ", rect lights by Monte Carlo ({} samples)", self.area_samples)?;
        }
        Ok(())
    }
}
