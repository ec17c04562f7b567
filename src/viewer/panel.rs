//! The side panel: every edit goes through [`Model::apply`], i.e. through
//! [`crate::scene::edit::set`], the same path `shade view --set` takes.

use crate::lighting::constants::MAX_SHADOW_SOFTNESS;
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
    pub error: Option<String>,
    /// The last status message (saved files).
    pub status: Option<String>,
    /// CPU time of the last frame in milliseconds, and the frame rate.
    pub frame_ms: f64,
    /// Frames per second over the last second.
    pub fps: f64,
    /// GPU time of the scene pass (timestamp queries), where the adapter has them.
    pub gpu_ms: Option<f64>,
    /// Set by the panel: save a screenshot after this frame.
    pub screenshot_requested: bool,
    /// Set by the panel: save the scene as TOML.
    pub save_requested: bool,
    /// Draw each vertex normal as a short line over the scene.
    pub show_normals: bool,
}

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
            screenshot_requested: false,
            save_requested: false,
            show_normals: false,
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
            Err(e) => self.error = Some(e.to_string()),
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
    if let Some(e) = &model.error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 90), e);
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
        ui.checkbox(&mut model.show_normals, "normals overlay");
        ui.horizontal(|ui| {
            ui.label("MSAA");
            for n in [1, 4] {
                if ui.radio(model.scene.output.msaa == n, format!("{n}×")).clicked() {
                    model.apply("output.msaa", &n.to_string());
                }
            }
        });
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
        for i in 0..model.scene.lights.len() {
            let light = model.scene.lights[i].clone();
            let kind = match light {
                Light::Ambient { .. } => "ambient",
                Light::Point { .. } => "point",
                Light::Spot { .. } => "spot",
                Light::Directional { .. } => "directional",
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
                    },
                ),
                (
                    "+ directional",
                    Light::Directional {
                        shadow: Default::default(),
                        direction: DVec3::new(-1.0, -1.0, -1.0),
                        color: DVec3::ONE,
                        intensity: 1.0,
                    },
                ),
            ];
            for (label, light) in add {
                if ui.button(label).clicked() {
                    model.scene.lights.push(light);
                    model.enabled.push(true);
                }
            }
        });
    });
}

fn light_controls(ui: &mut egui::Ui, model: &mut Model, i: usize, light: &Light) {
    let path = |f: &str| format!("lights[{i}].{f}");
    let (color, intensity) = match light {
        Light::Ambient { color, intensity }
        | Light::Point { color, intensity, .. }
        | Light::Spot { color, intensity, .. }
        | Light::Directional { color, intensity, .. } => (*color, *intensity),
    };
    if let Some(v) = slider(ui, "intensity", intensity, 0.0..=1000.0, true) {
        model.apply(&path("intensity"), &format!("{v:?}"));
    }
    if let Some(c) = colour(ui, "colour", color) {
        model.apply(&path("color"), &vec3_text(c));
    }
    if let Light::Point { position, .. } | Light::Spot { position, .. } = light
        && let Some(p) = xyz(ui, "position", *position, 0.05)
    {
        model.apply(&path("position"), &vec3_text(p));
    }
    if let Light::Spot { direction, .. } | Light::Directional { direction, .. } = light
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
    if let Some(shadow) = light.shadow() {
        shadow_controls(ui, model, &path, shadow);
    }
}

/// The shadow toggle, the PCF softness slider and the map resolution of one light.
fn shadow_controls(ui: &mut egui::Ui, model: &mut Model, path: &dyn Fn(&str) -> String, shadow: &Shadow) {
    let mut on = shadow.enabled;
    if ui.checkbox(&mut on, "shadows").changed() {
        model.apply(&path("shadows"), &on.to_string());
    }
    if !on {
        return;
    }
    let mut softness = shadow.softness;
    let r = ui.add(egui::Slider::new(&mut softness, 0..=MAX_SHADOW_SOFTNESS).text("shadow softness (PCF texels)"));
    if r.changed() {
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
