//! One way in: a frame prepared once, then drawn by whichever backend.
//!
//! ```text
//! Scene + Request (plan switches, cost model) + Capabilities (from the caller)
//!    └─> Prepared::new ── validate once; the light set, every mesh as drawn and its world
//!                         bounds, once; the error budget applied where the scene has one;
//!                         the FramePlan; the shadow-reuse key
//!          ├─> gpu::Renderer::draw(&Prepared, &Recording)   (records, decides nothing)
//!          └─> reference::raster::draw(&Prepared, precision)
//! ```
//!
//! Every front end — the CLI, the viewer (once per change of the scene or the view), batches
//! and benchmarks — builds a [`Request`], prepares once per frame and hands the result to a
//! backend; none validates, plans or applies a budget on its own. What a frame is decided
//! from is therefore in one place: this module and the [`crate::plan`] it calls.

use crate::budget::{Budget, CostModel};
use crate::counters::{Counter, bump};
use crate::error::{Error, Result};
use crate::plan::{
    Capabilities, DrawnMesh, FramePlan, MeshCache, PlanOptions, ShadowKey, bounding_sphere, shadow_caster,
};
use crate::scene::Scene;
use glam::DVec3;

/// What to draw, beyond the scene itself: the plan's switches (what benchmarks and tests
/// turn) and the error budget's cost model (used where the scene has `output.max_error`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Request {
    /// Light culling, clustering, specialisation and precision.
    pub plan: PlanOptions,
    /// The cost model the error budget prices configurations with (default: lavapipe's).
    pub cost: CostModel,
}

impl From<PlanOptions> for Request {
    fn from(plan: PlanOptions) -> Self {
        Self { plan, ..Self::default() }
    }
}

/// A frame ready to draw: everything the backends read, decided once.
#[derive(Clone, Debug)]
pub struct Prepared {
    scene: Scene,
    budget: Option<Budget>,
    meshes: Vec<DrawnMesh>,
    casters: Vec<DrawnMesh>,
    bounds: Vec<(DVec3, f64)>,
    plan: FramePlan,
    shadow_key: Option<ShadowKey>,
}

impl Prepared {
    /// Prepares `scene` for `request` on a device offering `caps`, building every mesh.
    pub fn new(scene: &Scene, request: &Request, caps: &Capabilities) -> Result<Self> {
        Self::with_meshes(scene, request, caps, &mut MeshCache::new())
    }

    /// [`Prepared::new`], taking unchanged meshes from `meshes` (and leaving there only those
    /// this frame draws): a frame that changes only values builds no geometry.
    pub fn with_meshes(scene: &Scene, request: &Request, caps: &Capabilities, meshes: &mut MeshCache) -> Result<Self> {
        bump(Counter::Prepare);
        scene.validate()?;
        check_device(scene, request, caps)?;
        let lights = scene.light_set();
        let budget = crate::budget::plan(scene, &lights, &request.cost, *caps);
        let mut scene = scene.clone();
        if let Some(budget) = &budget {
            budget.apply(&mut scene);
        }
        let drawn: Vec<DrawnMesh> = scene.objects.iter().map(|o| meshes.get(o)).collect();
        let bounds: Vec<(DVec3, f64)> =
            scene.objects.iter().zip(&drawn).map(|(o, m)| bounding_sphere(&m.mesh, o.transform.matrix())).collect();
        let half = request.plan.half || budget.as_ref().is_some_and(|b| b.half);
        let cpu: Vec<&crate::geometry::CpuMesh> = drawn.iter().map(|d| &*d.mesh).collect();
        let plan = FramePlan::new(&scene, &PlanOptions { half, ..request.plan }, caps, lights, (&cpu, &bounds));
        let casters = plan.casters.iter().map(|&(i, _)| meshes.get(&shadow_caster(&scene.objects[i]))).collect();
        meshes.end_frame();
        check_shadow_maps(&plan, caps)?;
        check_loops(&plan, caps)?;
        let shadow_key = ShadowKey::of(&scene, &plan);
        Ok(Self { scene, budget, meshes: drawn, casters, bounds, plan, shadow_key })
    }

    /// The scene as drawn: the error budget's choices applied (its `max_error` then 0).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The error budget's plan, where the scene asked for one.
    pub fn budget(&self) -> Option<&Budget> {
        self.budget.as_ref()
    }

    /// The frame plan: feature set, light lists, draw order, shadow views, clusters.
    pub fn plan(&self) -> &FramePlan {
        &self.plan
    }

    /// Per object, in scene order, its mesh as drawn.
    pub fn meshes(&self) -> &[DrawnMesh] {
        &self.meshes
    }

    /// Per caster of the plan ([`FramePlan::casters`]), its mesh as it casts.
    pub fn caster_meshes(&self) -> &[DrawnMesh] {
        &self.casters
    }

    /// Per object, its world bounding sphere `(centre, radius)`.
    pub fn bounds(&self) -> &[(DVec3, f64)] {
        &self.bounds
    }

    /// What the frame's shadow maps depend on (`None` without shadowed lights): while it is
    /// unchanged, the last frame's maps still hold.
    pub fn shadow_key(&self) -> Option<&ShadowKey> {
        self.shadow_key.as_ref()
    }

    /// The plan in words, a line each: the error budget's choices where there is one, then
    /// how the lights are evaluated, and what a pixel evaluates against what reaches it
    /// (what `render -v` and `shade info` print).
    pub fn report(&self) -> Vec<String> {
        let budget = self.budget.iter().flat_map(Budget::report);
        let lists = self.list_stats(LIST_SAMPLE_STEP).map(|s| s.line());
        budget.chain(self.plan.light_report()).chain(lists).chain(self.plan.shadow_report()).collect()
    }

    /// The point and spot lights a fragment evaluates at each of a sample of the frame's shaded
    /// points (every `step`-th pixel's, found by the ray-caster), against those that reach it:
    /// within its range, or everywhere without one, and inside a spot's cone. `None` without
    /// point or spot lights, or where no sampled pixel sees anything.
    pub fn list_stats(&self, step: u32) -> Option<ListStats> {
        let lights = &self.plan.lights;
        if lights.points.is_empty() && lights.spots.is_empty() {
            return None;
        }
        let hits = crate::reference::raycast::sample_hits(&self.scene, step);
        let mut stats = ListStats { pixels: hits.len(), step, ..Default::default() };
        let grid = self.plan.clusters.as_ref().map(|g| g.cpu_lists((lights, &self.plan.reach)));
        for hit in &hits {
            let listed = self.listed_at(grid.as_deref(), hit.object, hit.point);
            let reaches = |p: glam::DVec3, range: f64| range <= 0.0 || p.distance(hit.point) < range;
            let points = lights.points.iter().filter(|l| reaches(l.position, l.range)).count();
            let spots = lights.spots.iter().filter(|l| {
                let to = hit.point - l.position;
                reaches(l.position, l.range) && to.normalize_or_zero().dot(l.axis) > l.cos_cutoff
            });
            stats.listed += listed as f64;
            stats.most = stats.most.max(listed);
            stats.reaching += (points + spots.count()) as f64;
        }
        let n = hits.len().max(1) as f64;
        (stats.listed, stats.reaching) = (stats.listed / n, stats.reaching / n);
        (!hits.is_empty()).then_some(stats)
    }

    /// How many point and spot lights a fragment of `object` at `x` loops over: its cluster's
    /// list (per-pixel shading in clustered frames), else its object's list, else (storage
    /// arrays without lists, or point lights that no list culls) the whole arrays.
    /// (`grid`: the plan's cluster grid with its lists on the CPU, [`crate::plan::ClusterGrid::cpu_lists`].)
    fn listed_at(&self, grid: Option<&crate::plan::ClusterGrid>, object: usize, x: glam::DVec3) -> usize {
        let (plan, lights) = (&self.plan, &self.plan.lights);
        let gouraud = plan.objects[object].variant.gouraud;
        let all_points = if plan.features.point_ranges { None } else { Some(lights.points.len()) };
        let (points, spots) = match grid {
            Some(grid) if !gouraud => {
                let (p, s) = grid.lights_at(x);
                (p.len(), s.len())
            }
            _ if plan.features.unlisted_storage() => (lights.points.len(), lights.spots.len()),
            _ => (plan.objects[object].lights.points.len(), plan.objects[object].lights.spots.len()),
        };
        all_points.unwrap_or(points) + spots
    }
}

/// Every how many pixels, in each direction, [`Prepared::report`] samples the lists.
pub const LIST_SAMPLE_STEP: u32 = 8;

/// The lights a fragment evaluates against those that reach it, over a sample of pixels
/// ([`Prepared::list_stats`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ListStats {
    /// Sampled pixels that see something.
    pub pixels: usize,
    /// Every how many pixels the sample took one.
    pub step: u32,
    /// Point and spot lights evaluated per pixel, on average.
    pub listed: f64,
    /// The most any sampled pixel evaluates.
    pub most: usize,
    /// Lights that reach the pixel's point, on average: the limit.
    pub reaching: f64,
}

impl ListStats {
    /// One line: listed and reaching per shaded pixel, and their ratio.
    pub fn line(&self) -> String {
        format!(
            "lights per shaded pixel (every {}th pixel, {} pixels): {:.2} evaluated on average ({} at most), {:.2} \
             reach it: {:.2}x the limit",
            self.step,
            self.pixels,
            self.listed,
            self.most,
            self.reaching,
            self.listed / self.reaching.max(1e-12)
        )
    }
}

/// Refuses what the device cannot draw: a frame past its textures, f16 without shader-f16.
fn check_device(scene: &Scene, request: &Request, caps: &Capabilities) -> Result<()> {
    let (width, height) = (scene.output.width, scene.output.height);
    if width > caps.max_texture_side || height > caps.max_texture_side {
        let what = format!("output {width}x{height}");
        return Err(Error::TextureSide { what, limit: caps.max_texture_side });
    }
    if request.plan.half && !caps.half {
        return Err(Error::MissingFeature { what: "f16 shading", feature: "shader-f16" });
    }
    Ok(())
}

/// Refuses a frame whose fragments could loop past the driver's limit.
pub(crate) fn check_loops(plan: &FramePlan, caps: &Capabilities) -> Result<()> {
    let Some(limit) = caps.loop_limit else { return Ok(()) };
    let (iterations, lights) = plan.fragment_loops();
    if iterations <= limit {
        return Ok(());
    }
    Err(Error::LoopLimit { what: format!("{lights} lights"), iterations, limit })
}

/// Refuses shadow maps past the device's textures.
fn check_shadow_maps(plan: &FramePlan, caps: &Capabilities) -> Result<()> {
    let side = plan.shadows.views.iter().map(|v| v.resolution as u32).max().unwrap_or(0);
    if side > caps.max_texture_side {
        let what = format!("a shadow_resolution of {side}");
        return Err(Error::TextureSide { what, limit: caps.max_texture_side });
    }
    Ok(())
}
