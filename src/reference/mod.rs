//! CPU references: an analytic ray-caster (ground truth) and, for GPU parity, a
//! rasteriser that mirrors the GPU pipeline. Both shade through
//! [`crate::lighting`], the Rust twin of the WGSL.

pub mod raster;
pub mod raycast;
pub mod shadow;

pub use raster::{NO_OBJECT, Precision, Traced, rasterize, rasterize_traced, rasterize_with_ids};
pub use raycast::{Hit, intersect_scene, raycast};
