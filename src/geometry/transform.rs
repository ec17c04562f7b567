//! Placement of an object in the world: `M = T · Rz · Ry · Rx · S · B`, and the normal
//! matrix, the inverse transpose of its upper 3×3.

use glam::{DMat3, DMat4, DVec3};

/// Translate, rotate (degrees, X then Y then Z) and scale, applied after a base
/// matrix (identity, or a glTF node's world matrix).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation.
    pub translate: DVec3,
    /// Rotation in degrees about X, Y, Z, applied X first: `R = Rz·Ry·Rx`.
    pub rotate_deg: DVec3,
    /// Scale per axis.
    pub scale: DVec3,
    /// Applied first (to object space): identity for procedural shapes.
    pub base: DMat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self { translate: DVec3::ZERO, rotate_deg: DVec3::ZERO, scale: DVec3::ONE, base: DMat4::IDENTITY }
    }
}

impl Transform {
    /// Object-to-world matrix `M = T · Rz · Ry · Rx · S · B` (B the base matrix).
    pub fn matrix(&self) -> DMat4 {
        let r = self.rotate_deg * (std::f64::consts::PI / 180.0);
        DMat4::from_translation(self.translate)
            * DMat4::from_rotation_z(r.z)
            * DMat4::from_rotation_y(r.y)
            * DMat4::from_rotation_x(r.x)
            * DMat4::from_scale(self.scale)
            * self.base
    }

    /// Normal matrix: the inverse transpose of the upper 3×3 of [`Self::matrix`].
    pub fn normal_matrix(&self) -> DMat3 {
        DMat3::from_mat4(self.matrix()).inverse().transpose()
    }

    /// Whether the transform mirrors (negative determinant), which flips winding.
    pub fn mirrors(&self) -> bool {
        self.matrix().determinant() < 0.0
    }
}
