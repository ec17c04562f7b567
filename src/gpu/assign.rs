//! Cluster lists built on the GPU: the compute passes of `shaders/assign.wgsl` over a grid's
//! [`GpuLists`] (see `crate::plan::gpu_lists`), recorded before the frame's other passes into
//! the buffers its forward pass reads (cluster cells and lights, bindings 5 and 6).

use super::layout::AssignRaw;
use crate::plan::ClusterGrid;
use crate::plan::gpu_lists::GpuLists;
use wgpu::util::DeviceExt;

use crate::plan::gpu_lists::ASSIGN_GROUP as GROUP;

/// Workgroups across a dispatch at most: larger dispatches go on in rows (`item` in WGSL), so
/// the rows are in use, and tested, from 16 384 items on (the device allows 65 535).
const ROW_GROUPS: usize = 256;

/// The assignment's five compute pipelines and their one bind group layout.
pub(super) struct ListPipelines {
    layout: wgpu::BindGroupLayout,
    count: wgpu::ComputePipeline,
    offsets: wgpu::ComputePipeline,
    write: wgpu::ComputePipeline,
    rank: wgpu::ComputePipeline,
    order: wgpu::ComputePipeline,
}

impl ListPipelines {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("assign"),
            source: wgpu::ShaderSource::Wgsl(crate::shader::assign_source().into()),
        });
        let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        };
        let read = wgpu::BufferBindingType::Storage { read_only: true };
        let read_write = wgpu::BufferBindingType::Storage { read_only: false };
        let mut entries = vec![entry(0, wgpu::BufferBindingType::Uniform)];
        entries.extend((1..=4).chain([8]).map(|b| entry(b, read)));
        entries.extend((5..=7).map(|b| entry(b, read_write)));
        let layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("assign"), entries: &entries });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("assign"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |entry_point: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry_point),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry_point),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        Self {
            count: pipeline("count_lists"),
            offsets: pipeline("offset_lists"),
            write: pipeline("write_lists"),
            rank: pipeline("rank_lists"),
            order: pipeline("order_lists"),
            layout,
        }
    }
}

/// One frame's lists on the GPU: the buffers the forward pass reads and what fills them.
pub(super) struct FrameLists {
    /// Per tile `[first, occupied]`, then per cluster `[offset, points, spots, shadowed]`.
    pub cells: wgpu::Buffer,
    /// Every cluster's light indices.
    pub indices: wgpu::Buffer,
    /// Light indices `indices` holds.
    pub capacity: usize,
    group: wgpu::BindGroup,
    counts: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Workgroups of the per-row (of a light's tile box), the per-index and the per-cluster
    /// passes.
    dispatch: [[u32; 2]; 3],
    total_offset: u64,
}

/// Bytes of the passes' counts buffer for `cells` occupied clusters and room for `capacity`
/// light indices: two counts per cluster, the total and the longest point and spot lists, and
/// the lists as written (unordered), each index with its cluster, before `rank_lists` puts
/// them in order.
pub(super) fn counts_bytes(cells: usize, capacity: usize) -> u64 {
    4 * (2 * cells as u64 + 3 + 2 * capacity as u64)
}

/// `items` in workgroups of `ASSIGN_GROUP`, as rows of at most [`ROW_GROUPS`].
fn workgroups(items: usize) -> [u32; 2] {
    let groups = items.div_ceil(GROUP as usize).max(1);
    let x = groups.min(ROW_GROUPS);
    [x as u32, groups.div_ceil(x) as u32]
}

impl FrameLists {
    /// The buffers of `grid`'s lists from `lists`, with room for `capacity` light indices.
    pub(super) fn new(
        device: &wgpu::Device,
        pipelines: &ListPipelines,
        grid: &ClusterGrid,
        lists: &GpuLists,
        capacity: usize,
    ) -> Self {
        // Copied out by `Renderer::read_gpu_lists` (tests).
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        // A binding is never empty.
        let init = |label: &str, bytes: &[u8], usage: wgpu::BufferUsages| {
            let mut contents = bytes.to_vec();
            contents.resize(bytes.len().max(16), 0);
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: &contents,
                usage,
            })
        };
        let cells_n = grid.occupied.len();
        let items = lists.rows.last().map_or(0, |r| r[2]);
        let raw = AssignRaw {
            tiles: [grid.tiles.0, grid.tiles.1],
            cells: cells_n as u32,
            items,
            points: lists.counts.0,
            spots: lists.counts.1,
            shadowed_points: lists.shadowed.0,
            shadowed_spots: lists.shadowed.1,
            capacity: u32::try_from(capacity).unwrap_or(u32::MAX),
            _pad0: 0,
            _pad1: 0,
            _pad2: 0,
        };
        // The tiles' records (a grid left to the GPU has no cells yet), room for the cells'.
        let mut records = grid.gpu_cells();
        records.resize(grid.tile_cells.len() + cells_n, [0; 4]);
        let params = init("assign", bytemuck::bytes_of(&raw), wgpu::BufferUsages::UNIFORM);
        let buffers = [
            init("assign-lights", bytemuck::cast_slice(&lists.lights), storage),
            init("assign-cones", bytemuck::cast_slice(&lists.cones), storage),
            init("assign-sides", bytemuck::cast_slice(&lists.sides), storage),
            init("assign-boxes", bytemuck::cast_slice(&lists.boxes), storage),
        ];
        let cells = init("cluster-cells", bytemuck::cast_slice(&records), storage);
        let empty = |label: &str, bytes: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let total_offset = 8 * cells_n as u64;
        let counts = empty("assign-counts", counts_bytes(cells_n, capacity), storage);
        let indices = empty("cluster-lights", 4 * capacity as u64, storage);
        let readback = empty("assign-total", 12, wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ);
        let mut entries = vec![wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() }];
        entries.extend(
            (1..).zip(&buffers).map(|(binding, b)| wgpu::BindGroupEntry { binding, resource: b.as_entire_binding() }),
        );
        entries.extend(
            (5..)
                .zip([&cells, &counts, &indices])
                .map(|(binding, b)| wgpu::BindGroupEntry { binding, resource: b.as_entire_binding() }),
        );
        let rows = init("assign-rows", bytemuck::cast_slice(&lists.rows), storage);
        entries.push(wgpu::BindGroupEntry { binding: 8, resource: rows.as_entire_binding() });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("assign"),
            layout: &pipelines.layout,
            entries: &entries,
        });

        Self {
            cells,
            indices,
            capacity,
            group,
            counts,
            readback,
            dispatch: [workgroups(items as usize), workgroups(capacity), workgroups(cells_n)],
            total_offset,
        }
    }

    /// Records the five passes, then the copy of the indices they needed for read-back;
    /// `timer`'s span (the frame's GPU time) begins with the first.
    pub(super) fn encode(
        &self,
        pipelines: &ListPipelines,
        encoder: &mut wgpu::CommandEncoder,
        timer: Option<&super::timing::PassTimer>,
    ) {
        let [lights, indices, cells] = self.dispatch;
        let passes: [(&wgpu::ComputePipeline, [u32; 2]); 5] = [
            (&pipelines.count, lights),
            (&pipelines.offsets, [1, 1]),
            (&pipelines.write, lights),
            (&pipelines.rank, indices),
            (&pipelines.order, cells),
        ];
        for (i, (pipeline, [x, y])) in passes.into_iter().enumerate() {
            let timestamp_writes = timer.filter(|_| i == 0).map(|t| t.compute_start());
            let mut pass =
                encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("assign"), timestamp_writes });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.group, &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
        encoder.copy_buffer_to_buffer(&self.counts, self.total_offset, &self.readback, 0, 12);
    }

    /// The light indices the lists needed, once the submission has completed (more than
    /// [`FrameLists::capacity`] means they were cut short, and the frame must be drawn again),
    /// and the most point lights and the most spot lights a cluster lists (a fragment's loops
    /// over them).
    pub(super) fn needed(&self, ctx: &super::context::Context) -> crate::error::Result<(usize, [u64; 2])> {
        let bytes = super::readback::map_read(ctx, &self.readback)?;
        let word = |k: usize| bytemuck::pod_read_unaligned::<u32>(&bytes[4 * k..4 * k + 4]);
        Ok((word(0) as usize, [u64::from(word(1)), u64::from(word(2))]))
    }
}
