//! The accuracy study's plot (`shade bench accuracy`): small multiples, one panel per
//! scene and one for shadows in each of two rows (RMSE and steps against time), each
//! holding its own scene's points in the shading colours; drawn from synthetic rows.

use shade::bench::accuracy::{Row, pareto};
use shade::bench::shadows::ShadowRow;

fn row(scene: &str, shading: &str, segments: u32, msaa: u32, gpu_ms: f64, rmse: f64) -> Row {
    Row {
        scene: scene.into(),
        segments,
        shading: shading.into(),
        specular: "phong".into(),
        msaa,
        precision: "f32".into(),
        gpu_ms,
        rmse,
        max_steps: 3,
        p99_steps: (rmse * 400.0) as u32,
        flip: 0.01,
    }
}

#[test]
fn the_study_plot_has_a_panel_per_scene_and_for_shadows() {
    let mut rows = Vec::new();
    for scene in ["a", "b", "c"] {
        for (k, n) in [8u32, 32, 128].iter().enumerate() {
            let t = 1.0 + k as f64 * 2.0;
            rows.push(row(scene, "flat", *n, 1, t, 0.05 / (k + 1) as f64));
            rows.push(row(scene, "phong", *n, 4, t * 1.5, 0.01 / (k + 1) as f64));
        }
    }
    let shadows: Vec<ShadowRow> = [256u32, 1024, 2048]
        .iter()
        .enumerate()
        .map(|(k, &r)| ShadowRow {
            scene: "shadows_spot".into(),
            resolution: r,
            softness: 1,
            gpu_ms: 2.0 + k as f64,
            rmse: 0.02 / (k + 1) as f64,
            over8: 0.01 / (k + 1) as f64,
        })
        .collect();
    let front = pareto(&rows);
    assert!(!front.is_empty());
    let dir = std::env::temp_dir().join(format!("shade_study_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("accuracy.png");
    shade::bench::plot::study(&path, &rows, &front, &shadows).expect("plots");
    let img = image::open(&path).expect("png").to_rgb8();
    assert_eq!(img.dimensions(), (1800, 1000));
    // Each of the 2 × 4 panels holds coloured points: green (phong) in the scene panels,
    // the shadow palette's first colour (orange) in the last column.
    let (pw, ph) = (1800 / 4, (1000 - 40) / 2);
    for (row_k, col) in (0..2).flat_map(|r| (0..4).map(move |c| (r, c))) {
        let coloured = (0..ph)
            .flat_map(|y| (0..pw).map(move |x| (x, y)))
            .map(|(x, y)| img.get_pixel(col * pw + x, 40 + row_k * ph + y))
            .filter(|p| {
                let [r, g, b] = p.0;
                if col < 3 { g > 120 && r < 80 && b < 120 } else { r > 150 && g < 120 && b < 60 }
            })
            .count();
        assert!(coloured > 30, "panel ({row_k}, {col}) has {coloured} coloured pixels");
    }
    std::fs::remove_dir_all(&dir).ok();
}
