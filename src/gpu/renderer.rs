//! The forward renderer: scene in, linear float frame (or a texture for display) out.
//!
//! Every frame takes one path: a [`Prepared`] frame (validated, planned, budgeted once, see
//! [`crate::prepare`]) is drawn: what its plan needs is made ready on the GPU (meshes,
//! pipelines, textures, shadow maps, uniforms), its passes are recorded ([`super::encode`]),
//! and the frame is read back ([`Renderer::draw`]) or its texture handed on
//! ([`Renderer::draw_texture`]).

use super::assign::{FrameLists, ListPipelines};
use super::context::Context;
use super::encode::{FrameResources, Targets, record};
use super::layout::LightsRaw;
use super::meshes::{GpuMeshes, upload_mesh};
use super::options::{Recording, Rendered};
use super::pipelines::{PipelineKey, Pipelines};
use super::shadows::ShadowPass;
use super::textures::TextureCache;
use super::timing::PassTimer;
use super::uniforms::{dynamic_uniforms, frame_bind_group, object_uniforms};
use crate::error::{Error, Result};
use crate::lighting::constants::{MAX_LIGHTS_PER_KIND, STORAGE_POINT_LIGHTS, STORAGE_SPOT_LIGHTS};
use crate::output::Frame;
use crate::plan::{Capabilities, DrawnMesh, MeshCache};
use crate::prepare::{Prepared, Request};
use crate::scene::Scene;

/// Renders scenes on the GPU. Shaders and pipelines are generated once per
/// [`crate::plan::FeatureSet`] (and shading frequency) and cached, so changing a value never
/// recompiles and a new combination of features compiles once.
pub struct Renderer {
    ctx: Context,
    pipelines: Pipelines,
    shadows: ShadowPass,
    textures: TextureCache,
    cpu_meshes: MeshCache,
    meshes: GpuMeshes,
    /// The GPU cluster assignment's pipelines, made on the first frame that needs them.
    lists: Option<ListPipelines>,
    /// Light indices the GPU's lists last needed: the next frame's lists have room for them.
    list_room: usize,
    /// Room the GPU's lists get at first instead of the plan's estimate (tests of the regrowth).
    first_room: Option<usize>,
    /// Frames drawn again because the GPU's lists were cut short.
    list_redraws: u64,
    /// The driver's loop limit ([`Capabilities::loop_limit`]: llvmpipe's, from the adapter's
    /// name), or the one a test set ([`Renderer::set_loop_limit`]).
    loop_limit: Option<u64>,
}

/// Cluster lists read back from the GPU ([`Renderer::read_gpu_lists`]): the cells' records
/// and the light indices.
pub type GpuListsRead = (Vec<[u32; 4]>, Vec<u32>);

/// A frame recorded and not yet submitted.
struct Recorded {
    encoder: wgpu::CommandEncoder,
    targets: Targets,
    timer: Option<PassTimer>,
    /// The lists the GPU builds in this frame, where it does.
    lists: Option<FrameLists>,
}

/// The loop iterations an llvmpipe shader invocation runs in all (Mesa's
/// `LP_MAX_TGSI_LOOP_ITERATIONS`, see [`Capabilities::loop_limit`]).
pub const LLVMPIPE_LOOP_LIMIT: u64 = 65_535;

impl Renderer {
    /// A renderer on a new headless context.
    pub fn headless() -> Result<Self> {
        Self::new(Context::headless()?)
    }

    /// A renderer on an existing context.
    pub fn new(ctx: Context) -> Result<Self> {
        let device = &ctx.device;
        let textures = TextureCache::new(device);
        let pipelines = Pipelines::new(&ctx, &textures.layout);
        let stride = std::mem::size_of::<super::layout::VertexRaw>() as u64;
        let shadows = ShadowPass::new(device, &pipelines.object_layout, &textures.layout, stride);
        let (cpu_meshes, meshes) = (MeshCache::new(), GpuMeshes::new());
        let (lists, list_room, first_room, list_redraws) = (None, 0, None, 0);
        let loop_limit = ctx.adapter.get_info().name.contains("llvmpipe").then_some(LLVMPIPE_LOOP_LIMIT);
        Ok(Self {
            ctx,
            pipelines,
            shadows,
            textures,
            cpu_meshes,
            meshes,
            lists,
            list_room,
            first_room,
            list_redraws,
            loop_limit,
        })
    }

    /// The context this renderer draws with.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The float format frames are shaded into (`Rgba32Float` where the adapter
    /// can multisample and resolve it, else `Rgba16Float`).
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.pipelines.color_format
    }

    /// Caps the texture memory this renderer keeps on the GPU (bytes, every mip level
    /// counted); a scene whose textures would pass it fails with an out-of-memory error
    /// before anything is allocated. `None` (the default) leaves the device to refuse.
    pub fn set_texture_budget(&mut self, bytes: Option<u64>) {
        self.textures.budget = bytes;
    }

    /// Bytes of texture memory resident on the GPU now.
    pub fn texture_bytes(&self) -> u64 {
        self.textures.resident_bytes()
    }

    /// How many pipelines have been compiled so far.
    pub fn pipelines_compiled(&self) -> usize {
        self.pipelines.len()
    }

    /// What this renderer's device offers a frame's plan.
    pub fn capabilities(&self) -> Capabilities {
        let device = &self.ctx.device;
        Capabilities {
            half: device.features().contains(wgpu::Features::SHADER_F16),
            max_texture_side: device.limits().max_texture_dimension_2d,
            max_storage_bytes: device.limits().max_storage_buffer_binding_size,
            gpu_assignment: self.ctx.adapter.get_info().device_type != wgpu::DeviceType::Cpu,
            loop_limit: self.loop_limit,
        }
    }

    /// Prepares `scene` for this renderer's device ([`Prepared::with_meshes`]), keeping the
    /// meshes of earlier frames that are unchanged.
    pub fn prepare(&mut self, scene: &Scene, request: &Request) -> Result<Prepared> {
        let caps = self.capabilities();
        let prepared = Prepared::with_meshes(scene, request, &caps, &mut self.cpu_meshes)?;
        self.check_storage(prepared.plan())?;
        Ok(prepared)
    }

    /// The most point and spot lights a scene may have on this device: each kind's largest
    /// storage capacity (a power of two,
    /// [`crate::lighting::constants::storage_capacity`]) whose arrays, with the other
    /// kind at its smallest capacity, fit one storage binding.
    pub fn light_capacity(&self) -> (u32, u32) {
        let limit = self.capabilities().max_storage_bytes;
        let largest = |fits: &dyn Fn(u32) -> bool| {
            let mut n = 1u32;
            while n < MAX_LIGHTS_PER_KIND && fits(n * 2) {
                n *= 2;
            }
            n
        };
        let points = largest(&|n| LightsRaw::storage_size((n, STORAGE_SPOT_LIGHTS)) <= limit);
        let spots = largest(&|n| LightsRaw::storage_size((STORAGE_POINT_LIGHTS, n)) <= limit);
        (points, spots)
    }

    /// One clear error where a fragment looping over the longest point and spot lists the GPU
    /// built (`longest`), besides its other loops ([`crate::plan::FramePlan::fragment_loops`]),
    /// passes the driver's loop limit: the frame just drawn summed part of them.
    fn check_list_loops(&self, frame: &Prepared, [points, spots]: [u64; 2]) -> Result<()> {
        let Some(limit) = self.capabilities().loop_limit else { return Ok(()) };
        let (loops, lights) = frame.plan().fragment_loops();
        let iterations = loops + points + spots;
        if iterations <= limit {
            return Ok(());
        }
        let what = format!("cluster lists of {points} point and {spots} spot lights built on the GPU, {lights} more");
        Err(Error::LoopLimit { what, iterations, limit })
    }

    /// One clear error where the plan's storage light arrays pass the device's storage binding.
    fn check_storage(&self, plan: &crate::plan::FramePlan) -> Result<()> {
        if !plan.features.storage_lights {
            return Ok(());
        }
        let bytes = LightsRaw::storage_size(plan.features.light_capacity());
        let limit = self.capabilities().max_storage_bytes;
        if bytes <= limit {
            return Ok(());
        }
        let (points, spots) = (plan.lights.points.len(), plan.lights.spots.len());
        let what = format!("{points} point and {spots} spot lights");
        Err(Error::StorageLimit { what, bytes, limit })
    }

    /// Renders `scene` at its own output size into a linear float frame.
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        Ok(self.render_with(scene, &Request::default(), &Recording::default())?.frame)
    }

    /// Prepares `scene` for `request` and draws it as `recording` says.
    pub fn render_with(&mut self, scene: &Scene, request: &Request, recording: &Recording) -> Result<Rendered> {
        let prepared = self.prepare(scene, request)?;
        self.draw(&prepared, recording)
    }

    /// Draws a prepared frame and reads it back.
    pub fn draw(&mut self, frame: &Prepared, recording: &Recording) -> Result<Rendered> {
        let (width, height) = (frame.scene().output.width, frame.scene().output.height);
        self.run(frame, recording, |this, r| {
            let format = this.pipelines.color_format;
            let image = super::readback::read_frame(&this.ctx, r.encoder, &r.targets.readable, width, height, format)?;
            let gpu_ms = r.timer.as_ref().map(|t| t.read_ms(&this.ctx)).transpose()?;
            Ok(Rendered { frame: image, gpu_ms, features: frame.plan().features })
        })
    }

    /// Draws a prepared frame into a float texture on the GPU (no readback), for display:
    /// the same path as [`Renderer::draw`]. With `recording.timestamps` (and adapter support)
    /// the frame's GPU time in ms comes back too.
    pub fn draw_texture(&mut self, frame: &Prepared, recording: &Recording) -> Result<(wgpu::Texture, Option<f64>)> {
        self.run(frame, recording, |this, r| {
            this.ctx.queue.submit([r.encoder.finish()]);
            let gpu_ms = r.timer.as_ref().map(|t| t.read_ms(&this.ctx)).transpose()?;
            Ok((r.targets.readable, gpu_ms))
        })
    }

    /// The one path of every frame: records, and `finish`es it inside the device's
    /// validation and out-of-memory scopes, so a GPU error comes back as an error. Where the
    /// GPU builds the cluster lists and they needed more room than they had, the frame is
    /// drawn once more with that room (its first image had short lists); past the device's
    /// storage binding it fails.
    fn run<T>(
        &mut self,
        frame: &Prepared,
        recording: &Recording,
        finish: impl Fn(&Self, Recorded) -> Result<T>,
    ) -> Result<T> {
        let (out, short) = self.run_once(frame, recording, &finish)?;
        if !short {
            return Ok(out);
        }
        // Drawn again with the room they needed (`record` refuses it past the storage binding).
        let again = self.run_once(frame, recording, &finish)?;
        self.list_redraws += 1;
        match again {
            (out, false) => Ok(out),
            (_, true) => Err(Error::Internal("the GPU's cluster lists outgrew the room they were given")),
        }
    }

    /// [`Renderer::run`]'s one attempt, and whether the GPU's lists were cut short.
    fn run_once<T>(
        &mut self,
        frame: &Prepared,
        recording: &Recording,
        finish: &impl Fn(&Self, Recorded) -> Result<T>,
    ) -> Result<(T, bool)> {
        self.ctx.check_alive()?;
        let scope = self.ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.record(frame, recording).and_then(|mut r| {
            let lists = r.lists.take();
            let out = finish(self, r)?;
            let short = match lists {
                Some(l) => {
                    let (needed, longest) = l.needed(&self.ctx)?;
                    self.check_list_loops(frame, longest)?;
                    (needed > l.capacity, needed)
                }
                None => (false, 0),
            };
            Ok((out, short))
        });
        let result = result.map(|(out, (short, needed))| {
            self.list_room = needed;
            (out, short)
        });
        let oom = pollster::block_on(oom.pop()).map(Error::OutOfMemory);
        let invalid = pollster::block_on(scope.pop()).map(Error::Device);
        let result = match oom.or(invalid) {
            Some(e) => Err(e),
            None => result,
        };
        if result.is_err() {
            // The maps may not hold what the frame meant them to.
            self.shadows.forget();
        }
        result
    }

    /// Prepares on the GPU what the plan needs (meshes, pipelines, textures, shadow maps,
    /// uniforms) and records the passes.
    fn record(&mut self, frame: &Prepared, recording: &Recording) -> Result<Recorded> {
        let (scene, plan) = (frame.scene(), frame.plan());
        self.check_storage(plan)?;
        // A frame prepared for other capabilities is held to this driver's loop limit too.
        crate::prepare::check_loops(plan, &self.capabilities())?;
        let ctx = &self.ctx;
        for drawn in frame.meshes().iter().chain(frame.caster_meshes()) {
            self.meshes.upload(drawn, |m| upload_mesh(ctx, m));
        }
        for planned in &plan.objects {
            let key = PipelineKey { features: plan.features, variant: planned.variant, probe: recording.probe };
            self.pipelines.get(&self.ctx.device, key)?;
        }
        let drawn = scene.objects.iter().map(|o| &scene.materials[o.material]);
        self.textures.prepare(&self.ctx.device, &self.ctx.queue, drawn)?;
        if plan.features.shadows() {
            self.shadows.maps(&self.ctx.device, &plan.shadows.atlas)?;
        }
        let layout =
            self.pipelines.frame_layout(&self.ctx.device, super::pipelines::FrameKind::of(&plan.features)).clone();
        let lists = plan.clusters.as_ref().and_then(|grid| Some((grid, grid.gpu.as_deref()?)));
        let limit = self.capabilities().max_storage_bytes;
        let lists = lists.map(|(grid, input)| {
            let pipelines = self.lists.get_or_insert_with(|| ListPipelines::new(&self.ctx.device));
            let room = self.first_room.unwrap_or(input.capacity).max(self.list_room);
            // The room kept from the last frame or the one a short frame needed, beside this
            // frame's clusters: the passes' counts hold the lists too, unordered.
            let bytes = super::assign::counts_bytes(grid.occupied.len(), room);
            if bytes > limit || room > crate::plan::MAX_CLUSTER_INDICES {
                let what = format!("cluster lists of {room} light indices");
                return Err(Error::StorageLimit { what, bytes, limit });
            }
            Ok(FrameLists::new(&self.ctx.device, pipelines, grid, input, room))
        });
        let lists = lists.transpose()?;
        let frame_group = frame_bind_group(&self.ctx, &layout, scene, plan, self.shadows.array(), lists.as_ref());
        let raws = object_uniforms(scene, plan);
        let (object_group, stride) = dynamic_uniforms(&self.ctx, "objects", &self.pipelines.object_layout, &raws);
        let map_groups = scene
            .objects
            .iter()
            .zip(&plan.objects)
            .map(|(o, p)| {
                let textured = p.variant.textured();
                textured.then(|| self.textures.bind_group(&self.ctx.device, &scene.materials[o.material])).transpose()
            })
            .collect::<Result<Vec<Option<wgpu::BindGroup>>>>()?;
        let meshes = &self.meshes;
        let gpu = |drawn: &[DrawnMesh]| {
            drawn
                .iter()
                .map(|d| meshes.get(d).ok_or(Error::Internal("a mesh went missing")))
                .collect::<Result<Vec<_>>>()
        };
        let resources = FrameResources {
            frame_group,
            object_group,
            stride,
            map_groups,
            meshes: gpu(frame.meshes())?,
            caster_meshes: gpu(frame.caster_meshes())?,
            lists: lists.as_ref().zip(self.lists.as_ref()),
        };
        let recorded = record(&self.ctx, (&self.pipelines, &mut self.shadows), frame, &resources, recording);
        drop(resources);
        // The passes hold their buffers; meshes this frame did not draw are let go.
        self.meshes.end_frame();
        let (encoder, targets, timer) = recorded?;
        Ok(Recorded { encoder, targets, timer, lists })
    }

    /// Wall milliseconds of building `frame`'s cluster lists on the GPU, those passes alone
    /// (submitted and waited for; the buffers made, their contents written, before the clock
    /// starts): `None` where the plan builds them on the CPU. What `shade bench lights`
    /// reports as the GPU assignment (lavapipe's timestamps do not bound compute passes
    /// reliably).
    pub fn time_gpu_lists(&mut self, frame: &Prepared) -> Result<Option<f64>> {
        let Some((_, start)) = self.lists_alone(frame)? else {
            return Ok(None);
        };
        self.ctx.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|_| Error::DeviceLost)?;
        Ok(Some(start.elapsed().as_secs_f64() * 1e3))
    }

    /// The cluster lists the GPU builds for `frame`, read back: per tile `[first, occupied, 0,
    /// 0]`, then per occupied cluster `[offset, points, spots, shadowed]`, and the indices
    /// (as [`crate::plan::ClusterGrid::gpu_cells`] and `indices` of the CPU's lists); `None`
    /// where the plan builds them on the CPU.
    pub fn read_gpu_lists(&mut self, frame: &Prepared) -> Result<Option<GpuListsRead>> {
        let Some((lists, _)) = self.lists_alone(frame)? else {
            return Ok(None);
        };
        let (needed, _) = lists.needed(&self.ctx)?;
        if needed > lists.capacity {
            return Err(Error::Internal("the GPU's lists outgrew their estimate (read back at its size only)"));
        }
        let read = |b: &wgpu::Buffer| super::readback::read_buffer(&self.ctx, b);
        let mut indices: Vec<u32> = bytemuck::pod_collect_to_vec(&read(&lists.indices)?);
        indices.truncate(needed);
        Ok(Some((bytemuck::pod_collect_to_vec(&read(&lists.cells)?), indices)))
    }

    /// `frame`'s GPU lists built alone: their buffers made, earlier work waited for, then
    /// their passes submitted (not waited for) at the instant returned.
    fn lists_alone(&mut self, frame: &Prepared) -> Result<Option<(FrameLists, std::time::Instant)>> {
        let Some((grid, input)) = frame.plan().clusters.as_ref().and_then(|g| Some((g, g.gpu.as_deref()?))) else {
            return Ok(None);
        };
        let device = &self.ctx.device;
        let pipelines = self.lists.get_or_insert_with(|| ListPipelines::new(device));
        let lists = FrameLists::new(device, pipelines, grid, input, input.capacity.max(self.list_room));
        // The buffers' zeroing (on their first use) is in the submission, as in a frame.
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|_| Error::DeviceLost)?;
        let start = std::time::Instant::now();
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("lists") });
        lists.encode(pipelines, &mut encoder, None);
        self.ctx.queue.submit([encoder.finish()]);
        Ok(Some((lists, start)))
    }

    /// Makes the GPU's cluster lists start from room for `indices` light indices instead of
    /// the plan's estimate (`None`: the estimate): fewer than they need, and the frame is drawn
    /// again with room for what they needed ([`Renderer::list_redraws`]).
    pub fn set_first_list_room(&mut self, indices: Option<usize>) {
        self.first_room = indices;
    }

    /// Makes the renderer hold its frames to a loop limit of `limit` iterations per shader
    /// invocation (`None`: none), as on a driver that has it: to test on any driver what one
    /// with a small limit does.
    pub fn set_loop_limit(&mut self, limit: Option<u64>) {
        self.loop_limit = limit;
    }

    /// Frames drawn again since the renderer was made because the GPU's lists were cut short.
    pub fn list_redraws(&self) -> u64 {
        self.list_redraws
    }

    /// Shadow passes (one per shadow view) encoded since the renderer was made: a scene
    /// without shadowed lights adds none.
    pub fn shadow_passes(&self) -> u64 {
        self.shadows.passes
    }

    /// Shadow maps (views) the last frame drew: 0 where it kept every map of the frame before.
    pub fn shadow_maps_drawn(&self) -> u64 {
        self.shadows.last
    }

    /// Meshes held on the GPU (those the last frame drew).
    pub fn meshes_cached(&self) -> usize {
        self.meshes.len()
    }

    /// Meshes uploaded since the renderer was made: a frame that changes only values
    /// (materials, lights, camera, transforms that do not mirror) adds none.
    pub fn meshes_built(&self) -> u64 {
        self.meshes.uploaded
    }
}
