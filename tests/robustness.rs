//! Nothing lost and no panics under faults and load: a batch killed mid-way leaves
//! only complete images, a failing frame does not stop the batch, failed writes
//! leave nothing behind, a lost device is an error, and a long run does not grow.

use shade_test_common as common;

use shade::batch::{Job, orbit_jobs, run};
use shade::output::{FileFormat, write_atomically};
use shade::{Error, Scene};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn small_scene(w: u32, h: u32) -> Scene {
    let mut s = Scene::default_scene();
    s.output.width = w;
    s.output.height = h;
    s
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = common::output_dir(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("output folder");
    dir
}

fn images_in(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    v.sort();
    v
}

#[test]
fn a_batch_killed_mid_way_leaves_only_complete_images() {
    let dir = fresh_dir("kill_test");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_shade"))
        .args(["render", "--orbit", "400", "--width", "200", "--height", "150", "-o"])
        .arg(&dir)
        // Its `wrote …` lines and progress bar stay out of the test log.
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("shade starts");
    let start = Instant::now();
    while images_in(&dir).len() < 8 && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("SIGKILL delivered");
    let _ = child.wait();
    let images = images_in(&dir);
    assert!(images.len() >= 8 && images.len() < 400, "killed mid-way: {} frames", images.len());
    for path in &images {
        let img = image::open(path).unwrap_or_else(|e| panic!("{} is not a complete image: {e}", path.display()));
        assert_eq!((img.width(), img.height()), (200, 150), "{}", path.display());
    }
}

#[test]
fn a_failing_frame_is_reported_and_the_batch_carries_on() {
    let dir = fresh_dir("batch_failure");
    let mut jobs = orbit_jobs(&small_scene(48, 32), 6, &dir, FileFormat::Png);
    jobs[2].path = dir.join("no-such-folder").join("frame.png");
    let mut bad_scene = small_scene(48, 32);
    bad_scene.output.msaa = 3;
    jobs.insert(4, Job { scene: bad_scene, path: dir.join("bad.png") });
    let mut renderer = common::renderer();
    let report = run(&mut renderer, &jobs, 2, false, |_| {});
    assert_eq!(report.written, 5);
    assert_eq!(report.failed.len(), 2, "{:?}", report.failed);
    assert_eq!(images_in(&dir).len(), 5);
    let stopped = run(&mut renderer, &jobs, 1, true, |_| {});
    assert!(stopped.written < 5 && stopped.failed.len() == 1, "fail-fast stops: {stopped:?}");
}

#[test]
fn a_failed_write_leaves_neither_the_file_nor_a_temporary() {
    let dir = fresh_dir("disk_full");
    let path = dir.join("out.png");
    // Simulate a full disk: the encoder's writes fail with ENOSPC.
    let result = write_atomically(&path, |_| Err(std::io::Error::from_raw_os_error(28).to_string()));
    let Err(Error::Image { message, .. }) = result else { panic!("expected an image error, got {result:?}") };
    assert!(message.contains("No space left on device"), "{message}");
    assert!(std::fs::read_dir(&dir).expect("readable").next().is_none(), "nothing is left behind");
}

#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    let mut renderer = common::renderer();
    renderer.context().device.destroy();
    let result = renderer.render(&small_scene(32, 32));
    // wgpu reports the loss through its callback, or through the calls that fail after it.
    let e = result.expect_err("rendering on a destroyed device must fail");
    assert!(matches!(e, Error::DeviceLost | Error::Device(_) | Error::OutOfMemory(_)), "{e:?}");
    assert_eq!(e.exit_code(), 3, "a device failure: {e}");
}

fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0) * 4096
}

/// Live buffers, bind groups, buffer bytes, pipelines and encoders from wgpu's
/// counters. (wgpu-hal 30's Vulkan texture counter only counts destructions, so
/// textures — host memory on lavapipe — are watched through resident memory.)
fn live_gpu_objects(r: &shade::Renderer) -> [isize; 5] {
    let c = r.context().device.get_internal_counters().hal;
    [
        c.buffers.read(),
        c.bind_groups.read(),
        c.buffer_memory.read(),
        c.render_pipelines.read(),
        c.command_encoders.read(),
    ]
}

fn soak(frames: usize) {
    let mut renderer = common::renderer();
    let mut scene = small_scene(32, 32);
    for _ in 0..50 {
        renderer.render(&scene).expect("renders");
    }
    let (rss0, gpu0) = (resident_bytes(), live_gpu_objects(&renderer));
    for i in 0..frames {
        scene.camera.eye.x = (i as f64 * 0.01).sin();
        renderer.render(&scene).expect("renders");
    }
    let (rss1, gpu1) = (resident_bytes(), live_gpu_objects(&renderer));
    let growth = rss1.saturating_sub(rss0);
    eprintln!("soak {frames} frames: resident growth {} KiB, live GPU objects {gpu0:?} → {gpu1:?}", growth / 1024);
    assert!(growth < 5 << 20, "resident memory grew by {} KiB over {frames} frames", growth / 1024);
    assert_eq!(gpu0, gpu1, "live GPU buffers, bind groups, buffer memory, pipelines or encoders grew");
}

#[test]
fn soak_short() {
    soak(1000);
}

/// The long soak of the issue: `cargo test --release --test robustness -- --ignored`.
#[test]
#[ignore]
fn soak_10000_frames() {
    soak(10_000);
}
