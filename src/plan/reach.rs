//! Light reach with a stated error bound: `[output] light_error = E`, in 8-bit steps of the
//! final image (0, the default: no light without a range is ever culled).
//!
//! **Rule.** Let `N` be the number of point and spot lights without a `range`. Each gets
//! the reach
//!
//! ```text
//! r = √(L ρ / ε),   ε = E / (N · 255 · 12.92)
//! ```
//!
//! where `L` is its largest radiance component (colour × intensity) and `ρ` the largest
//! component of `R_d + R_s` over the materials drawn; it is culled wherever it is farther
//! than `r` (from an object's bounds, or from a cluster's).
//!
//! **Why the bound holds.** At a distance `d > r` a light delivers to a surface at most
//! `att · L · (R_d max(n·l, 0) + R_s lobe) ≤ (R_d + R_s) L / d² < ρ L / r² = ε` per channel:
//! the spot cone, `n·l`, the lobe, the shadow visibility, textures and vertex colours are
//! all at most 1. A pixel loses at most the `N` lights without a range, so what culling
//! removes at a pixel sums to less than `N ε = E / (255 · 12.92)` in linear light, per
//! channel (lights with a range lose nothing: their window is exactly 0 past it). Averaging
//! samples (MSAA), blending (`α c_s + (1 − α) c_d`) and Gouraud interpolation are convex
//! combinations and keep the bound. The display transform — clamping to `[0, 1]`, then the
//! sRGB curve, whose slope is at most 12.92 (its linear segment) — moves the encoded value
//! by less than `12.92 · N ε = E / 255`: less than `E` steps of the 8-bit image before
//! rounding (rounding to the nearest code may add one step where a value sits on a code
//! boundary).

use super::lights::LightReach;
use crate::lighting::f64::LightSet;
use crate::scene::Scene;

/// The slope of the sRGB encode at its steepest (the linear segment near black).
pub const SRGB_MAX_SLOPE: f64 = 12.92;

/// The reach of `set`'s lights in `scene` with the error bound `error_steps` (`E`): ranges
/// where lights have them, `√(L ρ / ε)` where they have none (see the module's rule), and
/// unlimited for those if `E` is 0.
pub fn reach(scene: &Scene, set: &LightSet, error_steps: f64) -> LightReach {
    let mut reach = LightReach::ranges(set);
    let unranged = reach.points.iter().chain(&reach.spots).filter(|r| !r.is_finite()).count();
    if !(error_steps > 0.0) || unranged == 0 {
        return reach;
    }
    let epsilon = error_steps / (unranged as f64 * 255.0 * SRGB_MAX_SLOPE);
    let rho = max_reflectance(scene);
    let bounded = |radiance: glam::DVec3| (radiance.max_element().max(0.0) * rho / epsilon).sqrt();
    for (r, light) in reach.points.iter_mut().zip(&set.points) {
        if !r.is_finite() {
            *r = bounded(light.radiance);
        }
    }
    for (r, light) in reach.spots.iter_mut().zip(&set.spots) {
        if !r.is_finite() {
            *r = bounded(light.radiance);
        }
    }
    reach
}

/// The largest component of `R_d + R_s` over the materials objects are drawn with.
pub fn max_reflectance(scene: &Scene) -> f64 {
    scene
        .objects
        .iter()
        .map(|o| {
            let m = &scene.materials[o.material].material;
            (m.diffuse + m.specular).max_element()
        })
        .fold(0.0, f64::max)
}
