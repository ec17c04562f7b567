//! The pure maths of shade, compiled from the main crate's own source files (see
//! Cargo.toml): what `scripts/mutants.sh` mutates and the maths tests check.
#![allow(dead_code)]

#[path = "../src/geometry/mod.rs"]
pub mod geometry;
#[path = "../src/lighting/mod.rs"]
pub mod lighting;
#[path = "../src/scene/camera.rs"]
mod camera;

/// The scene types the maths tests use.
pub mod scene {
    pub use super::camera::Camera;
    pub use crate::geometry::{Shape, Transform};
}
