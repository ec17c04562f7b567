//! Where the frame's geometry is: per cluster (screen tile × depth slice), the view depths at
//! which a fragment in that cluster can be shaded. A cluster then lists only the lights that
//! reach those depths, not its whole depth slice — on a floor seen at an angle, a 24-slice
//! grid's clusters are far deeper than the floor patch inside them.
//!
//! **Why it bounds every shaded point.** A fragment's shaded point `x` lies on the plane of
//! the triangle it belongs to (interpolation is affine in the triangle's plane), at a pixel
//! centre — inside the triangle's screen footprint, or within a pixel of it where a partly
//! covered pixel's centre is extrapolated (MSAA) — and at a view depth within the near and
//! far planes (clipping). On a plane `N·p = d` seen through the pixel direction
//! `D = (ndc_x tan_x, ndc_y tan_y, 1)` the view depth is `z = d / (N·D)`, so `1/z` is affine
//! in screen space and its extremes over a screen rectangle are at the rectangle's corners.
//! For each triangle and each tile its footprint meets, the depths at the corners of the
//! rectangle `R` (the tile, widened by 1/16 px for the lookup's rounding, met with the
//! triangle's screen box widened by one pixel) therefore bound every point the triangle can
//! shade in the tile. A ray-cast sphere shades points inside its proxy cube, not on it: its
//! tiles get the hull of its faces' depths. Where a plane passes through the eye within `R`
//! (no finite depth at a corner) the tile gets the triangle's whole clipped depth range.
//!
//! Slices are widened as the grid's tests are (by 10⁻³, relative), so that a point the GPU's f32
//! lookup puts into a neighbouring slice is still bounded there.

use crate::geometry::CpuMesh;
use glam::{DMat4, DVec3};

/// Relative widening of depths and slices (f32 rounding in the lookup).
const MARGIN: f64 = 1e-3;

/// Screen-space widening of a tile, in pixels: the lookup projects the shaded point in f32.
const TILE_PAD: f64 = 1.0 / 16.0;

/// The grid the occupancy is gathered on: its tiles, its slices and their depths.
pub struct Slicing {
    /// Tiles across and down.
    pub tiles: (u32, u32),
    /// Tile side in pixels.
    pub tile_px: u32,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// The slices' boundary depths, `slices + 1` of them (0 first, ∞ last).
    pub bounds: Vec<f64>,
    /// The depth the inner slices start from and `ln(far/near) / slices`: the slice of depth
    /// `z` is `⌊ln(z / near) / log⌋`, clamped.
    pub near: f64,
    /// See `near`.
    pub log: f64,
}

impl Slicing {
    fn slices(&self) -> u32 {
        self.bounds.len() as u32 - 1
    }

    /// The slice of view depth `z` (clamped to the grid), as the lookup computes it.
    pub fn slice_of(&self, z: f64) -> u32 {
        let s = ((z / self.near).ln() / self.log).floor();
        s.clamp(0.0, self.slices() as f64 - 1.0) as u32
    }

    fn slice_depths(&self, s: u32) -> (f64, f64) {
        (self.bounds[s as usize], self.bounds[s as usize + 1])
    }
}

/// One object as its fragments see it: its mesh as drawn, its model matrix, and whether its
/// fragments lie inside the mesh (a ray-cast sphere's proxy) rather than on it.
pub struct Drawn<'a> {
    /// The mesh as drawn.
    pub mesh: &'a CpuMesh,
    /// Object → world.
    pub model: DMat4,
    /// Fragments inside the mesh's hull (ray-cast): tiles get the hull of its depths.
    pub hull: bool,
}

/// The clusters where a fragment can be shaded, with the view depths `(lo, hi)` of their
/// shaded points.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Occupancy {
    /// `(tile, slice, (lo, hi))` per occupied cluster, in tile then slice order.
    pub clusters: Vec<(u32, u32, (f64, f64))>,
}

/// The camera's view space and screen, as the bound is computed in them.
struct Screen {
    view: DMat4,
    tan: (f64, f64),
    size: (f64, f64),
    clip: (f64, f64),
}

impl Screen {
    /// The pixel of view-space point `p` (z the depth, positive forward).
    fn pixel(&self, p: DVec3) -> (f64, f64) {
        let ndc = (p.x / (p.z * self.tan.0), p.y / (p.z * self.tan.1));
        ((ndc.0 * 0.5 + 0.5) * self.size.0, (0.5 - ndc.1 * 0.5) * self.size.1)
    }

    /// The view direction through pixel `(px, py)`, with depth component 1.
    fn direction(&self, (px, py): (f64, f64)) -> DVec3 {
        let ndc = (px / self.size.0 * 2.0 - 1.0, 1.0 - py / self.size.1 * 2.0);
        DVec3::new(ndc.0 * self.tan.0, ndc.1 * self.tan.1, 1.0)
    }

    fn to_view(&self, world: DVec3) -> DVec3 {
        let v = self.view.transform_point3(world);
        DVec3::new(v.x, v.y, -v.z)
    }
}

impl Occupancy {
    /// Where `objects` can be shaded in `grid`'s clusters, for a camera of `view` matrix,
    /// vertical field of view `fov_y_deg` and near and far planes `clip`.
    pub fn new(grid: &Slicing, (view, fov_y_deg): (DMat4, f64), clip: (f64, f64), objects: &[Drawn<'_>]) -> Self {
        let tan_y = (fov_y_deg.to_radians() / 2.0).tan();
        let size = (grid.size.0 as f64, grid.size.1 as f64);
        let screen = Screen { view, tan: (tan_y * size.0 / size.1, tan_y), size, clip };
        let mut records = Records::default();
        for object in objects {
            let mut hull = std::collections::HashMap::<u32, (f64, f64)>::new();
            let positions = &object.mesh.positions;
            for tri in object.mesh.indices.chunks_exact(3) {
                let corner =
                    |k: usize| screen.to_view(object.model.transform_point3(positions[tri[k] as usize].as_dvec3()));
                let triangle = [corner(0), corner(1), corner(2)];
                for_each_tile(grid, &screen, triangle, |tile, lo, hi| match object.hull {
                    true => {
                        let e = hull.entry(tile).or_insert((lo, hi));
                        *e = (e.0.min(lo), e.1.max(hi));
                    }
                    false => records.push(tile, lo, hi),
                });
            }
            for (tile, (lo, hi)) in hull {
                records.push(tile, lo, hi);
            }
        }
        Self { clusters: records.clusters(grid) }
    }
}

/// The depths `(tile, lo, hi)` each triangle can shade in each tile it meets, while they are
/// gathered (sparse: a frame's geometry meets a few of a tile's slices, so a dense tiles ×
/// slices array would be mostly empty — 44 MB at 2 px tiles of 1280×720).
#[derive(Default)]
struct Records {
    tiles: Vec<u32>,
    depths: Vec<(f64, f64)>,
}

impl Records {
    fn push(&mut self, tile: u32, lo: f64, hi: f64) {
        self.tiles.push(tile);
        self.depths.push((lo, hi));
    }

    /// The occupied clusters, in tile then slice order: the records sorted by tile (a
    /// counting sort), each tile's slices gathered ([`Tile::add`]).
    fn clusters(&self, grid: &Slicing) -> Vec<(u32, u32, (f64, f64))> {
        let tiles = grid.tiles.0 as usize * grid.tiles.1 as usize;
        let mut start = vec![0u32; tiles + 1];
        for &t in &self.tiles {
            start[t as usize + 1] += 1;
        }
        for k in 0..tiles {
            start[k + 1] += start[k];
        }
        let mut cursor = start.clone();
        let mut sorted = vec![(0.0, 0.0); self.depths.len()];
        for (&t, &d) in self.tiles.iter().zip(&self.depths) {
            sorted[cursor[t as usize] as usize] = d;
            cursor[t as usize] += 1;
        }
        let mut clusters = Vec::new();
        for tile in 0..tiles {
            let range = start[tile] as usize..start[tile + 1] as usize;
            if range.is_empty() {
                continue;
            }
            let mut gathered = Tile::default();
            for &(lo, hi) in &sorted[range] {
                gathered.add(grid, lo, hi);
            }
            let mut mask = gathered.mask;
            while mask != 0 {
                let s = mask.trailing_zeros();
                mask &= mask - 1;
                let d = gathered.depths[s as usize];
                clusters.push((tile as u32, s, (d[0] as f64, d[1] as f64)));
            }
        }
        clusters
    }
}

/// One tile's slices while they are gathered: the mask of those met and their depths, in
/// `f32` rounded outwards (the bound is widened by far more than `f32`'s precision).
struct Tile {
    mask: u32,
    depths: [[f32; 2]; 32],
}

impl Default for Tile {
    fn default() -> Self {
        Self { mask: 0, depths: [[f32::INFINITY, f32::NEG_INFINITY]; 32] }
    }
}

impl Tile {
    /// Records depths `lo ..= hi`: each slice they meet, its range widened by the margin, gets
    /// their part within it (so a depth just past a slice's boundary is also bounded in the
    /// slice before, where the lookup's rounding may put it).
    fn add(&mut self, grid: &Slicing, lo: f64, hi: f64) {
        let (lo, hi) = (lo * (1.0 - MARGIN), hi * (1.0 + MARGIN));
        for s in grid.slice_of(lo)..=grid.slice_of(hi) {
            let (z0, z1) = grid.slice_depths(s);
            let (a, b) = (lo.max(z0 * (1.0 - MARGIN)), hi.min(z1 * (1.0 + MARGIN)));
            if a <= b {
                let d = &mut self.depths[s as usize];
                *d = [d[0].min((a * (1.0 - 1e-6)) as f32), d[1].max((b * (1.0 + 1e-6)) as f32)];
                self.mask |= 1 << s;
            }
        }
    }
}

/// Clips `polygon` (view space) to depths `lo ≤ z ≤ hi` (Sutherland–Hodgman, two planes).
fn clip_depth(polygon: &[DVec3], (lo, hi): (f64, f64)) -> Vec<DVec3> {
    let cut = |poly: Vec<DVec3>, inside: &dyn Fn(DVec3) -> f64| {
        let mut out = Vec::with_capacity(poly.len() + 2);
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (fa, fb) = (inside(a), inside(b));
            if fa >= 0.0 {
                out.push(a);
            }
            if (fa >= 0.0) != (fb >= 0.0) {
                out.push(a + (b - a) * (fa / (fa - fb)));
            }
        }
        out
    };
    let near = cut(polygon.to_vec(), &|p| p.z - lo);
    if near.is_empty() {
        return near;
    }
    cut(near, &|p| hi - p.z)
}

/// Calls `f(tile, lo, hi)` for each tile the triangle's footprint (widened by a pixel) meets,
/// with the depths it can shade there (see the module's argument).
fn for_each_tile(grid: &Slicing, screen: &Screen, triangle: [DVec3; 3], mut f: impl FnMut(u32, f64, f64)) {
    let polygon = clip_depth(&triangle, screen.clip);
    if polygon.len() < 3 {
        return;
    }
    let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &p in &polygon {
        let (px, py) = screen.pixel(p);
        (x0, y0, x1, y1) = (x0.min(px), y0.min(py), x1.max(px), y1.max(py));
    }
    let (x0, y0, x1, y1) = (x0 - 1.0, y0 - 1.0, x1 + 1.0, y1 + 1.0);
    let (w, h) = screen.size;
    if !(x1 >= 0.0 && y1 >= 0.0 && x0 <= w && y0 <= h) {
        return;
    }
    let normal = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]);
    let d = normal.dot(triangle[0]);
    let t = grid.tile_px as f64;
    let tile = |p: f64, n: u32| ((p / t).floor().max(0.0) as u32).min(n - 1);
    for ty in tile(y0.max(0.0), grid.tiles.1)..=tile(y1.min(h), grid.tiles.1) {
        for tx in tile(x0.max(0.0), grid.tiles.0)..=tile(x1.min(w), grid.tiles.0) {
            let rx = ((tx as f64 * t - TILE_PAD).max(x0), ((tx + 1) as f64 * t + TILE_PAD).min(x1));
            let ry = ((ty as f64 * t - TILE_PAD).max(y0), ((ty + 1) as f64 * t + TILE_PAD).min(y1));
            if rx.0 > rx.1 || ry.0 > ry.1 {
                continue;
            }
            let corners = [(rx.0, ry.0), (rx.1, ry.0), (rx.0, ry.1), (rx.1, ry.1)];
            let depths = corners.map(|c| d / normal.dot(screen.direction(c)));
            let finite = depths.iter().all(|z| z.is_finite() && *z > 0.0);
            let (lo, hi) = if finite {
                let (lo, hi) =
                    depths.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| (a.min(z), b.max(z)));
                (lo.max(screen.clip.0), hi.min(screen.clip.1))
            } else {
                // The plane passes through the eye within R: depths are unbounded along it.
                screen.clip
            };
            if lo <= hi {
                f(ty * grid.tiles.0 + tx, lo, hi);
            }
        }
    }
}
