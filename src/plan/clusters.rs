//! Clustered light lists: the view frustum split into screen tiles × depth slices, each
//! cluster listing the point and spot lights whose reach can touch it, so a fragment loops
//! over its cluster's lights only (the clustered forward shading of Olsson et al. 2012).
//!
//! **Grid.** Tiles of [`tile_side`] pixels (16 px at 1280×720), 24 slices
//! spaced exponentially in view depth over the depths the scene's geometry can have
//! ([`depth_range`]: its objects' bounding spheres, clamped to the near and far planes):
//! slice `k` holds depths in `[near (far/near)^(k/24), near (far/near)^((k+1)/24))`, so
//! every slice is as deep, relative to its distance, as the others; the first slice
//! reaches back to the eye and the last to infinity, so no point falls outside the grid.
//!
//! **Lookup** ([`ClusterGrid::cluster_of`], mirrored in the generated WGSL `cluster_cell`):
//! a point's cluster is its projection's tile and its view depth's slice, each clamped to
//! the grid.
//!
//! **Assignment** (conservative: no light that reaches a point may be missing from the
//! point's cluster). A light's reach is a sphere (its range, its error-bounded reach, or
//! unlimited). Its clusters are found in two steps: the tiles its sphere's projection can
//! cover and the slices its depth range spans (a box of clusters, O(clusters it touches));
//! then each cluster of the box is kept only if the sphere meets the cluster's view-space
//! bounding box (and, for a spot, its cone meets the box's bounding sphere). Both tests
//! are widened by a margin, so f32 rounding in the GPU's lookup, which may put a point on
//! a cluster boundary into its neighbour, still finds every light that reaches it.

use super::lights::{LightReach, spot_reaches_sphere};
use crate::lighting::f64::LightSet;
use crate::scene::Camera;
use glam::{DMat4, DVec3};

/// Depth slices of the grid.
pub const CLUSTER_SLICES: u32 = 24;

/// Relative widening of a cluster's bounds in the tests (covers f32 rounding in the
/// GPU's lookup and the box-of-corners approximation at the frustum's edges).
const MARGIN: f64 = 1e-3;

/// Tile side in pixels for an image of `width × height`: the power of two at or above
/// `√(width · height / 4096)`, within 8…128, so an image has about 2 000 to 4 000 tiles
/// whatever its size (16 px at 1280×720: 80 × 45 tiles; 8 px at 640×360; 32 px at
/// 1920×1080). Measured on the floor of `shade bench lights` at 1280×720 under 1 024
/// lights, where 3.2 lights reach a pixel on average: 32 px tiles list 11.6 lights per
/// pixel, 16 px 8.3 and 8 px 6.7, for frames of 49.7, 40.1 and 38.9 ms (separate runs,
/// ±10 %); 8 px costs 3× the assignment time of 16 px for no faster frame.
pub fn tile_side(width: u32, height: u32) -> u32 {
    let side = ((width as f64 * height as f64 / 4096.0).sqrt().ceil() as u32).next_power_of_two();
    side.clamp(8, 128)
}

/// Clusters in the grid of a `width × height` image.
pub fn cluster_count(width: u32, height: u32) -> usize {
    let t = tile_side(width, height);
    width.div_ceil(t) as usize * height.div_ceil(t) as usize * CLUSTER_SLICES as usize
}

/// The view depths the slices span: from the nearest to the farthest point of the spheres
/// `(centre, radius)` bounding the scene's objects, clamped to `camera`'s near and far
/// planes; the near and far planes themselves where that leaves no depth (nothing in view).
/// Slicing only the depths geometry can have makes each slice thinner: a cluster then
/// spans less of the scene and lists fewer lights.
pub fn depth_range(camera: &Camera, spheres: &[(DVec3, f64)]) -> (f64, f64) {
    let forward = (camera.target - camera.eye).normalize();
    let (mut near, mut far) = (f64::INFINITY, f64::NEG_INFINITY);
    for (centre, radius) in spheres {
        let z = (*centre - camera.eye).dot(forward);
        near = near.min(z - radius);
        far = far.max(z + radius);
    }
    let (near, far) = (near.max(camera.near), far.min(camera.far));
    if near < far && near.is_finite() && far.is_finite() { (near, far) } else { (camera.near, camera.far) }
}

/// The cluster grid of one frame and its light lists.
#[derive(Clone, Debug, PartialEq)]
pub struct ClusterGrid {
    /// Tiles across and down.
    pub tiles: (u32, u32),
    /// Depth slices.
    pub slices: u32,
    /// Tile side in pixels.
    pub tile_px: u32,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// The camera's world → clip matrix.
    pub view_proj: DMat4,
    /// The camera's eye and unit forward direction (view depth = `(x − eye)·forward`).
    pub eye: DVec3,
    /// Unit forward direction.
    pub forward: DVec3,
    /// The view depths the slices span (see [`depth_range`]).
    pub near: f64,
    /// The far end of the sliced depths.
    pub far: f64,
    /// Per cluster: `[offset, points, spots, shadowed]` — its lights are `indices[offset..]`,
    /// `points` point-light indices then `spots` spot-light indices, each ascending;
    /// `shadowed` packs how many of each cast shadows (points in the low 16 bits).
    pub cells: Vec<[u32; 4]>,
    /// Every cluster's light indices, one after the other.
    pub indices: Vec<u32>,
}

impl ClusterGrid {
    /// The grid of `camera` for a `width × height` image, sliced over view depths
    /// `depths` (near, far: see [`depth_range`]), with `set`'s lights assigned by their `reach`.
    pub fn new(
        camera: &Camera,
        (width, height): (u32, u32),
        depths: (f64, f64),
        set: &LightSet,
        reach: &LightReach,
    ) -> Self {
        let tile_px = tile_side(width, height);
        let tiles = (width.div_ceil(tile_px), height.div_ceil(tile_px));
        let mut grid = Self {
            tiles,
            slices: CLUSTER_SLICES,
            tile_px,
            size: (width, height),
            view_proj: camera.view_projection(width, height),
            eye: camera.eye,
            forward: (camera.target - camera.eye).normalize(),
            near: depths.0,
            far: depths.1,
            cells: Vec::new(),
            indices: Vec::new(),
        };
        let frustum = Frustum::of(camera, &grid);
        // Each light's clusters, as (cluster, light) pairs in light order; a stable counting
        // sort by cluster then gives every cluster its lights in ascending order.
        let mut touched = Vec::new();
        let mut point_pairs = Vec::new();
        for (i, light) in set.points.iter().enumerate() {
            grid.clusters_touched(&frustum, light.position, reach.points[i], &mut touched);
            point_pairs.extend(touched.iter().map(|&c| (c, i as u32)));
        }
        let mut spot_pairs = Vec::new();
        for (i, light) in set.spots.iter().enumerate() {
            grid.clusters_touched(&frustum, light.position, reach.spots[i], &mut touched);
            for &c in &touched {
                let (centre, radius) = frustum.cluster_sphere(&grid, c as usize);
                if spot_reaches_sphere(light, reach.spots[i], centre, radius) {
                    spot_pairs.push((c, i as u32));
                }
            }
        }
        grid.fill(&point_pairs, &spot_pairs, (set.shadowed_points as u32, set.shadowed_spots as u32));
        grid
    }

    /// Clusters in the grid.
    pub fn len(&self) -> usize {
        (self.tiles.0 * self.tiles.1 * self.slices) as usize
    }

    /// Whether the grid has no clusters (an empty image).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `ln(far/near) / slices`: the depth ratio of one slice, as a logarithm.
    pub fn slice_log(&self) -> f64 {
        (self.far / self.near).ln() / self.slices as f64
    }

    /// The slice of view depth `z` (clamped to the grid).
    pub fn slice_of(&self, z: f64) -> u32 {
        let s = ((z / self.near).ln() / self.slice_log()).floor();
        s.clamp(0.0, self.slices as f64 - 1.0) as u32
    }

    /// The cluster a world point falls in (its projection's tile, its depth's slice).
    pub fn cluster_of(&self, x: DVec3) -> usize {
        let clip = self.view_proj * x.extend(1.0);
        let (w, h) = (self.size.0 as f64, self.size.1 as f64);
        let px = (clip.x / clip.w * 0.5 + 0.5) * w;
        let py = (0.5 - clip.y / clip.w * 0.5) * h;
        let tile = |p: f64, n: u32| (p / self.tile_px as f64).floor().clamp(0.0, n as f64 - 1.0) as u32;
        let (tx, ty) = (tile(px, self.tiles.0), tile(py, self.tiles.1));
        let slice = self.slice_of((x - self.eye).dot(self.forward));
        ((slice * self.tiles.1 + ty) * self.tiles.0 + tx) as usize
    }

    /// The point and spot lights of cluster `c`.
    pub fn lights_of(&self, c: usize) -> (&[u32], &[u32]) {
        let [offset, points, spots, _] = self.cells[c];
        let (o, p, s) = (offset as usize, points as usize, spots as usize);
        (&self.indices[o..o + p], &self.indices[o + p..o + p + s])
    }

    /// Light evaluations over all clusters, and what evaluating every light would be.
    pub fn evaluations(&self, set: &LightSet) -> (u64, u64) {
        let listed = self.cells.iter().map(|c| (c[1] + c[2]) as u64).sum();
        (listed, self.len() as u64 * (set.points.len() + set.spots.len()) as u64)
    }

    /// Builds `cells` and `indices` from (cluster, light) pairs, each list in light order:
    /// a cluster's point lights then its spot lights, with the counts of those below
    /// `shadowed` (the shadowed lights come first in each kind).
    fn fill(&mut self, points: &[(u32, u32)], spots: &[(u32, u32)], shadowed: (u32, u32)) {
        let mut cells = vec![[0u32; 4]; self.len()];
        for &(c, i) in points {
            cells[c as usize][1] += 1;
            cells[c as usize][3] += u32::from(i < shadowed.0);
        }
        for &(c, i) in spots {
            cells[c as usize][2] += 1;
            cells[c as usize][3] += u32::from(i < shadowed.1) << 16;
        }
        let mut offset = 0;
        for cell in &mut cells {
            cell[0] = offset;
            offset += cell[1] + cell[2];
        }
        let mut cursor: Vec<u32> = cells.iter().map(|c| c[0]).collect();
        self.indices = vec![0; offset as usize];
        for &(c, i) in points.iter().chain(spots) {
            self.indices[cursor[c as usize] as usize] = i;
            cursor[c as usize] += 1;
        }
        self.cells = cells;
    }

    /// The clusters a sphere of `radius` around `centre` can touch (`radius` infinite: all),
    /// into `out` (cleared first).
    fn clusters_touched(&self, frustum: &Frustum, centre: DVec3, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        if radius <= 0.0 {
            return;
        }
        let c = frustum.to_view(centre);
        let r = radius * (1.0 + MARGIN);
        let (z0, z1) = (c.z - r, c.z + r);
        if z1 < self.near || z0 > self.far {
            return;
        }
        let slices = (self.slice_of(z0.max(self.near)), self.slice_of(z1.min(self.far)));
        let (xs, ys) = if radius.is_finite() && z0 > self.near {
            frustum.tile_box(self, c, r)
        } else {
            ((0, self.tiles.0 - 1), (0, self.tiles.1 - 1))
        };
        for s in slices.0..=slices.1 {
            for ty in ys.0..=ys.1 {
                for tx in xs.0..=xs.1 {
                    let k = (s * self.tiles.1 + ty) * self.tiles.0 + tx;
                    if !radius.is_finite() || frustum.sphere_meets(self, k as usize, c, r) {
                        out.push(k);
                    }
                }
            }
        }
    }
}

/// The camera's view space: x right, y up, z the view depth (forward), and the tangents
/// of the half fields of view.
struct Frustum {
    view: DMat4,
    tan_x: f64,
    tan_y: f64,
    /// Per tile column, the tangents `x/z` of its left and right edges.
    columns: Vec<(f64, f64)>,
    /// Per tile row, the tangents `y/z` of its lower and upper edges.
    rows: Vec<(f64, f64)>,
    /// The slices' boundary depths: 0, the inner boundaries, ∞ (the first and last slices
    /// reach to the eye and past the far plane, as the lookup clamps every depth into the grid).
    depths: Vec<f64>,
}

impl Frustum {
    fn of(camera: &Camera, grid: &ClusterGrid) -> Self {
        let tan_y = (camera.fov_y_deg.to_radians() / 2.0).tan();
        let (w, h) = (grid.size.0 as f64, grid.size.1 as f64);
        let tan_x = tan_y * w / h;
        let t = grid.tile_px as f64;
        // Pixel edges to tangents: ndc x = 2p/w − 1 (right), ndc y = 1 − 2p/h (up).
        let nx = |p: f64| ((p / w) * 2.0 - 1.0) * tan_x;
        let ny = |p: f64| (1.0 - (p / h) * 2.0) * tan_y;
        let columns = (0..grid.tiles.0).map(|i| (nx(i as f64 * t), nx(((i + 1) as f64 * t).min(w)))).collect();
        let rows = (0..grid.tiles.1).map(|j| (ny(((j + 1) as f64 * t).min(h)), ny(j as f64 * t))).collect();
        let z = |k: u32| grid.near * (grid.slice_log() * k as f64).exp();
        let mut depths: Vec<f64> = (0..=grid.slices).map(z).collect();
        depths[0] = 0.0;
        depths[grid.slices as usize] = f64::INFINITY;
        Self { view: camera.view(), tan_x, tan_y, columns, rows, depths }
    }

    /// Cluster `k`'s tile column, row and slice.
    fn coordinates(grid: &ClusterGrid, k: usize) -> (usize, usize, usize) {
        let (tx, ty) = (grid.tiles.0 as usize, grid.tiles.1 as usize);
        (k % tx, (k / tx) % ty, k / (tx * ty))
    }

    /// A world point in view space with z the (positive) view depth.
    fn to_view(&self, p: DVec3) -> DVec3 {
        let v = self.view.transform_point3(p);
        DVec3::new(v.x, v.y, -v.z)
    }

    /// The tiles the projection of the view-space sphere `(c, r)` can cover (it lies wholly
    /// in front of the near plane): x/z and y/z over the box around the sphere.
    fn tile_box(&self, grid: &ClusterGrid, c: DVec3, r: f64) -> ((u32, u32), (u32, u32)) {
        let (z0, z1) = (c.z - r, c.z + r);
        let ratio = |a: f64| [a / z0, a / z1];
        let bounds = |lo: f64, hi: f64| {
            let v = [ratio(lo), ratio(hi)].concat();
            (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max))
        };
        let (x0, x1) = bounds(c.x - r, c.x + r);
        let (y0, y1) = bounds(c.y - r, c.y + r);
        let (w, h) = (grid.size.0 as f64, grid.size.1 as f64);
        let t = grid.tile_px as f64;
        let tile = |p: f64, n: u32| (p / t).floor().clamp(0.0, n as f64 - 1.0) as u32;
        // ndc x = (x/z)/tan_x → pixel (ndc·½ + ½)·w; ndc y up → pixel rows down.
        let px = |ndc: f64| (ndc * 0.5 + 0.5) * w;
        let py = |ndc: f64| (0.5 - ndc * 0.5) * h;
        let xs = (tile(px(x0 / self.tan_x), grid.tiles.0), tile(px(x1 / self.tan_x), grid.tiles.0));
        let ys = (tile(py(y1 / self.tan_y), grid.tiles.1), tile(py(y0 / self.tan_y), grid.tiles.1));
        (xs, ys)
    }

    /// The view-space bounding box of cluster `k`, widened by the margin.
    fn cluster_box(&self, grid: &ClusterGrid, k: usize) -> (DVec3, DVec3) {
        let (i, j, s) = Self::coordinates(grid, k);
        let ((x0, x1), (y0, y1)) = (self.columns[i], self.rows[j]);
        let (z0, z1) = (self.depths[s], self.depths[s + 1]);
        let z1f = if z1.is_finite() { z1 } else { grid.far };
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for &zz in &[z0, z1f] {
            for &xx in &[x0, x1] {
                for &yy in &[y0, y1] {
                    let p = DVec3::new(xx * zz, yy * zz, zz);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        // The last slice ends at `far`: no point drawn lies deeper (the grid's depths bound
        // the geometry, and the far plane clips). The box stays finite, so its padding and
        // bounding sphere keep their precision.
        let pad = (hi - lo).abs() * MARGIN + DVec3::splat(1e-12 * grid.far);
        (lo - pad, hi + pad)
    }

    /// Whether the view-space sphere `(c, r)` can meet cluster `k`: it meets the cluster's
    /// box, and lies within `r` of each of the four planes through the eye that bound the
    /// tile (the box of a tile's frustum piece is sheared wide off the axis; the planes are
    /// not). Both tests are conservative, so both passing is.
    fn sphere_meets(&self, grid: &ClusterGrid, k: usize, c: DVec3, r: f64) -> bool {
        let (lo, hi) = self.cluster_box(grid, k);
        let nearest = c.clamp(lo, hi);
        if (nearest - c).length_squared() > r * r {
            return false;
        }
        let ((x0, x1), (y0, y1)) = self.tile_tangents(grid, k);
        // Signed distance of c inside the plane `a = t z` (a = x or y), with `sign` = 1 for
        // the lower plane (inside: a ≥ t z), −1 for the upper.
        let inside = |a: f64, t: f64, sign: f64| sign * (a - t * c.z) / (1.0 + t * t).sqrt() >= -r;
        inside(c.x, x0, 1.0) && inside(c.x, x1, -1.0) && inside(c.y, y0, 1.0) && inside(c.y, y1, -1.0)
    }

    /// The tangents `x/z` and `y/z` that bound cluster `k`'s tile (x right, y up), each
    /// interval widened by the margin.
    fn tile_tangents(&self, grid: &ClusterGrid, k: usize) -> ((f64, f64), (f64, f64)) {
        let (i, j, _) = Self::coordinates(grid, k);
        let widen = |(a, b): (f64, f64)| (a - (b - a) * MARGIN, b + (b - a) * MARGIN);
        (widen(self.columns[i]), widen(self.rows[j]))
    }

    /// Cluster `k`'s bounding sphere in world space (for the spot-cone test).
    fn cluster_sphere(&self, grid: &ClusterGrid, k: usize) -> (DVec3, f64) {
        let (lo, hi) = self.cluster_box(grid, k);
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let v = DVec3::new(centre.x, centre.y, -centre.z);
        (self.view.inverse().transform_point3(v), radius)
    }
}
