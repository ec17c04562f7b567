//! Packing a frame's values (camera, lights, clusters, shadow views, materials, objects)
//! into the GPU-layout twins of `layout.rs`, in `f32`.

use super::layout::*;
use crate::lighting::constants::{MAX_DIRECTIONAL_LIGHTS, UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS};
use crate::lighting::f32 as lit;
use crate::plan::LightList;
use bytemuck::Zeroable;
use glam::{Mat3, Mat4, Vec3};

impl CameraRaw {
    /// Packs the camera matrix, eye, directional-light count and summed ambient light.
    pub fn new(view_proj: Mat4, eye: Vec3, directionals: u32, ambient: Vec3) -> Self {
        Self {
            view_proj: view_proj.to_cols_array_2d(),
            eye: eye.into(),
            directionals,
            ambient: ambient.into(),
            _pad1: 0.0,
        }
    }
}

impl LightsRaw {
    /// Packs a light set and each shadowed light's first shadow view; lights past the
    /// capacity are dropped (validation refuses them first).
    pub fn new(set: &lit::LightSet, shadows: &crate::plan::ShadowViews) -> Self {
        let mut raw = Self::zeroed();
        fill(&mut raw.points, point_lights(set, shadows));
        fill(&mut raw.spots, spot_lights(set, shadows));
        fill(&mut raw.directionals, directional_lights(set, shadows));
        raw
    }

    /// The size in bytes of the storage light arrays at `capacity` (points, spots): each
    /// struct's size times its array's length, the directional array included.
    pub fn storage_size(capacity: (u32, u32)) -> u64 {
        let size = |n: u32, bytes: usize| u64::from(n) * bytes as u64;
        size(capacity.0, size_of::<PointLightRaw>())
            + size(capacity.1, size_of::<SpotLightRaw>())
            + size(MAX_DIRECTIONAL_LIGHTS, size_of::<DirectionalLightRaw>())
    }

    /// The light arrays as a storage buffer's bytes: the same structs, with the storage
    /// `capacity` (points, spots: [`crate::plan::FeatureSet::light_capacity`]) instead of the
    /// uniform one.
    pub fn storage_bytes(set: &lit::LightSet, shadows: &crate::plan::ShadowViews, capacity: (u32, u32)) -> Vec<u8> {
        let mut points = vec![PointLightRaw::zeroed(); capacity.0 as usize];
        let mut spots = vec![SpotLightRaw::zeroed(); capacity.1 as usize];
        let mut directionals = vec![DirectionalLightRaw::zeroed(); MAX_DIRECTIONAL_LIGHTS as usize];
        fill(&mut points, point_lights(set, shadows));
        fill(&mut spots, spot_lights(set, shadows));
        fill(&mut directionals, directional_lights(set, shadows));
        [bytemuck::cast_slice(&points), bytemuck::cast_slice(&spots), bytemuck::cast_slice(&directionals)].concat()
    }
}

/// Writes `items` into the first slots (those past the slots are dropped).
fn fill<T>(slots: &mut [T], items: impl Iterator<Item = T>) {
    slots.iter_mut().zip(items).for_each(|(slot, item)| *slot = item);
}

/// A set's point lights as the GPU reads them, with each shadowed one's first view.
fn point_lights<'a>(
    set: &'a lit::LightSet,
    shadows: &'a crate::plan::ShadowViews,
) -> impl Iterator<Item = PointLightRaw> + 'a {
    set.points.iter().enumerate().map(|(i, p)| {
        let shadow = shadows.points.get(i).copied().unwrap_or(0);
        PointLightRaw { position: p.position.into(), range: p.range, radiance: p.radiance.into(), shadow }
    })
}

/// A set's spot lights as the GPU reads them.
fn spot_lights<'a>(
    set: &'a lit::LightSet,
    shadows: &'a crate::plan::ShadowViews,
) -> impl Iterator<Item = SpotLightRaw> + 'a {
    set.spots.iter().enumerate().map(|(i, s)| {
        let (shadow, cube) = shadows.spots.get(i).copied().unwrap_or((0, false));
        SpotLightRaw {
            position: s.position.into(),
            cos_cutoff: s.cos_cutoff,
            axis: s.axis.into(),
            exponent: s.exponent,
            radiance: s.radiance.into(),
            range: s.range,
            cos_inner: s.cos_inner,
            shadow,
            shadow_cube: cube.into(),
            _pad0: 0.0,
        }
    })
}

/// A set's directional lights as the GPU reads them.
fn directional_lights<'a>(
    set: &'a lit::LightSet,
    shadows: &'a crate::plan::ShadowViews,
) -> impl Iterator<Item = DirectionalLightRaw> + 'a {
    set.directionals.iter().enumerate().map(|(i, d)| {
        let (shadow, cascades) = shadows.directionals.get(i).copied().unwrap_or((0, 0));
        DirectionalLightRaw { to_light: d.to_light.into(), shadow, radiance: d.radiance.into(), cascades }
    })
}

impl AreaLightsRaw {
    /// Packs a light set's rect, sphere and disc lights (a shadowed sphere with its first view in
    /// `shadows`) and the LTC table of its lobe (`blinn`: Blinn-Phong).
    pub fn new(set: &lit::LightSet, blinn: bool, shadows: &crate::plan::ShadowViews) -> Self {
        let mut raw = Self::zeroed();
        fill(
            &mut raw.rects,
            set.rects.iter().enumerate().map(|(i, r)| RectLightRaw {
                centre: r.centre.into(),
                shadow: shadows.rects.get(i).copied().unwrap_or(0),
                half_width: r.half_width.into(),
                half_height: r.half_height.into(),
                radiance: r.radiance.into(),
                ..RectLightRaw::zeroed()
            }),
        );
        fill(
            &mut raw.discs,
            set.discs.iter().enumerate().map(|(i, d)| DiscLightRaw {
                centre: d.centre.into(),
                shadow: shadows.discs.get(i).copied().unwrap_or(0),
                normal: d.normal.into(),
                radius: d.radius,
                radiance: d.radiance.into(),
                _pad0: 0.0,
            }),
        );
        fill(
            &mut raw.spheres,
            set.spheres.iter().enumerate().map(|(i, s)| {
                let (shadow, cube) = shadows.spheres.get(i).copied().unwrap_or((0, true));
                SphereLightRaw {
                    centre: s.centre.into(),
                    radius: s.radius,
                    radiance: s.radiance.into(),
                    shadow,
                    axis: s.cone.axis.into(),
                    cos_cutoff: s.cone.cos_cutoff,
                    cos_inner: s.cone.cos_inner,
                    exponent: s.cone.exponent,
                    cube: cube.into(),
                    _pad0: 0.0,
                }
            }),
        );
        fill(&mut raw.ltc, lit::ltc_table(blinn).iter().map(|&e| e.into()));
        raw
    }
}

impl ClustersRaw {
    /// Packs a cluster grid's parameters.
    pub fn new(grid: &crate::plan::ClusterGrid) -> Self {
        Self {
            forward: grid.forward.as_vec3().into(),
            near: grid.near as f32,
            size: [grid.size.0 as f32, grid.size.1 as f32],
            tile_px: grid.tile_px as f32,
            slice_log: grid.slice_log() as f32,
            tiles: [grid.tiles.0, grid.tiles.1],
            slices: grid.slices,
            _pad0: 0,
        }
    }
}

impl ShadowViewsRaw {
    /// Packs a frame's shadow views in `f32` (views past the capacity are dropped:
    /// validation refuses them first).
    pub fn new(shadows: &crate::plan::ShadowViews) -> Self {
        let mut raw = Self::zeroed();
        for (slot, (v, t)) in raw.views.iter_mut().zip(shadows.views.iter().zip(&shadows.atlas.tiles)) {
            *slot = ShadowViewRaw::new(v, t);
        }
        raw
    }
}

impl ShadowViewRaw {
    /// One view in `f32`, its map at `tile` of the atlas.
    pub fn new(v: &crate::lighting::f64::ShadowView, tile: &crate::plan::Tile) -> Self {
        Self {
            view_proj: v.view_proj.as_mat4().to_cols_array_2d(),
            inverse: v.inverse.as_mat4().to_cols_array_2d(),
            texel: v.texel as f32,
            resolution: v.resolution as f32,
            softness: v.softness,
            layer: tile.layer,
            origin: [tile.x, tile.y],
            _pad0: [0; 2],
        }
    }
}

impl MaterialRaw {
    /// Packs a material.
    pub fn new(m: &lit::Material) -> Self {
        Self {
            ambient: m.ambient.into(),
            shininess: m.shininess,
            diffuse: m.diffuse.into(),
            _pad0: 0.0,
            specular: m.specular.into(),
            _pad1: 0.0,
            emissive: m.emissive.into(),
            _pad2: 0.0,
        }
    }
}

impl ObjectRaw {
    /// Packs a model matrix, its normal matrix, a material, its `[opacity, alpha cutoff]`
    /// and the object's light lists.
    pub fn new(
        model: Mat4,
        normal_matrix: Mat3,
        material: &lit::Material,
        alpha: [f32; 2],
        lights: &LightList,
    ) -> Self {
        let c = normal_matrix.to_cols_array_2d();
        let mut raw = Self {
            model: model.to_cols_array_2d(),
            normal_matrix: c.map(|col| [col[0], col[1], col[2], 0.0]),
            material: MaterialRaw::new(material),
            surface: [alpha[0], alpha[1], 0.0, 0.0],
            eye_object: [0.0; 4],
            light_counts: [
                lights.points.len() as u32,
                lights.spots.len() as u32,
                lights.shadowed_points,
                lights.shadowed_spots,
            ],
            point_lights: Zeroable::zeroed(),
            spot_lights: Zeroable::zeroed(),
        };
        for (k, &i) in lights.points.iter().enumerate().take(UNIFORM_POINT_LIGHTS as usize) {
            raw.point_lights[k / 4][k % 4] = i;
        }
        for (k, &i) in lights.spots.iter().enumerate().take(UNIFORM_SPOT_LIGHTS as usize) {
            raw.spot_lights[k / 4][k % 4] = i;
        }
        raw
    }
}
