//! Shadow maps on the CPU, mirroring the GPU's shadow pass: each view's depth is
//! rasterised with the same vertex snapping, fill rule and near/far clipping as the
//! forward pass (see `reference/triangles.rs`), stored rounded to `f32` as `Depth32Float` keeps
//! it, and read through the same lookup ([`crate::lighting::f64::view_visibility`]).

use super::depth::{DepthCaster, depth_raster};
use crate::lighting::LightRef;
use crate::lighting::f64::{self as lit, Incident, LightSet};
use crate::plan::{Coverage, ShadowViews};
use crate::prepare::Prepared;
use glam::DVec3;

/// A scene's shadow views and their depth maps (row-major, `resolution²` each).
#[derive(Clone, Debug, Default)]
pub struct ShadowMaps {
    /// The views, as the GPU renders them.
    pub views: ShadowViews,
    /// One depth map per view.
    pub maps: Vec<Vec<f32>>,
}

impl ShadowMaps {
    /// Renders the maps of the frame's shadow views (none without shadowed lights), with the
    /// plan's casters as they cast and the coverage the plan gives them, as on the GPU.
    pub fn render(frame: &Prepared) -> Self {
        let (scene, plan) = (frame.scene(), frame.plan());
        if plan.shadows.views.is_empty() {
            return Self::default();
        }
        let casters: Vec<DepthCaster<'_>> = plan
            .casters
            .iter()
            .zip(frame.caster_meshes())
            .map(|(&(i, coverage), drawn)| {
                let o = &scene.objects[i];
                DepthCaster {
                    model: o.transform.matrix(),
                    mesh: &drawn.mesh,
                    masked: (coverage != Coverage::Opaque).then_some(&scene.materials[o.material]),
                }
            })
            .collect();
        let views = plan.shadows.clone();
        let maps = (views.views.iter().zip(&views.casters))
            .map(|(v, culled)| {
                let drawn: Vec<DepthCaster<'_>> = culled.iter().map(|&k| casters[k as usize]).collect();
                depth_raster(v.view_proj, v.resolution as u32, &drawn)
            })
            .collect();
        Self { views, maps }
    }

    /// Visibility in `[0, 1]` at `x` (shading normal `n`, geometric normal `g`) of light
    /// `light` of the full light set `set`, which delivers `incident`: 1 for lights without
    /// shadows and wherever the light's contribution is 0 anyway (as the GPU skips the lookup).
    pub fn visibility(
        &self,
        set: &LightSet,
        light: LightRef,
        x: DVec3,
        (n, g): (DVec3, DVec3),
        incident: &Incident,
    ) -> f64 {
        // An area light's contribution is not 0 where it is asked (its centre may lie below
        // the horizon while part of it does not).
        let area = match light {
            LightRef::Sphere(i) if i < set.shadowed_spheres => {
                let s = &set.spheres[i];
                let soft = lit::SoftLight {
                    centre: s.centre,
                    radius: s.radius,
                    half_width: DVec3::ZERO,
                    half_height: DVec3::ZERO,
                    round: false,
                };
                Some((self.views.spheres[i], soft))
            }
            LightRef::Rect(i) if i < set.shadowed_rects => {
                let r = &set.rects[i];
                let soft = lit::SoftLight {
                    centre: r.centre,
                    radius: 0.0,
                    half_width: r.half_width,
                    half_height: r.half_height,
                    round: false,
                };
                Some(((self.views.rects[i], true), soft))
            }
            LightRef::Disc(i) if i < set.shadowed_discs => {
                let d = &set.discs[i];
                // Its perpendicular radii, as the disc's octagon takes them (`disc_octagon`).
                let u = lit::perpendicular(d.normal);
                let soft = lit::SoftLight {
                    centre: d.centre,
                    radius: 0.0,
                    half_width: u * d.radius,
                    half_height: d.normal.cross(u) * d.radius,
                    round: true,
                };
                Some(((self.views.discs[i], true), soft))
            }
            LightRef::Sphere(_) | LightRef::Rect(_) | LightRef::Disc(_) => return 1.0,
            _ => None,
        };
        if let Some(((first, cube), soft)) = area {
            let view = first + if cube { lit::cube_face(x - soft.centre) } else { 0 };
            let g = lit::facing_light(g, incident.l);
            return lit::soft_visibility(&self.views.views[view as usize], x, g, &soft, self.depths(view));
        }
        if !lit::needs_visibility(incident, n) {
            return 1.0;
        }
        let view = match light {
            LightRef::Point(i) if i < set.shadowed_points => {
                self.views.points[i] + lit::cube_face(x - set.points[i].position)
            }
            LightRef::Spot(i) if i < set.shadowed_spots => {
                let (first, cube) = self.views.spots[i];
                first + if cube { lit::cube_face(x - set.spots[i].position) } else { 0 }
            }
            LightRef::Directional(i) if i < set.shadowed_directionals => {
                let (first, count) = self.views.directionals[i];
                if count > 1 {
                    let views = &self.views.views[first as usize..][..count as usize];
                    let weight = |c: u32| lit::cascade_weight(&views[c as usize], x);
                    let facing = lit::facing_light(g, incident.l);
                    return lit::cascade_blend(count, weight, |c| self.view_visibility(first + c, x, facing));
                }
                first
            }
            _ => return 1.0,
        };
        self.view_visibility(view, x, lit::facing_light(g, incident.l))
    }

    /// Visibility at `x` (geometric normal `g` facing the light) in view `view`.
    fn view_visibility(&self, view: u32, x: DVec3, g: DVec3) -> f64 {
        lit::view_visibility(&self.views.views[view as usize], x, g, self.depths(view))
    }

    /// The stored depth at `(column, row)` of view `view`'s map.
    fn depths(&self, view: u32) -> impl Fn(u32, u32) -> f64 + '_ {
        let (map, side) = (&self.maps[view as usize], self.views.views[view as usize].resolution as usize);
        move |col, row| map[row as usize * side + col as usize] as f64
    }
}
