//! The frame plan: what a frame draws, decided once from the scene and the render
//! options, and read by both backends — the GPU records its passes from it, the CPU
//! rasteriser rasterises from it, and neither decides anything of its own.
//!
//! A plan holds the feature set the shaders are specialised for and each object's
//! variant, the light set and each object's light list, the draw order, the shadow views
//! and which objects cast into them (with their coverage rule); the multisample positions
//! and meshes as drawn come from [`samples`] and [`objects`].

pub mod features;
pub mod lights;
pub mod objects;
pub mod samples;
pub mod shadows;

pub use features::{Alpha, FeatureSet, Variant};
pub use lights::{LightList, bounding_sphere};
pub use objects::{Coverage, casts_shadows, draw_order, object_mesh, shadow_caster};
pub use samples::{MSAA4_POSITIONS, sample_positions};
pub use shadows::ShadowViews;

use crate::geometry::CpuMesh;
use crate::lighting::constants::{MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS};
use crate::lighting::f64::LightSet;
use crate::scene::Scene;

/// The choices that change what a frame draws (a subset of the GPU's render options).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanOptions {
    /// Each object evaluates only the lights that can reach it (default on).
    pub cull_lights: bool,
    /// The capacity loop: every light slot, empty ones included, every feature on.
    pub everything: bool,
    /// The unspecialised shader: run-time counts and branches.
    pub unspecialised: bool,
    /// Reflectance in f16.
    pub half: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self { cull_lights: true, everything: false, unspecialised: false, half: false }
    }
}

/// One object's part of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectPlan {
    /// The pipeline variant it is drawn with.
    pub variant: Variant,
    /// The point and spot lights it evaluates.
    pub lights: LightList,
}

/// Everything one frame draws.
#[derive(Clone, Debug)]
pub struct FramePlan {
    /// The feature set the shaders are specialised for (with the options applied).
    pub features: FeatureSet,
    /// The scene's lights in evaluation order (shadowed ones first within each kind).
    pub lights: LightSet,
    /// Per object, in scene order.
    pub objects: Vec<ObjectPlan>,
    /// The order of the draws: opaque and masked objects, then blended ones back to front.
    pub order: Vec<usize>,
    /// The shadow views (none without shadowed lights).
    pub shadows: ShadowViews,
    /// The objects that cast into the shadow maps, with how they cover them (none without
    /// shadowed lights).
    pub casters: Vec<(usize, Coverage)>,
}

impl FramePlan {
    /// The plan of `scene` drawn with `options`; `meshes` are its objects' meshes as drawn
    /// ([`object_mesh`]), which bound the light lists, the shadow views and the blend order.
    pub fn new(scene: &Scene, options: &PlanOptions, meshes: &[&CpuMesh]) -> Self {
        let lights = scene.light_set();
        let variants: Vec<Variant> = scene.objects.iter().map(|o| Variant::of(scene, o)).collect();
        let specialised = FeatureSet { half: options.half, ..FeatureSet::from_parts(scene, &lights, &variants) };
        let features = if options.everything {
            specialised.everything()
        } else if options.unspecialised {
            specialised.unspecialised()
        } else {
            specialised
        };
        let list = |i: usize| {
            let o = &scene.objects[i];
            if options.everything {
                // The capacity loop's view: every slot of the arrays.
                LightList::new(&lights, (0..MAX_POINT_LIGHTS).collect(), (0..MAX_SPOT_LIGHTS).collect())
            } else if options.cull_lights {
                let (centre, radius) = bounding_sphere(meshes[i], o.transform.matrix());
                LightList::reaching(&lights, centre, radius)
            } else {
                LightList::all(&lights)
            }
        };
        let objects = variants.into_iter().enumerate().map(|(i, variant)| ObjectPlan { variant, lights: list(i) });
        let objects: Vec<ObjectPlan> = objects.collect();
        let (shadows, casters) = if features.shadows() {
            let casting = (0..scene.objects.len()).filter(|&i| casts_shadows(scene, i));
            (ShadowViews::of(scene, meshes), casting.map(|i| (i, Coverage::of(&objects[i].variant))).collect())
        } else {
            (ShadowViews::default(), Vec::new())
        };
        Self { features, lights, objects, order: draw_order(scene, meshes), shadows, casters }
    }
}
