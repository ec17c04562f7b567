//! Clustered light lists: the view frustum split into screen tiles × depth slices, each
//! cluster listing the point and spot lights whose reach can touch it, so a fragment loops
//! over its cluster's lights only (the clustered forward shading of Olsson et al. 2012).
//!
//! **Grid.** Tiles of [`tile_side`] pixels (64 from 1280×720 up, 32 below), 24 slices
//! spaced exponentially in view depth between the camera's near and far planes: slice
//! `k` holds depths in `[near (far/near)^(k/24), near (far/near)^((k+1)/24))`, so every
//! slice is as deep, relative to its distance, as the others.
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

/// Tile side in pixels for an image of `width × height`: 64 at 1280×720 and above
/// (20 × 12 tiles), 32 below, so a tile holds a few thousand pixels either way.
pub fn tile_side(width: u32, height: u32) -> u32 {
    if width as u64 * height as u64 >= 1280 * 720 { 64 } else { 32 }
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
    /// Near and far clip distances.
    pub near: f64,
    /// Far clip distance.
    pub far: f64,
    /// Per cluster: `[offset, points, spots, shadowed]` — its lights are `indices[offset..]`,
    /// `points` point-light indices then `spots` spot-light indices, each ascending;
    /// `shadowed` packs how many of each cast shadows (points in the low 16 bits).
    pub cells: Vec<[u32; 4]>,
    /// Every cluster's light indices, one after the other.
    pub indices: Vec<u32>,
}

impl ClusterGrid {
    /// The grid of `camera` for a `width × height` image, with `set`'s lights assigned by
    /// their `reach`.
    pub fn new(camera: &Camera, width: u32, height: u32, set: &LightSet, reach: &LightReach) -> Self {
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
            near: camera.near,
            far: camera.far,
            cells: Vec::new(),
            indices: Vec::new(),
        };
        let frustum = Frustum::of(camera, width, height);
        let count = grid.len();
        let mut points: Vec<Vec<u32>> = vec![Vec::new(); count];
        let mut spots: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (i, light) in set.points.iter().enumerate() {
            for c in grid.clusters_touched(&frustum, light.position, reach.points[i]) {
                points[c].push(i as u32);
            }
        }
        for (i, light) in set.spots.iter().enumerate() {
            for c in grid.clusters_touched(&frustum, light.position, reach.spots[i]) {
                let (centre, radius) = frustum.cluster_sphere(&grid, c);
                if spot_reaches_sphere(light, reach.spots[i], centre, radius) {
                    spots[c].push(i as u32);
                }
            }
        }
        for (p, s) in points.iter().zip(&spots) {
            let shadowed_p = p.iter().filter(|&&i| (i as usize) < set.shadowed_points).count() as u32;
            let shadowed_s = s.iter().filter(|&&i| (i as usize) < set.shadowed_spots).count() as u32;
            grid.cells.push([
                grid.indices.len() as u32,
                p.len() as u32,
                s.len() as u32,
                shadowed_p | (shadowed_s << 16),
            ]);
            grid.indices.extend_from_slice(p);
            grid.indices.extend_from_slice(s);
        }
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

    /// The clusters a sphere of `radius` around `centre` can touch (`radius` infinite: all).
    fn clusters_touched(&self, frustum: &Frustum, centre: DVec3, radius: f64) -> Vec<usize> {
        let mut out = Vec::new();
        if radius <= 0.0 {
            return out;
        }
        let c = frustum.to_view(centre);
        let r = radius * (1.0 + MARGIN);
        let (z0, z1) = (c.z - r, c.z + r);
        if z1 < self.near || z0 > self.far {
            return out;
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
                    let k = ((s * self.tiles.1 + ty) * self.tiles.0 + tx) as usize;
                    if !radius.is_finite() || frustum.sphere_meets(self, k, c, r) {
                        out.push(k);
                    }
                }
            }
        }
        out
    }
}

/// The camera's view space: x right, y up, z the view depth (forward), and the tangents
/// of the half fields of view.
struct Frustum {
    view: DMat4,
    tan_x: f64,
    tan_y: f64,
}

impl Frustum {
    fn of(camera: &Camera, width: u32, height: u32) -> Self {
        let tan_y = (camera.fov_y_deg.to_radians() / 2.0).tan();
        Self { view: camera.view(), tan_x: tan_y * width as f64 / height as f64, tan_y }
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
        let k = k as u32;
        let (tx, ty, s) = (k % grid.tiles.0, (k / grid.tiles.0) % grid.tiles.1, k / (grid.tiles.0 * grid.tiles.1));
        let (w, h) = (grid.size.0 as f64, grid.size.1 as f64);
        let t = grid.tile_px as f64;
        // The tile's edges in ndc (x right, y up), and the slice's depths.
        let nx = |p: f64| (p / w) * 2.0 - 1.0;
        let ny = |p: f64| 1.0 - (p / h) * 2.0;
        let (x0, x1) = (nx(tx as f64 * t), nx(((tx + 1) as f64 * t).min(w)));
        let (y1, y0) = (ny(ty as f64 * t), ny(((ty + 1) as f64 * t).min(h)));
        let z = |k: u32| grid.near * (grid.slice_log() * k as f64).exp();
        let (z0, z1) = (if s == 0 { 0.0 } else { z(s) }, if s + 1 == grid.slices { f64::INFINITY } else { z(s + 1) });
        let z1f = if z1.is_finite() { z1 } else { grid.far };
        let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for &zz in &[z0.max(grid.near * 0.0), z1f] {
            for &xx in &[x0, x1] {
                for &yy in &[y0, y1] {
                    let p = DVec3::new(xx * self.tan_x * zz, yy * self.tan_y * zz, zz);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        // The first and last slices reach to the eye and past the far plane: the lookup
        // clamps every depth into the grid.
        if !z1.is_finite() {
            hi.z = f64::INFINITY;
        }
        let pad = (hi - lo).abs().min(DVec3::splat(1e300)) * MARGIN + DVec3::splat(1e-12 * grid.far);
        (lo - pad, hi + pad)
    }

    /// Whether the view-space sphere `(c, r)` meets cluster `k`'s box.
    fn sphere_meets(&self, grid: &ClusterGrid, k: usize, c: DVec3, r: f64) -> bool {
        let (lo, hi) = self.cluster_box(grid, k);
        let nearest = c.clamp(lo, hi);
        (nearest - c).length_squared() <= r * r
    }

    /// Cluster `k`'s bounding sphere in world space (for the spot-cone test).
    fn cluster_sphere(&self, grid: &ClusterGrid, k: usize) -> (DVec3, f64) {
        let (lo, hi) = self.cluster_box(grid, k);
        let hi = DVec3::new(hi.x, hi.y, hi.z.min(grid.far * (1.0 + MARGIN)));
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let v = DVec3::new(centre.x, centre.y, -centre.z);
        (self.view.inverse().transform_point3(v), radius)
    }
}
