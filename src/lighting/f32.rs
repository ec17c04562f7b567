//! The lighting maths in `f32` (what the GPU computes), from the same source files as [`super::f64`].

/// The scalar type these functions compute in.
pub type Real = f32;
/// The 2-vector type.
pub type Vec2 = glam::Vec2;
/// The 3-vector type these functions compute in.
pub type Vec3 = glam::Vec3;
/// The 4-vector type.
pub type Vec4 = glam::Vec4;
/// The 4×4 matrix type.
pub type Mat4 = glam::Mat4;

#[path = "area.rs"]
mod area;
#[path = "maths.rs"]
mod maths;
#[path = "shadow.rs"]
mod shadow;
pub use area::*;
pub use maths::*;
pub use shadow::*;
