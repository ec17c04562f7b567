//! The forward renderer: scene in, linear float frame (or a texture for display) out.
//!
//! Every frame takes one path: a [`Prepared`] frame (validated, planned, budgeted once, see
//! [`crate::prepare`]) is drawn: what its plan needs is made ready on the GPU (meshes,
//! pipelines, textures, shadow maps, uniforms), its passes are recorded ([`super::encode`]),
//! and the frame is read back ([`Renderer::draw`]) or its texture handed on
//! ([`Renderer::draw_texture`]).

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
}

/// A frame recorded and not yet submitted.
struct Recorded {
    encoder: wgpu::CommandEncoder,
    targets: Targets,
    timer: Option<PassTimer>,
}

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
        Ok(Self { ctx, pipelines, shadows, textures, cpu_meshes: MeshCache::new(), meshes: GpuMeshes::new() })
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
    /// validation and out-of-memory scopes, so a GPU error comes back as an error.
    fn run<T>(
        &mut self,
        frame: &Prepared,
        recording: &Recording,
        finish: impl FnOnce(&Self, Recorded) -> Result<T>,
    ) -> Result<T> {
        self.ctx.check_alive()?;
        let scope = self.ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.record(frame, recording).and_then(|r| finish(self, r));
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
        let frame_group = frame_bind_group(&self.ctx, &layout, scene, plan, self.shadows.array());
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
        };
        let recorded = record(&self.ctx, (&self.pipelines, &mut self.shadows), frame, &resources, recording);
        drop(resources);
        // The passes hold their buffers; meshes this frame did not draw are let go.
        self.meshes.end_frame();
        let (encoder, targets, timer) = recorded?;
        Ok(Recorded { encoder, targets, timer })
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
