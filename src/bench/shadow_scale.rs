//! `shade bench shadows`: shadows at scale, timed in interleaved rounds (GPU timestamps).
//!
//! - **The yard** ([`shadow_yard`]: 32 shadowed point and 64 shadowed spot lights, 256 views
//!   in the atlas) over an 8-frame turntable: without shadows, with shadows and maps kept
//!   while lights and casters are static (what a turntable or the viewer does), and with every
//!   map drawn every frame (what every light moving each frame costs); the cost per shadow
//!   view is the difference over the views drawn. The limit beside it: the maps the kept run
//!   really had to draw (those whose view changed).
//! - **The long street** ([`street`]: 80 posts along 400 units, 4096² maps, PCF 0): one map
//!   against four cascades, both drawing their maps every frame (a moving camera), with each
//!   one's pixels more than 8 steps off exact shadow rays in the near, middle and far third of
//!   the image's rows (the analytic ray-caster: what the cascades buy).

use crate::compare::compare;
use crate::error::Result;
use crate::gpu::{Recording, Renderer};
use crate::prepare::Prepared;
use crate::scene::Scene;
use crate::scene::generate::{shadow_yard, street};
use glam::DQuat;
use std::fmt::Write;

/// How much to measure.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Timed rounds (medians reported).
    pub reps: usize,
    /// A smaller yard image and fewer rounds.
    pub quick: bool,
}

/// The turntable's frames.
const TURNTABLE: u32 = 8;

/// What `shade bench shadows` measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// The yard's turntable.
    pub yard: Yard,
    /// The long street.
    pub street: Street,
}

/// The yard's 8-frame turntable (medians of the whole turntable's GPU ms).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Yard {
    /// Shadow views a frame has (the atlas's tiles).
    pub views: usize,
    /// The atlas's size in MiB.
    pub atlas_mib: u64,
    /// Without shadows.
    pub off_ms: f64,
    /// With shadows, maps kept while their views are unchanged.
    pub kept_ms: f64,
    /// With shadows, every map drawn every frame.
    pub drawn_ms: f64,
    /// With shadows, the camera still: the first frame's maps kept for all 8 (the lookups' cost).
    pub still_ms: f64,
    /// Maps the kept turntable drew (the first frame's, and those whose view changed).
    pub kept_maps_drawn: u64,
    /// `kept_ms / off_ms` (goal ≤ 2).
    pub kept_ratio: f64,
    /// `(drawn_ms − off_ms)` per view drawn, ms.
    pub ms_per_view: f64,
}

/// The long street: one 4096² map, four cascades of 2048² (the same texels) and of 4096².
#[derive(Clone, Debug, serde::Serialize)]
pub struct Street {
    /// One row per configuration, the one map first.
    pub rows: Vec<StreetRow>,
}

/// One configuration of the long street.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StreetRow {
    /// Cascades.
    pub cascades: u32,
    /// Map side per cascade.
    pub resolution: u32,
    /// Frame, ms (median), maps drawn every frame.
    pub ms: f64,
    /// Over the one map's frame (goal for four cascades of the same texels: ≤ 1.5).
    pub ratio: f64,
    /// Fraction of pixels > 8 steps off exact shadows, near, middle, far third of the rows.
    pub off: [f64; 3],
}

/// Runs both parts.
pub fn run(renderer: &mut Renderer, settings: Settings) -> Result<Report> {
    Ok(Report { yard: yard(renderer, settings)?, street: street_part(renderer, settings)? })
}

/// The turntable's frames of `scene`, prepared: the eye turned about the target's up axis.
fn turntable(renderer: &mut Renderer, scene: &Scene) -> Result<Vec<Prepared>> {
    let cam = scene.camera;
    (0..TURNTABLE)
        .map(|k| {
            let turn =
                DQuat::from_axis_angle(cam.up.normalize(), std::f64::consts::TAU * f64::from(k) / f64::from(TURNTABLE));
            let mut s = scene.clone();
            s.camera.eye = cam.target + turn * (cam.eye - cam.target);
            renderer.prepare(&s, &Default::default())
        })
        .collect()
}

/// GPU ms of each frame drawn in order, and the maps drawn.
fn draw_all(renderer: &mut Renderer, frames: &[Prepared], recording: Recording) -> Result<(f64, u64)> {
    let recording = Recording { timestamps: true, ..recording };
    let (mut ms, mut maps) = (0.0, 0);
    for frame in frames {
        let start = std::time::Instant::now();
        let r = renderer.draw(frame, &recording)?;
        ms += r.gpu_ms.unwrap_or_else(|| start.elapsed().as_secs_f64() * 1e3);
        maps += renderer.shadow_maps_drawn();
    }
    Ok((ms, maps))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn yard(renderer: &mut Renderer, settings: Settings) -> Result<Yard> {
    let mut lit = shadow_yard(32, 64, 2048);
    if settings.quick {
        (lit.output.width, lit.output.height) = (320, 180);
    }
    let mut dark = lit.clone();
    dark.lights.iter_mut().filter_map(|l| l.shadow_mut()).for_each(|s| s.enabled = false);
    let (on, off) = (turntable(renderer, &lit)?, turntable(renderer, &dark)?);
    let (views, atlas_mib) = (on[0].plan().shadows.views.len(), on[0].plan().shadows.atlas.bytes() >> 20);
    let kept = Recording::default();
    let drawn = Recording { reuse_shadows: false, ..Default::default() };
    let still: Vec<Prepared> = std::iter::repeat_n(on[0].clone(), on.len()).collect();
    let (mut t_off, mut t_kept, mut t_drawn, mut t_still, mut kept_maps) = (vec![], vec![], vec![], vec![], 0);
    // One warm-up round compiles the pipelines.
    for round in 0..=settings.reps.max(1) {
        let a = draw_all(renderer, &off, kept)?;
        let b = draw_all(renderer, &on, kept)?;
        let c = draw_all(renderer, &on, drawn)?;
        let d = draw_all(renderer, &still, kept)?;
        if round > 0 {
            for (times, ms) in [(&mut t_off, a.0), (&mut t_kept, b.0), (&mut t_drawn, c.0), (&mut t_still, d.0)] {
                times.push(ms);
            }
            kept_maps = b.1;
        }
    }
    let (off_ms, kept_ms, drawn_ms, still_ms) = (median(t_off), median(t_kept), median(t_drawn), median(t_still));
    let per_view = (drawn_ms - off_ms) / (views as f64 * f64::from(TURNTABLE)).max(1.0);
    Ok(Yard {
        views,
        atlas_mib,
        off_ms,
        kept_ms,
        drawn_ms,
        still_ms,
        kept_maps_drawn: kept_maps,
        kept_ratio: kept_ms / off_ms,
        ms_per_view: per_view,
    })
}

/// Fraction of pixels more than 8 steps off `exact`, in the bottom (near), middle and top
/// (far) third of the image's covered rows.
fn off_by_rows(frame: &crate::Frame, exact: &crate::Frame) -> [f64; 3] {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let mut out = [0.0; 3];
    for (k, part) in out.iter_mut().enumerate() {
        // Thirds of the rows below the horizon (the street's floor covers the lower 53 %).
        let below = h * 47 / 100;
        let rows = (h - below) / 3;
        let top = h - (k + 1) * rows;
        let mask: Vec<bool> = (0..w * h).map(|i| (top..top + rows).contains(&(i / w))).collect();
        let stats = compare(frame, exact, Some(&mask), 8);
        *part = stats.pixels_over_threshold as f64 / stats.pixels.max(1) as f64;
    }
    out
}

fn street_part(renderer: &mut Renderer, settings: Settings) -> Result<Street> {
    let configs = [(1, 4096), (4, 2048), (4, 4096)];
    let exact = crate::reference::raycast(&street(1, 4096));
    let frames: Vec<Prepared> = configs
        .iter()
        .map(|&(n, res)| renderer.prepare(&street(n, res), &Default::default()))
        .collect::<Result<_>>()?;
    let drawn = Recording { reuse_shadows: false, ..Default::default() };
    let jobs: Vec<(&Prepared, Recording)> = frames.iter().map(|f| (f, drawn)).collect();
    let reps = if settings.quick { settings.reps.min(5) } else { settings.reps };
    let times = super::interleaved_medians(renderer, &jobs, reps)?;
    let mut rows = Vec::new();
    for ((frame, &(cascades, resolution)), &ms) in frames.iter().zip(&configs).zip(&times) {
        let image = renderer.draw(frame, &drawn)?.frame;
        let off = off_by_rows(&image, &exact);
        rows.push(StreetRow { cascades, resolution, ms, ratio: ms / times[0], off });
    }
    Ok(Street { rows })
}

/// The report as text.
pub fn report(r: &Report) -> String {
    let y = &r.yard;
    let mut s = format!(
        "shadow yard: 32 shadowed point + 64 shadowed spot lights = {} views in a {} MiB atlas, {TURNTABLE}-frame \
         turntable (GPU ms for all {TURNTABLE} frames, medians of interleaved rounds)\n\
         | shadows | ms | x without |\n|---|---:|---:|\n\
         | off | {:.1} | 1.00 |\n| on, maps kept while static | {:.1} | {:.2} (goal <= 2) |\n\
         | on, every map drawn every frame | {:.1} | {:.2} |\n\
         | on, the camera still (maps drawn once, then the lookups alone) | {:.1} | {:.2} |\n\
         maps drawn: {} in the kept turntable (the limit: those whose view changed), {} when every map is drawn; \
         {:.3} ms per shadow view drawn\n",
        y.views,
        y.atlas_mib,
        y.off_ms,
        y.kept_ms,
        y.kept_ratio,
        y.drawn_ms,
        y.drawn_ms / y.off_ms,
        y.still_ms,
        y.still_ms / y.off_ms,
        y.kept_maps_drawn,
        y.views as u32 * TURNTABLE,
        y.ms_per_view,
    );
    let pct = |v: [f64; 3]| v.map(|f| format!("{:.2} %", f * 100.0)).join(" / ");
    s.push_str(
        "\nlong street (80 posts, 400 units, 640x360, PCF 0, maps drawn every frame: a moving camera):\n\
         | shadow | ms | x one map | pixels > 8 steps off exact shadows, near / middle / far third of the rows |\n\
         |---|---:|---:|---|\n",
    );
    for row in &r.street.rows {
        let what = match row.cascades {
            1 => format!("one {}² map", row.resolution),
            n => format!("{n} cascades of {}²", row.resolution),
        };
        let _ = writeln!(s, "| {what} | {:.2} | {:.2} | {} |", row.ms, row.ratio, pct(row.off));
    }
    s.push_str("goal: 4 cascades of the same texels as the one map (2048² each) <= 1.5x its frame\n");
    s
}
