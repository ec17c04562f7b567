//! The frame plan: what a frame draws, decided once from the scene and the render
//! options, and read by both backends — the GPU records its passes from it, the CPU
//! rasteriser rasterises from it, and neither decides anything of its own.
//!
//! A plan holds the feature set the shaders are specialised for and each object's
//! variant, the light set and each object's light list, the draw order, the shadow views
//! and which objects cast into them (with their coverage rule); the multisample positions
//! and meshes as drawn come from [`samples`] and [`objects`].

pub mod capabilities;
pub mod clusters;
pub mod features;
pub mod gpu_lists;
pub mod lights;
pub mod meshes;
pub mod objects;
pub mod occupancy;
pub mod reach;
pub mod samples;
pub mod shadows;

pub use capabilities::Capabilities;
pub use clusters::ClusterGrid;
pub use features::{Alpha, FeatureSet, Variant};
pub use lights::{LightList, LightReach, bounding_sphere};
pub use meshes::{DrawnMesh, MeshCache, MeshKey};
pub use objects::{Coverage, casts_shadows, draw_order, object_mesh, shadow_caster};
pub use occupancy::{Drawn, Occupancy};
pub use samples::{MSAA4_POSITIONS, sample_positions};
pub use shadows::{
    Atlas, CascadeSlice, MIN_COVERAGE_SIDE, SHADOW_MEMORY_BUDGET, ShadowKey, ShadowViews, Tile, cascade_slices,
    cascade_splits, coverage_side, default_cascade_far, slice_sphere,
};

use crate::geometry::CpuMesh;
use crate::lighting::f64::LightSet;
use crate::scene::Scene;

/// The choices that change what a frame draws (a subset of the GPU's render options).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanOptions {
    /// Each object (or cluster) evaluates only the lights that can reach it (default on);
    /// off, every fragment evaluates every light.
    pub cull_lights: bool,
    /// The capacity loop: every light slot, empty ones included, every feature on.
    pub everything: bool,
    /// The unspecialised shader: run-time counts and branches.
    pub unspecialised: bool,
    /// Reflectance in f16.
    pub half: bool,
    /// Clustered light lists where they win (default on); off, per-object lists wherever
    /// they can hold the lights: within the uniform arrays always, past them where every
    /// object's list fits its uniform's slots ([`LightList::fits_object_slots`]; else the
    /// storage lights are clustered).
    pub clusters: bool,
    /// Clusters sliced in depth (default on); off, one slice: the tiled (2-D) Forward+ that
    /// lists per screen tile every light reaching any depth of it (a baseline).
    pub depth_slices: bool,
    /// Gouraud and ray-cast objects whose list drops only exact zeros read the whole uniform
    /// arrays instead ([`lights::reads_arrays`], default on); off, they read their lists
    /// (the same bits, slower on lavapipe: what the test of that compares).
    pub arrays_for_exact_lists: bool,
    /// Shadow maps share the atlas's layers (default on); off, each view has a layer of
    /// its own, its map in the top-left corner (the map array before the atlas: what the
    /// test of the atlas compares with).
    pub shadow_atlas: bool,
    /// Each shadow view draws only the casters that can reach into it (default on,
    /// [`ShadowViews::cull`]); off, every caster in every view (what the test of it compares).
    pub cull_shadow_casters: bool,
    /// Rect lights evaluated by Monte Carlo with this many samples per shaded point (rounded down
    /// to a square `k²`: a `k × k` grid over the rect jittered per point) instead of the polygon
    /// formula and the LTC; 0 (default): the closed forms. What `shade bench area` sets its
    /// tables against.
    pub area_samples: u32,
    /// Where the cluster lists are built (default [`Assignment::Auto`]).
    pub assignment: Assignment,
}

/// Where a frame's cluster lists are built: on the CPU ([`ClusterGrid::assign`]) or in a
/// compute pass on the GPU ([`ClusterGrid::assign_on_gpu`]; the same lists plus lights that
/// add exact zeros, so the same frame bit for bit). The GPU takes only grids whose every
/// light has a range; the others are assigned on the CPU whatever this says.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Assignment {
    /// On the GPU where the device assigns faster than the CPU
    /// ([`Capabilities::gpu_assignment`]), else on the CPU.
    #[default]
    Auto,
    /// On the CPU.
    Cpu,
    /// On the GPU (where the grid allows).
    Gpu,
}

impl Assignment {
    /// Whether lists go to the GPU on a device offering `caps`.
    pub fn on_gpu(self, caps: &Capabilities) -> bool {
        match self {
            Self::Auto => caps.gpu_assignment,
            Self::Cpu => false,
            Self::Gpu => true,
        }
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            cull_lights: true,
            everything: false,
            unspecialised: false,
            half: false,
            clusters: true,
            depth_slices: true,
            arrays_for_exact_lists: true,
            shadow_atlas: true,
            cull_shadow_casters: true,
            area_samples: 0,
            assignment: Assignment::Auto,
        }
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
    /// How far each point and spot light can matter (ranges, error-bounded reach).
    pub reach: LightReach,
    /// The clustered light lists, where the plan clusters the lights (`features.clustered`).
    pub clusters: Option<ClusterGrid>,
    /// Why the lights are not clustered, where clustering was considered and refused.
    pub unclustered: Option<Unclustered>,
}

/// Why a plan that considered clustering does not cluster: never silently — each is in
/// [`FramePlan::light_report`], and the lights are then evaluated whole or per object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unclustered {
    /// No light has a range or falls under the error bound: every light reaches everywhere.
    NothingCulled,
    /// The lists would hold more light indices than the device's storage binding (or
    /// [`MAX_CLUSTER_INDICES`]) allows: this many.
    TooManyIndices(usize),
    /// The per-object lists are as short (within a factor of 2): clusters would not pay.
    NoGain,
}

impl std::fmt::Display for Unclustered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NothingCulled => write!(f, "no light can be culled"),
            Self::TooManyIndices(limit) => {
                write!(
                    f,
                    "the cluster lists would hold more than the {limit} light indices the device's storage allows"
                )
            }
            Self::NoGain => write!(f, "the per-object lists are as short"),
        }
    }
}

/// The most light indices the cluster lists may hold on any device (64 MiB; a device's own
/// storage limit may lower it: [`Capabilities::max_cluster_indices`]).
pub const MAX_CLUSTER_INDICES: usize = 1 << 24;

/// An object list longer than this makes the plan consider clustering (a pixel of that
/// object would evaluate this many lights).
pub const CLUSTER_MIN_LIST: usize = 8;

impl FramePlan {
    /// The plan of `scene` drawn with `options`, from its light set ([`Scene::light_set`]),
    /// its objects' meshes as drawn ([`object_mesh`]) and their world bounds (each mesh under
    /// its transform: [`bounding_sphere`]), which bound the light lists, the clusters, the
    /// shadow views and the blend order. The one caller is [`crate::prepare`], which computes
    /// them once per frame.
    pub fn new(
        scene: &Scene,
        options: &PlanOptions,
        caps: &Capabilities,
        lights: LightSet,
        (meshes, bounds): (&[&CpuMesh], &[(glam::DVec3, f64)]),
    ) -> Self {
        crate::counters::bump(crate::counters::Counter::Plan);
        let variants: Vec<Variant> = scene.objects.iter().map(|o| Variant::of(scene, o)).collect();
        let specialised = FeatureSet {
            half: options.half,
            // A k × k grid: the requested count rounded down to a square.
            area_samples: options.area_samples.isqrt().pow(2),
            ..FeatureSet::from_parts(scene, &lights, &variants)
        };
        let baseline = options.everything || options.unspecialised;
        let mut features = if options.everything {
            specialised.everything()
        } else if options.unspecialised {
            specialised.unspecialised()
        } else {
            specialised
        };
        let reach = if options.cull_lights && !options.everything {
            LightReach::bounded(scene, &lights, scene.output.light_error)
        } else {
            LightReach::ranges(&lights)
        };
        // Lights culled by their reach or the error bound are read through lists (windowed: 1
        // without a range).
        features.point_ranges |=
            reach.points.iter().any(|r| r.is_finite()) || reach.bound.is_some() && !lights.points.is_empty();
        let list = |i: usize| {
            if options.everything {
                // The capacity loop's view: every slot of the arrays.
                let (points, spots) = features.light_capacity();
                LightList::new(&lights, (0..points).collect(), (0..spots).collect())
            } else if options.cull_lights {
                let (centre, radius) = bounds[i];
                LightList::reaching(&lights, &reach, centre, radius)
            } else {
                LightList::all(&lights)
            }
        };
        let objects = variants.into_iter().enumerate().map(|(i, variant)| ObjectPlan { variant, lights: list(i) });
        let mut objects: Vec<ObjectPlan> = objects.collect();
        // Storage lights go through per-object lists only where clusters are off and every
        // list fits its object's slots; else they are clustered. Without culling nothing is
        // listed: storage lights are then looped over whole.
        let object_lists = features.storage_lights
            && !options.clusters
            && !baseline
            && options.cull_lights
            && objects.iter().all(|o| o.lights.fits_object_slots());
        let wanted = !baseline && options.cull_lights && (options.clusters || features.storage_lights && !object_lists);
        let (clusters, unclustered) = if wanted {
            let max_indices = caps.max_cluster_indices();
            let slices = if options.depth_slices { clusters::CLUSTER_SLICES } else { 1 };
            let limits = (max_indices, slices, options.assignment.on_gpu(caps));
            match Self::clusters(scene, &features, (&lights, &reach), &objects, (meshes, bounds), limits) {
                Ok(grid) => (grid, None),
                Err(why) => (None, why),
            }
        } else {
            (None, None)
        };
        features.clustered = clusters.is_some();
        features.object_lists = object_lists;
        // Storage arrays without clusters or lists: every fragment loops over the whole arrays.
        if features.unlisted_storage() && !features.clustered {
            objects.iter_mut().for_each(|o| o.lights = LightList::all(&lights));
        }
        if options.arrays_for_exact_lists && !baseline && options.cull_lights {
            for (o, &(centre, radius)) in objects.iter_mut().zip(bounds) {
                let exact = o.lights.drops_only_zeros(&lights, centre, radius);
                let v = &o.variant;
                if lights::reads_arrays(&features, (v.gouraud, v.raycast), exact) {
                    (o.variant.light_arrays, o.lights) = (true, LightList::all(&lights));
                }
            }
        }
        let (shadows, casters) = if features.shadows() {
            let casting = (0..scene.objects.len()).filter(|&i| casts_shadows(scene, i));
            let casters: Vec<(usize, Coverage)> = casting.map(|i| (i, Coverage::of(&objects[i].variant))).collect();
            let mut shadows = ShadowViews::of(scene, bounds, options.shadow_atlas);
            match options.cull_shadow_casters {
                true => shadows.cull(&casters, bounds),
                false => shadows.casters = vec![(0..casters.len() as u32).collect(); shadows.views.len()],
            }
            (shadows, casters)
        } else {
            (ShadowViews::default(), Vec::new())
        };
        let order = draw_order(scene, bounds);
        Self { features, lights, objects, order, shadows, casters, reach, clusters, unclustered }
    }

    /// The cluster grid, where clustering wins: when the lights are too many for the
    /// per-object lists (storage arrays) and some light can be culled, else when some
    /// object's list is longer than [`CLUSTER_MIN_LIST`] and the clusters' lists are on
    /// average less than half as long as the longest object list (a pixel then evaluates
    /// fewer lights through its cluster). Never when the lists would pass
    /// [`MAX_CLUSTER_INDICES`] (every light of unlimited reach is listed in every occupied
    /// cluster): storage scenes then loop over their arrays.
    fn clusters(
        scene: &Scene,
        features: &FeatureSet,
        (lights, reach): (&LightSet, &LightReach),
        objects: &[ObjectPlan],
        (meshes, bounds): (&[&CpuMesh], &[(glam::DVec3, f64)]),
        (max_indices, slices, on_gpu): (usize, u32, bool),
    ) -> Result<Option<ClusterGrid>, Option<Unclustered>> {
        let longest = objects.iter().map(|o| o.lights.points.len() + o.lights.spots.len()).max().unwrap_or(0);
        if !reach.can_cull() {
            return Err(Some(Unclustered::NothingCulled));
        }
        if !features.storage_lights && longest <= CLUSTER_MIN_LIST {
            return Ok(None);
        }
        let (w, h) = (scene.output.width, scene.output.height);
        let depths = clusters::depth_range(&scene.camera, bounds);
        let drawn: Vec<Drawn<'_>> = scene
            .objects
            .iter()
            .zip(meshes)
            .map(|(o, mesh)| Drawn {
                mesh,
                model: o.transform.matrix(),
                hull: o.shading == crate::scene::Shading::Raycast,
            })
            .collect();
        let tile_px = clusters::tile_side(w, h, clusters::median_reach_px(&scene.camera, (w, h), (lights, reach)));
        let mut grid = ClusterGrid::layout(&scene.camera, (w, h), depths, &drawn, (tile_px, slices));
        let unlimited = reach.points.iter().chain(&reach.spots).filter(|r| r.is_infinite()).count();
        let too_many = Err(Some(Unclustered::TooManyIndices(max_indices)));
        if reach.bound.is_none() && unlimited.saturating_mul(grid.occupied.len()) > max_indices {
            return too_many;
        }
        // The GPU builds the lists only of storage scenes, which cluster whatever the lists hold.
        if on_gpu && features.storage_lights && grid.assign_on_gpu(&scene.camera, (lights, reach), max_indices) {
            return Ok(Some(grid));
        }
        if !grid.assign(&scene.camera, (lights, reach), max_indices) {
            return too_many;
        }
        let (listed, _) = grid.evaluations(lights);
        let mean = listed as f64 / grid.cells.len().max(1) as f64;
        let wins = features.storage_lights || 2.0 * mean < longest as f64;
        if wins { Ok(Some(grid)) } else { Err(Some(Unclustered::NoGain)) }
    }
}

/// The lights of each kind whose reach [`FramePlan::reach_report`] lists one by one (the
/// rest in one line: how many, and their least and greatest reach).
pub const REACH_LINES: usize = 16;

/// A bound on a fragment's loops of fixed count, once and per area light
/// ([`FramePlan::fragment_loops`]: `fragments/area.wgsl` sums a light's 4 or 8 edges up to
/// six times, 36 iterations; a ray-cast pixel takes at most 4 samples).
const FIXED_LOOPS: u64 = 64;

impl FramePlan {
    /// A bound on the loop iterations one fragment of this frame runs, and the lights its
    /// longest light loops go over: per object, the lights its fragments loop over (its
    /// cluster's longest lists where clustered per pixel, the whole arrays where unlisted,
    /// else its own list; the directional and area lights besides), the area lights' sample
    /// grids, the loops of fixed count (64 iterations, and 64 per area light), and per shadowed
    /// light one lookup (a cascade each for a directional light) of the frame's widest filter
    /// radius r
    /// (`shadow.wgsl`: a point, spot or directional light's PCF runs (2r + 2) + (2r + 2)²
    /// iterations, an area light's soft search and filter (2t + 1) + (2t + 1)² with t = ⌊r / 2⌋
    /// and at most (2r + 5) + (2r + 5)², its taps' distances to the light's shape loop-free). The loops of a batch of
    /// fragments run until its every fragment is done: a clustered fragment counts the longest
    /// point list and the longest spot list of the frame. Lists the GPU builds are not known
    /// here: their clusters count as none.
    pub fn fragment_loops(&self) -> (u64, u64) {
        let f = &self.features;
        // A batch of fragments loops until its every fragment is done, and neighbours may be in
        // different clusters: the longest point list and the longest spot list, each.
        let longest = |k: usize| self.clusters.as_ref().map_or(0, |g| g.cells.iter().map(|c| c[k]).max().unwrap_or(0));
        let cluster = u64::from(longest(1)) + u64::from(longest(2));
        // The whole arrays, as the shader's loops bound them.
        let arrays = u64::from(f.point_lights + f.spot_lights);
        let looped = |o: &ObjectPlan| match (f.clustered, o.variant.gouraud) {
            (true, false) => cluster,
            _ if f.unlisted_storage() || o.variant.light_arrays => arrays,
            _ => (o.lights.points.len() + o.lights.spots.len()) as u64,
        };
        let areas = u64::from(f.rect_lights + f.sphere_lights + f.disc_lights);
        let lights = self.objects.iter().map(looped).max().unwrap_or(0) + u64::from(f.directional_lights) + areas;
        // The loops of fixed count, where the compiler keeps them: each area light's polygon
        // and octagon sums, a ray-cast pixel's samples, the cascades.
        let fixed = FIXED_LOOPS * (1 + areas);
        let k = u64::from(f.area_samples.isqrt());
        let samples = u64::from(f.rect_lights) * (k + k * k);
        let s = &self.shadows;
        let cascades: u64 = s.directionals.iter().map(|&(_, n)| u64::from(n.max(1))).sum();
        let hard = (s.points.len() + s.spots.len()) as u64 + cascades;
        let soft = (s.spheres.len() + s.rects.len() + s.discs.len()) as u64;
        let r = u64::from(s.views.iter().map(|v| v.softness).max().unwrap_or(0));
        let square = |n: u64| n + n * n;
        let soft_taps = square(r / 2 * 2 + 1) + square(2 * r + 5);
        let lookups = hard * (square(2 * r + 2) + 1) + soft * (soft_taps + 1);
        (lights + samples + lookups + fixed, lights)
    }

    /// The shadow maps, in one line (none without shadowed lights): the views, the atlas and
    /// its tiles' sides.
    pub fn shadow_report(&self) -> Option<String> {
        let s = &self.shadows;
        let (lo, hi) = s.views.iter().fold((u32::MAX, 0), |(lo, hi), v| {
            let side = v.resolution as u32;
            (lo.min(side), hi.max(side))
        });
        let cascades: u32 = s.directionals.iter().map(|&(_, n)| n).filter(|&n| n > 1).sum();
        let cascades = if cascades > 0 { format!(", {cascades} of them cascades") } else { String::new() };
        let tiles = if lo == hi { format!("{hi}²") } else { format!("{lo}² to {hi}²") };
        (!s.views.is_empty()).then(|| {
            format!(
                "shadow maps: {} views{cascades} (capacity {}), tiles of {tiles} in an atlas of {} layers of {}² ({} MiB)",
                s.views.len(),
                crate::lighting::constants::MAX_SHADOW_VIEWS,
                s.atlas.layers,
                s.atlas.side,
                s.atlas.bytes() >> 20
            )
        })
    }

    /// How the plan evaluates lights, a line each: the arrays, the lists (per object or
    /// clustered, with how much culling keeps), and the error bound.
    pub fn light_report(&self) -> Vec<String> {
        let (points, spots) = (self.lights.points.len(), self.lights.spots.len());
        let arrays = if self.features.storage_lights { "storage arrays" } else { "uniform arrays" };
        let l = &self.lights;
        let area: Vec<String> = [(l.rects.len(), "rect"), (l.spheres.len(), "sphere"), (l.discs.len(), "disc")]
            .into_iter()
            .filter(|&(n, _)| n > 0)
            .map(|(n, kind)| format!("{n} {kind}"))
            .collect();
        let rects = if area.is_empty() {
            String::new()
        } else {
            format!(", {} (every one at every shaded point)", area.join(", "))
        };
        let mut out = vec![format!(
            "lights: {points} point, {spots} spot, {} directional{rects} ({arrays})",
            self.lights.directionals.len()
        )];
        match &self.clusters {
            Some(grid) => {
                let built = if grid.gpu.is_some() { "built on the GPU; " } else { "" };
                let grid = grid.cpu_lists((&self.lights, &self.reach));
                let (listed, all) = grid.evaluations(&self.lights);
                out.push(format!(
                    "light lists: clustered, {}x{} tiles of {} px x {} depth slices, {} clusters hold geometry; {built}a \
                     cluster lists {:.1} lights on average (culling keeps {listed} of {all} light-cluster evaluations, \
                     {:.2} %: it saves {})",
                    grid.tiles.0,
                    grid.tiles.1,
                    grid.tile_px,
                    grid.slices,
                    grid.cells.len(),
                    listed as f64 / grid.cells.len().max(1) as f64,
                    100.0 * listed as f64 / all.max(1) as f64,
                    all - listed
                ));
            }
            None if self.features.unlisted_storage() => {
                let why = self.unclustered.map(|u| format!(" ({u})")).unwrap_or_default();
                out.push(format!("light lists: none, every fragment loops over the storage arrays{why}"));
            }
            None => {
                let listed: usize = self.objects.iter().map(|o| o.lights.points.len() + o.lights.spots.len()).sum();
                let all = self.objects.len() * (points + spots);
                out.push(format!(
                    "light lists: per object; an object lists {:.1} lights on average (culling keeps {listed} of {all} \
                     light-object evaluations: it saves {})",
                    listed as f64 / self.objects.len().max(1) as f64,
                    all - listed
                ));
            }
        }
        let arrays: Vec<String> = self
            .objects
            .iter()
            .enumerate()
            .filter(|(_, o)| o.variant.light_arrays)
            .map(|(i, _)| i.to_string())
            .collect();
        if !arrays.is_empty() {
            out.push(format!(
                "whole arrays instead of lists: objects {} (Gouraud or ray-cast; their lists drop only exact zeros, so \
                 the sums are the same bits and no list's loop is paid)",
                arrays.join(", ")
            ));
        }
        out.push(match &self.reach.bound {
            Some(b) => format!(
                "light error bound: {} steps of the displayed image, {:.3e} in linear light at a point (each object, or \
                 each group of {g}x{g} tiles' clusters, drops its weakest lights without a range while their worst cases \
                 sum under it; largest R_d + R_s {:.3})",
                b.steps,
                b.epsilon,
                b.rho,
                g = reach::GROUP_TILES
            ),
            None => "light error bound: 0 (exact: only lights with a range are culled)".to_string(),
        });
        out
    }

    /// Each point and spot light's reach, a line each in evaluation order, the first
    /// [`REACH_LINES`] of each kind (then one line for the rest).
    pub fn reach_report(&self) -> Vec<String> {
        let bounded = self.reach.bound.is_some();
        let line = |kind: &str, i: usize, position: glam::DVec3, range: f64, reach: f64| {
            let why = match (range > 0.0, bounded) {
                (true, _) => "its range",
                (false, true) => "unlimited; culled where the error bound allows",
                (false, false) => "unlimited",
            };
            let reach = if reach.is_finite() { format!("{reach:.4}") } else { "∞".into() };
            format!(
                "{kind} light {i} at ({:.3}, {:.3}, {:.3}): reach {reach} ({why})",
                position.x, position.y, position.z
            )
        };
        let points = self.lights.points.iter().map(|l| (l.position, l.range));
        let spots = self.lights.spots.iter().map(|l| (l.position, l.range));
        let mut out = Vec::new();
        for (kind, lights, reach) in
            [("point", points.collect::<Vec<_>>(), &self.reach.points), ("spot", spots.collect(), &self.reach.spots)]
        {
            let shown = lights.len().min(REACH_LINES);
            out.extend((0..shown).map(|i| line(kind, i, lights[i].0, lights[i].1, reach[i])));
            if let Some(rest) = reach.get(shown..).filter(|rest| !rest.is_empty()) {
                let (least, most) = rest.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
                let reach = |r: f64| if r.is_finite() { format!("{r:.4}") } else { "∞".into() };
                out.push(format!("… and {} more {kind} lights: reach {} to {}", rest.len(), reach(least), reach(most)));
            }
        }
        out
    }
}
