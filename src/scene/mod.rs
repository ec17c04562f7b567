//! The scene model: camera, lights, materials and objects as plain, validated data.
//!
//! A [`Scene`] knows nothing of wgpu. Load one from a TOML file with [`Scene::load`]
//! (or [`Scene::from_toml_str`]), or build one in code and call [`Scene::validate`].

mod camera;
pub mod edit;
mod file;
pub mod generate;
pub(crate) use file::parse_toml;
pub mod gltf;
mod raw;
mod save;
mod validate;
pub use validate::{MAX_IMAGE_SIDE, MAX_TESSELLATION};

pub use crate::geometry::{Shape, Transform};
pub use camera::Camera;

use crate::lighting::f64 as lit;
use crate::texture::TextureMap;
use glam::DVec3;

/// Output settings: image size, multisampling and background.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel: 1 or 4.
    pub msaa: u32,
    /// Background radiance, linear RGB.
    pub background: DVec3,
    /// The error culling may make, in 8-bit steps of the final image: point and spot lights
    /// without a range get a reach past which they are not evaluated, chosen so that what is
    /// left out at any pixel sums to less than this ([`crate::plan::reach`]). 0: exact.
    pub light_error: f64,
    /// The error budget, in 8-bit steps of the final image: the 99th percentile, over the
    /// covered interior pixels, of the largest channel's unquantised difference from the
    /// analytic ray-caster ([`crate::budget`]). Set, the planner replaces the scene's
    /// tessellation, shading, light reach, shadow maps, MSAA and precision with the cheapest
    /// that meet it; 0 (the default): the scene is drawn as written.
    pub max_error: f64,
    /// Exposure in EV (a factor `2^EV`), applied where the frame is shown.
    pub exposure: f64,
    /// The tone map applied where the frame is shown ([`crate::output::display`]).
    pub tone_map: crate::output::ToneMap,
}

impl Output {
    /// How the frame is shown: its exposure and tone map.
    pub fn display(&self) -> crate::output::Display {
        crate::output::Display { exposure: self.exposure, tone_map: self.tone_map }
    }
}

impl Default for Output {
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            msaa: 4,
            background: DVec3::ZERO,
            light_error: 0.0,
            max_error: 0.0,
            exposure: 0.0,
            tone_map: crate::output::ToneMap::None,
        }
    }
}

/// A light source. Radiance `L = color · intensity` (linear RGB).
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// Ambient light `L_a = color · intensity`, reflected by `R_a`.
    Ambient {
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`.
        intensity: f64,
    },
    /// Point light, falloff `1/d²`.
    Point {
        /// World-space position.
        position: DVec3,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`.
        intensity: f64,
        /// Range of influence: the smooth window `w(d)` reaches 0 at this distance.
        range: Option<f64>,
        /// Shadow-map settings.
        shadow: Shadow,
    },
    /// Spot light: `cos^e(φ) L / d²` inside the cone, 0 outside.
    Spot {
        /// World-space position.
        position: DVec3,
        /// Axis of the cone, pointing away from the light (need not be unit).
        direction: DVec3,
        /// Half-angle of the cone in degrees, in (0, 90].
        cutoff_deg: f64,
        /// Spot exponent `e ≥ 0`.
        exponent: f64,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`.
        intensity: f64,
        /// Range of influence: the smooth window `w(d)` reaches 0 at this distance.
        range: Option<f64>,
        /// Inner half-angle in degrees, in [0, cutoff]: full strength inside it, fading as
        /// `t²` (t linear in cos φ) to 0 at the cutoff. `None`: a hard edge at the cutoff.
        inner_cutoff_deg: Option<f64>,
        /// Shadow-map settings.
        shadow: Shadow,
        /// A size: 0 is the point itself; more, a sphere light of this radius whose radiance
        /// towards `x` is `L` times the cone's factor at `x` seen from its centre (the lighting
        /// maths' sphere lights with a cone, soft shadows as theirs; no range).
        radius: f64,
    },
    /// Directional light: no falloff.
    Directional {
        /// The direction the light travels (need not be unit).
        direction: DVec3,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`.
        intensity: f64,
        /// Shadow-map settings.
        shadow: Shadow,
        /// How the shadow map is split along the view (one map by default).
        cascades: Cascades,
    },
    /// A sphere light: a point light with a `radius`, its surface of radiance `L` (in the file: a
    /// `point` light with `radius > 0`; radius 0 is [`Light::Point`], bit for bit). A Lambertian
    /// point receives `R_d L ∫_cap max(n·l, 0) dω` over the sphere's cap, so far away it acts as a
    /// point light of intensity `L π r²`. Its shadows are soft: penumbrae sized by the radius
    /// and the distance from the caster (`lighting::soft_visibility`). No range.
    Sphere {
        /// Centre.
        position: DVec3,
        /// Radius (world units), > 0.
        radius: f64,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`: `L = color · intensity`, the radiance of its surface.
        intensity: f64,
        /// Shadow-map settings: a cube of six views as for a point light; `softness` is
        /// [`SOFT_SHADOW_REACH`](crate::lighting::constants::SOFT_SHADOW_REACH) (the penumbra is
        /// the radius's, not a setting).
        shadow: Shadow,
    },
    /// A one-sided rectangular area light of radiance `L` (its surface's): a Lambertian point
    /// receives `R_d L ∫ cos θ cos θ′ / d² dA` from it, so far away it acts as a point light of
    /// intensity `L · A · cos θ′` (see `lighting::f64::rect_contribution`). Its shadows are soft.
    Rect {
        /// The rectangle's centre.
        position: DVec3,
        /// The side it emits to: its normal (need not be unit).
        direction: DVec3,
        /// The width's direction, projected onto the light's plane (need not be unit).
        tangent: DVec3,
        /// Extent along the tangent (world units).
        width: f64,
        /// Extent along `direction × tangent`.
        height: f64,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`: `L = color · intensity`, the radiance of its surface.
        intensity: f64,
        /// Shadow-map settings: a cube of six views around its centre, read as a sphere
        /// light's are, the filter the rect's own shape (`lighting::soft_visibility`).
        shadow: Shadow,
    },
    /// A one-sided disc light of radiance `L` (its surface's): far away a point light of intensity
    /// `L π r² cos θ′` (see `lighting::f64::disc_contribution`). Its shadows are soft.
    Disc {
        /// The disc's centre.
        position: DVec3,
        /// The side it emits to: its normal (need not be unit).
        direction: DVec3,
        /// Radius (world units), > 0.
        radius: f64,
        /// Linear RGB colour.
        color: DVec3,
        /// Scale on `color`: `L = color · intensity`, the radiance of its surface.
        intensity: f64,
        /// Shadow-map settings: a cube of six views around its centre, the filter the ellipse it
        /// appears as (`lighting::soft_visibility` with `SoftLight::round`).
        shadow: Shadow,
    },
}

/// Default side of a shadow map in texels.
pub const DEFAULT_SHADOW_RESOLUTION: u32 = 2048;
/// Default PCF radius in texels.
pub const DEFAULT_SHADOW_SOFTNESS: u32 = 1;
/// Default side of a sphere light's shadow map (each face of its cube): soft shadows are
/// filtered over up to `SOFT_SHADOW_REACH` texels, so coarser texels reach wider penumbrae.
pub const DEFAULT_SOFT_SHADOW_RESOLUTION: u32 = 512;

/// Whether and how a light casts shadows (through a shadow map rendered from it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shadow {
    /// Casts shadows (default off: the light then costs no shadow pass and no lookup).
    pub enabled: bool,
    /// Side of the shadow map in texels (each of a cube's six faces for point lights).
    pub resolution: u32,
    /// PCF filter radius `r` in texels: visibility is the mean of `(2r+1)²` bilinear
    /// depth comparisons; 0 is a single one (a hard edge one texel wide).
    pub softness: u32,
}

impl Default for Shadow {
    fn default() -> Self {
        Self { enabled: false, resolution: DEFAULT_SHADOW_RESOLUTION, softness: DEFAULT_SHADOW_SOFTNESS }
    }
}

/// Default λ of the practical split scheme (see [`Cascades::split_lambda`]).
pub const DEFAULT_CASCADE_SPLIT_LAMBDA: f64 = 0.8;

/// A directional light's cascaded shadow maps: the view from the camera's near plane to
/// `far` is cut into `count` slices, each covered by its own map (see `plan::shadows`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascades {
    /// Slices, 1 to [`MAX_CASCADES`](crate::lighting::constants::MAX_CASCADES); 1 is one map
    /// fitted to the whole scene, as without cascades.
    pub count: u32,
    /// View distance (world units along the camera's axis) where the last slice ends;
    /// `None`: past the scene's bounds seen from the camera, rounded up to a power of two so
    /// that it stays put as the camera moves (`plan::shadows::default_cascade_far`; at most
    /// `camera.far`).
    pub far: Option<f64>,
    /// λ ∈ [0, 1] of the practical split scheme: slice `i` of `N` ends at
    /// `λ·n·(f/n)^(i/N) + (1 − λ)·(n + (f − n)·i/N)` (`n` the camera's near, `f` the far
    /// above): 1 is logarithmic (even texel density in perspective), 0 uniform.
    pub split_lambda: f64,
}

impl Default for Cascades {
    fn default() -> Self {
        Self { count: 1, far: None, split_lambda: DEFAULT_CASCADE_SPLIT_LAMBDA }
    }
}

impl Shadow {
    /// Shadows on, with the default resolution and softness.
    pub fn on() -> Self {
        Self { enabled: true, ..Self::default() }
    }
}

impl Light {
    /// The light's shadow settings (`None` for ambient light, which casts none).
    pub fn shadow(&self) -> Option<&Shadow> {
        match self {
            Light::Ambient { .. } => None,
            Light::Point { shadow, .. }
            | Light::Spot { shadow, .. }
            | Light::Directional { shadow, .. }
            | Light::Sphere { shadow, .. }
            | Light::Rect { shadow, .. }
            | Light::Disc { shadow, .. } => Some(shadow),
        }
    }

    /// Mutable shadow settings (`None` for ambient light).
    pub fn shadow_mut(&mut self) -> Option<&mut Shadow> {
        match self {
            Light::Ambient { .. } => None,
            Light::Point { shadow, .. }
            | Light::Spot { shadow, .. }
            | Light::Directional { shadow, .. }
            | Light::Sphere { shadow, .. }
            | Light::Rect { shadow, .. }
            | Light::Disc { shadow, .. } => Some(shadow),
        }
    }

    /// Whether the light casts shadows.
    pub fn casts_shadows(&self) -> bool {
        self.shadow().is_some_and(|s| s.enabled)
    }

    /// Whether it has a size (a sphere, a rect, a disc, a spot with a radius): evaluated as an area
    /// light, its shadows soft.
    pub fn is_area(&self) -> bool {
        match self {
            Light::Sphere { .. } | Light::Rect { .. } | Light::Disc { .. } => true,
            Light::Spot { radius, .. } => *radius > 0.0,
            _ => false,
        }
    }

    /// How many shadow-map views the light takes: 0 without shadows, 1 for a narrow spot
    /// light, one per cascade for a directional light, 6 (a cube) for a point light or a spot wider than
    /// [`SPOT_CUBE_CUTOFF_DEG`](crate::lighting::constants::SPOT_CUBE_CUTOFF_DEG).
    pub fn shadow_views(&self) -> u32 {
        use crate::lighting::constants::SPOT_CUBE_CUTOFF_DEG;
        match self {
            _ if !self.casts_shadows() => 0,
            Light::Point { .. } | Light::Sphere { .. } | Light::Rect { .. } | Light::Disc { .. } => 6,
            Light::Spot { cutoff_deg, .. } if *cutoff_deg > SPOT_CUBE_CUTOFF_DEG => 6,
            Light::Directional { cascades, .. } => cascades.count,
            _ => 1,
        }
    }
}

/// A spot light's cone in the lighting maths' form: the unit axis, the cutoff's cosine, the inner
/// angle's (the cutoff's without one: a hard edge), the exponent.
fn spot_cone(direction: DVec3, cutoff_deg: f64, inner_cutoff_deg: Option<f64>, exponent: f64) -> lit::SphereCone {
    let cos_cutoff = cutoff_deg.to_radians().cos();
    lit::SphereCone {
        axis: direction.normalize(),
        cos_cutoff,
        cos_inner: inner_cutoff_deg.map_or(cos_cutoff, |d| d.to_radians().cos()),
        exponent,
    }
}

/// A rect light's maths form: the tangent made perpendicular to the unit normal `N`, half the width
/// along it, half the height along `N × T` (so that `half_width × half_height` points along `N`).
pub fn rect_light(
    position: DVec3,
    direction: DVec3,
    tangent: DVec3,
    width: f64,
    height: f64,
    radiance: DVec3,
) -> lit::RectLight {
    let n = direction.normalize();
    let t = (tangent - n * n.dot(tangent)).normalize();
    lit::RectLight {
        centre: position,
        half_width: t * (0.5 * width),
        half_height: n.cross(t) * (0.5 * height),
        radiance,
    }
}

/// How often the lighting model is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Shading {
    /// Per pixel with each triangle's plane normal (faceted).
    Flat,
    /// Per vertex, colour interpolated across the triangle.
    Gouraud,
    /// Per pixel with interpolated vertex normals (the default).
    #[default]
    Phong,
    /// Spheres only: per pixel at the exact ray–sphere hit, with the implicit surface's
    /// normal and depth, drawn over a bounding proxy (no tessellation at all).
    Raycast,
}

/// Which specular lobe the scene uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SpecularModel {
    /// Phong `max(v·r, 0)^α` (the default).
    #[default]
    Phong,
    /// Blinn-Phong `max(n·h, 0)^α`.
    BlinnPhong,
}

/// A drawable object: a shape, its material and its placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub shape: Shape,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Placement in the world.
    pub transform: Transform,
    /// Shading frequency.
    pub shading: Shading,
}

impl Object {
    /// An object with the default (per-pixel Phong) shading.
    pub fn new(shape: Shape, material: usize, transform: Transform) -> Self {
        Self { shape, material, transform, shading: Shading::Phong }
    }
}

/// How a material's alpha (opacity × texture alpha × vertex alpha) is used, as glTF's `alphaMode`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AlphaMode {
    /// Alpha is ignored: the surface is opaque.
    #[default]
    Opaque,
    /// Fragments with alpha below `cutoff` are discarded; the rest are opaque.
    Mask {
        /// The alpha cutoff.
        cutoff: f64,
    },
    /// Blended over what is behind, `c = α c_src + (1 − α) c_dst`, drawn after every
    /// opaque object and sorted back to front; no depth writes.
    Blend,
}

/// Textures that modulate a material per pixel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialMaps {
    /// Base colour (sRGB RGB, linear alpha): multiplies `R_d` and `R_a`, and opacity.
    pub base_color: Option<TextureMap>,
    /// Emission (sRGB RGB): multiplies `E`.
    pub emissive: Option<TextureMap>,
}

/// A named material: the Phong parameters and how the surface is textured and blended.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMaterial {
    /// The name used by objects in the scene file.
    pub name: String,
    /// The Phong parameters.
    pub material: lit::Material,
    /// Textures modulating the parameters.
    pub maps: MaterialMaps,
    /// Opacity factor in [0, 1] (glTF's base colour alpha).
    pub opacity: f64,
    /// How alpha is used.
    pub alpha: AlphaMode,
    /// Lit and drawn from both sides (default); single-sided surfaces cull back faces.
    pub double_sided: bool,
}

impl NamedMaterial {
    /// An opaque, untextured, double-sided material.
    pub fn new(name: impl Into<String>, material: lit::Material) -> Self {
        Self {
            name: name.into(),
            material,
            maps: MaterialMaps::default(),
            opacity: 1.0,
            alpha: AlphaMode::Opaque,
            double_sided: true,
        }
    }

    /// Whether its alpha is blended (drawn after the opaque objects, sorted back to front).
    pub fn blends(&self) -> bool {
        self.alpha == AlphaMode::Blend
    }
}

/// The default material: grey diffuse `R_d = R_a = 0.8`, no specular, `α = 32`.
pub fn default_material() -> lit::Material {
    let grey = DVec3::splat(0.8);
    lit::Material::phong(grey, DVec3::ZERO, 32.0)
}

/// A whole scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// A name for titles and reports (the file stem for loaded scenes).
    pub name: String,
    /// Output settings.
    pub output: Output,
    /// The camera.
    pub camera: Camera,
    /// Materials, referred to by index from objects.
    pub materials: Vec<NamedMaterial>,
    /// Lights, in file order.
    pub lights: Vec<Light>,
    /// Objects, in file order.
    pub objects: Vec<Object>,
    /// The specular lobe every material uses.
    pub specular_model: SpecularModel,
}

impl Scene {
    /// An empty scene seen by `camera`, with default output settings.
    pub fn new(name: impl Into<String>, camera: Camera) -> Self {
        Self {
            name: name.into(),
            output: Output::default(),
            camera,
            materials: vec![],
            lights: vec![],
            objects: vec![],
            specular_model: SpecularModel::Phong,
        }
    }

    /// Adds a material and returns its index for [`Object::material`].
    pub fn add_material(&mut self, name: impl Into<String>, material: lit::Material) -> usize {
        self.materials.push(NamedMaterial::new(name, material));
        self.materials.len() - 1
    }

    /// The built-in default scene: a red sphere lit by an ambient and a point light.
    pub fn default_scene() -> Self {
        let mut scene = Self::new("default", Camera::looking_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO));
        let red = DVec3::new(0.8, 0.1, 0.1);
        let material = lit::Material::phong(red, DVec3::ONE, 32.0);
        let red = scene.add_material("red", material);
        scene.lights.push(Light::Ambient { color: DVec3::splat(0.1), intensity: 1.0 });
        scene.lights.push(Light::Point {
            position: DVec3::new(2.0, 2.0, 2.0),
            color: DVec3::ONE,
            intensity: 10.0,
            range: None,
            shadow: Shadow::default(),
        });
        scene.objects.push(Object::new(
            Shape::Sphere { radius: 1.0, segments: 64, rings: 32 },
            red,
            Transform::default(),
        ));
        scene
    }

    /// Whether the scene uses the Blinn-Phong lobe.
    pub fn blinn(&self) -> bool {
        self.specular_model == SpecularModel::BlinnPhong
    }

    /// The lights in the order the lighting maths and the GPU evaluate them: those that
    /// cast shadows first, then the rest, each in file order (so a scene without shadows
    /// keeps file order).
    pub fn lights_in_order(&self) -> impl Iterator<Item = &Light> {
        let shadowed = self.lights.iter().filter(|l| l.casts_shadows());
        shadowed.chain(self.lights.iter().filter(|l| !l.casts_shadows()))
    }

    /// The lights grouped by kind for the lighting maths (ambient summed, axes normalised,
    /// cutoffs as cosines), in [`Self::lights_in_order`]: within each kind the first
    /// `shadowed_…` lights cast shadows.
    pub fn light_set(&self) -> lit::LightSet {
        crate::counters::bump(crate::counters::Counter::LightSet);
        let mut set = lit::LightSet::default();
        for light in self.lights_in_order() {
            let shadowed = usize::from(light.casts_shadows());
            match *light {
                Light::Ambient { color, intensity } => set.ambient += color * intensity,
                Light::Point { position, color, intensity, range, .. } => {
                    set.shadowed_points += shadowed;
                    set.points.push(lit::PointLight {
                        position,
                        radiance: color * intensity,
                        range: range.unwrap_or(0.0),
                    })
                }
                Light::Spot {
                    position,
                    direction,
                    cutoff_deg,
                    exponent,
                    color,
                    intensity,
                    radius,
                    inner_cutoff_deg,
                    ..
                } if radius > 0.0 => {
                    set.shadowed_spheres += shadowed;
                    let cone = spot_cone(direction, cutoff_deg, inner_cutoff_deg, exponent);
                    set.spheres.push(lit::SphereLight { centre: position, radius, radiance: color * intensity, cone })
                }
                Light::Spot {
                    position,
                    direction,
                    cutoff_deg,
                    exponent,
                    color,
                    intensity,
                    range,
                    inner_cutoff_deg,
                    ..
                } => {
                    set.shadowed_spots += shadowed;
                    let cone = spot_cone(direction, cutoff_deg, inner_cutoff_deg, exponent);
                    set.spots.push(lit::SpotLight {
                        position,
                        axis: cone.axis,
                        cos_cutoff: cone.cos_cutoff,
                        cos_inner: cone.cos_inner,
                        exponent,
                        radiance: color * intensity,
                        range: range.unwrap_or(0.0),
                    })
                }
                Light::Directional { direction, color, intensity, .. } => {
                    set.shadowed_directionals += shadowed;
                    set.directionals
                        .push(lit::DirectionalLight { to_light: -direction.normalize(), radiance: color * intensity })
                }
                Light::Sphere { position, radius, color, intensity, .. } => {
                    set.shadowed_spheres += shadowed;
                    set.spheres.push(lit::SphereLight {
                        centre: position,
                        radius,
                        radiance: color * intensity,
                        cone: lit::SphereCone::ALL,
                    })
                }
                Light::Rect { position, direction, tangent, width, height, color, intensity, .. } => {
                    set.shadowed_rects += shadowed;
                    set.rects.push(rect_light(position, direction, tangent, width, height, color * intensity))
                }
                Light::Disc { position, direction, radius, color, intensity, .. } => {
                    set.shadowed_discs += shadowed;
                    set.discs.push(lit::DiscLight {
                        centre: position,
                        normal: direction.normalize(),
                        radius,
                        radiance: color * intensity,
                    })
                }
            }
        }
        set
    }
}
