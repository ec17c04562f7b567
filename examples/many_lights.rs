//! Renders the many-lights benchmark scene (96 small-range point lights over a tiled
//! floor) to `many_lights.png`, to look at what `shade bench specialize` measures.

fn main() -> Result<(), shade::Error> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "many_lights.png".into());
    let mut scene = shade::bench::many_lights_with_range(16, 96);
    scene.output.width = 640;
    scene.output.height = 360;
    shade::Renderer::headless()?.render(&scene)?.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
