//! The error budget's shadow maps: each shadowed light's resolution, from the texel it needs
//! where its shadow can have an edge.
//!
//! **Rule.** At every point `p` of the frame (sampled: what the centre of every
//! [`SHADOW_SAMPLE_STEP`]th pixel in each direction sees) where the light can cast a shadow
//! edge, the map's texel is at most `p`'s pixel, whatever E: a shadow edge is a step of the
//! whole light, tens to hundreds of steps, so no map brings a pixel on the edge's wrong side
//! within E — what keeps the 99th percentile within E is that few pixels are: a texel of at most
//! a pixel misplaces the edge by less than a pixel, a band the pixels the quantile leaves out
//! hold (a wider texel puts whole pixels on its wrong side). A finer map only narrows the band.
//! The resolution is the next power of two, 256 … [`MAX_BUDGET_SHADOW`]. (The rule asked for
//! `clamp(E, ½, 1)` of a pixel until the per-object optimum showed that at E = ½ the maps of
//! E = 1 meet it in every proof scene: 2048² planned where 1024² met E, 2.9–3.2× the optimum's
//! time in the shadow scenes.)
//!
//! **Sizes.** At view depth `z` a pixel spans `z · 2 tan(fov/2) / H`. A map of side 1 texel
//! spans, across the ray from the light, `2 |p − l|` on a cube face (its largest, on the face's
//! axis), `2 |p − l| tan(cutoff)` for a single-view spot, for a directional light the diameter
//! of the sphere its map is fitted to (the renderer's, at its largest: [`fitted_sphere`]), and
//! for cascades the diameter of the coarsest slice holding `z` (the last past its far end) over
//! its core `1 − CASCADE_BLEND`.
//!
//! **Where an edge can be** ([`may_be_shadowed`]): the light reaches `p` (within its range,
//! inside a spot's cone) and some caster can stand between them — the ray from `p` to the light
//! passes within two of the coarsest map's texels (a lookup's reach: normal offset and bilinear
//! footprint) of the caster's bounding sphere, beyond `p`'s side of it; a plane only for points
//! strictly on the far side of it from the light; never the point's own object where that is
//! convex (a sphere, a cube, a plane shadows itself only past its terminator, where the light
//! adds nothing — a tessellated sphere's map, just inside it, where the light adds little).
//! Elsewhere the map's texel changes no pixel. No such point in view: the smallest map.
//!
//! Tried and measured against the optimum (`examples/budget_proof.rs --quick`): a rule that
//! let the edges' pixels (their length from the sample's crossings of exact shadow rays, by
//! Cauchy–Crofton, times the texel's width) spend 0.1 % of the frame asked for finer maps than
//! this one, 2.9× the optimum on average against 1.3×: the misplaced edge costs far less than
//! a whole texel's band at p99.

use super::{MAX_BUDGET_SHADOW, ShadowChoice, bounds};
use crate::lighting::constants::CASCADE_BLEND;
use crate::plan::CascadeSlice;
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
pub fn shadow_choices(scene: &Scene) -> Vec<ShadowChoice> {
    let tan = (scene.camera.fov_y_deg.to_radians() / 2.0).tan();
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let depth = |p: DVec3| (p - scene.camera.eye).dot(forward).max(scene.camera.near);
    let pixel_at = |p: DVec3| depth(p) * 2.0 * tan / scene.output.height as f64;
    let all = fitted_sphere(scene, (true, true));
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
            // The renderer fits cascades to the drawn objects' sphere, which depends on which
            // spheres the plan ray-casts: the slices of both extremes, the coarser at each depth.
            let slices: Vec<Vec<CascadeSlice>> = match light {
                Light::Directional { cascades, .. } if cascades.count > 1 => [false, true]
                    .map(|proxies| {
                        crate::plan::cascade_slices(
                            cascades,
                            (&scene.camera, aspect),
                            fitted_sphere(scene, (proxies, false)),
                        )
                    })
                    .into(),
                _ => Vec::new(),
            };
            let pad = 2.0 * coarsest_texel(light, &slices, all.1) / MIN_SHADOW;
            // Per point the light reaches and may shadow: its texel in its pixels at side 1.
            let ratio = |h: &Hit| {
                let texel = texel_of(light, &slices, all.1, h.point, depth(h.point))?;
                may_be_shadowed(light, h, &casters, pad).then(|| texel / pixel_at(h.point))
            };
            let widest = hits.iter().filter_map(ratio).fold(0.0, f64::max);
            let needed = widest.clamp(1.0, MAX_BUDGET_SHADOW as f64);
            let resolution = (needed.ceil() as u32).next_power_of_two().clamp(MIN_SHADOW as u32, MAX_BUDGET_SHADOW);
            ShadowChoice { light: i, resolution, texel_px: widest / resolution as f64 }
        })
        .collect()
}

/// Whether a shadow edge can fall on object `index` of `scene`: some shadowed light (but area
/// lights, which the budget does not plan) and some caster can stand between them
/// (`may_be_shadowed` for the object's bounding sphere, padded by two of the coarsest map's
/// texels). A Gouraud object looks its maps up at its vertices and spreads such an edge over
/// its facets, which the error models do not describe: [`super::object_candidates`] leaves
/// Gouraud out for it.
pub fn receives_shadow_edge(scene: &Scene, index: usize) -> bool {
    let mut shadowed = scene.lights.iter().filter(|l| l.casts_shadows() && !l.is_area()).peekable();
    // Without a shadowed light, none of the scene-wide work below.
    if shadowed.peek().is_none() {
        return false;
    }
    let casters = casters(scene);
    let radius = fitted_sphere(scene, (true, true)).1;
    let ball = bounds(&scene.objects[index]);
    shadowed.any(|light| {
        let pad = 2.0 * coarsest_texel(light, &[], radius) / MIN_SHADOW;
        may_shadow_sphere(light, (ball, index), &casters, pad)
    })
}

/// The widening of a view of the smallest map (PCF 0: two texels past each edge), which bounds
/// every larger map's: the renderer's texel of a view `x` wide at side `N` is `x / (N − 4)`.
const MARGIN: f64 = MIN_SHADOW / (MIN_SHADOW - 4.0);

/// World size of one texel of `light`'s map of side 1 at `p` (view depth `z`), across the ray
/// from the light, the views' margin in: `None` where the light does not reach `p`. A
/// directional light with cascades takes the coarsest slice holding `z` of each set of `slices`.
fn texel_of(light: &Light, slices: &[Vec<CascadeSlice>], scene_radius: f64, p: DVec3, z: f64) -> Option<f64> {
    let texel = match *light {
        Light::Directional { .. } if !slices.is_empty() => {
            // Past the last slice's far end the last cascade may still hold the point.
            let holding = |set: &[CascadeSlice]| {
                (set.iter().enumerate())
                    .filter(|&(k, s)| s.near <= z && (s.far >= z || k + 1 == set.len()))
                    .map(|(_, s)| 2.0 * s.radius / (1.0 - CASCADE_BLEND))
                    .reduce(f64::max)
            };
            slices.iter().filter_map(|set| holding(set)).reduce(f64::max)
        }
        // `scene_radius` is the fitted sphere's, its margin in already.
        Light::Directional { .. } => return Some(2.0 * scene_radius),
        Light::Spot { position, direction, cutoff_deg, range, .. } => {
            let to = p - position;
            let inside = to.normalize_or_zero().dot(direction.normalize_or_zero()) >= cutoff_deg.to_radians().cos();
            let cone = if light.shadow_views() == 1 { cutoff_deg.to_radians().tan() } else { 1.0 };
            (inside && range.is_none_or(|r| to.length() < r)).then(|| 2.0 * to.length() * cone)
        }
        Light::Point { position, range, .. } => {
            let d = p.distance(position);
            range.is_none_or(|r| d < r).then_some(2.0 * d)
        }
        Light::Ambient { .. } | Light::Rect { .. } | Light::Sphere { .. } | Light::Disc { .. } => None,
    };
    texel.map(|t| t * MARGIN)
}

/// The widest texel of `light`'s map of side 1, the margin in: in world units for a
/// directional light (the whole fitted sphere's, or its coarsest cascade's), in radians
/// across the ray for point and spot lights (a cube face's on its axis, `tan(cutoff)` times
/// that for a single-view spot wider than 45°).
fn coarsest_texel(light: &Light, slices: &[Vec<CascadeSlice>], scene_radius: f64) -> f64 {
    match *light {
        Light::Directional { .. } if !slices.is_empty() => {
            let cascades = slices.iter().flatten().map(|s| 2.0 * s.radius / (1.0 - CASCADE_BLEND) * MARGIN);
            cascades.fold(0.0, f64::max)
        }
        Light::Directional { .. } => 2.0 * scene_radius,
        Light::Spot { cutoff_deg, .. } if light.shadow_views() == 1 => {
            2.0 * cutoff_deg.to_radians().tan().max(1.0) * MARGIN
        }
        _ => 2.0 * MARGIN,
    }
}

/// The sphere a directional light's map is fitted to: the renderer's
/// ([`crate::plan::shadows::scene_bounds`] of the drawn objects' bounds), with every sphere
/// counted as the cube its ray-cast proxy is (`r √3`) where `proxies`; `widened` by the views'
/// [`MARGIN`] (for the single map's texel, which the margin widens; cascades are fitted to the
/// sphere itself).
fn fitted_sphere(scene: &Scene, (proxies, widened): (bool, bool)) -> (DVec3, f64) {
    let drawn = scene.objects.iter().map(|o| match (bounds(o), &o.shape) {
        ((c, r), Shape::Sphere { .. }) if proxies => (c, r * 3f64.sqrt()),
        (b, _) => b,
    });
    let (centre, radius) = crate::plan::shadows::scene_bounds(&drawn.collect::<Vec<_>>());
    (centre, if widened { radius * MARGIN } else { radius })
}

/// Whether some caster of `casters` can stand between `hit`'s point and `light` (the
/// module's "where an edge can be"), within `pad`: two texels of the coarsest map (world units
/// for a directional light, radians for a point or spot light: [`coarsest_texel`]), as a
/// lookup reaches (the normal offset and the bilinear footprint).
fn may_be_shadowed(light: &Light, hit: &Hit, casters: &[Caster], pad: f64) -> bool {
    may_shadow_sphere(light, ((hit.point, 0.0), hit.object), casters, pad)
}

/// [`may_be_shadowed`] for any point of the ball `(p, radius)` of object `own`: the tests
/// widened by `radius` (a caster's sphere within `r + radius + pad` of the ray, a plane with
/// some of the ball strictly beyond it).
fn may_shadow_sphere(light: &Light, ((p, radius), own): ((DVec3, f64), usize), casters: &[Caster], pad: f64) -> bool {
    // Strictly beyond a plane from the light: a point in it (a coplanar neighbour) is not.
    let beyond = |light_side: f64, centre: DVec3, n: DVec3| {
        let side = light_side.signum() * (p - centre).dot(n);
        light_side != 0.0 && side - radius < -1e-7 * (1.0 + (p - centre).length())
    };
    let towards = |c: &Caster| {
        !(c.convex && c.index == own)
            && c.plane.is_none_or(|(centre, n)| match *light {
                Light::Directional { direction, .. } => beyond((-direction).dot(n), centre, n),
                Light::Point { position, .. } | Light::Spot { position, .. } => {
                    beyond((position - centre).dot(n), centre, n)
                }
                _ => true,
            })
    };
    casters.iter().filter(|c| towards(c)).any(|c| {
        let (centre, r) = c.sphere;
        let r = r + radius;
        match *light {
            Light::Directional { direction, .. } => {
                let up = -direction.normalize_or_zero();
                let v = centre - p;
                let t = v.dot(up);
                t > -r && (v - up * t).length() <= r + pad
            }
            Light::Point { position, .. } | Light::Spot { position, .. } => {
                let (u, d) = (centre - position, p - position);
                let (reach, along) = (u.length(), d.length());
                if reach <= r || along <= radius {
                    return true;
                }
                let angle = (d.dot(u) / (along * reach).max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0).acos();
                // The ball's own angular radius as the light sees it, on top of the caster's.
                let ball = (radius / along).asin();
                along + radius > reach - c.sphere.1 && angle <= (c.sphere.1 / reach).asin() + ball + pad
            }
            _ => false,
        }
    })
}
