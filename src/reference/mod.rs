//! CPU references: an analytic ray-caster (ground truth) and, for GPU parity, a
//! rasteriser that mirrors the GPU pipeline, drawing from the same frame plan
//! ([`crate::plan`]) as the GPU. Both shade through [`crate::lighting`], the Rust twin of
//! the WGSL. Nothing here imports [`crate::gpu`].

mod depth;
pub mod raster;
pub mod raycast;
pub mod shadow;
mod triangles;

pub use raster::{NO_OBJECT, Precision, Traced, rasterize, rasterize_traced, rasterize_with_ids};
pub use raycast::{Hit, intersect_scene, object_ids, raycast};
