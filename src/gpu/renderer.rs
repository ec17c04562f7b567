//! The headless forward renderer: scene in, linear float frame out.

use super::context::Context;
use super::features::{Alpha, FeatureSet, Variant};
use super::layout::{CameraRaw, LightsRaw, ObjectRaw, ShadowViewsRaw, VertexRaw};
use super::shader;
use super::textures::TextureCache;
use crate::culling::{LightList, bounding_sphere};
use crate::error::{Error, Result};
use crate::geometry::{CpuMesh, mesh_for};
use crate::lighting::constants::{MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS};
use crate::output::Frame;
use crate::scene::{Scene, Shading};
use glam::{Mat3, Mat4};
use std::collections::HashMap;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How to render: the switches the benchmarks and tests turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Evaluate for each object only the lights that can reach it (default on).
    pub cull_lights: bool,
    /// Loop every light array to its capacity, empty slots included, every feature on (an
    /// upper bound for `shade bench specialize`; the image is the same).
    pub everything: bool,
    /// Use the unspecialised shader: light counts read at run time, run-time branches on the
    /// material (what specialisation is measured against; the image is the same).
    pub unspecialised: bool,
    /// Measure the forward pass with GPU timestamp queries where the adapter has them.
    pub timestamps: bool,
    /// Replace the fragment work with a benchmark probe (the image is then not the scene's).
    pub probe: Probe,
    /// Evaluate the reflectance (dot products, lobes, pow) in f16, where the adapter has
    /// shader-f16; incident light stays f32.
    pub half: bool,
    /// Keep the last frame's shadow maps while the lights and casters are unchanged (default
    /// on); off, every frame renders its shadow passes (for measuring what they cost).
    pub reuse_shadows: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            cull_lights: true,
            everything: false,
            unspecialised: false,
            timestamps: false,
            probe: Probe::None,
            half: false,
            reuse_shadows: true,
        }
    }
}

/// Benchmark probes: what a frame costs with less than the full shading.
#[derive(Clone, Copy, Debug, Default, Hash, PartialEq, Eq)]
pub enum Probe {
    /// The real shading.
    #[default]
    None,
    /// A minimal hand-written Phong loop over the point lights (`shaders/probes.wgsl`): the yardstick.
    MinimalPhong,
    /// The same geometry with a trivial fragment shader: the floor of rasterising it.
    Trivial,
    /// The pass with nothing drawn: clears, resolve and readback only.
    EmptyPass,
}

impl Probe {
    /// The fragment entry point the probe draws `variant` with.
    fn entry_point(self, variant: &Variant) -> &'static str {
        match self {
            Probe::MinimalPhong => "fs_minimal_phong",
            Probe::Trivial => "fs_trivial",
            Probe::None | Probe::EmptyPass if variant.raycast => "fs_raycast_sphere",
            Probe::None | Probe::EmptyPass => "fs_main",
        }
    }
}

/// What a pipeline is compiled for.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
struct PipelineKey {
    features: FeatureSet,
    variant: Variant,
    probe: Probe,
}

/// A rendered frame and what it cost.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The linear float frame.
    pub frame: Frame,
    /// GPU time of the frame's passes (shadow passes and the forward pass) in milliseconds
    /// (with `timestamps`, where supported).
    pub gpu_ms: Option<f64>,
    /// The feature set the pipeline was specialised for.
    pub features: FeatureSet,
}

/// Renders scenes on the GPU. Shaders and pipelines are generated once per
/// [`FeatureSet`] (and shading frequency) and cached, so changing a value never
/// recompiles and a new combination of features compiles once.
pub struct Renderer {
    ctx: Context,
    frame_layout: wgpu::BindGroupLayout,
    /// The frame group with the shadow views and maps.
    shadow_frame_layout: wgpu::BindGroupLayout,
    object_layout: wgpu::BindGroupLayout,
    /// Pipeline layouts by `[textured][shadowed]`: the texture group is bound only for
    /// variants that sample maps, the shadow bindings only where lights cast shadows.
    layouts: [[wgpu::PipelineLayout; 2]; 2],
    shadows: super::shadows::ShadowPass,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    textures: TextureCache,
    meshes: super::meshes::MeshCache<GpuMesh>,
    color_format: wgpu::TextureFormat,
}

/// One object's GPU mesh.
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

fn uniform_entry(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Renderer {
    /// A renderer on a new headless context.
    pub fn headless() -> Result<Self> {
        Self::new(Context::headless()?)
    }

    /// A renderer on an existing context.
    pub fn new(ctx: Context) -> Result<Self> {
        let device = &ctx.device;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[uniform_entry(0, false), uniform_entry(1, false)],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform_entry(0, true)],
        });
        let mut shadow_entries = vec![uniform_entry(0, false), uniform_entry(1, false)];
        shadow_entries.extend(super::shadows::frame_layout_entries());
        let shadow_frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame-shadowed"),
            entries: &shadow_entries,
        });
        let textures = TextureCache::new(device);
        let layout = |textured: bool, shadowed: bool| {
            let frame = if shadowed { &shadow_frame_layout } else { &frame_layout };
            let groups = [Some(frame), Some(&object_layout), Some(&textures.layout)];
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("forward"),
                bind_group_layouts: &groups[..if textured { 3 } else { 2 }],
                immediate_size: 0,
            })
        };
        let layouts = [[layout(false, false), layout(false, true)], [layout(true, false), layout(true, true)]];
        let stride = std::mem::size_of::<VertexRaw>() as u64;
        let shadows = super::shadows::ShadowPass::new(device, &object_layout, &textures.layout, stride);
        let color_format = pick_color_format(&ctx.adapter, device.features());
        Ok(Self {
            ctx,
            frame_layout,
            shadow_frame_layout,
            object_layout,
            layouts,
            shadows,
            pipelines: HashMap::new(),
            textures,
            meshes: super::meshes::MeshCache::new(),
            color_format,
        })
    }

    /// The context this renderer draws with.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The float format frames are shaded into (`Rgba32Float` where the adapter
    /// can multisample and resolve it, else `Rgba16Float`).
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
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

    /// Renders `scene` with explicit options.
    pub fn render_with(&mut self, scene: &Scene, options: &RenderOptions) -> Result<Rendered> {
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
        let features = self.prepare(scene, options)?;
        let rendered = self.encode(scene, features, options).and_then(|(encoder, targets, timer)| {
            let frame =
                super::readback::read_frame(&self.ctx, encoder, &targets.readable, width, height, self.color_format)?;
            let gpu_ms = match &timer {
                Some(t) => Some(t.read_ms(&self.ctx)?),
                None => None,
            };
            Ok(Rendered { frame, gpu_ms, features })
        });
        let oom = pollster::block_on(oom.pop()).map(|e| Error::Gpu(format!("out of GPU memory: {e}")));
        let invalid = pollster::block_on(scope.pop()).map(|e| Error::Gpu(e.to_string()));
        let rendered = match oom.or(invalid) {
            Some(e) => Err(e),
            None => rendered,
        };
        if rendered.is_err() {
            // The maps may not hold what the frame meant them to.
            self.shadows.forget();
        }
        rendered
    }

    /// The feature set to draw `scene` with, its pipelines compiled (or found in the
    /// cache) and its textures resident.
    fn prepare(&mut self, scene: &Scene, options: &RenderOptions) -> Result<FeatureSet> {
        if options.half && !self.ctx.device.features().contains(wgpu::Features::SHADER_F16) {
            return Err(Error::Unsupported("f16 shading needs an adapter with shader-f16".into()));
        }
        let specialised = FeatureSet { half: options.half, ..FeatureSet::of(scene) };
        let features = if options.everything {
            specialised.everything()
        } else if options.unspecialised {
            specialised.unspecialised()
        } else {
            specialised
        };
        for object in &scene.objects {
            self.pipeline(PipelineKey { features, variant: Variant::of(scene, object), probe: options.probe })?;
        }
        let drawn = scene.objects.iter().map(|o| &scene.materials[o.material]);
        self.textures.prepare(&self.ctx.device, &self.ctx.queue, drawn)?;
        Ok(features)
    }

    fn pipeline(&mut self, key: PipelineKey) -> Result<&wgpu::RenderPipeline> {
        let PipelineKey { features, variant, probe } = key;
        if !self.pipelines.contains_key(&key) {
            let source = match probe {
                Probe::None | Probe::EmptyPass => shader::forward_source(&features, &variant),
                Probe::MinimalPhong | Probe::Trivial => shader::probe_source(&features, &variant),
            };
            // Validate with naga first, for a readable error instead of a device panic.
            shader::validate(&source)?;
            let device = &self.ctx.device;
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("forward.wgsl"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let layout = &self.layouts[usize::from(variant.textured())][usize::from(features.shadows())];
            let target = Target { format: self.color_format, samples: features.msaa };
            let pipeline = build_pipeline(device, &module, layout, target, &variant, probe.entry_point(&variant));
            self.pipelines.insert(key, pipeline);
        }
        Ok(&self.pipelines[&key])
    }

    /// Renders `scene` into a float texture on the GPU (no readback), for display:
    /// the same pipelines and passes as [`Renderer::render`].
    /// With `options.timestamps` (and adapter support) the pass's GPU time in ms comes back too.
    pub fn render_texture(
        &mut self,
        scene: &Scene,
        options: &RenderOptions,
    ) -> Result<(wgpu::Texture, FeatureSet, Option<f64>)> {
        scene.validate()?;
        self.ctx.check_alive()?;
        let scope = self.ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let features = self.prepare(scene, options)?;
        let (encoder, targets, timer) = self.encode(scene, features, options)?;
        self.ctx.queue.submit([encoder.finish()]);
        if let Some(e) = pollster::block_on(scope.pop()) {
            self.shadows.forget();
            return Err(Error::Gpu(e.to_string()));
        }
        let gpu_ms = match &timer {
            Some(t) => Some(t.read_ms(&self.ctx)?),
            None => None,
        };
        Ok((targets.readable, features, gpu_ms))
    }

    /// Records the forward pass (pipelines must exist) and returns the encoder to submit.
    fn encode(
        &mut self,
        scene: &Scene,
        features: FeatureSet,
        options: &RenderOptions,
    ) -> Result<(wgpu::CommandEncoder, Targets, Option<super::timing::PassTimer>)> {
        let (width, height) = (scene.output.width, scene.output.height);
        let set = scene.light_set();
        let lights = set.to_f32();
        let view_proj = scene.camera.view_projection(width, height).as_mat4();
        let directionals = lights.directionals.len() as u32;
        let camera = CameraRaw::new(view_proj, scene.camera.eye.as_vec3(), directionals, lights.ambient);
        let keys: Vec<_> = scene.objects.iter().map(|o| self.mesh_key(o)).collect();
        // Shadow casters: every object that is not blended, ray-cast spheres by their mesh.
        let caster_keys: Vec<(usize, super::meshes::MeshKey)> = if features.shadows() {
            let casting = (0..scene.objects.len()).filter(|&i| object_casts_shadows(scene, i)).collect::<Vec<_>>();
            casting.into_iter().map(|i| (i, self.mesh_key(&shadow_caster(&scene.objects[i])))).collect()
        } else {
            Vec::new()
        };
        let cached = |k| self.meshes.entry(k).ok_or_else(|| Error::Gpu("a mesh went missing from the cache".into()));
        let entries = keys.iter().map(cached).collect::<Result<Vec<_>>>()?;
        let caster_entries = caster_keys.iter().map(|(_, k)| cached(k)).collect::<Result<Vec<_>>>()?;
        let meshes: Vec<&CpuMesh> = entries.iter().map(|e| &*e.cpu).collect();
        let shadow_views =
            if features.shadows() { crate::shadow::ShadowViews::of(scene, &meshes) } else { Default::default() };
        if features.shadows() {
            self.shadows.maps(&self.ctx.device, &shadow_views.views)?;
        }
        let frame_group = self.frame_bind_group(&camera, &LightsRaw::new(&lights, &shadow_views), &shadow_views);
        let lists = light_lists(scene, &meshes, options.cull_lights && !options.everything);
        let lists: Vec<LightList> =
            if options.everything { lists.iter().map(|_| everything_list(&set)).collect() } else { lists };
        let (object_group, stride) = self.object_bind_group(scene, &lists);
        let gpu_meshes: Vec<&GpuMesh> = entries.iter().map(|e| &e.gpu).collect();
        let order = draw_order(scene, &meshes);
        let map_groups = scene
            .objects
            .iter()
            .map(|o| {
                let textured = Variant::of(scene, o).textured();
                textured.then(|| self.textures.bind_group(&self.ctx.device, &scene.materials[o.material])).transpose()
            })
            .collect::<Result<Vec<Option<wgpu::BindGroup>>>>()?;
        let casters: Vec<super::shadows::Caster<'_>> = caster_keys
            .iter()
            .zip(&caster_entries)
            .map(|((i, _), e)| super::shadows::Caster {
                vertices: &e.gpu.vertices,
                indices: &e.gpu.indices,
                index_count: e.gpu.index_count,
                object_offset: (*i as u64 * stride) as u32,
                coverage: shadow_coverage(scene, *i, map_groups[*i].as_ref()),
            })
            .collect();
        let device = &self.ctx.device;

        let timer = (options.timestamps && device.features().contains(wgpu::Features::TIMESTAMP_QUERY))
            .then(|| super::timing::PassTimer::new(device));
        let targets = Targets::new(device, width, height, features.msaa, self.color_format);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        // The last frame's maps serve while lights and casters are unchanged.
        let shadow_key = features.shadows().then(|| {
            let masked = |c: &super::shadows::Caster<'_>| matches!(c.coverage, super::shadows::Coverage::Masked(_));
            let casting: Vec<(usize, bool)> =
                caster_keys.iter().zip(&casters).map(|(&(i, _), c)| (i, masked(c))).collect();
            super::shadows::ShadowKey::of(scene, &shadow_views.views, &casting)
        });
        let reuse = |key: &super::shadows::ShadowKey| options.reuse_shadows && self.shadows.holds(key);
        let shadow_key = shadow_key.filter(|key| !reuse(key));
        let draws_shadows = shadow_key.is_some();
        if let Some(key) = shadow_key {
            let draws = (&object_group, &casters[..]);
            self.shadows.encode(&self.ctx, &mut encoder, &shadow_views.views, draws, timer.as_ref(), key)?;
        }
        {
            let bg = scene.output.background;
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("forward"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &targets.color_view,
                    depth_slice: None,
                    resolve_target: targets.resolve_view.as_ref(),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r: bg.x, g: bg.y, b: bg.z, a: 0.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                // Timed from the first shadow pass, where there are any, to this pass's end.
                timestamp_writes: timer.as_ref().map(|t| t.span(!draws_shadows, true)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &frame_group, &[]);
            let drawn = if options.probe == Probe::EmptyPass { &[][..] } else { &order[..] };
            for &i in drawn {
                let mesh = &gpu_meshes[i];
                let variant = Variant::of(scene, &scene.objects[i]);
                pass.set_pipeline(&self.pipelines[&PipelineKey { features, variant, probe: options.probe }]);
                pass.set_bind_group(1, &object_group, &[(i as u64 * stride) as u32]);
                if let Some(group) = &map_groups[i] {
                    pass.set_bind_group(2, group, &[]);
                }
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        }
        // The pass holds its buffers; meshes this frame did not draw are let go.
        self.meshes.end_frame();
        if let Some(t) = &timer {
            t.resolve(&mut encoder);
        }
        Ok((encoder, targets, timer))
    }

    /// The frame group: camera and lights, and with shadowed lights their views and maps.
    fn frame_bind_group(
        &self,
        camera: &CameraRaw,
        lights: &LightsRaw,
        shadows: &crate::shadow::ShadowViews,
    ) -> wgpu::BindGroup {
        let device = &self.ctx.device;
        let camera = self.upload("camera", bytemuck::bytes_of(camera), wgpu::BufferUsages::UNIFORM);
        let lights = self.upload("lights", bytemuck::bytes_of(lights), wgpu::BufferUsages::UNIFORM);
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: lights.as_entire_binding() },
        ];
        let maps = self.shadows.array().filter(|_| !shadows.views.is_empty());
        let views = maps.map(|_| {
            let raw = ShadowViewsRaw::new(&shadows.views);
            self.upload("shadow-views", bytemuck::bytes_of(&raw), wgpu::BufferUsages::STORAGE)
        });
        if let (Some(array), Some(views)) = (maps, &views) {
            entries.push(wgpu::BindGroupEntry { binding: 2, resource: views.as_entire_binding() });
            entries.push(wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(array) });
        }
        let layout = if maps.is_some() { &self.shadow_frame_layout } else { &self.frame_layout };
        device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("frame"), layout, entries: &entries })
    }

    /// All objects' uniforms in one buffer, bound with a dynamic offset per draw.
    fn object_bind_group(&self, scene: &Scene, lists: &[LightList]) -> (wgpu::BindGroup, u64) {
        let raws: Vec<ObjectRaw> = scene
            .objects
            .iter()
            .zip(lists)
            .map(|(o, list)| {
                let named = &scene.materials[o.material];
                let (model, normal) = object_matrices(o);
                let mut raw = ObjectRaw::new(model, normal, &named.material.to_f32(), surface_alpha(named), list);
                raw.eye_object = eye_object(scene, o);
                raw
            })
            .collect();
        dynamic_uniforms(&self.ctx, "objects", &self.object_layout, &raws)
    }

    /// The cache key of `object`'s mesh, built and uploaded on first use.
    fn mesh_key(&mut self, object: &crate::scene::Object) -> super::meshes::MeshKey {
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

/// One mesh's vertex and index buffers.
fn upload_mesh(ctx: &Context, mesh: &CpuMesh) -> GpuMesh {
    let vertices: Vec<VertexRaw> = (0..mesh.positions.len())
        .map(|i| VertexRaw {
            position: mesh.positions[i].into(),
            normal: mesh.normals[i].into(),
            uv: mesh.uv(i).into(),
            color: mesh.color(i).into(),
        })
        .collect();
    GpuMesh {
        vertices: upload(ctx, "vertices", bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
        indices: upload(ctx, "indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
        index_count: mesh.indices.len() as u32,
    }
}

impl Renderer {
    /// A buffer holding `bytes`, written through the queue.
    fn upload(&self, label: &str, bytes: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
        upload(&self.ctx, label, bytes, usage)
    }
}

/// `items` in one uniform buffer, each at a stride the device's offset alignment allows,
/// bound (binding 0 of `layout`) with a dynamic offset of `index × stride` per draw.
pub(super) fn dynamic_uniforms<T: bytemuck::Pod>(
    ctx: &Context,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    items: &[T],
) -> (wgpu::BindGroup, u64) {
    let size = std::mem::size_of::<T>() as u64;
    let align = ctx.device.limits().min_uniform_buffer_offset_alignment as u64;
    let stride = size.div_ceil(align) * align;
    let mut bytes = vec![0u8; (stride * items.len().max(1) as u64) as usize];
    for (i, item) in items.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size as usize].copy_from_slice(bytemuck::bytes_of(item));
    }
    let buffer = upload(ctx, label, &bytes, wgpu::BufferUsages::UNIFORM);
    let group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &buffer,
                offset: 0,
                size: wgpu::BufferSize::new(size),
            }),
        }],
    });
    (group, stride)
}

/// A buffer holding `bytes`, written through the queue (unlike mapping at
/// creation, this cannot panic when the device has been lost).
fn upload(ctx: &Context, label: &str, bytes: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    let size = (bytes.len() as u64).max(4).div_ceil(wgpu::COPY_BUFFER_ALIGNMENT) * wgpu::COPY_BUFFER_ALIGNMENT;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    ctx.queue.write_buffer(&buffer, 0, bytes);
    buffer
}

/// The eye in the object's space and, for a sphere, its radius: what a ray-cast
/// sphere's fragments intersect their rays with.
pub fn eye_object(scene: &Scene, object: &crate::scene::Object) -> [f32; 4] {
    let eye = object.transform.matrix().inverse().transform_point3(scene.camera.eye);
    let radius = match object.shape {
        crate::scene::Shape::Sphere { radius, .. } => radius,
        _ => 0.0,
    };
    [eye.x as f32, eye.y as f32, eye.z as f32, radius as f32]
}

/// `[opacity, alpha cutoff]` of a material, as the GPU receives them.
pub fn surface_alpha(m: &crate::scene::NamedMaterial) -> [f32; 2] {
    let cutoff = match m.alpha {
        crate::scene::AlphaMode::Mask { cutoff } => cutoff as f32,
        _ => 0.0,
    };
    [m.opacity as f32, cutoff]
}

/// The order objects are drawn in: opaque and masked ones in scene order, then blended
/// ones from the farthest to the nearest (distance from the eye to their bounding
/// sphere's centre; ties keep scene order), so each blends over what is behind it.
pub fn draw_order<M: std::borrow::Borrow<CpuMesh>>(scene: &Scene, meshes: &[M]) -> Vec<usize> {
    let blends = |i: usize| scene.materials[scene.objects[i].material].blends();
    let mut order: Vec<usize> = (0..scene.objects.len()).filter(|&i| !blends(i)).collect();
    let mut blended: Vec<(f64, usize)> = (0..scene.objects.len())
        .filter(|&i| blends(i))
        .map(|i| {
            let (centre, _) = bounding_sphere(meshes[i].borrow(), scene.objects[i].transform.matrix());
            (centre.distance_squared(scene.camera.eye), i)
        })
        .collect();
    blended.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    order.extend(blended.into_iter().map(|(_, i)| i));
    order
}

/// A list naming every slot of the light arrays (the unspecialised shader's view).
fn everything_list(set: &crate::lighting::f64::LightSet) -> LightList {
    LightList::new(set, (0..MAX_POINT_LIGHTS).collect(), (0..MAX_SPOT_LIGHTS).collect())
}

/// Whether object `i` of `scene` casts shadows: every object but blended ones (a
/// translucent surface's shadow would need coverage, not depth).
pub fn object_casts_shadows(scene: &Scene, i: usize) -> bool {
    !scene.materials[scene.objects[i].material].blends()
}

/// How object `i` covers its shadow: alpha-masked objects (not ray-cast) discard below
/// their cutoff, reading their base texture through `textures` where they have one.
fn shadow_coverage<'a>(scene: &Scene, i: usize, textures: Option<&'a wgpu::BindGroup>) -> super::shadows::Coverage<'a> {
    let variant = Variant::of(scene, &scene.objects[i]);
    if variant.alpha != Alpha::Mask || variant.raycast {
        return super::shadows::Coverage::Opaque;
    }
    super::shadows::Coverage::Masked(textures.filter(|_| variant.base_texture))
}

/// The object as it casts shadows: ray-cast spheres by their tessellated mesh (their
/// drawn proxy is a cube); everything else as drawn.
pub fn shadow_caster(object: &crate::scene::Object) -> crate::scene::Object {
    let shading = if object.shading == Shading::Raycast { Shading::Phong } else { object.shading };
    crate::scene::Object { shading, ..object.clone() }
}

/// Per object, the lights it evaluates: those that can reach its bounds (`cull`), or all.
pub fn light_lists<M: std::borrow::Borrow<CpuMesh>>(scene: &Scene, meshes: &[M], cull: bool) -> Vec<LightList> {
    let set = scene.light_set();
    scene
        .objects
        .iter()
        .zip(meshes)
        .map(|(o, mesh)| {
            if !cull {
                return LightList::all(&set);
            }
            let (centre, radius) = bounding_sphere(mesh.borrow(), o.transform.matrix());
            LightList::reaching(&set, centre, radius)
        })
        .collect()
}

/// The object's mesh as drawn: unwelded with plane normals for flat shading, and
/// with winding flipped where its transform mirrors, so front faces stay the
/// outward ones after the transform.
pub fn object_mesh(object: &crate::scene::Object) -> CpuMesh {
    let mut mesh = match (&object.shape, object.shading) {
        // A ray-cast sphere's proxy: the cube it is inscribed in.
        (crate::scene::Shape::Sphere { radius, .. }, Shading::Raycast) => crate::geometry::cube(2.0 * radius),
        (shape, _) => mesh_for(shape),
    };
    if object.shading == Shading::Flat {
        mesh = crate::geometry::flat_mesh(&mesh).0;
    }
    if object.transform.mirrors() {
        mesh.flip_winding();
    }
    mesh
}

/// Model and normal matrices of an object in `f32`, as the GPU receives them.
pub fn object_matrices(object: &crate::scene::Object) -> (Mat4, Mat3) {
    (object.transform.matrix().as_mat4(), object.transform.normal_matrix().as_mat3())
}

fn pick_color_format(adapter: &wgpu::Adapter, features: wgpu::Features) -> wgpu::TextureFormat {
    use wgpu::TextureFormatFeatureFlags as F;
    let f = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float).flags;
    // Blended materials need a blendable target.
    if f.contains(F::MULTISAMPLE_X4 | F::MULTISAMPLE_RESOLVE) && features.contains(wgpu::Features::FLOAT32_BLENDABLE) {
        wgpu::TextureFormat::Rgba32Float
    } else {
        wgpu::TextureFormat::Rgba16Float
    }
}

/// The colour target a pipeline draws into.
#[derive(Clone, Copy)]
struct Target {
    format: wgpu::TextureFormat,
    samples: u32,
}

fn build_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    target: Target,
    variant: &Variant,
    fragment_entry: &str,
) -> wgpu::RenderPipeline {
    let options = wgpu::PipelineCompilationOptions::default();
    let all = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4];
    // Only the attributes the variant's shader reads are fetched.
    let wanted = [true, true, variant.textured(), variant.vertex_colors];
    let attributes: Vec<wgpu::VertexAttribute> = all.iter().zip(wanted).filter(|(_, w)| *w).map(|(a, _)| *a).collect();
    let blending = variant.alpha == Alpha::Blend;
    // c = α c_src + (1 − α) c_dst; the alpha channel accumulates coverage the same way.
    let blend = blending.then_some(wgpu::BlendState::ALPHA_BLENDING);
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("forward"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: options.clone(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<VertexRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            // A ray-cast sphere's proxy is drawn by its back faces: one fragment a pixel,
            // and still there with the eye inside the proxy.
            cull_mode: if variant.raycast {
                Some(wgpu::Face::Front)
            } else {
                variant.cull_back.then_some(wgpu::Face::Back)
            },
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(!blending),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: target.samples, mask: !0, alpha_to_coverage_enabled: false },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment_entry),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: target.format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The colour (multisampled where MSAA > 1), resolve and depth targets of one frame.
struct Targets {
    /// The single-sample texture read back: the colour target, or the resolve target.
    readable: wgpu::Texture,
    color_view: wgpu::TextureView,
    resolve_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32, format: wgpu::TextureFormat) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let readable =
            texture("color", format, 1, usage | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::TEXTURE_BINDING);
        let depth_view = texture("depth", DEPTH_FORMAT, samples, usage).create_view(&Default::default());
        let single_view = readable.create_view(&Default::default());
        let (color_view, resolve_view) = if samples == 1 {
            (single_view, None)
        } else {
            (texture("color-msaa", format, samples, usage).create_view(&Default::default()), Some(single_view))
        };
        Self { readable, color_view, resolve_view, depth_view }
    }
}
