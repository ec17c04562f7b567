//! `shade bench …`: every benchmark on one headless renderer, the adapter named once.

use clap::Subcommand;
use shade::budget::CostModel;
use shade::{Error, Renderer, Result, Scene, bench};
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Accuracy against time: tessellation, shading, specular model, MSAA vs the ray-caster.
    Accuracy {
        /// Fewer configurations and a smaller image (under a minute).
        #[arg(long)]
        quick: bool,
        /// Output folder for accuracy.csv, accuracy.md and accuracy.png.
        #[arg(long, default_value = "accuracy")]
        out: PathBuf,
        /// Timed repetitions per configuration.
        #[arg(long, default_value_t = 5)]
        reps: usize,
    },
    /// Batch rendering (encode and write overlapped) against rendering alone.
    Batch {
        /// Orbit frames.
        #[arg(long, default_value_t = 100)]
        frames: u32,
        /// Frame width.
        #[arg(long, default_value_t = 1280)]
        width: u32,
        /// Frame height.
        #[arg(long, default_value_t = 720)]
        height: u32,
        /// Folder for the frames (default: a temporary folder, removed afterwards).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Frame time against light count, resolution and triangle count, with slopes, the
    /// adapter's floor (trivial shader, empty pass), a minimal Phong loop and the CPU reference.
    Scaling {
        /// Fewer points and smaller images (well under a minute).
        #[arg(long)]
        quick: bool,
        /// Timed repetitions per point (median reported).
        #[arg(long, default_value_t = 5)]
        reps: usize,
        /// Skip timing the CPU rasteriser.
        #[arg(long)]
        no_cpu: bool,
        /// Print JSON instead of the tables.
        #[arg(long)]
        json: bool,
        /// Write the error budget's cost model fitted to the sweeps (the triangle and pixel slopes;
        /// the rest from `--cost-model` or lavapipe's) to FILE, for `--cost-model FILE`.
        #[arg(long, value_name = "FILE")]
        write_cost_model: Option<PathBuf>,
    },
    /// Rendering to an error budget: planned frames against the per-object optimum and the
    /// fastest uniform grid configuration meeting each E, on the reference scenes, seeded random
    /// ones, the example scenes and hand-written ones, all timed in interleaved rounds.
    Budget {
        /// Seeded random scenes besides the three reference scenes.
        #[arg(long, default_value_t = 20)]
        scenes: u64,
        /// First seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Frame width.
        #[arg(long, default_value_t = 320)]
        width: u32,
        /// Frame height.
        #[arg(long, default_value_t = 240)]
        height: u32,
        /// Timed repetitions per render (median reported).
        #[arg(long, default_value_t = 5)]
        reps: usize,
        /// A smaller grid (16, 64, 256 segments) and search (8 … 256 segments, maps 256 and
        /// 1024), screening medians of 1, at most 5 seeded scenes, no many_lights.
        #[arg(long)]
        quick: bool,
        /// Print the error models' calibration ratios instead (seeded scenes from --seed).
        #[arg(long)]
        calibrate: bool,
        /// Print the summary (overall, per E, outside the family) and the rows as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Many lights: one floor under N = 16 … 4096 ranged point lights, clustered lists
    /// against the per-object list and the minimal loop, and the CPU assignment time.
    Lights {
        /// Frame width.
        #[arg(long, default_value_t = 1280)]
        width: u32,
        /// Frame height.
        #[arg(long, default_value_t = 720)]
        height: u32,
        /// Timed repetitions per configuration (median reported).
        #[arg(long, default_value_t = 7)]
        reps: usize,
        /// Light counts 16, 256 and 1024 only.
        #[arg(long)]
        quick: bool,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Shadows at scale: 256 shadow views over a turntable (maps kept while static, every map
    /// drawn every frame, none), and the long street with one map against four cascades.
    Shadows {
        /// Timed rounds (median reported).
        #[arg(long, default_value_t = 7)]
        reps: usize,
        /// A smaller yard image and at most 5 rounds.
        #[arg(long)]
        quick: bool,
        /// Print JSON instead of the tables.
        #[arg(long)]
        json: bool,
    },
    /// Area lights: a rect light's cost per shaded pixel against a point light's, and its LTC
    /// evaluation against the rect sampled by 1 to 256 spot lights, each against a converged image.
    Area {
        /// Timed rounds (median reported).
        #[arg(long, default_value_t = 9)]
        reps: usize,
        /// 320x200 and grids to 8x8.
        #[arg(long)]
        quick: bool,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Specialised pipelines and light culling against the all-features shader.
    Specialize {
        /// Frame width.
        #[arg(long, default_value_t = 1280)]
        width: u32,
        /// Frame height.
        #[arg(long, default_value_t = 720)]
        height: u32,
        /// Timed repetitions per configuration (median reported).
        #[arg(long, default_value_t = 9)]
        reps: usize,
        /// Print JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
}

/// What a benchmark prints: its report as text, or its rows as JSON.
fn output<T: serde::Serialize>(json: bool, rows: &T, text: impl FnOnce(&T) -> String) -> String {
    if json { serde_json::to_string_pretty(rows).unwrap_or_default() + "\n" } else { text(rows) }
}

impl BenchCommand {
    fn json(&self) -> bool {
        use BenchCommand::*;
        match self {
            Scaling { json, .. } | Budget { json, .. } | Lights { json, .. } | Specialize { json, .. } => *json,
            Shadows { json, .. } | Area { json, .. } => *json,
            Accuracy { .. } | Batch { .. } => false,
        }
    }

    /// The one table of benchmarks: each runs on `renderer` and returns what it prints.
    fn run(self, renderer: &mut Renderer, adapter: &str, cost: &CostModel) -> Result<String> {
        use BenchCommand::*;
        match self {
            Accuracy { quick, out, reps } => accuracy(renderer, adapter, quick, &out, reps),
            Batch { frames, width, height, out } => batch(renderer, frames, (width, height), out),
            Scaling { quick, reps, no_cpu, json, write_cost_model } => {
                let reps = if quick { reps.min(3) } else { reps };
                let sweeps = bench::scaling::run(renderer, bench::scaling::Settings { quick, reps, cpu: !no_cpu })?;
                if let Some(path) = &write_cost_model {
                    let fitted = bench::scaling::cost_model(&sweeps, cost)
                        .ok_or(Error::Conflict("the sweeps give no cost model (too few points were measured)"))?;
                    std::fs::write(path, fitted.to_toml())
                        .map_err(|source| Error::Io { path: path.clone(), source })?;
                }
                Ok(output(json, &sweeps, |s| bench::scaling::report(s)))
            }
            Budget { scenes, seed, width, height, reps, quick, calibrate, json } => {
                let settings = bench::budget::Settings { scenes, seed, size: (width, height), reps, quick };
                if calibrate {
                    return bench::budget::calibrate(renderer, settings);
                }
                let judge = bench::budget::Judge::raycaster();
                let proof = bench::budget::run(renderer, settings, cost, &judge, &|name| eprintln!("{name}"))?;
                Ok(output(json, &proof, bench::budget::report))
            }
            Lights { width, height, reps, quick, json } => {
                let settings = bench::lights::Settings { width, height, reps, quick };
                let rows = bench::lights::run(renderer, settings)?;
                Ok(output(json, &rows, |r| bench::lights::report(r, &settings)))
            }
            Shadows { reps, quick, json } => {
                let report = bench::shadow_scale::run(renderer, bench::shadow_scale::Settings { reps, quick })?;
                Ok(output(json, &report, bench::shadow_scale::report))
            }
            Area { reps, quick, json } => {
                let report = bench::area::run(renderer, quick, reps)?;
                Ok(output(json, &report, bench::area::report))
            }
            Specialize { width, height, reps, json } => {
                let rows = bench::specialize(renderer, width, height, reps)?;
                Ok(output(json, &rows, |r| bench::specialize_report(r)))
            }
        }
    }
}

/// Runs one benchmark on a new headless renderer; the adapter is named once, first (not in
/// JSON output).
pub fn run(which: BenchCommand, cost: &CostModel) -> Result<()> {
    let mut renderer = Renderer::headless()?;
    let info = renderer.context().adapter.get_info();
    let adapter = format!("{} ({})", info.name, info.driver_info);
    if !which.json() {
        println!("adapter: {adapter}");
    }
    print!("{}", which.run(&mut renderer, &adapter, cost)?);
    Ok(())
}

fn accuracy(renderer: &mut Renderer, adapter: &str, quick: bool, out: &std::path::Path, reps: usize) -> Result<String> {
    let reps = if quick { reps.min(3) } else { reps };
    let (rows, cpu) = bench::accuracy::run(renderer, bench::accuracy::Settings { quick, reps })?;
    let shadows = bench::shadows::run(renderer, quick, reps)?;
    bench::accuracy::write(out, &rows, &cpu, &shadows, adapter)?;
    let front = bench::accuracy::pareto(&rows);
    bench::plot::study(&out.join("accuracy.png"), &rows, &front, &shadows)?;
    Ok(format!(
        "{} configurations and {} shadow settings measured\nwrote {2}/accuracy.csv, {2}/accuracy.md, {2}/accuracy.png, {2}/shadows.csv\n",
        rows.len(),
        shadows.len(),
        out.display()
    ))
}

fn batch(renderer: &mut Renderer, frames: u32, (width, height): (u32, u32), out: Option<PathBuf>) -> Result<String> {
    let mut scene = Scene::default_scene();
    scene.output.width = width;
    scene.output.height = height;
    let temp = std::env::temp_dir().join(format!("shade-bench-batch-{}", std::process::id()));
    let dir = out.unwrap_or_else(|| temp.clone());
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
    let jobs = shade::batch::orbit_jobs(&scene, frames, &dir, shade::output::FileFormat::Png);
    renderer.render(&scene)?; // warm-up: compile the pipeline
    let alone = shade::batch::render_only_seconds(renderer, &jobs)?;
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 4);
    let report = shade::batch::run(renderer, &jobs, workers, false, |_| {});
    let _ = std::fs::remove_dir_all(&temp);
    let (r_alone, r_batch) = (frames as f64 / alone, report.written as f64 / report.seconds);
    Ok(format!(
        "{frames} frames {width}x{height}, {workers} encoder threads\n\
         rendering alone:               {alone:.2} s ({r_alone:.2} frames/s)\n\
         render + encode + write batch: {:.2} s ({r_batch:.2} frames/s)\n\
         batch rate / rendering rate: {:.2}x\n",
        report.seconds,
        r_batch / r_alone
    ))
}
