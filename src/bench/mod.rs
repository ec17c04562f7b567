//! Benchmarks that print ratios measured side by side in one run (`shade bench`).

pub mod accuracy;
pub mod area;
pub mod budget;
pub mod density;
pub mod lights;
pub mod optimum;
pub mod outside;
pub mod plot;
pub mod scaling;
pub mod shadow_scale;
pub mod shadows;
pub mod truth;

use crate::error::Result;
use crate::gpu::{Recording, Renderer};
use crate::lighting::f64::Material;
use crate::plan::PlanOptions;
use crate::prepare::Prepared;
use crate::scene::{Camera, Light, Object, Scene, Shape, Transform};
use glam::DVec3;
use std::time::Instant;

/// The scenes `shade bench specialize` measures, at `width × height`.
pub fn specialize_scenes(width: u32, height: u32) -> Vec<Scene> {
    let mut scenes = vec![directional_only(), point_only(), all_kinds(), many_lights_with_range(16, 96)];
    for s in &mut scenes {
        s.output.width = width;
        s.output.height = height;
        s.output.msaa = 1;
    }
    scenes
}

fn base(name: &str) -> (Scene, usize) {
    let mut scene = Scene::new(name, Camera::looking_at(DVec3::new(0.0, 3.0, 6.0), DVec3::new(0.0, 0.5, 0.0)));
    let c = DVec3::new(0.6, 0.55, 0.5);
    let m = scene.add_material("m", Material::phong(c, DVec3::ZERO, 32.0));
    scene.objects.push(Object::new(Shape::Plane { size: 8.0 }, m, Transform::default()));
    let sphere = Shape::Sphere { radius: 1.0, segments: 64, rings: 32 };
    scene.objects.push(Object::new(sphere, m, Transform { translate: DVec3::Y, ..Default::default() }));
    (scene, m)
}

/// One directional light, diffuse materials.
pub fn directional_only() -> Scene {
    let (mut scene, _) = base("directional_only");
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow: Default::default(),
        direction: DVec3::new(-1.0, -2.0, -1.0),
        color: DVec3::ONE,
        intensity: 1.0,
    });
    scene
}

/// One point light, diffuse materials.
pub fn point_only() -> Scene {
    let (mut scene, _) = base("point_only");
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::new(1.0, 3.0, 2.0),
        color: DVec3::ONE,
        intensity: 15.0,
        range: None,
    });
    scene
}

/// Every light kind and a specular, emissive material.
pub fn all_kinds() -> Scene {
    let (mut scene, m) = base("all_kinds");
    let mat = &mut scene.materials[m].material;
    mat.specular = DVec3::splat(0.5);
    mat.emissive = DVec3::splat(0.01);
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.05), intensity: 1.0 });
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::new(1.0, 3.0, 2.0),
        color: DVec3::ONE,
        intensity: 15.0,
        range: None,
    });
    scene.lights.push(Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(-1.0, 4.0, 0.0),
        direction: DVec3::new(0.3, -1.0, 0.0),
        cutoff_deg: 30.0,
        exponent: 8.0,
        color: DVec3::ONE,
        intensity: 20.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    });
    scene.lights.push(Light::Directional {
        cascades: Default::default(),
        shadow: Default::default(),
        direction: DVec3::new(-1.0, -2.0, -1.0),
        color: DVec3::ONE,
        intensity: 0.5,
    });
    scene
}

/// `lights` small point lights of range 1 spread over a floor of `tiles × tiles`
/// tiles, seen from above: each tile is reached by only a few lights.
pub fn many_lights_with_range(tiles: u32, lights: u32) -> Scene {
    let mut scene = Scene::new("many_lights_range", Camera::looking_at(DVec3::new(0.0, 9.0, 6.0), DVec3::ZERO));
    let c = DVec3::splat(0.7);
    let m = scene.add_material("floor", Material::phong(c, DVec3::splat(0.3), 16.0));
    let side = 12.0;
    let tile = side / tiles as f64;
    for i in 0..tiles {
        for j in 0..tiles {
            let centre = DVec3::new((i as f64 + 0.5) * tile - side / 2.0, 0.0, (j as f64 + 0.5) * tile - side / 2.0);
            let t = Transform { translate: centre, ..Default::default() };
            scene.objects.push(Object::new(Shape::Plane { size: tile }, m, t));
        }
    }
    // A deterministic spread (golden-angle spiral) of coloured lights just above the floor.
    for k in 0..lights {
        let r = side * 0.48 * ((k as f64 + 0.5) / lights as f64).sqrt();
        let a = k as f64 * 2.399_963;
        let colour = DVec3::new(0.5 + 0.5 * a.sin(), 0.5 + 0.5 * (a + 2.1).sin(), 0.5 + 0.5 * (a + 4.2).sin());
        scene.lights.push(Light::Point {
            shadow: Default::default(),
            position: DVec3::new(r * a.cos(), 0.3, r * a.sin()),
            color: colour,
            intensity: 0.6,
            range: Some(1.0),
        });
    }
    scene
}

/// Median of `reps` draws of `frame`'s GPU time (timestamps) or wall time, in
/// milliseconds, after one warm-up draw (which compiles the pipeline).
pub fn median_ms(renderer: &mut Renderer, frame: &Prepared, recording: Recording, reps: usize) -> Result<(f64, bool)> {
    let recording = Recording { timestamps: true, ..recording };
    renderer.draw(frame, &recording)?;
    let mut times = Vec::with_capacity(reps);
    let mut gpu = false;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let r = renderer.draw(frame, &recording)?;
        gpu = r.gpu_ms.is_some();
        times.push(r.gpu_ms.unwrap_or_else(|| start.elapsed().as_secs_f64() * 1e3));
    }
    times.sort_by(f64::total_cmp);
    Ok((times[times.len() / 2], gpu))
}

/// Medians of `reps` draws of each `(frame, recording)` job, in milliseconds (GPU
/// timestamps where available, else wall time), the jobs interleaved — one draw of each
/// per round, after one warm-up round that compiles the pipelines — so a drift in the
/// machine's speed falls on every job alike and their ratios stay fair.
pub fn interleaved_medians(renderer: &mut Renderer, jobs: &[(&Prepared, Recording)], reps: usize) -> Result<Vec<f64>> {
    let jobs: Vec<(&Prepared, Recording)> =
        jobs.iter().map(|(f, r)| (*f, Recording { timestamps: true, ..*r })).collect();
    for (frame, recording) in &jobs {
        renderer.draw(frame, recording)?;
    }
    let mut times = vec![Vec::with_capacity(reps); jobs.len()];
    for _ in 0..reps.max(1) {
        for ((frame, recording), t) in jobs.iter().zip(&mut times) {
            let start = Instant::now();
            let r = renderer.draw(frame, recording)?;
            t.push(r.gpu_ms.unwrap_or_else(|| start.elapsed().as_secs_f64() * 1e3));
        }
    }
    Ok(times
        .into_iter()
        .map(|mut t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        })
        .collect())
}

/// `scene` prepared once with `plan`: the median of `reps` draws ([`median_ms`]) and the
/// frame it draws.
pub fn measure(
    renderer: &mut Renderer,
    scene: &Scene,
    plan: PlanOptions,
    recording: Recording,
    reps: usize,
) -> Result<(f64, crate::output::Frame)> {
    let frame = prepare(renderer, scene, plan)?;
    let (ms, _) = median_ms(renderer, &frame, recording, reps)?;
    Ok((ms, renderer.draw(&frame, &recording)?.frame))
}

/// `scene` prepared on `renderer` with the plan switches `plan`.
pub fn prepare(renderer: &mut Renderer, scene: &Scene, plan: PlanOptions) -> Result<Prepared> {
    renderer.prepare(scene, &plan.into())
}

/// One row of `shade bench specialize`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SpecializeRow {
    /// Scene name.
    pub scene: String,
    /// Median ms with every light array looped to capacity, empty slots included (an upper bound).
    pub everything_ms: f64,
    /// Median ms with the unspecialised shader: counts read at run time, run-time branches,
    /// the same per-object light lists as the specialised frame (the honest baseline).
    pub unspecialised_ms: f64,
    /// Median ms specialised to the scene's features, without culling.
    pub specialised_ms: f64,
    /// Median ms specialised and with per-object light culling; `None` where no light has a
    /// range, so culling drops nothing and the pipeline is the specialised one.
    pub culled_ms: Option<f64>,
    /// Whether the times are GPU timestamps (else wall time).
    pub gpu_timestamps: bool,
}

impl SpecializeRow {
    /// The fastest of the scene's own configurations: specialised, culled where culling applies.
    pub fn best_ms(&self) -> f64 {
        self.culled_ms.unwrap_or(self.specialised_ms)
    }
}

/// Runs the specialisation benchmark: every scene each way, side by side.
pub fn specialize(renderer: &mut Renderer, width: u32, height: u32, reps: usize) -> Result<Vec<SpecializeRow>> {
    let mut rows = Vec::new();
    for scene in specialize_scenes(width, height) {
        let everything = PlanOptions { everything: true, cull_lights: false, ..Default::default() };
        let unspecialised = PlanOptions { unspecialised: true, ..Default::default() };
        let specialised = PlanOptions { cull_lights: false, ..Default::default() };
        let mut time = |plan| -> Result<(f64, bool, Prepared)> {
            let frame = prepare(renderer, &scene, plan)?;
            let (ms, gpu) = median_ms(renderer, &frame, Recording::default(), reps)?;
            Ok((ms, gpu, frame))
        };
        let (everything_ms, gpu, _) = time(everything)?;
        let (unspecialised_ms, _, _) = time(unspecialised)?;
        let (specialised_ms, _, frame) = time(specialised)?;
        let ranged = frame.plan().lights.has_ranged_points();
        let culled_ms = if ranged { Some(time(PlanOptions::default())?.0) } else { None };
        rows.push(SpecializeRow {
            scene: scene.name.clone(),
            everything_ms,
            unspecialised_ms,
            specialised_ms,
            culled_ms,
            gpu_timestamps: gpu,
        });
    }
    Ok(rows)
}

/// The table and the `speedup <scene>: <ratio>x` lines: specialisation against the
/// unspecialised shader with the same light lists (the baseline), culling against none
/// (scenes with ranged lights only), and against the capacity loop (labelled as such).
pub fn specialize_report(rows: &[SpecializeRow]) -> String {
    let mut out = String::new();
    let clock = if rows.first().is_some_and(|r| r.gpu_timestamps) { "GPU timestamps" } else { "wall time" };
    out += &format!("median ms per frame ({clock})\n");
    out += &format!(
        "{:<20} {:>14} {:>14} {:>12} {:>12}\n",
        "scene", "capacity loop", "unspecialised", "specialised", "+ culling"
    );
    for r in rows {
        let culled = r.culled_ms.map_or("(same)".to_string(), |c| format!("{c:.3}"));
        out += &format!(
            "{:<20} {:>14.3} {:>14.3} {:>12.3} {:>12}\n",
            r.scene, r.everything_ms, r.unspecialised_ms, r.specialised_ms, culled
        );
    }
    // The baseline culls as the best configuration does: the ratio is specialisation's alone.
    for r in rows {
        out += &format!("speedup {}: {:.2}x\n", r.scene, r.unspecialised_ms / r.best_ms());
    }
    for r in rows.iter().filter(|r| r.culled_ms.is_some()) {
        out += &format!("culling speedup {}: {:.2}x\n", r.scene, r.specialised_ms / r.best_ms());
    }
    for r in rows {
        out += &format!("capacity-loop speedup {}: {:.2}x\n", r.scene, r.everything_ms / r.best_ms());
    }
    out
}
