//! Batch rendering: many scenes or a turntable orbit, with encoding and writing on
//! worker threads while the next frame renders. Every file is written atomically
//! (see [`crate::output::write_atomically`]); a failed frame is reported and the
//! batch carries on (or stops, with `fail_fast`) without losing finished frames.

use crate::error::{Error, Result};
use crate::gpu::Renderer;
use crate::output::{FileFormat, Frame};
use crate::scene::Scene;
use glam::{DQuat, DVec3};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Instant;

/// One frame to render: a scene and where its image goes.
#[derive(Clone, Debug)]
pub struct Job {
    /// The scene, camera already placed.
    pub scene: Scene,
    /// Output file.
    pub path: PathBuf,
}

/// The `n` frames of a turntable: the camera's eye rotated about `up` through the
/// target by `2π k / n`, written as `dir/frame_0001.ext …`.
pub fn orbit_jobs(scene: &Scene, n: u32, dir: &std::path::Path, format: FileFormat) -> Vec<Job> {
    let ext = match format {
        FileFormat::Png => "png",
        FileFormat::Exr => "exr",
    };
    let cam = scene.camera;
    let axis = cam.up.normalize();
    (0..n)
        .map(|k| {
            let rotation = DQuat::from_axis_angle(axis, std::f64::consts::TAU * k as f64 / n as f64);
            let mut s = scene.clone();
            s.camera.eye = cam.target + rotation * (cam.eye - cam.target);
            Job { scene: s, path: dir.join(format!("frame_{:04}.{ext}", k + 1)) }
        })
        .collect()
}

/// What a batch did.
#[derive(Clone, Debug, Default)]
pub struct BatchReport {
    /// Frames written.
    pub written: usize,
    /// `(path, error)` of every frame that failed.
    pub failed: Vec<(PathBuf, String)>,
    /// Wall time of the whole batch in seconds.
    pub seconds: f64,
}

/// Renders `jobs` in order on `renderer`; `workers` threads encode and write
/// finished frames meanwhile (at most `2 × workers` frames wait in memory).
/// `progress` is called after each frame is written or fails. With `fail_fast` each frame
/// is written before the next is rendered, so the batch stops exactly at the first failure
/// (a write failing on a worker would otherwise be noticed frames later).
pub fn run(
    renderer: &mut Renderer,
    jobs: &[Job],
    workers: usize,
    fail_fast: bool,
    progress: impl Fn(&BatchReport) + Sync,
) -> BatchReport {
    let start = Instant::now();
    if fail_fast {
        let mut report = BatchReport::default();
        for job in jobs {
            match renderer.render(&job.scene).and_then(|frame| frame.save(&job.path)) {
                Ok(()) => report.written += 1,
                Err(e) => report.failed.push((job.path.clone(), e.to_string())),
            }
            progress(&report);
            if !report.failed.is_empty() {
                break;
            }
        }
        report.seconds = start.elapsed().as_secs_f64();
        return report;
    }
    let workers = workers.max(1);
    let (tx, rx) = mpsc::sync_channel::<(PathBuf, Frame)>(2 * workers);
    let rx = std::sync::Mutex::new(rx);
    let report = std::sync::Mutex::new(BatchReport::default());
    let record = |path: PathBuf, result: Result<()>| {
        let mut r = report.lock().unwrap_or_else(|e| e.into_inner());
        match result {
            Ok(()) => r.written += 1,
            Err(e) => r.failed.push((path, e.to_string())),
        }
        progress(&r);
    };
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                loop {
                    let next = rx.lock().unwrap_or_else(|e| e.into_inner()).recv();
                    let Ok((path, frame)) = next else { break };
                    let result = frame.save(&path);
                    record(path, result);
                }
            });
        }
        for job in jobs {
            match renderer.render(&job.scene) {
                Ok(frame) => {
                    if tx.send((job.path.clone(), frame)).is_err() {
                        break;
                    }
                }
                Err(e) => record(job.path.clone(), Err(e)),
            }
        }
        drop(tx);
    });
    let mut report = report.into_inner().unwrap_or_else(|e| e.into_inner());
    report.seconds = start.elapsed().as_secs_f64();
    report
}

/// Renders `jobs` without encoding or writing anything: the rate batch rendering is held to.
pub fn render_only_seconds(renderer: &mut Renderer, jobs: &[Job]) -> Result<f64> {
    let start = Instant::now();
    for job in jobs {
        renderer.render(&job.scene)?;
    }
    Ok(start.elapsed().as_secs_f64())
}

/// Checks that the camera's up axis can carry an orbit.
pub fn check_orbit(scene: &Scene) -> Result<()> {
    if scene.camera.up.length_squared() == 0.0 || (scene.camera.eye - scene.camera.target) == DVec3::ZERO {
        return Err(Error::Unsupported(
            "an orbit needs a camera with distinct eye and target and a non-zero up".into(),
        ));
    }
    Ok(())
}
