//! The cost model: GPU milliseconds a configuration of one object adds to a frame, from
//! the slopes `shade bench scaling` fits (triangles, pixels, lights) and two shading
//! factors from the accuracy study.
//!
//! ```text
//! cost = t_tri · triangles + t_px · pixels · f_shading + t_light · pixels · lights · g_shading
//!        (+ t_vertex_light · vertices · lights for Gouraud)
//! ```
//!
//! with `pixels` the object's projected area (ray-cast, its proxy cube's: on average a
//! quarter of its surface, `6 (2r)²/4 = 6r²` for the disc's `πr²`, by Cauchy's formula).

use crate::scene::Shading;

/// Milliseconds per unit of work on one adapter.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CostModel {
    /// Per thousand triangles (the triangle sweep's slope).
    pub ms_per_ktri: f64,
    /// Per megapixel shaded, before its lights (the resolution sweep's slope less its lights').
    pub ms_per_mpx: f64,
    /// Per megapixel per light evaluated (the light sweep's slope over its megapixels).
    pub ms_per_mpx_light: f64,
    /// A ray-cast fragment's cost over a mesh fragment's (the intersection and depth write).
    pub raycast_factor: f64,
    /// Per thousand vertices per light, lit in the vertex shader (Gouraud).
    pub ms_per_kvertex_light: f64,
    /// f16 reflectance's per-light cost over f32's (1: no faster, f16 is never chosen).
    pub half_factor: f64,
}

impl Default for CostModel {
    /// The fit of `shade bench scaling` on lavapipe (llvmpipe, LLVM 15, 2 cores), with the
    /// shading factors of `shade bench accuracy` on the same machine.
    fn default() -> Self {
        Self {
            ms_per_ktri: 0.09,
            ms_per_mpx: 40.0,
            ms_per_mpx_light: 0.8,
            raycast_factor: 1.5,
            ms_per_kvertex_light: 0.01,
            half_factor: 1.0,
        }
    }
}

impl CostModel {
    /// The model from `shade bench scaling`'s three sweeps: the light sweep's slope at
    /// `light_mpx` megapixels, the resolution sweep's slope with `res_lights` lights, the
    /// triangle sweep's slope (per thousand triangles); the shading factors are kept.
    pub fn fitted(&self, light_slope: f64, light_mpx: f64, res_slope: f64, res_lights: f64, tri_slope: f64) -> Self {
        let per_light = light_slope / light_mpx.max(1e-9);
        Self {
            ms_per_ktri: tri_slope.max(0.0),
            ms_per_mpx: (res_slope - res_lights * per_light).max(0.0),
            ms_per_mpx_light: per_light.max(0.0),
            ..*self
        }
    }

    /// The cost of drawing `triangles` (with `vertices`) over `pixels` with `lights`
    /// evaluated per fragment (or per vertex), shaded `shading`.
    pub fn object_ms(&self, shading: Shading, triangles: f64, vertices: f64, pixels: f64, lights: f64) -> f64 {
        let mpx = pixels / 1e6;
        let geometry = self.ms_per_ktri * triangles / 1e3;
        match shading {
            Shading::Raycast => {
                // The proxy cube covers 6/π of the disc on average (Cauchy: a quarter of its surface).
                let proxy = mpx * 6.0 / std::f64::consts::PI;
                self.ms_per_ktri * 0.012
                    + proxy * self.raycast_factor * (self.ms_per_mpx + self.ms_per_mpx_light * lights)
            }
            Shading::Gouraud => {
                geometry + mpx * self.ms_per_mpx + self.ms_per_kvertex_light * vertices / 1e3 * lights.max(1.0)
            }
            Shading::Flat | Shading::Phong => geometry + mpx * (self.ms_per_mpx + self.ms_per_mpx_light * lights),
        }
    }
}
