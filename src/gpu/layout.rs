//! GPU-layout twins of the WGSL structs in `shaders/types.wgsl` (`…Raw` here).
//!
//! Each is `#[repr(C)]`, `Pod`, and lists its members with their byte offsets so
//! `tests/shader_layout.rs` can compare them with naga's layout of the WGSL.

use crate::lighting::constants::{
    MAX_DIRECTIONAL_LIGHTS, MAX_POINT_LIGHTS, MAX_SHADOW_VIEWS, MAX_SPOT_LIGHTS, UNIFORM_POINT_LIGHTS,
    UNIFORM_SPOT_LIGHTS,
};
use crate::lighting::f32 as lit;
use crate::plan::LightList;
use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};

/// A Rust struct that mirrors a WGSL struct.
pub trait GpuLayout: Pod {
    /// The WGSL struct's name.
    const WGSL_NAME: &'static str;
    /// `(member name, byte offset)` in declaration order.
    fn members() -> Vec<(&'static str, usize)>;
}

/// Defines a `#[repr(C)]` Pod struct and its [`GpuLayout`] member list.
macro_rules! gpu_struct {
    ($(#[$meta:meta])* $name:ident => $wgsl:literal { $($(#[$fmeta:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$meta])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Pod, Zeroable)]
        pub struct $name {
            $($(#[$fmeta])* pub $field: $ty,)*
        }
        impl GpuLayout for $name {
            const WGSL_NAME: &'static str = $wgsl;
            fn members() -> Vec<(&'static str, usize)> {
                vec![$((stringify!($field), core::mem::offset_of!($name, $field)),)*]
            }
        }
    };
}

gpu_struct! {
    /// Camera and summed ambient light.
    CameraRaw => "Camera" {
        /// World-to-clip matrix, column-major.
        view_proj: [[f32; 4]; 4],
        /// Eye position.
        eye: [f32; 3],
        /// How many directional lights the frame has (the unspecialised baseline's loop bound).
        directionals: u32,
        /// `Σ L_a`.
        ambient: [f32; 3],
        /// Padding.
        _pad1: f32,
    }
}

gpu_struct! {
    /// One point light.
    PointLightRaw => "PointLight" {
        /// Position.
        position: [f32; 3],
        /// Range of influence, 0 = unlimited.
        range: f32,
        /// `L`.
        radiance: [f32; 3],
        /// First of its six shadow views (shadowed lights only).
        shadow: u32,
    }
}

gpu_struct! {
    /// One spot light.
    SpotLightRaw => "SpotLight" {
        /// Position.
        position: [f32; 3],
        /// `cos(cutoff)`.
        cos_cutoff: f32,
        /// Unit axis.
        axis: [f32; 3],
        /// Spot exponent.
        exponent: f32,
        /// `L`.
        radiance: [f32; 3],
        /// Range of influence, 0 = unlimited.
        range: f32,
        /// `cos(inner angle)`: the soft edge starts here.
        cos_inner: f32,
        /// Its first shadow view (shadowed lights only).
        shadow: u32,
        /// 1: six shadow views (a cube), 0: one.
        shadow_cube: u32,
        /// Padding.
        _pad0: f32,
    }
}

gpu_struct! {
    /// One directional light.
    DirectionalLightRaw => "DirectionalLight" {
        /// Unit vector towards the light.
        to_light: [f32; 3],
        /// Its shadow view (shadowed lights only).
        shadow: u32,
        /// `L`.
        radiance: [f32; 3],
        /// Padding.
        _pad1: f32,
    }
}

gpu_struct! {
    /// The uniform light arrays, sized by the `MAX_…_LIGHTS` constants.
    LightsRaw => "Lights" {
        /// Point lights.
        points: [PointLightRaw; UNIFORM_POINT_LIGHTS as usize],
        /// Spot lights.
        spots: [SpotLightRaw; UNIFORM_SPOT_LIGHTS as usize],
        /// Directional lights.
        directionals: [DirectionalLightRaw; MAX_DIRECTIONAL_LIGHTS as usize],
    }
}

gpu_struct! {
    /// The cluster grid's parameters (see `crate::plan::clusters`).
    ClustersRaw => "Clusters" {
        /// Unit forward direction of the camera.
        forward: [f32; 3],
        /// Near clip distance.
        near: f32,
        /// Image size in pixels.
        size: [f32; 2],
        /// Tile side in pixels.
        tile_px: f32,
        /// `ln(far/near) / slices`.
        slice_log: f32,
        /// Tiles across and down.
        tiles: [u32; 2],
        /// Depth slices.
        slices: u32,
        /// Padding.
        _pad0: u32,
    }
}

gpu_struct! {
    /// A Phong material.
    MaterialRaw => "Material" {
        /// `R_a`.
        ambient: [f32; 3],
        /// `α`.
        shininess: f32,
        /// `R_d`.
        diffuse: [f32; 3],
        /// Padding.
        _pad0: f32,
        /// `R_s`.
        specular: [f32; 3],
        /// Padding.
        _pad1: f32,
        /// Emission.
        emissive: [f32; 3],
        /// Padding.
        _pad2: f32,
    }
}

gpu_struct! {
    /// Per-object transform and material.
    ObjectRaw => "Object" {
        /// Object-to-world matrix.
        model: [[f32; 4]; 4],
        /// Inverse transpose of the model's upper 3×3, columns padded to 16 bytes.
        normal_matrix: [[f32; 4]; 3],
        /// The object's material.
        material: MaterialRaw,
        /// `[opacity, alpha cutoff, 0, 0]` of the object's material.
        surface: [f32; 4],
        /// The eye in object space, and the sphere's radius (ray-cast spheres).
        eye_object: [f32; 4],
        /// `[point count, spot count, shadowed points, shadowed spots]` of the object's light lists.
        light_counts: [u32; 4],
        /// Indices of the point lights the object evaluates, four a slot.
        point_lights: [[u32; 4]; UNIFORM_POINT_LIGHTS as usize / 4],
        /// Indices of the spot lights the object evaluates, four a slot.
        spot_lights: [[u32; 4]; UNIFORM_SPOT_LIGHTS as usize / 4],
    }
}

gpu_struct! {
    /// One shadow view.
    ShadowViewRaw => "ShadowView" {
        /// World → clip.
        view_proj: [[f32; 4]; 4],
        /// Clip → world.
        inverse: [[f32; 4]; 4],
        /// World size of a texel per unit of clip `w`.
        texel: f32,
        /// Map side in texels.
        resolution: f32,
        /// PCF radius in texels.
        softness: u32,
        /// Padding.
        _pad0: f32,
    }
}

gpu_struct! {
    /// Every shadow view of a frame.
    ShadowViewsRaw => "ShadowViews" {
        /// The views, sized by `MAX_SHADOW_VIEWS`.
        views: [ShadowViewRaw; MAX_SHADOW_VIEWS as usize],
    }
}

gpu_struct! {
    /// One row of the lighting parity table (tests only).
    ParityInputRaw => "ParityInput" {
        /// Unit normal.
        n: [f32; 3],
        /// `α`.
        shininess: f32,
        /// Unit vector to the light.
        l: [f32; 3],
        /// Base for `safe_pow`.
        base: f32,
        /// Unit view vector.
        v: [f32; 3],
        /// Exponent for `safe_pow`, `spot_cone` and the spot light.
        exponent: f32,
        /// Shaded point.
        x: [f32; 3],
        /// Spot `cos(cutoff)`.
        cos_cutoff: f32,
        /// Light position.
        light_position: [f32; 3],
        /// `cos φ` for `spot_cone`.
        cos_phi: f32,
        /// Spot axis.
        axis: [f32; 3],
        /// `d²` for `inverse_square`.
        dist_sq: f32,
        /// `R_d` (also `R_a`).
        diffuse: [f32; 3],
        /// Light range (0 = unlimited).
        range: f32,
        /// `R_s`.
        specular: [f32; 3],
        /// Spot `cos(inner angle)`.
        cos_inner: f32,
    }
}

gpu_struct! {
    /// The lighting functions' results for one parity row (tests only).
    ParityOutputRaw => "ParityOutput" {
        /// `safe_pow(base, exponent)`.
        safe_pow: f32,
        /// `phong_lobe(n, l, v, α)`.
        phong_lobe: f32,
        /// `blinn_lobe(n, l, v, α)`.
        blinn_lobe: f32,
        /// `spot_cone(cos_phi, cos_cutoff, cos_inner, exponent)`.
        spot_cone: f32,
        /// `reflectance(.., blinn = false)`.
        reflectance_phong: [f32; 3],
        /// `inverse_square(dist_sq)`.
        inverse_square: f32,
        /// `reflectance(.., blinn = true)`.
        reflectance_blinn: [f32; 3],
        /// `range_window(dist_sq, range)`.
        range_window: f32,
        /// `point_incident(..).l`.
        point_l: [f32; 3],
        /// Padding.
        _pad1: f32,
        /// `point_incident(..).radiance`.
        point_radiance: [f32; 3],
        /// Padding.
        _pad2: f32,
        /// `spot_incident(..).l`.
        spot_l: [f32; 3],
        /// Padding.
        _pad3: f32,
        /// `spot_incident(..).radiance`.
        spot_radiance: [f32; 3],
        /// Padding.
        _pad4: f32,
        /// `point_incident_unlimited(..).radiance` (its `l` is `point_l`'s).
        point_unlimited_radiance: [f32; 3],
        /// Padding.
        _pad5: f32,
    }
}

/// One vertex as uploaded: position then normal (not a uniform; no WGSL struct).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct VertexRaw {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space normal.
    pub normal: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
    /// Linear RGBA vertex colour (white where the mesh has none).
    pub color: [f32; 4],
}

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
        for (slot, p) in raw.points.iter_mut().zip(point_lights(set, shadows)) {
            *slot = p;
        }
        for (slot, s) in raw.spots.iter_mut().zip(spot_lights(set, shadows)) {
            *slot = s;
        }
        for (slot, d) in raw.directionals.iter_mut().zip(directional_lights(set, shadows)) {
            *slot = d;
        }
        raw
    }

    /// The light arrays as a storage buffer's bytes: the same structs, with the scene
    /// capacities (`MAX_…_LIGHTS`) instead of the uniform ones.
    pub fn storage_bytes(set: &lit::LightSet, shadows: &crate::plan::ShadowViews) -> Vec<u8> {
        let mut points = vec![PointLightRaw::zeroed(); MAX_POINT_LIGHTS as usize];
        let mut spots = vec![SpotLightRaw::zeroed(); MAX_SPOT_LIGHTS as usize];
        let mut directionals = vec![DirectionalLightRaw::zeroed(); MAX_DIRECTIONAL_LIGHTS as usize];
        for (slot, p) in points.iter_mut().zip(point_lights(set, shadows)) {
            *slot = p;
        }
        for (slot, s) in spots.iter_mut().zip(spot_lights(set, shadows)) {
            *slot = s;
        }
        for (slot, d) in directionals.iter_mut().zip(directional_lights(set, shadows)) {
            *slot = d;
        }
        [bytemuck::cast_slice(&points), bytemuck::cast_slice(&spots), bytemuck::cast_slice(&directionals)].concat()
    }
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
        let shadow = shadows.directionals.get(i).copied().unwrap_or(0);
        DirectionalLightRaw { to_light: d.to_light.into(), shadow, radiance: d.radiance.into(), _pad1: 0.0 }
    })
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
    pub fn new(views: &[crate::lighting::f64::ShadowView]) -> Self {
        let mut raw = Self::zeroed();
        for (slot, v) in raw.views.iter_mut().zip(views) {
            *slot = ShadowViewRaw::new(v);
        }
        raw
    }
}

impl ShadowViewRaw {
    /// One view in `f32`.
    pub fn new(v: &crate::lighting::f64::ShadowView) -> Self {
        Self {
            view_proj: v.view_proj.as_mat4().to_cols_array_2d(),
            inverse: v.inverse.as_mat4().to_cols_array_2d(),
            texel: v.texel as f32,
            resolution: v.resolution as f32,
            softness: v.softness,
            _pad0: 0.0,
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
