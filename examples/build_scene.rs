//! Builds a scene in code (a torus and a sphere under a spot and a point light)
//! and renders it through the library API to `example.png`.
//!
//! Run with `cargo run --release --example build_scene [OUT.png]`.

use glam::DVec3;
use shade::lighting::f64::Material;
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Renderer, Scene};

fn main() -> Result<(), shade::Error> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "example.png".into());
    let mut scene = Scene::new("example", Camera::looking_at(DVec3::new(0.0, 2.0, 5.0), DVec3::ZERO));
    let copper = scene.add_material(
        "copper",
        Material {
            ambient: DVec3::new(0.7, 0.35, 0.2),
            diffuse: DVec3::new(0.7, 0.35, 0.2),
            specular: DVec3::new(1.0, 0.8, 0.6),
            shininess: 80.0,
            emissive: DVec3::ZERO,
        },
    );
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.05), intensity: 1.0 });
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::new(-2.0, 3.0, 2.0),
        color: DVec3::ONE,
        intensity: 12.0,
        range: None,
    });
    scene.lights.push(Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(0.0, 4.0, 0.0),
        direction: DVec3::NEG_Y,
        cutoff_deg: 35.0,
        exponent: 4.0,
        color: DVec3::new(0.5, 0.7, 1.0),
        intensity: 15.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    });
    let rotate = Transform { rotate_deg: DVec3::new(30.0, 0.0, 0.0), ..Transform::default() };
    scene.objects.push(Object::new(Shape::Torus { major: 1.2, minor: 0.35, segments: 96, rings: 48 }, copper, rotate));
    let sphere = Shape::Sphere { radius: 0.6, segments: 64, rings: 32 };
    scene.objects.push(Object::new(sphere, copper, Transform::default()));
    scene.validate()?;

    let mut renderer = Renderer::headless()?;
    let frame = renderer.render(&scene)?;
    frame.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
