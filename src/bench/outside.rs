//! Scenes from outside the calibration's family, for `shade bench budget`: the example scenes
//! of `assets/scenes` (all but the textured one, whose textures the promise leaves out) and
//! hand-written hard cases — thin tori, grazing views and grazing light, tiny and
//! screen-filling objects, high shininess under a spot's hard edge, shadows across curved
//! receivers. None comes from [`super::budget::random_scene`], whose seeds 1000 and up the
//! models were calibrated on.

use crate::error::Result;
use crate::lighting::f64::Material;
use crate::scene::{Camera, Light, Object, Scene, Shadow, Shape, Transform};
use glam::DVec3;

/// The example scenes, embedded (`(name, TOML)`).
const EXAMPLES: [(&str, &str); 13] = [
    ("all_lights", include_str!("../../assets/scenes/all_lights.toml")),
    ("ambient", include_str!("../../assets/scenes/ambient.toml")),
    ("default", include_str!("../../assets/scenes/default.toml")),
    ("directional", include_str!("../../assets/scenes/directional.toml")),
    ("many_lights", include_str!("../../assets/scenes/many_lights.toml")),
    ("point", include_str!("../../assets/scenes/point.toml")),
    ("shading", include_str!("../../assets/scenes/shading.toml")),
    ("shadows_directional", include_str!("../../assets/scenes/shadows_directional.toml")),
    ("shadows_point", include_str!("../../assets/scenes/shadows_point.toml")),
    ("shadows_spot", include_str!("../../assets/scenes/shadows_spot.toml")),
    ("shapes", include_str!("../../assets/scenes/shapes.toml")),
    ("spot", include_str!("../../assets/scenes/spot.toml")),
    ("spot_soft", include_str!("../../assets/scenes/spot_soft.toml")),
];

/// The example scenes at `width × height` (their aspect and everything else as written);
/// `quick` leaves out `many_lights` (1 024 lights: the longest to render at every grid point).
pub fn examples((width, height): (u32, u32), quick: bool) -> Result<Vec<Scene>> {
    let wanted = EXAMPLES.iter().filter(|(name, _)| !(quick && *name == "many_lights"));
    wanted
        .map(|&(name, text)| {
            let mut scene = Scene::from_toml_str(text, &format!("assets/scenes/{name}.toml"), name)?;
            (scene.output.width, scene.output.height) = (width, height);
            Ok(scene)
        })
        .collect()
}

/// A scene named `name` seen from `eye` towards `target` at `width × height` with a dim
/// ambient light, and its one glossy material of shininess `alpha` (`m`).
fn stage(name: &str, (eye, target): (DVec3, DVec3), (width, height): (u32, u32), alpha: f64) -> (Scene, usize) {
    let mut scene = Scene::new(name, Camera::looking_at(eye, target));
    (scene.output.width, scene.output.height) = (width, height);
    let m = scene.add_material("m", Material::phong(DVec3::new(0.7, 0.35, 0.2), DVec3::splat(0.6), alpha));
    scene.lights.push(Light::Ambient { color: DVec3::splat(0.04), intensity: 1.0 });
    (scene, m)
}

fn at(translate: DVec3) -> Transform {
    Transform { translate, ..Default::default() }
}

fn sphere(radius: f64) -> Shape {
    Shape::Sphere { radius, segments: 64, rings: 32 }
}

fn torus(major: f64, minor: f64) -> Shape {
    Shape::Torus { major, minor, segments: 64, rings: 32 }
}

fn point(position: DVec3, intensity: f64, shadow: Shadow) -> Light {
    Light::Point { shadow, position, color: DVec3::ONE, intensity, range: None }
}

/// A spot at `position` towards `target`, cutoff `cutoff_deg` with a hard edge.
fn spot(position: DVec3, target: DVec3, cutoff_deg: f64, shadow: Shadow) -> Light {
    Light::Spot {
        shadow,
        position,
        direction: target - position,
        cutoff_deg,
        exponent: 2.0,
        color: DVec3::ONE,
        intensity: 30.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    }
}

fn directional(direction: DVec3, shadow: Shadow) -> Light {
    Light::Directional { cascades: Default::default(), shadow, direction, color: DVec3::ONE, intensity: 0.8 }
}

/// A floor plane of side `size` at height `y`, in its own diffuse material.
fn floor(scene: &mut Scene, y: f64, size: f64) {
    let m = scene.add_material("floor", Material::phong(DVec3::splat(0.6), DVec3::ZERO, 8.0));
    scene.objects.push(Object::new(Shape::Plane { size }, m, at(DVec3::Y * y)));
}

/// Twelve hand-written scenes at `size` (see the module's text).
pub fn hand_written(size: (u32, u32)) -> Vec<Scene> {
    let z = DVec3::ZERO;
    let mut out = Vec::new();
    let (mut s, m) = stage("thin_torus", (DVec3::new(0.0, 2.5, 3.0), z), size, 60.0);
    s.objects.push(Object::new(torus(1.0, 0.04), m, Transform::default()));
    s.lights.push(point(DVec3::new(2.0, 3.0, 2.0), 15.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("thin_torus_edge_on", (DVec3::new(0.0, 0.25, 3.5), z), size, 200.0);
    s.objects.push(Object::new(torus(1.0, 0.1), m, Transform::default()));
    s.lights.push(directional(DVec3::new(-0.3, -1.0, -0.4), Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("grazing_floor", (DVec3::new(0.0, 0.12, 6.0), z), size, 30.0);
    floor(&mut s, -0.1, 12.0);
    s.objects.push(Object::new(sphere(0.3), m, at(DVec3::new(0.5, 0.2, 0.0))));
    s.lights.push(spot(DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.0, 0.0, 1.0), 35.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("grazing_light", (DVec3::new(0.0, 0.0, 4.0), z), size, 400.0);
    s.objects.push(Object::new(sphere(1.0), m, Transform::default()));
    s.lights.push(directional(DVec3::new(-1.0, 0.0, 0.25), Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("tiny_spheres", (DVec3::new(0.0, 0.5, 8.0), z), size, 100.0);
    for k in 0..5 {
        s.objects.push(Object::new(sphere(0.03 + 0.02 * k as f64), m, at(DVec3::new(k as f64 - 2.0, 0.0, 0.0))));
    }
    s.lights.push(point(DVec3::new(1.0, 3.0, 4.0), 20.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("screen_filling_sphere", (DVec3::new(0.0, 0.3, 1.25), z), size, 80.0);
    s.objects.push(Object::new(sphere(1.0), m, Transform::default()));
    s.lights.push(point(DVec3::new(1.5, 1.5, 2.5), 12.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("screen_filling_torus", (DVec3::new(0.9, 0.5, 0.9), DVec3::new(0.7, 0.0, 0.7)), size, 40.0);
    s.objects.push(Object::new(torus(1.0, 0.35), m, Transform::default()));
    s.lights.push(point(DVec3::new(0.0, 2.0, 2.0), 10.0, Shadow::default()));
    out.push(s);
    out.extend(hard_edges_and_shadows(size));
    out
}

/// The spot-edge and curved-receiver scenes of [`hand_written`].
fn hard_edges_and_shadows(size: (u32, u32)) -> Vec<Scene> {
    let z = DVec3::ZERO;
    let mut out = Vec::new();
    let (mut s, m) = stage("glossy_spot_edge", (DVec3::new(0.0, 1.0, 4.0), z), size, 5000.0);
    s.objects.push(Object::new(sphere(1.0), m, Transform::default()));
    s.lights.push(spot(DVec3::new(2.0, 3.0, 3.0), DVec3::new(0.6, 0.4, 0.0), 12.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("glossy_torus_spot_edge", (DVec3::new(0.0, 2.5, 3.5), z), size, 1500.0);
    s.objects.push(Object::new(torus(1.0, 0.3), m, Transform::default()));
    s.lights.push(spot(DVec3::new(-1.0, 3.0, 2.0), DVec3::new(0.5, 0.0, 0.0), 20.0, Shadow::default()));
    out.push(s);
    let (mut s, m) = stage("shadow_on_sphere", (DVec3::new(0.0, 2.0, 5.0), z), size, 20.0);
    s.objects.push(Object::new(sphere(1.0), m, Transform::default()));
    s.objects.push(Object::new(sphere(0.25), m, at(DVec3::new(0.3, 1.6, 0.4))));
    s.lights.push(directional(DVec3::new(-0.2, -1.0, -0.3), Shadow::on()));
    out.push(s);
    let (mut s, m) = stage("shadow_on_torus", (DVec3::new(0.0, 3.0, 3.5), z), size, 30.0);
    s.objects.push(Object::new(torus(1.0, 0.4), m, Transform::default()));
    s.objects.push(Object::new(sphere(0.3), m, at(DVec3::new(1.0, 1.2, 0.0))));
    s.lights.push(spot(DVec3::new(1.5, 4.0, 0.5), DVec3::new(0.8, 0.0, 0.0), 30.0, Shadow::on()));
    out.push(s);
    let (mut s, m) = stage("cube_shadow_on_spheres", (DVec3::new(0.0, 2.5, 5.5), z), size, 60.0);
    floor(&mut s, -1.0, 8.0);
    s.objects.push(Object::new(sphere(0.8), m, at(DVec3::new(-0.9, -0.2, 0.0))));
    s.objects.push(Object::new(sphere(0.6), m, at(DVec3::new(0.9, -0.4, 0.3))));
    let cube = Transform { rotate_deg: DVec3::new(20.0, 35.0, 0.0), ..at(DVec3::new(0.0, 1.3, 0.2)) };
    s.objects.push(Object::new(Shape::Cube { size: 0.6 }, m, cube));
    s.lights.push(point(DVec3::new(0.2, 3.2, 0.5), 25.0, Shadow::on()));
    out.push(s);
    out
}
