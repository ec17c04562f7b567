//! Clustered light lists: the view frustum split into screen tiles × depth slices, each
//! cluster listing the point and spot lights whose reach can touch it, so a fragment loops
//! over its cluster's lights only (the clustered forward shading of Olsson et al. 2012).
//!
//! **Grid.** Tiles of [`tile_side`] pixels (4 px at 1280×720, 2 px for small lights), 24 slices
//! spaced exponentially in view depth over the depths the scene's geometry can have
//! ([`depth_range`]: its objects' bounding spheres, clamped to the near and far planes):
//! slice `k` holds depths in `[near (far/near)^(k/24), near (far/near)^((k+1)/24))`, so
//! every slice is as deep, relative to its distance, as the others; the first slice
//! reaches back to the eye and the last to infinity, so no point falls outside the grid.
//!
//! **Occupied clusters only** ([`Occupancy`]): a cluster holds the view depths at which the
//! frame's geometry can be shaded in it, and is tested against lights over those depths only;
//! a cluster no geometry reaches lists nothing and is not stored. Each tile keeps the mask of
//! its occupied slices (24 bits) and the index of its first occupied cluster; its occupied
//! clusters follow in slice order. So the grid's memory follows the geometry, not the tiles ×
//! slices.
//!
//! **Lookup** ([`ClusterGrid::cluster_of`], mirrored in the generated WGSL `cluster_cell`):
//! a point's cluster is its projection's tile and its view depth's slice, each clamped to
//! the grid; its cell is the tile's first plus the occupied slices below its own (a
//! population count), none where its slice is not occupied.
//!
//! **Assignment** (conservative: no light that reaches a point may be missing from the
//! point's cluster). A light's reach is a sphere (its range, its error-bounded reach, or
//! unlimited). Its clusters are found in two steps: the tiles its sphere's projection can
//! cover and the slices its depth range spans (a box of clusters, O(clusters it touches));
//! then each cluster of the box is kept only if the sphere meets the cluster's view-space
//! bounding box (and, for a spot, its cone meets the box's bounding sphere). Both tests
//! are widened by a margin, so f32 rounding in the GPU's lookup, which may put a point on
//! a cluster boundary into its neighbour, still finds every light that reaches it.

use super::gpu_lists::GpuLists;
use super::lights::{LightReach, spot_reaches_sphere};
use super::occupancy::{Drawn, Occupancy, Slicing};
use super::reach::GROUP_TILES;

const _: () = assert!(CLUSTER_SLICES <= 31, "a tile's occupied slices are a 32-bit mask");
use crate::lighting::f64::LightSet;
use crate::scene::Camera;
use glam::{DMat4, DVec3};
use rayon::prelude::*;

/// Depth slices of the grid.
pub const CLUSTER_SLICES: u32 = 24;

/// Relative widening of a cluster's bounds in the tests (covers f32 rounding in the
/// GPU's lookup and the box-of-corners approximation at the frustum's edges).
const MARGIN: f64 = 1e-3;

/// Tiles an image aims at (see [`tile_side`]).
pub const TILE_TARGET: f64 = 65536.0;

/// Lights whose median reach projects under this many pixels get tiles of half the side
/// (see [`tile_side`]).
pub const FINE_REACH_PX: f64 = 8.0;

/// Tile side in pixels for an image of `width × height` whose lights' median reach projects
/// to `reach_px` pixels: the power of two at or above `√(width · height / TILE_TARGET)` (4 px
/// at 1280×720: 320 × 180 tiles), halved (to 2 px at least) where `reach_px` is under
/// [`FINE_REACH_PX`]. A cluster lists the lights that reach any point of its tile, so for
/// lights of reach r px a tile of side t lists about (t + 2r)² / (π r²) times what reaches a
/// pixel: near 1 for large lights, several times for small ones. Measured on the floor of
/// `shade bench lights` at 1280×720: under 1 024 lights of range 1 (~35 px) 4 px tiles list
/// 4.1 lights per pixel where 3.2 reach it, and 2 px tiles 3.7 for no faster frame; under
/// 99 856 lights of range 0.1 (~3.5 px) 4 px list 14.8 and 2 px 9.0 (3.3 reach), the frame
/// 620 → 450 ms.
pub fn tile_side(width: u32, height: u32, reach_px: f64) -> u32 {
    let side = ((width as f64 * height as f64 / TILE_TARGET).sqrt().ceil() as u32).next_power_of_two();
    let side = if reach_px < FINE_REACH_PX { side / 2 } else { side };
    side.clamp(2, 128)
}

/// The median over `set`'s lights with a finite reach whose centre is in view (inside the
/// frustum of `camera` for a `width × height` image) of that reach projected at the light's
/// view depth, in pixels: `reach · f / depth`, f = height / (2 tan(fov / 2)). Infinite where
/// no such light is in view.
pub fn median_reach_px(camera: &Camera, (width, height): (u32, u32), (set, reach): (&LightSet, &LightReach)) -> f64 {
    let forward = (camera.target - camera.eye).normalize();
    let view_proj = camera.view_projection(width, height);
    let f = height as f64 / (2.0 * (camera.fov_y_deg.to_radians() / 2.0).tan());
    let positions = set.points.iter().map(|l| l.position).chain(set.spots.iter().map(|l| l.position));
    let in_view = |p: DVec3| {
        let clip = view_proj * p.extend(1.0);
        clip.w > camera.near && clip.x.abs() <= clip.w && clip.y.abs() <= clip.w
    };
    let mut px: Vec<f64> = positions
        .zip(reach.points.iter().chain(&reach.spots))
        .filter(|&(p, r)| r.is_finite() && in_view(p))
        .map(|(p, r)| r * f / (p - camera.eye).dot(forward))
        .collect();
    if px.is_empty() {
        return f64::INFINITY;
    }
    let middle = px.len() / 2;
    *px.select_nth_unstable_by(middle, f64::total_cmp).1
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
    /// Per tile: `[first, occupied]` — the index of its first occupied cluster in `cells`, and
    /// the mask of its occupied slices (bit `s` for slice `s`).
    pub tile_cells: Vec<[u32; 2]>,
    /// Per occupied cluster, tile by tile and in slice order within a tile:
    /// `[offset, points, spots, shadowed]` — its lights are `indices[offset..]`, `points`
    /// point-light indices then `spots` spot-light indices, each ascending; `shadowed` packs
    /// how many of each cast shadows (points in the low 16 bits).
    pub cells: Vec<[u32; 4]>,
    /// Per occupied cluster: its index in the full grid (`(slice · tiles.1 + row) · tiles.0 +
    /// column`) and the view depths of its shaded points.
    pub occupied: Vec<(u32, (f64, f64))>,
    /// Every cluster's light indices, one after the other.
    pub indices: Vec<u32>,
    /// The slices' boundary depths ([`ClusterGrid::slice_depths`]).
    bounds: Vec<f64>,
    /// Where the lists are to be built on the GPU ([`ClusterGrid::assign_on_gpu`]): its
    /// input. `cells` and `indices` are then empty ([`ClusterGrid::cpu_lists`] builds them).
    pub gpu: Option<Box<GpuLists>>,
}

impl ClusterGrid {
    /// The grid of `camera` for a `width × height` image, sliced over view depths
    /// `depths` (near, far: see [`depth_range`]), its clusters where `objects` can be shaded
    /// ([`Occupancy`]), in tiles of `tile_px` ([`tile_side`]) and `slices` depth slices
    /// ([`CLUSTER_SLICES`]; 1: the tiled, 2-D, Forward+); no light assigned yet
    /// ([`ClusterGrid::assign`]).
    pub fn layout(
        camera: &Camera,
        (width, height): (u32, u32),
        depths: (f64, f64),
        objects: &[Drawn<'_>],
        (tile_px, slices): (u32, u32),
    ) -> Self {
        let slices = slices.clamp(1, CLUSTER_SLICES);
        let tiles = (width.div_ceil(tile_px), height.div_ceil(tile_px));
        let mut grid = Self {
            tiles,
            slices,
            tile_px,
            size: (width, height),
            view_proj: camera.view_projection(width, height),
            eye: camera.eye,
            forward: (camera.target - camera.eye).normalize(),
            near: depths.0,
            far: depths.1,
            tile_cells: Vec::new(),
            cells: Vec::new(),
            occupied: Vec::new(),
            indices: Vec::new(),
            bounds: Vec::new(),
            gpu: None,
        };
        let z = |k: u32| match k {
            0 => 0.0,
            k if k >= slices => f64::INFINITY,
            k => grid.near * (grid.slice_log() * k as f64).exp(),
        };
        grid.bounds = (0..=slices).map(z).collect();
        let slicing = Slicing {
            tiles: grid.tiles,
            tile_px: grid.tile_px,
            size: grid.size,
            bounds: grid.bounds.clone(),
            near: grid.near,
            log: grid.slice_log(),
        };
        let occupancy = Occupancy::new(&slicing, (camera.view(), camera.fov_y_deg), (camera.near, camera.far), objects);
        grid.occupy(&occupancy);
        grid
    }

    /// [`ClusterGrid::layout`], then `set`'s lights assigned by their `reach`.
    pub fn new(
        camera: &Camera,
        size: (u32, u32),
        depths: (f64, f64),
        lights: (&LightSet, &LightReach),
        objects: &[Drawn<'_>],
    ) -> Self {
        let tile_px = tile_side(size.0, size.1, median_reach_px(camera, size, lights));
        let mut grid = Self::layout(camera, size, depths, objects, (tile_px, CLUSTER_SLICES));
        grid.assign(camera, lights, super::MAX_CLUSTER_INDICES);
        grid
    }

    /// The tiles' masks and first cells, and the occupied clusters, from `occupancy` (its
    /// clusters in tile, then slice, order).
    fn occupy(&mut self, occupancy: &Occupancy) {
        let tile_count = self.tiles.0 * self.tiles.1;
        self.tile_cells = vec![[0, 0]; tile_count as usize];
        self.occupied = Vec::with_capacity(occupancy.clusters.len());
        for &(tile, slice, depths) in &occupancy.clusters {
            let entry = &mut self.tile_cells[tile as usize];
            if entry[1] == 0 {
                entry[0] = self.occupied.len() as u32;
            }
            entry[1] |= 1 << slice;
            self.occupied.push((slice * tile_count + tile, depths));
        }
    }

    /// Assigns `set`'s lights to the occupied clusters their `reach` can touch: lights with a
    /// range where their sphere meets a cluster, lights without one everywhere — or, under an
    /// error bound, where their cluster's group keeps them ([`super::reach`]). `false` (and
    /// nothing assigned) where the lists would pass `max_indices`.
    pub fn assign(&mut self, camera: &Camera, (set, reach): (&LightSet, &LightReach), max_indices: usize) -> bool {
        let frustum = Frustum::of(camera, self);
        let groups = reach.bound.map(|bound| Groups::of(self, &frustum, set, &bound));
        if groups.as_ref().is_some_and(|g| g.pairs() > max_indices) {
            return false;
        }
        // Each light's clusters, as (cell, light) pairs in light order; a stable counting
        // sort by cell then gives every cluster its lights in ascending order.
        let point_pairs = in_parallel(&set.points, |i, light, touched| match &groups {
            Some(g) if !reach.points[i].is_finite() => g.cells_keeping(false, i, touched),
            _ => self.clusters_touched(&frustum, light.position, reach.points[i], touched),
        });
        let spot_pairs = in_parallel(&set.spots, |i, light, touched| {
            match &groups {
                Some(g) if !reach.spots[i].is_finite() => g.cells_keeping(true, i, touched),
                _ => self.clusters_touched(&frustum, light.position, reach.spots[i], touched),
            }
            touched.retain(|&c| {
                let (centre, radius) = frustum.cluster_sphere(c as usize);
                spot_reaches_sphere(light, reach.spots[i], centre, radius)
            });
        });
        if point_pairs.len() + spot_pairs.len() > max_indices {
            return false;
        }
        self.fill(&point_pairs, &spot_pairs, (set.shadowed_points as u32, set.shadowed_spots as u32));
        true
    }

    /// Leaves the lists to the GPU (`shaders/assign.wgsl`): stores the assignment's input
    /// ([`GpuLists`]) instead of assigning. Only where every light has a range: `false` (and
    /// nothing stored) where some light reaches everywhere or falls under an error bound, or
    /// where the lists, with what the passes keep beside them in one binding, could pass
    /// `max_indices`; the CPU's [`ClusterGrid::assign`] decides those exactly.
    pub fn assign_on_gpu(
        &mut self,
        camera: &Camera,
        (set, reach): (&LightSet, &LightReach),
        max_indices: usize,
    ) -> bool {
        if reach.bound.is_some() || reach.points.iter().chain(&reach.spots).any(|r| !r.is_finite()) {
            return false;
        }
        self.gpu = self.gpu_lists(camera, (set, reach), max_indices).map(Box::new);
        self.gpu.is_some()
    }

    /// The input of this grid's assignment of `set` by `reach` (every reach finite) on the
    /// GPU, seen by `camera` ([`GpuLists`]); `None` where the capacity bound passes
    /// what one binding of `max_indices` u32s holds while the lists are written: two counts per
    /// cluster, the total and the longest lists, and per listed light its index and its cluster.
    fn gpu_lists(
        &self,
        camera: &Camera,
        (set, reach): (&LightSet, &LightReach),
        max_indices: usize,
    ) -> Option<GpuLists> {
        let max_indices = max_indices.checked_sub(2 * self.occupied.len() + 3)? / 2;
        let frustum = Frustum::of(camera, self);
        let occupied = self.occupied_table();
        let positions = set.points.iter().map(|l| l.position).chain(set.spots.iter().map(|l| l.position));
        let mut bound = 0usize;
        let n = set.points.len() + set.spots.len();
        let (mut lights, mut rows) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
        let mut items = 0u32;
        for (p, &r) in positions.zip(reach.points.iter().chain(&reach.spots)) {
            let c = frustum.to_view(p);
            let r = r * (1.0 + MARGIN);
            let (held, tiles) = self.candidates(&frustum, &occupied, c, r);
            bound = bound.saturating_add(held);
            lights.push([c.x as f32, c.y as f32, c.z as f32, r as f32]);
            // One work item per row of its tile box.
            let ((x0, x1), (y0, y1), span) = tiles.unwrap_or(((0, 0), (0, 0), 0));
            rows.push([x0 | x1 << 16, y0, items, span]);
            items = items.checked_add(if tiles.is_some() { y1 - y0 + 1 } else { 0 })?;
        }
        rows.push([0, 0, items, 0]);
        if bound > max_indices || self.tiles.0 > u16::MAX as u32 {
            return None;
        }
        let cone = |s: &crate::lighting::f64::SpotLight| {
            let axis = frustum.to_view(s.position + s.axis) - frustum.to_view(s.position);
            let cutoff = s.cos_cutoff.clamp(-1.0, 1.0).acos() * (1.0 + MARGIN) + MARGIN + super::gpu_lists::CONE_SLACK;
            [axis.x as f32, axis.y as f32, axis.z as f32, cutoff as f32]
        };
        let side = |s: &Sides| {
            let ((t0, t1), (n0, n1)) = (s.tangents, s.norms);
            [t0 as f32, t1 as f32, n0 as f32, n1 as f32]
        };
        // Rounded outwards: the f32 box holds the f64 one.
        let round = |v: DVec3, out: fn(f32) -> f32| [out(v.x as f32), out(v.y as f32), out(v.z as f32), 0.0];
        let boxes = frustum.boxes.iter().flat_map(|&(lo, hi)| [round(lo, f32::next_down), round(hi, f32::next_up)]);
        Some(GpuLists {
            camera: *camera,
            lights,
            cones: set.spots.iter().map(cone).collect(),
            sides: frustum.sides.0.iter().chain(&frustum.sides.1).map(side).collect(),
            boxes: boxes.collect(),
            rows,
            counts: (set.points.len() as u32, set.spots.len() as u32),
            shadowed: (set.shadowed_points as u32, set.shadowed_spots as u32),
            capacity: bound.saturating_add(bound / 4).saturating_add(1024).min(max_indices).max(1),
        })
    }

    /// How many clusters the view-space sphere `(c, r)` can be listed in, as the CPU bounds
    /// them: the tiles of its box times the slices its depths span, or the occupied clusters of
    /// those tiles (`occupied`, [`ClusterGrid::occupied_table`]) where fewer; and the box's
    /// columns, rows and slice mask (`None`: no cluster's depths).
    #[allow(clippy::type_complexity)]
    fn candidates(
        &self,
        frustum: &Frustum,
        occupied: &[u32],
        c: DVec3,
        r: f64,
    ) -> (usize, Option<((u32, u32), (u32, u32), u32)>) {
        let (z0, z1) = (c.z - r, c.z + r);
        if r <= 0.0 || z1 < self.near || z0 > self.far {
            return (0, None);
        }
        let ((x0, x1), (y0, y1)) = frustum.tile_box(self, c, r, (z0.max(self.near), z1));
        let slices = (self.slice_of(z0.max(self.near)), self.slice_of(z1.min(self.far)));
        let span = ((2u64 << slices.1) - (1u64 << slices.0)) as u32;
        let boxed = (x1 - x0 + 1) as usize * (y1 - y0 + 1) as usize * (slices.1 - slices.0 + 1) as usize;
        let row = self.tiles.0 as usize + 1;
        let at = |x: u32, y: u32| occupied[y as usize * row + x as usize] as usize;
        let held = at(x1 + 1, y1 + 1) + at(x0, y0) - at(x0, y1 + 1) - at(x1 + 1, y0);
        (boxed.min(held), Some(((x0, x1), (y0, y1), span)))
    }

    /// The summed-area table of the tiles' occupied clusters: entry `(x, y)` (of `tiles.0 + 1`
    /// across) counts those of the tiles left of column `x` and above row `y`.
    fn occupied_table(&self) -> Vec<u32> {
        let (w, h) = (self.tiles.0 as usize, self.tiles.1 as usize);
        let mut table = vec![0u32; (w + 1) * (h + 1)];
        for y in 0..h {
            let mut across = 0;
            for x in 0..w {
                across += self.tile_cells[y * w + x][1].count_ones();
                table[(y + 1) * (w + 1) + x + 1] = table[y * (w + 1) + x + 1] + across;
            }
        }
        table
    }

    /// The grid with its lists built on the CPU: itself where they are, else a copy assigned
    /// by [`ClusterGrid::assign`] (what the CPU rasteriser and the reports read; the GPU's
    /// lists are these, plus lights that add exact zeros).
    pub fn cpu_lists(&self, lights: (&LightSet, &LightReach)) -> std::borrow::Cow<'_, Self> {
        let Some(gpu) = &self.gpu else {
            return std::borrow::Cow::Borrowed(self);
        };
        let mut grid = Self { gpu: None, ..self.clone() };
        // Without a limit: the GPU's lists already fitted.
        grid.assign(&gpu.camera, lights, usize::MAX);
        std::borrow::Cow::Owned(grid)
    }

    /// The view depths slice `s` spans: the first reaches back to the eye (0) and the last
    /// to infinity, as the lookup clamps every depth into the grid.
    pub fn slice_depths(&self, s: u32) -> (f64, f64) {
        (self.bounds[s as usize], self.bounds[s as usize + 1])
    }

    /// Clusters in the full grid (tiles × slices), occupied or not.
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

    /// The cell of cluster `(tile, slice)` among the occupied ones (`None`: not occupied).
    pub fn cell(&self, tile: u32, slice: u32) -> Option<usize> {
        let [first, mask] = self.tile_cells[tile as usize];
        ((mask >> slice) & 1 == 1).then(|| (first + (mask & ((1 << slice) - 1)).count_ones()) as usize)
    }

    /// The cell a world point falls in (its projection's tile, its depth's slice), `None`
    /// where that cluster holds no geometry (and so no light).
    pub fn cluster_of(&self, x: DVec3) -> Option<usize> {
        let clip = self.view_proj * x.extend(1.0);
        let (w, h) = (self.size.0 as f64, self.size.1 as f64);
        let px = (clip.x / clip.w * 0.5 + 0.5) * w;
        let py = (0.5 - clip.y / clip.w * 0.5) * h;
        let tile = |p: f64, n: u32| (p / self.tile_px as f64).floor().clamp(0.0, n as f64 - 1.0) as u32;
        let (tx, ty) = (tile(px, self.tiles.0), tile(py, self.tiles.1));
        self.cell(ty * self.tiles.0 + tx, self.slice_of((x - self.eye).dot(self.forward)))
    }

    /// The point and spot lights of cell `c`.
    pub fn lights_of(&self, c: usize) -> (&[u32], &[u32]) {
        let [offset, points, spots, _] = self.cells[c];
        let (o, p, s) = (offset as usize, points as usize, spots as usize);
        (&self.indices[o..o + p], &self.indices[o + p..o + p + s])
    }

    /// The point and spot lights a fragment at world point `x` evaluates (none where its
    /// cluster holds no geometry).
    pub fn lights_at(&self, x: DVec3) -> (&[u32], &[u32]) {
        self.cluster_of(x).map_or((&[], &[]), |c| self.lights_of(c))
    }

    /// Light evaluations over the occupied clusters, and what evaluating every light there
    /// would be.
    pub fn evaluations(&self, set: &LightSet) -> (u64, u64) {
        let listed = self.cells.iter().map(|c| (c[1] + c[2]) as u64).sum();
        (listed, self.cells.len() as u64 * (set.points.len() + set.spots.len()) as u64)
    }

    /// What the GPU reads: every tile's `[first, occupied, 0, 0]`, then every cell.
    pub fn gpu_cells(&self) -> Vec<[u32; 4]> {
        let tiles = self.tile_cells.iter().map(|&[first, mask]| [first, mask, 0, 0]);
        tiles.chain(self.cells.iter().copied()).collect()
    }

    /// Builds `cells` and `indices` from (cell, light) pairs, each list in light order:
    /// a cluster's point lights then its spot lights, with the counts of those below
    /// `shadowed` (the shadowed lights come first in each kind).
    fn fill(&mut self, points: &[(u32, u32)], spots: &[(u32, u32)], shadowed: (u32, u32)) {
        let mut cells = vec![[0u32; 4]; self.occupied.len()];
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

    /// The occupied clusters (cells) a sphere of `radius` around `centre` can touch
    /// (`radius` infinite: all), into `out` (cleared first).
    fn clusters_touched(&self, frustum: &Frustum, centre: DVec3, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        if radius <= 0.0 {
            return;
        }
        if !radius.is_finite() {
            out.extend(0..self.occupied.len() as u32);
            return;
        }
        let c = frustum.to_view(centre);
        let r = radius * (1.0 + MARGIN);
        let (z0, z1) = (c.z - r, c.z + r);
        if z1 < self.near || z0 > self.far {
            return;
        }
        let slices = (self.slice_of(z0.max(self.near)), self.slice_of(z1.min(self.far)));
        // The part of the sphere in front of the near plane projects within the box of its
        // corners at depths near … z1: x/z is monotonic in x and in z for z > 0.
        let (xs, ys) = frustum.tile_box(self, c, r, (z0.max(self.near), z1));
        let span = ((2u64 << slices.1) - (1u64 << slices.0)) as u32;
        for ty in ys.0..=ys.1 {
            for tx in xs.0..=xs.1 {
                let tile = ty * self.tiles.0 + tx;
                let [first, mask] = self.tile_cells[tile as usize];
                let mut hit = mask & span;
                while hit != 0 {
                    let s = hit.trailing_zeros();
                    hit &= hit - 1;
                    let cell = first + (mask & ((1 << s) - 1)).count_ones();
                    if frustum.sphere_meets(cell as usize, (tx as usize, ty as usize), c, r) {
                        out.push(cell);
                    }
                }
            }
        }
    }
}

/// Lights per parallel task of [`ClusterGrid::assign`].
const LIGHTS_PER_TASK: usize = 1024;

/// The `(cell, light)` pairs of `lights`, in light order: `clusters(i, light, out)` puts
/// light `i`'s cells into `out` (cleared first); tasks of [`LIGHTS_PER_TASK`] lights in
/// parallel.
fn in_parallel<L: Sync>(lights: &[L], clusters: impl Fn(usize, &L, &mut Vec<u32>) + Sync) -> Vec<(u32, u32)> {
    let tasks: Vec<Vec<(u32, u32)>> = lights
        .par_chunks(LIGHTS_PER_TASK)
        .enumerate()
        .map(|(task, chunk)| {
            let (mut touched, mut pairs) = (Vec::new(), Vec::new());
            for (k, light) in chunk.iter().enumerate() {
                let i = task * LIGHTS_PER_TASK + k;
                touched.clear();
                clusters(i, light, &mut touched);
                pairs.extend(touched.iter().map(|&c| (c, i as u32)));
            }
            pairs
        })
        .collect();
    tasks.concat()
}

/// Clusters accounted together under an error bound: [`GROUP_TILES`]² tiles of one slice,
/// the box around their clusters, and which lights without a range each group keeps.
struct Groups {
    /// Per group, its cells.
    cells: Vec<Vec<u32>>,
    /// Per point light without a range, the groups that keep it.
    points: Vec<Vec<u32>>,
    /// Per spot light without a range, the groups that keep it.
    spots: Vec<Vec<u32>>,
}

impl Groups {
    fn of(grid: &ClusterGrid, frustum: &Frustum, set: &LightSet, bound: &super::reach::ErrorBound) -> Self {
        let mut index = std::collections::HashMap::<(u32, u32, u32), usize>::new();
        let mut cells: Vec<Vec<u32>> = Vec::new();
        let mut boxes: Vec<(DVec3, DVec3)> = Vec::new();
        for (c, &(k, _)) in grid.occupied.iter().enumerate() {
            let (tx, ty) = (k % grid.tiles.0, (k / grid.tiles.0) % grid.tiles.1);
            let key = (tx / GROUP_TILES, ty / GROUP_TILES, k / (grid.tiles.0 * grid.tiles.1));
            let g = *index.entry(key).or_insert_with(|| {
                cells.push(Vec::new());
                boxes.push((DVec3::INFINITY, DVec3::NEG_INFINITY));
                cells.len() - 1
            });
            cells[g].push(c as u32);
            let (lo, hi) = frustum.boxes[c];
            boxes[g] = (boxes[g].0.min(lo), boxes[g].1.max(hi));
        }
        let mut points = vec![Vec::new(); set.points.len()];
        let mut spots = vec![Vec::new(); set.spots.len()];
        for (g, &(lo, hi)) in boxes.iter().enumerate() {
            let distance = |p: DVec3| {
                let v = frustum.to_view(p);
                (v.clamp(lo, hi) - v).length()
            };
            let centre = frustum.world.transform_point3(((lo + hi) * 0.5) * DVec3::new(1.0, 1.0, -1.0));
            let radius = (hi - lo).length() * 0.5;
            let kept = bound.keep(set, distance, |i| super::lights::cone_meets(&set.spots[i], centre, radius));
            for (i, _) in set.points.iter().enumerate().filter(|(i, l)| l.range <= 0.0 && kept.points[*i]) {
                points[i].push(g as u32);
            }
            for (i, _) in set.spots.iter().enumerate().filter(|(i, l)| l.range <= 0.0 && kept.spots[*i]) {
                spots[i].push(g as u32);
            }
        }
        Self { cells, points, spots }
    }

    /// The (cell, light) pairs the groups' lists would hold.
    fn pairs(&self) -> usize {
        let count = |lights: &[Vec<u32>]| -> usize {
            lights.iter().map(|groups| groups.iter().map(|&g| self.cells[g as usize].len()).sum::<usize>()).sum()
        };
        count(&self.points) + count(&self.spots)
    }

    /// The cells whose group keeps light `i` (a spot where `spot`), into `out` (cleared first),
    /// ascending.
    fn cells_keeping(&self, spot: bool, i: usize, out: &mut Vec<u32>) {
        out.clear();
        let groups = if spot { &self.spots[i] } else { &self.points[i] };
        out.extend(groups.iter().flat_map(|&g| self.cells[g as usize].iter().copied()));
        out.sort_unstable();
    }
}

/// The camera's view space: x right, y up, z the view depth (forward), and the tangents
/// of the half fields of view.
struct Frustum {
    view: DMat4,
    /// View → world.
    world: DMat4,
    tan_x: f64,
    tan_y: f64,
    /// Per tile column, the tangents `x/z` of its left and right edges.
    columns: Vec<(f64, f64)>,
    /// Per tile row, the tangents `y/z` of its lower and upper edges.
    rows: Vec<(f64, f64)>,
    /// Per occupied cluster, its view-space box ([`Frustum::cluster_box`]).
    boxes: Vec<(DVec3, DVec3)>,
    /// Per tile column and per tile row, the planes through the eye that bound it
    /// ([`Frustum::sides`]).
    sides: (Vec<Sides>, Vec<Sides>),
}

/// The two planes `a = t z` (a = x for a tile column, y for a row) that bound a tile column or
/// row, their tangents widened by the margin: `(t₀, t₁)` and `√(1 + t²)` of each, which turns
/// `a − t z` into a distance.
#[derive(Clone, Copy, Debug)]
struct Sides {
    tangents: (f64, f64),
    norms: (f64, f64),
}

impl Sides {
    fn of((a, b): (f64, f64)) -> Self {
        let tangents = (a - (b - a) * MARGIN, b + (b - a) * MARGIN);
        let norm = |t: f64| (1.0 + t * t).sqrt();
        Self { tangents, norms: (norm(tangents.0), norm(tangents.1)) }
    }

    /// Whether the sphere of radius `r` around `(a, z)` (a = its x or y) reaches inside both
    /// planes: its signed distance inside the lower (`a ≥ t₀ z`) and the upper (`a ≤ t₁ z`)
    /// at least `−r`.
    fn hold(&self, a: f64, z: f64, r: f64) -> bool {
        let ((t0, t1), (n0, n1)) = (self.tangents, self.norms);
        (a - t0 * z) / n0 >= -r && -(a - t1 * z) / n1 >= -r
    }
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
        let view = camera.view();
        let columns: Vec<(f64, f64)> = columns;
        let rows: Vec<(f64, f64)> = rows;
        let sides = (columns.iter().map(|&c| Sides::of(c)).collect(), rows.iter().map(|&r| Sides::of(r)).collect());
        let mut frustum = Self { view, world: view.inverse(), tan_x, tan_y, columns, rows, boxes: Vec::new(), sides };
        frustum.boxes = (0..grid.occupied.len()).into_par_iter().map(|c| frustum.cluster_box(grid, c)).collect();
        frustum
    }

    /// Cell `c`'s tile column, row and slice.
    fn coordinates(grid: &ClusterGrid, c: usize) -> (usize, usize, usize) {
        let k = grid.occupied[c].0 as usize;
        let (tx, ty) = (grid.tiles.0 as usize, grid.tiles.1 as usize);
        (k % tx, (k / tx) % ty, k / (tx * ty))
    }

    /// A world point in view space with z the (positive) view depth.
    fn to_view(&self, p: DVec3) -> DVec3 {
        let v = self.view.transform_point3(p);
        DVec3::new(v.x, v.y, -v.z)
    }

    /// The tiles the projection of the view-space sphere `(c, r)` can cover at view depths
    /// `z0 … z1` (z0 > 0: the part in front of the near plane): x/z and y/z at the corners of
    /// the box around it over those depths.
    fn tile_box(&self, grid: &ClusterGrid, c: DVec3, r: f64, (z0, z1): (f64, f64)) -> ((u32, u32), (u32, u32)) {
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

    /// The view-space bounding box of cell `c`'s shaded points (its tile's frustum between
    /// the depths its geometry occupies, [`Occupancy`]), widened by the margin.
    fn cluster_box(&self, grid: &ClusterGrid, c: usize) -> (DVec3, DVec3) {
        let (i, j, _) = Self::coordinates(grid, c);
        let ((x0, x1), (y0, y1)) = (self.columns[i], self.rows[j]);
        let (z0, z1) = grid.occupied[c].1;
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

    /// Whether the view-space sphere `(c, r)` can meet cluster `k` of tile column and row
    /// `(i, j)`: it meets the cluster's box, and lies within `r` of each of the four planes
    /// through the eye that bound the tile (the box of a tile's frustum piece is sheared wide
    /// off the axis; the planes are not). Both tests are conservative, so both passing is.
    fn sphere_meets(&self, k: usize, (i, j): (usize, usize), c: DVec3, r: f64) -> bool {
        let (lo, hi) = self.boxes[k];
        let nearest = c.clamp(lo, hi);
        if (nearest - c).length_squared() > r * r {
            return false;
        }
        self.sides.0[i].hold(c.x, c.z, r) && self.sides.1[j].hold(c.y, c.z, r)
    }

    /// Cluster `k`'s bounding sphere in world space (for the spot-cone test).
    fn cluster_sphere(&self, k: usize) -> (DVec3, f64) {
        let (lo, hi) = self.boxes[k];
        let centre = (lo + hi) * 0.5;
        let radius = (hi - lo).length() * 0.5;
        let v = DVec3::new(centre.x, centre.y, -centre.z);
        (self.world.transform_point3(v), radius)
    }
}
