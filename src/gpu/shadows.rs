//! The shadow pass: one depth-only render per shadow view into its tile of the shadow
//! atlas (`plan::shadows::Atlas`: one `Depth32Float` array, every layer the side of the
//! largest tile), read back by the forward pass with `textureLoad`. A layer is cleared and
//! drawn whole (its tiles one by one, each in its viewport) when any of its tiles is stale.

use super::layout::ShadowViewRaw;
use crate::error::{Error, Result};
use crate::lighting::f64::ShadowView;
use crate::plan::{Atlas, SHADOW_MEMORY_BUDGET, ShadowKey};
use crate::shader;

/// The depth format of shadow maps.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The pass's pipelines and the maps it renders into (kept while their size fits).
pub(crate) struct ShadowPass {
    view_layout: wgpu::BindGroupLayout,
    /// Depth only, for opaque casters.
    opaque: wgpu::RenderPipeline,
    /// Alpha-masked casters without, and with, a base texture.
    masked: [wgpu::RenderPipeline; 2],
    maps: Option<Maps>,
    /// What the maps hold now (`None`: nothing known to be right).
    key: Option<ShadowKey>,
    /// Shadow passes encoded so far (one per view a frame renders).
    pub passes: u64,
    /// Views drawn by the last frame recorded (0 where it kept every map).
    pub last: u64,
}

/// The map array and its views.
pub(crate) struct Maps {
    side: u32,
    layers: u32,
    layer_views: Vec<wgpu::TextureView>,
    /// The whole array, as the forward pass samples it.
    pub array: wgpu::TextureView,
}

/// How a caster's fragments are kept.
pub(crate) enum Coverage<'a> {
    /// Every fragment (depth only).
    Opaque,
    /// Fragments whose alpha reaches the cutoff: opacity × vertex alpha, and the base
    /// texture's alpha through this bind group (the forward pass's texture group).
    Masked(Option<&'a wgpu::BindGroup>),
}

/// One draw of the shadow pass: a mesh, its object's uniform offset and its coverage.
pub(crate) struct Caster<'a> {
    pub vertices: &'a wgpu::Buffer,
    pub indices: &'a wgpu::Buffer,
    pub index_count: u32,
    pub object_offset: u32,
    pub coverage: Coverage<'a>,
}

impl ShadowPass {
    pub fn new(
        device: &wgpu::Device,
        object_layout: &wgpu::BindGroupLayout,
        texture_layout: &wgpu::BindGroupLayout,
        vertex_stride: u64,
    ) -> Self {
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow-view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let groups = [Some(&view_layout), Some(object_layout), Some(texture_layout)];
        let build = |textured: bool, masked: bool| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &groups[..if textured { 3 } else { 2 }],
                immediate_size: 0,
            });
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("shadow_pass.wgsl"),
                source: wgpu::ShaderSource::Wgsl(shader::shadow_pass_source(textured).into()),
            });
            // The vertex buffer's layout (`VertexRaw`), of which the pass reads the position, and
            // for masked casters the texture coordinates and colour.
            let all = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4];
            let wanted = |a: &&wgpu::VertexAttribute| a.shader_location == 0 || (masked && a.shader_location >= 2);
            let attributes: Vec<wgpu::VertexAttribute> = all.iter().filter(wanted).copied().collect();
            shadow_pipeline(device, &layout, &module, vertex_stride, &attributes, masked)
        };
        Self {
            opaque: build(false, false),
            masked: [build(false, true), build(true, true)],
            view_layout,
            maps: None,
            key: None,
            passes: 0,
            last: 0,
        }
    }

    /// Maps for `atlas`, reusing the last frame's while they are the same size.
    pub fn maps(&mut self, device: &wgpu::Device, atlas: &Atlas) -> Result<&Maps> {
        let (side, layers, bytes) = (atlas.side, atlas.layers, atlas.bytes());
        if bytes > SHADOW_MEMORY_BUDGET {
            return Err(Error::ShadowBudget { mib: bytes >> 20, layers, side, budget_mib: SHADOW_MEMORY_BUDGET >> 20 });
        }
        if !self.maps.as_ref().is_some_and(|m| m.side == side && m.layers == layers) {
            self.maps = Some(Maps::new(device, side, layers));
            self.key = None;
        }
        self.maps.as_ref().ok_or(Error::Internal("shadow maps went missing"))
    }

    /// The map array of the last prepared frame, as the forward pass reads it.
    pub fn array(&self) -> Option<&wgpu::TextureView> {
        self.maps.as_ref().map(|m| &m.array)
    }

    /// Per view of `key`, whether its map must be rendered: the maps hold the others already.
    pub fn stale(&self, key: &ShadowKey) -> Vec<bool> {
        key.stale_views(self.key.as_ref())
    }

    /// Forgets what the maps hold (after a frame that may not have completed).
    pub fn forget(&mut self) {
        self.key = None;
    }

    /// Records one depth pass per atlas layer holding a `stale` view, drawing the view's
    /// casters into each of the layer's tiles, for the maps to hold `key` (the other layers
    /// hold theirs already). Returns the views drawn.
    pub fn encode(
        &mut self,
        ctx: &super::context::Context,
        encoder: &mut wgpu::CommandEncoder,
        (shadows, stale): (&crate::plan::ShadowViews, &[bool]),
        (object_group, casters): (&wgpu::BindGroup, &[Caster<'_>]),
        timer: Option<&super::timing::PassTimer>,
        key: ShadowKey,
    ) -> Result<u64> {
        let (views, atlas) = (&shadows.views, &shadows.atlas);
        let raws: Vec<ShadowViewRaw> = views.iter().zip(&atlas.tiles).map(|(v, t)| ShadowViewRaw::new(v, t)).collect();
        let (group, stride) = super::uniforms::dynamic_uniforms(ctx, "shadow-views", &self.view_layout, &raws);
        let maps = self.maps.as_ref().ok_or(Error::Internal("shadow maps were not prepared"))?;
        let stale_layer = |layer: u32| atlas.tiles.iter().zip(stale).any(|(t, &s)| s && t.layer == layer);
        let mut drawn = 0;
        for layer in (0..atlas.layers).filter(|&l| stale_layer(l)) {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &maps.layer_views[layer as usize],
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                // The frame's time starts with its first shadow pass.
                timestamp_writes: timer.filter(|_| drawn == 0).map(|t| t.span(true, false)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            for (i, (view, tile)) in views.iter().zip(&atlas.tiles).enumerate().filter(|(_, (_, t))| t.layer == layer) {
                let culled = shadows.casters.get(i).map_or(&[][..], |c| &c[..]);
                let casters = (object_group, casters, culled);
                draw_tile(&mut pass, (view, tile), (&group, (i as u64 * stride) as u32), casters, self);
                drawn += 1;
            }
        }
        self.passes += drawn;
        self.last = drawn;
        self.key = Some(key);
        Ok(drawn)
    }

    fn pipeline(&self, coverage: &Coverage<'_>) -> &wgpu::RenderPipeline {
        match coverage {
            Coverage::Opaque => &self.opaque,
            Coverage::Masked(None) => &self.masked[0],
            Coverage::Masked(Some(_)) => &self.masked[1],
        }
    }
}

/// Draws the view's casters (`culled`: indices into `casters`) into its tile (its viewport
/// and scissor).
fn draw_tile(
    pass: &mut wgpu::RenderPass<'_>,
    (view, tile): (&ShadowView, &crate::plan::Tile),
    (group, offset): (&wgpu::BindGroup, u32),
    (object_group, casters, culled): (&wgpu::BindGroup, &[Caster<'_>], &[u32]),
    shadows: &ShadowPass,
) {
    let side = view.resolution as f32;
    pass.set_viewport(tile.x as f32, tile.y as f32, side, side, 0.0, 1.0);
    pass.set_scissor_rect(tile.x, tile.y, side as u32, side as u32);
    pass.set_bind_group(0, group, &[offset]);
    for c in culled.iter().filter_map(|&k| casters.get(k as usize)) {
        pass.set_pipeline(shadows.pipeline(&c.coverage));
        if let Coverage::Masked(Some(textures)) = c.coverage {
            pass.set_bind_group(2, textures, &[]);
        }
        pass.set_bind_group(1, object_group, &[c.object_offset]);
        pass.set_vertex_buffer(0, c.vertices.slice(..));
        pass.set_index_buffer(c.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..c.index_count, 0, 0..1);
    }
}

/// A shadow-pass pipeline: both faces cast, `Less` depth, a fragment stage only for
/// masked casters (which discard).
fn shadow_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    stride: u64,
    attributes: &[wgpu::VertexAttribute],
    masked: bool,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadow"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(if masked { "vs_shadow_masked" } else { "vs_shadow" }),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: stride,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes,
            })],
        },
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: SHADOW_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: masked.then(|| wgpu::FragmentState {
            module,
            entry_point: Some("fs_shadow_masked"),
            compilation_options: Default::default(),
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Maps {
    fn new(device: &wgpu::Device, side: u32, layers: u32) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow-maps"),
            size: wgpu::Extent3d { width: side, height: side, depth_or_array_layers: layers },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let layer_views = (0..layers)
            .map(|layer| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("shadow-layer"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: layer,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let array = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("shadow-array"),
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        Self { side, layers, layer_views, array }
    }
}

/// The frame group's entries the shadowed forward pass adds: the views and the map array.
pub(crate) fn frame_layout_entries() -> [wgpu::BindGroupLayoutEntry; 2] {
    let stages = wgpu::ShaderStages::VERTEX_FRAGMENT;
    [
        wgpu::BindGroupLayoutEntry {
            binding: 2,
            visibility: stages,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: 3,
            visibility: stages,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
            count: None,
        },
    ]
}
