//! Light culling: which point and spot lights can reach which object.
//!
//! A light with a `range` is evaluated for an object only if its range can touch the object's
//! bounding sphere and, for spot lights, its cone can (the smooth window is exactly 0 beyond
//! the range: culling changes no pixel). A light without one reaches everywhere, unless an
//! error bound (`[output] light_error`, see [`super::reach`]) lets the object drop the
//! weakest of them. The lists keep scene order.

use super::FeatureSet;
use crate::geometry::CpuMesh;
use crate::lighting::f64::{LightSet, SpotLight};
use glam::{DMat4, DVec3};

/// The lights one object evaluates, as indices into the scene's light set, in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LightList {
    /// Indices into [`LightSet::points`].
    pub points: Vec<u32>,
    /// Indices into [`LightSet::spots`].
    pub spots: Vec<u32>,
    /// How many of `points`, from the first, cast shadows.
    pub shadowed_points: u32,
    /// How many of `spots`, from the first, cast shadows.
    pub shadowed_spots: u32,
}

impl LightList {
    /// Every light of `set` (no culling).
    pub fn all(set: &LightSet) -> Self {
        Self::new(set, (0..set.points.len() as u32).collect(), (0..set.spots.len() as u32).collect())
    }

    /// The lights of `set` that can reach the sphere `(centre, radius)`: by their range, and
    /// for those without one, all but those the error bound lets the sphere drop.
    pub fn reaching(set: &LightSet, reach: &LightReach, centre: DVec3, radius: f64) -> Self {
        let kept = reach.bound.map(|b| {
            let distance = |p: DVec3| (p.distance(centre) - radius * (1.0 + MARGIN)).max(0.0);
            b.keep(set, distance, |i| cone_meets(&set.spots[i], centre, radius * (1.0 + MARGIN)))
        });
        let point = |i: usize| kept.as_ref().is_none_or(|k| k.points[i]);
        let spot = |i: usize| kept.as_ref().is_none_or(|k| k.spots[i]);
        let points = (0..set.points.len())
            .filter(|&i| point(i) && within_reach(set.points[i].position, reach.points[i], centre, radius));
        let spots = (0..set.spots.len())
            .filter(|&i| spot(i) && spot_reaches_sphere(&set.spots[i], reach.spots[i], centre, radius));
        Self::new(set, points.map(|i| i as u32).collect(), spots.map(|i| i as u32).collect())
    }

    /// A list of the given indices (ascending) into `set`, counting the shadowed ones:
    /// they come first, since shadowed lights have the lowest indices.
    pub fn new(set: &LightSet, points: Vec<u32>, spots: Vec<u32>) -> Self {
        let shadowed_points = points.iter().filter(|&&i| (i as usize) < set.shadowed_points).count() as u32;
        let shadowed_spots = spots.iter().filter(|&&i| (i as usize) < set.shadowed_spots).count() as u32;
        Self { points, spots, shadowed_points, shadowed_spots }
    }

    /// Whether this list, of the sphere `(centre, radius)`, leaves out only lights that add
    /// exact zeros there: it equals the list culled by range and cone alone (beyond its range
    /// a light's window is 0, outside its cone a spot's factor is 0), with no light dropped by
    /// an error bound, and every light's radiance finite in f32 (`∞ · 0` would be NaN). The
    /// whole arrays then sum the same terms in the same order, plus zeros: the same bits.
    pub fn drops_only_zeros(&self, set: &LightSet, centre: DVec3, radius: f64) -> bool {
        let finite = |r: DVec3| r.max_element() < f32::MAX as f64;
        let radiances = set.points.iter().map(|l| l.radiance).chain(set.spots.iter().map(|l| l.radiance));
        radiances.into_iter().all(finite) && *self == Self::reaching(set, &LightReach::ranges(set), centre, radius)
    }

    /// Whether the list fits an object's uniform slots (`UNIFORM_POINT_LIGHTS` point and
    /// `UNIFORM_SPOT_LIGHTS` spot indices): what per-object lists over storage lights need.
    pub fn fits_object_slots(&self) -> bool {
        use crate::lighting::constants::{UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS};
        self.points.len() <= UNIFORM_POINT_LIGHTS as usize && self.spots.len() <= UNIFORM_SPOT_LIGHTS as usize
    }

    /// The subset of `set` in this list, in order (what the CPU reference evaluates).
    pub fn select(&self, set: &LightSet) -> LightSet {
        LightSet {
            ambient: set.ambient,
            points: self.points.iter().map(|&i| set.points[i as usize]).collect(),
            spots: self.spots.iter().map(|&i| set.spots[i as usize]).collect(),
            directionals: set.directionals.clone(),
            rects: set.rects.clone(),
            spheres: set.spheres.clone(),
            discs: set.discs.clone(),
            shadowed_discs: set.shadowed_discs,
            shadowed_points: self.shadowed_points as usize,
            shadowed_spots: self.shadowed_spots as usize,
            shadowed_directionals: set.shadowed_directionals,
            shadowed_spheres: set.shadowed_spheres,
            shadowed_rects: set.shadowed_rects,
        }
    }
}

/// Whether an object, `(gouraud, raycast)`, in a frame of `features` reads its point and spot
/// lights from the whole uniform arrays instead of its own list, given whether that list drops
/// only exact zeros (`exact`, [`LightList::drops_only_zeros`]): where it is Gouraud or ray-cast,
/// would loop over a per-object list (uniform arrays; a ray-cast object not on clustered
/// lists) and the list is exact. On lavapipe such an object pays about a millisecond per list
/// its shader loops over, however few lights it holds (`shade bench budget --calibrate`), and
/// nothing measurable for the lights it skips; the image is the same bits.
pub fn reads_arrays(features: &FeatureSet, (gouraud, raycast): (bool, bool), exact: bool) -> bool {
    let listed = features.point_ranges && features.point_lights > 0 || features.spot_lights > 0;
    let per_object = (gouraud || !features.clustered) && !features.storage_lights;
    (gouraud || raycast) && listed && per_object && exact
}

/// How far each light of a set can matter, per light (world units; infinite: everywhere),
/// and the error bound that may drop lights without a range.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightReach {
    /// Per point light: its range, or ∞.
    pub points: Vec<f64>,
    /// Per spot light: its range, or ∞.
    pub spots: Vec<f64>,
    /// The bound that lets regions drop the weakest lights without a range (`None`: exact).
    pub bound: Option<super::reach::ErrorBound>,
}

impl LightReach {
    /// Each light's range, unlimited where it has none.
    pub fn ranges(set: &LightSet) -> Self {
        let reach = |range: f64| if range > 0.0 { range } else { f64::INFINITY };
        Self {
            points: set.points.iter().map(|l| reach(l.range)).collect(),
            spots: set.spots.iter().map(|l| reach(l.range)).collect(),
            bound: None,
        }
    }

    /// Each light's range, and the error bound `error_steps` (`E`, [`super::reach`]) for those
    /// without one where `E > 0`.
    pub fn bounded(scene: &crate::scene::Scene, set: &LightSet, error_steps: f64) -> Self {
        let bound = super::reach::ErrorBound::of(scene, error_steps).filter(|_| set.has_unranged());
        Self { bound, ..Self::ranges(set) }
    }

    /// Whether culling can drop some light somewhere: one has a range, or an error bound
    /// applies to those without.
    pub fn can_cull(&self) -> bool {
        self.bound.is_some() || self.points.iter().chain(&self.spots).any(|r| r.is_finite())
    }
}

/// Relative margin on distances and angles, so f32 rounding on the GPU never puts
/// a shaded point outside the bounds used here.
const MARGIN: f64 = 1e-4;

fn within_reach(position: DVec3, reach: f64, centre: DVec3, radius: f64) -> bool {
    !reach.is_finite() || (position - centre).length() - radius * (1.0 + MARGIN) < reach * (1.0 + MARGIN)
}

/// Sphere against a spot light: within its reach, and the angle from the axis to the
/// centre, less the sphere's angular radius, within the cutoff.
pub fn spot_reaches_sphere(light: &SpotLight, reach: f64, centre: DVec3, radius: f64) -> bool {
    if !within_reach(light.position, reach, centre, radius) {
        return false;
    }
    let to_centre = centre - light.position;
    let d = to_centre.length();
    let r = radius * (1.0 + MARGIN);
    if d <= r {
        return true;
    }
    let angle_to_centre = (to_centre / d).dot(light.axis).clamp(-1.0, 1.0).acos();
    let cutoff = light.cos_cutoff.clamp(-1.0, 1.0).acos();
    angle_to_centre - (r / d).asin() <= cutoff * (1.0 + MARGIN) + MARGIN
}

/// Whether `light`'s cone can meet the sphere `(centre, radius)` (its reach unlimited).
pub fn cone_meets(light: &SpotLight, centre: DVec3, radius: f64) -> bool {
    spot_reaches_sphere(light, f64::INFINITY, centre, radius)
}

/// World-space bounding sphere of a mesh under `model`: the centre of the bounding box
/// and the largest distance from it to a vertex (a mesh without vertices: a NaN centre and
/// radius 0, which reaches no light and bounds nothing).
pub fn bounding_sphere(mesh: &CpuMesh, model: DMat4) -> (DVec3, f64) {
    crate::counters::bump(crate::counters::Counter::Bounds);
    let world: Vec<DVec3> = mesh.positions.iter().map(|p| model.transform_point3(p.as_dvec3())).collect();
    let (lo, hi) = world.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let centre = (lo + hi) * 0.5;
    let radius = world.iter().map(|p| (*p - centre).length()).fold(0.0, f64::max);
    (centre, radius)
}
