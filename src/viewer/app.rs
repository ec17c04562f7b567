//! The winit application: the frame loop — update (the panel's edits) → prepare (only when
//! the scene or the view changed) → render → compose — and the window's input.

use super::harness::{Harness, Next};
use super::panel::{self, Model};
use super::present::{light_outlines, normal_segments};
use super::window::{Composed, Gpu, Shown, Ui};
use super::{ViewerOptions, orbit};
use crate::error::{Error, Result};
use crate::gpu::Recording;
use crate::prepare::{Prepared, Request};
use crate::scene::Scene;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::WindowId;

/// Mouse state for orbit, pan and zoom.
#[derive(Default)]
struct Drag {
    left: bool,
    right: bool,
    shift: bool,
    last: Option<(f64, f64)>,
}

/// The frame on screen and the scene it was prepared from (`None`: preparing it failed,
/// and the error is shown).
struct Current {
    from: Scene,
    frame: Option<Prepared>,
}

/// The viewer application.
pub struct App {
    options: ViewerOptions,
    model: Model,
    gpu: Option<Gpu>,
    result: Result<()>,
    drag: Drag,
    fps_window: (Instant, u32),
    harness: Harness,
    current: Option<Current>,
}

impl App {
    /// Loads the scene and applies `--set` edits (through the panel's code path): a bad edit
    /// is the scene error it is, its field and file named.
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
                return Err(e);
            }
        }
        let harness = Harness::new(&options);
        let (gpu, result, drag, current) = (None, Ok(()), Drag::default(), None);
        Ok(Self { options, model, gpu, result, drag, fps_window: (Instant::now(), 0), harness, current })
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

    /// One frame: update → prepare → render → compose, then the harness's next step.
    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let Self { gpu, model, harness, current, options, .. } = self;
        let Some(gpu) = gpu.as_mut() else { return };
        // A minimised window (0 × 0) draws nothing.
        if gpu.config.width == 0 || gpu.config.height == 0 {
            return;
        }
        let start = Instant::now();
        let ui = gpu.layout(|ui| panel::show(ui, model));
        let viewport = (gpu.config.width - ui.panel_px, gpu.config.height);
        let request = Request { cost: options.cost, ..Default::default() };
        let frame = prepare(current, model, gpu, viewport, &request, harness);
        let shown = render(gpu, model, frame, harness);
        // The overlay: the normals where asked for, and the area lights' outlines always.
        let overlay = frame.and_then(|f| {
            let scene = f.scene();
            let mut segments = light_outlines(f);
            if model.show_normals {
                segments.extend(normal_segments(f));
            }
            (!segments.is_empty()).then(|| (scene.camera.view_projection(viewport.0, viewport.1).as_mat4(), segments))
        });
        let composed = Composed { frame: shown.as_ref(), overlay: overlay.as_ref(), ui: &ui };
        if let Err(e) = screenshot(gpu, model, harness, &composed) {
            return self.fail(event_loop, e);
        }
        if !gpu.show(&composed) {
            gpu.window.request_redraw();
            return;
        }
        self.after_frame(event_loop, &ui, start);
    }

    /// After a frame is shown: the panel's save request, the frame time and rate, and the
    /// harness's next step (another frame, or the summary and exit).
    fn after_frame(&mut self, event_loop: &ActiveEventLoop, ui: &Ui, start: Instant) {
        if std::mem::take(&mut self.model.save_requested) {
            save_scene(&mut self.model);
        }
        self.model.frame_ms = start.elapsed().as_secs_f64() * 1e3;
        self.fps_window.1 += 1;
        let elapsed = self.fps_window.0.elapsed().as_secs_f64();
        if elapsed >= 1.0 {
            self.model.fps = self.fps_window.1 as f64 / elapsed;
            self.fps_window = (Instant::now(), 0);
        }
        let Some(gpu) = self.gpu.as_ref() else { return };
        let frame_ms = self.model.frame_ms;
        match self.harness.after_frame(&mut self.model, &gpu.window, frame_ms) {
            Next::Continue => gpu.window.request_redraw(),
            Next::Exit => {
                let [width, height] = ui.screen.size_in_pixels;
                let viewport = (ui.panel_px, width - ui.panel_px, height);
                self.harness.summary(&self.model, viewport).iter().for_each(|line| println!("{line}"));
                event_loop.exit();
            }
        }
    }
}

/// The frame for a viewport of `size`: prepared again only when the drawn scene — the
/// model's, switched-off lights left out, at the viewport's size — differs from the one on
/// screen (a slider, the camera, a resize); each new plan's report goes to the panel and the
/// log (`-v`). `None` without a viewport, or where preparing failed (the error is shown).
fn prepare<'a>(
    current: &'a mut Option<Current>,
    model: &mut Model,
    gpu: &mut Gpu,
    (width, height): (u32, u32),
    request: &Request,
    harness: &mut Harness,
) -> Option<&'a Prepared> {
    if width == 0 {
        return None;
    }
    let mut scene = model.drawn_scene();
    scene.output.width = width;
    scene.output.height = height;
    if current.as_ref().is_none_or(|c| c.from != scene) {
        harness.prepared += 1;
        let frame = match gpu.renderer.prepare(&scene, request) {
            Ok(frame) => Some(frame),
            Err(e) => {
                model.error = Some(e);
                None
            }
        };
        if let Some(frame) = &frame {
            model.plan = frame.budget().map_or_else(Vec::new, |b| b.report());
            model.plan.iter().for_each(|line| log::info!("{line}"));
            model.lights_line = lights_line(frame);
        }
        *current = Some(Current { from: scene, frame });
    }
    current.as_ref().and_then(|c| c.frame.as_ref())
}

/// One line on the drawn lights: how many of each kind, and the arrays they are in.
fn lights_line(frame: &Prepared) -> String {
    let (lights, plan) = (&frame.plan().lights, frame.plan());
    let (p, s, d) = (lights.points.len(), lights.spots.len(), lights.directionals.len());
    let arrays = if plan.features.storage_lights { "storage arrays" } else { "uniform arrays" };
    let area = |n: usize, kind: &str| if n == 0 { String::new() } else { format!(", {n} {kind}") };
    let rects = area(lights.rects.len(), "rect") + &area(lights.discs.len(), "disc");
    format!("{} lights: {p} point, {s} spot, {d} directional{rects} ({arrays})", frame.scene().lights.len())
}

/// The prepared frame drawn into a texture (its GPU time to the panel), or the error view's
/// map in its place where the view is on and the map is current.
fn render(gpu: &mut Gpu, model: &mut Model, frame: Option<&Prepared>, harness: &Harness) -> Option<Shown> {
    let frame = frame?;
    let shown = match gpu.renderer.draw_texture(frame, &Recording::timed()) {
        Ok((texture, gpu_ms)) => {
            model.gpu_ms = gpu_ms;
            let views = frame.plan().shadows.views.len();
            model.shadow_maps = frame.plan().features.shadows().then(|| (gpu.renderer.shadow_maps_drawn(), views));
            Some(Shown { texture, display: frame.scene().output.display() })
        }
        Err(e) => {
            model.error = Some(e);
            None
        }
    };
    error_map(model, gpu, frame, harness).or(shown)
}

/// The error view's map of `frame`, where the view is on and the map is current; updates
/// the view (starting the ray-caster once the scene settles; automated runs start it at
/// once and wait for it before the last frame).
fn error_map(model: &mut Model, gpu: &mut Gpu, frame: &Prepared, harness: &Harness) -> Option<Shown> {
    let (scene, renderer) = (frame.scene(), &mut gpu.renderer);
    let view = &mut model.error_view;
    view.update(scene, harness.automated(), || renderer.draw(frame, &Recording::default()).map(|r| r.frame));
    if harness.last() && view.on {
        view.wait();
    }
    model.error_status = view.status(scene);
    let ctx = gpu.renderer.context();
    let map = view.map_for(scene)?;
    Some(Shown { texture: super::present::upload(&ctx.device, &ctx.queue, map), display: Default::default() })
}

/// Saves a screenshot where one is due (the panel's button, or `--screenshot` on the last
/// frame); a failure on the last frame is the run's error, else it is shown.
fn screenshot(gpu: &mut Gpu, model: &mut Model, harness: &Harness, composed: &Composed<'_>) -> Result<()> {
    let Some(path) = harness.screenshot(std::mem::take(&mut model.screenshot_requested), &model.scene.name) else {
        return Ok(());
    };
    match gpu.screenshot(composed, &path) {
        Ok(()) => model.status = Some(format!("saved {}", path.display())),
        Err(e) if harness.last() => return Err(e),
        Err(e) => model.error = Some(e),
    }
    Ok(())
}

/// The panel's "save scene": the edited scene as `<name>-edited.toml`.
fn save_scene(model: &mut Model) {
    let path = std::path::PathBuf::from(format!("{}-edited.toml", model.scene.name));
    let saved = crate::scene::edit::to_toml(&model.scene)
        .and_then(|text| std::fs::write(&path, text).map_err(|source| Error::Io { path: path.clone(), source }));
    match saved {
        Ok(()) => model.status = Some(format!("saved {}", path.display())),
        Err(e) => model.error = Some(e),
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        let title = format!("shade — {}", self.model.scene.name);
        match Gpu::create(event_loop, &title, self.options.size, self.harness.automated()) {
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
            WindowEvent::Resized(size) => gpu.resize(size),
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::DroppedFile(path) => match Scene::load(&path) {
                Ok(scene) => {
                    gpu.window.set_title(&format!("shade — {}", scene.name));
                    self.model.open(scene);
                }
                Err(e) => self.model.error = Some(e),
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
