//! Recording a frame: the cluster lists where the GPU builds them, the shadow passes where the
//! plan has shadow views (unless the last frame's maps still hold), then the forward pass
//! over the plan's draw order.

use super::meshes::GpuMesh;
use super::options::{Probe, Recording};
use super::pipelines::{DEPTH_FORMAT, PipelineKey, Pipelines};
use super::shadows::{Caster, Coverage, ShadowPass};
use super::timing::PassTimer;
use crate::error::{Error, Result};
use crate::prepare::Prepared;

/// What one frame draws with on the GPU: its bind groups and meshes, ready to record.
pub(super) struct FrameResources<'a> {
    /// Group 0: camera, lights, shadow views and maps.
    pub frame_group: wgpu::BindGroup,
    /// Group 1: every object's uniforms, at `stride` bytes apart.
    pub object_group: wgpu::BindGroup,
    pub stride: u64,
    /// Group 2 per object: its material maps, where its variant samples any.
    pub map_groups: Vec<Option<wgpu::BindGroup>>,
    /// Per object, its mesh as drawn.
    pub meshes: Vec<&'a GpuMesh>,
    /// Per caster of the plan, its mesh as it casts.
    pub caster_meshes: Vec<&'a GpuMesh>,
    /// The cluster lists the GPU builds, where the plan leaves them to it.
    pub lists: Option<(&'a super::assign::FrameLists, &'a super::assign::ListPipelines)>,
}

/// Records `frame`'s passes into a new encoder (its pipelines compiled, its maps allocated);
/// returns the encoder, the frame's targets and its timer.
pub(super) fn record(
    ctx: &super::context::Context,
    (pipelines, shadows): (&Pipelines, &mut ShadowPass),
    frame: &Prepared,
    res: &FrameResources<'_>,
    options: &Recording,
) -> Result<(wgpu::CommandEncoder, Targets, Option<PassTimer>)> {
    let (scene, plan) = (frame.scene(), frame.plan());
    let device = &ctx.device;
    let features = plan.features;
    let timer = (options.timestamps && device.features().contains(wgpu::Features::TIMESTAMP_QUERY))
        .then(|| PassTimer::new(device));
    let (width, height) = (scene.output.width, scene.output.height);
    let targets = Targets::new(device, width, height, features.msaa, pipelines.color_format);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
    if let Some((lists, pipelines)) = res.lists {
        lists.encode(pipelines, &mut encoder, timer.as_ref());
    }
    let casters: Vec<Caster<'_>> = plan
        .casters
        .iter()
        .zip(&res.caster_meshes)
        .map(|(&(i, coverage), mesh)| Caster {
            vertices: &mesh.vertices,
            indices: &mesh.indices,
            index_count: mesh.index_count,
            object_offset: (i as u64 * res.stride) as u32,
            coverage: match coverage {
                crate::plan::Coverage::Opaque => Coverage::Opaque,
                crate::plan::Coverage::Masked { textured } => {
                    Coverage::Masked(res.map_groups[i].as_ref().filter(|_| textured))
                }
            },
        })
        .collect();
    // The last frame's maps serve while their views and the casters are unchanged.
    let views = &plan.shadows.views[..];
    let stale = frame.shadow_key().map(|key| match options.reuse_shadows {
        true => shadows.stale(key),
        false => vec![true; views.len()],
    });
    let draws_shadows = stale.iter().flatten().any(|&s| s);
    shadows.last = 0;
    if let (true, Some(key), Some(stale)) = (draws_shadows, frame.shadow_key(), &stale) {
        let draws = (&res.object_group, &casters[..]);
        shadows.encode(ctx, &mut encoder, (&plan.shadows, stale), draws, timer.as_ref(), key.clone())?;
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
        pass.set_bind_group(0, &res.frame_group, &[]);
        let drawn = if options.probe == Probe::EmptyPass { &[][..] } else { &plan.order[..] };
        for &i in drawn {
            let mesh = res.meshes[i];
            let key = PipelineKey { features, variant: plan.objects[i].variant, probe: options.probe };
            let pipeline = pipelines.compiled(&key).ok_or(Error::Internal("a pipeline went missing"))?;
            pass.set_pipeline(pipeline);
            pass.set_bind_group(1, &res.object_group, &[(i as u64 * res.stride) as u32]);
            if let Some(group) = &res.map_groups[i] {
                pass.set_bind_group(2, group, &[]);
            }
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        }
    }
    if let Some(t) = &timer {
        t.resolve(&mut encoder);
    }
    Ok((encoder, targets, timer))
}

/// The colour (multisampled where MSAA > 1), resolve and depth targets of one frame.
pub(super) struct Targets {
    /// The single-sample texture read back: the colour target, or the resolve target.
    pub readable: wgpu::Texture,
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
