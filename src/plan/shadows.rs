//! Where shadow maps look from: the views of each shadowed light, fitted to the scene.
//!
//! - **Directional** lights: one orthographic view along the light, fitted to the
//!   bounding sphere of every object (so the whole scene is covered at one texel size); or,
//!   with [`Cascades`] of `N > 1`, *cascaded shadow maps*: the camera's view from its near
//!   plane to `far` is cut into `N` slices by the practical split scheme
//!   (`z_i = λ n (f/n)^(i/N) + (1 − λ)(n + (f − n) i/N)`), and slice `i` gets an orthographic
//!   view fitted to the slice's bounding sphere, widened so that the sphere lies inside
//!   `1 − CASCADE_BLEND` of the map (the rest is the band where a cascade blends into the
//!   next, [`crate::lighting::f64::cascade_weight`]). A sphere's radius depends only on the
//!   field of view, the aspect and the split distances, so a cascade keeps its size as the
//!   camera turns, and its centre is snapped to whole texels of a light space that does not
//!   move with the camera: as the camera moves, a cascade's texels stay where they are in
//!   the world and its shadows do not swim. Every cascade's depth range is the scene's, so
//!   any caster between the light and a receiver is in the map.
//! - **Spot** lights with a cutoff up to [`SPOT_CUBE_CUTOFF_DEG`](crate::lighting::constants::SPOT_CUBE_CUTOFF_DEG): one perspective view
//!   down the axis, its field of view the cone's.
//! - **Point** lights (and wider spots, and sphere lights from their centre): a cube of six 90° perspective views (+X, −X, +Y,
//!   −Y, +Z, −Z), chosen over dual-paraboloid maps because each face is an ordinary
//!   perspective rasterisation (straight edges stay straight, so the CPU rasteriser mirrors
//!   it exactly), texel density is even to within 3√3 instead of 4×, and filtering needs no
//!   special case at a seam: every face is rendered with a margin of `r + 2` texels past
//!   its 90°, so a lookup's whole filter footprint stays on the face it picks.
//!
//! Every view is also widened by that margin, and depth ranges are fitted to the scene's
//! bounds so that `z` keeps as much precision as it can.
//!
//! **The shadow atlas.** Every view's map is a square tile of one `Depth32Float` array whose
//! layers are the side of the largest tile ([`Atlas`]): tiles take power-of-two slots
//! (a map of side `s` the slot `s.next_power_of_two()`), packed largest first in Z-order, so
//! a layer holds one tile of its side, or four of half of it, and so on, with no gaps. Views
//! of one size each fill a layer of their own, as a map array would. Maps have the
//! resolution their lights ask for while the atlas fits [`SHADOW_MEMORY_BUDGET`]; past it,
//! each light's tiles are sized by its screen coverage ([`coverage_side`]: the side of a
//! square of the pixels its reach covers, rounded up to a power of two, at least
//! [`MIN_COVERAGE_SIDE`]), and halved, largest first, until the atlas fits.

use super::objects::Coverage;
use crate::lighting::constants::{CASCADE_BLEND, MIN_SHADOW_RESOLUTION, SOFT_SHADOW_REACH};
use crate::lighting::f64::ShadowView;
use crate::scene::{Camera, Cascades, Light, Scene, Shadow};
use glam::dcamera::rh::proj::directx as proj;
use glam::dcamera::rh::view::look_at_mat4;
use glam::{DMat4, DVec3};

/// Shadow maps live at most this many bytes (the whole atlas): past it, tiles are sized
/// by their lights' screen coverage, and a scene whose smallest tiles still do not fit is
/// refused with a clear message rather than left to fail allocation.
pub const SHADOW_MEMORY_BUDGET: u64 = 1 << 30;

/// The smallest tile a light's screen coverage sizes (texels a side).
pub const MIN_COVERAGE_SIDE: u32 = 64;

/// The shadow views of a scene and which belong to which light.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShadowViews {
    /// Every view, the lights' in [`Scene::lights_in_order`].
    pub views: Vec<ShadowView>,
    /// Where each view's map lies in the shadow atlas.
    pub atlas: Atlas,
    /// Per view, the casters drawn into it (indices into the plan's casters): those whose
    /// bounding sphere reaches into the view's frustum and, for a light with a range, into
    /// its range ([`ShadowViews::cull`]).
    pub casters: Vec<Vec<u32>>,
    /// Per view, its light's reach `(position, range)` where the light has a range.
    pub reach: Vec<Option<(DVec3, f64)>>,
    /// Per shadowed point light (the first of the light set's points), its first view.
    pub points: Vec<u32>,
    /// Per shadowed spot light: its first view and whether it is a cube of six.
    pub spots: Vec<(u32, bool)>,
    /// Per shadowed directional light: its first view and how many cascades follow from it.
    pub directionals: Vec<(u32, u32)>,
    /// Per shadowed sphere light (spot lights with a radius among them), its first view and
    /// whether it is a cube of six (a spot's narrow cone: one view down its axis).
    pub spheres: Vec<(u32, bool)>,
    /// Per shadowed rect light, the first of its cube's six views.
    pub rects: Vec<u32>,
    /// Per shadowed disc light, the first of its cube's six views.
    pub discs: Vec<u32>,
}

impl ShadowViews {
    /// The views of `scene`'s shadowed lights, fitted to the objects' world `bounds`, and
    /// their places in the atlas (tiles sized as the module doc says; without `shared`
    /// layers, a layer each).
    pub fn of(scene: &Scene, bounds: &[(DVec3, f64)], shared: bool) -> Self {
        if !scene.lights.iter().any(Light::casts_shadows) {
            return Self::default();
        }
        let bounds = scene_bounds(bounds);
        let shadowed: Vec<&Light> = scene.lights_in_order().filter(|l| l.casts_shadows()).collect();
        let requested: Vec<u32> = shadowed.iter().map(|l| l.shadow().map_or(0, |s| s.resolution)).collect();
        let mut sides = requested.clone();
        if Atlas::of_lights(&shadowed, &sides).bytes() > SHADOW_MEMORY_BUDGET {
            sides = shadowed.iter().zip(&requested).map(|(l, &r)| coverage_side(scene, l, bounds).min(r)).collect();
            while Atlas::of_lights(&shadowed, &sides).bytes() > SHADOW_MEMORY_BUDGET {
                let Some(largest) = sides.iter_mut().filter(|s| **s > MIN_SHADOW_RESOLUTION).max() else { break };
                *largest = (*largest / 2).max(MIN_SHADOW_RESOLUTION);
            }
        }
        let mut out = Self::default();
        for (light, &side) in shadowed.iter().zip(&sides) {
            out.push(scene, light, side, bounds);
        }
        let sides: Vec<u32> = out.views.iter().map(|v| v.resolution as u32).collect();
        out.atlas = if shared { Atlas::pack(&sides) } else { Atlas::layer_each(&sides) };
        out
    }

    /// Keeps, per view, the casters (the plan's, with their objects' world `bounds`) that can
    /// draw anything that matters into it: a caster wholly outside the view's frustum draws
    /// no fragment there, and one wholly past its light's range cannot stand between the light
    /// and a receiver it lights (any point between them is nearer the light than the
    /// receiver, so within the range); only a PCF tap beside a receiver at the range's very
    /// end, where the light's window has fallen to almost 0, may read past it. Objects
    /// without bounds (no vertices) are kept.
    pub fn cull(&mut self, casters: &[(usize, Coverage)], bounds: &[(DVec3, f64)]) {
        self.casters = self
            .views
            .iter()
            .zip(&self.reach)
            .map(|(view, reach)| {
                let planes = frustum_planes(view.view_proj);
                let wanted = |&(c, r): &(DVec3, f64)| {
                    let in_frustum = planes.iter().all(|p| !(p.truncate().dot(c) + p.w < -r * p.truncate().length()));
                    let in_range = reach.is_none_or(|(at, range)| !(at.distance(c) - r > range));
                    in_frustum && in_range
                };
                (0..casters.len() as u32).filter(|&k| wanted(&bounds[casters[k as usize].0])).collect()
            })
            .collect();
    }

    /// Adds the views of `light` (shadowed), their maps `side` texels wide.
    fn push(&mut self, scene: &Scene, light: &Light, side: u32, bounds: (DVec3, f64)) {
        self.push_views(scene, light, side, bounds);
        let reach = match *light {
            Light::Point { position, range: Some(range), .. } | Light::Spot { position, range: Some(range), .. } => {
                Some((position, range))
            }
            _ => None,
        };
        self.reach.resize(self.views.len(), reach);
    }

    fn push_views(&mut self, scene: &Scene, light: &Light, side: u32, bounds: (DVec3, f64)) {
        let first = self.views.len() as u32;
        let Some(&shadow) = light.shadow() else { return };
        // An area light's filter reaches SOFT_SHADOW_REACH texels, whatever its settings say.
        let softness = if light.is_area() { SOFT_SHADOW_REACH } else { shadow.softness };
        let shadow = Shadow { resolution: side, softness, ..shadow };
        match *light {
            Light::Directional { direction, cascades, .. } if cascades.count > 1 => {
                let aspect = f64::from(scene.output.width) / f64::from(scene.output.height);
                self.directionals.push((first, cascades.count));
                self.views.extend(cascade_views(direction, &cascades, (&scene.camera, aspect), bounds, &shadow));
            }
            Light::Directional { direction, .. } => {
                self.directionals.push((first, 1));
                self.views.push(directional_view(direction, bounds, &shadow));
            }
            // A spot light with a size is a sphere light within its cone: its views are a spot's.
            Light::Spot { position, direction, cutoff_deg, radius, .. } if radius > 0.0 => {
                let cube = light.shadow_views() == 6;
                self.spheres.push((first, cube));
                if cube {
                    self.views.extend(cube_views(position, bounds, &shadow));
                } else {
                    self.views.push(spot_view(position, direction, cutoff_deg, bounds, &shadow));
                }
            }
            Light::Spot { position, direction, cutoff_deg, .. } if light.shadow_views() == 1 => {
                self.spots.push((first, false));
                self.views.push(spot_view(position, direction, cutoff_deg, bounds, &shadow));
            }
            Light::Spot { position, .. } => {
                self.spots.push((first, true));
                self.views.extend(cube_views(position, bounds, &shadow));
            }
            Light::Point { position, .. } => {
                self.points.push(first);
                self.views.extend(cube_views(position, bounds, &shadow));
            }
            // The cube looks from the sphere's centre; its faces keep the soft filter's margin.
            Light::Sphere { position, .. } => {
                self.spheres.push((first, true));
                self.views.extend(cube_views(position, bounds, &shadow));
            }
            // A rect's cube looks from its centre (the faces behind it are looked up by no receiver).
            Light::Rect { position, .. } => {
                self.rects.push(first);
                self.views.extend(cube_views(position, bounds, &shadow));
            }
            Light::Disc { position, .. } => {
                self.discs.push(first);
                self.views.extend(cube_views(position, bounds, &shadow));
            }
            Light::Ambient { .. } => {}
        }
    }
}

/// Where a view's map lies in the atlas: a layer of the map array and the texel offset of
/// its top-left corner there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tile {
    /// The layer.
    pub layer: u32,
    /// Column of the tile's first texel.
    pub x: u32,
    /// Row of the tile's first texel.
    pub y: u32,
}

/// The shadow atlas: `layers` layers of `side`² texels holding every view's map as a tile.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Atlas {
    /// Side of a layer in texels (the largest tile's slot).
    pub side: u32,
    /// Layers.
    pub layers: u32,
    /// Per view, its tile.
    pub tiles: Vec<Tile>,
}

impl Atlas {
    /// Packs square maps of the given sides: each takes the slot `side.next_power_of_two()`;
    /// slots go largest first (ties in view order) to the next free place along the Z-order
    /// curve of the layers, which, the slots being powers of two taken in falling order, is
    /// always aligned to the slot and leaves no gap.
    pub fn pack(sides: &[u32]) -> Self {
        let slots: Vec<u64> = sides.iter().map(|&s| u64::from(s.max(1).next_power_of_two())).collect();
        let side = slots.iter().copied().max().unwrap_or(1);
        let mut order: Vec<usize> = (0..slots.len()).collect();
        order.sort_by(|&a, &b| slots[b].cmp(&slots[a]));
        let mut tiles = vec![Tile::default(); slots.len()];
        let mut used = 0u64;
        for i in order {
            let (area, layer_area) = (slots[i] * slots[i], side * side);
            let (x, y) = morton_xy((used % layer_area) / area);
            tiles[i] = Tile { layer: (used / layer_area) as u32, x: (x * slots[i]) as u32, y: (y * slots[i]) as u32 };
            used += area;
        }
        let layers = used.div_ceil(side * side).max(1) as u32;
        Self { side: side as u32, layers, tiles }
    }

    /// A layer for each map, at its top-left corner (the side of the largest).
    pub fn layer_each(sides: &[u32]) -> Self {
        let tiles = (0..sides.len() as u32).map(|layer| Tile { layer, x: 0, y: 0 }).collect();
        Self { side: sides.iter().copied().max().unwrap_or(1), layers: sides.len().max(1) as u32, tiles }
    }

    /// The atlas of `lights`' views with maps of `sides` texels (light by light).
    fn of_lights(lights: &[&Light], sides: &[u32]) -> Self {
        let per_view = lights.iter().zip(sides).flat_map(|(l, &s)| std::iter::repeat_n(s, l.shadow_views() as usize));
        Self::pack(&per_view.collect::<Vec<_>>())
    }

    /// Its size in bytes (`Depth32Float`).
    pub fn bytes(&self) -> u64 {
        u64::from(self.side) * u64::from(self.side) * 4 * u64::from(self.layers)
    }
}

/// The column and row of the `m`-th cell along the Z-order (Morton) curve: the even bits of
/// `m` make the column, the odd bits the row.
fn morton_xy(m: u64) -> (u64, u64) {
    let pick = |shift: u32| (0..32).fold(0, |acc, bit| acc | (((m >> (2 * bit + shift)) & 1) << bit));
    (pick(0), pick(1))
}

/// The side of a tile sized by `light`'s screen coverage: the pixels of the frame its reach
/// covers (its range's sphere; the scene's bounds `(c, r)` without a range, and for
/// directional lights the whole frame), as a square, rounded up to a power of two, at least
/// [`MIN_COVERAGE_SIDE`]. A sphere of radius `R` at distance `d > R` covers a disc of radius
/// `f R / √(d² − R²)` pixels (`f` the focal length in pixels); one around the eye, the frame;
/// one wholly behind the camera, none.
pub fn coverage_side(scene: &Scene, light: &Light, (c, r): (DVec3, f64)) -> u32 {
    let (w, h) = (f64::from(scene.output.width), f64::from(scene.output.height));
    let reach = match *light {
        Light::Point { position, range: Some(range), .. } | Light::Spot { position, range: Some(range), .. } => {
            Some((position, range))
        }
        Light::Point { .. } | Light::Spot { .. } | Light::Sphere { .. } | Light::Rect { .. } | Light::Disc { .. } => {
            Some((c, r))
        }
        _ => None,
    };
    let pixels = match reach {
        Some((centre, radius)) => {
            let cam = &scene.camera;
            let behind = (cam.target - cam.eye).normalize().dot(centre - cam.eye) < -radius;
            // ∞ with the eye inside the sphere: the whole frame.
            let rho = crate::budget::projected_radius(scene, (centre, radius));
            if behind { 0.0 } else { (std::f64::consts::PI * rho * rho).min(w * h) }
        }
        None => w * h,
    };
    (pixels.sqrt().ceil() as u32).next_power_of_two().max(MIN_COVERAGE_SIDE)
}

/// The six planes `(a, b, c, d)` of a view's frustum (`a x + b y + c z + d ≥ 0` inside), from
/// the rows of its world → clip matrix (clip space `−w ≤ x, y ≤ w`, `0 ≤ z ≤ w`).
fn frustum_planes(m: DMat4) -> [glam::DVec4; 6] {
    let (x, y, z, w) = (m.row(0), m.row(1), m.row(2), m.row(3));
    [w + x, w - x, w + y, w - y, z, w - z]
}

/// The sphere `(centre, radius)` around every object's bounds (an object without vertices
/// has none: its centre is NaN, see [`super::bounding_sphere`]).
pub(crate) fn scene_bounds(bounds: &[(DVec3, f64)]) -> (DVec3, f64) {
    let spheres: Vec<(DVec3, f64)> = bounds.iter().copied().filter(|(c, _)| !c.is_nan()).collect();
    let (lo, hi) = spheres.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), (c, r)| {
        (lo.min(*c - DVec3::splat(*r)), hi.max(*c + DVec3::splat(*r)))
    });
    if spheres.is_empty() {
        return (DVec3::ZERO, 1.0);
    }
    let centre = (lo + hi) * 0.5;
    let radius = spheres.iter().map(|(c, r)| (*c - centre).length() + r).fold(0.0, f64::max);
    // A little room so that no surface lies exactly on the near or far plane.
    (centre, radius * 1.01 + 1e-9 * (1.0 + centre.length()))
}

/// The factor a view is widened by so that `r + 2` texels lie past its nominal edge.
fn margin(shadow: &Shadow) -> f64 {
    let res = shadow.resolution as f64;
    res / (res - 2.0 * (shadow.softness as f64 + 2.0)).max(1.0)
}

/// An up vector not parallel to `forward`.
fn up_for(forward: DVec3) -> DVec3 {
    if forward.normalize().y.abs() > 0.99 { DVec3::Z } else { DVec3::Y }
}

fn view(view_proj: DMat4, texel: f64, shadow: &Shadow) -> ShadowView {
    ShadowView {
        view_proj,
        inverse: view_proj.inverse(),
        texel,
        resolution: shadow.resolution as f64,
        softness: shadow.softness,
    }
}

/// Orthographic view along `direction` (travel) covering the sphere `(c, r)`.
fn directional_view(direction: DVec3, (c, r): (DVec3, f64), shadow: &Shadow) -> ShadowView {
    let d = direction.normalize();
    let eye = c - d * (2.0 * r);
    let h = r * margin(shadow);
    let projection = proj::orthographic(-h, h, -h, h, r, 3.0 * r);
    let view_proj = projection * look_at_mat4(eye, c, up_for(d));
    view(view_proj, 2.0 * h / shadow.resolution as f64, shadow)
}

/// One cascade's slice of the camera's view: view distances `near..far` along the camera's
/// axis, and its bounding sphere (centre at `centre` along the axis, `radius`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeSlice {
    /// Where the slice starts, along the camera's axis (world units).
    pub near: f64,
    /// Where it ends.
    pub far: f64,
    /// Its bounding sphere's centre, along the axis from the eye.
    pub centre: f64,
    /// Its bounding sphere's radius: the cascade's map covers `2 · radius / (1 − CASCADE_BLEND)`
    /// inside its filter margin.
    pub radius: f64,
}

/// The slices of `cascades` for a camera drawing at `aspect` (width / height) a scene whose
/// bounds are the sphere `(c, r)` (it sets the default far end, [`default_cascade_far`]),
/// from the camera's near plane to the far end (at most the camera's far, at least twice
/// its near).
pub fn cascade_slices(
    cascades: &Cascades,
    (camera, aspect): (&Camera, f64),
    (c, r): (DVec3, f64),
) -> Vec<CascadeSlice> {
    let far =
        cascades.far.unwrap_or_else(|| default_cascade_far(camera.eye, (c, r))).min(camera.far).max(camera.near * 2.0);
    let slope = (camera.fov_y_deg.to_radians() * 0.5).tan() * (1.0 + aspect * aspect).sqrt();
    let splits = cascade_splits(camera.near, far, cascades.count, cascades.split_lambda);
    splits
        .windows(2)
        .map(|z| {
            let (centre, radius) = slice_sphere(z[0], z[1], slope);
            CascadeSlice { near: z[0], far: z[1], centre, radius }
        })
        .collect()
}

/// Where the last cascade ends by default: past the scene's farthest point from the eye,
/// `|eye − c| + r`, rounded up to a power of two so that the slices (and so the cascades'
/// sizes) stay put while the camera moves or turns, changing only where it crosses one.
pub fn default_cascade_far(eye: DVec3, (c, r): (DVec3, f64)) -> f64 {
    (eye.distance(c) + r).log2().ceil().exp2()
}

/// The views of a directional light's cascades: one per slice of the camera's view, each
/// fitted to its slice's bounding sphere and snapped to whole texels (see the module doc).
fn cascade_views(
    direction: DVec3,
    cascades: &Cascades,
    (camera, aspect): (&Camera, f64),
    (c, r): (DVec3, f64),
    shadow: &Shadow,
) -> Vec<ShadowView> {
    let d = direction.normalize();
    let forward = (camera.target - camera.eye).normalize();
    // The light's space is the scene's (as for one map): it does not move with the camera.
    let light_view = look_at_mat4(c - d * (2.0 * r), c, up_for(d));
    cascade_slices(cascades, (camera, aspect), (c, r))
        .iter()
        .map(|slice| {
            let h = slice.radius / (1.0 - CASCADE_BLEND) * margin(shadow);
            let texel = 2.0 * h / shadow.resolution as f64;
            let at = light_view.transform_point3(camera.eye + forward * slice.centre);
            let (x, y) = ((at.x / texel).round() * texel, (at.y / texel).round() * texel);
            let projection = proj::orthographic(x - h, x + h, y - h, y + h, r, 3.0 * r);
            view(projection * light_view, texel, shadow)
        })
        .collect()
}

/// The `count + 1` view distances bounding the slices of `[near, far]` by the practical
/// split scheme: `λ · near · (far/near)^(i/count) + (1 − λ) · (near + (far − near) · i/count)`.
pub fn cascade_splits(near: f64, far: f64, count: u32, lambda: f64) -> Vec<f64> {
    (0..=count)
        .map(|i| {
            let t = f64::from(i) / f64::from(count);
            lambda * near * (far / near).powf(t) + (1.0 - lambda) * (near + (far - near) * t)
        })
        .collect()
}

/// The smallest sphere around the slice of a view frustum between view distances `z0` and
/// `z1`, whose corners lie `slope · z` off the axis (`slope = tan(fov_y/2) · √(1 + aspect²)`):
/// `(distance of its centre along the axis, radius)`. The centre is where the near and far
/// corners are equally far, `z = (z0 + z1)(1 + slope²)/2`, or the far end if that lies past it.
pub fn slice_sphere(z0: f64, z1: f64, slope: f64) -> (f64, f64) {
    let z = ((z0 + z1) * 0.5 * (1.0 + slope * slope)).min(z1);
    let corner = |zi: f64| (z - zi).hypot(zi * slope);
    (z, corner(z0).max(corner(z1)))
}

/// Near and far planes for perspective views from `eye` covering the sphere `(c, r)`.
fn depth_range(eye: DVec3, (c, r): (DVec3, f64)) -> (f64, f64) {
    let d = eye.distance(c);
    let far = d + r;
    (((d - r) * 0.99).max(far * 1e-3), far)
}

fn perspective(eye: DVec3, forward: DVec3, tan_half: f64, bounds: (DVec3, f64), shadow: &Shadow) -> ShadowView {
    let (near, far) = depth_range(eye, bounds);
    let projection = proj::perspective(2.0 * tan_half.atan(), 1.0, near, far);
    let view_proj = projection * look_at_mat4(eye, eye + forward, up_for(forward));
    view(view_proj, 2.0 * tan_half / shadow.resolution as f64, shadow)
}

/// Perspective view down a spot light's axis, its field of view the cone's.
fn spot_view(eye: DVec3, axis: DVec3, cutoff_deg: f64, bounds: (DVec3, f64), shadow: &Shadow) -> ShadowView {
    let tan_half = cutoff_deg.to_radians().tan() * margin(shadow);
    perspective(eye, axis.normalize(), tan_half, bounds, shadow)
}

/// The six faces of a cube of views around `eye`, in [`crate::lighting::f64::cube_face`] order.
fn cube_views(eye: DVec3, bounds: (DVec3, f64), shadow: &Shadow) -> Vec<ShadowView> {
    let faces = [DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z];
    faces.iter().map(|&f| perspective(eye, f, margin(shadow), bounds, shadow)).collect()
}

/// What a frame's shadow maps depend on: the views and, per caster, its shape, shading,
/// placement and alpha mask. While it is unchanged (a camera move, a colour slider) the
/// last frame's maps are still right and no shadow pass is encoded. Meshes and textures
/// are held (`Arc`) and compared by identity, so an address cannot be reused under the key.
#[derive(Clone, Debug)]
pub struct ShadowKey {
    /// Each view and where its map lies in the atlas.
    views: Vec<(ShadowView, Tile)>,
    casters: Vec<CasterKey>,
}

#[derive(Clone, Debug)]
struct CasterKey {
    shape: crate::scene::Shape,
    shading: crate::scene::Shading,
    model: glam::DMat4,
    /// Opacity, cutoff and base texture of an alpha-masked caster.
    mask: Option<(f64, f64, Option<crate::texture::TextureMap>)>,
}

impl ShadowKey {
    /// The key of the shadow maps `plan` draws for `scene` (`None` without shadowed lights).
    pub fn of(scene: &Scene, plan: &super::FramePlan) -> Option<Self> {
        plan.features.shadows().then(|| Self::new(scene, &plan.shadows, &plan.casters))
    }

    /// The key of `scene`'s shadow maps: `views`, and the objects `casting` with their coverage.
    fn new(scene: &Scene, shadows: &ShadowViews, casting: &[(usize, Coverage)]) -> Self {
        let casters = casting
            .iter()
            .map(|&(i, coverage)| {
                let masked = coverage != Coverage::Opaque;
                let o = &scene.objects[i];
                let m = &scene.materials[o.material];
                let cutoff = match m.alpha {
                    crate::scene::AlphaMode::Mask { cutoff } => cutoff,
                    _ => 0.0,
                };
                CasterKey {
                    shape: o.shape.clone(),
                    shading: o.shading,
                    model: o.transform.matrix(),
                    mask: masked.then(|| (m.opacity, cutoff, m.maps.base_color.clone())),
                }
            })
            .collect();
        let views = shadows.views.iter().copied().zip(shadows.atlas.tiles.iter().copied()).collect();
        Self { views, casters }
    }
}

impl ShadowKey {
    /// Per view of this key, whether it must be rendered when the maps hold `held`: every
    /// view where nothing is held, the views are not as many, or a caster changed; else only
    /// the views that changed (a cascade that followed the camera, a light that moved) or
    /// whose map moved in the atlas.
    pub fn stale_views(&self, held: Option<&ShadowKey>) -> Vec<bool> {
        match held {
            Some(h) if h.views.len() == self.views.len() && h.same_casters(self) => {
                self.views.iter().zip(&h.views).map(|(a, b)| a != b).collect()
            }
            _ => vec![true; self.views.len()],
        }
    }

    fn same_casters(&self, other: &Self) -> bool {
        self.casters.len() == other.casters.len() && self.casters.iter().zip(&other.casters).all(|(a, b)| a.same(b))
    }
}

impl PartialEq for ShadowKey {
    fn eq(&self, other: &Self) -> bool {
        self.views == other.views && self.same_casters(other)
    }
}

impl CasterKey {
    fn same(&self, other: &Self) -> bool {
        use crate::scene::Shape;
        let shapes = match (&self.shape, &other.shape) {
            (Shape::Mesh { mesh: a, .. }, Shape::Mesh { mesh: b, .. }) => std::sync::Arc::ptr_eq(a, b),
            (a, b) => a == b,
        };
        let maps = |a: &Option<crate::texture::TextureMap>, b: &Option<crate::texture::TextureMap>| match (a, b) {
            (Some(a), Some(b)) => std::sync::Arc::ptr_eq(&a.texture, &b.texture) && a.sampler == b.sampler,
            (None, None) => true,
            _ => false,
        };
        let masks = match (&self.mask, &other.mask) {
            (Some((oa, ca, ta)), Some((ob, cb, tb))) => oa == ob && ca == cb && maps(ta, tb),
            (None, None) => true,
            _ => false,
        };
        shapes && masks && self.shading == other.shading && self.model == other.model
    }
}
