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
//! For each triangle and each tile that its footprint, widened by a pixel in x and y, meets,
//! the depths at the corners of the rectangle `R` (the tile, widened by 1/16 px for the
//! lookup's rounding, met with the triangle's screen box widened by one pixel) therefore bound
//! every point the triangle can shade in the tile (`R` holds the tile's part of the widened
//! footprint). A tile the widened footprint misses — outside one of the polygon's edges by more
//! than a pixel's reach, `|e.x| + |e.y|` — gets nothing from the triangle: the corners of a
//! floor's box that the floor's trapezoid leaves empty (a quarter of the bench floor's
//! clusters) hold no geometry and list no light. A ray-cast sphere shades points inside its
//! proxy cube, not on it: its tiles (those its faces' footprints meet) get the hull of its
//! faces' depths. Where a plane passes through the eye within `R` (no finite depth at a
//! corner) the tile gets the triangle's whole clipped depth range.
//!
//! Slices are widened as the grid's tests are (by 10⁻³, relative), so that a point the GPU's f32
//! lookup puts into a neighbouring slice is still bounded there.

use crate::geometry::CpuMesh;
use glam::{DMat4, DVec2, DVec3};
use rayon::prelude::*;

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
    /// vertical field of view `fov_y_deg` and near and far planes `clip`: each triangle's
    /// footprint once, then the tile rows in parallel.
    pub fn new(grid: &Slicing, (view, fov_y_deg): (DMat4, f64), clip: (f64, f64), objects: &[Drawn<'_>]) -> Self {
        let tan_y = (fov_y_deg.to_radians() / 2.0).tan();
        let size = (grid.size.0 as f64, grid.size.1 as f64);
        let screen = Screen { view, tan: (tan_y * size.0 / size.1, tan_y), size, clip };
        let mut footprints = Vec::new();
        let mut hulls = 0;
        for object in objects {
            let hull = object.hull.then(|| {
                hulls += 1;
                hulls - 1
            });
            let positions = &object.mesh.positions;
            for tri in object.mesh.indices.chunks_exact(3) {
                let corner =
                    |k: usize| screen.to_view(object.model.transform_point3(positions[tri[k] as usize].as_dvec3()));
                footprints.extend(Footprint::of(grid, &screen, [corner(0), corner(1), corner(2)], hull));
            }
        }
        // Per tile row, the footprints that meet it.
        let mut rows = vec![Vec::new(); grid.tiles.1 as usize];
        for (i, f) in footprints.iter().enumerate() {
            for ty in f.rows.0..=f.rows.1 {
                rows[ty as usize].push(i as u32);
            }
        }
        let clusters: Vec<Vec<_>> = rows
            .par_iter()
            .enumerate()
            .map_init(
                || Row::new(grid.tiles.0),
                |row, (ty, of)| row.clusters(grid, &screen, ty as u32, of.iter().map(|&i| &footprints[i as usize])),
            )
            .collect();
        Self { clusters: clusters.concat() }
    }
}

/// One tile row's slices while they are gathered, per column, and the depths of the
/// hull objects' tiles (merged over each object's triangles before they are recorded).
struct Row {
    tiles: Vec<Tile>,
    hulls: std::collections::HashMap<(usize, u32), (f64, f64)>,
}

impl Row {
    fn new(columns: u32) -> Self {
        Self { tiles: (0..columns).map(|_| Tile::default()).collect(), hulls: Default::default() }
    }

    /// Row `ty`'s occupied clusters `(tile, slice, (lo, hi))`, in tile then slice order, from
    /// the `footprints` that meet it; the row left empty for the next.
    fn clusters<'a>(
        &mut self,
        grid: &Slicing,
        screen: &Screen,
        ty: u32,
        footprints: impl Iterator<Item = &'a Footprint>,
    ) -> Vec<(u32, u32, (f64, f64))> {
        for f in footprints {
            for tx in f.columns.0..=f.columns.1 {
                let Some((lo, hi)) = f.depths(grid, screen, (tx, ty)) else { continue };
                match f.hull {
                    Some(h) => {
                        let e = self.hulls.entry((h, tx)).or_insert((lo, hi));
                        *e = (e.0.min(lo), e.1.max(hi));
                    }
                    None => self.tiles[tx as usize].add(grid, lo, hi),
                }
            }
        }
        for ((_, tx), (lo, hi)) in self.hulls.drain() {
            self.tiles[tx as usize].add(grid, lo, hi);
        }
        let mut clusters = Vec::new();
        for (tx, gathered) in self.tiles.iter_mut().enumerate().filter(|(_, t)| t.mask != 0) {
            let tile = ty * grid.tiles.0 + tx as u32;
            let mut mask = gathered.mask;
            while mask != 0 {
                let s = mask.trailing_zeros();
                mask &= mask - 1;
                let d = gathered.depths[s as usize];
                clusters.push((tile, s, (d[0] as f64, d[1] as f64)));
            }
            *gathered = Tile::default();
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

/// A triangle as the tiles see it: its depth-clipped polygon's pixel box widened by a pixel,
/// the tiles that box spans, its plane in view space, and the polygon's edges on screen.
struct Footprint {
    /// Pixel box `(x0, y0, x1, y1)`, widened by a pixel.
    bounds: (f64, f64, f64, f64),
    /// First and last tile column, and row, of the box (clamped to the grid).
    columns: (u32, u32),
    rows: (u32, u32),
    /// The plane `normal · p = d` (view space).
    normal: DVec3,
    d: f64,
    /// Per edge of the projected polygon, its start and its direction, turned so that the
    /// polygon lies to the left (`cross(e, q − a) ≥ 0`); none where the polygon has no area
    /// on screen (then the box alone bounds it).
    edges: Vec<(DVec2, DVec2)>,
    /// The hull object it belongs to, if any (see [`Drawn::hull`]).
    hull: Option<usize>,
}

impl Footprint {
    /// `triangle` (view space) clipped to the depths, `None` where nothing of it is in view.
    fn of(grid: &Slicing, screen: &Screen, triangle: [DVec3; 3], hull: Option<usize>) -> Option<Self> {
        let polygon = clip_depth(&triangle, screen.clip);
        if polygon.len() < 3 {
            return None;
        }
        let pixels: Vec<DVec2> = polygon.iter().map(|&p| DVec2::from(screen.pixel(p))).collect();
        let (lo, hi) =
            pixels.iter().fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let (x0, y0, x1, y1) = (lo.x - 1.0, lo.y - 1.0, hi.x + 1.0, hi.y + 1.0);
        let (w, h) = screen.size;
        if !(x1 >= 0.0 && y1 >= 0.0 && x0 <= w && y0 <= h) {
            return None;
        }
        let t = grid.tile_px as f64;
        let tile = |p: f64, n: u32| ((p / t).floor().max(0.0) as u32).min(n - 1);
        let columns = (tile(x0.max(0.0), grid.tiles.0), tile(x1.min(w), grid.tiles.0));
        let rows = (tile(y0.max(0.0), grid.tiles.1), tile(y1.min(h), grid.tiles.1));
        let normal = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]);
        let next = |i: usize| pixels[(i + 1) % pixels.len()];
        let area: f64 = (0..pixels.len()).map(|i| pixels[i].perp_dot(next(i))).sum();
        let turn = area.signum();
        let edges = match area.is_finite() && area.abs() > 1e-9 * (hi - lo).length_squared() {
            true => (0..pixels.len()).map(|i| (pixels[i], (next(i) - pixels[i]) * turn)).collect(),
            false => Vec::new(),
        };
        Some(Self { bounds: (x0, y0, x1, y1), columns, rows, normal, d: normal.dot(triangle[0]), edges, hull })
    }

    /// The depths `(lo, hi)` the triangle can shade in tile `(tx, ty)` (see the module's
    /// argument); `None` where the footprint, widened by a pixel, misses the tile.
    fn depths(&self, grid: &Slicing, screen: &Screen, (tx, ty): (u32, u32)) -> Option<(f64, f64)> {
        let (x0, y0, x1, y1) = self.bounds;
        let t = grid.tile_px as f64;
        let rx = ((tx as f64 * t - TILE_PAD).max(x0), ((tx + 1) as f64 * t + TILE_PAD).min(x1));
        let ry = ((ty as f64 * t - TILE_PAD).max(y0), ((ty + 1) as f64 * t + TILE_PAD).min(y1));
        if rx.0 > rx.1 || ry.0 > ry.1 || self.misses(rx, ry) {
            return None;
        }
        let corners = [(rx.0, ry.0), (rx.1, ry.0), (rx.0, ry.1), (rx.1, ry.1)];
        let depths = corners.map(|c| self.d / self.normal.dot(screen.direction(c)));
        let finite = depths.iter().all(|z| z.is_finite() && *z > 0.0);
        let (lo, hi) = if finite {
            let (lo, hi) = depths.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| (a.min(z), b.max(z)));
            (lo.max(screen.clip.0), hi.min(screen.clip.1))
        } else {
            // The plane passes through the eye within R: depths are unbounded along it.
            screen.clip
        };
        (lo <= hi).then_some((lo, hi))
    }

    /// Whether the rectangle `rx × ry` lies wholly outside the polygon widened by a pixel in
    /// x and y (a point within a pixel of an inside point q has `cross(e, p − a)` at least
    /// `cross(e, q − a) − |e.x| − |e.y|`; widened a further 0.1 % for rounding).
    fn misses(&self, rx: (f64, f64), ry: (f64, f64)) -> bool {
        self.edges.iter().any(|&(a, e)| {
            // The rectangle's corner farthest to the edge's left.
            let c = DVec2::new(if e.y > 0.0 { rx.0 } else { rx.1 }, if e.x > 0.0 { ry.1 } else { ry.0 });
            e.perp_dot(c - a) < -(e.x.abs() + e.y.abs()) * 1.001
        })
    }
}
