//! The truth for what a conformant rasteriser must draw, by ray casting the very triangles
//! it is given: every mesh enters as data (the documented tessellation, generated here, or
//! a glTF file's arrays), and every pixel is worked out from the definitions:
//!
//! - **Coverage** (Vulkan, "Multisampling"): a sample is covered by the nearest triangle
//!   its ray meets (depth test `Less`), at MSAA 1 the pixel centre, at MSAA 4 the standard
//!   sample locations — the specification's table "Standard sample locations" for
//!   `VK_SAMPLE_COUNT_4_BIT`: (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)
//!   from the pixel's upper-left corner (the Vulkan specification, "Rasterization" › "Multisampling"; used where
//!   `standardSampleLocations` is true) — resolved as the mean of the samples.
//! - **Fragments**: without per-sample inputs a fragment shader runs once per pixel and
//!   triangle with its inputs interpolated at the pixel centre (extrapolated where the
//!   centre lies outside the triangle); a ray's barycentrics on the triangle in world space
//!   are exactly the perspective-correct ones. Masked fragments below the cutoff are
//!   discarded whole; blended ones are composited `c = α c_src + (1 − α) c_dst` in draw
//!   order (opaque first, then blended objects farthest first by their bounds' centre,
//!   each in triangle order, without depth writes), as README's "Scene format" says.
//! - **Shading** (README, "The shading model" and `Shading`'s documentation): flat — per
//!   pixel, at the pixel's point on the facet, with the triangle's plane normal; Gouraud —
//!   the model at each vertex (normal turned to the viewer there) and the colours
//!   interpolated; per-pixel Phong — the interpolated normal, normalised; back faces
//!   lit with the normal reversed; vertex colours multiply R_d and R_a (per vertex under
//!   Gouraud), their alpha the opacity; the base texture multiplies R_d and R_a (under
//!   Gouraud the interpolated colour), the emissive texture E; hard shadows by shadow rays
//!   against the meshes that cast (all but blended objects; a ray-cast sphere by its mesh).
//! - **Textures** (Vulkan, "Image Operations"): sRGB decoded before filtering, texel
//!   centres at half-integers, wrap modes, bilinear weights, `λ = log₂ ρ_max` from the
//!   screen derivatives of the coordinates, nearest or linear between levels.
//!
//! Alongside each pixel's value it gives how far a conformant driver may move it
//! ([`Raster::judge`]: the vertex snapping `common::SNAP_PX`, what coverage may do within
//! it, the texture lookups' allowed interval, one step).
#![allow(dead_code)]

use super::scene::{Affine, mul, transform_uv};
use super::scene::{Alpha, Filter, Light, Map, MeshData, Rows, Sampler, Scene, Shading, ShadowMap, Shape, Wrap};
use glam::{DVec2, DVec3, DVec4};
use std::sync::Arc;

/// Vulkan's standard 4× sample locations (the specification's table; see the module text).
pub const MSAA4: [(f64, f64); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];

/// The largest finite f16, the radiance the product clamps to (README: values stored in a
/// float target; `MAX_RADIANCE`).
const MAX_RADIANCE: f64 = 65504.0;

// ---------------------------------------------------------------------------------------
// Tessellation as data (src/geometry/shapes.rs's documented layout, written out here).

/// A `(rows + 1) × (cols + 1)` vertex grid, texture coordinates `(j / cols, i / rows)`, two
/// triangles a cell `(i,j) (i+1,j) (i+1,j+1)` and `(i,j) (i+1,j+1) (i,j+1)`, each wound
/// counter-clockwise about its vertices' mean normal, zero-area ones (at a pole) skipped.
fn grid(rows: u32, cols: u32, surface: impl Fn(u32, u32) -> (DVec3, DVec3)) -> MeshData {
    let mut m = MeshData { uvs: vec![vec![]], ..Default::default() };
    for i in 0..=rows {
        for j in 0..=cols {
            let (p, n) = surface(i, j);
            m.positions.push(p.as_vec3().to_array());
            m.normals.push(n.as_vec3().to_array());
            m.uvs[0].push([j as f32 / cols as f32, i as f32 / rows as f32]);
        }
    }
    let at = |i: u32, j: u32| i * (cols + 1) + j;
    for i in 0..rows {
        for j in 0..cols {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            push_triangle(&mut m, [a, b, c]);
            push_triangle(&mut m, [a, c, d]);
        }
    }
    m
}

/// Appends a triangle wound counter-clockwise about its vertices' mean normal.
fn push_triangle(m: &mut MeshData, t: [u32; 3]) {
    let p = t.map(|i| DVec3::from_array(m.positions[i as usize].map(|v| v as f64)));
    let face = (p[1] - p[0]).cross(p[2] - p[0]);
    if face == DVec3::ZERO {
        return;
    }
    let mean: DVec3 = t.iter().map(|&i| DVec3::from_array(m.normals[i as usize].map(|v| v as f64))).sum();
    m.triangles.push(if face.dot(mean) >= 0.0 { t } else { [t[0], t[2], t[1]] });
}

/// The square `centre ± h u ± h v` with normal `n`, texture coordinates (0, 0) at `−u −v`
/// to (1, 1) at `+u +v`, triangles (a, b, c) and (a, c, d) from the corner (−1, −1) round.
fn quad(m: &mut MeshData, centre: DVec3, u: DVec3, v: DVec3, n: DVec3, h: f64) {
    let base = m.positions.len() as u32;
    for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        m.positions.push((centre + (u * su + v * sv) * h).as_vec3().to_array());
        m.normals.push(n.as_vec3().to_array());
        m.uvs[0].push([((su + 1.0) / 2.0) as f32, ((sv + 1.0) / 2.0) as f32]);
    }
    push_triangle(m, [base, base + 1, base + 2]);
    push_triangle(m, [base, base + 2, base + 3]);
}

/// A shape's mesh: sphere `p = r (sin θ sin φ, cos θ, sin θ cos φ)`, θ = π i / rings (the
/// poles exact), φ = 2π j / segments; torus `p = R (sin φ, 0, cos φ) + r d`,
/// `d = (sin φ cos θ, sin θ, cos φ cos θ)`, θ = 2π i / rings, φ = 2π j / segments; plane:
/// one square in XZ; cube: for each axis a of X, Y, Z the faces ±a with `u = a.yzx`,
/// `v = a.zxy`.
pub fn mesh_of(shape: &Shape) -> Arc<MeshData> {
    use std::f64::consts::{PI, TAU};
    Arc::new(match *shape {
        Shape::Sphere { radius, segments, rings } => grid(rings, segments, |i, j| {
            let (st, ct) = match i {
                0 => (0.0, 1.0),
                _ if i == rings => (0.0, -1.0),
                _ => (PI * i as f64 / rings as f64).sin_cos(),
            };
            let (sp, cp) = (TAU * j as f64 / segments as f64).sin_cos();
            let n = DVec3::new(st * sp, ct, st * cp);
            (n * radius, n)
        }),
        Shape::Torus { major, minor, segments, rings } => grid(rings, segments, |i, j| {
            let (st, ct) = (TAU * i as f64 / rings as f64).sin_cos();
            let (sp, cp) = (TAU * j as f64 / segments as f64).sin_cos();
            let d = DVec3::new(sp * ct, st, cp * ct);
            (DVec3::new(sp, 0.0, cp) * major + d * minor, d)
        }),
        Shape::Plane { size } => {
            let mut m = MeshData { uvs: vec![vec![]], ..Default::default() };
            quad(&mut m, DVec3::ZERO, DVec3::X, DVec3::Z, DVec3::Y, (size as f32 / 2.0) as f64);
            m
        }
        Shape::Cube { size } => {
            let h = (size as f32 / 2.0) as f64;
            let mut m = MeshData { uvs: vec![vec![]], ..Default::default() };
            for a in [DVec3::X, DVec3::Y, DVec3::Z] {
                let (u, v) = (DVec3::new(a.y, a.z, a.x), DVec3::new(a.z, a.x, a.y));
                for n in [a, -a] {
                    quad(&mut m, n * h, u, v, n, h);
                }
            }
            m
        }
        Shape::Mesh(ref m) => return m.clone(),
    })
}

// ---------------------------------------------------------------------------------------
// Triangles and a bounding volume hierarchy over them.

fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// A world-space triangle.
#[derive(Clone, Copy, Debug)]
struct Tri {
    obj: u32,
    /// Its place in the object's index order (the order a draw rasterises it in).
    index: u32,
    v: [u32; 3],
    p0: DVec3,
    e1: DVec3,
    e2: DVec3,
    /// Unit normal of the side that is the front (the object's outside; README: a
    /// mirroring transform flips winding so that front faces stay the outward ones).
    front: DVec3,
}

/// `o + t d` against the triangle's plane: `(t, b1, b2)`, the barycentrics of the point
/// (inside the triangle or not); Möller–Trumbore.
fn plane_hit(tri: &Tri, o: DVec3, d: DVec3) -> Option<(f64, f64, f64)> {
    let pv = d.cross(tri.e2);
    let det = tri.e1.dot(pv);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - tri.p0;
    let u = tv.dot(pv) * inv;
    let qv = tv.cross(tri.e1);
    let v = d.dot(qv) * inv;
    Some((tri.e2.dot(qv) * inv, u, v))
}

/// A hit inside the triangle (edges included, so a ray along a shared edge meets both).
fn tri_hit(tri: &Tri, o: DVec3, d: DVec3) -> Option<f64> {
    const EPS: f64 = 1e-10;
    let (t, u, v) = plane_hit(tri, o, d)?;
    (u >= -EPS && v >= -EPS && u + v <= 1.0 + EPS).then_some(t)
}

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first index into `order`; inner: the left child (the right is next to it).
    first: u32,
    /// Triangles in a leaf, 0 for an inner node.
    count: u32,
}

/// A BVH over some of the triangles (median splits, leaves of up to 4).
#[derive(Default)]
struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

impl Bvh {
    fn new(tris: &[Tri], ids: Vec<u32>) -> Bvh {
        let mut bvh = Bvh { nodes: vec![], order: ids };
        if !bvh.order.is_empty() {
            let n = bvh.order.len();
            bvh.nodes.push(Node { lo: DVec3::ZERO, hi: DVec3::ZERO, first: 0, count: 0 });
            bvh.build(tris, 0, 0, n);
        }
        bvh
    }

    fn build(&mut self, tris: &[Tri], node: usize, start: usize, end: usize) {
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        let (mut clo, mut chi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for &i in &self.order[start..end] {
            let t = &tris[i as usize];
            for p in [t.p0, t.p0 + t.e1, t.p0 + t.e2] {
                lo = lo.min(p);
                hi = hi.max(p);
            }
            let c = t.p0 + (t.e1 + t.e2) / 3.0;
            clo = clo.min(c);
            chi = chi.max(c);
        }
        let pad = (hi - lo).max_element() * 1e-9 + 1e-12;
        self.nodes[node].lo = lo - DVec3::splat(pad);
        self.nodes[node].hi = hi + DVec3::splat(pad);
        if end - start <= 4 {
            self.nodes[node].first = start as u32;
            self.nodes[node].count = (end - start) as u32;
            return;
        }
        let ext = chi - clo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let key = |i: &u32| {
            let t = &tris[*i as usize];
            (t.p0 + (t.e1 + t.e2) / 3.0)[axis]
        };
        let mid = (start + end) / 2;
        self.order[start..end].select_nth_unstable_by(mid - start, |a, b| key(a).total_cmp(&key(b)));
        let left = self.nodes.len();
        self.nodes.push(Node { lo, hi, first: 0, count: 0 });
        self.nodes.push(Node { lo, hi, first: 0, count: 0 });
        self.nodes[node].first = left as u32;
        self.build(tris, left, start, mid);
        self.build(tris, left + 1, mid, end);
    }

    /// Visits the triangles whose boxes the ray meets within `(0, t_max())`, nearest boxes
    /// first; `visit` returns the new `t_max` (or a negative number to stop).
    fn walk(&self, o: DVec3, d: DVec3, mut t_max: f64, mut visit: impl FnMut(u32) -> f64) {
        if self.nodes.is_empty() {
            return;
        }
        let inv = DVec3::ONE / d;
        let enter = |n: &Node, t_max: f64| {
            let (a, b) = ((n.lo - o) * inv, (n.hi - o) * inv);
            let near = a.min(b).max_element().max(0.0);
            let far = a.max(b).min_element().min(t_max);
            (near <= far).then_some(near)
        };
        let mut stack = [0u32; 128];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let i = stack[top];
            let n = &self.nodes[i as usize];
            if enter(n, t_max).is_none() {
                continue;
            }
            if n.count > 0 {
                for &t in &self.order[n.first as usize..(n.first + n.count) as usize] {
                    t_max = visit(t);
                    if t_max < 0.0 {
                        return;
                    }
                }
            } else {
                let (l, r) = (n.first, n.first + 1);
                let (dl, dr) = (enter(&self.nodes[l as usize], t_max), enter(&self.nodes[r as usize], t_max));
                let mut push = |k: u32| {
                    stack[top] = k;
                    top += 1;
                };
                match (dl, dr) {
                    (Some(a), Some(b)) if a <= b => {
                        push(r);
                        push(l);
                    }
                    (Some(_), Some(_)) => {
                        push(l);
                        push(r);
                    }
                    (Some(_), None) => push(l),
                    (None, Some(_)) => push(r),
                    (None, None) => {}
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Lights.

/// A light ready to evaluate.
#[derive(Clone, Copy, Debug)]
enum Lamp {
    Point {
        position: DVec3,
        radiance: DVec3,
        range: Option<f64>,
        shadows: Option<ShadowMap>,
    },
    Spot {
        position: DVec3,
        axis: DVec3,
        cos_out: f64,
        cos_in: Option<f64>,
        e: f64,
        radiance: DVec3,
        range: Option<f64>,
        shadows: Option<ShadowMap>,
    },
    Directional {
        to_light: DVec3,
        radiance: DVec3,
        shadows: Option<ShadowMap>,
    },
}

/// Smooth range window `clamp(1 − (d/range)⁴, 0, 1)²` (README, "Only the effects a scene
/// calls for"); 1 without a range.
fn window(d: f64, range: Option<f64>) -> f64 {
    range.map_or(1.0, |r| (1.0 - (d / r).powi(4)).clamp(0.0, 1.0).powi(2))
}

impl Lamp {
    /// `(l, att · L, distance to the light, casts shadows)` at `x` (README's light table).
    fn incident(&self, x: DVec3) -> (DVec3, DVec3, f64, bool) {
        match *self {
            Lamp::Point { position, radiance, range, shadows } => {
                let d = position.distance(x);
                ((position - x) / d, radiance * (window(d, range) / (d * d).max(1e-12)), d, shadows.is_some())
            }
            Lamp::Spot { position, axis, cos_out, cos_in, e, radiance, range, shadows } => {
                let d = position.distance(x);
                let l = (position - x) / d;
                let cos_phi = -l.dot(axis);
                let edge = match cos_in {
                    Some(ci) if ci > cos_out => ((cos_phi - cos_out) / (ci - cos_out)).clamp(0.0, 1.0).powi(2),
                    _ => 1.0,
                };
                let cone = if cos_phi >= cos_out { cos_phi.max(0.0).powf(e) * edge } else { 0.0 };
                (l, radiance * (cone * window(d, range) / (d * d).max(1e-12)), d, shadows.is_some())
            }
            Lamp::Directional { to_light, radiance, shadows } => (to_light, radiance, f64::INFINITY, shadows.is_some()),
        }
    }

    /// The world size of a texel of its shadow map near `x` (README, "Shadows": a
    /// directional light's map spans the scene's bounding sphere — at most `scene_radius`
    /// here; a spot's is a perspective view with the cone's field of view, a texel growing
    /// as 1/cos² off its axis; a point light's, and a spot's wider than 60°, a cube of 90°
    /// faces, whose texel density varies by 3√3), and its PCF radius; `None` without shadows.
    fn texel(&self, x: DVec3, scene_radius: f64) -> Option<(f64, u32)> {
        let cube = |d: f64, m: ShadowMap| (2.0 * d * 3.0 * 3f64.sqrt() / m.resolution as f64, m.softness);
        match *self {
            Lamp::Directional { shadows: Some(m), .. } => Some((2.0 * scene_radius / m.resolution as f64, m.softness)),
            Lamp::Spot { position, cos_out, shadows: Some(m), .. } => {
                let d = position.distance(x);
                if cos_out.acos().to_degrees() > 60.0 {
                    Some(cube(d, m))
                } else {
                    let tan = cos_out.acos().tan();
                    Some((2.0 * tan * d / (m.resolution as f64 * cos_out * cos_out), m.softness))
                }
            }
            Lamp::Point { position, shadows: Some(m), .. } => Some(cube(position.distance(x), m)),
            _ => None,
        }
    }

    /// Position and range of a light that reaches only so far.
    fn reach(&self) -> Option<(DVec3, f64)> {
        match *self {
            Lamp::Point { position, range: Some(r), .. } | Lamp::Spot { position, range: Some(r), .. } => {
                Some((position, r))
            }
            _ => None,
        }
    }
}

/// Lights with a range in a uniform grid of cells one range wide, so a point is lit by the
/// lights of its 27 neighbouring cells (past its range a light gives exactly 0); the rest
/// in one list.
struct Lamps {
    all: Vec<Lamp>,
    everywhere: Vec<u32>,
    cell: f64,
    grid: std::collections::HashMap<(i64, i64, i64), Vec<u32>>,
}

impl Lamps {
    fn new(all: Vec<Lamp>) -> Lamps {
        let cell = all.iter().filter_map(|l| l.reach()).map(|(_, r)| r).fold(0.0, f64::max);
        let mut lamps = Lamps { all, everywhere: vec![], cell, grid: Default::default() };
        for (i, l) in lamps.all.iter().enumerate() {
            match l.reach() {
                Some((p, _)) => lamps.grid.entry(lamps.key(p)).or_default().push(i as u32),
                None => lamps.everywhere.push(i as u32),
            }
        }
        lamps
    }

    fn key(&self, p: DVec3) -> (i64, i64, i64) {
        let c = (p / self.cell).floor();
        (c.x as i64, c.y as i64, c.z as i64)
    }

    /// Calls `f` with every light that may reach `x`, in a fixed order.
    fn near(&self, x: DVec3, mut f: impl FnMut(u32)) {
        self.everywhere.iter().for_each(|&i| f(i));
        if !self.grid.is_empty() {
            let (i, j, k) = self.key(x);
            for di in -1..=1 {
                for dj in -1..=1 {
                    for dk in -1..=1 {
                        if let Some(v) = self.grid.get(&(i + di, j + dj, k + dk)) {
                            v.iter().for_each(|&i| f(i));
                        }
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Textures.

/// Texel index `i` wrapped into `0..n` (Vulkan's wrapping operation).
fn wrap(i: i64, n: u32, mode: Wrap) -> u32 {
    let n = n as i64;
    (match mode {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Mirror => {
            let t = i.rem_euclid(2 * n);
            if t >= n { 2 * n - 1 - t } else { t }
        }
        Wrap::Clamp => i.clamp(0, n - 1),
    }) as u32
}

/// One level read with one filter at texel-space `(x, y)` (`u · width`, `v · height`):
/// nearest `⌊x⌋`; linear the four texels round `(x − ½, y − ½)` with weights the fractions.
fn filter(l: &super::scene::Level, f: Filter, s: &Sampler, x: f64, y: f64) -> DVec4 {
    let at = |i: i64, j: i64| l.linear(wrap(i, l.width, s.wrap[0]), wrap(j, l.height, s.wrap[1]));
    match f {
        Filter::Nearest => at(x.floor() as i64, y.floor() as i64),
        Filter::Linear => {
            let (x, y) = (x - 0.5, y - 0.5);
            let (i, j) = (x.floor(), y.floor());
            let (a, b) = (x - i, y - j);
            let (i, j) = (i as i64, j as i64);
            let top = at(i, j) * (1.0 - a) + at(i + 1, j) * a;
            let bottom = at(i, j + 1) * (1.0 - a) + at(i + 1, j + 1) * a;
            top * (1.0 - b) + bottom * b
        }
    }
}

/// A sub-texel precision of 4 bits (`subTexelPrecisionBits` ≥ 4): the filter weights are
/// those of a position up to 1/16 texel away in each axis.
pub const SUBTEXEL: f64 = 1.0 / 16.0;
/// The LOD computed to `mipmapPrecisionBits` ≥ 4 bits: λ may be 1/16 off.
pub const LOD_PRECISION: f64 = 1.0 / 16.0;

/// The interval a level's filtered value takes over the sub-texel box round `(u, v)`: the
/// filter is bilinear (or constant) between texel centres, so its extremes lie at the box's
/// corners and where texel-centre lines cross it.
fn filter_range(l: &super::scene::Level, f: Filter, s: &Sampler, uv: DVec2) -> (DVec4, DVec4) {
    let axis = |c: f64| {
        let mut v = vec![c - SUBTEXEL, c + SUBTEXEL];
        let centre = (c - SUBTEXEL - 0.5).ceil() + 0.5;
        if f == Filter::Linear && centre < c + SUBTEXEL {
            v.push(centre);
        }
        v
    };
    let (xs, ys) = (axis(uv.x * l.width as f64), axis(uv.y * l.height as f64));
    let (mut lo, mut hi) = (DVec4::INFINITY, DVec4::NEG_INFINITY);
    for &x in &xs {
        for &y in &ys {
            let c = filter(l, f, s, x, y);
            lo = lo.min(c);
            hi = hi.max(c);
        }
    }
    (lo, hi)
}

/// The level of detail a lookup may use: the ideal λ and the interval the specification
/// allows (see [`Raster::lod`]).
#[derive(Clone, Copy, Debug)]
struct Lod {
    ideal: f64,
    lo: f64,
    hi: f64,
}

/// Vulkan's image-level selection for the nearest mip mode at `d`: `⌈d + ½⌉ − 1`.
fn nearest_level(d: f64) -> usize {
    ((d + 0.5).ceil() - 1.0).max(0.0) as usize
}

/// The texture's value at `uv`: the ideal lookup at λ, and (with `range`) the interval
/// over every λ in `[lo, hi]` and the sub-texel box at each level read.
fn sample(map: &Map, uv: DVec2, lod: Lod, range: bool) -> [DVec4; 3] {
    let levels = &map.image.levels;
    let q = (levels.len() - 1) as f64;
    let s = &map.sampler;
    let at = |k: usize, f: Filter| {
        let l = &levels[k];
        filter(l, f, s, uv.x * l.width as f64, uv.y * l.height as f64)
    };
    let ideal = {
        let lambda = lod.ideal;
        if !(lambda > 0.0) {
            at(0, s.mag)
        } else {
            let d = lambda.min(q);
            match s.mip {
                None => at(0, s.min),
                Some(Filter::Nearest) => at(nearest_level(d), s.min),
                Some(Filter::Linear) => {
                    let k = d.floor();
                    let a = at(k as usize, s.min);
                    if k >= q { a } else { a * (1.0 - (d - k)) + at(k as usize + 1, s.min) * (d - k) }
                }
            }
        }
    };
    if !range {
        return [ideal, ideal, ideal];
    }
    let span = |k: usize, f: Filter| filter_range(&levels[k], f, s, uv);
    let (mut lo, mut hi) = (ideal, ideal);
    let mut add = |(a, b): (DVec4, DVec4)| {
        lo = lo.min(a);
        hi = hi.max(b);
    };
    // Magnified: level 0 with the magnification filter, wherever λ may be ≤ 0.
    if lod.lo <= 0.0 {
        add(span(0, s.mag));
    }
    if lod.hi > 0.0 {
        let (a, b) = (lod.lo.max(0.0).min(q), lod.hi.min(q));
        match s.mip {
            None => add(span(0, s.min)),
            Some(Filter::Nearest) => {
                // Every level a d in [a, b] rounds to, either way the specification allows.
                let (first, last) = ((a - 0.5).ceil().max(0.0) as usize, ((b + 0.5).floor().min(q)) as usize);
                for k in first..=last {
                    add(span(k, s.min));
                }
            }
            Some(Filter::Linear) => {
                // Linear in δ between integer levels: the extremes at a, b and the integers
                // between.
                let mut ds = vec![a, b];
                ds.extend((a.ceil() as usize..=b.floor() as usize).map(|k| k as f64));
                for d in ds {
                    let k = d.floor().min(q);
                    let (a0, b0) = span(k as usize, s.min);
                    if k >= q || d == k {
                        add((a0, b0));
                    } else {
                        let (a1, b1) = span(k as usize + 1, s.min);
                        let w = d - k;
                        add((a0 * (1.0 - w) + a1 * w, b0 * (1.0 - w) + b1 * w));
                    }
                }
            }
        }
    }
    [ideal, lo, hi]
}

// ---------------------------------------------------------------------------------------
// The scene prepared.

/// A material as the fragment sees it.
#[derive(Clone, Copy, Debug)]
struct Surface {
    ambient: DVec3,
    diffuse: DVec3,
    specular: DVec3,
    shininess: f64,
    emissive: DVec3,
}

struct Obj {
    material: usize,
    shading: Shading,
    alpha: Alpha,
    cull_back: bool,
    mesh: Arc<MeshData>,
    world: Vec<DVec3>,
    /// The normal matrix times each vertex normal (what the vertex stage passes on).
    normals: Vec<DVec3>,
    nm: Rows,
    /// Gouraud: each vertex's colour and the lights its shadow rays found blocked.
    gouraud: Vec<(DVec3, u64)>,
    /// Draw position: opaque and masked objects in scene order, then blended ones.
    rank: usize,
    /// Ray-cast spheres: the placement, its inverse's linear part, the radius.
    sphere: Option<(Affine, Rows, f64)>,
    textured: bool,
}

/// What one fragment (a triangle at a pixel) gives: colour and alpha for the ideal lookup
/// and for the texture interval's low and high ends, the lights found blocked, and whether
/// its vertices disagree about them (Gouraud).
#[derive(Clone, Copy, Debug)]
struct Frag {
    rgb: [DVec3; 3],
    alpha: [f64; 3],
    shadowed: u64,
    mixed: bool,
    textured: bool,
    /// View depth of the fragment (ray-cast spheres write their own).
    depth: f64,
}

/// A pixel's value, the ideal one and the texture interval's two ends.
#[derive(Clone, Copy, Debug)]
pub struct Pixel {
    pub rgb: [DVec3; 3],
    pub hit: bool,
    /// The shadowed-light masks of the fragments that cover it, combined.
    pub shadow_key: u64,
    /// A Gouraud fragment whose vertices disagree about a shadow.
    pub mixed: bool,
    /// A masked fragment whose alpha the texture's allowed interval puts on both sides of
    /// the cutoff (the driver may keep or discard it).
    pub ambiguous: bool,
    pub textured: bool,
    /// The object of the nearest opaque fragment (the last sample's that has one).
    pub object: Option<u32>,
    /// Where the nearest opaque fragment's sample lies in the world (the last sample's).
    pub point: Option<DVec3>,
    /// Per channel, how far (linear, averaged over the samples) the pixel may move when a
    /// sample is covered by another fragment that the snapping may bring over it.
    pub coverage: DVec3,
}

/// What one sample saw: the opaque triangle kept, the blended ones in draw order (rank,
/// index, id), and whether any is masked (its discard may change when the sample moves).
#[derive(Clone, Debug)]
pub struct Seen {
    best: Option<u32>,
    layers: Vec<(usize, u32, u32)>,
    masked: bool,
}

/// The raster truth of one scene.
pub struct Raster {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half: f64,
    near: f64,
    far: f64,
    pub width: u32,
    pub height: u32,
    samples: Vec<DVec2>,
    background: DVec3,
    blinn: bool,
    ambient: DVec3,
    lamps: Lamps,
    pub shadows: bool,
    /// Half the diagonal of the world box round every vertex.
    radius: f64,
    materials: Vec<super::scene::Material>,
    objects: Vec<Obj>,
    tris: Vec<Tri>,
    visible: Bvh,
    blended: Bvh,
    casters: Bvh,
}

impl Raster {
    /// Prepares `scene`, or says what it holds that the truth does not model.
    pub fn new(scene: &Scene) -> Result<Raster, String> {
        if scene.light_error != 0.0 || scene.max_error != 0.0 {
            return Err("a light-error or error budget changes what is drawn".into());
        }
        if scene.msaa != 1 && scene.msaa != 4 {
            return Err(format!("MSAA {}", scene.msaa));
        }
        let cam = &scene.camera;
        let forward = (cam.target - cam.eye).normalize();
        let right = forward.cross(cam.up).normalize();
        let mut ambient = DVec3::ZERO;
        let mut lamps = vec![];
        for l in &scene.lights {
            lamps.push(match *l {
                Light::Ambient { radiance } => {
                    ambient += radiance;
                    continue;
                }
                Light::Point { position, radiance, range, shadows } => {
                    Lamp::Point { position, radiance, range, shadows }
                }
                Light::Spot { position, direction, cutoff_deg, inner_deg, exponent, radiance, range, shadows } => {
                    Lamp::Spot {
                        position,
                        axis: direction.normalize(),
                        cos_out: cutoff_deg.to_radians().cos(),
                        cos_in: inner_deg.map(|d| d.to_radians().cos()),
                        e: exponent,
                        radiance,
                        range,
                        shadows,
                    }
                }
                Light::Directional { direction, radiance, shadows } => {
                    Lamp::Directional { to_light: -direction.normalize(), radiance, shadows }
                }
                Light::Rect { .. } | Light::Disc { .. } | Light::Sphere { .. } | Light::SpotSphere { .. } => {
                    return Err("area lights (the analytic truth models them)".into());
                }
            });
        }
        let shadows = lamps.iter().any(|l| l.incident(DVec3::ZERO).3);
        let mut r = Raster {
            eye: cam.eye,
            forward,
            right,
            up: right.cross(forward),
            tan_half: (cam.fov_y_deg / 2.0).to_radians().tan(),
            near: cam.near,
            far: cam.far,
            width: scene.width,
            height: scene.height,
            samples: if scene.msaa == 4 {
                MSAA4.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
            } else {
                vec![DVec2::splat(0.5)]
            },
            background: scene.background,
            blinn: scene.blinn,
            ambient,
            lamps: Lamps::new(lamps),
            shadows,
            radius: {
                let points = scene.world_points();
                let lo = points.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
                let hi = points.iter().fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
                (hi - lo).length() / 2.0
            },
            materials: scene.materials.clone(),
            objects: vec![],
            tris: vec![],
            visible: Bvh::default(),
            blended: Bvh::default(),
            casters: Bvh::default(),
        };
        // Draw order: blended objects after the rest, farthest first by their world bounds'
        // centre (ties in scene order).
        let mut blended: Vec<(f64, usize)> = vec![];
        for (i, o) in scene.objects.iter().enumerate() {
            let m = &scene.materials[o.material];
            let raycast = o.shading == Shading::Raycast;
            if raycast && !matches!(o.shape, Shape::Sphere { .. }) {
                return Err("ray-cast shading of a shape other than a sphere".into());
            }
            if raycast && m.alpha != Alpha::Opaque {
                return Err("a ray-cast sphere that is not opaque".into());
            }
            let mesh = mesh_of(&o.shape);
            let world: Vec<DVec3> = mesh.positions.iter().map(|p| o.place.point(v3(*p))).collect();
            let nm = o.place.normal_matrix();
            let normals = mesh.normals.iter().map(|n| mul(&nm, v3(*n))).collect();
            if m.alpha == Alpha::Blend {
                let (lo, hi) =
                    world.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
                blended.push((((lo + hi) * 0.5).distance_squared(cam.eye), i));
            }
            let sphere = match o.shape {
                Shape::Sphere { radius, .. } if raycast => {
                    let inv = std::array::from_fn(|a| std::array::from_fn(|b| nm[b][a]));
                    Some((o.place, inv, radius))
                }
                _ => None,
            };
            r.objects.push(Obj {
                material: o.material,
                shading: o.shading,
                alpha: m.alpha,
                cull_back: !m.double_sided,
                mesh,
                world,
                normals,
                nm,
                gouraud: vec![],
                rank: i,
                sphere,
                textured: m.base.is_some() || m.emissive_map.is_some(),
            });
        }
        blended.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for (k, (_, i)) in blended.iter().enumerate() {
            r.objects[*i].rank = scene.objects.len() + k;
        }
        let (mut visible, mut blend, mut casters) = (vec![], vec![], vec![]);
        for (oi, o) in r.objects.iter().enumerate() {
            let sign = if scene.objects[oi].place.det() < 0.0 { -1.0 } else { 1.0 };
            for (k, t) in o.mesh.triangles.iter().enumerate() {
                let p = t.map(|i| o.world[i as usize]);
                let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
                let front = e1.cross(e2) * sign;
                if front == DVec3::ZERO {
                    continue;
                }
                let id = r.tris.len() as u32;
                r.tris.push(Tri { obj: oi as u32, index: k as u32, v: *t, p0: p[0], e1, e2, front: front.normalize() });
                match o.alpha {
                    Alpha::Blend => blend.push(id),
                    _ if o.sphere.is_some() => casters.push(id),
                    _ => {
                        visible.push(id);
                        casters.push(id);
                    }
                }
            }
        }
        r.visible = Bvh::new(&r.tris, visible);
        r.blended = Bvh::new(&r.tris, blend);
        r.casters = Bvh::new(&r.tris, casters);
        // Gouraud: the model at every vertex, with the normal turned to the viewer there.
        for oi in 0..r.objects.len() {
            if r.objects[oi].shading != Shading::Gouraud {
                continue;
            }
            let o = &r.objects[oi];
            let m = &r.materials[o.material];
            let colours = (0..o.world.len())
                .map(|i| {
                    let x = o.world[i];
                    let v = (r.eye - x).normalize();
                    let mut n = o.normals[i].try_normalize().unwrap_or(v);
                    if n.dot(v) < 0.0 {
                        n = -n;
                    }
                    let tint = o.mesh.colors.get(i).map_or(DVec3::ONE, |c| v3([c[0], c[1], c[2]]));
                    let s = Surface {
                        ambient: m.ambient * tint,
                        diffuse: m.diffuse * tint,
                        specular: m.specular,
                        shininess: m.shininess,
                        // A textured Gouraud surface adds its emission per fragment.
                        emissive: if o.textured { DVec3::ZERO } else { m.emissive },
                    };
                    r.shade(&s, x, n, v, n, u32::MAX)
                })
                .collect();
            r.objects[oi].gouraud = colours;
        }
        Ok(r)
    }

    /// The unit camera ray through the image point `(px, py)` (pixels, row 0 at the top).
    pub fn ray(&self, px: f64, py: f64) -> DVec3 {
        let aspect = self.width as f64 / self.height as f64;
        let x = (2.0 * px / self.width as f64 - 1.0) * self.tan_half * aspect;
        let y = (1.0 - 2.0 * py / self.height as f64) * self.tan_half;
        (self.forward + self.right * x + self.up * y).normalize()
    }

    /// `I = E + R_a L_a + Σ att L (R_d max(n·l, 0) + [n·l > 0] R_s lobe)` with hard
    /// shadows; also the lights found blocked.
    fn shade(&self, m: &Surface, x: DVec3, n: DVec3, v: DVec3, g: DVec3, skip: u32) -> (DVec3, u64) {
        let mut near = false;
        let (rgb, mask) = self.shade_near(m, x, n, v, g, skip, &mut near);
        // An unresolvable occluder marks the result like a shadow's edge (bit 63).
        (rgb, if near { mask | 1 << 63 } else { mask })
    }

    #[allow(clippy::too_many_arguments)]
    fn shade_near(
        &self,
        m: &Surface,
        x: DVec3,
        n: DVec3,
        v: DVec3,
        g: DVec3,
        skip: u32,
        near: &mut bool,
    ) -> (DVec3, u64) {
        let mut rgb = m.emissive + m.ambient * self.ambient;
        let mut blocked = 0u64;
        self.lamps.near(x, |i| {
            let (l, radiance, reach, shadows) = self.lamps.all[i as usize].incident(x);
            let n_dot_l = n.dot(l);
            if radiance == DVec3::ZERO {
                return;
            }
            if n_dot_l <= 0.0 {
                // Where a shadowing light stops reaching the surface (its terminator) counts
                // as a shadow's edge too: the shadow map's filter blurs both alike.
                if shadows {
                    blocked |= 1 << i.min(63);
                }
                return;
            }
            if shadows && let Some(t) = self.blocked(x, g, l, reach, skip) {
                blocked |= 1 << i.min(63);
                // An occluder closer than the lookup's footprint (PCF radius, the one-texel
                // normal offset and the bias) is one a shadow map cannot resolve.
                if let Some((texel, r)) = self.lamps.all[i as usize].texel(x, self.radius) {
                    *near |= t < (r as f64 + 3.0) * texel;
                }
                return;
            }
            let lobe = if m.specular == DVec3::ZERO {
                0.0
            } else if self.blinn {
                n.dot((l + v).normalize()).max(0.0).powf(m.shininess)
            } else {
                v.dot(n * (2.0 * n_dot_l) - l).max(0.0).powf(m.shininess)
            };
            rgb += radiance * (m.diffuse * n_dot_l + m.specular * lobe);
        });
        (rgb.clamp(DVec3::ZERO, DVec3::splat(MAX_RADIANCE)), blocked)
    }

    /// The distance to a caster between `x` and the light `reach` away along `l`, if any.
    fn blocked(&self, x: DVec3, g: DVec3, l: DVec3, reach: f64, skip: u32) -> Option<f64> {
        let eps = 1e-7 * (1.0 + x.abs().max_element());
        let side = if g.dot(l) >= 0.0 { g } else { -g };
        let o = x + side * eps;
        let t_max = if reach.is_finite() { reach - 2.0 * eps } else { 1e30 };
        let mut found: Option<f64> = None;
        self.casters.walk(o, l, t_max, |id| {
            let limit = found.unwrap_or(t_max);
            if id == skip {
                return limit;
            }
            match tri_hit(&self.tris[id as usize], o, l) {
                Some(t) if t > eps && t < limit => {
                    found = Some(t);
                    t
                }
                _ => limit,
            }
        });
        found
    }

    /// View depth of the point `t` along the unit ray `d`.
    fn depth(&self, d: DVec3, t: f64) -> f64 {
        t * d.dot(self.forward)
    }

    /// The texture coordinates of set `map.set` (transformed) where the ray through the
    /// image point `(px, py)` meets the triangle's plane.
    fn uv_at(&self, tri: &Tri, map: &Map, px: f64, py: f64) -> Option<DVec2> {
        let (_, u, v) = plane_hit(tri, self.eye, self.ray(px, py))?;
        let o = &self.objects[tri.obj as usize];
        let set = o.mesh.uvs.get(map.set).filter(|s| !s.is_empty())?;
        let c = |k: usize| {
            let t = set[tri.v[k] as usize];
            DVec2::new(t[0] as f64, t[1] as f64)
        };
        Some(transform_uv(&map.transform, c(0) * (1.0 - u - v) + c(1) * u + c(2) * v))
    }

    /// The level of detail at the fragment of `tri` in the pixel whose upper-left corner is
    /// `corner` (Vulkan, "Scale Factor Operation" and "LOD Operation", isotropic):
    /// `λ = log₂ ρ_max`, `ρ = |∂uv/∂x| · size` — ideally from the exact derivatives at the
    /// pixel centre. A driver takes the derivatives as differences across its 2×2 quad
    /// (fine: the pixel's own row or column; coarse: either), and may approximate each ρ by
    /// any f with `max(m_u, m_v) ≤ f ≤ √2 (m_u + m_v)`: the interval [lo, hi] is the least
    /// and the greatest λ over those choices, widened by the 1/16 the LOD's precision allows.
    fn lod(&self, tri: &Tri, map: &Map, pixel: (u32, u32), offset: DVec2, centre_uv: DVec2) -> Lod {
        let size = DVec2::new(map.image.levels[0].width as f64, map.image.levels[0].height as f64);
        let c = DVec2::new(pixel.0 as f64, pixel.1 as f64) + offset + DVec2::splat(0.5);
        let h = 1.0 / 256.0;
        let at = |x: f64, y: f64| self.uv_at(tri, map, x, y).unwrap_or(centre_uv);
        let dx = (at(c.x + h, c.y) - at(c.x - h, c.y)) / (2.0 * h) * size;
        let dy = (at(c.x, c.y + h) - at(c.x, c.y - h)) / (2.0 * h) * size;
        let ideal = dx.length().max(dy.length()).log2();
        // The quad's pixel centres (its corner at even coordinates).
        let q = DVec2::new((pixel.0 & !1) as f64, (pixel.1 & !1) as f64) + offset + DVec2::splat(0.5);
        let p = |i: f64, j: f64| at(q.x + i, q.y + j);
        let rows = [(p(1.0, 0.0) - p(0.0, 0.0)) * size, (p(1.0, 1.0) - p(0.0, 1.0)) * size];
        let cols = [(p(0.0, 1.0) - p(0.0, 0.0)) * size, (p(1.0, 1.0) - p(1.0, 0.0)) * size];
        let (mut lo, mut hi) = (ideal, ideal);
        for r in rows {
            for k in cols {
                let low = r.abs().max_element().max(k.abs().max_element());
                let high = std::f64::consts::SQRT_2 * (r.abs().element_sum()).max(k.abs().element_sum());
                lo = lo.min(low.log2());
                hi = hi.max(high.log2());
            }
        }
        Lod { ideal, lo: lo - LOD_PRECISION, hi: hi + LOD_PRECISION }
    }

    /// The fragment of triangle `id` in pixel `pixel`, its samples moved by `offset`.
    fn fragment(&self, id: u32, pixel: (u32, u32), offset: DVec2, range: bool) -> Frag {
        if offset == DVec2::ZERO {
            return self.fragment_at(id, pixel, offset, range);
        }
        let c = DVec2::new(pixel.0 as f64, pixel.1 as f64) + DVec2::splat(0.5) + offset;
        self.fragment_at(id, pixel, offset * self.magnification(id, c), range)
    }

    /// How far the point a fragment's inputs are interpolated at moves, per unit of vertex
    /// movement, when the vertices snap: the snapped triangle's barycentrics at the centre
    /// `c` are the unsnapped ones at `c − Σ λᵢ δᵢ` (to first order, `δᵢ` the vertices'
    /// moves), so up to `Σ |λᵢ|` times as far — 1 inside the triangle, more where the centre
    /// lies outside it and the inputs are extrapolated. `λ` are the screen-space
    /// barycentrics, `λᵢ ∝ bᵢ wᵢ` with `b` the perspective-correct ones and `w` the view depth.
    fn magnification(&self, id: u32, c: DVec2) -> f64 {
        let tri = &self.tris[id as usize];
        let Some((_, u, v)) = plane_hit(tri, self.eye, self.ray(c.x, c.y)) else { return 1.0 };
        let b = [1.0 - u - v, u, v];
        let w = [tri.p0, tri.p0 + tri.e1, tri.p0 + tri.e2].map(|p| (p - self.eye).dot(self.forward));
        let sum: f64 = (0..3).map(|k| b[k] * w[k]).sum();
        let l1: f64 = (0..3).map(|k| (b[k] * w[k] / sum).abs()).sum();
        if l1.is_finite() { l1.max(1.0) } else { 1.0 }
    }

    fn fragment_at(&self, id: u32, pixel: (u32, u32), offset: DVec2, range: bool) -> Frag {
        let corner = DVec2::new(pixel.0 as f64, pixel.1 as f64) + offset;
        let tri = &self.tris[id as usize];
        let o = &self.objects[tri.obj as usize];
        let m = &self.materials[o.material];
        let c = corner + DVec2::splat(0.5);
        let dir = self.ray(c.x, c.y);
        let (t, u, v) = plane_hit(tri, self.eye, dir).unwrap_or((0.0, 1.0 / 3.0, 1.0 / 3.0));
        let b = [1.0 - u - v, u, v];
        let lerp3 = |f: &dyn Fn(usize) -> DVec3| (0..3).map(|k| f(tri.v[k] as usize) * b[k]).sum::<DVec3>();
        let x = lerp3(&|i| o.world[i]);
        let front = tri.front.dot(self.eye - x) > 0.0;
        let view = (self.eye - x).normalize();
        let colour = (!o.mesh.colors.is_empty()).then(|| {
            (0..3).map(|k| DVec4::from_array(o.mesh.colors[tri.v[k] as usize].map(|c| c as f64)) * b[k]).sum::<DVec4>()
        });
        let tint = colour.unwrap_or(DVec4::ONE);
        let lookup = |map: &Option<Map>| -> [DVec4; 3] {
            let Some(map) = map else { return [DVec4::ONE; 3] };
            let Some(uv) = self.uv_at(tri, map, c.x, c.y) else { return [DVec4::ONE; 3] };
            let lod = self.lod(tri, map, pixel, offset, uv);
            sample(map, uv, lod, range)
        };
        let (base, emit) = (lookup(&m.base), lookup(&m.emissive_map));
        let mut frag = Frag {
            rgb: [DVec3::ZERO; 3],
            alpha: [0.0; 3],
            shadowed: 0,
            mixed: false,
            textured: o.textured,
            depth: self.depth(dir, t),
        };
        for k in 0..3 {
            // The alpha interval's ends come with the base texture's.
            frag.alpha[k] = m.opacity * base[k].w * tint.w;
        }
        if o.shading == Shading::Gouraud {
            let mut and = u64::MAX;
            let mut or = 0;
            let mut lit = DVec3::ZERO;
            for k in 0..3 {
                let (rgb, mask) = o.gouraud[tri.v[k] as usize];
                lit += rgb * b[k];
                and &= mask;
                or |= mask;
            }
            frag.shadowed = or;
            frag.mixed = and != or;
            for k in 0..3 {
                let emission = if o.textured { m.emissive * emit[k].truncate() } else { DVec3::ZERO };
                frag.rgb[k] = lit * if m.base.is_some() { base[k].truncate() } else { DVec3::ONE } + emission;
            }
            return frag;
        }
        let n = if o.shading == Shading::Flat {
            let p = tri.v.map(|i| v3(o.mesh.positions[i as usize]));
            mul(&o.nm, (p[1] - p[0]).cross(p[2] - p[0]).normalize())
        } else {
            lerp3(&|i| o.normals[i])
        };
        let mut n = n.try_normalize().unwrap_or(view);
        if !front {
            n = -n;
        }
        let g = if front { tri.front } else { -tri.front };
        let count = if range && o.textured { 3 } else { 1 };
        for k in 0..count {
            let tb = base[k].truncate() * tint.truncate();
            let s = Surface {
                ambient: m.ambient * tb,
                diffuse: m.diffuse * tb,
                specular: m.specular,
                shininess: m.shininess,
                emissive: m.emissive * emit[k].truncate(),
            };
            let (rgb, mask) = self.shade(&s, x, n, view, g, id);
            frag.rgb[k] = rgb;
            frag.shadowed |= mask;
        }
        if count == 1 {
            frag.rgb = [frag.rgb[0]; 3];
        }
        frag
    }

    /// A ray-cast sphere's fragment: shaded at the exact hit of the centre's ray, or where
    /// the centre misses, of the first covered sample's ray; `None` where no sample hits.
    fn sphere_fragment(&self, oi: usize, corner: DVec2) -> Option<(Frag, u32)> {
        let o = &self.objects[oi];
        let (place, inv, r) = o.sphere?;
        let hit = |d: DVec3| {
            let (ro, rd) = (mul(&inv, self.eye - place.t), mul(&inv, d));
            let (a, b, c) = (rd.dot(rd), ro.dot(rd), ro.dot(ro) - r * r);
            let disc = b * b - a * c;
            let t = (-b - disc.max(0.0).sqrt()) / a;
            (disc >= 0.0 && t >= 0.0).then(|| (t, ro + rd * t))
        };
        let mut mask = 0u32;
        let mut shaded = None;
        let c = corner + DVec2::splat(0.5);
        let centre = self.ray(c.x, c.y);
        if let Some(h) = hit(centre) {
            shaded = Some((centre, h));
        }
        for (k, s) in self.samples.iter().enumerate() {
            let d = self.ray(corner.x + s.x, corner.y + s.y);
            if let Some(h) = hit(d) {
                mask |= 1 << k;
                shaded.get_or_insert((d, h));
            }
        }
        let (d, (t, p)) = shaded?;
        let m = &self.materials[o.material];
        let x = self.eye + d * t;
        let view = (self.eye - x).normalize();
        let n = mul(&o.nm, p).try_normalize().unwrap_or(view);
        let s = Surface {
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            shininess: m.shininess,
            emissive: m.emissive,
        };
        let (rgb, shadowed) = self.shade(&s, x, n, view, n, u32::MAX);
        let frag =
            Frag { rgb: [rgb; 3], alpha: [1.0; 3], shadowed, mixed: false, textured: false, depth: self.depth(d, t) };
        Some((frag, mask))
    }

    /// The pixel `(x, y)` with its samples moved by `offset` (pixels), `range`: also the
    /// texture interval's ends.
    pub fn pixel(&self, x: u32, y: u32, offset: DVec2, range: bool) -> Pixel {
        self.pixel_with(x, y, offset, range, false, None).0
    }

    /// [`Self::pixel`], with `coverage`: also [`Pixel::coverage`]; with `fixed`, each
    /// sample keeps the triangles given (what the unmoved samples saw: the fragments are
    /// only shaded at the moved centre — [`Pixel::coverage`] accounts for coverage). Also
    /// returns what each sample saw.
    pub fn pixel_with(
        &self,
        x: u32,
        y: u32,
        offset: DVec2,
        range: bool,
        coverage: bool,
        fixed: Option<&[Seen]>,
    ) -> (Pixel, Vec<Seen>) {
        let mut seen = vec![];
        let corner = DVec2::new(x as f64, y as f64) + offset;
        let mut cache: Vec<(u32, Frag)> = vec![];
        let frag = |id: u32, cache: &mut Vec<(u32, Frag)>| -> Frag {
            if let Some((_, f)) = cache.iter().find(|(i, _)| *i == id) {
                return *f;
            }
            let f = self.fragment(id, (x, y), offset, range);
            cache.push((id, f));
            f
        };
        let spheres: Vec<(usize, Frag, u32)> = (0..self.objects.len())
            .filter_map(|oi| self.sphere_fragment(oi, corner).map(|(f, m)| (oi, f, m)))
            .collect();
        let mut out = Pixel {
            rgb: [DVec3::ZERO; 3],
            hit: false,
            shadow_key: 0,
            mixed: false,
            ambiguous: false,
            textured: false,
            object: None,
            point: None,
            coverage: DVec3::ZERO,
        };
        let mut layers: Vec<(usize, u32, u32)> = vec![];
        for (k, s) in self.samples.iter().enumerate() {
            let d = self.ray(corner.x + s.x, corner.y + s.y);
            let cosine = d.dot(self.forward);
            let (t_near, t_far) = (self.near / cosine, self.far / cosine);
            // The nearest triangle that keeps its fragment: culled back faces and discarded
            // masked fragments let the ray through.
            let mut best: Option<(u32, f64)> = None;
            let mut doubtful = f64::INFINITY;
            if let Some(fixed) = fixed {
                best = fixed[k].best.and_then(|id| plane_hit(&self.tris[id as usize], self.eye, d).map(|h| (id, h.0)));
            } else {
                self.visible.walk(self.eye, d, t_far, |id| {
                    let limit = best.map_or(t_far, |b| b.1);
                    let tri = &self.tris[id as usize];
                    let Some(t) = tri_hit(tri, self.eye, d).filter(|&t| t >= t_near && t < limit) else {
                        return limit;
                    };
                    let o = &self.objects[tri.obj as usize];
                    if o.cull_back && tri.front.dot(self.eye - (self.eye + d * t)) <= 0.0 {
                        return limit;
                    }
                    if let Alpha::Mask(cutoff) = o.alpha {
                        let f = frag(id, &mut cache);
                        let keep = |a: f64| a >= cutoff;
                        // Within the f32 arithmetic's reach of the cutoff, either way.
                        if keep(f.alpha[1] - 1e-6) != keep(f.alpha[2] + 1e-6) {
                            doubtful = doubtful.min(t);
                        }
                        if !keep(f.alpha[0]) {
                            return limit;
                        }
                    }
                    best = Some((id, t));
                    t
                });
            }
            let mut depth = best.map_or(f64::INFINITY, |(_, t)| self.depth(d, t));
            let mut value: [DVec3; 3] = [self.background; 3];
            let mut opaque = self.background;
            if let Some((id, t)) = best {
                let f = frag(id, &mut cache);
                value = f.rgb;
                opaque = f.rgb[0];
                out.hit = true;
                out.shadow_key |= f.shadowed;
                out.mixed |= f.mixed;
                out.textured |= f.textured;
                out.ambiguous |= doubtful <= t;
                out.object = Some(self.tris[id as usize].obj);
                out.point = Some(self.eye + d * t);
            } else {
                out.ambiguous |= doubtful.is_finite();
            }
            for (oi, f, mask) in &spheres {
                if mask & (1 << k) != 0 && f.depth < depth && f.depth >= self.near {
                    out.object = Some(*oi as u32);
                    out.point = Some(self.eye + self.ray(corner.x + s.x, corner.y + s.y) * (f.depth / cosine));
                    depth = f.depth;
                    value = f.rgb;
                    out.hit = true;
                    out.shadow_key |= f.shadowed;
                }
            }
            // Blended fragments in front of it, in draw order.
            layers.clear();
            if let Some(fixed) = fixed {
                layers.extend(fixed[k].layers.iter().copied());
            } else {
                self.blended.walk(self.eye, d, t_far, |id| {
                    let tri = &self.tris[id as usize];
                    if tri_hit(tri, self.eye, d).is_some_and(|t| t >= t_near && self.depth(d, t) < depth) {
                        let o = &self.objects[tri.obj as usize];
                        if !(o.cull_back && tri.front.dot(-d) <= 0.0) {
                            layers.push((o.rank, tri.index, id));
                        }
                    }
                    t_far
                });
                layers.sort_unstable();
            }
            let masked = |id: u32| matches!(self.objects[self.tris[id as usize].obj as usize].alpha, Alpha::Mask(_));
            seen.push(Seen {
                best: best.map(|b| b.0),
                layers: layers.clone(),
                masked: best.is_some_and(|b| masked(b.0)) || layers.iter().any(|l| masked(l.2)),
            });
            for &(_, _, id) in &layers {
                let f = frag(id, &mut cache);
                out.hit = true;
                out.textured |= f.textured;
                for m in 0..3 {
                    value[m] = f.rgb[m] * f.alpha[m] + value[m] * (1.0 - f.alpha[m]);
                }
            }
            if coverage {
                let p = corner + *s;
                let nearest = best.map(|b| b.0);
                let mut keys = 0u64;
                let (spread, back) = self.coverage_spread(p, corner, nearest, opaque, value[0], &layers, &mut |id| {
                    let f = frag(id, &mut cache);
                    keys |= f.shadowed;
                    f
                });
                out.coverage += spread;
                // A fragment the snapping may bring over the sample, lit otherwise by a
                // shadowing light, or a back face that may show: a shadow edge as far as
                // the shadow map is concerned.
                out.mixed |= keys & !out.shadow_key != 0 || back;
            }
            for m in 0..3 {
                out.rgb[m] += value[m];
            }
        }
        out.coverage /= self.samples.len() as f64;
        for m in 0..3 {
            out.rgb[m] /= self.samples.len() as f64;
        }
        (out, seen)
    }
}

/// How a triangle meets the beam of rays through a box round a sample.
struct InBeam {
    /// Every corner's ray meets it (so it covers the whole box).
    full: bool,
    /// The least and greatest view depth of its plane over the box.
    near: f64,
    far: f64,
}

impl Raster {
    /// The side planes (normals through the eye, pointing in) of the beam through the box
    /// of half-side `SNAP_PX` round the image point `p`, and the corners' rays.
    fn beam_of(&self, p: DVec2) -> ([DVec3; 4], [DVec3; 4]) {
        let h = crate::common::SNAP_PX;
        let rays = [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(a, b)| self.ray(p.x + a, p.y + b));
        let centre = self.ray(p.x, p.y);
        let planes = std::array::from_fn(|i| {
            let n = rays[i].cross(rays[(i + 1) % 4]);
            if n.dot(centre) < 0.0 { -n } else { n }
        });
        (planes, rays)
    }

    /// The triangles of `bvh` the beam meets: not separated from it by one of its side
    /// planes (all three vertices outside) or by one of the triangle's edge planes through
    /// the eye (all four corner rays outside).
    fn in_beam(&self, bvh: &Bvh, planes: &[DVec3; 4], rays: &[DVec3; 4], out: &mut Vec<u32>) {
        if bvh.nodes.is_empty() {
            return;
        }
        let outside_box = |n: &Node| {
            planes.iter().any(|pl| {
                let p = DVec3::new(
                    if pl.x >= 0.0 { n.hi.x } else { n.lo.x },
                    if pl.y >= 0.0 { n.hi.y } else { n.lo.y },
                    if pl.z >= 0.0 { n.hi.z } else { n.lo.z },
                );
                pl.dot(p - self.eye) < 0.0
            })
        };
        let mut stack = [0u32; 128];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let i = stack[top];
            let n = &bvh.nodes[i as usize];
            if outside_box(n) {
                continue;
            }
            if n.count > 0 {
                for &id in &bvh.order[n.first as usize..(n.first + n.count) as usize] {
                    let t = &self.tris[id as usize];
                    let v = [t.p0, t.p0 + t.e1, t.p0 + t.e2];
                    if planes.iter().any(|pl| v.iter().all(|p| pl.dot(*p - self.eye) < 0.0)) {
                        continue;
                    }
                    let separated = (0..3).any(|k| {
                        let (a, b, c) = (v[k] - self.eye, v[(k + 1) % 3] - self.eye, v[(k + 2) % 3] - self.eye);
                        let n = a.cross(b);
                        let side = n.dot(c).signum();
                        rays.iter().all(|d| n.dot(*d) * side < 0.0)
                    });
                    if !separated {
                        out.push(id);
                    }
                }
            } else {
                stack[top] = n.first;
                stack[top + 1] = n.first + 1;
                top += 2;
            }
        }
    }

    /// The depth test within a pixel. Where two fragments that both cover the sample at
    /// `p` have planes that cross inside the pixel — a silhouette, where a closed surface's
    /// front meets its back, or two surfaces cutting each other — the test compares nearly
    /// equal depths, and drivers decide it differently: the specification interpolates depth
    /// at the sample, SwiftShader lets a farther fragment win where its plane is the nearer
    /// one elsewhere in the pixel. Either fragment may show there: the largest difference
    /// from `opaque` of a covering fragment nearer than the nominal one somewhere in the
    /// pixel (its corners or centre).
    fn depth_race(
        &self,
        p: DVec2,
        corner: DVec2,
        nearest: Option<u32>,
        opaque: DVec3,
        frag: &mut dyn FnMut(u32) -> Frag,
    ) -> DVec3 {
        let Some(n) = nearest else { return DVec3::ZERO };
        let points = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5)]
            .map(|(a, b)| self.ray(corner.x + a, corner.y + b));
        // A plane the ray meets behind the eye (or not at all) is infinitely far there.
        let depths = |id: u32| {
            points.map(|d| {
                plane_hit(&self.tris[id as usize], self.eye, d)
                    .map(|h| self.depth(d, h.0))
                    .filter(|z| *z > 0.0)
                    .unwrap_or(f64::INFINITY)
            })
        };
        let dn = depths(n);
        let d = self.ray(p.x, p.y);
        let Some(t_n) = tri_hit(&self.tris[n as usize], self.eye, d) else { return DVec3::ZERO };
        let t_far = self.far / d.dot(self.forward);
        let mut rivals = vec![];
        self.visible.walk(self.eye, d, t_far, |id| {
            if id != n && tri_hit(&self.tris[id as usize], self.eye, d).is_some_and(|t| t > t_n) {
                rivals.push(id);
            }
            t_far
        });
        let mut dev = DVec3::ZERO;
        for id in rivals {
            let tri = &self.tris[id as usize];
            let o = &self.objects[tri.obj as usize];
            if o.cull_back && tri.front.dot(self.eye - tri.p0) <= 0.0 {
                continue;
            }
            let f = frag(id);
            if let Alpha::Mask(cutoff) = o.alpha
                && f.alpha[0] < cutoff
            {
                continue;
            }
            if depths(id).iter().zip(&dn).any(|(a, b)| a < b) {
                dev = dev.max(self.candidate_dev(id, corner, opaque, frag));
            }
        }
        dev
    }

    /// How far a fragment that may cover a sample of the pixel at `corner` lies from the
    /// sample's value `opaque`: at the centre, and where the snapping moves its inputs — by
    /// more where they are extrapolated (one whose centre lies inside it moves as the
    /// nominal one does, which the corner evaluations account for).
    fn candidate_dev(&self, id: u32, corner: DVec2, opaque: DVec3, frag: &mut dyn FnMut(u32) -> Frag) -> DVec3 {
        let mut dev = (frag(id).rgb[0] - opaque).abs();
        let pixel = (corner.x.round() as u32, corner.y.round() as u32);
        if self.magnification(id, corner + DVec2::splat(0.5)) > 1.05 {
            let h = crate::common::SNAP_PX;
            for off in [DVec2::new(-h, -h), DVec2::new(h, -h), DVec2::new(-h, h), DVec2::new(h, h)] {
                dev = dev.max((self.fragment(id, pixel, off, false).rgb[0] - opaque).abs());
            }
        }
        dev
    }

    fn beam_info(&self, id: u32, rays: &[DVec3; 4]) -> InBeam {
        let tri = &self.tris[id as usize];
        let mut info = InBeam { full: true, near: f64::INFINITY, far: f64::NEG_INFINITY };
        for d in rays {
            match plane_hit(tri, self.eye, *d) {
                Some((t, _, _)) if t > 0.0 => {
                    let z = self.depth(*d, t);
                    info.near = info.near.min(z);
                    info.far = info.far.max(z);
                    let inside = tri_hit(tri, self.eye, *d).is_some();
                    info.full &= inside && z >= self.near && z <= self.far;
                }
                // The plane runs behind the eye somewhere in the beam: any depth.
                _ => {
                    info.full = false;
                    info.near = f64::NEG_INFINITY;
                }
            }
        }
        info
    }

    /// How far a sample at the image point `p` may move when the snapping lets other
    /// fragments cover it: every triangle the beam round `p` meets, is not culled and keeps
    /// its fragment (alpha), and is not wholly behind a triangle that covers the whole box,
    /// may be the one a driver's snapped geometry puts there (the background too where no
    /// triangle covers the box); a blended layer may join or leave (a change of α times its
    /// difference from the composite) or give way to its neighbour on the same surface.
    /// Per channel, linear: the largest difference from the sample's value `opaque` (before
    /// blending; the layers only scale a change of it down) plus the layers' changes.
    #[allow(clippy::too_many_arguments)]
    fn coverage_spread(
        &self,
        p: DVec2,
        corner: DVec2,
        nearest: Option<u32>,
        opaque: DVec3,
        composite: DVec3,
        layers: &[(usize, u32, u32)],
        frag: &mut dyn FnMut(u32) -> Frag,
    ) -> (DVec3, bool) {
        let race = self.depth_race(p, corner, nearest, opaque, frag);
        let (planes, rays) = self.beam_of(p);
        let mut ids = vec![];
        self.in_beam(&self.visible, &planes, &rays, &mut ids);
        let eligible = |id: u32, frag: &mut dyn FnMut(u32) -> Frag| {
            let tri = &self.tris[id as usize];
            let o = &self.objects[tri.obj as usize];
            if o.cull_back && tri.front.dot(self.eye - tri.p0) <= 0.0 {
                return false;
            }
            match o.alpha {
                Alpha::Mask(cutoff) => frag(id).alpha[0] >= cutoff,
                _ => true,
            }
        };
        let mut seen: Vec<(u32, InBeam)> = vec![];
        // Per object, the nearest depth at which each corner's ray meets it.
        let mut corners: Vec<(u32, [f64; 4])> = vec![];
        for id in ids {
            if !eligible(id, frag) {
                continue;
            }
            let tri = &self.tris[id as usize];
            let k = match corners.iter().position(|c| c.0 == tri.obj) {
                Some(k) => k,
                None => {
                    corners.push((tri.obj, [f64::INFINITY; 4]));
                    corners.len() - 1
                }
            };
            for (c, d) in rays.iter().enumerate() {
                if let Some(t) = tri_hit(tri, self.eye, *d) {
                    let z = self.depth(*d, t);
                    if z >= self.near && z <= self.far {
                        corners[k].1[c] = corners[k].1[c].min(z);
                    }
                }
            }
            seen.push((id, self.beam_info(id, &rays)));
        }
        // An object all four corners' rays meet covers the box (its surface is closed
        // between them: the meshes are watertight); nothing wholly behind its farthest
        // corner can show. Where no object covers the box, the background may.
        let cover = corners.iter().map(|c| c.1.iter().fold(0.0f64, |m, z| m.max(*z))).fold(f64::INFINITY, f64::min);
        let mut dev = DVec3::ZERO;
        let mut back_seen = false;
        let is_back = |id: u32| {
            let t = &self.tris[id as usize];
            t.front.dot(self.eye - t.p0) <= 0.0
        };
        let corners = |id: u32| {
            let t = &self.tris[id as usize];
            [t.p0, t.p0 + t.e1, t.p0 + t.e2]
        };
        // Vertices of the front faces in the beam, with their objects.
        let fronts: Vec<(u32, DVec3)> = seen
            .iter()
            .filter(|(id, _)| !is_back(*id))
            .flat_map(|(id, _)| corners(*id).map(|p| (self.tris[*id as usize].obj, p)))
            .collect();
        for (id, info) in &seen {
            // A back face that meets a front face of its object at a vertex inside the beam
            // is not pruned: at a silhouette, where a surface's front and back meet, drivers
            // decide the depth race between them differently (see `depth_race`; SwiftShader
            // shows the back at such samples).
            let obj = self.tris[*id as usize].obj;
            let back = is_back(*id)
                && corners(*id).iter().any(|p| fronts.iter().any(|(o, q)| *o == obj && q.distance(*p) < 1e-6));
            if info.near < cover || back {
                dev = dev.max(self.candidate_dev(*id, corner, opaque, frag));
                // A back face's shadow lookup (its normal reversed for the viewer, the map
                // read along the geometric normal turned to the light) is where a shadow map
                // and a shadow ray part most: mark it as a shadow edge (bit 63).
                back_seen |= back;
            }
        }
        if cover.is_infinite() {
            dev = dev.max((self.background - opaque).abs());
        }
        dev = dev.max(race);
        // Blended layers.
        let mut ids = vec![];
        self.in_beam(&self.blended, &planes, &rays, &mut ids);
        let facing = |id: u32| {
            let tri = &self.tris[id as usize];
            (tri.obj, tri.front.dot(self.eye - tri.p0) > 0.0)
        };
        for id in ids {
            if !eligible(id, frag) {
                continue;
            }
            let info = self.beam_info(id, &rays);
            if info.near >= cover {
                continue;
            }
            let f = frag(id);
            let nominal = layers.iter().any(|l| l.2 == id);
            if nominal && info.full {
                continue;
            }
            // It may join the sample's layers — `C' = α c + (1 − α) C`, a change of α |c − C| —
            // or leave them — `C = α c + (1 − α) B`, so `C − B = α/(1 − α) (c − C)` — or take
            // the place of the nominal layer of the same surface (α times their difference).
            let substitute = layers.iter().map(|l| l.2).find(|&l| l != id && facing(l) == facing(id));
            let from = substitute.map_or(DVec3::ZERO, |l| (f.rgb[0] - frag(l).rgb[0]).abs() * f.alpha[0]);
            let a = f.alpha[0];
            let leave = (a / (1.0 - a).max(1e-2)).max(a);
            dev += ((f.rgb[0] - composite).abs() * leave).max(from);
        }
        (dev, back_seen)
    }
}

// ---------------------------------------------------------------------------------------
// The bound a conformant driver must meet.

/// A linear value in 8-bit steps of its sRGB encoding, before rounding.
pub fn steps(v: f64) -> f64 {
    255.0 * super::scene::linear_to_srgb(v)
}

/// How many pixels a shadow map's lookup may blur a shadow edge over, each way. README's
/// lookup filters (2r + 2)² texels after a one-texel normal offset; the example scenes' maps
/// are 2048² with r ≤ 2, so a texel is under 0.01 world units where their surfaces are (a
/// directional map spans the ~6.5-unit scene sphere, the 40° spot and the point light's cube
/// faces a few units away) against a pixel of ~0.03 units at 320 px wide: the footprint
/// stays within a pixel on a surface that faces the camera, and 3 px leaves room for one
/// seen at a slant. Shadow maps are not shadow rays: `tests/shadows.rs` measures how far
/// their edges are from them.
pub const SHADOW_EDGE_PX: i64 = 3;

/// The truth of a frame, and where and how closely a driver must meet it.
pub struct Judged {
    /// The truth at the pixels' (resolved) samples.
    pub frame: shade::Frame,
    /// Per pixel and channel, the largest difference in 8-bit steps a conformant driver
    /// may show; `None` where the pixel is not compared.
    pub bound: Vec<Option<[f64; 3]>>,
    /// Pixels some sample of which sees an object.
    pub hits: usize,
    /// Of those, left out: a shadow edge (a shadow map is no shadow ray), a masked
    /// fragment the texture's precision may keep or discard.
    pub shadow_edges: usize,
    pub ambiguous: usize,
    /// Of those, how many have a textured fragment.
    pub textured: usize,
}

impl Raster {
    /// The truth of every pixel with its bound ([`crate::common::pixel_bound`]), per channel
    /// in steps: the largest change of the encoded value when the pixel's samples move by the
    /// vertex snapping `SNAP_PX` diagonally in each of the four directions — each sample
    /// keeping its fragments, shaded at the moved centre (a snapped triangle's value at a
    /// sample is the unsnapped one's within that box, farther where it is extrapolated; on a
    /// box a linear function and a straight edge both show their extremes at the corners) —
    /// plus what coverage may do within that distance ([`Pixel::coverage`]: the fragments
    /// the snapped geometry may bring over a sample, blended layers joining or leaving, depth
    /// races), plus the texture's allowed interval (LOD and sub-texel precision, its ends
    /// through the lighting), plus one step for the arithmetic (f32 shading, a float or
    /// half-float target) and the rounding of both sides. Silhouettes and occlusion edges are
    /// not left out: where coverage can change within the snapping distance the bound grows
    /// by what that change can do.
    pub fn judge(&self) -> Judged {
        use rayon::prelude::*;
        let (w, h) = (self.width, self.height);
        let snap = crate::common::SNAP_PX;
        let corners =
            [DVec2::new(-snap, -snap), DVec2::new(snap, -snap), DVec2::new(-snap, snap), DVec2::new(snap, snap)];
        let per: Vec<(Pixel, [f64; 3])> = (0..w * h)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let (c, seen) = self.pixel_with(x, y, DVec2::ZERO, true, true, None);
                // Masked fragments may be discarded at the moved centre: trace those anew.
                let fixed = (!seen.iter().any(|s| s.masked)).then_some(seen.as_slice());
                let e = |v: DVec3| [steps(v.x), steps(v.y), steps(v.z)];
                let centre = e(c.rgb[0]);
                let (up, down) = (e(c.rgb[0] + c.coverage), e((c.rgb[0] - c.coverage).max(DVec3::ZERO)));
                let mut spread = [0.0f64; 3];
                for off in corners {
                    let p = e(self.pixel_with(x, y, off, false, false, fixed).0.rgb[0]);
                    for k in 0..3 {
                        spread[k] = spread[k].max((p[k] - centre[k]).abs());
                    }
                }
                let (lo, hi) = (e(c.rgb[1]), e(c.rgb[2]));
                let bound = std::array::from_fn(|k| {
                    let tex = (hi[k] - centre[k]).abs().max((centre[k] - lo[k]).abs());
                    let cover = (up[k] - centre[k]).max(centre[k] - down[k]);
                    crate::common::pixel_bound(spread[k] + cover, tex)
                });
                (c, bound)
            })
            .collect();
        // A shadow edge: a pixel within SHADOW_EDGE_PX whose fragments find other lights
        // blocked and whose point is near in the world too (within that many pixels' width at
        // this depth, thrice over for surfaces seen at a slant): the same surface, or one it
        // touches (a contact shadow), not one far behind an occluding edge.
        let pixel_size = 2.0 * self.tan_half / h as f64;
        let at = |x: i64, y: i64| &per[(y.clamp(0, h as i64 - 1) * w as i64 + x.clamp(0, w as i64 - 1)) as usize].0;
        let differs = |x: i64, y: i64, dx: i64, dy: i64| {
            let (a, b) = (at(x, y), at(x + dx, y + dy));
            match (a.point, b.point) {
                (Some(p), Some(q)) if a.shadow_key != b.shadow_key => {
                    let reach = 3.0 * SHADOW_EDGE_PX as f64 * pixel_size * (p - self.eye).dot(self.forward);
                    p.distance(q) <= reach
                }
                _ => false,
            }
        };
        let mut judged = Judged {
            frame: shade::Frame { width: w, height: h, pixels: vec![] },
            bound: vec![],
            hits: 0,
            shadow_edges: 0,
            ambiguous: 0,
            textured: 0,
        };
        for (i, (p, bound)) in per.iter().enumerate() {
            let (x, y) = ((i as u32 % w) as i64, (i as u32 / w) as i64);
            let rgb = p.rgb[0];
            judged.frame.pixels.push([rgb.x as f32, rgb.y as f32, rgb.z as f32, if p.hit { 1.0 } else { 0.0 }]);
            let r = SHADOW_EDGE_PX;
            let edge = self.shadows
                && (p.mixed || p.shadow_key >> 63 != 0 || (-r..=r).any(|dy| (-r..=r).any(|dx| differs(x, y, dx, dy))));
            judged.hits += p.hit as usize;
            judged.textured += (p.hit && p.textured) as usize;
            judged.shadow_edges += (p.hit && edge) as usize;
            judged.ambiguous += (p.hit && p.ambiguous && !edge) as usize;
            judged.bound.push((!edge && !p.ambiguous).then_some(*bound));
        }
        judged
    }
}

impl Raster {
    /// What the truth sees in pixel `(x, y)`: per sample the triangle kept (object, index in
    /// its draw) and its fragment, and the values at the snapping box's corners — for the
    /// message of a failing comparison.
    pub fn explain(&self, x: u32, y: u32) -> String {
        self.explain_at(x, y, DVec2::ZERO)
    }

    /// [`Self::explain`] with the samples moved by `offset`.
    pub fn explain_at(&self, x: u32, y: u32, offset: DVec2) -> String {
        let mut out = String::new();
        let corner = DVec2::new(x as f64, y as f64) + offset;
        for (k, s) in self.samples.iter().enumerate() {
            let d = self.ray(corner.x + s.x, corner.y + s.y);
            let mut hits: Vec<(f64, u32)> = vec![];
            for bvh in [&self.visible, &self.blended] {
                bvh.walk(self.eye, d, 1e30, |id| {
                    if let Some(t) = tri_hit(&self.tris[id as usize], self.eye, d) {
                        hits.push((t, id));
                    }
                    1e30
                });
            }
            hits.sort_by(|a, b| a.0.total_cmp(&b.0));
            out.push_str(&format!("  sample {k}:"));
            for (t, id) in hits.iter().take(3) {
                let tri = &self.tris[*id as usize];
                let f = self.fragment(*id, (x, y), offset, true);
                out.push_str(&format!(
                    " [object {} triangle {} depth {:.6} (its plane at the centre {:.6}) front {} rgb {:.5?} alpha {:.3?} blocked {:b}]",
                    tri.obj,
                    tri.index,
                    self.depth(d, *t),
                    {
                        let c = self.ray(corner.x + 0.5, corner.y + 0.5);
                        plane_hit(tri, self.eye, c).map_or(f64::NAN, |h| self.depth(c, h.0))
                    },
                    tri.front.dot(-d) > 0.0,
                    f.rgb[0].to_array(),
                    f.alpha,
                    f.shadowed
                ));
            }
            out.push('\n');
        }
        let (c, _) = self.pixel_with(x, y, offset, true, true, None);
        out.push_str(&format!(
            "  centre {:.5?} (texture interval {:.5?} … {:.5?}; coverage may move it by {:.5?})\n",
            c.rgb[0].to_array(),
            c.rgb[1].to_array(),
            c.rgb[2].to_array(),
            c.coverage.to_array()
        ));
        let s = crate::common::SNAP_PX;
        for off in [DVec2::new(-s, -s), DVec2::new(s, -s), DVec2::new(-s, s), DVec2::new(s, s)] {
            out.push_str(&format!("  moved {off:?}: {:.5?}\n", self.pixel(x, y, off, false).rgb[0].to_array()));
        }
        out
    }
}
