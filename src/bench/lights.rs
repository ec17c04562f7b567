//! `shade bench lights`: what many lights cost. One 30 × 30 floor under N ranged point
//! lights on a grid (range 1: each reaches a small patch), N = 16 … 4 096, at 1280×720,
//! side by side in one run: the clustered light lists, the tiled (2-D) Forward+ lists (one
//! depth slice), the one floor's per-object list (every light, with its range window; within
//! the uniform arrays), per-object lists on the floor split into tiles (as an engine without
//! clusters culls: each tiling of [`tilings`], the fastest reported), and the minimal
//! hand-written Phong loop over every light with the range window (tested to draw the same
//! image; up to [`MINIMAL_MAX_LIGHTS`]). Prints the ratio t(1 024)/t(16) of the clustered frame and the CPU time of the cluster
//! assignment; then the constant-density sweep to 100 000 lights ([`super::density`]).

use super::interleaved_medians;
use crate::error::Result;
use crate::gpu::{Probe, Recording, Renderer};
use crate::plan::clusters::depth_range;
use crate::plan::{ClusterGrid, Drawn, LightReach, PlanOptions};
use crate::prepare::Prepared;
use crate::scene::{Scene, Shading};
use glam::DVec3;
use std::fmt::Write;
use std::time::Instant;

pub use crate::scene::generate::FLOOR;

/// What to run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Image size.
    pub width: u32,
    /// Image size.
    pub height: u32,
    /// GPU repetitions per point (the median is kept).
    pub reps: usize,
    /// Fewer light counts (16, 256, 1 024).
    pub quick: bool,
}

/// One light count, each configuration's median milliseconds per frame.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// Point lights in the scene.
    pub lights: u32,
    /// Clustered light lists.
    pub clustered_ms: f64,
    /// Tiled (2-D) Forward+: the same tiles, one depth slice.
    pub tiled_ms: f64,
    /// The one floor's per-object list (`None` past the uniform arrays, which are always clustered).
    pub per_object_ms: Option<f64>,
    /// Per-object lists on the floor split into tiles, each tiling tried ([`tilings`]; those
    /// whose lists fit the objects' slots).
    pub tiled_floors: Vec<TiledFloor>,
    /// The minimal windowed Phong loop over every light (`None` past [`MINIMAL_MAX_LIGHTS`]).
    pub minimal_ms: Option<f64>,
    /// CPU time of the cluster assignment (median of the repetitions).
    pub assignment_ms: f64,
    /// Lights a pixel of the floor evaluates through its cluster, on average.
    pub mean_pixel_lights: f64,
    /// Lights the most crowded cluster on the floor lists.
    pub max_pixel_lights: u32,
    /// Lights whose range reaches a pixel of the floor, on average (what a perfect list holds).
    pub mean_reaching_lights: f64,
    /// Whether the GPU times are timestamps (else wall time).
    pub gpu_timestamps: bool,
}

impl Row {
    /// The fastest tiling of the floor: the per-object baseline an engine would pick.
    pub fn best_tiled_floor(&self) -> Option<&TiledFloor> {
        self.tiled_floors.iter().min_by(|a, b| a.ms.total_cmp(&b.ms))
    }
}

/// The floor split into `tiles × tiles` objects, each evaluating its own list.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TiledFloor {
    /// Tiles per side.
    pub tiles: u32,
    /// Median ms per frame.
    pub ms: f64,
    /// Lights a shaded pixel evaluates through its tile's list, on average.
    pub listed: f64,
}

/// The floor's tilings for the per-object baseline, tiles per side.
pub fn tilings(quick: bool) -> Vec<u32> {
    if quick { vec![16, 32] } else { vec![8, 16, 32, 64] }
}

/// The most lights the minimal loop is timed with (every pixel loops over all of them).
pub const MINIMAL_MAX_LIGHTS: u32 = 1024;

/// The floor under `lights` point lights of range 1 at height 0.3, on a square grid
/// (`lights` is rounded down to a square), seen from above and in front
/// ([`crate::scene::generate::lit_floor`]).
pub fn floor_scene(lights: u32, width: u32, height: u32) -> Scene {
    crate::scene::generate::lit_floor(lights, 1.0, width, height)
}

/// The light counts measured (squares; 121 the largest within the uniform arrays).
pub fn counts(quick: bool) -> Vec<u32> {
    if quick { vec![16, 256, 1024] } else { vec![16, 64, 121, 256, 1024, 4096] }
}

/// Median CPU milliseconds of assigning `frame`'s lights to its clusters, and the grid.
fn assignment(frame: &Prepared, reps: usize) -> (f64, ClusterGrid) {
    let (scene, set) = (frame.scene(), &frame.plan().lights);
    let reach = LightReach::ranges(set);
    let size = (scene.output.width, scene.output.height);
    let mut times = Vec::new();
    let mut grid = None;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let depths = depth_range(&scene.camera, frame.bounds());
        let drawn: Vec<Drawn<'_>> = (scene.objects.iter().zip(frame.meshes()))
            .map(|(o, m)| Drawn { mesh: &m.mesh, model: o.transform.matrix(), hull: o.shading == Shading::Raycast })
            .collect();
        grid = Some(ClusterGrid::new(&scene.camera, size, depths, (set, &reach), &drawn));
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], grid.unwrap_or_else(|| unreachable!("one repetition at least")))
}

/// Over every 4th pixel's centre in each direction that sees the floor (the ray meets
/// `y = 0` within the floor): the mean and largest length of its cluster's list, and the
/// mean count of lights whose range reaches the point.
fn floor_lists(frame: &Prepared, grid: &ClusterGrid) -> (f64, u32, f64) {
    let scene = frame.scene();
    let (w, h) = (scene.output.width, scene.output.height);
    let inverse = scene.camera.view_projection(w, h).inverse();
    let points = &frame.plan().lights.points;
    let (mut pixels, mut listed, mut most, mut reaching) = (0u64, 0u64, 0u32, 0u64);
    for y in (0..h).step_by(4) {
        for x in (0..w).step_by(4) {
            let ndc = |p: u32, n: u32| (p as f64 + 0.5) / n as f64 * 2.0 - 1.0;
            let (nx, ny) = (ndc(x, w), -ndc(y, h));
            let a = inverse.project_point3(DVec3::new(nx, ny, 0.0));
            let b = inverse.project_point3(DVec3::new(nx, ny, 1.0));
            let t = a.y / (a.y - b.y);
            let p = a + (b - a) * t;
            if !(t > 0.0 && p.x.abs() <= FLOOR / 2.0 && p.z.abs() <= FLOOR / 2.0) {
                continue;
            }
            let (list, _) = grid.lights_at(p);
            pixels += 1;
            listed += list.len() as u64;
            most = most.max(list.len() as u32);
            reaching += points.iter().filter(|l| l.position.distance_squared(p) < l.range * l.range).count() as u64;
        }
    }
    let n = pixels.max(1) as f64;
    (listed as f64 / n, most, reaching as f64 / n)
}

/// A configuration of the floor's table.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Config {
    Clustered,
    Tiled,
    PerObject,
    TiledFloor(u32),
    Minimal,
}

/// The frames of one scene, each configuration's, those that apply at its light count.
fn configurations(renderer: &mut Renderer, scene: &Scene, quick: bool) -> Result<Vec<(Config, Prepared, Recording)>> {
    let per_object = PlanOptions { clusters: false, ..Default::default() };
    let unculled = PlanOptions { cull_lights: false, clusters: false, ..Default::default() };
    let tiled = PlanOptions { depth_slices: false, ..Default::default() };
    let plain = Recording::default();
    let clustered = super::prepare(renderer, scene, PlanOptions::default())?;
    let uniform = !clustered.plan().features.storage_lights;
    let n = clustered.plan().lights.points.len() as u32;
    let mut frames =
        vec![(Config::Clustered, clustered, plain), (Config::Tiled, super::prepare(renderer, scene, tiled)?, plain)];
    if uniform {
        frames.push((Config::PerObject, super::prepare(renderer, scene, per_object)?, plain));
    }
    for k in tilings(quick) {
        let frame = super::prepare(renderer, &crate::scene::generate::tiled_floor(scene.clone(), k), per_object)?;
        // Lists past an object's slots are clustered instead (or, where clustering fails,
        // loop over the whole arrays): no per-object baseline there.
        let f = &frame.plan().features;
        if f.object_lists || !f.storage_lights && !f.clustered {
            frames.push((Config::TiledFloor(k), frame, plain));
        }
    }
    if n <= MINIMAL_MAX_LIGHTS {
        let minimal = Recording { probe: Probe::MinimalWindowed, ..Default::default() };
        frames.push((Config::Minimal, super::prepare(renderer, scene, unculled)?, minimal));
    }
    Ok(frames)
}

/// Measures every light count, every configuration interleaved with the others (one
/// render of each per round, see [`interleaved_medians`]).
fn floor_rows(renderer: &mut Renderer, s: Settings) -> Result<Vec<Row>> {
    let scenes: Vec<Scene> = counts(s.quick).into_iter().map(|n| floor_scene(n, s.width, s.height)).collect();
    let frames: Vec<_> = scenes.iter().map(|scene| configurations(renderer, scene, s.quick)).collect::<Result<_>>()?;
    let jobs: Vec<(&Prepared, Recording)> = frames.iter().flatten().map(|(_, f, r)| (f, *r)).collect();
    let times = interleaved_medians(renderer, &jobs, s.reps)?;
    let gpu_timestamps = renderer.draw(&frames[0][0].1, &Recording::timed())?.gpu_ms.is_some();
    let mut times = times.into_iter();
    let mut rows = Vec::new();
    for configs in &frames {
        let timed: Vec<(Config, &Prepared, f64)> =
            configs.iter().map(|(c, f, _)| (*c, f, times.next().unwrap_or(f64::NAN))).collect();
        let of = |want: Config| timed.iter().find(|(c, ..)| *c == want).map(|(_, _, t)| *t);
        let tiled_floors = timed.iter().filter_map(|&(c, f, ms)| match c {
            Config::TiledFloor(tiles) => {
                Some(TiledFloor { tiles, ms, listed: f.list_stats(16).map_or(0.0, |l| l.listed) })
            }
            _ => None,
        });
        let frame = &configs[0].1;
        let (assignment_ms, grid) = assignment(frame, s.reps);
        let (mean_pixel_lights, max_pixel_lights, mean_reaching_lights) = floor_lists(frame, &grid);
        rows.push(Row {
            lights: frame.plan().lights.points.len() as u32,
            clustered_ms: of(Config::Clustered).unwrap_or(f64::NAN),
            tiled_ms: of(Config::Tiled).unwrap_or(f64::NAN),
            per_object_ms: of(Config::PerObject),
            tiled_floors: tiled_floors.collect(),
            minimal_ms: of(Config::Minimal),
            assignment_ms,
            mean_pixel_lights,
            max_pixel_lights,
            mean_reaching_lights,
            gpu_timestamps,
        });
    }
    Ok(rows)
}

fn ms(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.3}"))
}

/// The clustered frame's time at `n` lights over its time at `m`, where both were measured.
pub fn ratio(rows: &[Row], n: u32, m: u32) -> Option<f64> {
    let t = |k: u32| rows.iter().find(|r| r.lights == k).map(|r| r.clustered_ms);
    Some(t(n)? / t(m)?)
}

/// What `shade bench lights` measured: the floor's rows and the constant-density sweep.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// The floor under N = 16 … 4 096 lights of range 1, every configuration.
    pub rows: Vec<Row>,
    /// N = 1 024 … 100 000 at constant lights per pixel, and the 100 000-light sphere.
    pub density: Vec<super::density::DensityRow>,
}

/// Measures the floor's configurations, then the constant-density sweep.
pub fn run(renderer: &mut Renderer, s: Settings) -> Result<Report> {
    let rows = floor_rows(renderer, s)?;
    let density = super::density::run(renderer, (s.width, s.height), s.reps, s.quick)?;
    Ok(Report { rows, density })
}

/// Both tables: [`floor_report`] and [`super::density::report`].
pub fn report(report: &Report, s: &Settings) -> String {
    floor_report(&report.rows, s) + &super::density::report(&report.density)
}

/// The table, the ratio `t(1024)/t(16)` and the assignment time of the largest count.
pub fn floor_report(rows: &[Row], s: &Settings) -> String {
    let clock = if rows.first().is_some_and(|r| r.gpu_timestamps) { "GPU timestamps" } else { "wall time" };
    let mut out = format!(
        "one {FLOOR} x {FLOOR} floor, N point lights of range 1 on a grid, {}x{}, median ms per \
         frame ({clock}) of {} rounds, every configuration once per round\n\n",
        s.width, s.height, s.reps
    );
    out += "| lights | clustered | tiled (2-D) | per-object list, one floor | per-object lists, tiled floor (fastest \
            tiling: ms, tiles, listed per pixel) | minimal windowed loop | assignment (CPU) | lights per pixel: listed \
            mean / max, reaching |\n";
    out += "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for r in rows {
        let floor = r
            .best_tiled_floor()
            .map_or_else(|| "-".into(), |t| format!("{:.3} ({}x{}, {:.2})", t.ms, t.tiles, t.tiles, t.listed));
        let _ = writeln!(
            out,
            "| {} | {:.3} | {:.3} | {} | {floor} | {} | {:.3} | {:.2} / {}, {:.2} |",
            r.lights,
            r.clustered_ms,
            r.tiled_ms,
            ms(r.per_object_ms),
            ms(r.minimal_ms),
            r.assignment_ms,
            r.mean_pixel_lights,
            r.max_pixel_lights,
            r.mean_reaching_lights
        );
    }
    if let Some(q) = ratio(rows, 1024, 16) {
        let _ = writeln!(out, "\nratio t(1024)/t(16) clustered: {q:.2}x (goal <= 2x)");
    }
    for r in rows {
        let against = |name: &str, t: Option<f64>| t.map(|t| format!("{:.2}x faster than {name}", t / r.clustered_ms));
        let baselines = [
            against("the tiled floor's per-object lists", r.best_tiled_floor().map(|t| t.ms)),
            against("the windowed minimal loop", r.minimal_ms),
            against("the tiled (2-D) lists", Some(r.tiled_ms)),
        ];
        let said: Vec<String> = baselines.into_iter().flatten().collect();
        let _ = writeln!(out, "at {} lights: clustered {}", r.lights, said.join(", "));
    }
    if let Some(r) = rows.last() {
        let _ = writeln!(out, "cluster assignment of {} lights: {:.3} ms on the CPU", r.lights, r.assignment_ms);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_has_the_lights_asked_for_on_it() {
        for n in counts(false) {
            let scene = floor_scene(n, 64, 36);
            let points = scene.light_set().points;
            assert_eq!(points.len(), n as usize);
            let half = FLOOR / 2.0;
            assert!(points.iter().all(|p| p.position.x.abs() < half && p.position.z.abs() < half && p.range == 1.0));
        }
    }
}
