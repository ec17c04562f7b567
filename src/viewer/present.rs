//! The present pass: the scene's float frame into the window's viewport, sRGB-encoded.

use crate::error::Result;

/// A uniform buffer binding seen by `visibility`.
fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// What an overlay pass draws with: one bind group, no depth, one colour target.
struct PassSpec<'a> {
    label: &'static str,
    source: &'a str,
    entries: &'a [wgpu::BindGroupLayoutEntry],
    /// Vertex and fragment entry points.
    entry_points: (&'static str, &'static str),
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
}

impl PassSpec<'_> {
    /// Validates the shader with naga and builds the pipeline and its bind group layout for `format`.
    fn build(
        &self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
    ) -> Result<(wgpu::RenderPipeline, wgpu::BindGroupLayout)> {
        crate::shader::validate(self.label, self.source)?;
        let label = Some(self.label);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label,
            source: wgpu::ShaderSource::Wgsl(self.source.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label, entries: self.entries });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label,
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label,
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(self.entry_points.0),
                compilation_options: Default::default(),
                buffers: self.buffers,
            },
            primitive: wgpu::PrimitiveState { topology: self.topology, ..Default::default() },
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(self.entry_points.1),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok((pipeline, layout))
    }
}

/// Pipeline and layout of `shaders/present.wgsl` for one target format.
pub struct Present {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

/// A linear frame as a float texture the present pass can draw (the error view's map).
pub fn upload(device: &wgpu::Device, queue: &wgpu::Queue, frame: &crate::Frame) -> wgpu::Texture {
    let size = wgpu::Extent3d { width: frame.width, height: frame.height, depth_or_array_layers: 1 };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("error map"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&frame.pixels),
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(16 * frame.width), rows_per_image: None },
        size,
    );
    texture
}

impl Present {
    /// Builds the pipeline for `format` (a non-sRGB 8-bit format).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Result<Self> {
        let frame = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let spec = PassSpec {
            label: "present",
            source: &crate::shader::present_source(),
            entries: &[frame, uniform_entry(1, wgpu::ShaderStages::FRAGMENT)],
            entry_points: ("vs_fullscreen", "fs_present"),
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
        };
        let (pipeline, layout) = spec.build(device, format)?;
        Ok(Self { pipeline, layout })
    }

    /// Draws `frame` (a float texture the size of the viewport) at `origin` in `pass`.
    pub fn draw(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &wgpu::Texture,
        origin: (u32, u32),
        display: &crate::output::Display,
    ) {
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("viewport"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let raw = crate::gpu::layout::PresentRaw {
            origin: [origin.0 as f32, origin.1 as f32],
            scale: display.scale(),
            tone_map: display.tone_map.code(),
        };
        queue.write_buffer(&uniform, 0, bytemuck::bytes_of(&raw));
        let view = frame.create_view(&Default::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("present"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: uniform.as_entire_binding() },
            ],
        });
        pass.set_viewport(origin.0 as f32, origin.1 as f32, frame.width() as f32, frame.height() as f32, 0.0, 1.0);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// The normals overlay: line segments from each vertex along its normal.
pub struct NormalsOverlay {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

/// World-space segments `p → p + n · length` for every vertex of every object,
/// `length` 5 % of the scene's camera distance.
pub fn normal_segments(frame: &crate::prepare::Prepared) -> Vec<[f32; 3]> {
    let scene = frame.scene();
    let length = (scene.camera.eye - scene.camera.target).length() * 0.05;
    let mut out = Vec::new();
    for (object, drawn) in scene.objects.iter().zip(frame.meshes()) {
        let mesh = &drawn.mesh;
        let (model, normal) = (object.transform.matrix(), object.transform.normal_matrix());
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let p = model.transform_point3(p.as_dvec3());
            let n = (normal * n.as_dvec3()).normalize_or_zero();
            out.push(p.as_vec3().to_array());
            out.push((p + n * length).as_vec3().to_array());
        }
    }
    out
}

/// World-space segments outlining the scene's area lights, so their shape and size show as they
/// are edited: each rect light's four edges, each disc light's rim and each sphere light's silhouette
/// as seen from the eye (the circle of radius `r √(d² − r²) / d` across the line of sight), circles
/// in 32 segments.
pub fn light_outlines(frame: &crate::prepare::Prepared) -> Vec<[f32; 3]> {
    let (scene, set) = (frame.scene(), &frame.plan().lights);
    let mut out = Vec::new();
    let mut segment = |a: glam::DVec3, b: glam::DVec3| {
        out.push(a.as_vec3().to_array());
        out.push(b.as_vec3().to_array());
    };
    for r in &set.rects {
        let (c, w, h) = (r.centre, r.half_width, r.half_height);
        let corners = [c - w - h, c + w - h, c + w + h, c - w + h];
        for i in 0..4 {
            segment(corners[i], corners[(i + 1) % 4]);
        }
    }
    let circle = |centre: glam::DVec3, (u, w): (glam::DVec3, glam::DVec3), radius: f64| {
        (0..=32).map(move |k| {
            let phi = std::f64::consts::TAU * f64::from(k) / 32.0;
            centre + (u * phi.cos() + w * phi.sin()) * radius
        })
    };
    for d in &set.discs {
        let rim: Vec<_> = circle(d.centre, d.normal.any_orthonormal_pair(), d.radius).collect();
        for k in 0..32 {
            segment(rim[k], rim[k + 1]);
        }
    }
    for s in &set.spheres {
        let to_eye = scene.camera.eye - s.centre;
        let d = to_eye.length();
        if d <= s.radius {
            continue;
        }
        let axis = to_eye / d;
        let (u, w) = axis.any_orthonormal_pair();
        // The silhouette: tangent points at r²/d towards the eye, radius r √(d² − r²) / d.
        let (centre, radius) =
            (s.centre + axis * (s.radius * s.radius / d), s.radius * (d * d - s.radius * s.radius).sqrt() / d);
        let rim: Vec<_> = circle(centre, (u, w), radius).collect();
        for k in 0..32 {
            segment(rim[k], rim[k + 1]);
        }
    }
    out
}

impl NormalsOverlay {
    /// Builds the line pipeline for `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Result<Self> {
        let attributes = wgpu::vertex_attr_array![0 => Float32x3];
        let spec = PassSpec {
            label: "lines",
            source: crate::shader::LINES_WGSL,
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX)],
            entry_points: ("vs_line", "fs_line"),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: 12,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
            topology: wgpu::PrimitiveTopology::LineList,
        };
        let (pipeline, layout) = spec.build(device, format)?;
        Ok(Self { pipeline, layout })
    }

    /// Draws `segments` with the scene camera into the current viewport.
    pub fn draw(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &mut wgpu::RenderPass<'_>,
        view_proj: glam::Mat4,
        segments: &[[f32; 3]],
    ) {
        if segments.is_empty() {
            return;
        }
        let make = |label, size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let uniform = make("lines camera", 64, wgpu::BufferUsages::UNIFORM);
        queue.write_buffer(&uniform, 0, bytemuck::cast_slice(&view_proj.to_cols_array()));
        let vertices = make("normal segments", (segments.len() * 12) as u64, wgpu::BufferUsages::VERTEX);
        queue.write_buffer(&vertices, 0, bytemuck::cast_slice(segments));
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lines"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.draw(0..segments.len() as u32, 0..1);
    }
}
