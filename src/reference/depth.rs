//! Depth-only rasterisation, as the GPU's shadow pass: what the CPU shadow maps hold.

use super::triangles::{
    BAND, ClipVertex, DrawMode, SUBPIXEL, barycentrics, caster_covers, clip_polygon, covers, screen_triangle,
};
use crate::geometry::CpuMesh;
use crate::scene::NamedMaterial;
use glam::{DMat4, DVec3};
use rayon::prelude::*;

/// A shadow caster for [`depth_raster`]: its model matrix, mesh and, for alpha-masked
/// ones, the material whose alpha decides coverage.
#[derive(Clone, Copy)]
pub(super) struct DepthCaster<'a> {
    pub model: DMat4,
    pub mesh: &'a CpuMesh,
    pub masked: Option<&'a NamedMaterial>,
}

/// Depth-only rasterisation of `casters` into a `side²` map seen through `view_proj`, as
/// the GPU's shadow pass: both faces, one sample at each texel centre, masked casters'
/// fragments kept where their alpha reaches the cutoff, `Less` against a clear of 1,
/// depths stored as `f32` (row-major, row 0 at the top).
pub(super) fn depth_raster(view_proj: DMat4, side: u32, casters: &[DepthCaster<'_>]) -> Vec<f32> {
    let mode = DrawMode { gouraud: false, blend: false, cull_back: false, raycast: false };
    let mut triangles = Vec::new();
    for (index, c) in casters.iter().enumerate() {
        let vertices: Vec<ClipVertex> = (0..c.mesh.positions.len())
            .map(|i| {
                let world = c.model.transform_point3(c.mesh.positions[i].as_dvec3());
                let (uv, tint) = (c.mesh.uv(i).as_dvec2(), c.mesh.color(i).as_dvec4());
                let zero = DVec3::ZERO;
                ClipVertex { clip: view_proj * world.extend(1.0), world, normal: zero, color: zero, uv, tint }
            })
            .collect();
        for tri in c.mesh.indices.chunks_exact(3) {
            let poly = clip_polygon([0, 1, 2].map(|k| vertices[tri[k] as usize]));
            for k in 1..poly.len().saturating_sub(1) {
                triangles.extend(screen_triangle([poly[0], poly[k], poly[k + 1]], side, side, index, mode));
            }
        }
    }
    let s = SUBPIXEL as i64;
    (0..side.div_ceil(BAND))
        .into_par_iter()
        .flat_map_iter(|band| {
            let (y0, y1) = ((band * BAND) as i64, (((band + 1) * BAND).min(side)) as i64);
            let mut depth = vec![1.0f32; (side as i64 * (y1 - y0)) as usize];
            for t in &triangles {
                let masked = casters[t.object].masked;
                for y in t.min.1.max(y0)..=t.max.1.min(y1 - 1) {
                    for x in t.min.0..=t.max.0 {
                        let p = (x * s + s / 2, y * s + s / 2);
                        if !covers(t, p) {
                            continue;
                        }
                        let b = barycentrics(t, p);
                        let z = (t.depth[0] * b[0] + t.depth[1] * b[1] + t.depth[2] * b[2]) as f32;
                        let at = ((y - y0) * side as i64 + x) as usize;
                        if z < depth[at] && masked.is_none_or(|m| caster_covers(m, t, (x, y), b)) {
                            depth[at] = z;
                        }
                    }
                }
            }
            depth
        })
        .collect()
}
