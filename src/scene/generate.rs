//! Scenes made by code rather than files: the many-light stress scenes and the long street of
//! shadows the benches and tests draw, and that `cargo run --example generate_scenes` writes
//! to `assets/scenes/generated`.

use super::{Camera, Cascades, Light, Object, Scene, Shadow, Shape, Transform};
use crate::lighting::f64::Material;
use crate::random::Rng;
use glam::DVec3;

/// Side of [`lit_floor`]'s floor, in world units.
pub const FLOOR: f64 = 30.0;

/// A 30 × 30 floor under point lights of `range` on a square grid (`lights` rounded down to
/// a square), seen from above and in front: each light at height 0.3 `range` with intensity
/// 0.4 `range`² (so each pool of light peaks at the same irradiance, 0.4 / 0.3², whatever the
/// range). With `range = √(1024 / N)` the lights per pixel stay constant as N grows (N π r²
/// constant): the floor of `shade bench lights` (range 1 at N = 1 024).
pub fn lit_floor(lights: u32, range: f64, width: u32, height: u32) -> Scene {
    let eye = DVec3::new(0.0, 24.0, 20.0);
    let mut scene = Scene::new("many_lights_floor", Camera::looking_at(eye, DVec3::new(0.0, 0.0, 1.0)));
    scene.camera.far = 80.0;
    scene.output.width = width;
    scene.output.height = height;
    scene.output.msaa = 1;
    let m = scene.add_material("floor", Material::phong(DVec3::splat(0.6), DVec3::splat(0.3), 24.0));
    scene.objects.push(Object::new(Shape::Plane { size: FLOOR }, m, Transform::default()));
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.02), intensity: 1.0 });
    let side = (lights as f64).sqrt().floor().max(1.0) as u32;
    let step = FLOOR / side as f64;
    for i in 0..side {
        for j in 0..side {
            let a = (i * side + j) as f64 * 2.399_963;
            let at = |k: u32| (k as f64 + 0.5) * step - FLOOR / 2.0;
            scene.lights.push(Light::Point {
                shadow: Default::default(),
                position: DVec3::new(at(i), 0.3 * range, at(j)),
                color: DVec3::new(0.5 + 0.5 * a.sin(), 0.5 + 0.5 * (a + 2.1).sin(), 0.5 + 0.5 * (a + 4.2).sin()),
                intensity: 0.4 * range * range,
                range: Some(range),
            });
        }
    }
    scene
}

/// [`lit_floor`]'s scene with its floor split into `tiles × tiles` square planes of side
/// `FLOOR / tiles` that cover it exactly (the same material and surface, corner to corner):
/// what an engine without clusters draws, so that each tile's own light list holds only the
/// lights near it. With `tiles` a power of two every corner (a multiple of `30 / tiles`) is
/// exact in binary, so neighbouring tiles share their edges bit for bit: no crack between them.
pub fn tiled_floor(mut scene: Scene, tiles: u32) -> Scene {
    let tiles = tiles.max(1);
    let Some(floor) = scene.objects.first().cloned() else { return scene };
    let side = FLOOR / tiles as f64;
    let at = |k: u32| (k as f64 + 0.5) * side - FLOOR / 2.0;
    let tile = |(i, j): (u32, u32)| Object {
        shape: Shape::Plane { size: side },
        transform: Transform { translate: DVec3::new(at(i), 0.0, at(j)), ..Transform::default() },
        ..floor.clone()
    };
    let grid = (0..tiles).flat_map(|i| (0..tiles).map(move |j| (i, j)));
    scene.objects.splice(0..1, grid.map(tile));
    scene
}

/// Radius of [`light_sphere`]'s sphere, in world units.
pub const SPHERE_RADIUS: f64 = 50.0;

/// A twin of Bevy's `many_lights` stress scene: `lights` point lights of range 0.3 on a
/// Fibonacci spiral 0.1 inside a white sphere of radius 50 (seen from inside: a double-sided
/// material), colours of random hue at full saturation (seeded, `seed`), the camera at the
/// centre (45° field of view) at 1024 × 768. Light k of n sits at height y = 1 − (2k + 1) / n
/// on the unit sphere and turns by the golden angle π (3 − √5) from the last, so the lights
/// are spread evenly (each holds 4π 49.9² / n of the sphere: 0.31 units² at n = 100 000, a
/// spacing of ~0.56 against the range 0.3).
pub fn light_sphere(lights: u32, seed: u64) -> Scene {
    let mut scene = Scene::new("light_sphere", Camera::looking_at(DVec3::ZERO, DVec3::new(0.3, 0.2, -1.0)));
    scene.camera.far = 2.0 * SPHERE_RADIUS;
    scene.output.width = 1024;
    scene.output.height = 768;
    scene.output.msaa = 1;
    let m = scene.add_material("white", Material::phong(DVec3::splat(0.9), DVec3::splat(0.2), 32.0));
    let sphere = Shape::Sphere { radius: SPHERE_RADIUS, segments: 256, rings: 128 };
    scene.objects.push(Object::new(sphere, m, Transform::default()));
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.01), intensity: 1.0 });
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut rng = Rng::new(seed);
    let n = lights.max(1) as f64;
    for k in 0..lights {
        let y = 1.0 - (2.0 * k as f64 + 1.0) / n;
        let (sin, cos) = (golden * k as f64).sin_cos();
        let ring = (1.0 - y * y).sqrt();
        scene.lights.push(Light::Point {
            shadow: Default::default(),
            position: DVec3::new(ring * cos, y, ring * sin) * (SPHERE_RADIUS - 0.1),
            color: hue(rng.range(0.0, 360.0)),
            intensity: 0.02,
            range: Some(0.3),
        });
    }
    scene
}

/// Length of [`street`]'s floor along the street, in world units.
pub const STREET_LENGTH: f64 = 400.0;

/// The long street of shadows: 80 posts (0.3 × 3 × 0.3, 10 units apart in two rows 6 apart)
/// along a 400-unit floor under a low directional sun that throws their shadows across the
/// street, the camera low among the first posts looking down the street (640 × 360, MSAA 1).
/// The sun has a `resolution`² map with PCF radius 0 and `cascades` cascades (default far
/// end and split). One map over the whole street gives a texel of 400 / `resolution` units,
/// tens of pixels at the camera's feet.
pub fn street(cascades: u32, resolution: u32) -> Scene {
    let eye = DVec3::new(0.4, 1.6, 1.0);
    let mut scene = Scene::new("street", Camera::looking_at(eye, DVec3::new(0.0, 0.6, -30.0)));
    scene.camera.far = 2.0 * STREET_LENGTH;
    scene.output.width = 640;
    scene.output.height = 360;
    scene.output.msaa = 1;
    let floor = scene.add_material("asphalt", Material::phong(DVec3::splat(0.55), DVec3::splat(0.05), 8.0));
    let post = scene.add_material("post", Material::phong(DVec3::new(0.7, 0.45, 0.3), DVec3::splat(0.2), 32.0));
    let half = STREET_LENGTH / 2.0;
    let at = |x: f64, y: f64, z: f64, scale: DVec3| Transform {
        translate: DVec3::new(x, y, z),
        scale,
        ..Default::default()
    };
    scene.objects.push(Object::new(Shape::Plane { size: STREET_LENGTH }, floor, at(0.0, 0.0, 2.0 - half, DVec3::ONE)));
    for i in 0..40 {
        for x in [-3.0, 3.0] {
            let z = -2.0 - 10.0 * f64::from(i);
            scene.objects.push(Object::new(Shape::Cube { size: 1.0 }, post, at(x, 1.5, z, DVec3::new(0.3, 3.0, 0.3))));
        }
    }
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.08), intensity: 1.0 });
    scene.lights.push(Light::Directional {
        shadow: Shadow { enabled: true, resolution, softness: 0 },
        cascades: Cascades { count: cascades, ..Default::default() },
        direction: DVec3::new(-1.0, -0.55, -0.35),
        color: DVec3::new(1.0, 0.95, 0.85),
        intensity: 1.0,
    });
    scene
}

/// Side of [`shadow_yard`]'s floor, in world units.
pub const YARD: f64 = 40.0;

/// Many shadowed lights over a floor with casters: `points` point lights (range 6, 2.5 above
/// the floor) and `spots` spot lights (range 9, 5 above, pointing down, 40° cutoff) on two
/// interleaved grids over a 40 × 40 floor with an 8 × 8 grid of boxes (0.8 wide, 1.6 tall),
/// seen from above and in front at 640 × 360 (MSAA 1). Every light casts shadows with maps of
/// `resolution` texels asked for (PCF radius 1): 32 points and 64 spots make 256 views.
pub fn shadow_yard(points: u32, spots: u32, resolution: u32) -> Scene {
    let eye = DVec3::new(0.0, 26.0, 30.0);
    let mut scene = Scene::new("shadow_yard", Camera::looking_at(eye, DVec3::new(0.0, 0.0, 2.0)));
    scene.output.width = 640;
    scene.output.height = 360;
    scene.output.msaa = 1;
    let floor = scene.add_material("floor", Material::phong(DVec3::splat(0.6), DVec3::splat(0.1), 16.0));
    let boxes = scene.add_material("box", Material::phong(DVec3::new(0.5, 0.55, 0.7), DVec3::splat(0.3), 32.0));
    scene.objects.push(Object::new(Shape::Plane { size: YARD }, floor, Transform::default()));
    let at = |k: u32, n: u32| (f64::from(k) + 0.5) * YARD / f64::from(n) - YARD / 2.0;
    for i in 0..8 {
        for j in 0..8 {
            let place = Transform {
                translate: DVec3::new(at(i, 8), 0.8, at(j, 8)),
                scale: DVec3::new(0.8, 1.6, 0.8),
                ..Default::default()
            };
            scene.objects.push(Object::new(Shape::Cube { size: 1.0 }, boxes, place));
        }
    }
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.03), intensity: 1.0 });
    let shadow = Shadow { enabled: true, resolution, softness: 1 };
    let grid = |n: u32| (f64::from(n).sqrt().ceil() as u32).max(1);
    let (gp, gs) = (grid(points), grid(spots));
    for k in 0..points {
        let position = DVec3::new(at(k % gp, gp) + 0.7, 2.5, at(k / gp, gp) - 0.4);
        let color = hue(f64::from(k) * 47.0) * 0.5 + DVec3::splat(0.5);
        scene.lights.push(Light::Point { shadow, position, color, intensity: 6.0, range: Some(6.0) });
    }
    for k in 0..spots {
        scene.lights.push(Light::Spot {
            shadow,
            position: DVec3::new(at(k % gs, gs) - 0.3, 5.0, at(k / gs, gs) + 0.6),
            direction: DVec3::new(0.1, -1.0, 0.05),
            cutoff_deg: 40.0,
            exponent: 2.0,
            color: hue(f64::from(k) * 29.0 + 180.0) * 0.5 + DVec3::splat(0.5),
            intensity: 10.0,
            range: Some(9.0),
            inner_cutoff_deg: None,
            radius: 0.0,
        });
    }
    scene
}

/// The fully saturated colour of `degrees` hue (HSL with S = 1, L = 0.5), linear RGB: with
/// h = degrees / 60°, each channel is clamp(|(h + k) mod 6 − 3| − 1, 0, 1), k = 0, 4, 2 for
/// red, green, blue (red at 0°, green at 120°, blue at 240°).
fn hue(degrees: f64) -> DVec3 {
    let h = degrees.rem_euclid(360.0) / 60.0;
    let channel = |offset: f64| (((h + offset).rem_euclid(6.0) - 3.0).abs() - 1.0).clamp(0.0, 1.0);
    DVec3::new(channel(0.0), channel(4.0), channel(2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hues_are_the_primaries_and_secondaries_at_multiples_of_60_degrees() {
        let cases = [(0.0, [1.0, 0.0, 0.0]), (60.0, [1.0, 1.0, 0.0]), (120.0, [0.0, 1.0, 0.0])];
        let more =
            [(180.0, [0.0, 1.0, 1.0]), (240.0, [0.0, 0.0, 1.0]), (300.0, [1.0, 0.0, 1.0]), (30.0, [1.0, 0.5, 0.0])];
        for (h, rgb) in cases.into_iter().chain(more) {
            assert_eq!(hue(h), DVec3::from(rgb), "{h}°");
        }
    }
}
