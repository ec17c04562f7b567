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
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (default: the built-in red sphere) to an image file.
    Render(RenderArgs),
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
    },
}

#[derive(Subcommand)]
enum BenchCommand {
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
    /// Scene file (TOML); omitted: the built-in default scene.
    scene: Option<PathBuf>,
    /// Output image: .png (8-bit sRGB) or .exr (linear float).
    #[arg(short, long, default_value = "shade.png")]
    output: PathBuf,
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
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Compare(args) => compare(args),
        Command::Bench { which } => bench(which),
        Command::Info { scene } => info(scene.as_deref()),
    };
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

fn load_scene(path: Option<&Path>) -> shade::Result<Scene> {
    match path {
        Some(path) => Scene::load(path),
        None => Ok(Scene::default_scene()),
    }
}

fn render(args: RenderArgs) -> shade::Result<()> {
    let mut scene = load_scene(args.scene.as_deref())?;
    let out = &mut scene.output;
    out.width = args.width.unwrap_or(out.width);
    out.height = args.height.unwrap_or(out.height);
    out.msaa = args.msaa.unwrap_or(out.msaa);
    scene.validate()?;
    // Refuse an unwritable output before spending time on the render.
    shade::output::check_destination(&args.output)?;
    let frame = match args.backend {
        Backend::Gpu => {
            let mut renderer = Renderer::headless()?;
            log::info!("rendering {} on {}", scene.name, renderer.context().adapter.get_info().name);
            renderer.render(&scene)?
        }
        Backend::Cpu => shade::reference::rasterize(&scene, shade::reference::Precision::F64),
        Backend::Raycast => shade::reference::raycast(&scene),
    };
    frame.save(&args.output)?;
    log::info!("wrote {}", args.output.display());
    Ok(())
}

fn info(scene: Option<&Path>) -> shade::Result<()> {
    let scene = scene.map(Scene::load).transpose()?;
    let renderer = Renderer::headless()?;
    println!("{}", renderer.context().describe());
    println!("frame format:         {:?}", renderer.color_format());
    if let Some(scene) = scene {
        println!("scene {}: {}", scene.name, shade::gpu::FeatureSet::of(&scene));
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

fn bench(which: BenchCommand) -> shade::Result<()> {
    match which {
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
