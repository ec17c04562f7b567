//! Closed-form oracles: for each formula of the shading model, a configuration whose
//! exact answer is derived by hand here, checked on rendered pixels (GPU and CPU
//! rasteriser, in linear light, at pixel centres this file computes itself) and on
//! the library's maths directly.
//!
//! No expected value here comes from `shade::lighting`, `Camera`, `Transform` or the
//! references: the camera ray of a pixel and the placement of objects come from
//! `common/truth.rs`, which writes the definitions out; every radiance is a formula
//! typed in the test. Sources: README's "The shading model" (the seed's lighting model),
//! "Scene format" (camera, transforms), glTF 2.0's KHR_lights_punctual (spot edge), and
//! IEC 61966-2-1 (sRGB).

use shade_test_common as common;
#[path = "common/truth.rs"]
mod truth;

use common::scenes::SceneText;
use glam::DVec3;
use shade::reference::{Precision, rasterize};
use shade::{Frame, Scene};
use truth::Truth;

/// The scene of a test (output 160×120, MSAA 1, so pixel centres are the samples).
fn scene(name: &str, text: SceneText) -> Scene {
    let text = text.output("width = 160\nheight = 120\nmsaa = 1\nbackground = [0.25, 0.25, 0.25]").build();
    Scene::from_toml_str(&text, name, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The frames to check: the GPU's and the CPU rasteriser's (f64 lighting), each with the
/// relative tolerance its arithmetic allows (f32 shading into a 32-bit float target: ~1e-6
/// relative; a 16-bit float target, on adapters without multisampled 32-bit float: 2⁻¹¹)
/// and how far its geometry may sit from the exact projection, in pixels: vertices are
/// snapped to the rasteriser's sub-pixel grid — 1/256 pixel on lavapipe and in the CPU
/// rasteriser, as coarse as `common::SNAP_PX` (1/16 pixel) on any conformant driver
/// (Vulkan's `subPixelPrecisionBits` ≥ 4) — and the attributes interpolated across a
/// triangle move with its vertices.
fn frames(scene: &Scene) -> Vec<(&'static str, Frame, f64, f64)> {
    let mut renderer = common::renderer();
    let rel = if renderer.color_format() == wgpu::TextureFormat::Rgba16Float { 1.5e-3 } else { 1e-4 };
    let snap = if common::mirrors_cpu_raster(&renderer) { 1.0 / 256.0 } else { common::SNAP_PX };
    let gpu = common::gpu(&mut renderer, scene);
    vec![("gpu", gpu, rel, snap), ("cpu", rasterize(scene, Precision::F64).expect("prepares"), 1e-4, 1.0 / 256.0)]
}

/// Where `expected(px, py)` (at pixel centres) gives a value, every frame's pixel must be
/// within `rel · value + abs` of it, plus how much the value changes when the sample moves
/// by the frame's snapping in any direction. Returns the values checked (the last frame's).
fn check(name: &str, scene: &Scene, abs: f64, expected: impl Fn(f64, f64) -> Option<DVec3>) -> Vec<DVec3> {
    let mut checked = vec![];
    for (backend, frame, rel, snap) in frames(scene) {
        let mut worst = (f64::NEG_INFINITY, 0, 0, DVec3::ZERO, DVec3::ZERO);
        let mut used = 0.0f64; // the largest share of the tolerance a pixel used
        checked.clear();
        for y in 0..frame.height {
            for x in 0..frame.width {
                let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                let Some(want) = expected(cx, cy) else { continue };
                let moved = [
                    (-1.0, 0.0),
                    (1.0, 0.0),
                    (0.0, -1.0),
                    (0.0, 1.0),
                    (-1.0, -1.0),
                    (1.0, 1.0),
                    (-1.0, 1.0),
                    (1.0, -1.0),
                ];
                let Some(spread) = moved.iter().try_fold(DVec3::ZERO, |m, (dx, dy)| {
                    expected(cx + dx * snap, cy + dy * snap).map(|v| m.max((v - want).abs()))
                }) else {
                    continue; // the geometry may leave the configuration within the snapping
                };
                let p = frame.pixel(x, y);
                let got = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
                let allowed = want.abs() * rel + DVec3::splat(abs) + spread;
                let excess = ((got - want).abs() - allowed).max_element();
                used = used.max(((got - want).abs() / allowed).max_element());
                checked.push(want);
                if excess > worst.0 {
                    worst = (excess, x, y, got, want);
                }
            }
        }
        let (excess, x, y, got, want) = worst;
        assert!(
            excess <= 0.0,
            "{name} ({backend}): pixel ({x}, {y}) is {got}, the closed form gives {want} \
             (tolerance {rel} relative + {abs} + the change over {snap} pixel)"
        );
        assert!(!checked.is_empty(), "{name} ({backend}): no pixel checked");
        eprintln!("{name} ({backend}): {} pixels, at most {:.0} % of the tolerance", checked.len(), used * 100.0);
    }
    checked
}

/// How many of `values` satisfy `pred`.
fn count(values: &[DVec3], pred: impl Fn(DVec3) -> bool) -> usize {
    values.iter().filter(|&&v| pred(v)).count()
}

/// The world point where the camera ray through `(px, py)` meets the plane `y = h0`.
fn on_plane(t: &Truth, eye: DVec3, px: f64, py: f64, h0: f64) -> Option<DVec3> {
    let d = t.ray(px, py);
    let s = (h0 - eye.y) / d.y;
    (s > 0.0).then(|| eye + d * s)
}

/// A camera straight above the origin at height 6, looking down, +X to the right.
const TOP_VIEW: &str = "eye = [0.0, 6.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\nfov_y = 60.0";
const TOP_EYE: DVec3 = DVec3::new(0.0, 6.0, 0.0);

/// A matte floor seen by `camera`: R_d = R_a = 0.5, no specular, 40 × 40 (filling the view).
fn floor_seen_from(camera: &str) -> SceneText {
    SceneText::new()
        .camera(camera)
        .material("matte", "diffuse = [0.5, 0.5, 0.5]")
        .object("shape = \"plane\"\nsize = 40.0\nmaterial = \"matte\"")
}

/// Lambert under a point light at height h over a plane (README, shading model:
/// point att = 1/d², diffuse R_d max(n·l, 0)): with the foot of the light at distance
/// ρ, d² = h² + ρ² and n·l = h/d, so I = R_d L h / (h² + ρ²)^{3/2}.
#[test]
fn a_point_light_over_a_plane_falls_off_as_h_over_d_cubed() {
    let (h, big_l, r_d) = (2.0, 8.0, 0.5);
    let text =
        floor_seen_from(TOP_VIEW).light(format!("kind = \"point\"\nposition = [0.0, {h}, 0.0]\nintensity = {big_l}"));
    let scene = scene("oracle_point_falloff", text);
    let t = Truth::new(&scene).unwrap();
    let law = |rho2: f64| r_d * big_l * h / (h * h + rho2).powf(1.5);
    let values = check("point falloff", &scene, 1e-6, |px, py| {
        let p = on_plane(&t, TOP_EYE, px, py, 0.0)?;
        Some(DVec3::splat(law(p.x * p.x + p.z * p.z)))
    });
    assert_eq!(values.len(), 160 * 120);
    // Along the line through the foot: the values the law gives at ρ = 0 and ρ = h.
    assert!((law(0.0) - r_d * big_l / (h * h)).abs() < 1e-12);
    assert!((law(h * h) - r_d * big_l / (h * h) * 2f64.powf(-1.5)).abs() < 1e-12);
    // The library's maths at the same points.
    use shade::lighting::f64 as lit;
    let light = lit::PointLight { position: DVec3::new(0.0, h, 0.0), radiance: DVec3::splat(big_l), range: 0.0 };
    let m = lit::Material::phong(DVec3::splat(r_d), DVec3::ZERO, 1.0);
    for rho in [0.0, 0.5, 1.0, 2.0, 3.7] {
        let x = DVec3::new(rho, 0.0, 0.0);
        let inc = lit::point_incident(&light, x, DVec3::Y);
        assert!((inc.radiance.x - big_l / (h * h + rho * rho)).abs() < 1e-12, "L/d² at ρ = {rho}");
        let c =
            lit::shade(&m, &lit::LightSet { points: vec![light], ..Default::default() }, x, DVec3::Y, DVec3::Y, false);
        assert!((c.x - law(rho * rho)).abs() < 1e-12, "shade at ρ = {rho}: {} vs {}", c.x, law(rho * rho));
    }
}

/// The sphere of radius 1 at the origin seen from (0, 0, 5): the hit of the ray and its
/// outward normal p (the gradient of |p|² − 1), by the quadratic |e + s d|² = 1.
fn unit_sphere_hit(t: &Truth, eye: DVec3, px: f64, py: f64) -> Option<DVec3> {
    let d = t.ray(px, py);
    let b = eye.dot(d);
    let disc = b * b - (eye.dot(eye) - 1.0);
    (disc > 0.0).then(|| eye + d * (-b - disc.sqrt()))
}

/// A directional light on a sphere (README: directional att = 1): I = R_d L cos θ with
/// θ the angle between the normal and the light, across the terminator, and exactly 0
/// (no ambient, no emission) past it. Ray-cast (exact normals) and a 256-segment mesh
/// (interpolated normals: second-order error, ~2e-4 at this size).
#[test]
fn a_directional_light_on_a_sphere_follows_cos_theta_and_is_zero_past_the_terminator() {
    let eye = DVec3::new(0.0, 0.0, 5.0);
    let l = DVec3::new(1.0, 0.3, 0.2).normalize(); // towards the light: the terminator crosses the view
    for (shading, abs, margin) in [("raycast", 2e-6, 0.0), ("phong", 1e-3, 0.02)] {
        let text = SceneText::new()
            .camera("eye = [0.0, 0.0, 5.0]\nfov_y = 30.0")
            .material("m", "diffuse = [0.6, 0.4, 0.2]")
            .object(format!(
                "shape = \"sphere\"\nsegments = 256\nrings = 128\nshading = \"{shading}\"\nmaterial = \"m\""
            ))
            .light(format!("kind = \"directional\"\ndirection = [{}, {}, {}]\nintensity = 1.5", -l.x, -l.y, -l.z));
        let scene = scene(&format!("oracle_terminator_{shading}"), text);
        let t = Truth::new(&scene).unwrap();
        let values = check(&format!("terminator ({shading})"), &scene, abs, |px, py| {
            // Away from the silhouette: the outline pixels are coverage, not lighting.
            let corners = [(-0.7, -0.7), (0.7, -0.7), (-0.7, 0.7), (0.7, 0.7)];
            if corners.iter().any(|(dx, dy)| unit_sphere_hit(&t, eye, px + dx, py + dy).is_none()) {
                return None;
            }
            let normal = unit_sphere_hit(&t, eye, px, py)?;
            let cos = normal.dot(l);
            if cos.abs() < margin {
                return None; // the mesh's terminator is its facets', within `margin` of the true one
            }
            Some(DVec3::new(0.6, 0.4, 0.2) * 1.5 * cos.max(0.0))
        });
        let (n, dark) = (values.len(), count(&values, |v| v == DVec3::ZERO));
        assert!(n > 3000 && dark > 500, "{shading}: {n} pixels checked, {dark} past the terminator");
    }
}

/// The Phong lobe under a directional light on a plane (README: R_s max(v·r, 0)^α with
/// r = 2(n·l)n − l; Blinn-Phong max(n·h, 0)^α, h = (l + v)/|l + v|). The peak sits where
/// the view vector is the mirror direction r: with the eye at e over y = 0 that is the
/// point e − (e_y / r_y) r, and its value is R_d L n·l + R_s L exactly. Everywhere else
/// the lobe is (v·r)^α, whose half-maximum angle δ obeys cos^α δ = ½: the lobe's width
/// shrinks as √(2 ln 2 / α).
#[test]
fn the_phong_peak_sits_at_the_mirror_point_with_the_closed_form_value_and_width() {
    let eye = DVec3::new(0.0, 3.0, 4.0);
    let l = DVec3::new(0.0, 1.0, -0.8).normalize();
    let r = DVec3::new(-l.x, l.y, -l.z); // 2(n·l)n − l with n = +Y
    let mirror = eye - r * (eye.y / r.y);
    for (model, alpha) in [("phong", 40.0), ("blinn-phong", 160.0)] {
        let text = SceneText::new()
            .top(format!("specular_model = \"{model}\""))
            .camera(format!("eye = [0.0, 3.0, 4.0]\ntarget = [{}, 0.0, {}]\nfov_y = 50.0", mirror.x, mirror.z))
            .material("m", format!("diffuse = [0.3, 0.3, 0.3]\nspecular = [0.7, 0.7, 0.7]\nshininess = {alpha}"))
            .object("shape = \"plane\"\nsize = 40.0\nmaterial = \"m\"")
            .light(format!("kind = \"directional\"\ndirection = [{}, {}, {}]\nintensity = 2.0", -l.x, -l.y, -l.z));
        let scene = scene(&format!("oracle_lobe_{model}"), text);
        let t = Truth::new(&scene).unwrap();
        let lobe = |p: DVec3| {
            let v = (eye - p).normalize();
            if model == "phong" { v.dot(r).max(0.0).powf(alpha) } else { (l + v).normalize().y.max(0.0).powf(alpha) }
        };
        let value = |p: DVec3| DVec3::splat(2.0 * (0.3 * l.y + 0.7 * lobe(p)));
        check(&format!("lobe ({model})"), &scene, 1e-5, |px, py| Some(value(on_plane(&t, eye, px, py, 0.0)?)));
        // The mirror point is at the image centre (the camera looks at it); its value.
        let peak = DVec3::splat(2.0 * (0.3 * l.y + 0.7));
        assert!((value(mirror) - peak).abs().max_element() < 1e-12);
        for (backend, frame, _, _) in frames(&scene) {
            let row = frame.height / 2;
            let brightest = (0..frame.width).max_by(|&a, &b| frame.pixel(a, row)[0].total_cmp(&frame.pixel(b, row)[0]));
            let x = brightest.unwrap();
            assert!(
                (x as f64 + 0.5 - 80.0).abs() <= 1.0,
                "{model} ({backend}): peak at column {x}, mirror point at 80"
            );
            assert!((frame.pixel(x, row)[0] as f64 - peak.x).abs() < 2e-2, "{model} ({backend}): peak value");
        }
    }
    // The width against α, on the library's lobe: half maximum at cos δ = 2^(−1/α).
    use shade::lighting::f64 as lit;
    for alpha in [1.0, 8.0, 100.0, 10_000.0] {
        let delta = (0.5f64.powf(1.0 / alpha)).acos();
        let n = DVec3::Y;
        let l = DVec3::new(0.4, 1.0, 0.0).normalize();
        let r = DVec3::new(-l.x, l.y, -l.z);
        // Turn r by δ about the Z axis: v·r = cos δ.
        let v = DVec3::new(r.x * delta.cos() - r.y * delta.sin(), r.x * delta.sin() + r.y * delta.cos(), 0.0);
        assert!((lit::phong_lobe(n, l, v, alpha) - 0.5).abs() < 1e-9, "half width at α = {alpha}");
        if alpha >= 100.0 {
            let approx = (2.0 * 2f64.ln() / alpha).sqrt();
            assert!((delta / approx - 1.0).abs() < 0.01, "δ ≈ √(2 ln 2/α) at α = {alpha}");
        }
    }
}

/// Specular only where n·l > 0 (README's gate [n·l > 0]): a light grazing the plane from
/// below, seen from above, where the ungated lobe would be large (v·r up to ~0.9, lobe
/// > 0.1 over the checked pixels), leaves exactly the ambient term R_a L_a.
#[test]
fn no_specular_where_n_dot_l_is_negative_even_where_v_dot_r_is_positive() {
    let eye = DVec3::new(-4.0, 2.0, 0.0);
    let l = DVec3::new(1.0, -0.02, 0.0).normalize(); // towards the light, just below the plane
    let text = SceneText::new()
        .camera("eye = [-4.0, 2.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nfov_y = 40.0")
        .material(
            "m",
            "diffuse = [0.5, 0.5, 0.5]\nambient = [0.5, 0.5, 0.5]\nspecular = [1.0, 1.0, 1.0]\nshininess = 4.0",
        )
        .object("shape = \"plane\"\nsize = 40.0\nmaterial = \"m\"")
        .light("kind = \"ambient\"\ncolor = [0.1, 0.1, 0.1]")
        .light(format!("kind = \"directional\"\ndirection = [{}, {}, {}]\nintensity = 3.0", -l.x, -l.y, -l.z));
    let scene = scene("oracle_specular_gate", text);
    let t = Truth::new(&scene).unwrap();
    let n = check("specular gate", &scene, 1e-7, |px, py| {
        let p = on_plane(&t, eye, px, py, 0.0)?;
        let v = (eye - p).normalize();
        let r = DVec3::new(-l.x, l.y, -l.z); // 2(n·l)n − l with n = +Y
        let ungated = v.dot(r).max(0.0).powi(4) * 3.0;
        (ungated > 0.3 && p.x.abs() < 19.0 && p.z.abs() < 19.0).then_some(DVec3::splat(0.05))
    });
    assert!(n.len() > 2000, "only {} pixels where the ungated lobe would show", n.len());
}

/// The spot cone (README: cos^e φ / d² inside the closed cone φ ≤ cutoff, 0 outside) on a
/// plane under a spot pointing straight down from height h: cos φ = n·l = h/d, so
/// I = R_d L (h/d)^(e+1) / d² for ρ ≤ h tan(cutoff), else exactly 0. And glTF's inner/outer
/// edge (KHR_lights_punctual: t = clamp((cos φ − cos θ_o)/(cos θ_i − cos θ_o), 0, 1), s = t²,
/// with exponent 0).
#[test]
fn the_spot_cone_is_cos_to_the_e_inside_zero_outside_with_the_edge_at_the_cutoff() {
    let (h, big_l, e, cutoff) = (2.0, 10.0, 8.0, 30f64);
    let edge = h * cutoff.to_radians().tan();
    for inner in [None, Some(20f64)] {
        let inner_line = inner.map_or(String::new(), |i| format!("inner_cutoff = {i}\n"));
        let exponent = if inner.is_some() { 0.0 } else { e };
        let text = floor_seen_from(TOP_VIEW).light(format!(
            "kind = \"spot\"\nposition = [0.0, {h}, 0.0]\ndirection = [0.0, -1.0, 0.0]\n\
             cutoff = {cutoff}\nexponent = {exponent}\nintensity = {big_l}\n{inner_line}"
        ));
        let scene = scene("oracle_spot", text);
        let t = Truth::new(&scene).unwrap();
        let values = check(&format!("spot cone (inner {inner:?})"), &scene, 1e-6, |px, py| {
            let p = on_plane(&t, TOP_EYE, px, py, 0.0)?;
            let rho = (p.x * p.x + p.z * p.z).sqrt();
            if (rho - edge).abs() < 0.02 {
                return None; // within 1/6 pixel of the cutoff: the sample may fall either side in f32
            }
            let d = (h * h + rho * rho).sqrt();
            let cos = h / d;
            let s = match inner {
                None => 1.0,
                Some(i) => {
                    let (co, ci) = (cutoff.to_radians().cos(), i.to_radians().cos());
                    ((cos - co) / (ci - co)).clamp(0.0, 1.0).powi(2)
                }
            };
            let value = if rho <= edge { 0.5 * big_l * cos.powf(exponent) * s * cos / (d * d) } else { 0.0 };
            Some(DVec3::splat(value))
        });
        let (lit, dark) = (count(&values, |v| v.x > 0.0), count(&values, |v| v == DVec3::ZERO));
        assert!(lit > 1000 && dark > 1000, "{lit} lit and {dark} dark pixels");
    }
    // The library's cone factor at known angles: cos^e φ inside, 0 just past the edge.
    use shade::lighting::f64 as lit;
    let cos_cut = cutoff.to_radians().cos();
    let phi = 20f64.to_radians();
    assert!((lit::spot_cone(phi.cos(), cos_cut, cos_cut, e) - phi.cos().powf(e)).abs() < 1e-12);
    assert_eq!(lit::spot_cone((cutoff + 1e-6).to_radians().cos(), cos_cut, cos_cut, e), 0.0);
    assert!(lit::spot_cone(cos_cut, cos_cut, cos_cut, e) > 0.0, "the cone is closed");
    // glTF's edge at the midpoint in cos: t = ½, s = ¼.
    let ci = 20f64.to_radians().cos();
    assert!((lit::spot_edge((ci + cos_cut) / 2.0, cos_cut, ci) - 0.25).abs() < 1e-12);
}

/// The range window (README: w = clamp(1 − (d/range)⁴, 0, 1)²): at d = range/2,
/// w = (1 − 1/16)² = 225/256; from d = range on, exactly 0.
#[test]
fn the_range_window_is_225_over_256_at_half_range_and_zero_past_it() {
    let (h, range, big_l) = (1.0, 4.0, 6.0);
    let text = floor_seen_from(TOP_VIEW)
        .light(format!("kind = \"point\"\nposition = [0.0, {h}, 0.0]\nintensity = {big_l}\nrange = {range}"));
    let scene = scene("oracle_range", text);
    let t = Truth::new(&scene).unwrap();
    let distance =
        |px: f64, py: f64| on_plane(&t, TOP_EYE, px, py, 0.0).map(|p| (h * h + p.x * p.x + p.z * p.z).sqrt());
    let values = check("range window", &scene, 1e-6, |px, py| {
        let d = distance(px, py)?;
        let q = d / range;
        let w = if q >= 1.0 { 0.0 } else { (1.0 - q.powi(4)).powi(2) };
        Some(DVec3::splat(0.5 * big_l * (h / d) / (d * d) * w))
    });
    let past = count(&values, |v| v == DVec3::ZERO);
    let near_half = (0..160 * 120)
        .filter_map(|i| distance((i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5))
        .filter(|d| (d / range - 0.5).abs() < 0.01)
        .count();
    assert!(past > 1000 && near_half > 20, "{past} pixels past range, {near_half} at half range");
    use shade::lighting::f64 as lit;
    assert!((lit::range_window((range / 2.0).powi(2), range) - 225.0 / 256.0).abs() < 1e-15);
    assert_eq!(lit::range_window(range * range, range), 0.0);
    assert_eq!(lit::range_window(4.0 * range * range, range), 0.0);
    assert_eq!(lit::range_window(1e6, 0.0), 1.0, "range 0: unlimited");
}

/// Two-sided lighting (README: the normal is flipped towards the viewer on back faces):
/// the plane y = 0 (normal +Y) seen from below is lit by a light below it as the top is by
/// a light above, I = R_d L h / d³, and a light above it leaves its underside at exactly 0.
#[test]
fn a_plane_seen_from_below_is_lit_from_below_and_dark_from_above() {
    let eye = DVec3::new(0.0, -6.0, 0.0);
    for (light_y, lit_below) in [(-2.0, true), (2.0, false)] {
        let text =
            floor_seen_from("eye = [0.0, -6.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nfov_y = 60.0")
                .light(format!("kind = \"point\"\nposition = [0.0, {light_y}, 0.0]\nintensity = 8.0"));
        let scene = scene("oracle_two_sided", text);
        let t = Truth::new(&scene).unwrap();
        check(&format!("two-sided (light at y = {light_y})"), &scene, 1e-6, |px, py| {
            let p = on_plane(&t, eye, px, py, 0.0)?;
            let d2 = 4.0 + p.x * p.x + p.z * p.z;
            Some(DVec3::splat(if lit_below { 0.5 * 8.0 * 2.0 / d2.powf(1.5) } else { 0.0 }))
        });
    }
}

/// Ambient and emission alone (README: I = E + R_a Σ L_a): a constant over the object.
#[test]
fn ambient_and_emission_alone_are_e_plus_ra_la() {
    let text = SceneText::new()
        .camera("eye = [0.0, 0.0, 5.0]\nfov_y = 30.0")
        .material("m", "ambient = [0.2, 0.4, 0.6]\ndiffuse = [0.9, 0.9, 0.9]\nemissive = [0.1, 0.0, 0.05]")
        .object("shape = \"sphere\"\nmaterial = \"m\"")
        .light("kind = \"ambient\"\ncolor = [0.5, 0.5, 0.5]\nintensity = 0.8")
        .light("kind = \"ambient\"\ncolor = [0.0, 0.25, 0.0]");
    let scene = scene("oracle_ambient", text);
    let la = DVec3::new(0.4, 0.65, 0.4);
    let want = DVec3::new(0.1, 0.0, 0.05) + DVec3::new(0.2, 0.4, 0.6) * la;
    let t = Truth::new(&scene).unwrap();
    let n = check("ambient + emission", &scene, 1e-7, |px, py| {
        let covered = [(-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5)];
        // Well inside the 64-segment outline (its chords fall up to 0.12 % inside the circle).
        if covered
            .iter()
            .any(|(dx, dy)| unit_sphere_hit(&t, DVec3::new(0.0, 0.0, 5.0), px + 2.0 * dx, py + 2.0 * dy).is_none())
        {
            return None;
        }
        Some(want)
    });
    assert!(n.len() > 5000);
}

/// Normals through the inverse transpose (README: M = T · Rz · Ry · Rx · S, normals by the
/// inverse transpose of its 3×3): a unit sphere scaled by (2, 1, 0.5) and rotated by
/// (30°, 40°, 25°) is the ellipsoid whose normal at p = R S q (|q| = 1) is R S⁻¹ q, not
/// R S q. Lit by a directional light, I = R_d L max(n·l, 0). The rotation matrices are
/// written out entry by entry in `truth.rs`, so the order of the rotations is checked too.
#[test]
fn normals_of_a_scaled_rotated_sphere_go_through_the_inverse_transpose() {
    let eye = DVec3::new(0.0, 0.0, 6.0);
    let l = DVec3::new(0.3, 0.5, 1.0).normalize();
    let (scale, rot) = (DVec3::new(2.0, 1.0, 0.5), DVec3::new(30.0, 40.0, 25.0));
    let place = truth::Placement { r: truth::rotation(rot), s: scale, t: DVec3::ZERO };
    // The ellipsoid hit by hand: the ray taken to the unit sphere's space, the quadratic there.
    let hit = |t: &Truth, px: f64, py: f64| {
        let (o, d) = (place.to_object(eye), place.dir_to_object(t.ray(px, py)));
        let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - 1.0);
        let disc = b * b - a * c;
        (disc > 0.0).then(|| o + d * ((-b - disc.sqrt()) / a))
    };
    for shading in ["raycast", "phong"] {
        let text = SceneText::new()
            .camera("eye = [0.0, 0.0, 6.0]\nfov_y = 45.0")
            .material("m", "diffuse = [0.7, 0.7, 0.7]")
            .object(format!(
                "shape = \"sphere\"\nsegments = 256\nrings = 128\nshading = \"{shading}\"\nmaterial = \"m\"\n\
                 scale = [2.0, 1.0, 0.5]\nrotate = [30.0, 40.0, 25.0]"
            ))
            .light(format!("kind = \"directional\"\ndirection = [{}, {}, {}]", -l.x, -l.y, -l.z));
        let scene = scene(&format!("oracle_normal_matrix_{shading}"), text);
        let t = Truth::new(&scene).unwrap();
        let abs = if shading == "raycast" { 2e-6 } else { 3e-3 };
        let n = check(&format!("inverse transpose ({shading})"), &scene, abs, |px, py| {
            let corners = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)];
            if corners.iter().any(|(dx, dy)| hit(&t, px + dx, py + dy).is_none()) {
                return None;
            }
            let q = hit(&t, px, py)?;
            let n = place.normal_to_world(q);
            let v = (eye - place.to_world(q)).normalize();
            let n = if n.dot(v) < 0.0 { -n } else { n };
            Some(DVec3::splat(0.7 * n.dot(l).max(0.0)))
        });
        assert!(n.len() > 1500, "{shading}: {} pixels", n.len());
    }
    // The library's transform and normal matrix at known points.
    let tr = shade::scene::Transform { rotate_deg: rot, scale, ..Default::default() };
    for q in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 1.0, 1.0).normalize()] {
        let p = tr.matrix().transform_point3(q);
        assert!((p - place.to_world(q)).length() < 1e-12, "M q at {q}");
        let n = (tr.normal_matrix() * q).normalize();
        assert!((n - place.normal_to_world(q)).length() < 1e-12, "normal at {q}: {n}");
    }
}

/// The sRGB encode (IEC 61966-2-1: 12.92 c for c ≤ 0.0031308, else 1.055 c^(1/2.4) − 0.055;
/// values clamped to [0, 1], rounded to nearest of 255 c'): known codes, worked by hand.
#[test]
fn srgb_encodes_known_values() {
    use shade::output::encode_srgb8;
    let cases = [
        (0.0, 0),        // 0
        (0.001, 3),      // linear segment: 12.92 · 0.001 · 255 = 3.29 (the power curve alone would give 1)
        (0.002, 7),      // 12.92 · 0.002 · 255 = 6.59 (power curve alone: 6.17 → 6)
        (0.0031308, 10), // the segment's end: 0.040450 · 255 = 10.31
        (0.01, 25),      // 1.055 · 0.01^(1/2.4) − 0.055 = 0.09985 → 25.46
        (0.18, 118),     // mid grey: 0.46136 → 117.65
        (0.5, 188),      // 0.73536 → 187.52
        (0.75, 225),     // 0.88083 → 224.61
        (1.0, 255),
        (1.5, 255), // clamped
        (-0.25, 0), // clamped
    ];
    for (linear, code) in cases {
        assert_eq!(encode_srgb8(linear), code, "sRGB code of {linear}");
    }
    // And through a frame's PNG encode.
    let frame = Frame { width: 2, height: 1, pixels: vec![[0.002, 0.18, 0.5, 1.0], [0.001, 0.75, 1.0, 1.0]] };
    let png = frame.to_srgb8();
    assert_eq!(png.get_pixel(0, 0).0, [7, 118, 188]);
    assert_eq!(png.get_pixel(1, 0).0, [3, 225, 255]);
}

/// The order of the rotations (README, "Scene format": rotate = degrees about X, then Y,
/// then Z, so R = Rz · Ry · Rx): a 2 × 0.2 × 0.2 bar (a cube scaled by (1, 0.1, 0.1))
/// rotated by (0°, 90°, 90°). Worked by hand on its axes: X → Ry(90°) X = −Z → Rz(90°)
/// keeps −Z; Y → Y → Rz(90°) Y = −X; Z → Ry(90°) Z = X → Rz(90°) X = Y. The bar lies
/// along Z, its top face (a 0.2 × 2 strip, normal +Y) at y = 0.1, lit head-on by a light
/// from straight above: I = R_d L there, the background elsewhere. (Composed the other
/// way round, X → Y: a post seen end-on as a 0.2 × 0.2 square.)
#[test]
fn rotations_apply_about_x_then_y_then_z() {
    let text = SceneText::new()
        .camera(TOP_VIEW)
        .material("m", "diffuse = [0.6, 0.6, 0.6]")
        .object("shape = \"cube\"\nsize = 2.0\nscale = [1.0, 0.1, 0.1]\nrotate = [0.0, 90.0, 90.0]\nmaterial = \"m\"")
        .light("kind = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nintensity = 1.0");
    let scene = scene("oracle_rotation_order", text);
    let t = Truth::new(&scene).unwrap();
    let values = check("rotation order", &scene, 1e-6, |px, py| {
        let p = on_plane(&t, TOP_EYE, px, py, 0.1)?;
        // Half a pixel (0.057 wide at this distance) clear of the strip's outline.
        let (ax, az) = (p.x.abs(), p.z.abs());
        if ax < 0.1 - 0.03 && az < 1.0 - 0.03 {
            Some(DVec3::splat(0.6))
        } else if ax > 0.1 + 0.08 || az > 1.0 + 0.08 {
            Some(DVec3::splat(0.25)) // the background: the bar is nowhere else from above
        } else {
            None
        }
    });
    let (top, outside) = (count(&values, |v| v.x == 0.6), count(&values, |v| v.x == 0.25));
    assert!(top > 40 && outside > 10_000, "{top} pixels on the top face, {outside} outside");
    // The library's matrix on the axes, as worked out above.
    let tr = shade::scene::Transform { rotate_deg: DVec3::new(0.0, 90.0, 90.0), ..Default::default() };
    for (axis, image) in [(DVec3::X, DVec3::NEG_Z), (DVec3::Y, DVec3::NEG_X), (DVec3::Z, DVec3::Y)] {
        let got = tr.matrix().transform_vector3(axis);
        assert!((got - image).length() < 1e-12, "M {axis} = {got}, not {image}");
    }
}
