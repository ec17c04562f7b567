//! Hard cases stay numerically stable: the lighting functions (f32 and f64), the
//! GPU and both CPU renderers, on every case of the list in the issue. Each test
//! checks the float result (not only the PNG): no NaN, no Inf, values within
//! [0, MAX_RADIANCE], and continuity where the maths is continuous.

use shade_test_common as common;

use glam::{DVec3, Vec3};
use shade::Frame;
use shade::lighting::constants::{MAX_RADIANCE, MIN_DIST_SQ};
use shade::lighting::f32 as lit32;
use shade::lighting::f64::{self as lit, DirectionalLight, LightSet, Material, PointLight, SpotLight};
use shade::reference::{Precision, rasterize, raycast};
use shade::scene::{Camera, Light, Object, Shape, Transform};
use shade::{Renderer, Scene};

fn material(shininess: f64) -> Material {
    let c = DVec3::new(0.6, 0.3, 0.0); // a zero blue channel on purpose (inf · 0 hazards)
    Material::phong(c, DVec3::new(0.8, 0.8, 0.0), shininess)
}

fn point_set(position: DVec3, radiance: DVec3) -> LightSet {
    LightSet { points: vec![PointLight { position, radiance, range: 0.0 }], ..Default::default() }
}

fn assert_sane(what: &str, c: DVec3) {
    assert!(c.is_finite(), "{what}: non-finite {c}");
    assert!(c.min_element() >= 0.0 && c.max_element() <= MAX_RADIANCE, "{what}: {c} outside [0, MAX_RADIANCE]");
}

/// Shades in f64 and in f32 and checks both.
fn shade_both(what: &str, m: &Material, lights: &LightSet, x: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let c64 = lit::shade(m, lights, x, n, v, false);
    let c32 = lit32::shade(&m.to_f32(), &lights.to_f32(), x.as_vec3(), n.as_vec3(), v.as_vec3(), false);
    assert_sane(&format!("{what} (f64)"), c64);
    assert_sane(&format!("{what} (f32)"), c32.as_dvec3());
    c64
}

const N: DVec3 = DVec3::Y;

#[test]
fn light_at_and_next_to_the_shaded_point() {
    let v = DVec3::new(0.0, 1.0, 1.0).normalize();
    let at = shade_both("light at the point", &material(32.0), &point_set(DVec3::ZERO, DVec3::ONE), DVec3::ZERO, N, v);
    let near = DVec3::new(0.0, 1e-6, 0.0);
    let next = shade_both("light 1e-6 away", &material(32.0), &point_set(near, DVec3::ONE), DVec3::ZERO, N, v);
    // d² = 1e-12 is exactly the MIN_DIST_SQ cap: the two cases meet continuously.
    assert_eq!(MIN_DIST_SQ, 1e-12);
    assert!((at - next).abs().max_element() <= 1e-9 * at.max_element().max(1.0), "{at} vs {next}");
    assert!(at.x > 0.0, "a light at the point lights it (head-on)");
    // A faint light at the point: finite and unclamped, L / MIN_DIST_SQ.
    assert_eq!(lit::inverse_square(0.0), 1.0 / MIN_DIST_SQ);
    let faint = point_set(DVec3::ZERO, DVec3::splat(1e-13));
    let c = shade_both("faint light at the point", &material(32.0), &faint, DVec3::ZERO, N, v);
    assert!(c.x < 1.0 && c.x > 0.01, "faint light at the point: {c} (1/d² must be capped, not infinite)");
}

#[test]
fn light_behind_the_surface_gives_no_specular() {
    let m = material(32.0);
    let l = DVec3::new(0.3, -1.0, 0.1).normalize();
    let v = lit::reflect_about(N, l); // the view where a lobe would peak
    assert_eq!(lit::reflectance(&m, N, l, v, false), DVec3::ZERO);
    assert_eq!(lit::reflectance(&m, N, l, v, true), DVec3::ZERO);
    assert_eq!(lit32::reflectance(&m.to_f32(), Vec3::Y, l.as_vec3(), v.as_vec3(), false), Vec3::ZERO);
}

#[test]
fn shininess_extremes() {
    let l = DVec3::new(0.2, 1.0, 0.0).normalize();
    let v_off = DVec3::new(-0.9, 0.1, 0.4).normalize(); // v·r < 0
    let v_on = DVec3::new(-0.5, 1.0, 0.3).normalize();
    // 0^0 = 1: shininess 0 gives a lobe of exactly 1, also where v·r ≤ 0.
    assert_eq!(lit::phong_lobe(N, l, v_off, 0.0), 1.0);
    assert_eq!(lit32::phong_lobe(Vec3::Y, l.as_vec3(), v_off.as_vec3(), 0.0), 1.0);
    // Continuity at 0 from above where v·r > 0.
    let tiny = lit::phong_lobe(N, l, v_on, 1e-4);
    assert!((tiny - 1.0).abs() < 1e-3, "α = 1e-4 lobe {tiny}");
    for alpha in [0.0, 1e-4, 1.0, 1e4, 1e6] {
        for v in [v_on, v_off, lit::reflect_about(N, l)] {
            for blinn in [false, true] {
                let c = lit::reflectance(&material(alpha), N, l, v, blinn);
                assert_sane(&format!("α = {alpha}"), c);
            }
        }
        // The view exactly along r: the lobe peaks at exactly 1 for any α.
        let r = lit::reflect_about(N, l);
        assert!((lit::phong_lobe(N, l, r, alpha) - 1.0).abs() < 1e-9 * alpha.max(1.0));
    }
}

#[test]
fn pow_of_a_negative_base_is_never_taken() {
    assert_eq!(lit::safe_pow(-0.5, 2.0), 0.0);
    assert_eq!(lit::safe_pow(-0.5, 0.0), 1.0);
    assert_eq!(lit32::safe_pow(-0.5, 3.0), 0.0);
    assert_eq!(lit32::safe_pow(0.0, 0.0), 1.0);
    assert_eq!(lit32::safe_pow(0.0, 1e-4), 0.0);
}

#[test]
fn spot_exponent_extremes_and_the_cone_edge() {
    let cos30 = 30f64.to_radians().cos();
    assert_eq!(lit::spot_cone(0.99, cos30, cos30, 0.0), 1.0);
    let sharp = lit::spot_cone(0.999, cos30, cos30, 1e4);
    assert!(sharp.is_finite() && (0.0..=1.0).contains(&sharp));
    assert!(lit::spot_cone(cos30, cos30, cos30, 8.0) > 0.0, "exactly on the edge is inside (closed cone)");
    assert!(lit::spot_cone(cos30 + 1e-12, cos30, cos30, 8.0) > 0.0, "just inside");
    assert_eq!(lit::spot_cone(cos30 - 1e-12, cos30, cos30, 8.0), 0.0, "just outside");
    // Cutoff 90°: the whole half-space in front of the light.
    let cos90 = 90f64.to_radians().cos();
    assert!(lit::spot_cone(1e-3, cos90, cos90, 2.0) > 0.0);
    assert_eq!(lit::spot_cone(-1e-3, cos90, cos90, 2.0), 0.0);
    // A spot light at the shaded point: finite.
    let spot = SpotLight {
        position: DVec3::ZERO,
        axis: -N,
        cos_cutoff: cos30,
        cos_inner: cos30,
        exponent: 1e4,
        radiance: DVec3::ONE,
        range: 0.0,
    };
    let set = LightSet { spots: vec![spot], ..Default::default() };
    shade_both("spot at the point", &material(32.0), &set, DVec3::ZERO, N, N);
}

#[test]
fn the_soft_cone_edge_is_continuous_and_reaches_zero_at_the_cutoff() {
    let (cos_outer, cos_inner) = (40f64.to_radians().cos(), 25f64.to_radians().cos());
    // Continuous across the cutoff (0 on both sides) and across the inner angle (1).
    assert_eq!(lit::spot_cone(cos_outer, cos_outer, cos_inner, 0.0), 0.0);
    assert_eq!(lit::spot_cone(cos_outer - 1e-12, cos_outer, cos_inner, 0.0), 0.0);
    assert!(lit::spot_cone(cos_outer + 1e-9, cos_outer, cos_inner, 0.0) < 1e-12);
    assert_eq!(lit::spot_cone(cos_inner, cos_outer, cos_inner, 0.0), 1.0);
    assert_eq!(lit::spot_cone(1.0, cos_outer, cos_inner, 0.0), 1.0);
    // Monotonic in between, and halfway in cos φ it is ¼ (t²).
    let mid = 0.5 * (cos_outer + cos_inner);
    assert!((lit::spot_cone(mid, cos_outer, cos_inner, 0.0) - 0.25).abs() < 1e-12);
    let mut last = 0.0;
    for k in 0..=1000 {
        let c = cos_outer + (cos_inner - cos_outer) * k as f64 / 1000.0;
        let f = lit::spot_cone(c, cos_outer, cos_inner, 0.0);
        assert!(f >= last && f.is_finite(), "at {c}: {f} after {last}");
        last = f;
    }
    // Degenerate inner angles: at the cutoff or beyond (or NaN) mean a hard edge; a
    // tiny soft edge stays finite (no division by zero) in both precisions.
    assert_eq!(lit::spot_edge(cos_outer + 1e-3, cos_outer, cos_outer), 1.0);
    assert_eq!(lit::spot_edge(cos_outer + 1e-3, cos_outer, cos_outer - 0.1), 1.0);
    assert_eq!(lit::spot_edge(cos_outer + 1e-3, cos_outer, f64::NAN), 1.0);
    assert_eq!(lit::spot_edge(cos_outer + 1e-3, cos_outer, cos_outer + 1e-300), 1.0);
    let c = cos_outer as f32;
    assert_eq!(lit32::spot_edge(c + 1e-3, c, c + f32::EPSILON), 1.0);
}

#[test]
fn grazing_angles() {
    for eps in [1e-7, 1e-12, 0.0] {
        let l = DVec3::new(1.0, eps, 0.0).normalize();
        let v = DVec3::new(-1.0, eps, 0.3).normalize();
        let set = LightSet {
            directionals: vec![DirectionalLight { to_light: l, radiance: DVec3::ONE }],
            ..Default::default()
        };
        let c = shade_both(&format!("grazing {eps:e}"), &material(32.0), &set, DVec3::ZERO, N, v);
        assert!(c.x <= 1.0 * 0.6 * eps + 0.8 + 1e-12, "grazing light stays bounded: {c}");
    }
}

#[test]
fn zero_and_overflowing_lights() {
    let v = DVec3::new(0.1, 1.0, 0.2).normalize();
    let m = material(32.0);
    for radiance in [DVec3::ZERO, DVec3::new(0.0, 1.0, 0.0)] {
        let c =
            shade_both("intensity or colour 0", &m, &point_set(DVec3::new(0.0, 2.0, 0.0), radiance), DVec3::ZERO, N, v);
        assert_eq!(c.z, 0.0);
    }
    // An infinite incident radiance against a zero reflectance channel: 0, not NaN.
    let incident = lit::Incident { l: N, radiance: DVec3::INFINITY };
    let c = lit::accumulate(&m, incident, N, v, false);
    assert!(!c.is_nan() && c.z == 0.0, "inf · 0 guarded: {c}");
    let c32 = lit32::accumulate(
        &m.to_f32(),
        lit32::Incident { l: Vec3::Y, radiance: Vec3::INFINITY },
        Vec3::Y,
        v.as_vec3(),
        false,
    );
    assert!(!c32.is_nan() && c32.z == 0.0, "inf · 0 guarded (f32): {c32}");
    for big in [1e30, 3.4e38, 1e300] {
        let set = point_set(DVec3::new(0.0, 1e-7, 0.0), DVec3::splat(big));
        let c = shade_both(&format!("radiance {big:e}"), &m, &set, DVec3::ZERO, N, v);
        assert_eq!(c.x, MAX_RADIANCE, "overflow clamps to the largest f16");
        assert_eq!(c.z, 0.0, "a zero reflectance stays zero, not inf · 0 = NaN");
    }
}

// ---------------------------------------------------------------- whole renders

fn scene_with(name: &str, lights: Vec<Light>, shininess: f64, shape: Shape, transform: Transform) -> Scene {
    let mut scene = Scene::new(name, Camera::looking_at(DVec3::new(0.4, 1.2, 3.5), DVec3::ZERO));
    scene.output.width = 128;
    scene.output.height = 128;
    let m = scene.add_material("m", material(shininess));
    scene.lights = lights;
    scene.objects.push(Object::new(shape, m, transform));
    scene
}

fn check_frame(what: &str, f: &Frame) {
    assert_eq!(f.non_finite_counts(), (0, 0), "{what}: NaN or Inf in the float frame");
    let max = f.pixels.iter().flat_map(|p| p[..3].iter()).fold(0.0f32, |a, &b| a.max(b));
    assert!(max as f64 <= MAX_RADIANCE, "{what}: {max} above MAX_RADIANCE");
    assert!(f.pixels.iter().all(|p| p[..3].iter().all(|&c| c >= 0.0)), "{what}: negative radiance");
}

/// Renders on the GPU, the CPU rasteriser and the ray-caster; checks all three are finite
/// and in range, that the object is drawn (a whole-frame coverage check: an empty or
/// all-background frame fails), and that the GPU agrees with the CPU rasteriser in f32
/// (the same arithmetic) over the interior; saves the GPU image under
/// target/test-output/stability/ for a look.
fn render_all(renderer: &mut Renderer, scene: &Scene) -> Frame {
    render_checked(renderer, scene, 500, true)
}

/// [`render_all`] with the least coverage the frame must have and whether the GPU must
/// agree with the CPU rasteriser.
fn render_checked(renderer: &mut Renderer, scene: &Scene, min_coverage: usize, agree: bool) -> Frame {
    let gpu = common::gpu(renderer, scene);
    let reference = common::Reference::new(renderer, scene, Precision::F32);
    let cpu = reference.frame().clone();
    let truth = raycast(scene);
    check_frame(&format!("{} (gpu)", scene.name), &gpu);
    check_frame(&format!("{} (cpu)", scene.name), &rasterize(scene, Precision::F64).expect("prepares"));
    check_frame(&format!("{} (cpu f32)", scene.name), &cpu);
    check_frame(&format!("{} (raycast)", scene.name), &truth);
    let covered = |f: &Frame| f.pixels.iter().filter(|p| p[3] > 0.0).count();
    let (g, t) = (covered(&gpu), covered(&truth));
    let c = covered(&cpu);
    // Other drivers may snap edges by 1/32 pixel: their edge pixels may go either way.
    let edges = reference.whole().map_or(0, |m| m.iter().filter(|&&kept| !kept).count());
    assert!(
        g >= min_coverage && g.abs_diff(c) <= g / 50 + edges,
        "{}: the GPU covers {g} pixels, the CPU {c}",
        scene.name
    );
    assert!(t >= min_coverage, "{}: the ray-caster covers {t} pixels", scene.name);
    let dir = common::output_dir("stability");
    let _ = std::fs::create_dir_all(&dir);
    let _ = gpu.save(dir.join(format!("{}.png", scene.name)));
    if !agree {
        return gpu;
    }
    // Background pixels count too: coverage is checked above, so the mask cannot hide the object.
    let mask = reference.interior(&gpu, 1);
    let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 255, over_fraction: 2e-3, threshold: 1 };
    common::assert_close(&format!("stability_{}", scene.name), &gpu, &cpu, Some(&mask), reference.tolerance(tol));
    gpu
}

fn sphere(segments: u32) -> Shape {
    Shape::Sphere { radius: 1.0, segments, rings: (segments / 2).max(2) }
}

#[test]
fn hard_scenes_render_without_nan_or_inf_on_every_path() {
    let mut r = common::renderer();
    let id = Transform::default();
    let point = |p: DVec3, i: f64| Light::Point {
        shadow: Default::default(),
        position: p,
        color: DVec3::ONE,
        intensity: i,
        range: None,
    };
    let spot = |e: f64, cutoff: f64| Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(0.0, 3.0, 0.0),
        direction: DVec3::NEG_Y,
        cutoff_deg: cutoff,
        exponent: e,
        color: DVec3::ONE,
        intensity: 10.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    };
    let plane = Shape::Plane { size: 4.0 };
    let cases: Vec<(&str, Vec<Light>, f64, Shape)> = vec![
        ("light_on_surface", vec![point(DVec3::ZERO, 1.0)], 32.0, plane.clone()),
        ("light_1e-6_above", vec![point(DVec3::new(0.0, 1e-6, 0.0), 1.0)], 32.0, plane.clone()),
        ("shininess_0", vec![point(DVec3::new(1.0, 2.0, 2.0), 8.0)], 0.0, sphere(64)),
        ("shininess_1e-4", vec![point(DVec3::new(1.0, 2.0, 2.0), 8.0)], 1e-4, sphere(64)),
        ("shininess_1e4", vec![point(DVec3::new(1.0, 2.0, 2.0), 8.0)], 1e4, sphere(64)),
        ("shininess_1e6", vec![point(DVec3::new(1.0, 2.0, 2.0), 8.0)], 1e6, sphere(64)),
        ("spot_exponent_0", vec![spot(0.0, 30.0)], 32.0, plane.clone()),
        ("spot_exponent_1e4", vec![spot(1e4, 30.0)], 32.0, plane.clone()),
        ("spot_cutoff_90", vec![spot(2.0, 90.0)], 32.0, plane.clone()),
        (
            "grazing",
            vec![Light::Directional {
                cascades: Default::default(),
                shadow: Default::default(),
                direction: DVec3::new(-1.0, -1e-7, 0.0),
                color: DVec3::ONE,
                intensity: 1.0,
            }],
            32.0,
            plane.clone(),
        ),
        ("intensity_0", vec![point(DVec3::new(1.0, 2.0, 2.0), 0.0)], 32.0, sphere(32)),
        ("overflow_1e30", vec![point(DVec3::new(1.0, 2.0, 2.0), 1e30)], 32.0, sphere(32)),
        ("overflow_1e300", vec![point(DVec3::new(0.0, 1.0 + 1e-7, 0.0), 1e300)], 32.0, sphere(32)),
        (
            "poles_low",
            vec![point(DVec3::new(0.5, 3.0, 1.0), 8.0)],
            32.0,
            Shape::Sphere { radius: 1.0, segments: 3, rings: 2 },
        ),
        ("poles_high", vec![point(DVec3::new(0.5, 3.0, 1.0), 8.0)], 32.0, sphere(1024)),
        ("poles_mid", vec![point(DVec3::new(0.5, 3.0, 1.0), 8.0)], 32.0, sphere(16)),
    ];
    for (name, lights, shininess, shape) in cases {
        let mut scene = scene_with(name, lights, shininess, shape, id);
        if name.starts_with("poles") {
            // Look straight down at the north pole, where ∂p/∂φ = 0.
            scene.camera = Camera { up: DVec3::Z, ..Camera::looking_at(DVec3::new(0.0, 3.5, 0.0), DVec3::ZERO) };
        }
        render_all(&mut r, &scene);
        // The same with the lights casting shadows: the lookups stay finite too (a light on the
        // surface, 1e-6 above it, a 90° spot as a cube, grazing light, overflowing radiance).
        let mut shadowed = scene.clone();
        shadowed.name = format!("{name}_shadowed");
        for s in shadowed.lights.iter_mut().filter_map(Light::shadow_mut) {
            *s = shade::scene::Shadow { enabled: true, resolution: 256, softness: 1 };
        }
        // The 3 × 2 "sphere" is a double pyramid with smooth normals: where a facet turns
        // from the light while its normals still face it, the shadow-terminator problem of
        // coarse meshes shows on both backends, at f32 ties that fall differently.
        render_checked(&mut r, &shadowed, 500, name != "poles_low");
    }
}

#[test]
fn extreme_and_mirroring_scales_match_the_cpu_rasteriser() {
    let mut r = common::renderer();
    let lights = vec![Light::Point {
        shadow: Default::default(),
        position: DVec3::new(1.0, 2.0, 3.0),
        color: DVec3::ONE,
        intensity: 10.0,
        range: None,
    }];
    let mut scales = vec![("nonuniform_2_1_0.5", DVec3::new(2.0, 1.0, 0.5) * 0.5)];
    scales.push(("ratio_1000_1_0.001", DVec3::new(1000.0, 1.0, 0.001) * 0.001));
    for (axis, s) in
        [("x", DVec3::new(-1.0, 1.0, 1.0)), ("y", DVec3::new(1.0, -1.0, 1.0)), ("z", DVec3::new(1.0, 1.0, -1.0))]
    {
        scales.push((
            if axis == "x" {
                "mirror_x"
            } else if axis == "y" {
                "mirror_y"
            } else {
                "mirror_z"
            },
            s,
        ));
    }
    for (name, scale) in scales {
        let t = Transform { scale, rotate_deg: DVec3::new(20.0, 30.0, 0.0), ..Default::default() };
        let scene =
            scene_with(name, lights.clone(), 32.0, Shape::Torus { major: 1.0, minor: 0.4, segments: 64, rings: 32 }, t);
        // The 1000:1:0.001 torus is a sliver a few pixels wide.
        let gpu = render_checked(&mut r, &scene, 5, true);
        let reference = common::Reference::new(&r, &scene, Precision::F64);
        let (cpu, mask) = (reference.frame(), reference.interior(&gpu, 1));
        let tol = common::Tolerance { mean_steps: 1.0, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
        common::assert_close(&format!("stability_{name}"), &gpu, cpu, Some(&mask), reference.tolerance(tol));
    }
}

/// Camera, objects and lights scaled by `s` together (point intensities by s², so
/// the irradiance 1/d² is unchanged) give the same image.
fn scaled(s: f64) -> Scene {
    let mut scene = Scene::new(format!("scale_{s:e}"), Camera::looking_at(DVec3::new(0.4, 1.2, 3.5) * s, DVec3::ZERO));
    scene.camera.near = 0.1 * s;
    scene.camera.far = 100.0 * s;
    scene.output.width = 128;
    scene.output.height = 128;
    let m = scene.add_material("m", material(32.0));
    scene.lights.push(Light::Point {
        shadow: Default::default(),
        position: DVec3::new(1.0, 2.0, 2.0) * s,
        color: DVec3::ONE,
        intensity: 8.0 * s * s,
        range: None,
    });
    scene.lights.push(Light::Spot {
        shadow: Default::default(),
        position: DVec3::new(0.0, 3.0, 0.0) * s,
        direction: DVec3::NEG_Y,
        cutoff_deg: 40.0,
        exponent: 4.0,
        color: DVec3::new(0.3, 0.3, 1.0),
        intensity: 10.0 * s * s,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
    });
    scene.objects.push(Object::new(sphere(64), m, Transform { scale: DVec3::splat(s), ..Default::default() }));
    scene
}

#[test]
fn scene_scale_does_not_change_the_image() {
    let mut r = common::renderer();
    let base = common::gpu(&mut r, &scaled(1.0));
    for s in [1e-4, 1e5] {
        let scene = scaled(s);
        let frame = render_all(&mut r, &scene);
        let mask = shade::compare::interior_mask(&frame, &base, 1);
        let tol = common::Tolerance { mean_steps: 0.05, p99_steps: 1, max_steps: 1, over_fraction: 1.0, threshold: 1 };
        common::assert_close(&format!("stability_scale_{s:e}"), &frame, &base, Some(&mask), tol);
    }
}
