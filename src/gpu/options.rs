//! What a frame is rendered with: the switches the benchmarks and tests turn, and what a
//! rendered frame comes back with.

use crate::output::Frame;
use crate::plan::{FeatureSet, PlanOptions, Variant};

/// How to render: the switches the benchmarks and tests turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Evaluate for each object (or cluster) only the lights that can reach it (default on);
    /// off, every fragment evaluates every light.
    pub cull_lights: bool,
    /// Loop every light array to its capacity, empty slots included, every feature on (an
    /// upper bound for `shade bench specialize`; the image is the same).
    pub everything: bool,
    /// Use the unspecialised shader: light counts read at run time, run-time branches on the
    /// material (what specialisation is measured against; the image is the same).
    pub unspecialised: bool,
    /// Cluster the lights where the plan finds it wins (default on; see [`PlanOptions`]).
    pub clusters: bool,
    /// Measure the forward pass with GPU timestamp queries where the adapter has them.
    pub timestamps: bool,
    /// Replace the fragment work with a benchmark probe (the image is then not the scene's).
    pub probe: Probe,
    /// Evaluate the reflectance (dot products, lobes, pow) in f16, where the adapter has
    /// shader-f16; incident light stays f32.
    pub half: bool,
    /// Keep the last frame's shadow maps while the lights and casters are unchanged (default
    /// on); off, every frame renders its shadow passes (for measuring what they cost).
    pub reuse_shadows: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            cull_lights: true,
            everything: false,
            unspecialised: false,
            clusters: true,
            timestamps: false,
            probe: Probe::None,
            half: false,
            reuse_shadows: true,
        }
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
            Probe::Trivial => "fs_trivial",
            Probe::None | Probe::EmptyPass if variant.raycast => "fs_raycast_sphere",
            Probe::None | Probe::EmptyPass => "fs_main",
        }
    }
}

impl RenderOptions {
    /// The part of the options that changes what the frame plan draws.
    pub fn plan(&self) -> PlanOptions {
        PlanOptions {
            cull_lights: self.cull_lights,
            everything: self.everything,
            unspecialised: self.unspecialised,
            half: self.half,
            clusters: self.clusters,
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
