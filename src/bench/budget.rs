//! `shade bench budget`: the proof of [`crate::budget`]. Each scene — the accuracy
//! study's reference scenes and seeded random ones — is rendered on the GPU at every
//! configuration of the accuracy study's grid (segments × shading, ray-cast spheres, and for
//! shadowed scenes three shadow-map settings; MSAA 1, f32) and as planned for each
//! `E ∈ {0.5, 1, 2, 4}`. Per scene and `E` it prints the budgeted frame's error against the
//! [`Judge`]'s truth ([`crate::compare::budget_error`]; `shade bench budget`: the product's
//! ray-caster, `examples/budget_proof.rs`: the tests' independent truth), whether it met `E`,
//! its GPU time, and the opponents: the per-object optimum and the fastest grid configuration
//! that also meets `E`.

pub use super::truth::Truth;
use crate::budget::{self, CostModel};
use crate::compare::BudgetError;
use crate::error::Result;
use crate::gpu::{Recording, Renderer};
use crate::lighting::f64::Material;
use crate::plan::PlanOptions;
use crate::prepare::Request;
use crate::random::Rng;
use crate::scene::{Camera, Light, Object, Scene, Shading, Shadow, Shape, Transform};
use glam::DVec3;
use std::fmt::Write;

/// Who decides whether a frame met `E`: a name, and the truth of a scene (`None` where the
/// judge does not model what the scene holds: the scene is then left out, and listed).
pub struct Judge<'a> {
    /// In words, for the report.
    pub name: &'a str,
    /// The truth of a scene.
    pub truth: &'a dyn Fn(&Scene) -> Result<Option<Truth>>,
    /// Whether it shares no code with the product's ray-caster (whose agreement with it the
    /// rows then give).
    pub independent: bool,
}

impl Judge<'_> {
    /// The product's analytic ray-caster ([`Truth::of`]).
    pub fn raycaster() -> Judge<'static> {
        Judge { name: "the product's ray-caster", truth: &|scene| Ok(Some(Truth::of(scene))), independent: false }
    }
}

/// The budgets the proof runs.
pub const BUDGETS: [f64; 4] = [0.5, 1.0, 2.0, 4.0];

/// A seeded random scene at `width × height`: a floor (half of them), one to four spheres,
/// tori and cubes with materials of shininess 1 … 10 000 (log-uniform), an ambient light and
/// one to three point, spot or directional lights, one of them shadowed in 40 % of the scenes;
/// the camera looks at the middle from 4 to 8 units. Objects keep shade's defaults (64
/// segments, per-pixel Phong, MSAA 4): the settings a user who sets nothing gets.
pub fn random_scene(seed: u64, width: u32, height: u32) -> Scene {
    let mut rng = Rng::new(seed);
    let mut up = rng.direction();
    up.y = up.y.abs().max(0.3);
    let eye = up.normalize() * rng.range(4.0, 8.0);
    let mut scene = Scene::new(format!("random_{seed}"), Camera::looking_at(eye, DVec3::ZERO));
    scene.output.width = width;
    scene.output.height = height;
    let floor = rng.unit() < 0.5;
    if floor {
        let m = scene.add_material("floor", Material::phong(DVec3::new(0.5, 0.5, 0.45), DVec3::splat(0.1), 8.0));
        let t = Transform { translate: DVec3::Y * -1.0, ..Default::default() };
        scene.objects.push(Object::new(Shape::Plane { size: 8.0 }, m, t));
    }
    let count = 1 + (rng.unit() * 4.0) as usize;
    for k in 0..count {
        let colour = DVec3::new(rng.range(0.1, 0.9), rng.range(0.1, 0.9), rng.range(0.1, 0.9));
        let material = Material {
            ambient: colour,
            diffuse: colour * rng.range(0.3, 1.0),
            specular: DVec3::splat(rng.range(0.1, 1.0)),
            shininess: rng.log(1.0, 10_000.0),
            emissive: DVec3::ZERO,
        };
        let m = scene.add_material(format!("m{k}"), material);
        let shape = match (rng.unit() * 10.0) as u32 {
            0..=4 => Shape::Sphere { radius: 1.0, segments: 64, rings: 32 },
            5..=7 => Shape::Torus { major: 1.0, minor: rng.range(0.2, 0.5), segments: 64, rings: 32 },
            _ => Shape::Cube { size: 1.4 },
        };
        let transform = Transform {
            translate: DVec3::new(rng.range(-2.0, 2.0), rng.range(-0.2, 1.5), rng.range(-2.0, 2.0)),
            rotate_deg: DVec3::new(rng.range(0.0, 90.0), rng.range(0.0, 90.0), 0.0),
            scale: DVec3::splat(rng.range(0.3, 1.1)),
            ..Default::default()
        };
        scene.objects.push(Object::new(shape, m, transform));
    }
    scene.lights.push(Light::Ambient { color: DVec3::splat(rng.range(0.0, 0.08)), intensity: 1.0 });
    let shadowed = rng.unit() < 0.4;
    for k in 0..1 + (rng.unit() * 3.0) as usize {
        let shadow = if shadowed && k == 0 { Shadow::on() } else { Shadow::default() };
        let color = DVec3::new(rng.range(0.6, 1.0), rng.range(0.6, 1.0), rng.range(0.6, 1.0));
        let mut at = rng.direction();
        at.y = at.y.abs().max(0.4);
        let position = at.normalize() * rng.range(3.0, 6.0);
        scene.lights.push(match (rng.unit() * 3.0) as u32 {
            0 => Light::Point { shadow, position, color, intensity: rng.range(5.0, 30.0), range: None },
            1 => Light::Spot {
                shadow,
                position,
                direction: -position + DVec3::new(rng.range(-1.0, 1.0), 0.0, rng.range(-1.0, 1.0)),
                cutoff_deg: rng.range(15.0, 45.0),
                exponent: rng.range(0.0, 20.0),
                color,
                intensity: rng.range(10.0, 40.0),
                range: None,
                inner_cutoff_deg: None,
                radius: 0.0,
            },
            _ => Light::Directional {
                cascades: Default::default(),
                shadow,
                direction: -at,
                color,
                intensity: rng.range(0.3, 1.0),
            },
        });
    }
    scene
}

/// The scene with every object at one grid configuration: `segments` (rings half) and
/// `shading` (ray-cast: spheres ray-cast, the rest per-pixel Phong), MSAA 1, and where
/// `shadow` is given every shadowed light's map at that `(resolution, softness)`.
pub fn configured(scene: &Scene, segments: u32, shading: Shading, shadow: Option<(u32, u32)>) -> Scene {
    let mut s = scene.clone();
    s.output.msaa = 1;
    s.output.max_error = 0.0;
    for o in &mut s.objects {
        let sphere = matches!(o.shape, Shape::Sphere { .. });
        match &mut o.shape {
            Shape::Sphere { segments: n, rings, .. } | Shape::Torus { segments: n, rings, .. } => {
                (*n, *rings) = (segments, (segments / 2).max(2));
            }
            _ => {}
        }
        o.shading = match shading {
            Shading::Raycast if !sphere => Shading::Phong,
            Shading::Gouraud | Shading::Flat if !matches!(o.shape, Shape::Sphere { .. } | Shape::Torus { .. }) => {
                Shading::Phong
            }
            s => s,
        };
    }
    if let Some((resolution, softness)) = shadow {
        for l in s.lights.iter_mut().filter_map(Light::shadow_mut).filter(|s| s.enabled) {
            (l.resolution, l.softness) = (resolution, softness);
        }
    }
    s
}

/// One grid configuration measured: its error, and its median ms (a screening median of
/// `reps` draws, which picks the grid's opponent; the rows time that pick again, interleaved).
#[derive(Clone, Debug)]
pub struct GridPoint {
    /// `segments / shading / shadow map`.
    pub label: String,
    /// The configured scene.
    pub scene: Scene,
    /// Screening median GPU ms.
    pub ms: f64,
    /// Its error.
    pub error: BudgetError,
}

/// An opponent of the planner at one budget: what it drew and its median GPU ms, timed in
/// the same interleaved rounds as the planned frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Opponent {
    /// Its settings in words.
    pub label: String,
    /// Median GPU ms.
    pub ms: f64,
}

/// The scene's own settings (what a user who sets nothing gets), timed in the same rounds.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Defaults {
    /// Their MSAA (the scene's).
    pub msaa: u32,
    /// Median GPU ms at their own MSAA.
    pub ms: f64,
    /// Median GPU ms at the planner's MSAA (1).
    pub ms_at_planner_msaa: f64,
    /// Their p99 (at MSAA 1, the truth's).
    pub p99: f64,
}

/// One scene at one budget.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// Scene name.
    pub scene: String,
    /// Where it comes from.
    pub family: Family,
    /// The budget `E`.
    pub max_error: f64,
    /// The budgeted frame's error.
    pub error: BudgetError,
    /// Whether `error.p99 ≤ E`.
    pub met: bool,
    /// The budgeted frame's median GPU ms.
    pub ms: f64,
    /// The per-object optimum ([`super::optimum`]; `None`: no measured frame meets `E`).
    pub optimum: Option<Opponent>,
    /// The fastest uniform grid configuration meeting `E` (`None`: none does).
    pub grid: Option<Opponent>,
    /// The scene's own settings.
    pub defaults: Defaults,
    /// The planner's notes.
    pub notes: Vec<String>,
    /// The product's ray-caster against an independent judge (`None`: it is the judge).
    pub raycaster: Option<BudgetError>,
}

/// What to run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Seeded scenes (besides the three reference scenes).
    pub scenes: u64,
    /// First seed.
    pub seed: u64,
    /// Image size.
    pub size: (u32, u32),
    /// Timed repetitions per render (median).
    pub reps: usize,
    /// A smaller grid and search space ([`grid`], [`super::optimum::Search::new`]: medians
    /// of 1 there), at most [`QUICK_SEEDED`] seeded scenes, no `many_lights`.
    pub quick: bool,
}

/// The scenes of the proof, each with its family: the accuracy study's three reference
/// scenes, the seeded random ones, the example scenes and the hand-written ones (the last two
/// from outside the calibration's family: [`super::outside`]).
pub fn proof_scenes(s: &Settings) -> Result<Vec<(Family, Scene)>> {
    let (w, h) = s.size;
    let mut scenes: Vec<(Family, Scene)> =
        super::accuracy::scenes(64, w, h).into_iter().map(|x| (Family::Reference, x)).collect();
    let seeded = if s.quick { s.scenes.min(QUICK_SEEDED) } else { s.scenes };
    scenes.extend((s.seed..s.seed + seeded).map(|k| (Family::Seeded, random_scene(k, w, h))));
    scenes.extend(super::outside::examples(s.size, s.quick)?.into_iter().map(|x| (Family::Example, x)));
    scenes.extend(super::outside::hand_written(s.size).into_iter().map(|x| (Family::HandWritten, x)));
    Ok(scenes)
}

/// The seeded scenes `--quick` runs at most.
pub const QUICK_SEEDED: u64 = 5;

/// Where a proof scene comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// The accuracy study's reference scenes.
    Reference,
    /// [`random_scene`]'s, the calibration's family (other seeds).
    Seeded,
    /// `assets/scenes`.
    Example,
    /// [`super::outside::hand_written`].
    HandWritten,
}

/// The grid's configurations for `scene`.
pub fn grid(scene: &Scene, quick: bool) -> Vec<(String, Scene)> {
    let segments: &[u32] = if quick { &[16, 64, 256] } else { &[8, 16, 32, 64, 128, 256, 512] };
    let shadowed = scene.lights.iter().any(Light::casts_shadows);
    let shadows: Vec<Option<(u32, u32)>> =
        if shadowed { vec![None, Some((1024, 0)), Some((4096, 0))] } else { vec![None] };
    let mut out = Vec::new();
    for &shadow in &shadows {
        let tag = shadow.map_or(String::new(), |(r, s)| format!(" / shadow {r} pcf {s}"));
        for &n in segments {
            for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Raycast] {
                let name = format!("{n} / {}{tag}", format!("{shading:?}").to_lowercase());
                out.push((name, configured(scene, n, shading, shadow)));
            }
        }
    }
    out
}

/// The grid's points of `scene`, each rendered once for its error and screened for time
/// (medians of `reps`, at most 3; `--quick`, 1).
fn grid_points(renderer: &mut Renderer, scene: &Scene, truth: &Truth, s: &Settings) -> Result<Vec<GridPoint>> {
    let mut points = Vec::new();
    let reps = if s.quick { 1 } else { s.reps.min(3) };
    for (label, config) in grid(scene, s.quick) {
        let (ms, frame) = super::measure(renderer, &config, PlanOptions::default(), Recording::default(), reps)?;
        points.push(GridPoint { label, scene: config, ms, error: truth.error(&frame) });
    }
    Ok(points)
}

/// Runs the proof: per scene its grid, its defaults, its budgeted frames and their optima,
/// each frame's error against `judge`'s truth.
pub fn run(
    renderer: &mut Renderer,
    s: Settings,
    cost: &CostModel,
    judge: &Judge<'_>,
    progress: &dyn Fn(&str),
) -> Result<Proof> {
    let (mut rows, mut unjudged) = (Vec::new(), Vec::new());
    for (family, scene) in proof_scenes(&s)? {
        let start = std::time::Instant::now();
        let Some(truth) = (judge.truth)(&scene)? else {
            progress(&format!("{}: left out ({} does not model it)", scene.name, judge.name));
            unjudged.push(scene.name.clone());
            continue;
        };
        let raycaster = judge.independent.then(|| truth.error(Truth::of(&scene).frame()));
        let scene_rows = scene_rows(renderer, &scene, &s, cost, &truth)?;
        rows.extend(scene_rows.into_iter().map(|r| Row { family, raycaster, ..r }));
        progress(&format!("{} ({:.1} s)", scene.name, start.elapsed().as_secs_f64()));
    }
    Ok(proof(rows, judge.name, unjudged))
}

/// One budget's frames of a scene before the timing rounds.
struct Case {
    e: f64,
    plan: crate::budget::Budget,
    planned: crate::prepare::Prepared,
    error: BudgetError,
    grid: Option<(String, Scene)>,
    optimum: Option<(String, Scene)>,
}

/// One scene's rows: each budget planned, its grid pick and its optimum found, then every
/// frame — defaults at their MSAA and at 1, and per `E` the planned frame, the grid's pick
/// and the optimum — timed in the same interleaved rounds, `s.reps` each.
fn scene_rows(
    renderer: &mut Renderer,
    scene: &Scene,
    s: &Settings,
    cost: &CostModel,
    truth: &Truth,
) -> Result<Vec<Row>> {
    let points = grid_points(renderer, scene, truth, s)?;
    let lights = scene.lights.iter().filter(|l| l.casts_shadows() && !l.is_area()).count();
    let search_reps = if s.quick { 1 } else { s.reps.min(3) };
    let mut search = super::optimum::Search::new(scene, truth, (search_reps, lights), s.quick);
    let mut cases = Vec::new();
    for e in BUDGETS {
        let mut budgeted = scene.clone();
        budgeted.output.max_error = e;
        let planned = renderer.prepare(&budgeted, &Request { cost: *cost, ..Default::default() })?;
        let plan = planned.budget().cloned().ok_or(crate::Error::Internal("a scene with max_error got no budget"))?;
        let error = truth.error(&renderer.draw(&planned, &Recording::default())?.frame);
        let pick = points.iter().filter(|p| p.error.p99 <= e).min_by(|a, b| a.ms.total_cmp(&b.ms));
        let grid = pick.map(|p| (p.label.clone(), p.scene.clone()));
        let optimum = optimum(renderer, &mut search, (&plan, e), pick.map(|p| &p.scene))?;
        cases.push(Case { e, plan, planned, error, grid, optimum });
    }
    let mut one = scene.clone();
    one.output.msaa = 1;
    let prepare = |r: &mut Renderer, s: &Scene| r.prepare(s, &Request::default());
    let defaults = [prepare(renderer, scene)?, prepare(renderer, &one)?];
    let default_p99 = truth.error(&renderer.draw(&defaults[1], &Recording::default())?.frame).p99;
    let mut frames: Vec<crate::prepare::Prepared> = defaults.to_vec();
    for c in &cases {
        frames.push(c.planned.clone());
        for (_, opponent) in c.grid.iter().chain(&c.optimum) {
            frames.push(prepare(renderer, opponent)?);
        }
    }
    let jobs: Vec<(&crate::prepare::Prepared, Recording)> = frames.iter().map(|f| (f, Recording::default())).collect();
    let mut ms = super::interleaved_medians(renderer, &jobs, s.reps)?.into_iter();
    let mut next = || ms.next().unwrap_or(f64::NAN);
    let defaults = Defaults { msaa: scene.output.msaa, ms: next(), ms_at_planner_msaa: next(), p99: default_p99 };
    let mut rows = Vec::new();
    for c in cases {
        let planned_ms = next();
        let mut opponent = |o: Option<(String, Scene)>| o.map(|(label, _)| Opponent { label, ms: next() });
        let (grid, mut optimum) = (opponent(c.grid), opponent(c.optimum));
        // The planned frame is in the candidate space: where it meets E and its rounds timed
        // it faster, it is the best measured frame (conservative: the optimum's time is then a
        // minimum of two medians).
        if let Some(o) = optimum.as_mut().filter(|o| c.error.p99 <= c.e && planned_ms < o.ms) {
            (o.label, o.ms) = (format!("the planner's choice (descent: {})", o.label), planned_ms);
        }
        rows.push(Row {
            scene: scene.name.clone(),
            family: Family::Seeded,
            max_error: c.e,
            met: c.error.p99 <= c.e,
            error: c.error,
            ms: planned_ms,
            optimum,
            grid,
            defaults,
            notes: c.plan.notes.clone(),
            raycaster: None,
        });
    }
    Ok(rows)
}

/// The per-object optimum at `e`: the faster of the descents from the planner's choice and
/// from the grid's pick (`uniform`), as `(label, scene)`.
fn optimum(
    renderer: &mut Renderer,
    search: &mut super::optimum::Search<'_>,
    (plan, e): (&crate::budget::Budget, f64),
    uniform: Option<&Scene>,
) -> Result<Option<(String, Scene)>> {
    use super::optimum::Point;
    let mut starts = vec![Point::of(plan)];
    starts.extend(uniform.map(|u| Point::from_scene(u, plan)));
    let mut best: Option<(Point, f64)> = None;
    for start in starts {
        let found = search.descend(renderer, plan, start, e)?;
        if let Some(f) = found.filter(|f| best.as_ref().is_none_or(|b| f.1 < b.1)) {
            best = Some(f);
        }
    }
    Ok(best.map(|(p, _)| (p.label(), p.scene(search.scene(), plan))))
}

/// The summary of some rows: the share that met `E`, the planner's time over the per-object
/// optimum's (mean, median) and over the uniform grid's (mean, median), each over the rows
/// that have one, and how many rows beat the defaults, at their MSAA and at 1, where the
/// defaults met `E` (of how many).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Rows.
    pub rows: usize,
    /// Share of rows whose p99 met `E` (0 … 1).
    pub met: f64,
    /// Mean of planned ms / optimum ms.
    pub ratio_to_optimum_mean: Option<f64>,
    /// Median of planned ms / optimum ms.
    pub ratio_to_optimum_median: Option<f64>,
    /// Mean of planned ms / grid ms.
    pub ratio_to_grid_mean: Option<f64>,
    /// Median of planned ms / grid ms.
    pub ratio_to_grid_median: Option<f64>,
    /// Rows faster than the defaults at their own MSAA, where those met `E`.
    pub faster_than_defaults: usize,
    /// Rows faster than the defaults at MSAA 1, where those met `E`.
    pub faster_than_defaults_at_msaa_1: usize,
    /// Rows where the defaults met `E`.
    pub defaults_met: usize,
}

/// Mean and median (the upper middle) of `ratios` (`None` where there are none).
fn mean_median(mut ratios: Vec<f64>) -> (Option<f64>, Option<f64>) {
    ratios.sort_by(f64::total_cmp);
    let mean = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    (ratios.first().map(|_| mean), ratios.get(ratios.len() / 2).copied())
}

/// [`Summary`] of `rows`.
pub fn summary(rows: &[Row]) -> Summary {
    let met = rows.iter().filter(|r| r.met).count() as f64 / rows.len().max(1) as f64;
    let ratios = |of: fn(&Row) -> Option<&Opponent>| rows.iter().filter_map(|r| of(r).map(|o| r.ms / o.ms)).collect();
    let (ratio_to_optimum_mean, ratio_to_optimum_median) = mean_median(ratios(|r| r.optimum.as_ref()));
    let (ratio_to_grid_mean, ratio_to_grid_median) = mean_median(ratios(|r| r.grid.as_ref()));
    let over: Vec<&Row> = rows.iter().filter(|r| r.defaults.p99 <= r.max_error).collect();
    Summary {
        rows: rows.len(),
        met,
        ratio_to_optimum_mean,
        ratio_to_optimum_median,
        ratio_to_grid_mean,
        ratio_to_grid_median,
        faster_than_defaults: over.iter().filter(|r| r.ms < r.defaults.ms).count(),
        faster_than_defaults_at_msaa_1: over.iter().filter(|r| r.ms < r.defaults.ms_at_planner_msaa).count(),
        defaults_met: over.len(),
    }
}

/// One budget's [`Summary`] (JSON: the summary's fields beside `max_error`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BudgetSummary {
    /// `E`.
    pub max_error: f64,
    /// Its rows' summary.
    #[serde(flatten)]
    pub summary: Summary,
}

/// What `shade bench budget --json` prints: the summary over all rows and per `E`, then the rows.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Proof {
    /// Who judged whether a frame met `E` ([`Judge::name`]).
    pub judge: String,
    /// The scenes the judge does not model, left out.
    pub unjudged: Vec<String>,
    /// Over every row.
    pub overall: Summary,
    /// Per budget, ascending.
    pub per_e: Vec<BudgetSummary>,
    /// The scenes from outside the calibration's family (examples and hand-written).
    pub outside: Summary,
    /// Every (scene, E).
    pub rows: Vec<Row>,
}

/// The budgets of `rows`, ascending, each once.
fn budgets(rows: &[Row]) -> Vec<f64> {
    let mut budgets: Vec<f64> = rows.iter().map(|r| r.max_error).collect();
    budgets.sort_by(f64::total_cmp);
    budgets.dedup();
    budgets
}

/// The summaries of `rows` ([`Proof`]), judged by `judge`, without the scenes `unjudged`.
pub fn proof(rows: Vec<Row>, judge: &str, unjudged: Vec<String>) -> Proof {
    let per_e = budgets(&rows)
        .into_iter()
        .map(|e| {
            let of: Vec<Row> = rows.iter().filter(|r| r.max_error == e).cloned().collect();
            BudgetSummary { max_error: e, summary: summary(&of) }
        })
        .collect();
    let outside: Vec<Row> =
        rows.iter().filter(|r| matches!(r.family, Family::Example | Family::HandWritten)).cloned().collect();
    Proof { judge: judge.into(), unjudged, overall: summary(&rows), per_e, outside: summary(&outside), rows }
}

/// The table and the summary lines.
pub fn report(proof: &Proof) -> String {
    let mut out = format!(
        "error: p99 over covered interior pixels of the largest channel's unquantised difference \
         from the truth of {}, 8-bit steps; time: median GPU ms, every frame of a scene in the same interleaved \
         rounds; optimum: per-object coordinate descent in the planner's candidate space; grid: the fastest \
         uniform setting meeting E; ray-caster: the product's ray-caster against that truth (p99)\n\n\
         | scene | E | p99 | met | GPU ms | optimum ms | / optimum | grid | grid ms | / grid | defaults ms: own MSAA, 1 (p99) \
         | ray-caster |\n|---|---:|---:|---|---:|---:|---:|---|---:|---:|---:|---:|\n",
        proof.judge
    );
    for r in &proof.rows {
        let cells = |o: &Option<Opponent>| match o {
            Some(o) => (o.label.clone(), format!("{:.2}", o.ms), format!("{:.2}", r.ms / o.ms)),
            None => ("none meets E".into(), "-".into(), "-".into()),
        };
        let ((_, oms, oratio), (grid, gms, gratio)) = (cells(&r.optimum), cells(&r.grid));
        let d = r.defaults;
        let _ = writeln!(
            out,
            "| {} | {} | {:.3} | {} | {:.2} | {oms} | {oratio} | {grid} | {gms} | {gratio} | {:.2}, {:.2} ({:.2}) | {} |",
            r.scene,
            r.max_error,
            r.error.p99,
            if r.met { "yes" } else { "**no**" },
            r.ms,
            d.ms,
            d.ms_at_planner_msaa,
            d.p99,
            r.raycaster.map_or("-".into(), |e| format!("{:.3}", e.p99))
        );
    }
    out += "\n| E | scenes | met | / optimum, mean | median | / grid, mean | median | faster than the defaults \
            (where they meet E): own MSAA | MSAA 1 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    let two = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.2}"));
    let line = |label: String, s: &Summary| {
        format!(
            "| {label} | {} | {:.1} % | {} | {} | {} | {} | {} of {} | {} of {} |\n",
            s.rows,
            100.0 * s.met,
            two(s.ratio_to_optimum_mean),
            two(s.ratio_to_optimum_median),
            two(s.ratio_to_grid_mean),
            two(s.ratio_to_grid_median),
            s.faster_than_defaults,
            s.defaults_met,
            s.faster_than_defaults_at_msaa_1,
            s.defaults_met
        )
    };
    for b in &proof.per_e {
        out += &line(b.max_error.to_string(), &b.summary);
    }
    out += &line("all".into(), &proof.overall);
    out += &line("outside the family".into(), &proof.outside);
    if !proof.unjudged.is_empty() {
        let _ = writeln!(out, "left out ({} does not model them): {}", proof.judge, proof.unjudged.join(", "));
    }
    for r in proof.rows.iter() {
        if let Some(o) = &r.optimum {
            let _ = writeln!(out, "optimum {} E={}: {}", r.scene, r.max_error, o.label);
        }
        for n in &r.notes {
            let _ = writeln!(out, "note {} E={}: {n}", r.scene, r.max_error);
        }
    }
    out
}

/// Calibration: per object and grid configuration of the seeded scenes from `seed`, the
/// scale on the normal's error at which the model's 99th percentile equals the measured one
/// (bisection over 0.01 … 10), per surface and shading frequency — the largest, the 95th and
/// 90th percentiles and the median — what [`crate::budget::model::CALIBRATION`] is set from.
/// Cases under 0.1 steps (the floor) or over 8 (coarser errors saturate the curve) are left
/// out, and the scenes' shadows turned off. `SHADE_CALIBRATE_DEBUG=DIR` writes each case's images and numbers.
pub fn calibrate(renderer: &mut Renderer, s: Settings) -> Result<String> {
    use budget::model::{self, Surface};
    let mut scales: [Vec<f64>; 6] = Default::default();
    let debug = std::env::var_os("SHADE_CALIBRATE_DEBUG");
    let (w, h) = s.size;
    for mut scene in (s.seed..s.seed + s.scenes).map(|k| random_scene(k, w, h)) {
        // Shadow edges are the shadow map's, not the tessellation's: left out.
        scene.lights.iter_mut().filter_map(Light::shadow_mut).for_each(|shadow| shadow.enabled = false);
        let truth = Truth::of(&scene);
        let set = scene.light_set();
        for (_, config) in grid(&scene, s.quick) {
            let frame = renderer.render(&config)?;
            for (i, o) in config.objects.iter().enumerate() {
                let (surface, n) = match o.shape {
                    Shape::Sphere { segments, .. } => (Surface::Sphere, segments),
                    Shape::Torus { segments, .. } => (Surface::Torus, segments),
                    _ => continue,
                };
                let Some(column) =
                    [Shading::Flat, Shading::Gouraud, Shading::Phong].iter().position(|&x| x == o.shading)
                else {
                    continue;
                };
                let measured = truth.object_error(&frame, i);
                if measured.pixels < 50 || !(0.1..8.0).contains(&measured.p99) {
                    continue;
                }
                // The object's own 99th percentile: a spare of 1 %.
                let e = budget::Exposure { spare: 0.01, ..budget::exposure(&config, o, set.clone()) };
                let r = budget::projected_radius(&config, budget::bounds(o));
                let Some(facets) = budget::facets(o, n, r) else { continue };
                let samples = budget::samples(o, e, r, model::GRID);
                let at = |c: f64| samples.raw_error(o.shading, facets, c) + model::FLOOR_STEPS;
                let scale = solve_scale(&at, measured.p99);
                if let Some(dir) = &debug {
                    let dir = std::path::Path::new(dir).join(format!("{}_{i}_{n}_{:?}", scene.name, o.shading));
                    crate::compare::write_report(&dir, &frame, truth.frame())?;
                    let text = format!(
                        "{surface:?} r={r:.0}px measured {measured:?} scale {scale:.3} {:?}\n",
                        samples.exposure()
                    );
                    std::fs::write(dir.join("numbers.txt"), text)
                        .map_err(|source| crate::Error::Io { path: dir.clone(), source })?;
                }
                scales[3 * (surface == Surface::Torus) as usize + column].push(scale);
            }
        }
    }
    let mut out = String::new();
    for (k, c) in scales.iter_mut().enumerate() {
        let name = format!("{} {}", ["sphere", "torus"][k / 3], ["flat", "gouraud", "phong"][k % 3]);
        c.sort_by(f64::total_cmp);
        let at = |q: f64| c.get(((q * c.len() as f64) as usize).min(c.len().saturating_sub(1))).copied().unwrap_or(0.0);
        let _ = writeln!(
            out,
            "{name}: {} samples, scale max {:.3}, p95 {:.3}, p90 {:.3}, median {:.3}",
            c.len(),
            c.last().copied().unwrap_or(0.0),
            at(0.95),
            at(0.9),
            at(0.5)
        );
    }
    out.push_str(&light_list_costs(renderer, s.size)?);
    out.push_str(&shadow_costs(renderer, s.size)?);
    Ok(out)
}

/// What a shadowed light's lookups cost per covered pixel, per shading: one sphere 1.6 in
/// radius, 5 units from the eye (64 segments; ray-cast), lit by `listed_scene`'s directional
/// light with its shadow (256², PCF radius 0, as the planner draws maps) on against off, at
/// `size` and at twice its width and height, interleaved medians of 15 — the per-megapixel
/// slope from the two sizes over the disc's `π r_px²` ([`crate::budget::CostModel`]'s
/// `ms_per_mpx_shadow` and `raycast_ms_per_mpx_shadow`), and what is left at `size` (the
/// map's pass, which interleaved frames redraw, and the pipeline's fixed costs). The sphere
/// fills about half the frame: the first version timed three spheres 0.4 in radius, whose
/// lookups (≈ 0.5 ms) drowned in the medians' noise and gave 117–198 ms/Mpx in one run, −6
/// … 8 in the next.
pub fn shadow_costs(renderer: &mut Renderer, (w, h): (u32, u32)) -> Result<String> {
    let shadings = [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Raycast];
    let sizes = [(w, h), (2 * w, 2 * h)];
    let scenes: Vec<Scene> = shadings
        .iter()
        .flat_map(|&s| sizes.iter().flat_map(move |&z| [false, true].map(|on| shadowed_scene(s, z, on))))
        .collect();
    let frames =
        scenes.iter().map(|s| super::prepare(renderer, s, PlanOptions::default())).collect::<Result<Vec<_>>>()?;
    let jobs: Vec<(&crate::prepare::Prepared, Recording)> = frames.iter().map(|f| (f, Recording::default())).collect();
    let ms = super::interleaved_medians(renderer, &jobs, 15)?;
    let mpx = |z: usize| {
        let r_px = budget::projected_radius(&scenes[2 * z], (DVec3::ZERO, SHADOW_SPHERE));
        std::f64::consts::PI * r_px * r_px / 1e6
    };
    let mut out = String::new();
    for (k, shading) in shadings.iter().enumerate() {
        let delta = |z: usize| ms[2 * (sizes.len() * k + z) + 1] - ms[2 * (sizes.len() * k + z)];
        let per_mpx = (delta(1) - delta(0)) / (mpx(1) - mpx(0));
        let _ = writeln!(
            out,
            "a shadowed light, {shading:?}: {per_mpx:.1} ms/Mpx, {:.3} ms besides ({:.3} and {:.3} ms more than unshadowed \
             over {:.3} and {:.3} Mpx)",
            delta(0) - per_mpx * mpx(0),
            delta(0),
            delta(1),
            mpx(0),
            mpx(1)
        );
    }
    Ok(out)
}

/// The radius of [`shadow_costs`]' sphere.
const SHADOW_SPHERE: f64 = 1.6;

/// [`shadow_costs`]' scene: [`listed_scene`] with one sphere [`SHADOW_SPHERE`] in radius at
/// the origin (64 segments), its directional light's shadow (256², PCF radius 0) on where `on`.
fn shadowed_scene(shading: Shading, size: (u32, u32), on: bool) -> Scene {
    let mut scene = listed_scene(size, shading, false);
    scene.objects.truncate(1);
    let sphere = &mut scene.objects[0];
    sphere.shape = Shape::Sphere { radius: SHADOW_SPHERE, segments: 64, rings: 32 };
    sphere.transform = Transform::default();
    let shadow = Shadow { enabled: on, resolution: 256, softness: 0 };
    scene.lights.iter_mut().filter_map(Light::shadow_mut).for_each(|s| *s = shadow);
    scene
}

/// What a light list costs per object and shading: three spheres 0.4 in radius lit by a
/// directional light, with one spot light added against without, interleaved medians of 15
/// ([`crate::budget::cost`]'s `*_ms_per_list`): as planned (Gouraud and ray-cast objects read
/// the whole arrays where their list drops only exact zeros: [`crate::plan::lights::reads_arrays`])
/// and with the lists read (`arrays_for_exact_lists` off), in the same rounds.
pub fn light_list_costs(renderer: &mut Renderer, size: (u32, u32)) -> Result<String> {
    let shadings = [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Raycast];
    let scenes: Vec<Scene> =
        shadings.iter().flat_map(|&s| [listed_scene(size, s, false), listed_scene(size, s, true)]).collect();
    let listed = PlanOptions { arrays_for_exact_lists: false, ..PlanOptions::default() };
    let frames = [PlanOptions::default(), listed]
        .iter()
        .flat_map(|&options| scenes.iter().map(move |s| (s, options)))
        .map(|(s, options)| super::prepare(renderer, s, options))
        .collect::<Result<Vec<_>>>()?;
    let jobs: Vec<(&crate::prepare::Prepared, Recording)> = frames.iter().map(|f| (f, Recording::default())).collect();
    let ms = super::interleaved_medians(renderer, &jobs, 15)?;
    let per = |k: usize| (ms[2 * k + 1] - ms[2 * k]) / 3.0;
    let line = |what: &str, o: usize| {
        format!(
            "a light list, ms per object ({what}): flat {:.3}, gouraud {:.3}, phong {:.3}, ray-cast {:.3}\n",
            per(o),
            per(o + 1),
            per(o + 2),
            per(o + 3)
        )
    };
    Ok(line("as planned", 0) + &line("lists read", 4))
}

/// [`light_list_costs`]' scene: three spheres shaded `shading`, a directional light and,
/// where `spot`, a spot light.
fn listed_scene((w, h): (u32, u32), shading: Shading, spot: bool) -> Scene {
    let mut scene = Scene::new("listed", Camera::looking_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO));
    (scene.output.width, scene.output.height, scene.output.msaa) = (w, h, 1);
    let m = scene.add_material("m", Material::phong(DVec3::splat(0.5), DVec3::splat(0.5), 32.0));
    for k in 0..3 {
        let t = Transform { translate: DVec3::new(-1.5 + 1.5 * k as f64, 0.0, 0.0), ..Default::default() };
        let mut o = Object::new(Shape::Sphere { radius: 0.4, segments: 16, rings: 8 }, m, t);
        o.shading = shading;
        scene.objects.push(o);
    }
    let (shadow, color) = (Shadow::default(), DVec3::ONE);
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow,
        direction: -DVec3::ONE,
        color,
        intensity: 1.0,
    });
    if spot {
        scene.lights.push(Light::Spot {
            shadow,
            position: DVec3::new(-1.0, 2.0, 3.0),
            direction: DVec3::new(0.3, -2.0, -3.0),
            cutoff_deg: 30.0,
            exponent: 5.0,
            color,
            intensity: 10.0,
            range: None,
            inner_cutoff_deg: None,
            radius: 0.0,
        });
    }
    scene
}

/// The scale `c` in 0.01 … 10 at which `at(c)` (rising in `c`) reaches `measured`: bisection
/// on `log c`.
fn solve_scale(at: &dyn Fn(f64) -> f64, measured: f64) -> f64 {
    let (mut lo, mut hi) = (0.01f64.ln(), 10f64.ln());
    for _ in 0..24 {
        let mid = (lo + hi) / 2.0;
        if at(mid.exp()) < measured { lo = mid } else { hi = mid }
    }
    hi.exp()
}
