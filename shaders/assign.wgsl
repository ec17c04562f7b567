// Cluster assignment on the GPU: the twin of ClusterGrid::assign's ranged path
// (src/plan/clusters.rs; its input from src/plan/gpu_lists.rs). Five passes:
//   count_lists   per row of a light's tile box: every occupied cluster there its reach
//                 sphere (and a spot's cone) meets, counted per cluster and kind;
//   offset_lists  one workgroup: each cluster's first index (an exclusive scan of the
//                 counts), its record [offset, points, spots, 0], the total and the longest
//                 point and spot lists;
//   write_lists   per row again: the same clusters, the light's index appended to each list
//                 (in the order the atomics give, into the scratch after the counts, with
//                 its cluster);
//   rank_lists    per index: its place in its list sorted ascending (the lights in it below
//                 it), so the lists are in the CPU's order and the sums the CPU-assigned
//                 frame's; every invocation's loop is one list long (lavapipe ends an
//                 invocation's loops after 65 535 iterations in all, see `visit`);
//   order_lists   per cluster: how many of its points and spots cast shadows.

struct Assign {
    tiles: vec2<u32>,
    cells: u32,          // occupied clusters
    items: u32,          // work items: one per row of a light's tile box
    points: u32,
    spots: u32,
    shadowed_points: u32,
    shadowed_spots: u32,
    capacity: u32,       // light indices `indices` holds
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> assign: Assign;
// Points then spots: view-space centre (x, y, depth) and reach (widened by the margin).
@group(0) @binding(1) var<storage, read> lights: array<vec4<f32>>;
// Per spot: view-space unit axis, cutoff angle in radians (widened).
@group(0) @binding(2) var<storage, read> cones: array<vec4<f32>>;
// Per tile column, then per tile row: side tangents t0, t1 and their norms sqrt(1 + t²).
@group(0) @binding(3) var<storage, read> sides: array<vec4<f32>>;
// Per occupied cluster: its view-space box's low, then high corner.
@group(0) @binding(4) var<storage, read> boxes: array<vec4<f32>>;
// The fragment shader's cluster_cells: per tile [first, occupied mask] (written by the CPU),
// then per occupied cluster [offset, points, spots, shadowed] (written here).
@group(0) @binding(5) var<storage, read_write> cells: array<vec4<u32>>;
// Two per cluster (points, spots): counts, then cursors; then the total and the longest point
// and spot lists (read back: a fragment loops over them); then the lists as written,
// unordered, and each slot's cluster (`scratch`).
@group(0) @binding(6) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> indices: array<u32>;
// Per light, its tile box (by the CPU, Frustum::tile_box): [first column | last column << 16,
// first row, first work item, slice mask]; one entry more, whose item is the total.
@group(0) @binding(8) var<storage, read> rows: array<vec4<u32>>;

// ASSIGN_GROUP and SCAN_GROUP come first, from src/plan/gpu_lists.rs.

// The item of a 1-D workload dispatched as x × y workgroups of ASSIGN_GROUP.
fn item(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.y * groups.x * ASSIGN_GROUP + id.x;
}

// The light whose rows hold work item `w`: the last whose first item is at most w (lights
// with no rows share their first item with the next one).
fn light_of(w: u32) -> u32 {
    var lo = 0u;
    var hi = assign.points + assign.spots - 1u;
    while lo < hi {
        let mid = (lo + hi + 1u) / 2u;
        if rows[mid].z <= w {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    return lo;
}

// Whether the sphere (c, r) lies within r of both side planes a = t0 z and a = t1 z
// (twin of Sides::hold).
fn holds(s: vec4<f32>, a: f32, z: f32, r: f32) -> bool {
    return (a - s.x * z) / s.z >= -r && -(a - s.y * z) / s.w >= -r;
}

// Whether the sphere (c, r) can meet cluster k of tile column i, row j (twin of
// Frustum::sphere_meets): it meets the cluster's box, and the tile's four side planes.
fn sphere_meets(k: u32, i: u32, j: u32, c: vec3<f32>, r: f32) -> bool {
    let nearest = clamp(c, boxes[2u * k].xyz, boxes[2u * k + 1u].xyz);
    let d = nearest - c;
    if dot(d, d) > r * r {
        return false;
    }
    return holds(sides[i], c.x, c.z, r) && holds(sides[assign.tiles.x + j], c.y, c.z, r);
}

// Whether spot s at c can light cluster k's bounding sphere (twin of spot_reaches_sphere):
// the sphere within reach, and its angle from the axis, less its angular radius, within the
// cutoff. The angle by atan2, exact near the axis where acos is not.
fn cone_meets(s: u32, c: vec3<f32>, r: f32, k: u32) -> bool {
    let lo = boxes[2u * k].xyz;
    let hi = boxes[2u * k + 1u].xyz;
    let centre = (lo + hi) * 0.5;
    let radius = length(hi - lo) * 0.5 * (1.0 + 1e-4);
    let to = centre - c;
    let d = length(to);
    if d - radius >= r {
        return false;
    }
    if d <= radius {
        return true;
    }
    let cone = cones[s];
    let angle = atan2(length(cross(to, cone.xyz)), dot(to, cone.xyz));
    return angle - asin(min(radius / d, 1.0)) <= cone.w;
}

// Where slot j of the lists is held while they are written, unordered, past the counts, the
// total and the longest lists; the slot's cluster `capacity` entries later.
fn scratch(j: u32) -> u32 {
    return 2u * assign.cells + 3u + j;
}

// Work item w's clusters, one row of its light's tile box: counted (write = false) or the
// light's index appended (write = true). One row per item keeps an invocation's loops short:
// lavapipe (Mesa 22.3) ends an invocation's loops after 65 535 iterations in all.
fn visit(w: u32, write: bool) {
    let i = light_of(w);
    let light = lights[i];
    let c = light.xyz;
    let r = light.w;
    let spot = i >= assign.points;
    let kind = select(0u, 1u, spot);
    let local = select(i, i - assign.points, spot);
    let tiles = rows[i];
    let ty = tiles.y + (w - tiles.z);
    let span = tiles.w;
    let x0 = tiles.x & 0xffffu;
    let x1 = tiles.x >> 16u;
    for (var tx = x0; tx <= x1; tx++) {
        let tile = cells[ty * assign.tiles.x + tx];
        var hit = tile.y & span;
        while hit != 0u {
            let s = firstTrailingBit(hit);
            hit &= hit - 1u;
            let k = tile.x + countOneBits(tile.y & ((1u << s) - 1u));
            if sphere_meets(k, tx, ty, c, r) && (!spot || cone_meets(local, c, r, k)) {
                if write {
                    let slot = atomicAdd(&counts[2u * k + kind], 1u);
                    if slot < assign.capacity {
                        atomicStore(&counts[scratch(slot)], local);
                        atomicStore(&counts[scratch(assign.capacity + slot)], k);
                    }
                } else {
                    atomicAdd(&counts[2u * k + kind], 1u);
                }
            }
        }
    }
}

@compute @workgroup_size(ASSIGN_GROUP)
fn count_lists(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = item(id, groups);
    if i < assign.items {
        visit(i, false);
    }
}

@compute @workgroup_size(ASSIGN_GROUP)
fn write_lists(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = item(id, groups);
    if i < assign.items {
        visit(i, true);
    }
}

var<workgroup> partial: array<u32, SCAN_GROUP>;

// One workgroup: thread t takes a run of clusters, sums their counts, the workgroup scans
// the sums, and each thread writes its run's offsets and records and turns the counts into
// cursors (points from the offset, spots after the points).
@compute @workgroup_size(SCAN_GROUP)
fn offset_lists(@builtin(local_invocation_index) t: u32) {
    let tile_count = assign.tiles.x * assign.tiles.y;
    let per = (assign.cells + SCAN_GROUP - 1u) / SCAN_GROUP;
    let first = min(t * per, assign.cells);
    let last = min(first + per, assign.cells);
    var sum = 0u;
    for (var k = first; k < last; k++) {
        sum += atomicLoad(&counts[2u * k]) + atomicLoad(&counts[2u * k + 1u]);
    }
    partial[t] = sum;
    workgroupBarrier();
    for (var step = 1u; step < SCAN_GROUP; step <<= 1u) {
        var below = 0u;
        if t >= step {
            below = partial[t - step];
        }
        workgroupBarrier();
        partial[t] += below;
        workgroupBarrier();
    }
    var offset = partial[t] - sum;
    var longest = vec2<u32>(0u);
    for (var k = first; k < last; k++) {
        let p = atomicLoad(&counts[2u * k]);
        let s = atomicLoad(&counts[2u * k + 1u]);
        cells[tile_count + k] = vec4<u32>(offset, p, s, 0u);
        atomicStore(&counts[2u * k], offset);
        atomicStore(&counts[2u * k + 1u], offset + p);
        offset += p + s;
        longest = max(longest, vec2<u32>(p, s));
    }
    atomicMax(&counts[2u * assign.cells + 1u], longest.x);
    atomicMax(&counts[2u * assign.cells + 2u], longest.y);
    if t == SCAN_GROUP - 1u {
        atomicStore(&counts[2u * assign.cells], partial[t]);
    }
}

// Slot j's light moved to its place in its list: after the lights of the list below it
// (a cluster holds a light once, so the places are distinct).
@compute @workgroup_size(ASSIGN_GROUP)
fn rank_lists(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let j = item(id, groups);
    let total = atomicLoad(&counts[2u * assign.cells]);
    // Past the capacity the lists are incomplete: the renderer draws the frame again.
    if j >= total || total > assign.capacity {
        return;
    }
    let cell = cells[assign.tiles.x * assign.tiles.y + atomicLoad(&counts[scratch(assign.capacity + j)])];
    let spots = cell.x + cell.y;
    let first = select(cell.x, spots, j >= spots);
    let n = select(cell.y, cell.z, j >= spots);
    let v = atomicLoad(&counts[scratch(j)]);
    var below = 0u;
    for (var b = first; b < first + n; b++) {
        below += select(0u, 1u, atomicLoad(&counts[scratch(b)]) < v);
    }
    indices[first + below] = v;
}

// How many of the ascending indices[first, first + n) are below `shadowed` (a binary search).
fn count_below(first: u32, n: u32, shadowed: u32) -> u32 {
    var lo = 0u;
    var hi = n;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if indices[first + mid] < shadowed {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo;
}

@compute @workgroup_size(ASSIGN_GROUP)
fn order_lists(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let k = item(id, groups);
    if k >= assign.cells {
        return;
    }
    let at = assign.tiles.x * assign.tiles.y + k;
    let cell = cells[at];
    // Past the capacity the lists are incomplete: the renderer draws the frame again.
    if cell.x + cell.y + cell.z > assign.capacity {
        return;
    }
    let points = count_below(cell.x, cell.y, assign.shadowed_points);
    let spots = count_below(cell.x + cell.y, cell.z, assign.shadowed_spots);
    cells[at].w = points | (spots << 16u);
}
