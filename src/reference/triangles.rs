//! The fixed-point rasterisation both CPU passes share (the colour pass in [`super::raster`],
//! the shadow maps' depth pass in [`super::depth`]): the vertex transform's output,
//! near/far clipping, vertices snapped to the 1/256-pixel grid, exact integer edge tests
//! with the top-left fill rule, perspective-correct weights, texture footprints, and the
//! alpha-mask coverage rule of the plan (`crate::plan::Coverage`).

use crate::lighting::f64 as lit64;
use crate::scene::{AlphaMode, NamedMaterial};
use glam::{DVec2, DVec3, DVec4, Vec2};

/// Sub-pixel precision of vertex positions: 8 bits, as lavapipe and most GPUs.
pub(super) const SUBPIXEL: f64 = 256.0;
/// Rows per parallel band.
pub(super) const BAND: u32 = 8;

/// One post-transform vertex: clip position and the attributes the fragment stage reads.
#[derive(Clone, Copy, Debug)]
pub(super) struct ClipVertex {
    pub(super) clip: DVec4,
    pub(super) world: DVec3,
    pub(super) normal: DVec3,
    /// Per-vertex radiance (Gouraud shading only).
    pub(super) color: DVec3,
    pub(super) uv: DVec2,
    /// Vertex colour (white without).
    pub(super) tint: DVec4,
}

impl ClipVertex {
    pub(super) fn lerp(a: &Self, b: &Self, t: f64) -> Self {
        Self {
            clip: a.clip.lerp(b.clip, t),
            world: a.world.lerp(b.world, t),
            normal: a.normal.lerp(b.normal, t),
            color: a.color.lerp(b.color, t),
            uv: a.uv.lerp(b.uv, t),
            tint: a.tint.lerp(b.tint, t),
        }
    }
}

/// A triangle in screen space, ready for edge tests.
#[derive(Clone)]
pub(super) struct ScreenTriangle {
    /// Vertices on the fixed-point grid, ordered so edge functions are positive inside.
    pub(super) fixed: [(i64, i64); 3],
    /// Matching `(1/w, z_ndc)` and attributes per vertex.
    pub(super) inv_w: [f64; 3],
    pub(super) depth: [f64; 3],
    pub(super) world: [DVec3; 3],
    pub(super) normal: [DVec3; 3],
    pub(super) color: [DVec3; 3],
    pub(super) uv: [DVec2; 3],
    pub(super) tint: [DVec4; 3],
    /// Unit normal of the triangle's world-space plane (the GPU's `cross(dpdx, dpdy)`), for shadow lookups.
    pub(super) plane: DVec3,
    pub(super) gouraud: bool,
    /// Blended over the frame (no depth write).
    pub(super) blend: bool,
    /// A ray-cast sphere's proxy: fragments intersect the sphere and carry their own depth.
    pub(super) raycast: bool,
    /// Twice the signed area in fixed-point units (> 0).
    pub(super) area: i64,
    /// Counter-clockwise in normalised device coordinates (y up).
    pub(super) front: bool,
    pub(super) object: usize,
    /// Pixel bounds (inclusive).
    pub(super) min: (i64, i64),
    pub(super) max: (i64, i64),
}

impl ScreenTriangle {
    /// The triangle with its vertices moved by `by` fixed-point units (1/`SUBPIXEL` pixel),
    /// as a driver snapping them onto another point of its grid draws it: attributes stay,
    /// coverage and the barycentrics at every sample move; the pixel bounds follow.
    pub(super) fn moved(&self, by: (i64, i64), width: u32, height: u32) -> Self {
        let fixed = self.fixed.map(|p| (p.0 + by.0, p.1 + by.1));
        let s = SUBPIXEL as i64;
        let (xs, ys) = (fixed.map(|p| p.0), fixed.map(|p| p.1));
        let lo = |v: [i64; 3]| v[0].min(v[1]).min(v[2]).div_euclid(s).max(0);
        let hi = |v: [i64; 3], side: u32| v[0].max(v[1]).max(v[2]).div_euclid(s).min(side as i64 - 1);
        Self { fixed, min: (lo(xs), lo(ys)), max: (hi(xs, width), hi(ys, height)), ..self.clone() }
    }
}

/// Clips a triangle against `0 ≤ z ≤ w` (the near and far planes in wgpu's clip space).
pub(super) fn clip_polygon(tri: [ClipVertex; 3]) -> Vec<ClipVertex> {
    let mut poly = tri.to_vec();
    let planes: [fn(&DVec4) -> f64; 2] = [|c| c.z, |c| c.w - c.z];
    for plane in planes {
        let mut out = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let (a, b) = (&poly[i], &poly[(i + 1) % poly.len()]);
            let (da, db) = (plane(&a.clip), plane(&b.clip));
            if da >= 0.0 {
                out.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                out.push(ClipVertex::lerp(a, b, da / (da - db)));
            }
        }
        poly = out;
        if poly.len() < 3 {
            return Vec::new();
        }
    }
    poly
}

pub(super) fn edge(a: (i64, i64), b: (i64, i64), p: (i64, i64)) -> i64 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

/// Top-left rule in y-down screen space for a triangle with positive edge functions inside.
pub(super) fn is_top_left(a: (i64, i64), b: (i64, i64)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    (dy == 0 && dx > 0) || dy < 0
}

/// How an object's triangles are drawn.
#[derive(Clone, Copy)]
pub(super) struct DrawMode {
    pub(super) gouraud: bool,
    pub(super) blend: bool,
    pub(super) cull_back: bool,
    /// Ray-cast sphere proxy: drawn by its back faces.
    pub(super) raycast: bool,
}

pub(super) fn screen_triangle(
    v: [ClipVertex; 3],
    width: u32,
    height: u32,
    object: usize,
    mode: DrawMode,
) -> Option<ScreenTriangle> {
    let ndc = v.map(|c| c.clip.truncate() / c.clip.w);
    let fixed = ndc.map(|p| {
        let x = (p.x + 1.0) * 0.5 * width as f64;
        let y = (1.0 - p.y) * 0.5 * height as f64;
        ((x * SUBPIXEL).round() as i64, (y * SUBPIXEL).round() as i64)
    });
    let area = edge(fixed[0], fixed[1], fixed[2]);
    if area == 0 {
        return None;
    }
    // Positive area in y-down screen space is clockwise on screen, i.e. clockwise in NDC.
    let front = area < 0;
    if (mode.cull_back && !front) || (mode.raycast && front) {
        return None;
    }
    let order = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let pick = |i: usize| order[i];
    let fixed = [fixed[pick(0)], fixed[pick(1)], fixed[pick(2)]];
    let xs = fixed.map(|p| p.0);
    let ys = fixed.map(|p| p.1);
    let s = SUBPIXEL as i64;
    let min = (xs.iter().min()?.div_euclid(s).max(0), ys.iter().min()?.div_euclid(s).max(0));
    let max =
        (xs.iter().max()?.div_euclid(s).min(width as i64 - 1), ys.iter().max()?.div_euclid(s).min(height as i64 - 1));
    Some(ScreenTriangle {
        fixed,
        inv_w: order.map(|i| 1.0 / v[i].clip.w),
        depth: order.map(|i| ndc[i].z),
        world: order.map(|i| v[i].world),
        normal: order.map(|i| v[i].normal),
        color: order.map(|i| v[i].color),
        uv: order.map(|i| v[i].uv),
        tint: order.map(|i| v[i].tint),
        plane: lit64::normalize_or((v[1].world - v[0].world).cross(v[2].world - v[0].world), DVec3::Z),
        gouraud: mode.gouraud,
        blend: mode.blend,
        raycast: mode.raycast,
        area: area.abs(),
        front,
        object,
        min,
        max,
    })
}

/// Perspective-correct weights from screen-space barycentrics.
pub(super) fn perspective_weights(t: &ScreenTriangle, b: [f64; 3]) -> [f64; 3] {
    let q = [b[0] * t.inv_w[0], b[1] * t.inv_w[1], b[2] * t.inv_w[2]];
    let sum = q[0] + q[1] + q[2];
    q.map(|x| x / sum)
}

/// Screen-space barycentrics of the fixed-point point `p` (may be outside the triangle).
pub(super) fn barycentrics(t: &ScreenTriangle, p: (i64, i64)) -> [f64; 3] {
    let [a, b, c] = t.fixed;
    let area = t.area as f64;
    [edge(b, c, p) as f64 / area, edge(c, a, p) as f64 / area, edge(a, b, p) as f64 / area]
}

pub(super) fn covers(t: &ScreenTriangle, p: (i64, i64)) -> bool {
    let [a, b, c] = t.fixed;
    [(b, c), (c, a), (a, b)].iter().all(|&(u, v)| {
        let e = edge(u, v, p);
        e > 0 || (e == 0 && is_top_left(u, v))
    })
}

/// Perspective-correct texture coordinates of `t` at the centre of pixel `(x, y)`
/// (extrapolated outside the triangle, as the GPU's helper lanes are), in `f32`.
pub(super) fn uv_at(t: &ScreenTriangle, x: i64, y: i64) -> Vec2 {
    let s = SUBPIXEL as i64;
    let w = perspective_weights(t, barycentrics(t, (x * s + s / 2, y * s + s / 2)));
    (t.uv[0] * w[0] + t.uv[1] * w[1] + t.uv[2] * w[2]).as_vec2()
}

/// Where pixel `(x, y)` reads textures: the coordinates at its centre and their
/// screen-space derivatives from its 2×2 quad's coarse differences (top-left to
/// top-right and to bottom-left), as the GPU's.
#[derive(Clone, Copy)]
pub(super) struct Footprint {
    pub(super) uv: Vec2,
    pub(super) ddx: Vec2,
    pub(super) ddy: Vec2,
}

impl Footprint {
    pub(super) fn at(t: &ScreenTriangle, x: i64, y: i64) -> Self {
        let (qx, qy) = (x - x.rem_euclid(2), y - y.rem_euclid(2));
        let origin = uv_at(t, qx, qy);
        Self { uv: uv_at(t, x, y), ddx: uv_at(t, qx + 1, qy) - origin, ddy: uv_at(t, qx, qy + 1) - origin }
    }

    /// `map` read here, linear RGBA.
    pub(super) fn sample(&self, map: &crate::texture::TextureMap) -> DVec4 {
        map.texture.sample(&map.sampler, self.uv, self.ddx, self.ddy).as_dvec4()
    }
}

/// A fragment's alpha, opacity × texture alpha × vertex alpha in f32 (the GPU's order), or
/// `None` where the material's alpha mask discards it.
pub(super) fn surface_alpha(named: &NamedMaterial, texture_alpha: f64, vertex_alpha: f64) -> Option<f32> {
    let alpha = (named.opacity as f32 * texture_alpha as f32) * vertex_alpha as f32;
    match named.alpha {
        AlphaMode::Mask { cutoff } if alpha < cutoff as f32 => None,
        _ => Some(alpha),
    }
}

/// Whether a masked caster's surface covers texel `(x, y)` of `t` (barycentrics `b` at its
/// centre), as the shadow pass's fragment stage decides: its alpha reaches the cutoff.
pub(super) fn caster_covers(named: &NamedMaterial, t: &ScreenTriangle, (x, y): (i64, i64), b: [f64; 3]) -> bool {
    let w = perspective_weights(t, b);
    let tint = t.tint[0] * w[0] + t.tint[1] * w[1] + t.tint[2] * w[2];
    let base = named.maps.base_color.as_ref().map_or(DVec4::ONE, |m| Footprint::at(t, x, y).sample(m));
    surface_alpha(named, base.w, tint.w).is_some()
}
