//! `shade bench accuracy`: what each accuracy choice buys and what it costs, on
//! this machine. Every combination of tessellation, shading frequency (flat, Gouraud,
//! per-pixel Phong, and ray-cast spheres), specular model, MSAA and precision (f16
//! reflectance where the adapter has shader-f16) is rendered on the GPU (median GPU time over repetitions) and
//! compared with the analytic f64 ray-caster; the CPU reference's time is measured
//! on the same scenes. Output: CSV, a Markdown table and a plot of error against
//! time with the Pareto front marked.

use crate::compare::{compare, flip_mean};
use crate::error::{Error, Result};
use crate::gpu::{Recording, Renderer};
use crate::lighting::f64::Material;
use crate::plan::PlanOptions;
use crate::reference::{Precision, rasterize, raycast};
use crate::scene::{Camera, Light, Object, Scene, Shading, Shape, SpecularModel, Transform};
use glam::DVec3;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// One measured configuration.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// Reference scene.
    pub scene: String,
    /// Segments of the sphere/torus (rings = segments / 2).
    pub segments: u32,
    /// Shading frequency.
    pub shading: String,
    /// Specular model.
    pub specular: String,
    /// Samples per pixel.
    pub msaa: u32,
    /// Precision of the reflectance: `f32`, or `f16` where the adapter has shader-f16.
    pub precision: String,
    /// Median GPU milliseconds per frame.
    pub gpu_ms: f64,
    /// RMSE in linear light against the ray-caster.
    pub rmse: f64,
    /// Largest error in 8-bit steps.
    pub max_steps: u32,
    /// 99th-percentile error in 8-bit steps.
    pub p99_steps: u32,
    /// Mean FLIP error.
    pub flip: f64,
}

/// The reference scenes at tessellation `segments`.
pub fn scenes(segments: u32, width: u32, height: u32) -> Vec<Scene> {
    let rings = (segments / 2).max(2);
    let sphere = Shape::Sphere { radius: 1.0, segments, rings };
    let torus = Shape::Torus { major: 1.0, minor: 0.4, segments, rings };
    let glossy = Material {
        ambient: DVec3::new(0.7, 0.2, 0.15),
        diffuse: DVec3::new(0.7, 0.2, 0.15),
        specular: DVec3::splat(0.9),
        shininess: 200.0,
        emissive: DVec3::ZERO,
    };
    let matte = Material { specular: DVec3::splat(0.2), shininess: 16.0, ..glossy };
    let point = Light::Point {
        shadow: Default::default(),
        position: DVec3::new(2.0, 2.5, 3.0),
        color: DVec3::ONE,
        intensity: 15.0,
        range: None,
    };
    let mut a = Scene::new("tight_highlight", Camera::looking_at(DVec3::new(0.0, 0.4, 3.4), DVec3::ZERO));
    let m = a.add_material("glossy", glossy);
    a.lights = vec![Light::Ambient { color: DVec3::splat(0.03), intensity: 1.0 }, point.clone()];
    a.objects.push(Object::new(sphere.clone(), m, Transform::default()));

    let mut b = Scene::new("spot_on_plane", Camera::looking_at(DVec3::new(0.0, 3.0, 4.0), DVec3::new(0.0, 0.3, 0.0)));
    let m = b.add_material("matte", matte);
    b.lights = vec![Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(0.5, 3.5, 0.5),
        direction: DVec3::new(-0.2, -1.0, -0.1),
        cutoff_deg: 28.0,
        exponent: 10.0,
        color: DVec3::ONE,
        intensity: 25.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    }];
    b.objects.push(Object::new(Shape::Plane { size: 6.0 }, m, Transform::default()));
    b.objects.push(Object::new(
        sphere,
        m,
        Transform { translate: DVec3::Y * 0.6, scale: DVec3::splat(0.6), ..Default::default() },
    ));

    let mut c = Scene::new("torus_all_lights", Camera::looking_at(DVec3::new(0.0, 2.0, 3.5), DVec3::ZERO));
    let m = c.add_material("glossy", Material { shininess: 60.0, ..glossy });
    c.lights = vec![
        Light::Ambient { color: DVec3::splat(0.04), intensity: 1.0 },
        point,
        Light::Spot {
            shadow: Default::default(),
            position: DVec3::new(-2.0, 3.0, 1.0),
            direction: DVec3::new(2.0, -3.0, -1.0),
            cutoff_deg: 25.0,
            exponent: 6.0,
            color: DVec3::new(0.5, 0.7, 1.0),
            intensity: 20.0,
            range: None,
            inner_cutoff_deg: None,
            radius: 0.0,
        },
        Light::Directional {
            cascades: Default::default(),
            shadow: Default::default(),
            direction: DVec3::new(1.0, -1.0, -0.5),
            color: DVec3::splat(0.4),
            intensity: 1.0,
        },
    ];
    c.objects.push(Object::new(torus, m, Transform { rotate_deg: DVec3::new(55.0, 0.0, 0.0), ..Default::default() }));
    for s in [&mut a, &mut b, &mut c] {
        s.output.width = width;
        s.output.height = height;
    }
    vec![a, b, c]
}

/// Settings of one run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Fewer tessellations and a smaller image (under a minute).
    pub quick: bool,
    /// Timed repetitions per configuration.
    pub reps: usize,
}

fn name<T: std::fmt::Debug>(v: T) -> String {
    format!("{v:?}").to_lowercase()
}

/// Measures every combination; returns the rows and a CPU-vs-GPU timing summary.
pub fn run(renderer: &mut Renderer, settings: Settings) -> Result<(Vec<Row>, String)> {
    let (w, h) = if settings.quick { (256, 192) } else { (640, 480) };
    let segments: &[u32] = if settings.quick { &[8, 32, 128] } else { &[8, 16, 32, 64, 128, 256, 512] };
    let mut rows = Vec::new();
    let mut cpu = String::new();
    let half = renderer.context().device.features().contains(wgpu::Features::SHADER_F16);
    for (k, base) in scenes(8, w, h).iter().enumerate() {
        for msaa in [1, 4] {
            let mut truth_scene = scenes(8, w, h).swap_remove(k);
            truth_scene.output.msaa = msaa;
            let truth = raycast(&truth_scene);
            for &n in segments {
                for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Raycast] {
                    let has_sphere = base.objects.iter().any(|o| matches!(o.shape, Shape::Sphere { .. }));
                    // A ray-cast sphere has no tessellation: measured once, at the first.
                    if shading == Shading::Raycast && (n != segments[0] || !has_sphere) {
                        continue;
                    }
                    for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
                        let mut scene = scenes(n, w, h).swap_remove(k);
                        scene.output.msaa = msaa;
                        scene.specular_model = model;
                        // The ground truth is Phong; Blinn-Phong is measured against its own truth.
                        let truth_b;
                        let reference = if model == SpecularModel::BlinnPhong {
                            truth_scene.specular_model = model;
                            truth_b = raycast(&truth_scene);
                            truth_scene.specular_model = SpecularModel::Phong;
                            &truth_b
                        } else {
                            &truth
                        };
                        for o in &mut scene.objects {
                            let sphere = matches!(o.shape, Shape::Sphere { .. });
                            // Ray-casting applies to the spheres; the rest stay per-pixel Phong.
                            o.shading = if shading == Shading::Raycast && !sphere { Shading::Phong } else { shading };
                        }
                        // f16 where the adapter has it, for the per-pixel paths.
                        let precisions: &[bool] = if half && matches!(shading, Shading::Phong | Shading::Raycast) {
                            &[false, true]
                        } else {
                            &[false]
                        };
                        for &half in precisions {
                            let plan = PlanOptions { half, ..Default::default() };
                            let (gpu_ms, frame) =
                                super::measure(renderer, &scene, plan, Recording::default(), settings.reps)?;
                            let stats = compare(&frame, reference, None, 2);
                            rows.push(Row {
                                scene: base.name.clone(),
                                segments: if shading == Shading::Raycast { 0 } else { n },
                                shading: name(shading),
                                specular: name(model),
                                msaa,
                                precision: if half { "f16" } else { "f32" }.into(),
                                gpu_ms,
                                rmse: stats.rmse_linear,
                                max_steps: stats.max_steps,
                                p99_steps: stats.p99_steps,
                                flip: flip_mean(&frame, reference),
                            });
                        }
                    }
                }
            }
        }
        let mut scene = scenes(128, w, h).swap_remove(k);
        scene.output.msaa = 1;
        let t = Instant::now();
        rasterize(&scene, Precision::F64)?;
        let raster_ms = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        raycast(&scene);
        let ray_ms = t.elapsed().as_secs_f64() * 1e3;
        let (gpu_ms, _) =
            super::measure(renderer, &scene, PlanOptions::default(), Recording::default(), settings.reps)?;
        let _ = writeln!(
            cpu,
            "| {} | {gpu_ms:.2} | {raster_ms:.1} | {ray_ms:.1} | {:.0}× |",
            base.name,
            raster_ms / gpu_ms.max(1e-9)
        );
    }
    Ok((rows, cpu))
}

/// Indices of the rows on the Pareto front of (time, error), per scene.
pub fn pareto(rows: &[Row]) -> Vec<usize> {
    (0..rows.len())
        .filter(|&i| {
            !rows.iter().any(|r| {
                r.scene == rows[i].scene
                    && r.gpu_ms <= rows[i].gpu_ms
                    && r.rmse <= rows[i].rmse
                    && (r.gpu_ms < rows[i].gpu_ms || r.rmse < rows[i].rmse)
            })
        })
        .collect()
}

/// One row's cells: full precision for the CSV (`precise`), rounded for the table.
fn cells(r: &Row, precise: bool, pareto: &str) -> Vec<String> {
    let (ms, rmse, flip) = if precise {
        (format!("{:.4}", r.gpu_ms), format!("{:.6e}", r.rmse), format!("{:.5}", r.flip))
    } else {
        (format!("{:.2}", r.gpu_ms), format!("{:.2e}", r.rmse), format!("{:.4}", r.flip))
    };
    vec![
        r.scene.clone(),
        r.segments.to_string(),
        r.shading.clone(),
        r.specular.clone(),
        r.msaa.to_string(),
        r.precision.clone(),
        ms,
        rmse,
        r.max_steps.to_string(),
        r.p99_steps.to_string(),
        flip,
        pareto.to_owned(),
    ]
}

/// Writes `accuracy.csv`, `accuracy.md` and `shadows.csv` into `dir` (the plot is
/// [`super::plot::study`]'s).
pub fn write(dir: &Path, rows: &[Row], cpu: &str, shadows: &[super::shadows::ShadowRow], adapter: &str) -> Result<()> {
    let io = |source| Error::Io { path: dir.to_owned(), source };
    std::fs::create_dir_all(dir).map_err(io)?;
    let front = pareto(rows);
    let mut csv =
        String::from("scene,segments,shading,specular,msaa,precision,gpu_ms,rmse,max_steps,p99_steps,flip,pareto\n");
    let mut md = format!(
        "Adapter: {adapter}. Error against the analytic f64 ray-caster; time = median GPU time per frame.\n\n\
         | scene | segments | shading | specular | MSAA | precision | GPU ms | RMSE | max steps | p99 steps | FLIP | Pareto |\n\
         |---|---:|---|---|---:|---|---:|---:|---:|---:|---:|---|\n"
    );
    for (i, r) in rows.iter().enumerate() {
        let p = front.contains(&i);
        let _ = writeln!(csv, "{}", cells(r, true, if p { "true" } else { "false" }).join(","));
        let _ = writeln!(md, "| {} |", cells(r, false, if p { "★" } else { "" }).join(" | "));
    }
    md += "\nCPU reference against the GPU (128 segments, per-pixel Phong, MSAA 1):\n\n| scene | GPU ms | CPU rasteriser ms | ray-caster ms | rasteriser / GPU |\n|---|---:|---:|---:|---:|\n";
    md += cpu;
    let (shadow_md, shadow_csv) = super::shadows::tables(shadows);
    md += &shadow_md;
    let write_text = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text).map_err(|source| Error::Io { path: dir.join(name), source })
    };
    write_text("accuracy.csv", &csv)?;
    write_text("accuracy.md", &md)?;
    write_text("shadows.csv", &shadow_csv)
}
