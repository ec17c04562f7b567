//! Writes the generated many-light scenes to `assets/scenes/generated/` (ignored by git: the
//! 100 000-light files are ~10 MB each), for `shade render`, `shade info` and the viewer:
//! `light_sphere.toml`, a twin of Bevy's `many_lights` stress scene (100 000 point lights of
//! range 0.3 inside a sphere of radius 50, seen from its centre at 1024 × 768), and
//! `lit_floor_100k.toml`, the floor of `shade bench lights` under 99 856 lights at the
//! lights per pixel of its 1 024 (range √(1024 / N)); and the long street of shadows with one
//! map (`street.toml`) and with four cascades (`street_cascades.toml`), 4096² each; and the
//! shadow yard of 32 shadowed point and 64 shadowed spot lights (`shadow_yard.toml`, 256 views).
//! `generate_scenes [N]` sets N.

use shade::scene::generate::{light_sphere, lit_floor, shadow_yard, street};

fn main() -> Result<(), shade::Error> {
    let n = match std::env::args().nth(1).map(|n| n.parse::<u32>()) {
        None => 100_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            return Err(shade::Error::Usage { argument: "N".into(), expected: "a light count, e.g. 100000" });
        }
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/generated");
    std::fs::create_dir_all(&dir).map_err(|source| shade::Error::Io { path: dir.clone(), source })?;
    let floor = lit_floor(n, (1024.0 / n.max(1) as f64).sqrt(), 1280, 720);
    let scenes = [
        ("light_sphere.toml", light_sphere(n, 1)),
        ("lit_floor_100k.toml", floor),
        ("street.toml", street(1, 4096)),
        ("street_cascades.toml", street(4, 4096)),
        ("shadow_yard.toml", shadow_yard(32, 64, 2048)),
    ];
    for (name, scene) in scenes {
        let path = dir.join(name);
        let text = shade::scene::edit::to_toml(&scene)?;
        std::fs::write(&path, text).map_err(|source| shade::Error::Io { path: path.clone(), source })?;
        println!("wrote {} ({} lights, {} objects)", path.display(), scene.lights.len() - 1, scene.objects.len());
    }
    Ok(())
}
