//! What the GPU's cluster assignment reads (`shaders/assign.wgsl`, run by `gpu::assign`): the
//! ranged path of [`super::ClusterGrid::assign`] as data, made by
//! [`super::ClusterGrid::assign_on_gpu`], so the lists are built on the device.
//!
//! **The same tests as the CPU.** Each light's tile box and slice span are the CPU's
//! (`Frustum::tile_box`, [`super::ClusterGrid::slice_of`], computed here); the pass runs one
//! invocation per row of a box (lavapipe, Mesa 22.3, ends an invocation's loops after 65 535
//! iterations in all: a light over a whole 240×180 frame lost its last rows when one
//! invocation took its whole box) and keeps each occupied cluster of the row whose view-space
//! box the reach sphere meets and whose tile's four side planes it lies within
//! (`Frustum::sphere_meets`); a spot also needs its cone to meet the cluster's bounding sphere
//! ([`super::lights::spot_reaches_sphere`]). Everything is conservative: the view-space centres
//! are computed here in f64 and rounded once, the boxes are rounded outwards, the reach carries
//! the cluster margin, and the cone's angle a further [`CONE_SLACK`] (f32 `acos` loses ~3e-4
//! rad near 0; the pass measures the angle with `atan2`, which does not, and the slack covers
//! the rest). So every light that reaches a point is in its cluster's list; a light the GPU
//! keeps and the CPU drops (one within the margins of a boundary) adds an exact zero there
//! (its window or cone is 0), so the frame is the CPU-assigned one bit for bit (tested).
//!
//! **Capacity.** The pass writes into a list buffer sized before it runs:
//! [`GpuLists::capacity`], the (cell, light) pairs each light's box can hold (its tiles times
//! its slices, or the occupied clusters of its tiles where fewer), a quarter more. The pass
//! counts what it needs; the renderer reads that count back with the frame and, where it
//! passed the capacity, draws the frame again with room for it, or fails with one line past
//! the device's limit. Never a silently short list.

use crate::scene::Camera;

/// Radians added to a spot's cutoff on the GPU, beyond the CPU test's margin.
pub const CONE_SLACK: f64 = 1e-3;

/// Threads per workgroup of the per-light and per-cluster passes (`ASSIGN_GROUP` in WGSL).
pub const ASSIGN_GROUP: u32 = 64;

/// Threads of the one workgroup that scans the counts (`SCAN_GROUP` in WGSL).
pub const SCAN_GROUP: u32 = 256;

/// The WGSL constants of `shaders/assign.wgsl`, from the ones above.
pub fn wgsl_constants() -> String {
    format!("const ASSIGN_GROUP: u32 = {ASSIGN_GROUP}u;\nconst SCAN_GROUP: u32 = {SCAN_GROUP}u;\n")
}

/// The GPU assignment's input for one frame's grid (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct GpuLists {
    /// The camera the grid was laid out for (the CPU assignment of the same grid needs it).
    pub camera: Camera,
    /// Point lights, then spot lights: view-space centre `(x, y, depth)` and the reach
    /// widened by the cluster margin.
    pub lights: Vec<[f32; 4]>,
    /// Per spot light: its view-space unit axis and cutoff angle (radians, widened).
    pub cones: Vec<[f32; 4]>,
    /// Per tile column, then per tile row: the side planes' tangents `t₀, t₁` and `√(1 + t²)`.
    pub sides: Vec<[f32; 4]>,
    /// Per occupied cluster, two entries: its view-space box's low and high corners.
    pub boxes: Vec<[f32; 4]>,
    /// Per light, its tile box as the CPU bounds it (`Frustum::tile_box`), one work item per
    /// row: `[first column | last column << 16, first row, first item, slice mask]`; then one
    /// entry more whose item is the total (a light's rows are the items up to the next one's).
    pub rows: Vec<[u32; 4]>,
    /// Point and spot lights.
    pub counts: (u32, u32),
    /// How many of each kind, from the first, cast shadows.
    pub shadowed: (u32, u32),
    /// Light indices the list buffer holds to begin with (see the module doc).
    pub capacity: usize,
}
