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

/// Visibility of the light at `x` (geometric normal `g`, unit, facing the light) in
/// `view`, reading stored depths with `fetch(column, row)` (clamped to the map):
/// `1 −` the PCF mean of `[z_plane − bias > z_stored]` (occluded taps), in `[0, 1]`;
/// exactly 1 where no tap is occluded and outside the view.
pub fn view_visibility(view: &ShadowView, x: Vec3, g: Vec3, fetch: impl Fn(u32, u32) -> Real) -> Real {
    let w = (view.view_proj * x.extend(1.0)).w;
    // Guards points behind a perspective view or at its eye: no map covers them.
    if !(w > 0.0) {
        return 1.0;
    }
    let p = x + g * (SHADOW_NORMAL_OFFSET as Real * view.texel * w);
    let clip = view.view_proj * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    // Outside the view's frustum: nothing is known to occlude it.
    if !(clip.w > 0.0 && ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && ndc.z >= 0.0 && ndc.z <= 1.0) {
        return 1.0;
    }
    let res = view.resolution;
    let slope = receiver_slope(view.inverse.transpose() * g.extend(-g.dot(p)), res);
    let bias = SHADOW_DEPTH_BIAS as Real + SHADOW_SLOPE_BIAS as Real * (slope.x.abs() + slope.y.abs());
    // Continuous texel coordinates with texel centres at integers.
    let u = (ndc.x * 0.5 + 0.5) * res - 0.5;
    let v = (0.5 - ndc.y * 0.5) * res - 0.5;
    let (u0, v0) = (u.floor(), v.floor());
    let r = view.softness;
    let last = 2 * r + 1;
    let max = res - 1.0;
    let mut occluded: Real = 0.0;
    for j in 0..=last {
        let ty = v0 - r as Real + j as Real;
        let wy = pcf_weight(j, last, v - v0);
        for i in 0..=last {
            let tx = u0 - r as Real + i as Real;
            let z = ndc.z + slope.x * (tx - u) + slope.y * (ty - v);
            let stored = fetch(tx.clamp(0.0, max) as u32, ty.clamp(0.0, max) as u32);
            if !(z - bias <= stored) {
                occluded += pcf_weight(i, last, u - u0) * wy;
            }
        }
    }
    // Summing the occluded weight keeps a fully lit point at exactly 1.
    let taps = (2 * r + 1) as Real;
    (1.0 - occluded / (taps * taps)).max(0.0)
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
