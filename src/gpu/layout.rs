//! GPU-layout twins of the WGSL structs in `shaders/types.wgsl` (`…Raw` here).
//!
//! Each is `#[repr(C)]`, `Pod`, and lists its members with their byte offsets so
//! `tests/shader_layout.rs` can compare them with naga's layout of the WGSL; `pack.rs`
//! fills them from the frame's values.

use crate::lighting::constants::{
    LTC_VEC4S, MAX_DIRECTIONAL_LIGHTS, MAX_DISC_LIGHTS, MAX_RECT_LIGHTS, MAX_SHADOW_VIEWS, MAX_SPHERE_LIGHTS,
    UNIFORM_POINT_LIGHTS, UNIFORM_SPOT_LIGHTS,
};
use bytemuck::{Pod, Zeroable};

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
        /// Its (first) shadow view (shadowed lights only).
        shadow: u32,
        /// `L`.
        radiance: [f32; 3],
        /// Its shadow's cascades, from `shadow` on (shadowed lights only; 1: one map).
        cascades: u32,
    }
}

gpu_struct! {
    /// One rect light.
    RectLightRaw => "RectLight" {
        /// Centre.
        centre: [f32; 3],
        /// The first of its cube's shadow views (shadowed rect lights: the first of the array).
        shadow: u32,
        /// Half the width, along the tangent.
        half_width: [f32; 3],
        /// Padding.
        _pad1: f32,
        /// Half the height; `half_width × half_height` points to the lit side.
        half_height: [f32; 3],
        /// Padding.
        _pad2: f32,
        /// `L`.
        radiance: [f32; 3],
        /// Padding.
        _pad3: f32,
    }
}

gpu_struct! {
    /// One sphere light.
    SphereLightRaw => "SphereLight" {
        /// Centre.
        centre: [f32; 3],
        /// Radius.
        radius: f32,
        /// `L`.
        radiance: [f32; 3],
        /// Its first shadow view (shadowed sphere lights: the first of the array).
        shadow: u32,
        /// Its cone's unit axis.
        axis: [f32; 3],
        /// `cos` of the cone's cutoff (−2: no cone).
        cos_cutoff: f32,
        /// `cos` of the cone's inner angle.
        cos_inner: f32,
        /// The cone's spot exponent.
        exponent: f32,
        /// Whether its views are a cube of six (else one, down its axis).
        cube: u32,
        /// Padding.
        _pad0: f32,
    }
}

gpu_struct! {
    /// One disc light.
    DiscLightRaw => "DiscLight" {
        /// Centre.
        centre: [f32; 3],
        /// The first of its cube's shadow views (shadowed disc lights: the first of the array).
        shadow: u32,
        /// Unit normal, towards the side it emits to.
        normal: [f32; 3],
        /// Radius.
        radius: f32,
        /// `L`.
        radiance: [f32; 3],
        /// Padding.
        _pad0: f32,
    }
}

gpu_struct! {
    /// The rect lights and the LTC table of the scene's lobe (a storage buffer, in frames with area lights).
    AreaLightsRaw => "AreaLights" {
        /// Rect lights.
        rects: [RectLightRaw; MAX_RECT_LIGHTS as usize],
        /// Sphere lights.
        spheres: [SphereLightRaw; MAX_SPHERE_LIGHTS as usize],
        /// Disc lights.
        discs: [DiscLightRaw; MAX_DISC_LIGHTS as usize],
        /// The LTC table, two 4-vectors a node.
        ltc: [[f32; 4]; LTC_VEC4S as usize],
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
    /// The GPU cluster assignment's parameters (`shaders/assign.wgsl`, see
    /// `crate::plan::gpu_lists`).
    AssignRaw => "Assign" {
        /// Tiles across and down.
        tiles: [u32; 2],
        /// Occupied clusters.
        cells: u32,
        /// Work items: one per row of a light's tile box.
        items: u32,
        /// Point lights.
        points: u32,
        /// Spot lights.
        spots: u32,
        /// Shadowed point lights (the first ones).
        shadowed_points: u32,
        /// Shadowed spot lights (the first ones).
        shadowed_spots: u32,
        /// Light indices the list buffer holds.
        capacity: u32,
        /// Padding.
        _pad0: u32,
        /// Padding.
        _pad1: u32,
        /// Padding.
        _pad2: u32,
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
        /// The atlas layer holding its map.
        layer: u32,
        /// Its map's first texel in the layer (column, row).
        origin: [u32; 2],
        /// Padding.
        _pad0: [u32; 2],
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

gpu_struct! {
    /// The viewer's present pass: where the scene viewport starts and how it is shown.
    PresentRaw => "Present" {
        /// Top-left of the scene viewport, in framebuffer pixels.
        origin: [f32; 2],
        /// The exposure factor `2^EV`.
        scale: f32,
        /// The tone map's code ([`crate::output::ToneMap::code`]).
        tone_map: u32,
    }
}
