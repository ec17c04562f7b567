//! The error budget's shadow maps: each shadowed light's resolution, from the texel it needs
//! where its shadow can have an edge.
//!
//! **Rule.** At every point `p` of the frame (sampled: what the centre of every
//! [`SHADOW_SAMPLE_STEP`]th pixel in each direction sees) where the light can cast a shadow
//! edge, the map's texel is at most `k = clamp(E, ½, 1)` times `p`'s pixel: a shadow edge is a
//! step of the whole light, so a texel wider than a pixel puts whole pixels on its wrong side.
//! The resolution is the next power of two, 256 … [`MAX_BUDGET_SHADOW`].
//!
//! **Sizes.** At view depth `z` a pixel spans `z · 2 tan(fov/2) / H`. A map of side 1 texel
//! spans, across the ray from the light, `2 |p − l|` on a cube face (its largest, on the face's
//! axis), `2 |p − l| tan(cutoff)` for a single-view spot, the scene sphere's diameter for a
//! directional light, and for cascades the diameter of the coarsest slice holding `z` over its
//! core `1 − CASCADE_BLEND`.
//!
//! **Where an edge can be** ([`may_be_shadowed`]): the light reaches `p` (within its range,
//! inside a spot's cone) and some caster can stand between them — the ray from `p` to the light
//! passes within one coarsest texel of the caster's bounding sphere beyond `p`'s side of it; a
//! plane only for points on the far side of it from the light; never the point's own object
//! where that is convex (a sphere, a cube, a plane shadows itself only past its terminator,
//! where the light adds nothing). Elsewhere the map's texel changes no pixel. No such point in
//! view: the smallest map.

use super::{MAX_BUDGET_SHADOW, ShadowChoice, bounds};
use crate::lighting::constants::CASCADE_BLEND;
use crate::reference::raycast::Hit;
use crate::scene::{Light, Scene, Shape};
use glam::DVec3;

/// The pixel step of the frame's sample [`shadow_choices`] measures texels on.
pub const SHADOW_SAMPLE_STEP: u32 = 4;

/// The smallest map the budget chooses: the widest texel the caster test pads by.
const MIN_SHADOW: f64 = 256.0;

/// A shadow caster as [`may_be_shadowed`] sees it.
struct Caster {
    /// Its index in the scene.
    index: usize,
    /// Its bounding sphere.
    sphere: (DVec3, f64),
    /// A plane's centre and unit normal.
    plane: Option<(DVec3, DVec3)>,
    /// Whether it is convex (it shadows itself only past its terminator).
    convex: bool,
}

fn casters(scene: &Scene) -> Vec<Caster> {
    let casting = (0..scene.objects.len()).filter(|&i| crate::plan::casts_shadows(scene, i));
    casting
        .map(|index| {
            let o = &scene.objects[index];
            let m = o.transform.matrix();
            let plane = matches!(o.shape, Shape::Plane { .. }).then(|| {
                let normal = m.inverse().transpose().transform_vector3(DVec3::Y).normalize_or_zero();
                (m.transform_point3(DVec3::ZERO), normal)
            });
            let convex = matches!(o.shape, Shape::Sphere { .. } | Shape::Cube { .. } | Shape::Plane { .. });
            Caster { index, sphere: bounds(o), plane, convex }
        })
        .collect()
}

/// Each shadowed light's map resolution (the module's rule).
pub fn shadow_choices(scene: &Scene, e: f64) -> Vec<ShadowChoice> {
    let k = e.clamp(0.5, 1.0);
    let tan = (scene.camera.fov_y_deg.to_radians() / 2.0).tan();
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let depth = |p: DVec3| (p - scene.camera.eye).dot(forward).max(scene.camera.near);
    let pixel_at = |p: DVec3| depth(p) * 2.0 * tan / scene.output.height as f64;
    let receivers: Vec<(DVec3, f64)> = scene.objects.iter().map(bounds).collect();
    let all = scene_sphere(&receivers);
    let aspect = f64::from(scene.output.width) / f64::from(scene.output.height);
    let hits = crate::reference::raycast::sample_hits(scene, SHADOW_SAMPLE_STEP);
    let casters = casters(scene);
    scene
        .lights
        .iter()
        .enumerate()
        // An area light's soft shadow is not planned: its map and reach stay as written.
        .filter(|(_, l)| l.casts_shadows() && !l.is_area())
        .map(|(i, light)| {
            let slices = match light {
                Light::Directional { cascades, .. } if cascades.count > 1 => {
                    crate::plan::cascade_slices(cascades, (&scene.camera, aspect), all)
                }
                _ => Vec::new(),
            };
            // World size of one texel of a map of side 1 at p (`None`: the light does not reach p).
            let texel = |p: DVec3| match *light {
                Light::Directional { .. } if !slices.is_empty() => slices
                    .iter()
                    .filter(|s| s.far >= depth(p) && s.near <= depth(p))
                    .map(|s| 2.0 * s.radius / (1.0 - CASCADE_BLEND))
                    .reduce(f64::max),
                Light::Directional { .. } => Some(2.0 * all.1),
                Light::Spot { position, direction, cutoff_deg, range, .. } => {
                    let to = p - position;
                    let inside =
                        to.normalize_or_zero().dot(direction.normalize_or_zero()) >= cutoff_deg.to_radians().cos();
                    let cone = if light.shadow_views() == 1 { cutoff_deg.to_radians().tan() } else { 1.0 };
                    (inside && range.is_none_or(|r| to.length() < r)).then(|| 2.0 * to.length() * cone)
                }
                Light::Point { position, range, .. } => {
                    let d = p.distance(position);
                    range.is_none_or(|r| d < r).then_some(2.0 * d)
                }
                Light::Ambient { .. } | Light::Rect { .. } | Light::Sphere { .. } | Light::Disc { .. } => None,
            };
            let ratios: Vec<f64> = (hits.iter())
                .filter(|h| may_be_shadowed(light, h, &casters, all.1))
                .filter_map(|h| Some(texel(h.point)? / pixel_at(h.point)))
                .collect();
            let needed = ratios.iter().map(|r| r / k).fold(1.0, f64::max);
            let resolution = (needed.ceil() as u32).next_power_of_two().clamp(MIN_SHADOW as u32, MAX_BUDGET_SHADOW);
            let texel_px = ratios.iter().map(|r| r / resolution as f64).fold(0.0, f64::max);
            ShadowChoice { light: i, resolution, texel_px }
        })
        .collect()
}

/// Whether some caster of `casters` can stand between `hit`'s point and `light` (the
/// module's "where an edge can be"), within one texel of the coarsest map: for a directional
/// light over a scene of radius `scene_radius`, `2 scene_radius / 256` of world; for a point
/// or spot light, `2 / 256` radians (a cube face's texel at its axis, the widest), `tan(cutoff)`
/// times that for a single-view spot wider than 45°.
fn may_be_shadowed(light: &Light, hit: &Hit, casters: &[Caster], scene_radius: f64) -> bool {
    let p = hit.point;
    let towards = |c: &Caster| {
        !(c.convex && c.index == hit.object)
            && c.plane.is_none_or(|(centre, n)| match *light {
                Light::Directional { direction, .. } => (-direction).dot(n) * (p - centre).dot(n) <= 0.0,
                Light::Point { position, .. } | Light::Spot { position, .. } => {
                    (position - centre).dot(n) * (p - centre).dot(n) <= 0.0
                }
                _ => true,
            })
    };
    casters.iter().filter(|c| towards(c)).any(|c| {
        let (centre, r) = c.sphere;
        match *light {
            Light::Directional { direction, .. } => {
                let up = -direction.normalize_or_zero();
                let v = centre - p;
                let t = v.dot(up);
                t > -r && (v - up * t).length() <= r + 2.0 * scene_radius / MIN_SHADOW
            }
            Light::Point { position, .. } | Light::Spot { position, .. } => {
                // A single-view spot's texel spans tan(cutoff) times a cube face's.
                let widest = match *light {
                    Light::Spot { cutoff_deg, .. } if light.shadow_views() == 1 => {
                        cutoff_deg.to_radians().tan().max(1.0)
                    }
                    _ => 1.0,
                };
                let (u, d) = (centre - position, p - position);
                let (reach, along) = (u.length(), d.length());
                if reach <= r {
                    return true;
                }
                let angle = (d.dot(u) / (along * reach).max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0).acos();
                along > reach - r && angle <= (r / reach).asin() + 2.0 * widest / MIN_SHADOW
            }
            _ => false,
        }
    })
}

/// A sphere around `spheres` (centred on their centres' mean).
fn scene_sphere(spheres: &[(DVec3, f64)]) -> (DVec3, f64) {
    let n = spheres.len().max(1) as f64;
    let centre = spheres.iter().map(|s| s.0).sum::<DVec3>() / n;
    (centre, spheres.iter().map(|(c, r)| c.distance(centre) + r).fold(0.0, f64::max))
}
