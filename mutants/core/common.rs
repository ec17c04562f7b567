//! The mutation harness's stand-in for tests/common/mod.rs (scripts/mutants.sh core): the
//! same names, for the CPU tests of the main suite's files to compile without wgpu. There is
//! no GPU here: every helper that would need one panics, and the harness skips those tests.
#![allow(dead_code)]

use shade::{Frame, Scene};

const NO_GPU: &str = "no GPU in the mutation harness (this test is skipped there)";

/// Stands in for `shade::Renderer`.
pub struct Renderer;

/// Stands in for the GPU renderer's result.
pub struct Rendered {
    pub frame: Frame,
}

impl Renderer {
    pub fn render(&mut self, _: &Scene) -> Result<Frame, String> {
        panic!("{NO_GPU}")
    }

    pub fn prepare(&mut self, _: &Scene, _: &shade::prepare::Request) -> Result<shade::prepare::Prepared, String> {
        panic!("{NO_GPU}")
    }

    pub fn draw(&mut self, _: &shade::prepare::Prepared, _: &Recording) -> Result<Rendered, String> {
        panic!("{NO_GPU}")
    }

    pub fn light_capacity(&self) -> (u32, u32) {
        panic!("{NO_GPU}")
    }

    pub fn render_with(
        &mut self,
        _: &Scene,
        _: &shade::prepare::Request,
        _: &Recording,
    ) -> Result<Rendered, String> {
        panic!("{NO_GPU}")
    }
}

/// Stands in for the GPU renderer's recording options.
#[derive(Default)]
pub struct Recording;

pub fn renderer() -> Renderer {
    panic!("{NO_GPU}")
}

pub fn renderer_with_storage(_: u64) -> Renderer {
    panic!("{NO_GPU}")
}

pub fn example_scenes() -> Vec<std::path::PathBuf> {
    panic!("{NO_GPU}")
}

pub fn gpu(_: &mut Renderer, _: &Scene) -> Frame {
    panic!("{NO_GPU}")
}

pub fn run_compute(_: &str, _: &str, _: &[u8], _: usize, _: usize) -> Vec<u8> {
    panic!("{NO_GPU}")
}

pub fn mirrors_cpu_raster(_: &Renderer) -> bool {
    panic!("{NO_GPU}")
}

#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    pub mean_steps: f64,
    pub p99_steps: u32,
    pub max_steps: u32,
    pub over_fraction: f64,
    pub threshold: u32,
}

pub fn assert_close(_: &str, _: &Frame, _: &Frame, _: Option<&[bool]>, _: Tolerance) -> shade::compare::Stats {
    panic!("{NO_GPU}")
}

pub struct Reference {
    pub traced: shade::reference::Traced,
    pub exact_raster: bool,
}

impl Reference {
    pub fn new(_: &Renderer, _: &Scene, _: shade::reference::Precision) -> Self {
        panic!("{NO_GPU}")
    }

    pub fn frame(&self) -> &Frame {
        &self.traced.frame
    }

    pub fn interior(&self, _: &Frame, _: i32) -> Vec<bool> {
        panic!("{NO_GPU}")
    }

    pub fn tolerance(&self, tol: Tolerance) -> Tolerance {
        tol
    }

    pub fn assert_within(&self, _: &str, _: &Frame, _: Option<&[bool]>) -> BoundStats {
        panic!("{NO_GPU}")
    }
}

/// What `tests/common`'s per-pixel bound comparison reports (never made here: no GPU).
pub struct BoundStats;

impl std::fmt::Display for BoundStats {
    fn fmt(&self, _: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        Ok(())
    }
}

pub struct Rng(pub u64);

impl Rng {
    pub fn bits(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    pub fn unit_f32(&mut self) -> f32 {
        (self.bits() >> 40) as f32 / (1u64 << 24) as f32
    }
}
