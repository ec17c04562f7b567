//! Criterion benchmark of the specialisation and culling trade-off: each benchmark
//! scene rendered with the capacity loop, the unspecialised shader (run-time counts and
//! branches), specialised, and specialised + culled.
//! `shade bench specialize` prints the same comparison as one table with ratios.

use criterion::{Criterion, criterion_group, criterion_main};
use shade::gpu::RenderOptions;

fn specialize(c: &mut Criterion) {
    let Ok(mut renderer) = shade::Renderer::headless() else {
        eprintln!("no GPU adapter: skipping the specialisation benchmark");
        return;
    };
    let mut group = c.benchmark_group("specialize");
    group.sample_size(10);
    for scene in shade::bench::specialize_scenes(640, 360) {
        let configs = [
            ("capacity loop", RenderOptions { everything: true, cull_lights: false, ..Default::default() }),
            ("unspecialised", RenderOptions { unspecialised: true, ..Default::default() }),
            ("specialised", RenderOptions { cull_lights: false, ..Default::default() }),
            ("culled", RenderOptions::default()),
        ];
        for (label, options) in configs {
            group.bench_function(format!("{}/{label}", scene.name), |b| {
                b.iter(|| renderer.render_with(&scene, &options).map(|r| r.frame.width))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, specialize);
criterion_main!(benches);
