//! What a frame is rendered with: the switches the benchmarks and tests turn, and what a
//! rendered frame comes back with.

use crate::output::Frame;
use crate::plan::{FeatureSet, Variant};

/// How a prepared frame is recorded: switches that change what is measured or kept, not
/// what the frame plan decides (that is the [`crate::prepare::Request`]'s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Recording {
    /// Measure the frame's passes with GPU timestamp queries where the adapter has them.
    pub timestamps: bool,
    /// Replace the fragment work with a benchmark probe (the image is then not the scene's).
    pub probe: Probe,
    /// Keep the last frame's shadow maps while the lights and casters are unchanged (default
    /// on); off, every frame renders its shadow passes (for measuring what they cost).
    pub reuse_shadows: bool,
}

impl Default for Recording {
    fn default() -> Self {
        Self { timestamps: false, probe: Probe::None, reuse_shadows: true }
    }
}

impl Recording {
    /// The default recording with GPU timestamps.
    pub fn timed() -> Self {
        Self { timestamps: true, ..Self::default() }
    }
}

/// Benchmark probes: what a frame costs with less than the full shading.
#[derive(Clone, Copy, Debug, Default, Hash, PartialEq, Eq)]
pub enum Probe {
    /// The real shading.
    #[default]
    None,
    /// A minimal hand-written Phong loop over the point lights (`shaders/probes.wgsl`): the yardstick.
    MinimalPhong,
    /// The minimal loop with the range window, skipping lights out of range: the yardstick
    /// for ranged lights (`shade bench lights`; it draws what the shader draws).
    MinimalWindowed,
    /// The same geometry with a trivial fragment shader: the floor of rasterising it.
    Trivial,
    /// The pass with nothing drawn: clears, resolve and readback only.
    EmptyPass,
}

impl Probe {
    /// The fragment entry point the probe draws `variant` with.
    pub(super) fn entry_point(self, variant: &Variant) -> &'static str {
        match self {
            Probe::MinimalPhong => "fs_minimal_phong",
            Probe::MinimalWindowed => "fs_minimal_windowed",
            Probe::Trivial => "fs_trivial",
            Probe::None | Probe::EmptyPass if variant.raycast => "fs_raycast_sphere",
            Probe::None | Probe::EmptyPass => "fs_main",
        }
    }
}

/// A rendered frame and what it cost.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The linear float frame.
    pub frame: Frame,
    /// GPU time of the frame's passes (shadow passes and the forward pass) in milliseconds
    /// (with `timestamps`, where supported).
    pub gpu_ms: Option<f64>,
    /// The feature set the pipeline was specialised for.
    pub features: FeatureSet,
}
