//! The forward renderer: scene in, linear float frame (or a texture for display) out.
//!
//! Every frame takes one path: validate, plan ([`FramePlan`]: what is drawn, decided once
//! for both backends), prepare what the plan needs on the GPU (meshes, pipelines, textures,
//! shadow maps, uniforms), record the passes ([`super::encode`]); then read the frame back
//! ([`Renderer::render_with`]) or hand the texture on ([`Renderer::render_texture`]).

use super::context::Context;
use super::encode::{FrameResources, Targets, record};
use super::meshes::{GpuMesh, MeshCache, MeshKey, upload_mesh};
use super::options::{RenderOptions, Rendered};
use super::pipelines::{PipelineKey, Pipelines};
use super::shadows::ShadowPass;
use super::textures::TextureCache;
use super::timing::PassTimer;
use super::uniforms::{dynamic_uniforms, frame_bind_group, object_uniforms};
use crate::error::{Error, Result};
use crate::geometry::CpuMesh;
use crate::output::Frame;
use crate::plan::{FeatureSet, FramePlan, object_mesh, shadow_caster};
use crate::scene::{Object, Scene};
use std::sync::Arc;

/// Renders scenes on the GPU. Shaders and pipelines are generated once per
/// [`FeatureSet`] (and shading frequency) and cached, so changing a value never
/// recompiles and a new combination of features compiles once.
pub struct Renderer {
    ctx: Context,
    pipelines: Pipelines,
    shadows: ShadowPass,
    textures: TextureCache,
    meshes: MeshCache<GpuMesh>,
}

/// A frame recorded and not yet submitted.
struct Recorded {
    encoder: wgpu::CommandEncoder,
    targets: Targets,
    timer: Option<PassTimer>,
    features: FeatureSet,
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
        Ok(Self { ctx, pipelines, shadows, textures, meshes: MeshCache::new() })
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

    /// Renders `scene` at its own output size into a linear float frame.
    pub fn render(&mut self, scene: &Scene) -> Result<Frame> {
        Ok(self.render_with(scene, &RenderOptions::default())?.frame)
    }

    /// Renders `scene` with explicit options and reads the frame back.
    pub fn render_with(&mut self, scene: &Scene, options: &RenderOptions) -> Result<Rendered> {
        let (width, height) = (scene.output.width, scene.output.height);
        self.run(scene, options, |this, r| {
            let format = this.pipelines.color_format;
            let frame = super::readback::read_frame(&this.ctx, r.encoder, &r.targets.readable, width, height, format)?;
            let gpu_ms = r.timer.as_ref().map(|t| t.read_ms(&this.ctx)).transpose()?;
            Ok(Rendered { frame, gpu_ms, features: r.features })
        })
    }

    /// Renders `scene` into a float texture on the GPU (no readback), for display: the
    /// same path as [`Renderer::render_with`]. With `options.timestamps` (and adapter
    /// support) the frame's GPU time in ms comes back too.
    pub fn render_texture(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(wgpu::Texture, FeatureSet, Option<f64>)> {
        self.run(scene, options, |this, r| {
            this.ctx.queue.submit([r.encoder.finish()]);
            let gpu_ms = r.timer.as_ref().map(|t| t.read_ms(&this.ctx)).transpose()?;
            Ok((r.targets.readable, r.features, gpu_ms))
        })
    }

    /// The one path of every frame: checks, records, and `finish`es it inside the device's
    /// validation and out-of-memory scopes, so a GPU error comes back as an error.
    fn run<T>(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
        finish: impl FnOnce(&Self, Recorded) -> Result<T>,
    ) -> Result<T> {
        scene.validate()?;
        self.ctx.check_alive()?;
        let (width, height) = (scene.output.width, scene.output.height);
        let max = self.ctx.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(Error::Unsupported(format!(
                "output {width}x{height} exceeds this adapter's largest texture side of {max}"
            )));
        }
        let scope = self.ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.record(scene, options).and_then(|r| finish(self, r));
        let oom = pollster::block_on(oom.pop()).map(|e| Error::Gpu(format!("out of GPU memory: {e}")));
        let invalid = pollster::block_on(scope.pop()).map(|e| Error::Gpu(e.to_string()));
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

    /// Plans the frame, prepares what it needs and records its passes.
    fn record(&mut self, scene: &Scene, options: &RenderOptions) -> Result<Recorded> {
        if options.half && !self.ctx.device.features().contains(wgpu::Features::SHADER_F16) {
            return Err(Error::Unsupported("f16 shading needs an adapter with shader-f16".into()));
        }
        let keys: Vec<MeshKey> = scene.objects.iter().map(|o| self.mesh_key(o)).collect();
        let cpu: Vec<Arc<CpuMesh>> =
            keys.iter().map(|k| cached(&self.meshes, k).map(|e| e.cpu.clone())).collect::<Result<_>>()?;
        let plan = FramePlan::new(scene, &options.plan(), &cpu.iter().map(|m| &**m).collect::<Vec<_>>());
        let caster_keys: Vec<MeshKey> =
            plan.casters.iter().map(|&(i, _)| self.mesh_key(&shadow_caster(&scene.objects[i]))).collect();
        for planned in &plan.objects {
            let key = PipelineKey { features: plan.features, variant: planned.variant, probe: options.probe };
            self.pipelines.get(&self.ctx.device, key)?;
        }
        let drawn = scene.objects.iter().map(|o| &scene.materials[o.material]);
        self.textures.prepare(&self.ctx.device, &self.ctx.queue, drawn)?;
        if plan.features.shadows() {
            self.shadows.maps(&self.ctx.device, &plan.shadows.views)?;
        }
        let layout =
            self.pipelines.frame_layout(&self.ctx.device, super::pipelines::FrameKind::of(&plan.features)).clone();
        let frame_group = frame_bind_group(&self.ctx, &layout, scene, &plan, self.shadows.array());
        let raws = object_uniforms(scene, &plan);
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
        let gpu = |keys: &[MeshKey]| keys.iter().map(|k| cached(meshes, k).map(|e| &e.gpu)).collect::<Result<Vec<_>>>();
        let resources = FrameResources {
            frame_group,
            object_group,
            stride,
            map_groups,
            meshes: gpu(&keys)?,
            caster_meshes: gpu(&caster_keys)?,
        };
        let recorded = record(&self.ctx, (&self.pipelines, &mut self.shadows), scene, &plan, &resources, options);
        drop(resources);
        // The passes hold their buffers; meshes this frame did not draw are let go.
        self.meshes.end_frame();
        let (encoder, targets, timer) = recorded?;
        Ok(Recorded { encoder, targets, timer, features: plan.features })
    }

    /// The cache key of `object`'s mesh, built and uploaded on first use.
    fn mesh_key(&mut self, object: &Object) -> MeshKey {
        let Self { meshes, ctx, .. } = self;
        meshes.get(object, object_mesh, |m| upload_mesh(ctx, m))
    }

    /// Shadow passes (one per shadow view) encoded since the renderer was made: a scene
    /// without shadowed lights adds none.
    pub fn shadow_passes(&self) -> u64 {
        self.shadows.passes
    }

    /// Meshes held on the GPU (those the last frame drew).
    pub fn meshes_cached(&self) -> usize {
        self.meshes.len()
    }

    /// Meshes built and uploaded since the renderer was made: a frame that changes only
    /// values (materials, lights, camera, transforms that do not mirror) adds none.
    pub fn meshes_built(&self) -> u64 {
        self.meshes.built
    }
}

/// A mesh this frame has keyed.
fn cached<'a>(meshes: &'a MeshCache<GpuMesh>, key: &MeshKey) -> Result<&'a super::meshes::Cached<GpuMesh>> {
    meshes.entry(key).ok_or_else(|| Error::Gpu("a mesh went missing from the cache".into()))
}
