//! The constant-density sweep of `shade bench lights`: N lights of range r = √(1024 / N)
//! over the bench floor ([`lit_floor`]), so N π r² — the lights that reach a point, on
//! average — stays what it is at N = 1 024 while N grows to 100 000; and the twin of Bevy's
//! `many_lights` ([`light_sphere`]). If a frame's cost followed the lights that reach its
//! pixels, the time would stay flat; the ratio t(100 000)/t(1 024) (assignment included)
//! says how far from that it is.

use super::interleaved_medians;
use crate::error::Result;
use crate::gpu::{Recording, Renderer};
use crate::plan::{Assignment, PlanOptions};
use crate::prepare::{Prepared, Request};
use crate::scene::Scene;
use crate::scene::generate::{light_sphere, lit_floor};
use std::time::Instant;

/// One scene of the sweep: medians of the repetitions, and its lights per shaded pixel.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DensityRow {
    /// The scene (`lit_floor` or `light_sphere`).
    pub scene: String,
    /// Point lights.
    pub lights: u32,
    /// Their range, world units.
    pub range: f64,
    /// The clustered frame on the GPU, ms (interleaved with the other scenes).
    pub frame_ms: f64,
    /// Preparing the frame on the CPU, ms: validation, light set, plan with the cluster
    /// assignment (the meshes cached, as from the second frame on).
    pub prepare_ms: f64,
    /// The same frame with its lists built on the GPU ([`Assignment::Gpu`]; the same image,
    /// tested), ms: the assignment's passes alone (wall time, submitted and waited for), and
    /// the CPU preparation (the grid laid out and the assignment's input, no lists).
    pub gpu_lists: (f64, f64),
    /// The tile side the plan chose, pixels.
    pub tile_px: u32,
    /// Lights a shaded pixel evaluates, on average (every 16th pixel's point, each way).
    pub listed: f64,
    /// Lights whose range holds that point, on average: what a perfect list holds.
    pub reaching: f64,
}

impl DensityRow {
    /// What a frame costs, assignment included: GPU frame plus CPU preparation, ms.
    pub fn total_ms(&self) -> f64 {
        self.frame_ms + self.prepare_ms
    }

    /// [`DensityRow::total_ms`] with the lists built on the GPU: the same forward pass, the
    /// assignment's passes, the lighter preparation.
    pub fn gpu_lists_total_ms(&self) -> f64 {
        self.frame_ms + self.gpu_lists.0 + self.gpu_lists.1
    }
}

/// The light counts of the sweep (squares, as the floor's grid rounds to them).
pub fn counts(quick: bool) -> Vec<u32> {
    if quick { vec![1024, 16384, 99856] } else { vec![1024, 4096, 16384, 65536, 99856] }
}

/// Measures the sweep's floors and the 100 000-light sphere at `size`'s width and height for
/// the floors (the sphere at its own 1024 × 768), `reps` rounds each.
pub fn run(renderer: &mut Renderer, (width, height): (u32, u32), reps: usize, quick: bool) -> Result<Vec<DensityRow>> {
    let mut scenes: Vec<(Scene, f64)> = counts(quick)
        .into_iter()
        .map(|n| {
            let range = (1024.0 / n as f64).sqrt();
            (lit_floor(n, range, width, height), range)
        })
        .collect();
    scenes.push((light_sphere(100_000, 1), 0.3));
    // Each scene with its lists built on the CPU, then on the GPU.
    let requests = [Assignment::Cpu, Assignment::Gpu]
        .map(|assignment| Request::from(PlanOptions { assignment, ..Default::default() }));
    let median = |mut t: Vec<f64>| {
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    };
    let mut frames = Vec::new();
    let mut times = Vec::new();
    for (scene, _) in &scenes {
        // Interleaved: the CPU's preparation, the GPU's, its lists' passes.
        let mut t = [(); 3].map(|_| Vec::new());
        let mut last = None;
        for _ in 0..reps.max(1) {
            let mut prepared = Vec::new();
            for (request, t) in requests.iter().zip(&mut t) {
                let start = Instant::now();
                prepared.push(renderer.prepare(scene, request)?);
                t.push(start.elapsed().as_secs_f64() * 1e3);
            }
            let gpu = renderer.time_gpu_lists(&prepared[1])?;
            t[2].push(gpu.ok_or(crate::error::Error::Internal("the GPU did not take the lists"))?);
            last = prepared.into_iter().next();
        }
        frames.push(last.ok_or(crate::error::Error::Internal("no repetition"))?);
        times.push(t.map(median));
    }
    let jobs: Vec<(&Prepared, Recording)> = frames.iter().map(|f| (f, Recording::default())).collect();
    let frame_ms = interleaved_medians(renderer, &jobs, reps)?;
    let rows = scenes.iter().zip(&frames).zip(frame_ms.into_iter().zip(times));
    Ok(rows
        .map(|(((scene, range), frame), (frame_ms, [prepare_ms, gpu_prepare_ms, gpu_ms]))| {
            let stats = frame.list_stats(16).unwrap_or_default();
            DensityRow {
                scene: scene.name.clone(),
                lights: frame.plan().lights.points.len() as u32,
                range: *range,
                frame_ms,
                prepare_ms,
                gpu_lists: (gpu_ms, gpu_prepare_ms),
                tile_px: frame.plan().clusters.as_ref().map_or(0, |g| g.tile_px),
                listed: stats.listed,
                reaching: stats.reaching,
            }
        })
        .collect())
}

/// The sweep's table and the ratio t(100 000)/t(1 024), assignment included.
pub fn report(rows: &[DensityRow]) -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "\nconstant lights per pixel: N lights of range sqrt(1024 / N) over the same floor (N pi r^2 constant), \
         and Bevy's many_lights twin; lists built on the CPU, and on the GPU (the assignment's passes alone, wall \
         time)\n\n| scene | lights | range | frame (GPU) | prepare (CPU) | total | lists on the GPU: assignment, \
         prepare, total | tile | lights per pixel: listed, reaching |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {:.3} | {:.2} | {:.2} | {:.2} | {:.2}, {:.2}, {:.2} | {} px | {:.2}, {:.2} |",
            r.scene,
            r.lights,
            r.range,
            r.frame_ms,
            r.prepare_ms,
            r.total_ms(),
            r.gpu_lists.0,
            r.gpu_lists.1,
            r.gpu_lists_total_ms(),
            r.tile_px,
            r.listed,
            r.reaching
        );
    }
    let floors: Vec<&DensityRow> = rows.iter().filter(|r| r.scene == "many_lights_floor").collect();
    if let (Some(first), Some(last)) = (floors.first(), floors.last()) {
        let _ = writeln!(
            out,
            "\nratio t({})/t({}) at constant lights per pixel, assignment included: {:.2}x (goal <= 1.5x; frame only \
             {:.2}x; lists on the GPU {:.2}x); the limit: lights listed per pixel {:.2} -> {:.2} while {:.2} -> {:.2} \
             reach",
            last.lights,
            first.lights,
            last.total_ms() / first.total_ms(),
            last.frame_ms / first.frame_ms,
            last.gpu_lists_total_ms() / first.gpu_lists_total_ms(),
            first.listed,
            last.listed,
            first.reaching,
            last.reaching
        );
    }
    out
}
