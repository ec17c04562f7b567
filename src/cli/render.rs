//! `shade render`, `shade info` and `shade compare`: scenes in, images or reports out. Every
//! frame goes through the one way in ([`shade::prepare`]): nothing here validates, plans or
//! applies an error budget.

use super::{Backend, CompareArgs, RenderArgs};
use shade::budget::CostModel;
use shade::gpu::Recording;
use shade::plan::{Capabilities, PlanOptions};
use shade::prepare::{Prepared, Request};
use shade::{Error, Frame, Renderer, Result, Scene};
use std::path::{Path, PathBuf};

fn load(path: &Path, args: &RenderArgs) -> Result<Scene> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        let options =
            shade::scene::gltf::GltfOptions { scene: args.scene, camera: args.camera, light_scale: args.light_scale };
        return Scene::load_gltf(path, &options);
    }
    Scene::load(path)
}

fn apply_overrides(scene: &mut Scene, args: &RenderArgs) -> Result<()> {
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
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>> {
    sets.iter()
        .map(|s| {
            let (path, value) = s.split_once('=').ok_or_else(|| Error::Usage {
                argument: format!("--set {s}"),
                expected: "PATH=VALUE, e.g. materials.red.shininess=200",
            })?;
            Ok((path.trim().to_owned(), value.trim().to_owned()))
        })
        .collect()
}

/// `shade render`: one scene to one file, or a batch (several scenes, or a turntable).
pub fn render(args: RenderArgs, cost: &CostModel) -> Result<()> {
    let mut scenes = Vec::new();
    if args.scenes.is_empty() {
        scenes.push(Scene::default_scene());
    }
    for path in &args.scenes {
        scenes.push(load(path, &args)?);
    }
    for scene in &mut scenes {
        apply_overrides(scene, &args)?;
    }
    let request = Request { plan: PlanOptions { half: args.f16, ..Default::default() }, cost: *cost };
    if scenes.len() == 1 && args.orbit.is_none() {
        let output = args.output.clone().unwrap_or_else(|| PathBuf::from("shade.png"));
        let job = shade::batch::Job { scene: scenes[0].clone(), path: output.clone() };
        return match this_runs_jobs(vec![job], &args)? {
            Some(_) => render_one(&scenes[0], &output, &args, &request),
            None => Ok(()),
        };
    }
    if !matches!(args.backend, Backend::Gpu) {
        return Err(Error::Conflict("batches render on the GPU backend only"));
    }
    if args.f16 {
        return Err(Error::Conflict("--f16 renders one scene at a time, not batches"));
    }
    render_batch(&scenes, &args, &request)
}

/// The frame of `scene` drawn by `args.backend`, its plan logged (`-v`).
fn draw(scene: &Scene, args: &RenderArgs, request: &Request) -> Result<Frame> {
    // The report samples pixels and counts the lights reaching each by brute force (seconds
    // at 100 000 lights): only where it is printed.
    let log = |frame: &Prepared| {
        if log::log_enabled!(log::Level::Info) {
            frame.report().iter().for_each(|line| log::info!("{line}"));
        }
    };
    match args.backend {
        Backend::Gpu => {
            let mut renderer = Renderer::headless()?;
            log::info!("rendering {} on {}", scene.name, renderer.context().adapter.get_info().name);
            let frame = renderer.prepare(scene, request)?;
            log(&frame);
            let drawn = renderer.draw(&frame, &Recording::default())?.frame;
            if frame.plan().features.shadows() {
                let views = frame.plan().shadows.views.len();
                log::info!("shadow maps drawn this frame: {} of {views}", renderer.shadow_maps_drawn());
            }
            Ok(drawn)
        }
        Backend::Cpu => {
            let frame = Prepared::new(scene, request, &Capabilities::CPU)?;
            log(&frame);
            Ok(shade::reference::raster::draw(&frame, shade::reference::Precision::F64).frame)
        }
        Backend::Raycast => {
            let f = shade::plan::FeatureSet::of(scene);
            if f.textures || f.vertex_colors || f.alpha_mask || f.alpha_blend {
                log::warn!("{}: the ray-caster draws every surface untextured and opaque", scene.name);
            }
            shade::reference::raycast::render(scene)
        }
    }
}

fn render_one(scene: &Scene, output: &Path, args: &RenderArgs, request: &Request) -> Result<()> {
    let begun = std::time::Instant::now();
    // Refuse an unwritable output before spending time on the render.
    shade::output::check_destination(output)?;
    if args.f16 && !matches!(args.backend, Backend::Gpu) {
        return Err(Error::Conflict("--f16 is a GPU option: the CPU references shade in f64"));
    }
    let frame = draw(scene, args, request)?;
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
fn this_runs_jobs(jobs: Vec<shade::batch::Job>, args: &RenderArgs) -> Result<Option<Vec<shade::batch::Job>>> {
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

/// Every frame of the batch: one per scene, or a turntable's per scene (in a folder per
/// scene where there are several).
fn batch_jobs(scenes: &[Scene], args: &RenderArgs, dir: &Path) -> Result<Vec<shade::batch::Job>> {
    let mut jobs = Vec::new();
    for scene in scenes {
        match args.orbit {
            Some(n) => {
                shade::batch::check_orbit(scene)?;
                let sub = if scenes.len() > 1 { dir.join(&scene.name) } else { dir.to_owned() };
                std::fs::create_dir_all(&sub).map_err(|source| Error::Io { path: sub.clone(), source })?;
                jobs.extend(shade::batch::orbit_jobs(scene, n, &sub, args.format.file_format()));
            }
            None => jobs.push(shade::batch::Job {
                scene: scene.clone(),
                path: dir.join(format!("{}.{}", scene.name, args.format.extension())),
            }),
        }
    }
    Ok(jobs)
}

fn render_batch(scenes: &[Scene], args: &RenderArgs, request: &Request) -> Result<()> {
    let dir = args.output.clone().unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
    let Some(jobs) = this_runs_jobs(batch_jobs(scenes, args, &dir)?, args)? else { return Ok(()) };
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
    let batch = shade::batch::Batch { jobs: &jobs, request, workers, fail_fast: args.fail_fast };
    let report = batch.run(&mut renderer, |r| {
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
    let rate = report.written as f64 / report.seconds.max(1e-9);
    eprintln!(
        "{} of {} frames written to {} in {:.2} s ({rate:.1} frames/s)",
        report.written,
        jobs.len(),
        dir.display(),
        report.seconds
    );
    match report.failed.len() {
        0 => Ok(()),
        failed => Err(Error::BatchFailed { failed, total: jobs.len() }),
    }
}

/// `shade info`: the adapter, and a scene's feature set, light plan and error budget.
pub fn info(scene: Option<&Path>, max_error: Option<f64>, cost: &CostModel) -> Result<()> {
    let mut renderer = Renderer::headless()?;
    println!("{}", renderer.context().describe());
    println!("frame format:         {:?}", renderer.color_format());
    let (points, spots) = renderer.light_capacity();
    let storage = renderer.capabilities().max_storage_bytes >> 20;
    println!("light capacity:       {points} point or {spots} spot lights ({storage} MiB storage binding)");
    if let Some(limit) = renderer.capabilities().loop_limit {
        println!(
            "loop limit:           {limit} loop iterations per shader invocation (llvmpipe): frames whose fragments loop more are refused"
        );
    }
    println!(
        "shadow capacity:      {} shadow views (a spot light 1, a directional light 1 per cascade, a point light 6) in an \
         atlas of at most {} MiB; past it, maps are sized by their light's screen coverage",
        shade::lighting::constants::MAX_SHADOW_VIEWS,
        shade::plan::SHADOW_MEMORY_BUDGET >> 20
    );
    let Some(path) = scene else { return Ok(()) };
    let mut scene = Scene::load(path)?;
    if let Some(e) = max_error {
        scene.output.max_error = e;
    }
    let frame = renderer.prepare(&scene, &Request { cost: *cost, ..Default::default() })?;
    let plan = frame.plan();
    println!("scene {}: {}", scene.name, plan.features);
    let budget = frame.budget().map(|b| b.report()).unwrap_or_default();
    let lists = frame.list_stats(shade::prepare::LIST_SAMPLE_STEP).map(|s| s.line());
    for line in plan.light_report().into_iter().chain(lists).chain(plan.reach_report()).chain(budget) {
        println!("  {line}");
    }
    Ok(())
}

/// `shade compare`: two images' difference in 8-bit steps and in linear light.
pub fn compare(args: CompareArgs) -> Result<()> {
    let actual = Frame::load(&args.actual)?;
    let expected = Frame::load(&args.expected)?;
    if (actual.width, actual.height) != (expected.width, expected.height) {
        return Err(Error::SizeMismatch {
            actual: (args.actual.clone(), actual.width, actual.height),
            expected: (args.expected.clone(), expected.width, expected.height),
        });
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
