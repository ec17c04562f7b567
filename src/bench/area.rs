//! `shade bench area`: what a rect light costs and what its LTC evaluation buys.
//!
//! The example (`assets/scenes/area/rect_light.toml`, a floor and a ball under a 2 × 1 rect
//! light) drawn, in interleaved rounds (GPU timestamps), with:
//! - ambient light alone (the frame's cost without the light: raster, ambient, output);
//! - one point light at the rect's centre (intensity `L · A`, the far-field equivalent): the
//!   light an area light replaces;
//! - the rect light (Lambert's polygon formula and the LTC specular);
//! - a sphere light of the same power (radius `√(A/π)`), and the shadow rows: the point light
//!   with a 512² cube (PCF r = 1), the sphere and the rect light with soft shadows (a 512² cube);
//!   a disc light of the rect's power in its place, without and with soft shadows;
//! - the rect sampled by `n = k²` spot lights on a stratified grid (exponent 1, cutoff 90°:
//!   each `L · A / n · cos θ′ / d²`) — what an engine without area lights draws, converging to
//!   the exact integral as `n` grows (a Monte Carlo evaluation with the same `n` samples at
//!   every pixel);
//! - the rect by Monte Carlo on the GPU, `n = k²` samples at every shaded point (a `k × k` grid
//!   over the rect jittered per point, `PlanOptions::area_samples`): what the LTC tables buy,
//!   error and time side by side.
//!
//! A light's cost per shaded pixel is its frame's time less the ambient frame's, measured with
//! [`COPIES`] copies of it (and per light); the rect's is given as a multiple of the point
//! light's (#28's goal ≤ 4), diffuse-only materials beside. Each image's error is against a
//! converged one: the CPU rasteriser with a 64 × 64 grid (the 32 × 32 grid's distance from it
//! printed beside, the reference's own convergence).

use crate::compare::compare;
use crate::error::{Error, Result};
use crate::gpu::{Recording, Renderer};
use crate::lighting::f64::RectLight;
use crate::output::Frame;
use crate::plan::PlanOptions;
use crate::prepare::Prepared;
use crate::scene::{Light, Scene, Shadow};
use glam::DVec3;
use std::fmt::Write;

/// The example scene.
const EXAMPLE: &str = include_str!("../../assets/scenes/area/rect_light.toml");

/// One drawn variant.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Row {
    /// What lights the frame.
    pub method: String,
    /// Lights evaluated per shaded point.
    pub lights: usize,
    /// Median GPU ms per frame.
    pub gpu_ms: f64,
    /// `(ms − ambient ms)`: the light's cost, and that over the point light's.
    pub light_ms: f64,
    /// `light_ms` per light evaluated over one point light's (diffuse-only rows: over one
    /// diffuse-only point light's).
    pub x_point: f64,
    /// Mean 8-bit steps from the converged image (NaN for the cost rows, which hold copies).
    pub mean_steps: f64,
    /// 99th percentile of the steps.
    pub p99_steps: u32,
}

/// What `shade bench area` measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// Image size.
    pub size: (u32, u32),
    /// The frame without the light.
    pub ambient_ms: f64,
    /// Every variant.
    pub rows: Vec<Row>,
    /// Mean steps between the 32 × 32 and the 64 × 64 grids on the CPU (the reference's own
    /// convergence).
    pub reference_mean_steps: f64,
}

/// The example at `size` with MSAA 1.
fn example(size: (u32, u32)) -> Result<Scene> {
    let mut scene = Scene::from_toml_str(EXAMPLE, "<area example>", "area")?;
    (scene.output.width, scene.output.height, scene.output.msaa) = (size.0, size.1, 1);
    Ok(scene)
}

/// `scene` with its rect light replaced by `lights` (nothing: ambient alone).
fn with_lights(scene: &Scene, lights: Vec<Light>) -> Scene {
    let mut s = scene.clone();
    s.lights.retain(|l| !matches!(l, Light::Rect { .. }));
    s.lights.extend(lights);
    s
}

/// A rect light's area `A` (world units²).
fn area_of(r: &RectLight) -> f64 {
    4.0 * r.half_width.length() * r.half_height.length()
}

/// The rect as `k × k` spot lights at its cells' centres, each `L · A / k²` with cutoff 90°
/// and exponent 1 (`cos θ′`).
pub fn spot_grid(r: &RectLight, k: u32) -> Vec<Light> {
    let (c, w, h) = (r.centre, r.half_width, r.half_height);
    let n = w.cross(h).normalize();
    let power = r.radiance * (area_of(r) / f64::from(k * k));
    let intensity = power.max_element();
    let color = if intensity > 0.0 { power / intensity } else { DVec3::ZERO };
    let at = |i: u32| (f64::from(i) + 0.5) / f64::from(k) * 2.0 - 1.0;
    (0..k * k)
        .map(|i| Light::Spot {
            position: c + w * at(i % k) + h * at(i / k),
            direction: n,
            cutoff_deg: 90.0,
            exponent: 1.0,
            color,
            intensity,
            range: None,
            inner_cutoff_deg: None,
            radius: 0.0,
            shadow: Default::default(),
        })
        .collect()
}

/// The radius of a sphere or a disc light of the rect's power (`L π r² = L A`).
fn sphere_radius(r: &RectLight) -> f64 {
    (area_of(r) / std::f64::consts::PI).sqrt()
}

/// The shadow rows' lights, from the point light at the rect's centre: it with a 512² cube
/// (PCF r = 1), a sphere light of the rect's power and radius [`sphere_radius`] there, and the
/// sphere with soft shadows (a 512² cube).
fn shadow_lights(point: &Light, r: &RectLight) -> (Light, Light, Light) {
    let cube = Shadow { enabled: true, resolution: 512, softness: 1 };
    let shadowed = match point.clone() {
        Light::Point { position, color, intensity, range, .. } => {
            Light::Point { position, color, intensity, range, shadow: cube }
        }
        other => other,
    };
    let (position, radiance) = (r.centre, r.radiance.max_element());
    let color = r.radiance / radiance;
    let sphere = |shadow| Light::Sphere { position, radius: sphere_radius(r), color, intensity: radiance, shadow };
    let soft = Shadow { softness: crate::lighting::constants::SOFT_SHADOW_REACH, ..cube };
    (shadowed, sphere(Shadow { enabled: false, ..soft }), sphere(soft))
}

/// Copies of the light in the cost rows: the light's share of a frame then stands well above the
/// machine's noise (on lavapipe one point light is a tenth of a millisecond of a 4 ms frame).
pub const COPIES: usize = 8;

/// Measures every variant (`quick`: 320 × 200, grids to 8 × 8).
pub fn run(renderer: &mut Renderer, quick: bool, reps: usize) -> Result<Report> {
    let size = if quick { (320, 200) } else { (640, 400) };
    let scene = example(size)?;
    let no_rect = || Error::Conflict("the area example has no rect light");
    let rect = scene.lights.iter().find(|l| matches!(l, Light::Rect { .. })).cloned().ok_or_else(no_rect)?;
    let r = scene.light_set().rects.first().copied().ok_or_else(no_rect)?;
    let power = r.radiance * area_of(&r);
    let point = Light::Point {
        position: r.centre,
        color: power / power.max_element(),
        intensity: power.max_element(),
        range: None,
        shadow: Default::default(),
    };
    let mut matte = scene.clone();
    for m in &mut matte.materials {
        m.material.specular = DVec3::ZERO;
    }
    let copies = |l: &Light| vec![l.clone(); COPIES];
    let grids: &[u32] = if quick { &[1, 2, 4, 8] } else { &[1, 2, 4, 8, 16] };
    let (shadowed, sphere, soft) = shadow_lights(&point, &r);
    let soft_rect = match rect.clone() {
        Light::Rect { position, direction, tangent, width, height, color, intensity, shadow } => {
            let shadow = Shadow { enabled: true, resolution: 512, ..shadow };
            Light::Rect { position, direction, tangent, width, height, color, intensity, shadow }
        }
        other => other,
    };
    // A disc of the rect's power and its place: the same radiance over the same area.
    let disc = |shadow: Shadow| match rect.clone() {
        Light::Rect { position, direction, color, intensity, .. } => {
            Light::Disc { position, direction, radius: sphere_radius(&r), color, intensity, shadow }
        }
        other => other,
    };
    let (soft_disc, disc) =
        (disc(Shadow { enabled: true, resolution: 512, ..Shadow::default() }), disc(Shadow::default()));
    // (what lights it, lights evaluated, scene, the row whose per-light cost it is a multiple of)
    let cost =
        |name: String, light: &Light, base: &Scene, of: usize| (name, COPIES, with_lights(base, copies(light)), of);
    let mut variants: Vec<(String, usize, Scene, usize)> = vec![
        ("ambient alone".into(), 0, with_lights(&scene, vec![]), 1),
        cost(format!("{COPIES} point lights"), &point, &scene, 1),
        cost(format!("{COPIES} rect lights (polygon formula + LTC)"), &rect, &scene, 1),
        cost(format!("{COPIES} point lights, diffuse only"), &point, &matte, 3),
        cost(format!("{COPIES} rect lights, diffuse only (polygon formula)"), &rect, &matte, 3),
        cost(format!("{COPIES} point lights, shadowed (PCF r = 1, 512²)"), &shadowed, &scene, 1),
        cost(format!("{COPIES} sphere lights (r = {:.2}, same power)", sphere_radius(&r)), &sphere, &scene, 1),
        cost(format!("{COPIES} sphere lights, soft shadows (512²)"), &soft, &scene, 1),
        cost(format!("{COPIES} rect lights, soft shadows (512²)"), &soft_rect, &scene, 1),
        cost(format!("{COPIES} disc lights (r = {:.2}, same power)", sphere_radius(&r)), &disc, &scene, 1),
        cost(format!("{COPIES} disc lights, soft shadows (512²)"), &soft_disc, &scene, 1),
        ("point light (L·A at the centre)".into(), 1, with_lights(&scene, vec![point]), 1),
        ("rect light".into(), 1, scene.clone(), 1),
    ];
    for &k in grids {
        variants.push((format!("{k}x{k} spot lights"), (k * k) as usize, with_lights(&scene, spot_grid(&r, k)), 1));
    }
    // The rect by Monte Carlo on the GPU, k × k jittered samples a shaded point.
    let mut options = vec![PlanOptions::default(); variants.len()];
    for k in [1u32, 2, 4, 8, 16] {
        variants.push((format!("rect, Monte Carlo, {} samples a pixel", k * k), 1, scene.clone(), 1));
        options.push(PlanOptions { area_samples: k * k, ..PlanOptions::default() });
    }
    let prepared: Vec<Prepared> = variants
        .iter()
        .zip(&options)
        .map(|((_, _, s, _), o)| super::prepare(renderer, s, *o))
        .collect::<Result<_>>()?;
    let recording = Recording::default();
    let jobs: Vec<(&Prepared, Recording)> = prepared.iter().map(|p| (p, recording)).collect();
    let ms = super::interleaved_medians(renderer, &jobs, reps)?;
    let frames: Vec<Frame> =
        prepared.iter().map(|p| renderer.draw(p, &recording).map(|r| r.frame)).collect::<Result<_>>()?;
    let cpu =
        |k: u32| crate::reference::rasterize(&with_lights(&scene, spot_grid(&r, k)), crate::reference::Precision::F64);
    let reference = cpu(64)?;
    let reference_mean_steps = compare(&cpu(32)?, &reference, None, 1).mean_steps;
    let ambient_ms = ms[0];
    // Each light's cost over one point light's (the 8 point lights' share, per light), with
    // the diffuse-only rows over the diffuse-only point lights.
    let point_ms = |of: usize| (ms[of] - ambient_ms) / COPIES as f64;
    let rows = variants
        .iter()
        .zip(&ms)
        .zip(&frames)
        .skip(1)
        .map(|(((method, lights, _, of), &gpu_ms), frame)| {
            // The cost rows' images hold 8 copies: no error against the one light's reference.
            let stats = (*lights != COPIES).then(|| compare(frame, &reference, None, 1));
            let light_ms = gpu_ms - ambient_ms;
            Row {
                method: method.clone(),
                lights: *lights,
                gpu_ms,
                light_ms,
                x_point: light_ms / *lights.max(&1) as f64 / point_ms(*of),
                mean_steps: stats.as_ref().map_or(f64::NAN, |s| s.mean_steps),
                p99_steps: stats.map_or(0, |s| s.p99_steps),
            }
        })
        .collect();
    Ok(Report { size, ambient_ms, rows, reference_mean_steps })
}

/// The report as a table.
pub fn report(r: &Report) -> String {
    let mut s = format!(
        "rect light over the example ({}x{}, MSAA 1; GPU ms, medians of interleaved rounds); ambient alone {:.3} ms\n\
         | lights | evaluated | ms | lights' ms | per light, x one point light | mean steps off converged | p99 |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
        r.size.0, r.size.1, r.ambient_ms
    );
    for row in &r.rows {
        let error = if row.mean_steps.is_nan() {
            "| - | - |".to_string()
        } else {
            format!("| {:.3} | {} |", row.mean_steps, row.p99_steps)
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.2} {error}",
            row.method, row.lights, row.gpu_ms, row.light_ms, row.x_point
        );
    }
    let _ = writeln!(
        s,
        "goal (#28): a rect light <= 4x a point light per shaded pixel; converged: the CPU rasteriser with 64x64 spot lights \
         (32x32 is {:.3} steps from it on average)",
        r.reference_mean_steps
    );
    s
}
