//! What the device a frame is drawn on offers its plan: handed in by the caller (the GPU
//! renderer asks its adapter, the CPU rasteriser has no limits of its own), so that nothing
//! that plans a frame asks the GPU itself.

use crate::scene::MAX_IMAGE_SIDE;

/// What a device offers the frame's plan and the error budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// Arithmetic in f16 (wgpu's `SHADER_F16`).
    pub half: bool,
    /// The largest side of a 2-D texture, in texels: frames and shadow maps.
    pub max_texture_side: u32,
    /// The largest storage buffer binding, in bytes (wgpu's `max_storage_buffer_binding_size`):
    /// it bounds the cluster lists ([`Capabilities::max_cluster_indices`]) and the storage
    /// light arrays.
    pub max_storage_bytes: u64,
    /// Cluster lists go to the device under [`super::Assignment::Auto`]: it is a GPU of its
    /// own (wgpu's device type is not `Cpu`). On lavapipe, where the "GPU" is these same
    /// cores, the CPU's assignment was measured 10–20× faster (`shade bench lights`); no
    /// discrete GPU has been measured.
    pub gpu_assignment: bool,
    /// The loop iterations one shader invocation may run in all, where the driver ends its
    /// loops there (`None`: no limit). llvmpipe (lavapipe, Mesa 22.3.6) stops every loop of an
    /// invocation after 65 535 iterations together (`LP_MAX_TGSI_LOOP_ITERATIONS`): a fragment
    /// looping over 70 000 lights silently summed 65 535 of them (measured; SwiftShader summed
    /// all). The frame's plan bounds its fragments' loops ([`super::FramePlan::fragment_loops`])
    /// and is refused past it.
    pub loop_limit: Option<u64>,
}

impl Capabilities {
    /// The CPU references: f64 shading (no f16), frames up to the scene's own limit, and the
    /// storage binding every WebGPU adapter offers (128 MiB).
    pub const CPU: Self = Self {
        half: false,
        max_texture_side: MAX_IMAGE_SIDE,
        max_storage_bytes: 1 << 27,
        gpu_assignment: false,
        loop_limit: None,
    };

    /// The most light indices the cluster lists may hold: the storage binding's u32s, at most
    /// [`super::MAX_CLUSTER_INDICES`].
    pub fn max_cluster_indices(&self) -> usize {
        usize::try_from(self.max_storage_bytes / 4).unwrap_or(usize::MAX).min(super::MAX_CLUSTER_INDICES)
    }
}

impl Default for Capabilities {
    /// [`Capabilities::CPU`].
    fn default() -> Self {
        Self::CPU
    }
}
