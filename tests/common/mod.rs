//! Helpers shared by the integration tests.
#![allow(dead_code)]

use shade::compare::{Stats, compare, write_report};
use shade::{Frame, Renderer, Scene};
use std::path::PathBuf;

/// A headless renderer on the test machine's adapter (lavapipe in CI).
pub fn renderer() -> Renderer {
    match Renderer::headless() {
        Ok(r) => r,
        Err(e) => panic!("GPU tests need a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers): {e}"),
    }
}

/// Folder for a test's images: `target/test-output/<test>/`.
pub fn output_dir(test: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output").join(test)
}

/// Tolerances an image comparison must meet.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Largest allowed mean difference in 8-bit steps.
    pub mean_steps: f64,
    /// Largest allowed 99th-percentile difference in 8-bit steps.
    pub p99_steps: u32,
    /// Largest allowed maximum difference in 8-bit steps.
    pub max_steps: u32,
    /// Largest allowed fraction of compared pixels with a channel over `threshold` steps.
    pub over_fraction: f64,
    /// Step threshold for `over_fraction`.
    pub threshold: u32,
}

/// Compares and, on failure, writes actual/expected/diff under `target/test-output/<test>/`
/// and panics with the statistics and the folder.
pub fn assert_close(test: &str, actual: &Frame, expected: &Frame, mask: Option<&[bool]>, tol: Tolerance) -> Stats {
    let stats = compare(actual, expected, mask, tol.threshold);
    let over = stats.pixels_over_threshold as f64 / stats.pixels.max(1) as f64;
    let ok = stats.pixels > 0
        && stats.mean_steps <= tol.mean_steps
        && stats.p99_steps <= tol.p99_steps
        && stats.max_steps <= tol.max_steps
        && over <= tol.over_fraction;
    if !ok {
        let dir = write_report(&output_dir(test), actual, expected).map(|d| d.display().to_string());
        panic!("{test}: images differ beyond {tol:?}\n{stats}\nimages: {}", dir.unwrap_or_else(|e| e.to_string()));
    }
    stats
}

/// Renders on the GPU, panicking with the error.
pub fn gpu(renderer: &mut Renderer, scene: &Scene) -> Frame {
    renderer.render(scene).unwrap_or_else(|e| panic!("{}: GPU render failed: {e}", scene.name))
}

/// A base64 data URI holding `bytes`.
pub fn b64(bytes: &[u8]) -> String {
    use base64::Engine;
    format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes))
}

/// Little-endian bytes of `f32`s.
pub fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A fixed-seed xorshift64 generator: the same inputs on every run and every machine.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn bits(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A uniform `f32` in [0, 1), 24 bits of it.
    pub fn unit_f32(&mut self) -> f32 {
        (self.bits() >> 40) as f32 / (1u64 << 24) as f32
    }
}
