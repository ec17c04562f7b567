//! Pipelines: the bind-group layouts every draw shares, and one render pipeline per
//! feature set, variant and probe, generated and compiled once and cached.

use super::context::Context;
use super::layout::VertexRaw;
use super::options::Probe;
use crate::error::Result;
use crate::plan::{Alpha, FeatureSet, Variant};
use crate::shader;
use std::collections::HashMap;

/// The depth format of the forward pass.
pub(super) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What a pipeline is compiled for.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
pub(super) struct PipelineKey {
    pub features: FeatureSet,
    pub variant: Variant,
    pub probe: Probe,
}

/// A uniform binding seen by both stages, with or without a dynamic offset.
pub(super) fn uniform_entry(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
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

/// What group 0 (the frame's bindings) holds: camera and lights (uniform or storage), the
/// shadow views and maps where lights cast shadows, the cluster grid where the plan clusters,
/// the rect lights and their LTC table where the scene has area lights.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
pub(super) struct FrameKind {
    pub shadowed: bool,
    pub storage_lights: bool,
    pub clustered: bool,
    pub area_lights: bool,
}

impl FrameKind {
    /// The kind a feature set draws with.
    pub fn of(f: &FeatureSet) -> Self {
        Self {
            shadowed: f.shadows(),
            storage_lights: f.storage_lights,
            clustered: f.clustered,
            area_lights: f.area_lights(),
        }
    }

    fn entries(self) -> Vec<wgpu::BindGroupLayoutEntry> {
        let lights = if self.storage_lights { storage_entry(1) } else { uniform_entry(1, false) };
        let mut entries = vec![uniform_entry(0, false), lights];
        if self.shadowed {
            entries.extend(super::shadows::frame_layout_entries());
        }
        if self.clustered {
            entries.extend([uniform_entry(4, false), storage_entry(5), storage_entry(6)]);
        }
        if self.area_lights {
            entries.push(storage_entry(7));
        }
        entries
    }
}

/// A read-only storage binding seen by both stages.
pub(super) fn storage_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// The forward pass's bind-group layouts and its cached pipelines.
pub(super) struct Pipelines {
    /// Group 0 by what it holds, made on first use.
    frame_layouts: HashMap<FrameKind, wgpu::BindGroupLayout>,
    /// Group 1: the object uniforms, at a dynamic offset per draw.
    pub object_layout: wgpu::BindGroupLayout,
    /// Group 2: a material's maps (bound only for variants that sample them).
    texture_layout: wgpu::BindGroupLayout,
    /// Pipeline layouts by (textured, frame kind).
    layouts: HashMap<(bool, FrameKind), wgpu::PipelineLayout>,
    cache: HashMap<PipelineKey, wgpu::RenderPipeline>,
    /// The float format frames are shaded into.
    pub color_format: wgpu::TextureFormat,
}

impl Pipelines {
    /// The layouts on `ctx`'s device (`texture_layout`: group 2, the material maps).
    pub fn new(ctx: &Context, texture_layout: &wgpu::BindGroupLayout) -> Self {
        let device = &ctx.device;
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform_entry(0, true)],
        });
        let color_format = pick_color_format(&ctx.adapter, device.features());
        Self {
            frame_layouts: HashMap::new(),
            object_layout,
            texture_layout: texture_layout.clone(),
            layouts: HashMap::new(),
            cache: HashMap::new(),
            color_format,
        }
    }

    /// Group 0's layout for frames of `kind`.
    pub fn frame_layout(&mut self, device: &wgpu::Device, kind: FrameKind) -> &wgpu::BindGroupLayout {
        self.frame_layouts.entry(kind).or_insert_with(|| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("frame"),
                entries: &kind.entries(),
            })
        })
    }

    /// The pipeline layout of `textured` draws in frames of `kind`.
    fn layout(&mut self, device: &wgpu::Device, textured: bool, kind: FrameKind) -> &wgpu::PipelineLayout {
        let frame = self.frame_layout(device, kind).clone();
        let (object, texture) = (&self.object_layout, &self.texture_layout);
        self.layouts.entry((textured, kind)).or_insert_with(|| {
            let groups = [Some(&frame), Some(object), Some(texture)];
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("forward"),
                bind_group_layouts: &groups[..if textured { 3 } else { 2 }],
                immediate_size: 0,
            })
        })
    }

    /// How many pipelines have been compiled.
    pub fn len(&self) -> usize {
        self.cache.len()
    }

    /// The pipeline for `key`, compiled on first use (its WGSL validated by naga first, for
    /// a readable error instead of a device panic).
    pub fn get(&mut self, device: &wgpu::Device, key: PipelineKey) -> Result<&wgpu::RenderPipeline> {
        let PipelineKey { features, variant, probe } = key;
        if !self.cache.contains_key(&key) {
            let (name, source) = match probe {
                Probe::None | Probe::EmptyPass => ("forward", shader::forward_source(&features, &variant)),
                Probe::MinimalPhong | Probe::MinimalWindowed | Probe::Trivial => {
                    ("probes", shader::probe_source(&features, &variant))
                }
            };
            shader::validate(name, &source)?;
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("forward.wgsl"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let target = Target { format: self.color_format, samples: features.msaa };
            let layout = self.layout(device, variant.textured(), FrameKind::of(&features)).clone();
            let pipeline = build_pipeline(device, &module, &layout, target, &variant, probe.entry_point(&variant));
            self.cache.insert(key, pipeline);
        }
        Ok(&self.cache[&key])
    }

    /// A pipeline compiled earlier with [`Self::get`].
    pub fn compiled(&self, key: &PipelineKey) -> Option<&wgpu::RenderPipeline> {
        self.cache.get(key)
    }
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
