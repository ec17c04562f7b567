//! Argument parsing and the subcommands; every error is one line and a non-zero exit.

use clap::{Parser, Subcommand};
use shade::{Renderer, Scene};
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
    /// Print the adapter, driver, backend and the limits that matter (and a scene's features).
    Info {
        /// A scene whose feature set to print.
        scene: Option<PathBuf>,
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
}

/// Parses the command line, runs it and maps any error to one line on stderr.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose);
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Info { scene } => info(scene.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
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
    shade::output::FileFormat::from_path(&args.output)?;
    let mut renderer = Renderer::headless()?;
    log::info!("rendering {} on {}", scene.name, renderer.context().adapter.get_info().name);
    let frame = renderer.render(&scene)?;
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
