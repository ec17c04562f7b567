//! Orbit-pan-zoom camera control around the camera's target.

use crate::scene::Camera;
use glam::{DQuat, DVec3};

/// Applies a drag of `(dx, dy)` pixels: orbit about the target (yaw about `up`, pitch
/// about the camera's right axis, kept away from the poles).
pub fn orbit(camera: &mut Camera, dx: f64, dy: f64) {
    let up = camera.up.normalize_or(DVec3::Y);
    let offset = camera.eye - camera.target;
    let right = offset.cross(up).normalize_or(DVec3::X);
    let yaw = DQuat::from_axis_angle(up, -dx * 0.01);
    let mut next = yaw * offset;
    let pitched = DQuat::from_axis_angle(right, dy * 0.01) * next;
    // Guards the pole: never let the view direction become parallel to up.
    if pitched.normalize().dot(up).abs() < 0.995 {
        next = pitched;
    }
    camera.eye = camera.target + next;
}

/// Pans eye and target together in the view plane, scaled by the distance.
pub fn pan(camera: &mut Camera, dx: f64, dy: f64) {
    let offset = camera.eye - camera.target;
    let distance = offset.length();
    let up = camera.up.normalize_or(DVec3::Y);
    let right = up.cross(offset).normalize_or(DVec3::X);
    let true_up = offset.cross(right).normalize_or(up);
    let shift = (right * -dx + true_up * dy) * distance * 0.002;
    camera.eye += shift;
    camera.target += shift;
}

/// Zooms towards the target by `0.9^steps` (wheel steps), never onto it.
pub fn zoom(camera: &mut Camera, steps: f64) {
    let offset = camera.eye - camera.target;
    let scaled = offset * 0.9f64.powf(steps);
    if scaled.length() > camera.near * 2.0 {
        camera.eye = camera.target + scaled;
    }
}
