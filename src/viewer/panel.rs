//! The side panel: every edit goes through [`Model::apply`], i.e. through
//! [`crate::scene::edit::set`], the same path `shade view --set` takes.

use crate::lighting::constants::{MAX_CASCADES, MAX_SHADOW_SOFTNESS};
use crate::scene::edit::set;
use crate::scene::{Camera, Light, Scene, Shading, Shadow, SpecularModel};
use glam::DVec3;

/// What the viewer shows and edits.
pub struct Model {
    /// The scene as edited (all lights, on or off).
    pub scene: Scene,
    /// Per light: drawn or not.
    pub enabled: Vec<bool>,
    /// The camera to return to with `R`.
    pub home: Camera,
    /// The last error, shown in the panel.
    pub error: Option<crate::Error>,
    /// The last status message (saved files).
    pub status: Option<String>,
    /// CPU time of the last frame in milliseconds, and the frame rate.
    pub frame_ms: f64,
    /// Frames per second over the last second.
    pub fps: f64,
    /// GPU time of the scene pass (timestamp queries), where the adapter has them.
    pub gpu_ms: Option<f64>,
    /// Shadow maps the last frame drew, and the frame's shadow views (`None` without shadows).
    pub shadow_maps: Option<(u64, usize)>,
    /// Set by the panel: save a screenshot after this frame.
    pub screenshot_requested: bool,
    /// Set by the panel: save the scene as TOML.
    pub save_requested: bool,
    /// Draw each vertex normal as a short line over the scene.
    pub show_normals: bool,
    /// The light whose controls are shown when the scene has too many to list.
    pub selected_light: usize,
    /// The error view: the frame against the analytic ray-caster.
    pub error_view: super::error_view::ErrorView,
    /// The error view's line for the panel (set by the frame loop, which knows the size).
    pub error_status: String,
    /// The error budget's plan for the last frame, a line each (empty: no budget).
    pub plan: Vec<String>,
    /// One line on the drawn lights: how many of each kind, and the arrays they are in.
    pub lights_line: String,
}

/// Past this many lights the panel shows one light's controls at a time.
const LISTED_LIGHTS: usize = 12;

/// How many point lights the panel's "+ 64 point lights" button adds.
pub const SCATTER_BATCH: usize = 64;

fn vec3_text(v: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

impl Model {
    /// A model showing `scene`.
    pub fn new(scene: Scene) -> Self {
        let enabled = vec![true; scene.lights.len()];
        let home = scene.camera;
        Self {
            scene,
            enabled,
            home,
            error: None,
            status: None,
            frame_ms: 0.0,
            fps: 0.0,
            gpu_ms: None,
            shadow_maps: None,
            screenshot_requested: false,
            save_requested: false,
            show_normals: false,
            selected_light: 0,
            error_view: Default::default(),
            error_status: String::new(),
            plan: Vec::new(),
            lights_line: String::new(),
        }
    }

    /// Adds `lights` to the scene if it stays valid (within the light capacities), else
    /// leaves it unchanged and shows why.
    pub fn add_lights(&mut self, lights: Vec<Light>) {
        let mut next = self.scene.clone();
        let added = lights.len();
        next.lights.extend(lights);
        match next.validate() {
            Ok(()) => {
                self.scene = next;
                self.enabled.extend(std::iter::repeat_n(true, added));
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Sets one field by path (as `--set` does); an invalid value leaves the scene
    /// unchanged and shows the error.
    pub fn apply(&mut self, path: &str, value: &str) {
        let mut next = self.scene.clone();
        match set(&mut next, path, value) {
            Ok(()) => {
                self.scene = next;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// The scene to draw: the edited scene with switched-off lights left out.
    pub fn drawn_scene(&self) -> Scene {
        let mut s = self.scene.clone();
        s.lights = s.lights.into_iter().zip(&self.enabled).filter(|(_, on)| **on).map(|(l, _)| l).collect();
        s
    }

    /// Replaces the scene (a dropped file).
    pub fn open(&mut self, scene: Scene) {
        *self = Self { fps: self.fps, frame_ms: self.frame_ms, gpu_ms: self.gpu_ms, ..Self::new(scene) };
    }
}

fn colour(ui: &mut egui::Ui, label: &str, value: DVec3) -> Option<DVec3> {
    let mut rgb = value.as_vec3().to_array();
    let changed = ui.horizontal(|ui| {
        ui.label(label);
        ui.color_edit_button_rgb(&mut rgb).changed()
    });
    changed.inner.then(|| glam::Vec3::from(rgb).as_dvec3())
}

fn slider(ui: &mut egui::Ui, label: &str, value: f64, range: std::ops::RangeInclusive<f64>, log: bool) -> Option<f64> {
    let mut v = value;
    let r = ui.add(egui::Slider::new(&mut v, range).text(label).logarithmic(log));
    r.changed().then_some(v)
}

fn xyz(ui: &mut egui::Ui, label: &str, value: DVec3, speed: f64) -> Option<DVec3> {
    let mut v = value;
    let changed = ui.horizontal(|ui| {
        ui.label(label);
        let a = ui.add(egui::DragValue::new(&mut v.x).speed(speed)).changed();
        let b = ui.add(egui::DragValue::new(&mut v.y).speed(speed)).changed();
        let c = ui.add(egui::DragValue::new(&mut v.z).speed(speed)).changed();
        a || b || c
    });
    changed.inner.then_some(v)
}

/// Draws the panel; edits are applied to `model` immediately.
pub fn show(ui: &mut egui::Ui, model: &mut Model) {
    ui.heading(format!("shade — {}", model.scene.name));
    let gpu = model.gpu_ms.map(|g| format!(", scene {g:.1} ms GPU")).unwrap_or_default();
    ui.label(format!("frame {:.1} ms CPU{gpu}, {:.1} fps", model.frame_ms, model.fps));
    if let Some((drawn, views)) = model.shadow_maps {
        ui.label(format!("shadow maps drawn this frame: {drawn} of {views}"));
    }
    ui.checkbox(&mut model.error_view.on, "error view (against the analytic ray-caster)");
    if model.error_view.on {
        ui.label(&model.error_status);
    }
    if let Some(e) = &model.error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 90), e.to_string());
    }
    if let Some(s) = &model.status {
        ui.label(s);
    }
    ui.horizontal(|ui| {
        model.screenshot_requested |= ui.button("Save screenshot").clicked();
        model.save_requested |= ui.button("Save scene").clicked();
    });
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        render_settings(ui, model);
        materials(ui, model);
        lights(ui, model);
    });
}

fn render_settings(ui: &mut egui::Ui, model: &mut Model) {
    egui::CollapsingHeader::new("Rendering").default_open(true).show(ui, |ui| {
        let shading = model.scene.objects.first().map_or(Shading::Phong, |o| o.shading);
        ui.horizontal(|ui| {
            for (s, name) in [(Shading::Flat, "flat"), (Shading::Gouraud, "gouraud"), (Shading::Phong, "phong")] {
                if ui.radio(shading == s, name).clicked() {
                    for i in 0..model.scene.objects.len() {
                        model.apply(&format!("objects[{i}].shading"), &format!("\"{name}\""));
                    }
                }
            }
        });
        ui.horizontal(|ui| {
            let blinn = model.scene.specular_model == SpecularModel::BlinnPhong;
            if ui.radio(!blinn, "Phong v·r").clicked() {
                model.apply("specular_model", "\"phong\"");
            }
            if ui.radio(blinn, "Blinn-Phong n·h").clicked() {
                model.apply("specular_model", "\"blinn-phong\"");
            }
        });
        tessellation(ui, model);
        ui.checkbox(&mut model.show_normals, "normals overlay");
        ui.horizontal(|ui| {
            ui.label("MSAA");
            for n in [1, 4] {
                if ui.radio(model.scene.output.msaa == n, format!("{n}×")).clicked() {
                    model.apply("output.msaa", &n.to_string());
                }
            }
        });
        error_budget(ui, model);
        display_settings(ui, model);
    });
}

/// Rendering to an error budget (`output.max_error`): on or off, `E`, and the plan — what the
/// planner chose in place of the shading, segments and MSAA above.
fn error_budget(ui: &mut egui::Ui, model: &mut Model) {
    let e = model.scene.output.max_error;
    let mut on = e > 0.0;
    if ui.checkbox(&mut on, "error budget (steps from the ray-caster, p99)").changed() {
        model.apply("output.max_error", if on { "1.0" } else { "0.0" });
    }
    if e <= 0.0 {
        return;
    }
    if let Some(v) = slider(ui, "max error (8-bit steps)", e, 0.1..=8.0, true) {
        model.apply("output.max_error", &format!("{v:?}"));
    }
    ui.label("planned (in place of the shading, segments and MSAA above):");
    for line in &model.plan {
        ui.label(egui::RichText::new(line).small());
    }
}

/// One segments slider for every sphere and torus (rings follow at half): tessellation
/// against time, with the error view on.
fn tessellation(ui: &mut egui::Ui, model: &mut Model) {
    use crate::scene::Shape;
    let curved: Vec<(usize, u32)> = (model.scene.objects.iter().enumerate())
        .filter_map(|(i, o)| match o.shape {
            Shape::Sphere { segments, .. } | Shape::Torus { segments, .. } => Some((i, segments)),
            _ => None,
        })
        .collect();
    let Some(&(_, first)) = curved.first() else { return };
    if let Some(v) = slider(ui, "segments (spheres, tori)", first as f64, 3.0..=512.0, true) {
        for (i, _) in curved {
            model.apply(&format!("objects[{i}].segments"), &(v.round() as u32).to_string());
        }
    }
}

/// Exposure (EV) and the tone map: how the frame is shown, not how it is lit.
fn display_settings(ui: &mut egui::Ui, model: &mut Model) {
    use crate::output::{ToneMap, display::MAX_EXPOSURE_EV};
    let ev = model.scene.output.exposure;
    if let Some(v) = slider(ui, "exposure (EV)", ev, -10.0_f64.max(-MAX_EXPOSURE_EV)..=10.0, false) {
        model.apply("output.exposure", &format!("{v:?}"));
    }
    let current = model.scene.output.tone_map;
    egui::ComboBox::from_label("tone map").selected_text(current.name()).show_ui(ui, |ui| {
        for t in ToneMap::ALL {
            if ui.selectable_label(t == current, t.name()).clicked() {
                model.apply("output.tone_map", t.name());
            }
        }
    });
}

fn materials(ui: &mut egui::Ui, model: &mut Model) {
    egui::CollapsingHeader::new("Materials").default_open(true).show(ui, |ui| {
        for i in 0..model.scene.materials.len() {
            let name = model.scene.materials[i].name.clone();
            let m = model.scene.materials[i].material;
            let (opacity, blends) = (model.scene.materials[i].opacity, model.scene.materials[i].blends());
            egui::CollapsingHeader::new(&name).default_open(i == 0).show(ui, |ui| {
                let path = |f: &str| format!("materials.{name}.{f}");
                if let Some(v) = slider(ui, "shininess", m.shininess, 0.0..=10_000.0, true) {
                    model.apply(&path("shininess"), &format!("{v:?}"));
                }
                // Opacity matters to blended materials (masked ones compare it with their cutoff).
                if !matches!(model.scene.materials[i].alpha, crate::scene::AlphaMode::Opaque)
                    && let Some(v) =
                        slider(ui, if blends { "opacity" } else { "opacity (mask)" }, opacity, 0.0..=1.0, false)
                {
                    model.apply(&path("opacity"), &format!("{v:?}"));
                }
                for (field, value) in
                    [("diffuse", m.diffuse), ("specular", m.specular), ("ambient", m.ambient), ("emissive", m.emissive)]
                {
                    if let Some(c) = colour(ui, field, value) {
                        model.apply(&path(field), &vec3_text(c));
                    }
                }
            });
        }
    });
}

fn lights(ui: &mut egui::Ui, model: &mut Model) {
    egui::CollapsingHeader::new("Lights").default_open(true).show(ui, |ui| {
        let mut remove = None;
        ui.label(&model.lights_line);
        let count = model.scene.lights.len();
        // Many lights: one at a time, picked by number (a list of thousands is no use).
        let shown = if count > LISTED_LIGHTS {
            model.selected_light = model.selected_light.min(count - 1);
            ui.add(egui::DragValue::new(&mut model.selected_light).range(0..=count - 1).prefix("edit light "));
            model.selected_light..model.selected_light + 1
        } else {
            0..count
        };
        for i in shown {
            let light = model.scene.lights[i].clone();
            let kind = match light {
                Light::Ambient { .. } => "ambient",
                Light::Point { .. } => "point",
                Light::Spot { .. } => "spot",
                Light::Directional { .. } => "directional",
                Light::Rect { .. } => "rect",
                Light::Disc { .. } => "disc",
                Light::Sphere { .. } => "point (sphere)",
            };
            egui::CollapsingHeader::new(format!("{i}: {kind}")).id_salt(("light", i)).default_open(true).show(
                ui,
                |ui| {
                    ui.horizontal(|ui| {
                        ui.checkbox(&mut model.enabled[i], "on");
                        if ui.button("remove").clicked() {
                            remove = Some(i);
                        }
                    });
                    light_controls(ui, model, i, &light);
                },
            );
        }
        if let Some(i) = remove {
            model.scene.lights.remove(i);
            model.enabled.remove(i);
        }
        add_light_buttons(ui, model);
        if ui.button(format!("+ {SCATTER_BATCH} point lights (range 2)")).clicked() {
            let lights = scattered_lights(model.scene.camera.target, model.scene.lights.len(), SCATTER_BATCH);
            model.add_lights(lights);
        }
    });
}

/// One button per light kind, adding a light of it near the camera's target.
fn add_light_buttons(ui: &mut egui::Ui, model: &mut Model) {
    ui.horizontal(|ui| {
        let target = model.scene.camera.target;
        let add = [
            (
                "+ point",
                Light::Point {
                    shadow: Default::default(),
                    position: target + DVec3::new(1.0, 2.0, 1.0),
                    color: DVec3::ONE,
                    intensity: 5.0,
                    range: None,
                },
            ),
            (
                "+ spot",
                Light::Spot {
                    shadow: Default::default(),
                    position: target + DVec3::Y * 3.0,
                    direction: DVec3::NEG_Y,
                    cutoff_deg: 30.0,
                    exponent: 8.0,
                    color: DVec3::ONE,
                    intensity: 10.0,
                    range: None,
                    inner_cutoff_deg: None,
                    radius: 0.0,
                },
            ),
            (
                "+ directional",
                Light::Directional {
                    cascades: Default::default(),
                    shadow: Default::default(),
                    direction: DVec3::new(-1.0, -1.0, -1.0),
                    color: DVec3::ONE,
                    intensity: 1.0,
                },
            ),
        ];
        for (label, light) in add {
            if ui.button(label).clicked() {
                model.add_lights(vec![light]);
            }
        }
    });
}

/// `count` small ranged point lights around `target`, continuing a golden-angle spiral
/// from its `first` light (so each batch lands beside the last): 1.2 above the target,
/// range 2, colours around the hue circle. The "+ 64 point lights" button and
/// `shade view --add-lights` add these.
pub fn scattered_lights(target: DVec3, first: usize, count: usize) -> Vec<Light> {
    (first..first + count)
        .map(|k| {
            let a = k as f64 * 2.399_963;
            let r = 0.6 + 0.3 * (k as f64).sqrt();
            let hue = |shift: f64| 0.5 + 0.5 * (a + shift).cos();
            Light::Point {
                shadow: Default::default(),
                position: target + DVec3::new(r * a.cos(), 1.2, r * a.sin()),
                color: DVec3::new(hue(0.0), hue(2.094), hue(4.189)),
                intensity: 0.6,
                range: Some(2.0),
            }
        })
        .collect()
}

fn light_controls(ui: &mut egui::Ui, model: &mut Model, i: usize, light: &Light) {
    let path = |f: &str| format!("lights[{i}].{f}");
    let (color, intensity) = match light {
        Light::Ambient { color, intensity }
        | Light::Point { color, intensity, .. }
        | Light::Spot { color, intensity, .. }
        | Light::Directional { color, intensity, .. }
        | Light::Rect { color, intensity, .. }
        | Light::Disc { color, intensity, .. }
        | Light::Sphere { color, intensity, .. } => (*color, *intensity),
    };
    if let Some(v) = slider(ui, "intensity", intensity, 0.0..=1000.0, true) {
        model.apply(&path("intensity"), &format!("{v:?}"));
    }
    if let Some(c) = colour(ui, "colour", color) {
        model.apply(&path("color"), &vec3_text(c));
    }
    if let Light::Point { position, .. }
    | Light::Spot { position, .. }
    | Light::Rect { position, .. }
    | Light::Disc { position, .. }
    | Light::Sphere { position, .. } = light
        && let Some(p) = xyz(ui, "position", *position, 0.05)
    {
        model.apply(&path("position"), &vec3_text(p));
    }
    if let Light::Spot { direction, .. }
    | Light::Directional { direction, .. }
    | Light::Rect { direction, .. }
    | Light::Disc { direction, .. } = light
        && let Some(d) = xyz(ui, "direction", *direction, 0.02)
    {
        model.apply(&path("direction"), &vec3_text(d));
    }
    if let Light::Spot { exponent, cutoff_deg, inner_cutoff_deg, .. } = light {
        if let Some(v) = slider(ui, "spot exponent", *exponent, 0.0..=1000.0, true) {
            model.apply(&path("exponent"), &format!("{v:?}"));
        }
        if let Some(v) = slider(ui, "cutoff °", *cutoff_deg, 0.5..=90.0, false) {
            // The inner angle may not pass the cutoff: it follows it down.
            if inner_cutoff_deg.is_some_and(|i| i > v) {
                model.apply(&path("inner_cutoff"), &format!("{v:?}"));
            }
            model.apply(&path("cutoff"), &format!("{v:?}"));
        }
        let inner = inner_cutoff_deg.unwrap_or(*cutoff_deg);
        if let Some(v) = slider(ui, "soft edge from °", inner, 0.0..=*cutoff_deg, false) {
            model.apply(&path("inner_cutoff"), &format!("{v:?}"));
        }
    }
    size_controls(ui, model, &path, light);
    if let Some(shadow) = light.shadow() {
        // An area light's penumbra is its size's: no PCF softness.
        shadow_controls(ui, model, &path, shadow, !light.is_area());
    }
    if let Light::Directional { shadow, cascades, .. } = light {
        let mut count = cascades.count;
        let r = ui.add_enabled(shadow.enabled, egui::Slider::new(&mut count, 1..=MAX_CASCADES).text("shadow cascades"));
        if r.changed() {
            model.apply(&path("cascades"), &count.to_string());
        }
    }
}

/// A light's size: a point or spot light's radius (0 the point itself; more a sphere light), a
/// disc's radius, a rect's width and height (its radiance stays, so a larger light delivers more).
fn size_controls(ui: &mut egui::Ui, model: &mut Model, path: &dyn Fn(&str) -> String, light: &Light) {
    // A point or spot light's size: 0 is the point itself; more makes it a sphere light.
    if let Light::Point { .. } | Light::Sphere { .. } | Light::Spot { .. } = light {
        let radius = match light {
            Light::Sphere { radius, .. } | Light::Spot { radius, .. } => *radius,
            _ => 0.0,
        };
        if let Some(v) = slider(ui, "radius", radius, 0.0..=10.0, true) {
            model.apply(&path("radius"), &format!("{v:?}"));
        }
    }
    if let Light::Disc { radius, .. } = light
        && let Some(v) = slider(ui, "radius", *radius, 0.01..=10.0, true)
    {
        model.apply(&path("radius"), &format!("{v:?}"));
    }
    if let Light::Rect { width, height, .. } = light {
        // The light's size: its radiance stays, so a larger light delivers more.
        for (field, value) in [("width", *width), ("height", *height)] {
            if let Some(v) = slider(ui, field, value, 0.01..=20.0, true) {
                model.apply(&path(field), &format!("{v:?}"));
            }
        }
    }
}

/// The shadow toggle, the PCF softness slider (where `pcf`) and the map resolution of one light.
fn shadow_controls(ui: &mut egui::Ui, model: &mut Model, path: &dyn Fn(&str) -> String, shadow: &Shadow, pcf: bool) {
    let mut on = shadow.enabled;
    if ui.checkbox(&mut on, "shadows").changed() {
        model.apply(&path("shadows"), &on.to_string());
    }
    if !on {
        return;
    }
    let mut softness = shadow.softness;
    if pcf
        && ui
            .add(egui::Slider::new(&mut softness, 0..=MAX_SHADOW_SOFTNESS).text("shadow softness (PCF texels)"))
            .changed()
    {
        model.apply(&path("shadow_softness"), &softness.to_string());
    }
    let mut resolution = shadow.resolution;
    egui::ComboBox::from_label("shadow map").selected_text(format!("{resolution}²")).show_ui(ui, |ui| {
        for side in [256, 512, 1024, 2048, 4096, 8192] {
            ui.selectable_value(&mut resolution, side, format!("{side}²"));
        }
    });
    if resolution != shadow.resolution {
        model.apply(&path("shadow_resolution"), &resolution.to_string());
    }
}
