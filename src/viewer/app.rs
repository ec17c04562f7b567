//! The winit application: window, surface, egui, input and the frame loop.

use super::panel::{self, Model};
use super::present::{NormalsOverlay, Present, normal_segments};
use super::{ViewerOptions, load_font, orbit};
use crate::error::{Error, Result};
use crate::gpu::{Context, RenderOptions, Renderer};
use crate::scene::Scene;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

/// Window, surface and everything drawn into it.
struct Gpu {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    present: Present,
    normals: NormalsOverlay,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// egui textures to free once the frame that last used them is presented.
    pending_free: Vec<egui::TextureId>,
}

/// Mouse state for orbit, pan and zoom.
#[derive(Default)]
struct Drag {
    left: bool,
    right: bool,
    shift: bool,
    last: Option<(f64, f64)>,
}

/// The viewer application.
pub struct App {
    options: ViewerOptions,
    model: Model,
    gpu: Option<Gpu>,
    result: Result<()>,
    frames: u32,
    drag: Drag,
    fps_window: (Instant, u32),
    /// Sum of CPU frame times (ms), for the summary of automated runs.
    total_ms: f64,
    /// Resident memory after 50 frames (soak reporting).
    rss_after_warmup: u64,
    /// The last drawn scene and its plan to the error budget.
    budget: Option<Planned>,
}

/// A drawn scene and its plan to the error budget (`None`: it has none).
struct Planned {
    drawn: Scene,
    budget: Option<crate::budget::Budget>,
}

/// `scene` as drawn — planned to its error budget where it has one, with f16 where the plan
/// takes it — re-planned only when the drawn scene changes (the view, a slider), since a plan
/// ray-casts the objects' coverage; each new plan's report goes to `report` and the log (`-v`).
fn budgeted(
    cache: &mut Option<Planned>,
    scene: Scene,
    (cost, caps): (&crate::budget::CostModel, crate::budget::Capabilities),
    report: &mut Vec<String>,
) -> (Scene, bool) {
    if cache.as_ref().is_none_or(|p| p.drawn != scene) {
        let budget = crate::budget::plan(&scene, cost, caps);
        *report = budget.as_ref().map_or_else(Vec::new, |b| b.report());
        report.iter().for_each(|line| log::info!("{line}"));
        *cache = Some(Planned { drawn: scene.clone(), budget });
    }
    match cache.as_ref().and_then(|p| p.budget.as_ref()) {
        Some(b) => (b.scene.clone(), b.half),
        None => (scene, false),
    }
}

/// Resident set size of this process in bytes (Linux; 0 elsewhere).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0) * 4096
}

impl App {
    /// Loads the scene and applies `--set` edits (through the panel's code path).
    pub fn new(options: ViewerOptions, _event_loop: &EventLoop<()>) -> Result<Self> {
        let scene = match &options.scene {
            Some(path) => Scene::load(path)?,
            None => Scene::default_scene(),
        };
        let mut model = Model::new(scene);
        model.show_normals = options.normals;
        model.error_view.on = options.error_view;
        for (path, value) in &options.sets {
            model.apply(path, value);
            if let Some(e) = model.error.take() {
                return Err(Error::Unsupported(e));
            }
        }
        Ok(Self {
            options,
            model,
            gpu: None,
            result: Ok(()),
            frames: 0,
            drag: Drag::default(),
            fps_window: (Instant::now(), 0),
            total_ms: 0.0,
            rss_after_warmup: 0,
            budget: None,
        })
    }

    /// The outcome once the event loop has returned.
    pub fn finish(self) -> Result<()> {
        if let Some(m) = self.model.error_view.last() {
            let s = &m.stats;
            eprintln!("error view: mean {:.4}, p99 {}, max {} steps", s.mean_steps, s.p99_steps, s.max_steps);
        }
        self.result
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.result = Err(e);
        event_loop.exit();
    }

    fn create(&mut self, event_loop: &ActiveEventLoop) -> Result<Gpu> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("shade — {}", self.model.scene.name))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| Error::Unsupported(format!("cannot create a window: {e}")))?,
        );
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = wgpu::Backends::VULKAN.with_env();
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| Error::Gpu(format!("no surface for the window: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|_| Error::NoAdapter)?;
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| matches!(f, wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm))
            .ok_or_else(|| Error::Gpu(format!("the window offers no 8-bit non-sRGB format ({:?})", caps.formats)))?;
        let size = window.inner_size();
        let present_mode =
            if self.options.frames.is_some() { wgpu::PresentMode::AutoNoVsync } else { wgpu::PresentMode::AutoVsync };
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let ctx = Context::with_adapter(instance, adapter)?;
        surface.configure(&ctx.device, &config);
        let present = Present::new(&ctx.device, format)?;
        let normals = NormalsOverlay::new(&ctx.device, format)?;
        let egui_renderer = egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::PREDICTABLE);
        let renderer = Renderer::new(ctx)?;
        let egui_ctx = egui::Context::default();
        let mut fonts = egui::FontDefinitions::empty();
        fonts.font_data.insert("DejaVuSans".into(), Arc::new(egui::FontData::from_owned(load_font()?)));
        for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
            fonts.families.insert(family, vec!["DejaVuSans".into()]);
        }
        egui_ctx.set_fonts(fonts);
        let max_side = renderer.context().device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        Ok(Gpu {
            window,
            surface,
            config,
            renderer,
            present,
            normals,
            egui_ctx,
            egui_state,
            egui_renderer,
            pending_free: vec![],
        })
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gpu) = self.gpu.as_mut() else { return };
        // A minimised window (0 × 0) draws nothing.
        if gpu.config.width == 0 || gpu.config.height == 0 {
            return;
        }
        let start = Instant::now();
        let raw_input = gpu.egui_state.take_egui_input(&gpu.window);
        let mut panel_rect = egui::Rect::NOTHING;
        let model = &mut self.model;
        let mut full = gpu.egui_ctx.run_ui(raw_input, |ui| {
            let r = egui::Panel::left("controls").default_size(320.0).show(ui, |ui| panel::show(ui, model));
            panel_rect = r.response.rect;
        });
        gpu.egui_state.handle_platform_output(&gpu.window, full.platform_output);
        let ppp = full.pixels_per_point;
        let paint_jobs = gpu.egui_ctx.tessellate(full.shapes, ppp);
        let (width, height) = (gpu.config.width, gpu.config.height);
        let panel_px = ((panel_rect.max.x * ppp).ceil().max(0.0) as u32).min(width);
        let mut scene = self.model.drawn_scene();
        scene.output.width = width - panel_px;
        scene.output.height = height;
        let caps = crate::budget::Capabilities::of(&gpu.renderer);
        let (scene, half) = budgeted(&mut self.budget, scene, (&self.options.cost, caps), &mut self.model.plan);
        let frame = if scene.output.width > 0 {
            let options = RenderOptions { timestamps: true, half, ..Default::default() };
            match gpu.renderer.render_texture(&scene, &options) {
                Ok((texture, _, gpu_ms)) => {
                    self.model.gpu_ms = gpu_ms;
                    Some(Shown { texture, display: scene.output.display() })
                }
                Err(e) => {
                    self.model.error = Some(e.to_string());
                    None
                }
            }
        } else {
            None
        };
        let last = self.options.frames.is_some_and(|n| self.frames + 1 >= n);
        let automated = self.options.frames.is_some();
        let frame = error_map(&mut self.model, automated, gpu, &scene, last).or(frame);
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [width, height], pixels_per_point: ppp };
        let overlay = (self.model.show_normals && scene.output.width > 0).then(|| {
            (scene.camera.view_projection(scene.output.width, scene.output.height).as_mat4(), normal_segments(&scene))
        });
        let device = gpu.renderer.context().device.clone();
        let queue = gpu.renderer.context().queue.clone();
        for (id, deltas) in &full.textures_delta.set {
            for delta in deltas {
                gpu.egui_renderer.update_texture(&device, &queue, *id, delta);
            }
        }
        gpu.pending_free.extend(full.textures_delta.free.iter().copied());
        full.textures_delta.clear();
        let want_shot = self.model.screenshot_requested || (last && self.options.screenshot.is_some());
        if want_shot {
            let path = self
                .options
                .screenshot
                .clone()
                .filter(|_| last)
                .unwrap_or_else(|| format!("{}-screenshot.png", self.model.scene.name).into());
            let result = screenshot(
                gpu,
                &device,
                &queue,
                frame.as_ref(),
                overlay.as_ref(),
                panel_px,
                &paint_jobs,
                &screen,
                &path,
            );
            match result {
                Ok(()) => self.model.status = Some(format!("saved {}", path.display())),
                Err(e) => {
                    if last {
                        return self.fail(event_loop, e);
                    }
                    self.model.error = Some(e.to_string());
                }
            }
            self.model.screenshot_requested = false;
        }
        let surface_texture = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                // Surface lost or outdated (resize, display change): reconfigure and retry next frame.
                gpu.surface.configure(&device, &gpu.config);
                gpu.window.request_redraw();
                return;
            }
            _ => {
                gpu.window.request_redraw();
                return;
            }
        };
        let view = surface_texture.texture.create_view(&Default::default());
        compose(gpu, &device, &queue, &view, frame.as_ref(), overlay.as_ref(), panel_px, &paint_jobs, &screen);
        queue.present(surface_texture);
        for id in std::mem::take(&mut gpu.pending_free) {
            gpu.egui_renderer.free_texture(&id);
        }
        if self.model.save_requested {
            self.model.save_requested = false;
            let path = std::path::PathBuf::from(format!("{}-edited.toml", self.model.scene.name));
            let saved = crate::scene::edit::to_toml(&self.model.scene).and_then(|text| {
                std::fs::write(&path, text).map_err(|source| Error::Io { path: path.clone(), source })
            });
            match saved {
                Ok(()) => self.model.status = Some(format!("saved {}", path.display())),
                Err(e) => self.model.error = Some(e.to_string()),
            }
        }
        self.model.frame_ms = start.elapsed().as_secs_f64() * 1e3;
        self.total_ms += self.model.frame_ms;
        self.fps_window.1 += 1;
        let elapsed = self.fps_window.0.elapsed().as_secs_f64();
        if elapsed >= 1.0 {
            self.model.fps = self.fps_window.1 as f64 / elapsed;
            self.fps_window = (Instant::now(), 0);
        }
        self.frames += 1;
        if self.frames == 1 && self.options.add_lights > 0 {
            let (target, first) = (self.model.scene.camera.target, self.model.scene.lights.len());
            self.model.add_lights(panel::scattered_lights(target, first, self.options.add_lights));
        }
        if let Some(k) = self.options.resize_every.filter(|&k| k > 0 && self.frames.is_multiple_of(k)) {
            // Soak: alternate between three sizes, one of them tiny.
            let sizes = [
                (self.options.size.0, self.options.size.1),
                (200, 150),
                (self.options.size.0 / 2 + 7, self.options.size.1 / 2 + 3),
            ];
            let (w, h) = sizes[(self.frames / k) as usize % sizes.len()];
            let _ = gpu.window.request_inner_size(winit::dpi::PhysicalSize::new(w, h));
        }
        if self.frames == 50 {
            self.rss_after_warmup = resident_bytes();
        }
        if last {
            if self.frames > 50 {
                println!(
                    "resident growth after warm-up {} KiB",
                    resident_bytes().saturating_sub(self.rss_after_warmup) / 1024
                );
            }
            // For automated runs: where the scene sits in the window.
            println!("viewport {panel_px} 0 {} {height}", width - panel_px);
            println!("frames {} mean frame time {:.1} ms", self.frames, self.total_ms / self.frames as f64);
            println!("{}", panel::light_summary(&self.model.drawn_scene()));
            if let Some(e) = &self.model.error {
                println!("error shown: {e}");
            }
            event_loop.exit();
        } else {
            gpu.window.request_redraw();
        }
    }
}

/// The error view's map of `scene`, where the view is on and the map is current; updates
/// the view (starting the ray-caster once the scene settles; `automated` runs start it at
/// once and wait for it before the `last` frame).
fn error_map(model: &mut Model, automated: bool, gpu: &mut Gpu, scene: &Scene, last: bool) -> Option<Shown> {
    if scene.output.width == 0 {
        return None;
    }
    let renderer = &mut gpu.renderer;
    let view = &mut model.error_view;
    view.update(scene, automated, || renderer.render_with(scene, &RenderOptions::default()).map(|r| r.frame));
    if last && view.on {
        view.wait();
    }
    model.error_status = view.status(scene);
    let ctx = gpu.renderer.context();
    let map = view.map_for(scene)?;
    Some(Shown { texture: super::present::upload(&ctx.device, &ctx.queue, map), display: Default::default() })
}

/// A rendered scene texture and how it is shown (exposure, tone map).
struct Shown {
    texture: wgpu::Texture,
    display: crate::output::Display,
}

/// Scene (through the display transform, sRGB-encoded into its viewport) and panel into
/// `target`.
#[allow(clippy::too_many_arguments)]
fn compose(
    gpu: &mut Gpu,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    target: &wgpu::TextureView,
    frame: Option<&Shown>,
    overlay: Option<&(glam::Mat4, Vec<[f32; 3]>)>,
    panel_px: u32,
    paint_jobs: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
) {
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("viewer") });
    let extra = gpu.egui_renderer.update_buffers(device, queue, &mut encoder, paint_jobs, screen);
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("compose"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r: 0.1, g: 0.1, b: 0.1, a: 1.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        if let Some(frame) = frame {
            gpu.present.draw(device, queue, &mut pass, &frame.texture, (panel_px, 0), &frame.display);
            if let Some((view_proj, segments)) = overlay {
                gpu.normals.draw(device, queue, &mut pass, *view_proj, segments);
            }
        }
        let [w, h] = screen.size_in_pixels;
        pass.set_viewport(0.0, 0.0, w as f32, h as f32, 0.0, 1.0);
        gpu.egui_renderer.render(&mut pass, paint_jobs, screen);
    }
    queue.submit(extra.into_iter().chain([encoder.finish()]));
}

/// Composes into an offscreen texture of the window's format and saves it as PNG.
#[allow(clippy::too_many_arguments)]
fn screenshot(
    gpu: &mut Gpu,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    frame: Option<&Shown>,
    overlay: Option<&(glam::Mat4, Vec<[f32; 3]>)>,
    panel_px: u32,
    paint_jobs: &[egui::ClippedPrimitive],
    screen: &egui_wgpu::ScreenDescriptor,
    path: &std::path::Path,
) -> Result<()> {
    let [w, h] = screen.size_in_pixels;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("screenshot"),
        size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: gpu.config.format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    compose(
        gpu,
        device,
        queue,
        &texture.create_view(&Default::default()),
        frame,
        overlay,
        panel_px,
        paint_jobs,
        screen,
    );
    let bgra = gpu.config.format == wgpu::TextureFormat::Bgra8Unorm;
    let bytes = read_rgba8(gpu.renderer.context(), &texture)?;
    let rgb: Vec<u8> =
        bytes.chunks_exact(4).flat_map(|p| if bgra { [p[2], p[1], p[0]] } else { [p[0], p[1], p[2]] }).collect();
    let image =
        image::RgbImage::from_raw(w, h, rgb).ok_or_else(|| Error::Gpu("screenshot has the wrong size".into()))?;
    crate::output::save_rgb8(path, &image)
}

fn read_rgba8(ctx: &Context, texture: &wgpu::Texture) -> Result<Vec<u8>> {
    let (w, h) = (texture.width(), texture.height());
    let row = (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("screenshot readback"),
        size: row as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    ctx.queue.submit([encoder.finish()]);
    let view = crate::gpu::readback::map_read(ctx, &buffer)?;
    let mut out = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h as usize {
        out.extend_from_slice(&view[y * row as usize..y * row as usize + (w * 4) as usize]);
    }
    Ok(out)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        match self.create(event_loop) {
            Ok(gpu) => {
                gpu.window.request_redraw();
                self.gpu = Some(gpu);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gpu) = self.gpu.as_mut() else { return };
        let response = gpu.egui_state.on_window_event(&gpu.window, &event);
        if response.repaint {
            gpu.window.request_redraw();
        }
        let egui_has_pointer = gpu.egui_ctx.egui_wants_pointer_input() || gpu.egui_ctx.is_pointer_over_egui();
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gpu.config.width = size.width;
                gpu.config.height = size.height;
                if size.width > 0 && size.height > 0 {
                    gpu.surface.configure(&gpu.renderer.context().device, &gpu.config);
                }
                gpu.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::DroppedFile(path) => match Scene::load(&path) {
                Ok(scene) => {
                    gpu.window.set_title(&format!("shade — {}", scene.name));
                    self.model.open(scene);
                }
                Err(e) => self.model.error = Some(e.to_string()),
            },
            WindowEvent::ModifiersChanged(m) => self.drag.shift = m.state().shift_key(),
            WindowEvent::KeyboardInput { event, .. }
                if !response.consumed
                    && event.state == ElementState::Pressed
                    && event.logical_key == winit::keyboard::Key::Character("r".into()) =>
            {
                self.model.scene.camera = self.model.home;
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let down = state == ElementState::Pressed && !egui_has_pointer;
                match button {
                    MouseButton::Left => self.drag.left = down,
                    MouseButton::Right => self.drag.right = down,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let Some(last) = self.drag.last {
                    let (dx, dy) = (p.0 - last.0, p.1 - last.1);
                    let camera = &mut self.model.scene.camera;
                    if self.drag.right || (self.drag.left && self.drag.shift) {
                        orbit::pan(camera, dx, dy);
                    } else if self.drag.left {
                        orbit::orbit(camera, dx, dy);
                    }
                }
                self.drag.last = Some(p);
            }
            WindowEvent::MouseWheel { delta, .. } if !egui_has_pointer => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y as f64,
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                orbit::zoom(&mut self.model.scene.camera, steps);
            }
            _ => {}
        }
    }
}
