//! f16 shading (PlanOptions::half): the reflectance in half precision renders the same
//! scenes as f32 within f16's resolution, finite, on adapters with shader-f16.

use shade_test_common as common;

use shade::plan::PlanOptions;

#[test]
fn half_precision_reflectance_stays_close_to_f32_and_finite() {
    let mut renderer = common::renderer();
    if !renderer.context().device.features().contains(wgpu::Features::SHADER_F16) {
        return common::skip::skip("half/half_precision_reflectance_stays_close_to_f32_and_finite", "no shader-f16");
    }
    for name in ["all_lights", "shapes", "shading"] {
        let mut scene =
            shade::Scene::load(format!("{}/assets/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))).expect("scene");
        scene.output.width = 240;
        scene.output.height = 160;
        let full = renderer.render(&scene).expect("f32");
        let half = renderer
            .render_with(&scene, &PlanOptions { half: true, ..Default::default() }.into(), &Default::default())
            .expect("f16")
            .frame;
        assert_eq!(half.non_finite_counts(), (0, 0), "{name}: NaN/Inf in f16");
        // f16 carries 11 significant bits: a step or two in 8-bit sRGB, more on tight highlights.
        let tol =
            common::Tolerance { mean_steps: 0.5, p99_steps: 3, max_steps: 255, over_fraction: 0.02, threshold: 3 };
        let stats = common::assert_close(&format!("half_{name}"), &half, &full, None, tol);
        println!("{name}: {stats}");
        assert!(stats.max_steps > 0, "{name}: f16 rendered bit-identically: is it really f16?");
    }
}
