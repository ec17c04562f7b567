//! The accuracy study's plot as small multiples: one column per reference scene and one
//! for shadows; the top row is RMSE (linear light) against GPU time, the bottom row the
//! 99th-percentile error in 8-bit steps (for shadows: the share of pixels more than 8
//! steps off). Colour is the shading frequency, the marker the MSAA level (● 1, ▲ 4), a
//! hollow marker f16 reflectance; the black line is each panel's Pareto front of (time,
//! RMSE), its points labelled with their configuration.

use super::accuracy::Row;
use super::shadows::ShadowRow;
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draws the study into `path` (PNG, 1800 × 1000).
pub fn study(path: &Path, rows: &[Row], front: &[usize], shadows: &[ShadowRow]) -> Result<()> {
    let fail = |e: String| Error::Image { path: path.to_owned(), message: e };
    if let Ok(font) = crate::viewer::load_font() {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()));
    }
    let root = BitMapBackend::new(path, (1800, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let (title, body) = root.split_vertically(40);
    let caption = "error against GPU time per configuration (log-log); colour: shading, ● MSAA 1, ▲ MSAA 4, \
                   hollow: f16; black line: Pareto front of (time, RMSE), labelled";
    title
        .draw_text(caption, &("sans-serif", 20).into_font().color(&BLACK), (12, 10))
        .map_err(|e| fail(e.to_string()))?;
    let panels = body.split_evenly((2, 4));
    let mut scenes: Vec<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for (col, scene) in scenes.iter().take(3).enumerate() {
        let rows_here: Vec<(usize, &Row)> = rows.iter().enumerate().filter(|(_, r)| r.scene == *scene).collect();
        scene_panel(&panels[col], scene, &rows_here, front, Metric::Rmse, col == 0).map_err(fail)?;
        scene_panel(&panels[4 + col], scene, &rows_here, front, Metric::P99, false).map_err(fail)?;
    }
    shadow_panel(&panels[3], shadows, Metric::Rmse).map_err(fail)?;
    shadow_panel(&panels[7], shadows, Metric::P99).map_err(fail)?;
    root.present().map_err(|e| fail(e.to_string()))
}

/// What a panel's vertical axis shows.
#[derive(Clone, Copy, PartialEq)]
enum Metric {
    /// RMSE in linear light.
    Rmse,
    /// p99 in 8-bit steps (shadows: % of pixels more than 8 steps off).
    P99,
}

fn colour(shading: &str) -> RGBColor {
    match shading {
        "flat" => RGBColor(220, 60, 40),
        "gouraud" => RGBColor(40, 120, 220),
        "raycast" => RGBColor(150, 50, 200),
        _ => RGBColor(30, 160, 60),
    }
}

/// A configuration's short label: shading, segments, MSAA, precision, and the lobe where it
/// is Blinn-Phong.
fn label(r: &Row) -> String {
    let segments = if r.segments == 0 { String::new() } else { format!(" {}", r.segments) };
    let half = if r.precision == "f16" { " f16" } else { "" };
    let blinn = if r.specular.starts_with("blinn") { " blinn" } else { "" };
    format!("{}{segments} ×{}{half}{blinn}", r.shading, r.msaa)
}

/// The points of a front that get a label: at most [`LABELS`], evenly spread, the last
/// (most accurate) always.
fn thinned<'a, T>(front: &'a [&'a T]) -> impl Iterator<Item = (usize, &'a T)> + 'a {
    let step = front.len().div_ceil(LABELS).max(1);
    let last = front.len().saturating_sub(1);
    front.iter().enumerate().filter(move |(k, _)| k % step == 0 || *k == last).map(|(k, r)| (k, *r))
}

/// Labels per front, at most.
const LABELS: usize = 7;

/// Where the `k`-th label along a front goes: alternately above and below its point, so
/// neighbours on a steep front do not print over each other.
fn label_at(k: usize, (x, y): (f64, f64)) -> (f64, f64) {
    (x * 1.05, if k.is_multiple_of(2) { y * 1.25 } else { y / 1.6 })
}

fn ranges(points: impl Iterator<Item = (f64, f64)> + Clone) -> ((f64, f64), (f64, f64)) {
    let fold = |f: &dyn Fn((f64, f64)) -> f64| {
        points.clone().map(f).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)))
    };
    (fold(&|p| p.0), fold(&|p| p.1))
}

type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// A panel's log-log axes over the data's time and error ranges (padded), with its caption
/// and grid; RMSE labelled in powers of ten, other metrics with `decimals`.
fn axes<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    ((t0, t1), (e0, e1)): ((f64, f64), (f64, f64)),
    y_desc: &str,
    metric: Metric,
    decimals: usize,
) -> std::result::Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(62)
        .build_cartesian_2d((t0 * 0.8..t1 * 1.25).log_scale(), (e0 * 0.6..e1 * 1.6).log_scale())
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_labels(5)
        .y_labels(6)
        .x_desc("GPU ms per frame")
        .y_desc(y_desc)
        .x_label_formatter(&|v| format!("{v:.1}"))
        .y_label_formatter(&|v| if metric == Metric::Rmse { format!("{v:.0e}") } else { format!("{v:.decimals$}") })
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(chart)
}

fn scene_panel(
    area: &Area,
    scene: &str,
    rows: &[(usize, &Row)],
    front: &[usize],
    metric: Metric,
    legend: bool,
) -> std::result::Result<(), String> {
    let y = |r: &Row| match metric {
        Metric::Rmse => r.rmse.max(1e-7),
        Metric::P99 => (r.p99_steps as f64).max(0.5),
    };
    let ((t0, t1), (e0, e1)) = ranges(rows.iter().map(|(_, r)| (r.gpu_ms, y(r))));
    let y_desc = match metric {
        Metric::Rmse => "RMSE (linear light)",
        Metric::P99 => "p99 error (8-bit steps; 0 drawn at ½)",
    };
    let mut chart = axes(area, scene, ((t0, t1), (e0, e1)), y_desc, metric, 1)?;
    for shading in ["flat", "gouraud", "phong", "raycast"] {
        let mine: Vec<&Row> = rows.iter().map(|(_, r)| *r).filter(|r| r.shading == shading).collect();
        if mine.is_empty() {
            continue;
        }
        let c = colour(shading);
        let style = |r: &Row| if r.precision == "f16" { c.stroke_width(1) } else { c.filled() };
        let circles = mine.iter().filter(|r| r.msaa == 1).map(|r| Circle::new((r.gpu_ms, y(r)), 4, style(r)));
        let series = chart.draw_series(circles).map_err(|e| e.to_string())?;
        if legend {
            series.label(shading).legend(move |(x, y)| Circle::new((x, y), 4, c.filled()));
        }
        let triangles = mine.iter().filter(|r| r.msaa == 4).map(|r| TriangleMarker::new((r.gpu_ms, y(r)), 5, style(r)));
        chart.draw_series(triangles).map_err(|e| e.to_string())?;
    }
    let mut on_front: Vec<&Row> = rows.iter().filter(|(i, _)| front.contains(i)).map(|(_, r)| *r).collect();
    on_front.sort_by(|a, b| a.gpu_ms.total_cmp(&b.gpu_ms));
    let line = on_front.iter().map(|r| (r.gpu_ms, y(r)));
    chart.draw_series(LineSeries::new(line, BLACK.stroke_width(2))).map_err(|e| e.to_string())?;
    if metric == Metric::Rmse {
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        let at = |k: usize, r: &Row| label_at(k, (r.gpu_ms, y(r)));
        let labels = thinned(&on_front).map(|(k, r)| Text::new(label(r), at(k, r), font.clone()));
        chart.draw_series(labels).map_err(|e| e.to_string())?;
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Shadows: every scene, map resolution and PCF radius; colour is the scene, the label on
/// each scene's front its resolution and radius.
fn shadow_panel(area: &Area, rows: &[ShadowRow], metric: Metric) -> std::result::Result<(), String> {
    let y = |r: &ShadowRow| match metric {
        Metric::Rmse => r.rmse.max(1e-7),
        Metric::P99 => (100.0 * r.over8).max(1e-3),
    };
    let lit: Vec<&ShadowRow> = rows.iter().filter(|r| r.resolution > 0).collect();
    if lit.is_empty() {
        return Ok(());
    }
    let ((t0, t1), (e0, e1)) = ranges(lit.iter().map(|r| (r.gpu_ms, y(r))));
    let y_desc = match metric {
        Metric::Rmse => "RMSE vs exact shadow rays",
        Metric::P99 => "% of pixels > 8 steps off",
    };
    let mut chart = axes(area, "shadows (map side, PCF radius)", ((t0, t1), (e0, e1)), y_desc, metric, 2)?;
    let mut scenes: Vec<&str> = lit.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    let palette = [RGBColor(200, 90, 20), RGBColor(20, 130, 160), RGBColor(120, 60, 170)];
    for (k, scene) in scenes.iter().enumerate() {
        let c = palette[k % palette.len()];
        let mine: Vec<&ShadowRow> = lit.iter().copied().filter(|r| r.scene == *scene).collect();
        chart
            .draw_series(mine.iter().map(|r| Circle::new((r.gpu_ms, y(r)), 4, c.filled())))
            .map_err(|e| e.to_string())?
            .label(scene.trim_start_matches("shadows_").to_owned())
            .legend(move |(x, y)| Circle::new((x, y), 4, c.filled()));
        let mut front: Vec<&ShadowRow> = mine
            .iter()
            .copied()
            .filter(|r| {
                !mine
                    .iter()
                    .any(|o| o.gpu_ms <= r.gpu_ms && o.rmse <= r.rmse && (o.gpu_ms < r.gpu_ms || o.rmse < r.rmse))
            })
            .collect();
        front.sort_by(|a, b| a.gpu_ms.total_cmp(&b.gpu_ms));
        chart
            .draw_series(LineSeries::new(front.iter().map(|r| (r.gpu_ms, y(r))), c.stroke_width(2)))
            .map_err(|e| e.to_string())?;
        if metric == Metric::Rmse {
            let font = ("sans-serif", 13).into_font().color(&BLACK);
            let labels = thinned(&front).map(|(k, r)| {
                Text::new(format!("{} r{}", r.resolution, r.softness), label_at(k, (r.gpu_ms, y(r))), font.clone())
            });
            chart.draw_series(labels).map_err(|e| e.to_string())?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}
