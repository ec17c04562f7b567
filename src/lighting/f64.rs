//! The lighting maths in `f64` (ground truth and CPU references).

/// The scalar type these functions compute in.
pub type Real = f64;
/// The 2-vector type.
pub type Vec2 = glam::DVec2;
/// The 3-vector type these functions compute in.
pub type Vec3 = glam::DVec3;
/// The 4-vector type.
pub type Vec4 = glam::DVec4;
/// The 4×4 matrix type.
pub type Mat4 = glam::DMat4;

#[path = "area.rs"]
mod area;
#[path = "maths.rs"]
mod maths;
#[path = "shadow.rs"]
mod shadow;
pub use area::*;
pub use maths::*;
pub use shadow::*;
