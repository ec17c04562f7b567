//! The camera: right-handed look-at with a vertical field of view.

use glam::{DMat4, DVec3, DVec4};

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, world space.
    pub eye: DVec3,
    /// The point looked at.
    pub target: DVec3,
    /// Up direction (need not be unit or orthogonal to the view).
    pub up: DVec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f64,
    /// Near clip distance, > 0.
    pub near: f64,
    /// Far clip distance, > near.
    pub far: f64,
}

impl Camera {
    /// A camera at `eye` looking at `target` with +Y up, 45° field of view, near 0.1, far 100.
    pub fn looking_at(eye: DVec3, target: DVec3) -> Self {
        Self { eye, target, up: DVec3::Y, fov_y_deg: 45.0, near: 0.1, far: 100.0 }
    }

    /// World-to-view matrix (right-handed, looking down −Z).
    pub fn view(&self) -> DMat4 {
        glam::dcamera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// View-to-clip matrix, depth mapped to [0, 1] as wgpu expects.
    pub fn projection(&self, aspect: f64) -> DMat4 {
        glam::dcamera::rh::proj::directx::perspective(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }

    /// World-to-clip matrix for an image of `width × height` pixels.
    pub fn view_projection(&self, width: u32, height: u32) -> DMat4 {
        self.projection(width as f64 / height as f64) * self.view()
    }

    /// The world-space ray (origin, unit direction) through the image point `(px, py)`
    /// in pixels, row 0 at the top: pixel centres are at `(i + ½, j + ½)`.
    pub fn ray(&self, width: u32, height: u32, px: f64, py: f64) -> (DVec3, DVec3) {
        let ndc_x = 2.0 * px / width as f64 - 1.0;
        let ndc_y = 1.0 - 2.0 * py / height as f64;
        let inverse = self.view_projection(width, height).inverse();
        let far = inverse * DVec4::new(ndc_x, ndc_y, 1.0, 1.0);
        let far = far.truncate() / far.w;
        (self.eye, (far - self.eye).normalize())
    }
}
