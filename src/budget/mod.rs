//! Rendering to an error budget: `[output] max_error = E` (or `--max-error E`) and shade
//! picks, per object and light, the cheapest settings whose predicted error meets it.
//!
//! **The promise.** `E` is in 8-bit steps of the final image (exposure 0, no tone map): the
//! 99th percentile, over the covered interior pixels (fully covered, more than one pixel from
//! a silhouette or an occlusion edge), of the largest channel's difference from the analytic
//! ray-caster, before rounding to 8 bits ([`crate::compare::budget_error`]). An unquantised
//! difference under `E` puts the 8-bit codes at most `⌊E⌋ + 1` apart.
//!
//! **How `E` is split.** Errors at one pixel come from its object's shading, the lights
//! culled away and the precision: a pixel shows one object, so each object gets the whole
//! shading share. With more than [`crate::plan::CLUSTER_MIN_LIST`] point or spot lights without a
//! range (fewer: a pixel evaluates them all faster than lists would save), culling gets `E/4` (through
//! [`crate::plan::reach`]'s bound) and shading `3E/4`; otherwise shading gets all of `E`. f16 takes
//! its floor ([`model::HALF_FLOOR_STEPS`]) out of the shading share, and only where the cost
//! model says it is faster and at most half the share is spent on it.
//!
//! **Per object**: spheres may be ray-cast or tessellated with 8 … 1024 segments, flat,
//! Gouraud or per-pixel; tori tessellated likewise; planes and cubes are drawn per pixel
//! (their normals are exact); meshes from files keep their tessellation and shading. The
//! cheapest candidate ([`cost::CostModel`]) whose prediction ([`model::Samples::predicted`]) meets the
//! share wins; an object with no interior pixel (under 2 px in radius) takes the cheapest, one
//! out of view (no coverage sample on an object 8 px or more in radius) the cheapest mesh; where
//! no candidate meets the share the most accurate is taken and a note says so.
//!
//! **Per shadowed light**: the shadow map's texel, at every point of the frame where its shadow
//! can have an edge (sampled), is at most that point's pixel footprint, whatever E
//! ([`shadow_choices`]; resolution the next power of two, 256 … 4096), with a single bilinear
//! comparison (PCF radius 0: the ray-caster's shadows are hard). **MSAA** is 1: the samples of a covered pixel share its shading, so
//! MSAA changes only the silhouettes the promise leaves out.

pub mod cost;
pub mod model;
mod shadows;

pub use cost::CostModel;
pub use model::{Exposure, Facets, Sample, Samples, Surface, Torus};
pub use shadows::{SHADOW_SAMPLE_STEP, receives_shadow_edge, shadow_choices};

use crate::lighting::f64::LightSet;
pub use crate::plan::Capabilities;
use crate::plan::{LightList, LightReach};
use crate::scene::{Object, Scene, Shading, Shape};
use glam::DVec3;

/// The largest shadow map the planner picks (8192² depth maps cost more than any edge gains).
pub const MAX_BUDGET_SHADOW: u32 = 4096;

/// The tessellations a tessellated shape may be given (rings: half of them).
pub const SEGMENTS: [u32; 15] = [8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024];

/// One configuration of one object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Shading frequency.
    pub shading: Shading,
    /// Segments around (rings: half); 0 where there is no tessellation to choose.
    pub segments: u32,
}

/// What the planner chose for one object.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectChoice {
    /// Index in the scene's objects.
    pub index: usize,
    /// The shape's kind (`sphere`, `torus`, …).
    pub kind: &'static str,
    /// Projected radius in pixels (∞: the camera is inside its bounds).
    pub radius_px: f64,
    /// The configuration chosen.
    pub config: Config,
    /// Its predicted error in steps (`None`: not modelled — a mesh from a file).
    pub predicted: Option<f64>,
    /// Its predicted cost in GPU milliseconds.
    pub cost_ms: f64,
    /// Why it is not simply the cheapest that meets the share, where that is so.
    pub note: Option<String>,
}

/// What the planner chose for one shadowed light.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowChoice {
    /// Index in the scene's lights.
    pub light: usize,
    /// Shadow-map side in texels.
    pub resolution: u32,
    /// A texel's largest footprint at a sampled point the light reaches, in that point's pixels.
    pub texel_px: f64,
}

/// A scene planned to an error budget: what was chosen ([`Budget::apply`] draws it).
#[derive(Clone, Debug)]
pub struct Budget {
    /// `E`, steps.
    pub max_error: f64,
    /// Reflectance in f16.
    pub half: bool,
    /// The share of `E` each object's shading may spend.
    pub shading_share: f64,
    /// The share of `E` light culling may spend (the scene's `light_error`).
    pub light_share: f64,
    /// Per object, in scene order.
    pub objects: Vec<ObjectChoice>,
    /// Per shadowed light.
    pub shadows: Vec<ShadowChoice>,
    /// Notes: what could not be met, what the promise does not cover in this scene.
    pub notes: Vec<String>,
}

/// Plans `scene`, whose light set is `set` ([`Scene::light_set`]), to its `output.max_error`;
/// `None` where it has none (the scene is then drawn exactly as written). The caller applies
/// the plan ([`Budget::apply`]): [`crate::prepare`] does, once per frame.
pub fn plan(scene: &Scene, set: &LightSet, cost: &CostModel, caps: Capabilities) -> Option<Budget> {
    let e = scene.output.max_error;
    (e > 0.0).then(|| plan_to(scene, set, e, cost, caps))
}

/// Plans `scene` (light set `set`) to the budget `e` steps.
pub fn plan_to(scene: &Scene, set: &LightSet, e: f64, cost: &CostModel, caps: Capabilities) -> Budget {
    let ranges = set.points.iter().map(|p| p.range).chain(set.spots.iter().map(|s| s.range));
    let unranged = ranges.filter(|&r| r <= 0.0).count();
    // Culling pays where a pixel would otherwise evaluate many lights.
    let light_share = if unranged > crate::plan::CLUSTER_MIN_LIST { e / 4.0 } else { 0.0 };
    let mut shading_share = e - light_share;
    let half = caps.half && cost.half_factor < 1.0 && model::HALF_FLOOR_STEPS <= shading_share / 2.0;
    if half {
        shading_share -= model::HALF_FLOOR_STEPS;
    }
    let reach = LightReach::bounded(scene, set, light_share);
    let mut notes = Vec::new();
    let coverage = coverage(scene);
    let spares = spare_shares(scene, &coverage);
    let variants: Vec<crate::plan::Variant> =
        scene.objects.iter().map(|o| crate::plan::Variant::of(scene, o)).collect();
    let features = crate::plan::FeatureSet::from_parts(scene, set, &variants);
    let objects: Vec<ObjectChoice> = (0..scene.objects.len())
        .map(|i| {
            let share = Share { error: shading_share, spare: spares[i], coverage: coverage.shares[i] };
            choose(scene, i, (set, &reach, &features), share, cost, half, &mut notes)
        })
        .collect();
    let shadows = shadow_choices(scene);
    if scene.materials.iter().any(|m| m.maps.base_color.is_some() || m.maps.emissive.is_some()) {
        notes.push("textures: the promise covers the lighting; the ray-caster draws surfaces untextured".into());
    }
    if scene.output.exposure != 0.0 || scene.output.tone_map != crate::output::ToneMap::None {
        notes.push("exposure and tone map: the budget is in steps of the linear frame's sRGB encoding".into());
    }
    Budget { max_error: e, half, shading_share, light_share, objects, shadows, notes }
}

/// The share of the frame's covered pixels the curved objects' predictions may leave out
/// together (their highlights' cores, terminators, discontinuities): see [`model::DEFAULT_SPARE`].
pub const CURVED_SPARE: f64 = 0.008;

/// Each object's spare ([`Exposure::spare`]): the curved objects (spheres, tori) split
/// [`CURVED_SPARE`] of the frame evenly, so an object covering `s` of the frame may leave out
/// `CURVED_SPARE / (n s)` of its own pixels (at most 30 %; `s` counted one coarse sample
/// larger than measured, for the estimate's granularity): an object that is a small part of
/// the frame can leave out more of itself. Others keep [`model::DEFAULT_SPARE`] (unused:
/// their error is not modelled by bands).
pub fn spare_shares(scene: &Scene, coverage: &Coverage) -> Vec<f64> {
    let curved = |o: &Object| matches!(o.shape, Shape::Sphere { .. } | Shape::Torus { .. });
    let n = scene.objects.iter().filter(|o| curved(o)).count().max(1) as f64;
    let own = |s: f64| (CURVED_SPARE / (n * (s + coverage.sample))).clamp(0.0, 0.3);
    scene
        .objects
        .iter()
        .zip(&coverage.shares)
        .map(|(o, &s)| if curved(o) { own(s) } else { model::DEFAULT_SPARE })
        .collect()
}

/// Each object's share of the frame's covered pixels, occlusion included: the ray-caster's
/// object through the centres of a grid of a quarter of the frame's resolution.
pub fn coverage(scene: &Scene) -> Coverage {
    let mut coarse = scene.clone();
    coarse.output.width = scene.output.width.div_ceil(4);
    coarse.output.height = scene.output.height.div_ceil(4);
    let ids = crate::reference::raycast::object_ids(&coarse);
    let n = scene.objects.len();
    let mut counts = vec![0usize; n];
    for &id in ids.iter().filter(|&&id| (id as usize) < n) {
        counts[id as usize] += 1;
    }
    let covered = counts.iter().sum::<usize>().max(1) as f64;
    Coverage { shares: counts.iter().map(|&c| c as f64 / covered).collect(), sample: 1.0 / covered }
}

/// Each object's share of the frame's covered pixels ([`coverage`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Per object, in scene order (they sum to 1 where anything is covered).
    pub shares: Vec<f64>,
    /// The share one sample of the estimate stands for.
    pub sample: f64,
}

impl Budget {
    /// Draws `scene` as planned: each object's configuration, each shadowed light's map (PCF
    /// radius 0), MSAA 1 and the light culling's share; its `max_error` becomes 0, since the
    /// scene is now drawn exactly as written.
    pub fn apply(&self, scene: &mut Scene) {
        scene.output.light_error = self.light_share;
        scene.output.msaa = 1;
        scene.output.max_error = 0.0;
        for c in &self.objects {
            configure(&mut scene.objects[c.index], c.config);
        }
        for s in &self.shadows {
            if let Some(shadow) = scene.lights[s.light].shadow_mut() {
                shadow.resolution = s.resolution;
                shadow.softness = 0;
            }
        }
    }
}

fn configure(object: &mut Object, config: Config) {
    object.shading = config.shading;
    let n = config.segments;
    match &mut object.shape {
        Shape::Sphere { segments, rings, .. } | Shape::Torus { segments, rings, .. } if n > 0 => {
            (*segments, *rings) = (n, (n / 2).max(2));
        }
        _ => {}
    }
}

/// The object's bounding sphere in world space, from its shape (not its mesh).
pub fn bounds(object: &Object) -> (DVec3, f64) {
    let local = match &object.shape {
        Shape::Sphere { radius, .. } => (DVec3::ZERO, *radius),
        Shape::Torus { major, minor, .. } => (DVec3::ZERO, major + minor),
        Shape::Plane { size } => (DVec3::ZERO, size * std::f64::consts::FRAC_1_SQRT_2),
        Shape::Cube { size } => (DVec3::ZERO, size * 3f64.sqrt() / 2.0),
        Shape::Mesh { mesh, .. } => crate::plan::bounding_sphere(mesh, glam::DMat4::IDENTITY),
    };
    let m = object.transform.matrix();
    let scale = m.x_axis.truncate().length().max(m.y_axis.truncate().length()).max(m.z_axis.truncate().length());
    (m.transform_point3(local.0), local.1 * scale)
}

/// The projected radius in pixels of the sphere `(centre, radius)`: `f tan(asin(r/d))`, with
/// `f` the focal length in pixels; ∞ with the eye inside it.
pub fn projected_radius(scene: &Scene, (centre, radius): (DVec3, f64)) -> f64 {
    let d = centre.distance(scene.camera.eye);
    if d <= radius {
        return f64::INFINITY;
    }
    let f = scene.output.height as f64 / 2.0 / (scene.camera.fov_y_deg.to_radians() / 2.0).tan();
    f * radius / (d * d - radius * radius).sqrt()
}

/// What `object` is lit by ([`Exposure`]): the lights of `set` (those reaching it), the eye,
/// its bounds, and the largest hard cone edge across it (a spot's `cos^e(cutoff)` step at the
/// bounds' nearest point, `L/d²`, where the cone's edge crosses the bounds).
pub fn exposure(scene: &Scene, object: &Object, set: LightSet) -> Exposure {
    let material = scene.materials[object.material].material;
    let (centre, radius) = bounds(object);
    // The bounds seen from a spot: `None` with the spot inside them, else whether the cone's
    // edge crosses them: |φ_centre − cutoff| ≤ asin(r/d).
    let crosses = |l: &crate::lighting::f64::SpotLight| {
        let d = centre.distance(l.position);
        let phi = l.axis.dot((centre - l.position) / d.max(1e-12)).clamp(-1.0, 1.0).acos();
        d <= radius || (phi - l.cos_cutoff.clamp(-1.0, 1.0).acos()).abs() <= (radius / d).min(1.0).asin()
    };
    let hard = set.spots.iter().filter(|l| l.cos_inner <= l.cos_cutoff && crosses(l));
    let cone = hard.map(|l| {
        let near = (l.position.distance(centre) - radius).max(1e-3);
        let edge = l.radiance / (near * near) * l.cos_cutoff.max(0.0).powf(l.exponent);
        (edge * (material.diffuse + material.specular)).max_element()
    });
    Exposure {
        material,
        cone: cone.fold(0.0, f64::max),
        lights: set,
        eye: scene.camera.eye,
        bounds: (centre, radius),
        blinn: scene.blinn(),
        spare: model::DEFAULT_SPARE,
    }
}

/// The radius the models take for an object `radius_px` in radius: that, or with the eye inside
/// its bounds (∞) the frame's half-diagonal.
fn model_radius(scene: &Scene, radius_px: f64) -> f64 {
    let (w, h) = (scene.output.width as f64, scene.output.height as f64);
    if radius_px.is_infinite() { w.hypot(h) / 2.0 } else { radius_px }
}

/// The configurations the planner chooses object `index` of `scene` from (its candidate
/// space): [`SEGMENTS`] within the models' domain × flat, Gouraud, per-pixel for spheres and
/// tori, spheres ray-cast too (not with the eye inside their bounds: the proxy cannot draw
/// the sphere from within), not Gouraud where a shadow edge can fall on it
/// ([`receives_shadow_edge`]); one configuration for planes, cubes and meshes. An object whose
/// shading is the same at every point ([`uniformly_shaded`]) takes any tessellation whose
/// outline stays within [`OUTLINE_PX`] of the true one: no interior pixel can change.
pub fn object_candidates(scene: &Scene, index: usize) -> Vec<Config> {
    let object = &scene.objects[index];
    let radius_px = projected_radius(scene, bounds(object));
    let inside = radius_px.is_infinite();
    let domain = if uniformly_shaded(scene, object) { Domain::Outline } else { Domain::Models };
    let all = candidates(object, model_radius(scene, radius_px), domain);
    let edged = all.iter().any(|c| c.shading == Shading::Gouraud) && receives_shadow_edge(scene, index);
    let excluded = |c: &Config| (inside && c.shading == Shading::Raycast) || (edged && c.shading == Shading::Gouraud);
    all.into_iter().filter(|c| !excluded(c)).collect()
}

/// Whether `object`'s shading is `R_a L_a` + emission at every point, whatever its normal and
/// position: no light but ambient ones in the scene, or a material with no diffuse and no
/// specular reflectance; untextured (only spheres and tori have candidates: no vertex colours).
pub fn uniformly_shaded(scene: &Scene, object: &Object) -> bool {
    let named = &scene.materials[object.material];
    let m = &named.material;
    let unlit = scene.lights.iter().all(|l| matches!(l, crate::scene::Light::Ambient { .. }));
    let plain = named.maps.base_color.is_none() && named.maps.emissive.is_none();
    plain && (unlit || (m.diffuse == DVec3::ZERO && m.specular == DVec3::ZERO))
}

/// The largest sagitta, in pixels, of a uniformly shaded object's tessellation: its outline
/// then stays within the pixel next to the true silhouette, which the promise leaves out.
pub const OUTLINE_PX: f64 = 1.0;

/// Which tessellations an object may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Domain {
    /// Those the error models describe ([`model::Facets::modelled`]).
    Models,
    /// Those whose outline stays within [`OUTLINE_PX`] (uniform shading: no model needed).
    Outline,
}

/// The shadow-map sides the planner chooses from (powers of two, 256 … [`MAX_BUDGET_SHADOW`]).
pub const SHADOW_SIDES: [u32; 5] = [256, 512, 1024, 2048, MAX_BUDGET_SHADOW];

/// The configurations an object may take.
fn candidates(object: &Object, radius_px: f64, domain: Domain) -> Vec<Config> {
    let tessellated = |shadings: &[Shading]| {
        // Within the domain; where none is (a surface filling the view), the finest.
        let finest = SEGMENTS[SEGMENTS.len() - 1];
        let within = |f: model::Facets| match domain {
            Domain::Models => f.modelled(),
            Domain::Outline => f.sagitta_px <= OUTLINE_PX,
        };
        let modelled = |&&n: &&u32| n == finest || facets(object, n, radius_px).is_some_and(within);
        SEGMENTS
            .iter()
            .filter(modelled)
            .flat_map(|&segments| shadings.iter().map(move |&shading| Config { shading, segments }))
            .collect()
    };
    let mesh = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    match object.shape {
        Shape::Sphere { .. } => {
            let mut all: Vec<Config> = tessellated(&mesh);
            all.push(Config { shading: Shading::Raycast, segments: 0 });
            all
        }
        Shape::Torus { .. } => tessellated(&mesh),
        Shape::Plane { .. } | Shape::Cube { .. } => {
            let flat = object.shading == Shading::Flat;
            vec![Config { shading: if flat { Shading::Flat } else { Shading::Phong }, segments: 0 }]
        }
        Shape::Mesh { .. } => vec![Config { shading: object.shading, segments: 0 }],
    }
}

fn kind(shape: &Shape) -> &'static str {
    match shape {
        Shape::Sphere { .. } => "sphere",
        Shape::Torus { .. } => "torus",
        Shape::Plane { .. } => "plane",
        Shape::Cube { .. } => "cube",
        Shape::Mesh { .. } => "mesh",
    }
}

/// The facets of `object` tessellated with `segments` (rings half) drawn `R` pixels in radius
/// (`None`: not a sphere or torus).
pub fn facets(object: &Object, segments: u32, radius_px: f64) -> Option<model::Facets> {
    let n = (segments, (segments / 2).max(2));
    match object.shape {
        Shape::Sphere { .. } => Some(model::Facets::of(Surface::Sphere, n, radius_px, radius_px)),
        Shape::Torus { major, minor, .. } => {
            Some(model::Facets::of(Surface::Torus, n, radius_px, tube_px(major, minor, radius_px)))
        }
        _ => None,
    }
}

/// The pixels `object` can cover drawn `radius_px` pixels in radius (its bounding sphere's):
/// that disc, `π R²`, but for a torus with a hole the ring seen face-on, at most
/// `π (R_ring + r)² − π (R_ring − r)² = 4π R_ring r` in its ring's and tube's pixels — a thin
/// ring covers a small part of its disc (`thin_torus`: 7 %).
fn drawn_pixels(object: &Object, radius_px: f64) -> f64 {
    let disc = std::f64::consts::PI * radius_px * radius_px;
    match object.shape {
        Shape::Torus { major, minor, .. } if major > minor => {
            let ring = radius_px * major / (major + minor);
            (4.0 * std::f64::consts::PI * ring * tube_px(major, minor, radius_px)).min(disc)
        }
        _ => disc,
    }
}

/// A torus's tube radius in pixels where its outline is `radius_px` in radius.
fn tube_px(major: f64, minor: f64, radius_px: f64) -> f64 {
    radius_px * minor / (major + minor).max(1e-12)
}

/// The models' samples of `object` (a sphere or torus) drawn `radius_px` pixels in radius,
/// on a `grid`² grid: a torus on its own surface ([`model::Samples::torus`]), anything else as
/// its bounding sphere ([`model::Samples::new`]).
pub fn samples(object: &Object, exposure: Exposure, radius_px: f64, grid: usize) -> model::Samples {
    match object.shape {
        Shape::Torus { major, minor, .. } => {
            let torus = model::Torus { to_world: object.transform.matrix(), major, minor };
            model::Samples::torus(exposure, torus, tube_px(major, minor, radius_px), grid)
        }
        _ => model::Samples::new(exposure, radius_px, grid),
    }
}

/// The predicted error of `config` (`None`: not modelled).
fn predict(object: &Object, config: Config, samples: Option<&model::Samples>, radius_px: f64) -> Option<f64> {
    let surface = if matches!(object.shape, Shape::Torus { .. }) { Surface::Torus } else { Surface::Sphere };
    match (&object.shape, samples) {
        (Shape::Mesh { .. }, _) => None,
        (Shape::Sphere { .. } | Shape::Torus { .. }, Some(samples)) if config.shading != Shading::Raycast => {
            let facets = facets(object, config.segments, radius_px)?;
            Some(samples.predicted(surface, config.shading, facets))
        }
        _ => Some(model::FLOOR_STEPS),
    }
}

/// `(triangles, vertices)` of a configuration.
fn work(object: &Object, config: Config) -> (f64, f64) {
    let n = config.segments as f64;
    match &object.shape {
        Shape::Sphere { .. } if config.shading == Shading::Raycast => (12.0, 24.0),
        Shape::Sphere { .. } | Shape::Torus { .. } => (n * n, n * n / 2.0),
        Shape::Plane { .. } => (2.0, 4.0),
        Shape::Cube { .. } => (12.0, 24.0),
        Shape::Mesh { mesh, .. } => (mesh.triangle_count() as f64, mesh.positions.len() as f64),
    }
}

/// What one object may spend: the shading's share of `E`, the share of its pixels its
/// prediction may leave out ([`spare_shares`]) and its share of the frame ([`coverage`]).
#[derive(Clone, Copy, Debug)]
struct Share {
    error: f64,
    spare: f64,
    coverage: f64,
}

/// Lights above which an object's error is sampled on a coarser grid (the planner's time).
const MANY_LIGHTS: usize = 32;

#[allow(clippy::too_many_arguments)]
fn choose(
    scene: &Scene,
    index: usize,
    (set, reach, features): (&LightSet, &LightReach, &crate::plan::FeatureSet),
    share: Share,
    cost: &CostModel,
    half: bool,
    notes: &mut Vec<String>,
) -> ObjectChoice {
    let object = &scene.objects[index];
    let sphere = bounds(object);
    let radius_px = projected_radius(scene, sphere);
    let frame = scene.output.width as f64 * scene.output.height as f64;
    let pixels = drawn_pixels(object, radius_px).min(frame);
    let listed = LightList::reaching(set, reach, sphere.0, sphere.1);
    let count = listed.points.len() + listed.spots.len() + set.directionals.len();
    let lights = if half { count as f64 * cost.half_factor } else { count as f64 };
    let shadows = (listed.shadowed_points + listed.shadowed_spots) as usize + set.shadowed_directionals;
    // The light lists its shader loops over: spots, and point lights where any has a range;
    // none where the plan reads the whole arrays instead (Gouraud and ray-cast objects whose
    // list drops only exact zeros: `plan::lights::reads_arrays`).
    let lists = (!set.spots.is_empty() as u32 + set.has_ranged_points() as u32) as f64;
    let exact = listed.drops_only_zeros(set, sphere.0, sphere.1);
    let arrays =
        |s: Shading| crate::plan::lights::reads_arrays(features, (s == Shading::Gouraud, s == Shading::Raycast), exact);
    let model_px = model_radius(scene, radius_px);
    let mut priced: Vec<(Config, f64)> = object_candidates(scene, index)
        .into_iter()
        .map(|c| {
            let lists = if arrays(c.shading) { 0.0 } else { lists };
            (c, cost.object_ms(c.shading, work(object, c), pixels, (lights, lists, shadows as f64)))
        })
        .collect();
    priced.sort_by(|a, b| a.1.total_cmp(&b.1));
    let name = kind(&object.shape);
    // Hidden: no coverage sample on an object large enough to hold several.
    let hidden = share.coverage == 0.0 && radius_px >= 8.0;
    let curved = matches!(object.shape, Shape::Sphere { .. } | Shape::Torus { .. });
    let samples = (curved && radius_px >= 2.0 && !hidden).then(|| {
        let e = Exposure { spare: share.spare, ..exposure(scene, object, listed.select(set)) };
        samples(object, e, model_px, if count > MANY_LIGHTS { model::GRID / 2 } else { model::GRID })
    });
    let predict = |c: Config| predict(object, c, samples.as_ref(), model_px);
    let mut note = None;
    let found = if radius_px < 2.0 || hidden {
        note = Some(if hidden {
            "not in view: the cheapest settings".to_string()
        } else {
            format!("{radius_px:.1} px in radius: no interior pixel, the cheapest settings")
        });
        // Not in view: the cheapest mesh (an unseen ray-cast sphere's proxy still cost 1.2 ms on
        // lavapipe where a 16-segment mesh cost 0.3: `bench budget`'s random_1037).
        let mesh = priced.iter().find(|p| !hidden || p.0.shading != Shading::Raycast);
        mesh.or(priced.first()).map(|&(c, ms)| (c, predict(c), ms))
    } else {
        // The cheapest first: the first whose prediction meets the share.
        priced.iter().map(|&(c, ms)| (c, predict(c), ms)).find(|p| p.1.is_none_or(|err| err <= share.error))
    };
    let (config, predicted, cost_ms) = found
        .or_else(|| {
            let all: Vec<_> = priced.iter().map(|&(c, ms)| (c, predict(c), ms)).collect();
            let best = all.iter().filter_map(|p| p.1).fold(f64::INFINITY, f64::min);
            notes.push(format!(
                "object {index} ({name}): even its most accurate settings predict {best:.3} steps, over its share \
                 {:.3} of the budget: drawn with those, the budget may be missed",
                share.error
            ));
            note = Some("cannot meet its share: the most accurate settings".into());
            all.into_iter().find(|p| p.1 == Some(best))
        })
        .unwrap_or((Config { shading: object.shading, segments: 0 }, None, 0.0));
    if predicted.is_none() {
        notes.push(format!("object {index} (mesh): its tessellation is the file's; its error is not modelled"));
    }
    ObjectChoice { index, kind: name, radius_px, config, predicted, cost_ms, note }
}

impl Budget {
    /// The plan, a line each: the budget and its split, each object's choice, each
    /// shadowed light's map, then the notes.
    pub fn report(&self) -> Vec<String> {
        let precision = if self.half { "f16" } else { "f32" };
        let mut out = vec![format!(
            "budget: E = {} steps (p99 of the covered interior pixels against the ray-caster); shading share {:.3}, \
             light culling {:.3}; MSAA 1, {precision}; predicted cost {:.2} ms",
            self.max_error,
            self.shading_share,
            self.light_share,
            self.objects.iter().map(|o| o.cost_ms).sum::<f64>()
        )];
        for o in &self.objects {
            let how = match o.config {
                Config { shading: Shading::Raycast, .. } => "ray-cast".to_string(),
                Config { shading, segments: 0 } => format!("{shading:?}").to_lowercase(),
                Config { shading, segments } => {
                    format!("{segments} segments, {}", format!("{shading:?}").to_lowercase())
                }
            };
            let predicted = o.predicted.map_or("not modelled".into(), |p| format!("{p:.3} steps"));
            let note = o.note.as_ref().map_or(String::new(), |n| format!(" ({n})"));
            out.push(format!(
                "object {} {} ({:.0} px radius): {how}, predicted {predicted}, cost {:.3} ms{note}",
                o.index, o.kind, o.radius_px, o.cost_ms
            ));
        }
        for s in &self.shadows {
            let texel = if s.texel_px > 0.0 {
                format!("a texel is at most {:.2} px where its shadow can have an edge", s.texel_px)
            } else {
                "no shadow edge in view".into()
            };
            out.push(format!("light {} shadow map: {} texels, PCF radius 0, {texel}", s.light, s.resolution));
        }
        out.extend(self.notes.iter().map(|n| format!("note: {n}")));
        out
    }
}
