//! Argument parsing and the subcommands; every error is one line and a non-zero exit.

use clap::{Parser, Subcommand};
use shade::{Frame, Renderer, Scene};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "shade", version, about = "GPU forward renderer for the classic lighting model")]
struct Cli {
    /// Print progress and wgpu logs to stderr.
    #[arg(short, long, global = true)]
    verbose: bool,
    /// The error budget's cost model for this adapter (TOML, as `shade bench scaling
    /// --write-cost-model` writes it; default: lavapipe's).
    #[arg(long, global = true, value_name = "FILE")]
    cost_model: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (default: the built-in red sphere) to an image file.
    Render(RenderArgs),
    /// Open the interactive viewer (default: the built-in scene).
    View(ViewArgs),
    /// Compare two images: error in 8-bit steps and in linear light.
    Compare(CompareArgs),
    /// Measure trade-offs, side by side in one run.
    Bench {
        #[command(subcommand)]
        which: BenchCommand,
    },
    /// Print the adapter, driver, backend and the limits that matter (and a scene's features).
    Info {
        /// A scene whose feature set to print.
        scene: Option<PathBuf>,
        /// Also print the plan for this error budget (steps): each object's and light's choice,
        /// predicted error and cost.
        #[arg(long, value_name = "E")]
        max_error: Option<f64>,
    },
}

#[derive(clap::Args)]
struct ViewArgs {
    /// Scene file (TOML, .gltf or .glb).
    scene: Option<PathBuf>,
    /// Draw this many frames, then exit (automated runs).
    #[arg(long, value_name = "N")]
    frames: Option<u32>,
    /// Save the window (scene and panel) as PNG after the last frame.
    #[arg(long, value_name = "OUT.png")]
    screenshot: Option<PathBuf>,
    /// Set a field before the first frame, as a slider would: `materials.red.shininess=200`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Window width.
    #[arg(long, default_value_t = 1280)]
    width: u32,
    /// Window height.
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Draw to an error budget of E steps (as `shade render --max-error`), re-planned as the
    /// view and the sliders change.
    #[arg(long, value_name = "E")]
    max_error: Option<f64>,
    /// Start with the normals overlay on.
    #[arg(long)]
    normals: bool,
    /// Resize the window every N frames (soak tests).
    #[arg(long, value_name = "N")]
    resize_every: Option<u32>,
    /// After the first frame, add N point lights as the panel's "+ 64 point lights" button
    /// does (automated runs).
    #[arg(long, value_name = "N", default_value_t = 0)]
    add_lights: usize,
    /// Exposure in EV (a factor 2^EV), as the exposure slider sets it.
    #[arg(long, value_name = "EV", allow_hyphen_values = true)]
    exposure: Option<f64>,
    /// Start with the error view on (the frame against the analytic ray-caster); with
    /// --frames, the last frame waits for its map and the numbers are printed at exit.
    #[arg(long)]
    error_view: bool,
}

#[derive(Subcommand)]
enum BenchCommand {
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
    /// Rendering to an error budget: planned frames against the fastest grid configuration
    /// meeting each E, on the reference scenes and seeded random ones.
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
        /// A smaller grid (16, 64, 256 segments).
        #[arg(long)]
        quick: bool,
        /// Print the error models' calibration ratios instead (seeded scenes from --seed).
        #[arg(long)]
        calibrate: bool,
        /// Print JSON instead of the table.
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

#[derive(clap::Args)]
struct RenderArgs {
    /// Scene files (TOML); none: the built-in default scene.
    scenes: Vec<PathBuf>,
    /// Output image (.png: 8-bit sRGB, .exr: linear float); a folder for several
    /// scenes or an orbit. Default: shade.png, or the current folder.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Render a turntable of N frames around the camera target into OUTPUT/frame_0001.png …
    #[arg(long, value_name = "N")]
    orbit: Option<u32>,
    /// Image format of batch frames.
    #[arg(long, value_enum, default_value_t = Format::Png)]
    format: Format,
    /// Stop a batch at the first failed frame (default: report it and carry on).
    #[arg(long)]
    fail_fast: bool,
    /// Render only shard I of N of a batch or turntable (0 <= I < N): every N-th frame from
    /// the I-th, so N machines together write exactly the frames of one run.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Skip frames whose file is already there whole (it decodes, at the frame's size): a
    /// stopped batch goes on where it stopped.
    #[arg(long)]
    resume: bool,
    /// glTF: which scene of the file.
    #[arg(long, value_name = "N")]
    scene: Option<usize>,
    /// glTF: which camera.
    #[arg(long, value_name = "N")]
    camera: Option<usize>,
    /// glTF: scale on every light's intensity (candela and lux become radiance).
    #[arg(long, default_value_t = 1.0)]
    light_scale: f64,
    /// Exposure in EV (a factor 2^EV) where the image is shown (overrides the scene's
    /// `output.exposure`; PNG only, EXR stays linear).
    #[arg(long, value_name = "EV", allow_hyphen_values = true)]
    exposure: Option<f64>,
    /// Image width in pixels (overrides the scene).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene).
    #[arg(long)]
    height: Option<u32>,
    /// Samples per pixel, 1 or 4 (overrides the scene).
    #[arg(long)]
    msaa: Option<u32>,
    /// Who renders: the GPU, the CPU rasteriser that mirrors it, or the analytic ray-caster.
    #[arg(long, value_enum, default_value_t = Backend::Gpu)]
    backend: Backend,
    /// GPU: evaluate the reflectance in f16 (adapters with shader-f16; faster on some GPUs, less exact).
    #[arg(long)]
    f16: bool,
    /// Cast shadows from every directional, spot and point light (glTF lights carry no shadow setting).
    #[arg(long)]
    shadows: bool,
    /// Set a field before rendering, as the viewer's sliders do: `lights[1].shadow_softness=3`
    /// (a bare word is a string: `objects[0].shading=flat`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Render to an error budget: the cheapest settings whose interior pixels stay within E
    /// 8-bit steps of the analytic truth at the 99th percentile (overrides `output.max_error`;
    /// `-v` prints the plan).
    #[arg(long, value_name = "E")]
    max_error: Option<f64>,
    /// Print nothing on success (by default one line per image written: path, size, time).
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    /// 8-bit sRGB PNG.
    Png,
    /// Linear 32-bit float OpenEXR.
    Exr,
}

impl Format {
    fn file_format(self) -> shade::output::FileFormat {
        match self {
            Format::Png => shade::output::FileFormat::Png,
            Format::Exr => shade::output::FileFormat::Exr,
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Exr => "exr",
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Backend {
    /// wgpu on the first Vulkan adapter.
    Gpu,
    /// CPU rasteriser mirroring the GPU pipeline, shading in f64.
    Cpu,
    /// Analytic ray-caster in f64 (ground truth).
    Raycast,
}

#[derive(clap::Args)]
struct CompareArgs {
    /// The image under test (.png or .exr).
    actual: PathBuf,
    /// The reference image.
    expected: PathBuf,
    /// Write a heat map of the per-pixel difference here.
    #[arg(long)]
    heatmap: Option<PathBuf>,
    /// Report edge pixels (coverage differs within ±1 px; needs EXR alpha) apart from interior ones.
    #[arg(long)]
    silhouette: bool,
    /// Step threshold for the count of pixels over it.
    #[arg(long, default_value_t = 2)]
    threshold: u32,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
}

/// Parses the command line, runs it and maps any error to one line on stderr.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose);
    let cost =
        cli.cost_model.as_deref().map_or(Ok(shade::budget::CostModel::default()), shade::budget::CostModel::load);
    let result = cost.and_then(|cost| match cli.command {
        Command::Render(args) => render(args, &cost),
        Command::View(args) => view(args, cost),
        Command::Compare(args) => compare(args),
        Command::Bench { which } => bench(which, &cost),
        Command::Info { scene, max_error } => info(scene.as_deref(), max_error, &cost),
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line per problem (a scene may have several).
            for line in e.to_string().lines() {
                eprintln!("error: {line}");
            }
            ExitCode::FAILURE
        }
    }
}

fn init_logging(verbose: bool) {
    let level = if verbose { log::LevelFilter::Info } else { log::LevelFilter::Error };
    env_logger::Builder::new().filter_level(log::LevelFilter::Off).filter_module("shade", level).init();
    if verbose {
        log::set_max_level(log::LevelFilter::Info);
    }
}

fn load(path: &Path, args: &RenderArgs) -> shade::Result<Scene> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        let options =
            shade::scene::gltf::GltfOptions { scene: args.scene, camera: args.camera, light_scale: args.light_scale };
        return Scene::load_gltf(path, &options);
    }
    Scene::load(path)
}

fn apply_overrides(scene: &mut Scene, args: &RenderArgs) -> shade::Result<()> {
    let out = &mut scene.output;
    out.width = args.width.unwrap_or(out.width);
    out.height = args.height.unwrap_or(out.height);
    out.msaa = args.msaa.unwrap_or(out.msaa);
    out.exposure = args.exposure.unwrap_or(out.exposure);
    out.max_error = args.max_error.unwrap_or(out.max_error);
    if args.shadows {
        scene.lights.iter_mut().filter_map(|l| l.shadow_mut()).for_each(|s| s.enabled = true);
    }
    for (path, value) in parse_sets(&args.sets)? {
        shade::scene::edit::set(scene, &path, &value)?;
    }
    Ok(())
}

/// `PATH=VALUE` arguments split in two.
fn parse_sets(sets: &[String]) -> shade::Result<Vec<(String, String)>> {
    sets.iter()
        .map(|s| {
            let (path, value) = s.split_once('=').ok_or_else(|| {
                shade::Error::Unsupported(format!("--set {s}: expected PATH=VALUE, e.g. materials.red.shininess=200"))
            })?;
            Ok((path.trim().to_owned(), value.trim().to_owned()))
        })
        .collect()
}

fn render(args: RenderArgs, cost: &shade::budget::CostModel) -> shade::Result<()> {
    let mut scenes = Vec::new();
    if args.scenes.is_empty() {
        scenes.push(Scene::default_scene());
    }
    for path in &args.scenes {
        scenes.push(load(path, &args)?);
    }
    for scene in &mut scenes {
        apply_overrides(scene, &args)?;
        scene.validate()?;
    }
    if scenes.len() == 1 && args.orbit.is_none() {
        let output = args.output.clone().unwrap_or_else(|| PathBuf::from("shade.png"));
        let job = shade::batch::Job { scene: scenes[0].clone(), path: output.clone() };
        return match this_runs_jobs(vec![job], &args)? {
            Some(_) => render_one(&scenes[0], &output, &args, cost),
            None => Ok(()),
        };
    }
    if !matches!(args.backend, Backend::Gpu) {
        return Err(shade::Error::Unsupported("batches render on the GPU backend only".into()));
    }
    // A batch is planned scene by scene (a turntable from its first camera), in f32.
    for scene in &mut scenes {
        if let Some(budget) = planned(scene, cost, shade::budget::Capabilities::default()) {
            *scene = budget.scene;
        }
    }
    if args.f16 {
        return Err(shade::Error::Unsupported("--f16 renders one scene at a time, not batches".into()));
    }
    render_batch(&scenes, &args)
}

fn render_one(scene: &Scene, output: &Path, args: &RenderArgs, cost: &shade::budget::CostModel) -> shade::Result<()> {
    let begun = std::time::Instant::now();
    // Refuse an unwritable output before spending time on the render.
    shade::output::check_destination(output)?;
    if args.f16 && !matches!(args.backend, Backend::Gpu) {
        return Err(shade::Error::Unsupported("--f16 is a GPU option: the CPU references shade in f64".into()));
    }
    let frame = match args.backend {
        Backend::Gpu => {
            let mut renderer = Renderer::headless()?;
            log::info!("rendering {} on {}", scene.name, renderer.context().adapter.get_info().name);
            let budget = planned(scene, cost, shade::budget::Capabilities::of(&renderer));
            let (scene, half) = budget.as_ref().map_or((scene, args.f16), |b| (&b.scene, b.half || args.f16));
            for line in shade::plan::FramePlan::of(scene).light_report(scene) {
                log::info!("{line}");
            }
            let options = shade::gpu::RenderOptions { half, ..Default::default() };
            renderer.render_with(scene, &options)?.frame
        }
        Backend::Cpu => {
            let budget = planned(scene, cost, shade::budget::Capabilities::default());
            shade::reference::rasterize(budget.as_ref().map_or(scene, |b| &b.scene), shade::reference::Precision::F64)
        }
        Backend::Raycast => {
            let f = shade::plan::FeatureSet::of(scene);
            if f.textures || f.vertex_colors || f.alpha_mask || f.alpha_blend {
                log::warn!("{}: the ray-caster draws every surface untextured and opaque", scene.name);
            }
            shade::reference::raycast(scene)
        }
    };
    frame.save_displayed(output, &scene.output.display())?;
    if !args.quiet {
        let written = shade::batch::Written {
            path: output.to_owned(),
            width: frame.width,
            height: frame.height,
            seconds: begun.elapsed().as_secs_f64(),
        };
        println!("{}", written_line(&written));
    }
    Ok(())
}

/// The scene planned to its error budget (`None` without one), the plan logged (`-v`).
fn planned(
    scene: &Scene,
    cost: &shade::budget::CostModel,
    caps: shade::budget::Capabilities,
) -> Option<shade::budget::Budget> {
    let budget = shade::budget::plan(scene, cost, caps)?;
    for line in budget.report() {
        log::info!("{line}");
    }
    Some(budget)
}

/// `wrote PATH (W×H, SIZE) in T s`: what `shade render` prints per image.
fn written_line(w: &shade::batch::Written) -> String {
    let bytes = std::fs::metadata(&w.path).map_or(0, |m| m.len());
    let size = if bytes >= 1 << 20 {
        format!("{:.1} MiB", bytes as f64 / (1u64 << 20) as f64)
    } else {
        format!("{:.0} KiB", (bytes as f64 / 1024.0).ceil())
    };
    format!("wrote {} ({}x{}, {size}) in {:.3} s", w.path.display(), w.width, w.height, w.seconds)
}

/// The jobs this run renders: its shard's (`--shard`), less those already written
/// (`--resume`); `None`, after saying so, where that leaves none.
fn this_runs_jobs(jobs: Vec<shade::batch::Job>, args: &RenderArgs) -> shade::Result<Option<Vec<shade::batch::Job>>> {
    let total = jobs.len();
    let mut jobs = match args.shard.as_deref().map(shade::batch::Shard::parse).transpose()? {
        Some(shard) => shard.select(jobs),
        None => jobs,
    };
    let assigned = jobs.len();
    if args.resume {
        jobs.retain(|j| !shade::batch::already_written(j));
    }
    if jobs.is_empty() && !args.quiet {
        let skipped = assigned - jobs.len();
        eprintln!("nothing to render: {assigned} of {total} frames are this run's, {skipped} of them already written");
    }
    Ok((!jobs.is_empty()).then_some(jobs))
}

fn render_batch(scenes: &[Scene], args: &RenderArgs) -> shade::Result<()> {
    let dir = args.output.clone().unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&dir).map_err(|source| shade::Error::Io { path: dir.clone(), source })?;
    let mut jobs = Vec::new();
    for scene in scenes {
        match args.orbit {
            Some(n) => {
                shade::batch::check_orbit(scene)?;
                let sub = if scenes.len() > 1 { dir.join(&scene.name) } else { dir.clone() };
                std::fs::create_dir_all(&sub).map_err(|source| shade::Error::Io { path: sub.clone(), source })?;
                jobs.extend(shade::batch::orbit_jobs(scene, n, &sub, args.format.file_format()));
            }
            None => jobs.push(shade::batch::Job {
                scene: scene.clone(),
                path: dir.join(format!("{}.{}", scene.name, args.format.extension())),
            }),
        }
    }
    let Some(jobs) = this_runs_jobs(jobs, args)? else { return Ok(()) };
    let mut renderer = Renderer::headless()?;
    let bar = match args.quiet {
        true => indicatif::ProgressBar::hidden(),
        false => indicatif::ProgressBar::new(jobs.len() as u64),
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames {per_sec} eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 4);
    let report = shade::batch::run(&mut renderer, &jobs, workers, args.fail_fast, |r| {
        bar.set_position((r.written + r.failed.len()) as u64);
        if let Some(w) = r.last_written.as_ref().filter(|_| !args.quiet) {
            bar.suspend(|| println!("{}", written_line(w)));
        }
    });
    bar.finish_and_clear();
    for (path, error) in &report.failed {
        eprintln!("error: frame {}: {error}", path.display());
    }
    if args.quiet && report.failed.is_empty() {
        return Ok(());
    }
    eprintln!(
        "{} of {} frames written to {} in {:.2} s ({:.1} frames/s)",
        report.written,
        jobs.len(),
        dir.display(),
        report.seconds,
        report.written as f64 / report.seconds.max(1e-9)
    );
    if report.failed.is_empty() {
        Ok(())
    } else {
        Err(shade::Error::Unsupported(format!("{} of {} frames failed", report.failed.len(), jobs.len())))
    }
}

fn info(scene: Option<&Path>, max_error: Option<f64>, cost: &shade::budget::CostModel) -> shade::Result<()> {
    let mut scene = scene.map(Scene::load).transpose()?;
    if let (Some(scene), Some(e)) = (scene.as_mut(), max_error) {
        scene.output.max_error = e;
        scene.validate()?;
    }
    let renderer = Renderer::headless()?;
    println!("{}", renderer.context().describe());
    println!("frame format:         {:?}", renderer.color_format());
    if let Some(scene) = scene {
        let plan = shade::plan::FramePlan::of(&scene);
        println!("scene {}: {}", scene.name, plan.features);
        for line in plan.light_report(&scene).into_iter().chain(plan.reach_report()) {
            println!("  {line}");
        }
        let caps = shade::budget::Capabilities::of(&renderer);
        if let Some(budget) = shade::budget::plan(&scene, cost, caps) {
            for line in budget.report() {
                println!("  {line}");
            }
        }
    }
    Ok(())
}

fn compare(args: CompareArgs) -> shade::Result<()> {
    let actual = Frame::load(&args.actual)?;
    let expected = Frame::load(&args.expected)?;
    if (actual.width, actual.height) != (expected.width, expected.height) {
        return Err(shade::Error::Unsupported(format!(
            "{} is {}x{} but {} is {}x{}",
            args.actual.display(),
            actual.width,
            actual.height,
            args.expected.display(),
            expected.width,
            expected.height
        )));
    }
    let mut report = vec![("all", shade::compare::compare(&actual, &expected, None, args.threshold))];
    if args.silhouette {
        let interior = shade::compare::interior_mask(&actual, &expected, 1);
        let edge: Vec<bool> = interior.iter().map(|i| !i).collect();
        report.push(("interior", shade::compare::compare(&actual, &expected, Some(&interior), args.threshold)));
        report.push(("edge", shade::compare::compare(&actual, &expected, Some(&edge), args.threshold)));
    }
    if let Some(path) = &args.heatmap {
        let map = shade::compare::heatmap(&actual, &expected, 8);
        shade::output::write_atomically(path, |out| {
            map.write_to(out, image::ImageFormat::Png).map_err(|e| e.to_string())
        })?;
    }
    if args.json {
        let map: std::collections::BTreeMap<_, _> = report.into_iter().collect();
        println!("{}", serde_json::to_string_pretty(&map).unwrap_or_default());
    } else {
        for (name, stats) in report {
            println!("[{name}]\n{stats}");
        }
    }
    Ok(())
}

fn bench(which: BenchCommand, cost: &shade::budget::CostModel) -> shade::Result<()> {
    match which {
        BenchCommand::Accuracy { quick, out, reps } => {
            let mut renderer = Renderer::headless()?;
            let info = renderer.context().adapter.get_info();
            let adapter = format!("{} ({})", info.name, info.driver_info);
            let reps = if quick { reps.min(3) } else { reps };
            let (rows, cpu) =
                shade::bench::accuracy::run(&mut renderer, shade::bench::accuracy::Settings { quick, reps })?;
            let shadows = shade::bench::shadows::run(&mut renderer, quick, reps)?;
            shade::bench::accuracy::write(&out, &rows, &cpu, &shadows, &adapter)?;
            let front = shade::bench::accuracy::pareto(&rows);
            shade::bench::plot::study(&out.join("accuracy.png"), &rows, &front, &shadows)?;
            println!("{} configurations and {} shadow settings measured on {adapter}", rows.len(), shadows.len());
            println!("wrote {0}/accuracy.csv, {0}/accuracy.md, {0}/accuracy.png, {0}/shadows.csv", out.display());
            Ok(())
        }
        BenchCommand::Batch { frames, width, height, out } => {
            let mut scene = Scene::default_scene();
            scene.output.width = width;
            scene.output.height = height;
            let temp = std::env::temp_dir().join(format!("shade-bench-batch-{}", std::process::id()));
            let dir = out.unwrap_or_else(|| temp.clone());
            std::fs::create_dir_all(&dir).map_err(|source| shade::Error::Io { path: dir.clone(), source })?;
            let jobs = shade::batch::orbit_jobs(&scene, frames, &dir, shade::output::FileFormat::Png);
            let mut renderer = Renderer::headless()?;
            renderer.render(&scene)?; // warm-up: compile the pipeline
            let alone = shade::batch::render_only_seconds(&mut renderer, &jobs)?;
            let workers = std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(1, 4);
            let report = shade::batch::run(&mut renderer, &jobs, workers, false, |_| {});
            let _ = std::fs::remove_dir_all(&temp);
            let (r_alone, r_batch) = (frames as f64 / alone, report.written as f64 / report.seconds);
            println!("{frames} frames {width}x{height}, {workers} encoder threads");
            println!("rendering alone:               {alone:.2} s ({r_alone:.2} frames/s)");
            println!("render + encode + write batch: {:.2} s ({r_batch:.2} frames/s)", report.seconds);
            println!("batch rate / rendering rate: {:.2}x", r_batch / r_alone);
            Ok(())
        }
        BenchCommand::Scaling { quick, reps, no_cpu, json, write_cost_model } => {
            let mut renderer = Renderer::headless()?;
            let info = renderer.context().adapter.get_info();
            let adapter = format!("{} ({})", info.name, info.driver_info);
            let reps = if quick { reps.min(3) } else { reps };
            let settings = shade::bench::scaling::Settings { quick, reps, cpu: !no_cpu };
            let sweeps = shade::bench::scaling::run(&mut renderer, settings)?;
            if let Some(path) = &write_cost_model {
                let fitted = shade::bench::scaling::cost_model(&sweeps, cost)
                    .ok_or_else(|| shade::Error::Unsupported("the sweeps give no cost model".into()))?;
                std::fs::write(path, fitted.to_toml())
                    .map_err(|source| shade::Error::Io { path: path.clone(), source })?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&sweeps).unwrap_or_default());
            } else {
                print!("{}", shade::bench::scaling::report(&sweeps, &adapter));
            }
            Ok(())
        }
        BenchCommand::Budget { scenes, seed, width, height, reps, quick, calibrate, json } => {
            let mut renderer = Renderer::headless()?;
            let info = renderer.context().adapter.get_info();
            let adapter = format!("{} ({})", info.name, info.driver_info);
            let settings = shade::bench::budget::Settings { scenes, seed, size: (width, height), reps, quick };
            if calibrate {
                print!("{}", shade::bench::budget::calibrate(&mut renderer, settings)?);
                return Ok(());
            }
            let rows = shade::bench::budget::run(&mut renderer, settings, cost, &|name| eprintln!("{name}"))?;
            if json {
                println!("{}", serde_json::to_string_pretty(&rows).unwrap_or_default());
            } else {
                print!("{}", shade::bench::budget::report(&rows, &adapter));
            }
            Ok(())
        }
        BenchCommand::Lights { width, height, reps, quick, json } => {
            let mut renderer = Renderer::headless()?;
            let info = renderer.context().adapter.get_info();
            let adapter = format!("{} ({})", info.name, info.driver_info);
            let settings = shade::bench::lights::Settings { width, height, reps, quick };
            let rows = shade::bench::lights::run(&mut renderer, settings)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&rows).unwrap_or_default());
            } else {
                print!("{}", shade::bench::lights::report(&rows, &settings, &adapter));
            }
            Ok(())
        }
        BenchCommand::Specialize { width, height, reps, json } => {
            let mut renderer = Renderer::headless()?;
            let info = renderer.context().adapter.get_info();
            let adapter = format!("{} ({})", info.name, info.driver_info);
            let rows = shade::bench::specialize(&mut renderer, width, height, reps)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&rows).unwrap_or_default());
            } else {
                print!("{}", shade::bench::specialize_report(&rows, &adapter));
            }
            Ok(())
        }
    }
}

fn view(args: ViewArgs, cost: shade::budget::CostModel) -> shade::Result<()> {
    let mut sets = parse_sets(&args.sets)?;
    if let Some(ev) = args.exposure {
        sets.insert(0, ("output.exposure".to_owned(), ev.to_string()));
    }
    if let Some(e) = args.max_error {
        sets.insert(0, ("output.max_error".to_owned(), e.to_string()));
    }
    shade::viewer::run(shade::viewer::ViewerOptions {
        scene: args.scene,
        frames: args.frames,
        screenshot: args.screenshot,
        sets,
        size: (args.width, args.height),
        normals: args.normals,
        resize_every: args.resize_every,
        add_lights: args.add_lights,
        error_view: args.error_view,
        cost,
    })
}
