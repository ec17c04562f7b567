//! Shadow-map lookup maths, written once and compiled for `f32` and `f64` (as the lighting
//! maths are); each function has a twin
//! of the same name in `shaders/shadow.wgsl`.
//!
//! A light's visibility at a shaded point `x` is read from a depth map rendered from
//! the light (a *view*: world → clip matrix `P`, depth `z ∈ [0, 1]` in normalised device
//! coordinates). Acne and peter-panning are kept away by three measures:
//! - **normal offset**: the lookup point is `p = x + g · SHADOW_NORMAL_OFFSET · texel(x)`,
//!   `g` the surface's geometric normal turned towards the light, `texel(x)` the world size
//!   of one texel at `x`;
//! - **receiver plane**: each filter tap compares the stored depth with the depth of the
//!   plane through `p` with normal `g` *at that tap's texel centre* (the plane maps to a
//!   plane in device coordinates, `π' = P⁻ᵀ π`, so its depth slope per texel is exact, in
//!   perspective too), not with `p`'s own depth;
//! - **bias**: `SHADOW_DEPTH_BIAS + SHADOW_SLOPE_BIAS · (|∂z/∂u| + |∂z/∂v|)`, covering
//!   f32 rounding and the curvature of tessellated surfaces.
//!
//! A directional light with cascades has one view per slice of the camera's view
//! (`plan::shadows`); a point is looked up in the finest cascade whose map holds it, and
//! where it lies in that map's blend band, also in the next: the visibility is
//! `Σ_i w_i ∏_{j<i} (1 − w_j) V_i + ∏_j (1 − w_j)`, `w_i` the [`cascade_weight`] (1 in the
//! cascade's core, falling linearly to 0 across its band), so past the last cascade a
//! point is lit, and every weight is exactly 0 or 1 away from the bands.
//!
//! The filter is percentage-closer filtering with a box of `(2r+1)²` bilinear taps
//! (`r` the softness), summed as one separable weight grid over `(2r+2)²` texels.

use super::{Mat4, Real, Vec2, Vec3, Vec4};
use crate::lighting::constants::{
    CASCADE_BLEND, SHADOW_DEPTH_BIAS, SHADOW_MAX_SLOPE, SHADOW_NORMAL_OFFSET, SHADOW_SLOPE_BIAS,
    SOFT_SHADOW_SEARCH_STEP,
};

/// One shadow view: a depth map rendered from a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowView {
    /// World → clip matrix of the view (depth in `[0, 1]`).
    pub view_proj: Mat4,
    /// Its inverse, clip → world.
    pub inverse: Mat4,
    /// World size of one texel per unit of clip `w` (orthographic views: `w = 1`).
    pub texel: Real,
    /// Side of the map in texels.
    pub resolution: Real,
    /// PCF radius `r` in texels.
    pub softness: u32,
}

/// The face of a cube of views that direction `d` (from the light) falls in:
/// the axis of `d`'s largest component (ties: x, then y), `2·axis` for the positive
/// side and `2·axis + 1` for the negative one (+X, −X, +Y, −Y, +Z, −Z).
pub fn cube_face(d: Vec3) -> u32 {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        return if d.x >= 0.0 { 0 } else { 1 };
    }
    if a.y >= a.z {
        return if d.y >= 0.0 { 2 } else { 3 };
    }
    if d.z >= 0.0 { 4 } else { 5 }
}

/// Depth slope per texel `(∂z/∂u, ∂z/∂v)` (u right, v down) of the plane
/// `a x + b y + c z + d = 0` in device coordinates, on a map `resolution` texels
/// wide: `(−a, b) · (2 / resolution) / c`, limited to `±SHADOW_MAX_SLOPE`.
pub fn receiver_slope(plane: Vec4, resolution: Real) -> Vec2 {
    // Guards a plane seen edge-on by the light (c = 0) and NaN: no slope.
    if !(plane.z.abs() > 0.0) {
        return Vec2::ZERO;
    }
    let s = Vec2::new(-plane.x, plane.y) * (2.0 / resolution);
    let limit = plane.z.abs() * SHADOW_MAX_SLOPE as Real;
    s.clamp(Vec2::splat(-limit), Vec2::splat(limit)) / plane.z
}

/// Weight of texel column (or row) `k` of the `last + 1` a PCF footprint reads, the
/// lookup `frac` of a texel past the first tap: `1 − frac`, then 1s, then `frac`.
pub fn pcf_weight(k: u32, last: u32, frac: Real) -> Real {
    if k == 0 {
        return 1.0 - frac;
    }
    if k == last {
        return frac;
    }
    1.0
}

/// Where a lookup of `x` (geometric normal `g`, unit, facing the light) reads a view: the
/// normal-offset point's continuous texel coordinates `(u, v)` (texel centres at integers),
/// its device depth `z` and clip `w` (its distance along the view's axis; 1 orthographic),
/// the receiver plane's depth slope per texel and the depth bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lookup {
    /// Column, continuous.
    pub u: Real,
    /// Row, continuous.
    pub v: Real,
    /// Device depth in `[0, 1]`.
    pub z: Real,
    /// Clip `w`.
    pub w: Real,
    /// `(∂z/∂u, ∂z/∂v)` of the receiver plane.
    pub slope: Vec2,
    /// `SHADOW_DEPTH_BIAS + SHADOW_SLOPE_BIAS · (|∂z/∂u| + |∂z/∂v|)`.
    pub bias: Real,
}

/// Whether `stored`, the depth at texel `(tx, ty)`, occludes the receiver plane of lookup `at`
/// there: `z_plane − bias > z_stored`.
pub fn occludes(at: &Lookup, tx: Real, ty: Real, stored: Real) -> bool {
    let z = at.z + at.slope.x * (tx - at.u) + at.slope.y * (ty - at.v);
    !(z - at.bias <= stored)
}

/// The lookup of `x` (geometric normal `g` facing the light) in `view`; `None` behind a
/// perspective view or outside its frustum (nothing is known to occlude it there).
pub fn shadow_lookup(view: &ShadowView, x: Vec3, g: Vec3) -> Option<Lookup> {
    let w = (view.view_proj * x.extend(1.0)).w;
    // Guards points behind a perspective view or at its eye: no map covers them.
    if !(w > 0.0) {
        return None;
    }
    let p = x + g * (SHADOW_NORMAL_OFFSET as Real * view.texel * w);
    let clip = view.view_proj * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    // Outside the view's frustum: nothing is known to occlude it.
    if !(clip.w > 0.0 && ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && ndc.z >= 0.0 && ndc.z <= 1.0) {
        return None;
    }
    let res = view.resolution;
    let slope = receiver_slope(view.inverse.transpose() * g.extend(-g.dot(p)), res);
    let bias = SHADOW_DEPTH_BIAS as Real + SHADOW_SLOPE_BIAS as Real * (slope.x.abs() + slope.y.abs());
    // Continuous texel coordinates with texel centres at integers.
    let u = (ndc.x * 0.5 + 0.5) * res - 0.5;
    let v = (0.5 - ndc.y * 0.5) * res - 0.5;
    Some(Lookup { u, v, z: ndc.z, w: clip.w, slope, bias })
}

/// Visibility of the light at `x` (geometric normal `g`, unit, facing the light) in
/// `view`, reading stored depths with `fetch(column, row)` (clamped to the map):
/// `1 −` the PCF mean of `[z_plane − bias > z_stored]` (occluded taps), in `[0, 1]`;
/// exactly 1 where no tap is occluded and outside the view.
pub fn view_visibility(view: &ShadowView, x: Vec3, g: Vec3, fetch: impl Fn(u32, u32) -> Real) -> Real {
    let Some(at) = shadow_lookup(view, x, g) else { return 1.0 };
    let (u, v) = (at.u, at.v);
    let (u0, v0) = (u.floor(), v.floor());
    let r = view.softness;
    let last = 2 * r + 1;
    let max = view.resolution - 1.0;
    let mut occluded: Real = 0.0;
    for j in 0..=last {
        let ty = v0 - r as Real + j as Real;
        let wy = pcf_weight(j, last, v - v0);
        for i in 0..=last {
            let tx = u0 - r as Real + i as Real;
            let stored = fetch(tx.clamp(0.0, max) as u32, ty.clamp(0.0, max) as u32);
            if occludes(&at, tx, ty, stored) {
                occluded += pcf_weight(i, last, u - u0) * wy;
            }
        }
    }
    // Summing the occluded weight keeps a fully lit point at exactly 1.
    let taps = (2 * r + 1) as Real;
    (1.0 - occluded / (taps * taps)).max(0.0)
}

/// The clip `w` (distance along the view's axis) of the point stored at texel `(tx, ty)`
/// with device depth `z`: `1 / (P⁻¹ (x_ndc, y_ndc, z, 1)).w`.
pub fn stored_distance(view: &ShadowView, tx: Real, ty: Real, z: Real) -> Real {
    let res = view.resolution;
    let ndc = Vec4::new(((tx + 0.5) / res - 0.5) * 2.0, (0.5 - (ty + 0.5) / res) * 2.0, z, 1.0);
    1.0 / (view.inverse * ndc).w
}

/// An area light as its soft shadow sees it: a sphere of `radius > 0` about `centre`, or (radius
/// 0) the rect with corners `centre ± half_width ± half_height`, or (`round`) the disc inscribed
/// in it (`half_width`, `half_height` perpendicular radii).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftLight {
    /// Centre (the eye of its shadow views).
    pub centre: Vec3,
    /// A sphere's radius; 0 for a rect or a disc.
    pub radius: Real,
    /// A rect's half-width vector (a disc's first radius).
    pub half_width: Vec3,
    /// A rect's half-height vector (a disc's second radius).
    pub half_height: Vec3,
    /// The disc inscribed in the rect: seen from a receiver an ellipse, the ellipse inscribed in
    /// the rect's quad (an affine image of the square and its circle, to first order).
    pub round: bool,
}

/// An area light's visibility at `x` (geometric normal `g` facing it) in `view`, a face of its
/// cube (the light's centre the eye), by percentage-closer soft shadows, reading depths with
/// `fetch` as [`view_visibility`] does.
///
/// Seen from `x` at distance `w` (along the view's axis), the light spans at a blocker's distance
/// `w_b` its own shape scaled by `(w − w_b)/w` (a sphere of radius `R`: a disc of radius
/// `R (w − w_b)/w`); in texels of that depth (`texel · w_b` world units each) that is the shape
/// of [`soft_quad`] (a sphere: a disc of radius `R / texel`) scaled by `k_b = (w − w_b)/(w w_b)`,
/// about `x`'s lookup, and a stored point there can hide part of the light only if it lies in
/// it ([`soft_distance`] ≥ 0). The **blocker search** reads every `s`-th texel
/// ([`SOFT_SHADOW_SEARCH_STEP`]) within `softness` (the plan's
/// [`SOFT_SHADOW_REACH`](crate::lighting::constants::SOFT_SHADOW_REACH)) and averages `w_b` over
/// the occluding taps inside their depth's shape, or where none is, over those within `s` of it
/// (so a blocker's sliver inside, thinner than the taps' spacing, is not missed: the filter then
/// finds how much it hides); none: 1, exactly. The **filter** is the shape at the mean blocker
/// depth `w̄_b` — by similar triangles the light's silhouette as those blockers cast it: a
/// sphere's disc of radius `h = (R / texel) k̄_b` (so a straight edge gets the disc-segment
/// profile a sphere's penumbra has), `h` clamped to `[½, softness]`, texel weights
/// `clamp(h + ½ − δ, 0, 1)`; a rect's quad, its corners clamped to `softness` texels along each
/// axis of the map (and grown to ½ texel), weights `clamp(d + ½, 0, 1)` by the distance `d`
/// inside its nearest edge (a disc: inside the ellipse inscribed in that quad,
/// [`ellipse_distance`]). Visibility is `1 − Σ occluded / Σ weights`.
pub fn soft_visibility(
    view: &ShadowView,
    x: Vec3,
    g: Vec3,
    light: &SoftLight,
    fetch: impl Fn(u32, u32) -> Real,
) -> Real {
    let Some(at) = shadow_lookup(view, x, g) else { return 1.0 };
    let (u0, v0) = (at.u.round(), at.v.round());
    let reach = (view.softness as Real).max(0.5);
    let cone = light.radius / view.texel;
    let quad = soft_quad(view, &at, x, g, light);
    let max = view.resolution - 1.0;
    let read = |tx: Real, ty: Real| fetch(tx.clamp(0.0, max) as u32, ty.clamp(0.0, max) as u32);
    let offset = |tx: Real, ty: Real| Vec2::new(tx - at.u, ty - at.v);
    let step = SOFT_SHADOW_SEARCH_STEP as Real;
    let taps = (view.softness / SOFT_SHADOW_SEARCH_STEP) as i32;
    // Blockers inside their depth's shape (count, Σ w_b), and within a tap's spacing of it.
    let (mut inside, mut near) = (Vec2::ZERO, Vec2::ZERO);
    for j in -taps..=taps {
        let ty = v0 + j as Real * step;
        for i in -taps..=taps {
            let tx = u0 + i as Real * step;
            let stored = read(tx, ty);
            if !occludes(&at, tx, ty, stored) {
                continue;
            }
            let wb = stored_distance(view, tx, ty, stored);
            // Only a blocker between the light and x counts (the receiver plane may pass behind x).
            if !(wb < at.w) {
                continue;
            }
            let kb = (at.w - wb) / (at.w * wb);
            let e = soft_distance(light, &quad, cone * kb, kb, offset(tx, ty));
            if e >= 0.0 {
                // Weighted towards the line of sight to the light's centre, where the blocker
                // that shades x is: an edge's depth changes along the light's shape.
                let central = 1.0 - soft_radius(light, &quad, cone * kb, kb, offset(tx, ty)).min(1.0);
                inside += Vec2::new(1.0, wb) * (central * central + 1e-3);
            } else if e >= -step {
                near += Vec2::new(1.0, wb);
            }
        }
    }
    let found = if inside.x > 0.0 { inside } else { near };
    // Guards receivers no blocker can shade: fully lit, exactly.
    if !(found.x > 0.0) {
        return 1.0;
    }
    let wb = found.y / found.x;
    let k = (at.w - wb) / (at.w * wb);
    let h = (cone * k).clamp(0.5, reach);
    let filter = filter_quad(&quad, k, reach);
    let m = (if light.radius > 0.0 { h } else { quad_extent(&filter) } + 1.0).ceil() as i32;
    let (mut total, mut occluded): (Real, Real) = (0.0, 0.0);
    for j in -m..=m {
        let ty = v0 + j as Real;
        for i in -m..=m {
            let tx = u0 + i as Real;
            let e = soft_distance(light, &filter, h, 1.0, offset(tx, ty));
            let weight = (e + 0.5).clamp(0.0, 1.0);
            if weight > 0.0 {
                total += weight;
                if occludes(&at, tx, ty, read(tx, ty)) {
                    occluded += weight;
                }
            }
        }
    }
    // Guards a filter that covers no texel centre: the nearest texel's own comparison.
    if !(total > 0.0) {
        return if occludes(&at, u0, v0, read(u0, v0)) { 0.0 } else { 1.0 };
    }
    (1.0 - occluded / total).max(0.0)
}

/// How far (texels) offset `d` lies inside the light's shape scaled to a depth: a sphere's disc of
/// radius `radius_k` (`(R / texel) k_b`), a rect's `quad` scaled by `k`, a disc's ellipse inscribed
/// in it.
pub fn soft_distance(light: &SoftLight, quad: &[Vec2; 4], radius_k: Real, k: Real, d: Vec2) -> Real {
    if light.radius > 0.0 {
        return radius_k - d.length();
    }
    let scaled = quad.map(|c| c * k);
    if light.round { ellipse_distance(&scaled, d) } else { quad_distance(&scaled, d) }
}

/// `(s, t, det)`: offset `d` as `c + s W + t H` of the quad's centre `c` and half-axes `W` (from its
/// first two corners to its last two), `H` (from its first and last to its middle two),
/// `det = W × H`; `s = t = 0` where `det = 0` (a quad seen edge-on).
pub fn quad_coordinates(quad: &[Vec2; 4], d: Vec2) -> Vec3 {
    let c = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
    let w = (quad[2] + quad[3] - quad[0] - quad[1]) * 0.25;
    let h = (quad[1] + quad[2] - quad[0] - quad[3]) * 0.25;
    let det = w.perp_dot(h);
    // Guards a shape seen edge-on (no area).
    if !(det.abs() > 0.0) {
        return Vec3::ZERO;
    }
    let r = d - c;
    Vec3::new(r.perp_dot(h) / det, w.perp_dot(r) / det, det)
}

/// How far (texels) `d` lies inside the ellipse inscribed in `quad` (`s² + t² = 1` in
/// [`quad_coordinates`]), along the line from its centre: `(1 − ρ) |d − c| / ρ`, `ρ = √(s² + t²)`
/// (exact for a circle; the smaller half-axis at the centre). Seen edge-on: minus the distance
/// from the centre.
pub fn ellipse_distance(quad: &[Vec2; 4], d: Vec2) -> Real {
    let q = quad_coordinates(quad, d);
    let r = (d - (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25).length();
    if q.z == 0.0 {
        return -r;
    }
    let rho = q.truncate().length();
    if rho > 0.0 {
        return (1.0 - rho) * r / rho;
    }
    let w = (quad[2] + quad[3] - quad[0] - quad[1]) * 0.25;
    let h = (quad[1] + quad[2] - quad[0] - quad[3]) * 0.25;
    w.length().min(h.length())
}

/// Where offset `d` lies in the light's shape scaled to a depth, as a fraction of its size: a
/// sphere's `|d| / radius_k`; a rect's `max(|s|, |t|)` with `d / k` at `(s, t)` in the `quad`'s
/// [`quad_coordinates`], a disc's `√(s² + t²)`. 1 on the shape's edge (and for a shape seen edge-on).
pub fn soft_radius(light: &SoftLight, quad: &[Vec2; 4], radius_k: Real, k: Real, d: Vec2) -> Real {
    if light.radius > 0.0 {
        return d.length() / radius_k;
    }
    let q = quad_coordinates(quad, d / k);
    // Guards a shape seen edge-on (no area): every offset is at its edge.
    if q.z == 0.0 {
        return 1.0;
    }
    if light.round { q.truncate().length() } else { q.x.abs().max(q.y.abs()) }
}

/// A rect light's shape in texels per unit of `k_b` (zeros for a sphere): its corners, each moved
/// along the line from the lookup point `p` to it to where its clip `w` is half the receiver's
/// (`p + (c − p)(w − w/2)/(w − w_c)`; a corner nearer the light than that: the corner itself),
/// projected into the map, as offsets from the lookup `at`, over that depth's `k = (w − w_q)/(w w_q)`.
pub fn soft_quad(view: &ShadowView, at: &Lookup, x: Vec3, g: Vec3, light: &SoftLight) -> [Vec2; 4] {
    let mut quad = [Vec2::ZERO; 4];
    if light.radius > 0.0 {
        return quad;
    }
    let p = x + g * (SHADOW_NORMAL_OFFSET as Real * view.texel * (view.view_proj * x.extend(1.0)).w);
    let (w, h) = (light.half_width, light.half_height);
    let corners = [light.centre - w - h, light.centre - w + h, light.centre + w + h, light.centre + w - h];
    let res = view.resolution;
    for (k, c) in corners.iter().enumerate() {
        let wc = (view.view_proj * c.extend(1.0)).w;
        // Guards a corner at or past the receiver's depth: the line meets that depth at p itself.
        let s = if at.w - wc > 0.0 { (0.5 * at.w / (at.w - wc)).min(1.0) } else { 0.0 };
        let clip = view.view_proj * (p + (*c - p) * s).extend(1.0);
        let ndc = clip.truncate() / clip.w;
        let offset = Vec2::new((ndc.x * 0.5 + 0.5) * res - 0.5 - at.u, (0.5 - ndc.y * 0.5) * res - 0.5 - at.v);
        // Over the k of the depth it reached: w/2, or the corner's own where it is nearer.
        let wq = at.w + (wc - at.w) * s;
        quad[k] = if at.w - wq > 0.0 { offset * (at.w * wq / (at.w - wq)) } else { Vec2::ZERO };
    }
    quad
}

/// The rect's filter: `quad` scaled by `k`, each corner clamped to `reach` texels along each axis
/// of the map, and grown about the lookup to reach ½ texel ([`quad_extent`]) where it is smaller.
pub fn filter_quad(quad: &[Vec2; 4], k: Real, reach: Real) -> [Vec2; 4] {
    let filter = quad.map(|c| (c * k).clamp(Vec2::splat(-reach), Vec2::splat(reach)));
    let extent = quad_extent(&filter);
    // Guards a quad collapsed onto the lookup (and NaN): left as it is.
    if !(extent > 0.0 && extent < 0.5) {
        return filter;
    }
    filter.map(|c| c * (0.5 / extent))
}

/// How far a quad's corners reach from the lookup along either axis of the map (texels).
pub fn quad_extent(quad: &[Vec2; 4]) -> Real {
    quad.iter().map(|k| k.abs().max_element()).fold(0.0, Real::max)
}

/// The least signed distance of `d` inside a quad's edges (either winding; an edge of length 0
/// bounds nothing): positive inside.
pub fn quad_distance(quad: &[Vec2; 4], d: Vec2) -> Real {
    let area = (0..4).map(|i| quad[i].perp_dot(quad[(i + 1) % 4])).sum::<Real>();
    let winding = if area < 0.0 { -1.0 } else { 1.0 };
    (0..4).map(|i| edge_inside(quad[i], quad[(i + 1) % 4], d, winding)).fold(Real::MAX, Real::min)
}

/// How far `d` lies inside the edge `a → b` of a quad of this `winding` (±1):
/// `winding · (b − a) × (d − a) / |b − a|`; `Real::MAX` for an edge of length 0 (it bounds nothing).
pub fn edge_inside(a: Vec2, b: Vec2, d: Vec2, winding: Real) -> Real {
    let length = (b - a).length();
    if !(length > 0.0) {
        return Real::MAX;
    }
    winding * (b - a).perp_dot(d - a) / length
}

/// Weight in `[0, 1]` of the cascade `view` (orthographic) at `x`: with `e` the larger of
/// `|x_ndc|`, `|y_ndc|` and `c = 1 − 2(r + 2)/resolution` the map's edge inside its filter
/// margin, `clamp((c − e) / (CASCADE_BLEND · c), 0, 1)`: 1 where the cascade's slice lies
/// (inside `(1 − CASCADE_BLEND) · c`), 0 at and past the edge and outside the depth range.
pub fn cascade_weight(view: &ShadowView, x: Vec3) -> Real {
    let ndc = view.view_proj * x.extend(1.0);
    // Guards receivers outside the view's depth range (and NaN): the map knows nothing there.
    if !(ndc.z >= 0.0 && ndc.z <= 1.0) {
        return 0.0;
    }
    let e = ndc.x.abs().max(ndc.y.abs());
    let core = 1.0 - 2.0 * (view.softness as Real + 2.0) / view.resolution;
    ((core - e) / (CASCADE_BLEND as Real * core)).clamp(0.0, 1.0)
}

/// Visibility through `count` cascades: `Σ_i w_i ∏_{j<i} (1 − w_j) V_i + ∏_j (1 − w_j)`
/// with `w_i = weight(i)` ([`cascade_weight`]) and `V_i = visibility(i)`, read only where
/// its weight is above 0, in the order and with the operations of the WGSL loop
/// (`directional_cascaded`).
pub fn cascade_blend(count: u32, weight: impl Fn(u32) -> Real, visibility: impl Fn(u32) -> Real) -> Real {
    let (mut sum, mut rest): (Real, Real) = (0.0, 1.0);
    let mut c = 0;
    while c < count && rest > 0.0 {
        let w = weight(c) * rest;
        if w > 0.0 {
            sum += w * visibility(c);
            rest -= w;
        }
        c += 1;
    }
    sum + rest
}

/// The geometric normal `g` turned to face the light direction `l`.
pub fn facing_light(g: Vec3, l: Vec3) -> Vec3 {
    if g.dot(l) < 0.0 { -g } else { g }
}
