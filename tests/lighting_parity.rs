//! Lighting parity: every WGSL lighting function, run in a compute pass over one
//! table of inputs (random and awkward), against its Rust twin in `f32`.
//!
//! Bound: |gpu − rust| ≤ (2.4e-7·e + 1.2e-7·|log2 rust| + 1e-6) · |rust| for results that go
//! through `pow` with exponent e > 1 (GPU pow is exp2(e·log2 x): an ulp of the base becomes e
//! ulps of the result, relative to the result, so the bound stays meaningful at α = 10⁶,
//! where rows with a lobe of ½ are included), and 1e-6 · max(|rust|, 1) for the rest. Guards (0⁰ = 1, negative
//! bases, light at the point, cone edge, l = −v) must agree exactly in kind: zero
//! where Rust gives zero, finite everywhere.

use shade_test_common as common;

use glam::Vec3;
use shade::gpu::layout::{ParityInputRaw, ParityOutputRaw};
use shade::lighting::f32::{self as lit, Material, PointLight, SpotLight};
use shade::shader::parity_source;

fn unit(v: [f32; 3]) -> [f32; 3] {
    Vec3::from(v).normalize().into()
}

/// A deterministic generator (xorshift) so the table is the same every run.
use common::Rng;

/// A random direction (not uniform on the sphere; any spread will do).
fn dir(rng: &mut Rng) -> [f32; 3] {
    unit([rng.unit_f32() * 2.0 - 1.0, rng.unit_f32() * 2.0 - 1.0, rng.unit_f32() * 2.0 - 1.0 + 1e-3])
}

/// `v` turned by `angle` radians about an axis perpendicular to it.
fn turned(v: Vec3, angle: f32) -> [f32; 3] {
    let axis = v.any_orthonormal_vector();
    (v * angle.cos() + axis.cross(v) * angle.sin()).into()
}

fn base_row() -> ParityInputRaw {
    ParityInputRaw {
        n: [0.0, 1.0, 0.0],
        shininess: 32.0,
        l: unit([0.3, 1.0, 0.2]),
        base: 0.5,
        v: unit([-0.2, 1.0, 0.4]),
        exponent: 8.0,
        x: [0.0, 0.0, 0.0],
        cos_cutoff: 0.9,
        light_position: [0.5, 2.0, 0.3],
        cos_phi: 0.95,
        axis: unit([-0.5, -2.0, -0.3]),
        dist_sq: 4.0,
        diffuse: [0.8, 0.4, 0.2],
        range: 0.0,
        specular: [1.0, 1.0, 1.0],
        cos_inner: 0.97,
    }
}

fn table() -> Vec<ParityInputRaw> {
    let mut rows = Vec::new();
    // Awkward cases, each on its own row.
    let b = base_row();
    let cos30 = 30f32.to_radians().cos();
    let edits: Vec<Box<dyn Fn(&mut ParityInputRaw)>> = vec![
        Box::new(|r| r.shininess = 0.0),
        Box::new(|r| r.shininess = 1e-4),
        Box::new(|r| r.shininess = 1.0),
        Box::new(|r| r.shininess = 1e4),
        Box::new(|r| r.shininess = 1e6),
        // α = 10⁶ where the lobe is large: v turned from r by δ with cos δ = 2^(−1/α), lobe ≈ ½.
        Box::new(|r| {
            r.shininess = 1e6;
            r.v = turned(lit::reflect_about(Vec3::from(r.n), Vec3::from(r.l)), (0.5f64.powf(1e-6)).acos() as f32);
        }),
        Box::new(|r| {
            r.shininess = 1e4;
            r.v = turned(lit::reflect_about(Vec3::from(r.n), Vec3::from(r.l)), (0.5f64.powf(1e-4)).acos() as f32);
        }),
        // A spot exponent of 10⁴ where the cone factor is large.
        Box::new(|r| (r.base, r.exponent) = ((0.5f64.powf(1e-4)) as f32, 1e4)),
        Box::new(|r| (r.base, r.exponent) = (0.0, 0.0)),
        Box::new(|r| (r.base, r.exponent) = (-0.5, 2.0)),
        Box::new(|r| (r.base, r.exponent) = (-0.5, 0.0)),
        Box::new(|r| (r.base, r.exponent) = (0.0, 3.0)),
        Box::new(|r| r.l = unit([0.3, -1.0, 0.2])), // light behind the surface
        Box::new(|r| r.l = unit([1.0, 1e-7, 0.0])), // grazing n·l
        Box::new(|r| r.v = unit([1.0, 1e-7, 0.0])), // grazing n·v
        Box::new(|r| r.v = lit::reflect_about(Vec3::from(r.n), Vec3::from(r.l)).into()), // view along r
        Box::new(|r| r.v = (-Vec3::from(r.l)).into()), // l = −v
        Box::new(|r| r.light_position = r.x),       // light at the point
        Box::new(|r| r.light_position = [1e-6, 0.0, 0.0]),
        // |to light|² = 1e-15² rounds to exactly MIN_VEC_LEN_SQ (1e-30 in f32): still normalised.
        Box::new(|r| r.light_position = [1e-15, 0.0, 0.0]),
        Box::new(move |r| (r.cos_phi, r.cos_cutoff) = (cos30, cos30)), // exactly on the cone edge
        Box::new(move |r| (r.cos_phi, r.cos_cutoff) = (cos30 + 1e-6, cos30)),
        Box::new(move |r| (r.cos_phi, r.cos_cutoff) = (cos30 - 1e-6, cos30)),
        Box::new(|r| (r.cos_phi, r.cos_cutoff) = (0.0, 0.0)), // cutoff 90°
        Box::new(|r| r.cos_inner = r.cos_cutoff),             // hard edge
        // Exactly on a hard cone's edge: inside (cos^e φ), the edge's 0/0 never evaluated.
        Box::new(|r| (r.cos_phi, r.cos_cutoff, r.cos_inner) = (0.9, 0.9, 0.9)),
        Box::new(|r| r.cos_inner = r.cos_cutoff + 1e-7), // soft edge of almost no width
        Box::new(|r| r.cos_inner = f32::NAN),            // guarded: no soft edge
        Box::new(|r| (r.cos_phi, r.cos_inner) = (0.97, 0.97)), // exactly at the inner angle
        Box::new(|r| r.exponent = 0.0),
        Box::new(|r| r.exponent = 1e4),
        Box::new(|r| r.dist_sq = 0.0),
        Box::new(|r| r.dist_sq = 1e-20),
        Box::new(|r| r.dist_sq = 1e20),
        Box::new(|r| r.specular = [0.0; 3]),
        Box::new(|r| (r.dist_sq, r.range) = (4.0, 2.0)), // exactly at the range: 0
        Box::new(|r| (r.dist_sq, r.range) = (4.0, 2.0001)),
        Box::new(|r| (r.dist_sq, r.range) = (9.0, 2.0)), // beyond the range
        Box::new(|r| (r.dist_sq, r.range) = (0.0, 1e-3)),
    ];
    for edit in &edits {
        let mut r = b;
        edit(&mut r);
        rows.push(r);
    }
    let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15);
    for _ in 0..4000 {
        let mut r = b;
        r.n = dir(&mut rng);
        r.l = dir(&mut rng);
        r.v = dir(&mut rng);
        r.shininess = [0.0, 1.0, 8.0, 32.0, 128.0, 1000.0][(rng.unit_f32() * 6.0) as usize % 6];
        r.base = rng.unit_f32() * 1.2 - 0.1;
        r.exponent = rng.unit_f32() * 64.0;
        r.x = [rng.unit_f32() * 4.0 - 2.0, rng.unit_f32() * 4.0 - 2.0, rng.unit_f32() * 4.0 - 2.0];
        r.light_position = [rng.unit_f32() * 6.0 - 3.0, rng.unit_f32() * 6.0 - 3.0, rng.unit_f32() * 6.0 - 3.0];
        r.axis = dir(&mut rng);
        r.cos_cutoff = rng.unit_f32();
        r.cos_inner =
            if rng.unit_f32() < 0.3 { r.cos_cutoff } else { r.cos_cutoff + (1.0 - r.cos_cutoff) * rng.unit_f32() };
        r.cos_phi = rng.unit_f32() * 2.0 - 1.0;
        r.dist_sq = rng.unit_f32() * 100.0;
        r.range = if rng.unit_f32() < 0.5 { 0.0 } else { rng.unit_f32() * 8.0 };
        rows.push(r);
    }
    rows
}

fn rust_row(p: &ParityInputRaw) -> ParityOutputRaw {
    let v3 = Vec3::from;
    let (n, l, v) = (v3(p.n), v3(p.l), v3(p.v));
    let material = Material {
        ambient: v3(p.diffuse),
        diffuse: v3(p.diffuse),
        specular: v3(p.specular),
        shininess: p.shininess,
        emissive: Vec3::ZERO,
    };
    let point = lit::point_incident(
        &PointLight { position: v3(p.light_position), radiance: Vec3::splat(10.0), range: p.range },
        v3(p.x),
        n,
    );
    let spot_light = SpotLight {
        position: v3(p.light_position),
        axis: v3(p.axis),
        cos_cutoff: p.cos_cutoff,
        cos_inner: p.cos_inner,
        exponent: p.exponent,
        radiance: Vec3::splat(10.0),
        range: p.range,
    };
    let spot = lit::spot_incident(&spot_light, v3(p.x));
    let unlimited = lit::point_incident_unlimited(
        &PointLight { position: v3(p.light_position), radiance: Vec3::splat(10.0), range: p.range },
        v3(p.x),
        n,
    );
    ParityOutputRaw {
        safe_pow: lit::safe_pow(p.base, p.exponent),
        phong_lobe: lit::phong_lobe(n, l, v, p.shininess),
        blinn_lobe: lit::blinn_lobe(n, l, v, p.shininess),
        spot_cone: lit::spot_cone(p.cos_phi, p.cos_cutoff, p.cos_inner, p.exponent),
        reflectance_phong: lit::reflectance(&material, n, l, v, false).into(),
        inverse_square: lit::inverse_square(p.dist_sq),
        reflectance_blinn: lit::reflectance(&material, n, l, v, true).into(),
        range_window: lit::range_window(p.dist_sq, p.range),
        point_l: point.l.into(),
        _pad1: 0.0,
        point_radiance: point.radiance.into(),
        _pad2: 0.0,
        spot_l: spot.l.into(),
        _pad3: 0.0,
        spot_radiance: spot.radiance.into(),
        _pad4: 0.0,
        point_unlimited_radiance: unlimited.radiance.into(),
        _pad5: 0.0,
    }
}

fn run_on_gpu(rows: &[ParityInputRaw]) -> Vec<ParityOutputRaw> {
    let size = rows.len() * std::mem::size_of::<ParityOutputRaw>();
    let bytes = common::run_compute(&parity_source(), "parity_main", bytemuck::cast_slice(rows), rows.len(), size);
    bytemuck::pod_collect_to_vec(&bytes)
}

fn scalars(o: &ParityOutputRaw) -> Vec<(&'static str, f32)> {
    let mut out = vec![
        ("safe_pow", o.safe_pow),
        ("phong_lobe", o.phong_lobe),
        ("blinn_lobe", o.blinn_lobe),
        ("spot_cone", o.spot_cone),
        ("inverse_square", o.inverse_square),
        ("range_window", o.range_window),
    ];
    for (name, v) in [
        ("reflectance_phong", o.reflectance_phong),
        ("reflectance_blinn", o.reflectance_blinn),
        ("point_l", o.point_l),
        ("point_radiance", o.point_radiance),
        ("spot_l", o.spot_l),
        ("spot_radiance", o.spot_radiance),
        ("point_unlimited_radiance", o.point_unlimited_radiance),
    ] {
        out.extend(v.map(|c| (name, c)));
    }
    out
}

/// The exponent a result's error scales with (1 where no `pow` is involved).
fn pow_exponent(name: &str, p: &ParityInputRaw) -> f32 {
    match name {
        "safe_pow" | "spot_cone" | "spot_radiance" => p.exponent,
        "phong_lobe" | "blinn_lobe" | "reflectance_phong" | "reflectance_blinn" => p.shininess,
        _ => 1.0,
    }
}

#[test]
fn wgsl_lighting_matches_rust() {
    let rows = table();
    let gpu = run_on_gpu(&rows);
    let mut worst: Vec<(f64, String)> = Vec::new();
    let mut failures = Vec::new();
    for (i, (p, g)) in rows.iter().zip(&gpu).enumerate() {
        let r = rust_row(p);
        for ((name, gv), (_, rv)) in scalars(g).into_iter().zip(scalars(&r)) {
            assert!(rv.is_finite(), "row {i} {name}: Rust gives {rv}");
            let e = pow_exponent(name, p).max(1.0) as f64;
            let err = (gv as f64 - rv as f64).abs();
            // Through pow: the f32 base carries a few ulps (6e-8 each) of rounding — Vulkan allows
            // 2 ulps in inversesqrt, so a normalised vector's dot product holds ~4 — which x^e
            // multiplies by e, relative to the result itself; and exp2(y) adds ln 2·|y| ulps of its
            // argument y = log2(result). Bound: 4 ulps·e + 2 ulps·|log2 result| + 1e-6 (measured on
            // lavapipe: 0.5 ulp·e at α = 10⁴, 0.23 ulp·e at 10⁶; SwiftShader up to 2.7 ulps·e).
            // Elsewhere 1e-6 relative to max(|result|, 1).
            let (scale, bound) = if e > 1.0 {
                let log = (rv.abs() as f64).max(1e-38).log2().abs();
                ((rv.abs() as f64).max(1e-30), 2.4e-7 * e + 1.2e-7 * log + 1e-6)
            } else {
                ((rv.abs() as f64).max(1.0), 1e-6)
            };
            let rel = err / scale;
            if e >= 1e6 && rv.abs() > 0.1 {
                eprintln!("row {i} {name}: e = {e:e}, gpu {gv:e} rust {rv:e}, relative {rel:.2e} (bound {bound:.1e})");
            }
            worst.push((rel / (bound / 1e-6), format!("row {i} {name}: gpu {gv:e} rust {rv:e} rel {rel:.2e}")));
            if !gv.is_finite() || rel > bound || (rv == 0.0 && gv != 0.0) {
                failures.push(format!("row {i} {name}: gpu {gv:e} rust {rv:e} (rel {rel:.2e}, bound {bound:.1e})"));
            }
        }
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("{} inputs", rows.len());
    eprintln!("closest to the bound: {}", worst[0].1);
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
}

/// `shaders/shadow.wgsl` as the shaders are built from it: the file the test hook of
/// `shade::shader` (`SHADE_SHADER_DIR`, debug builds) puts in its place where there is one, so
/// `scripts/wgsl_mutants.py` reaches this test too.
fn shadow_wgsl() -> String {
    std::env::var_os("SHADE_SHADER_DIR")
        .and_then(|dir| std::fs::read_to_string(std::path::Path::new(&dir).join("shadow.wgsl")).ok())
        .unwrap_or_else(|| shade::shader::SHADOW_WGSL.to_owned())
}

const SHADOW_PARITY_MAIN: &str = r#"
@group(0) @binding(0) var<storage, read> shadow_inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> shadow_outputs: array<vec4<f32>>;

// Per row, in: (d, resolution), plane, (g, frac), (l, 0), (k, last, 0, 0); out:
// (cube_face(d), receiver_slope(plane, resolution), pcf_weight(k, last, frac)), (facing_light(g, l), 0).
@compute @workgroup_size(64)
fn shadow_parity_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 5u * i + 4u >= arrayLength(&shadow_inputs) {
        return;
    }
    let a = shadow_inputs[5u * i];
    let plane = shadow_inputs[5u * i + 1u];
    let g = shadow_inputs[5u * i + 2u];
    let l = shadow_inputs[5u * i + 3u];
    let k = shadow_inputs[5u * i + 4u];
    let slope = receiver_slope(plane, a.w);
    let weight = pcf_weight(u32(k.x), u32(k.y), g.w);
    shadow_outputs[2u * i] = vec4<f32>(f32(cube_face(a.xyz)), slope, weight);
    shadow_outputs[2u * i + 1u] = vec4<f32>(facing_light(g.xyz, l.xyz), 0.0);
}
"#;

/// The pure functions of `shaders/shadow.wgsl` (cube_face, receiver_slope, pcf_weight,
/// facing_light) against their Rust twins in `src/lighting/shadow.rs`: cube faces at exact
/// ties (edges and corners, where x wins over y over z) and on every side, slopes edge-on,
/// NaN, clamped at ±SHADOW_MAX_SLOPE and free, every PCF weight position, normals facing,
/// perpendicular to and away from the light. Face and facing exactly, slope and weight to
/// 1e-6 · max(|rust|, 1).
#[test]
fn wgsl_shadow_lookup_matches_rust() {
    use glam::{Vec2, Vec4};
    let mut rng = Rng::new(0xD1B5_4A32_D192_ED03);
    let mut signed = move || rng.unit_f32() * 2.0 - 1.0;
    let mut faces: Vec<Vec3> = vec![
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
        Vec3::new(1.0, -1.0, 1.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(0.0, -1.0, -1.0),
        Vec3::new(-2.0, 2.0, -2.0),
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, -3.0),
        Vec3::new(-0.0, 0.0, 1.0),
    ];
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let mut d = Vec3::splat(0.25);
            d[axis] = sign;
            faces.push(d);
        }
    }
    let mut planes = vec![
        Vec4::new(0.3, -0.2, 0.0, 1.0),
        Vec4::new(0.3, -0.2, f32::NAN, 1.0),
        Vec4::new(0.5, 0.5, 1e-6, 0.0),
        Vec4::new(-0.5, 0.25, -1e-6, 0.0),
        Vec4::new(1e-3, -2e-3, 0.5, 0.2),
        Vec4::new(-1e-3, 2e-3, -0.5, 0.2),
    ];
    let weights = [(0, 3, 0.25), (3, 3, 0.25), (1, 3, 0.25), (2, 3, 0.75), (0, 0, 0.5), (0, 1, 0.0), (1, 1, 1.0)];
    let mut facing = vec![
        (Vec3::Y, Vec3::new(0.0, 1.0, 0.0)),
        (Vec3::Y, Vec3::new(0.0, -1.0, 0.0)),
        (Vec3::Y, Vec3::new(1.0, 0.0, 0.0)),
        (Vec3::new(0.6, 0.8, 0.0), Vec3::new(-0.8, 0.6, 0.0)),
    ];
    for _ in 0..200 {
        faces.push(Vec3::new(signed(), signed(), signed()));
        planes.push(Vec4::new(signed(), signed(), signed() * 0.1, signed()));
        facing.push((Vec3::new(signed(), signed(), signed()), Vec3::new(signed(), signed(), signed())));
    }
    let n = faces.len().max(planes.len()).max(facing.len());
    let mut inputs: Vec<[f32; 4]> = Vec::new();
    let mut expected: Vec<(u32, Vec2, f32, Vec3)> = Vec::new();
    for i in 0..n {
        let d = faces[i % faces.len()];
        let resolution = [512.0, 2048.0, 64.0][i % 3];
        let plane = planes[i % planes.len()];
        let (k, last, frac) = weights[i % weights.len()];
        let (g, l) = facing[i % facing.len()];
        inputs.extend([
            [d.x, d.y, d.z, resolution],
            plane.to_array(),
            [g.x, g.y, g.z, frac],
            [l.x, l.y, l.z, 0.0],
            [k as f32, last as f32, 0.0, 0.0],
        ]);
        expected.push((
            lit::cube_face(d),
            lit::receiver_slope(plane, resolution),
            lit::pcf_weight(k, last, frac),
            lit::facing_light(g, l),
        ));
    }
    let source = [shade::shader::library_source(), shadow_wgsl(), SHADOW_PARITY_MAIN.to_owned()].join("\n");
    shade::shader::validate("shadow parity", &source).expect("the shadow parity harness validates");
    let bytes = common::run_compute(&source, "shadow_parity_main", bytemuck::cast_slice(&inputs), n, n * 32);
    let gpu: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
    for (i, (face, slope, weight, facing)) in expected.iter().enumerate() {
        let (out, turned) = (gpu[2 * i], gpu[2 * i + 1]);
        let what = format!("row {i}: inputs {:?}", &inputs[5 * i..5 * i + 5]);
        assert_eq!(out[0], *face as f32, "cube_face, {what}");
        assert!(close(out[1], slope.x) && close(out[2], slope.y), "receiver_slope {:?} vs {slope}, {what}", &out[1..3]);
        assert!(close(out[3], *weight), "pcf_weight {} vs {weight}, {what}", out[3]);
        assert_eq!(Vec3::new(turned[0], turned[1], turned[2]), *facing, "facing_light, {what}");
    }
}

const LOOKUP_PARITY_MAIN: &str = r#"
@group(0) @binding(0) var<storage, read> lookup_inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> lookup_outputs: array<vec4<f32>>;

// Per row, in: the four columns of view_proj, the four of its inverse, (x, resolution),
// (g, texel), (tx, ty, stored, 0); out: (valid, u, v, z), (w, slope, bias),
// (occludes(lookup, tx, ty, stored), 0, 0, 0).
@compute @workgroup_size(64)
fn lookup_parity_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 11u * i + 10u >= arrayLength(&lookup_inputs) {
        return;
    }
    let b = 11u * i;
    let m = mat4x4<f32>(lookup_inputs[b], lookup_inputs[b + 1u], lookup_inputs[b + 2u], lookup_inputs[b + 3u]);
    let inv = mat4x4<f32>(lookup_inputs[b + 4u], lookup_inputs[b + 5u], lookup_inputs[b + 6u], lookup_inputs[b + 7u]);
    let x = lookup_inputs[b + 8u];
    let g = lookup_inputs[b + 9u];
    let t = lookup_inputs[b + 10u];
    let view = ShadowView(m, inv, g.w, x.w, 0u, 0u, vec2<u32>(0u), vec2<u32>(0u));
    let at = shadow_lookup(view, x.xyz, g.xyz);
    lookup_outputs[3u * i] = vec4<f32>(select(0.0, 1.0, at.valid), at.u, at.v, at.z);
    lookup_outputs[3u * i + 1u] = vec4<f32>(at.w, at.slope, at.bias);
    lookup_outputs[3u * i + 2u] = vec4<f32>(select(0.0, 1.0, at.valid && occludes(at, t.x, t.y, t.z)), 0.0, 0.0, 0.0);
}
"#;

/// `shadow_lookup` and `occludes` of `shaders/shadow.wgsl` against their Rust twins: the
/// frustum guard exactly at its bounds and one ulp past them (an identity view, where device
/// coordinates are the point's own, so `|x| = 1`, `z = 0` and `z = 1` are exact), each bound
/// broken alone (a point outside in one coordinate only, half a unit or a whole one past),
/// points behind and at the eye of a perspective (spot) view and random points with random
/// normals around it and an orthographic (directional) one. Validity exactly; depth, w, slope
/// and bias to 1e-5 · max(|rust|, 1), texel coordinates to 1e-5 of the map's side; occlusion
/// exactly, away from its boundary (10⁻⁴ in depth).
#[test]
fn wgsl_shadow_lookup_guards_match_rust() {
    use glam::camera::rh::proj::directx as proj;
    use glam::{Mat4, Vec3};
    use lit::ShadowView;
    let identity =
        ShadowView { view_proj: Mat4::IDENTITY, inverse: Mat4::IDENTITY, texel: 0.01, resolution: 512.0, softness: 0 };
    let eye = Vec3::new(0.5, 4.0, 1.0);
    let look = glam::camera::rh::view::look_at_mat4(eye, Vec3::ZERO, Vec3::Y);
    let spot = proj::perspective(1.2, 1.0, 0.1, 20.0) * look;
    let spot = ShadowView { view_proj: spot, inverse: spot.inverse(), texel: 2e-3, resolution: 1024.0, softness: 0 };
    let sun = proj::orthographic(-3.0, 3.0, -3.0, 3.0, 0.5, 12.0) * look;
    let sun =
        ShadowView { view_proj: sun, inverse: sun.inverse(), texel: 6.0 / 2048.0, resolution: 2048.0, softness: 0 };
    let past = 1.0 + f32::EPSILON;
    let values = [0.25, 1.0, -1.0, past, -past, 1.5, -1.5, 2.0, -2.0];
    let depths = [0.5, 0.0, 1.0, -f32::EPSILON, past, -0.5, 1.5, 2.0];
    let mut rows: Vec<(ShadowView, Vec3, Vec3, [f32; 3])> = Vec::new();
    for &x in &values {
        for &y in &values {
            for &z in &depths {
                rows.push((identity, Vec3::new(x, y, z), Vec3::ZERO, [200.0, 300.0, 0.25]));
            }
        }
    }
    rows.push((spot, eye, Vec3::Y, [0.0; 3]));
    rows.push((spot, eye + Vec3::new(0.0, 1.0, 0.5), Vec3::Y, [0.0; 3]));
    let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15);
    let mut signed = move || rng.unit_f32() * 2.0 - 1.0;
    for k in 0..600 {
        let view = if k % 2 == 0 { spot } else { sun };
        let x = Vec3::new(signed() * 4.0, signed() * 4.0 + 1.0, signed() * 4.0);
        let g = Vec3::new(signed(), signed(), signed()).normalize_or(Vec3::Y);
        let (tx, ty) = ((signed() * 0.5 + 0.5) * view.resolution, (signed() * 0.5 + 0.5) * view.resolution);
        rows.push((view, x, g, [tx, ty, signed() * 0.5 + 0.5]));
    }
    let mut inputs: Vec<[f32; 4]> = Vec::new();
    for (view, x, g, t) in &rows {
        inputs.extend(view.view_proj.to_cols_array_2d());
        inputs.extend(view.inverse.to_cols_array_2d());
        inputs.push([x.x, x.y, x.z, view.resolution]);
        inputs.push([g.x, g.y, g.z, view.texel]);
        inputs.push([t[0], t[1], t[2], 0.0]);
    }
    let n = rows.len();
    let source = [shade::shader::library_source(), shadow_wgsl(), LOOKUP_PARITY_MAIN.to_owned()].join("\n");
    shade::shader::validate("lookup parity", &source).expect("the lookup parity harness validates");
    let bytes = common::run_compute(&source, "lookup_parity_main", bytemuck::cast_slice(&inputs), n, n * 48);
    let gpu: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs().max(1.0);
    let (mut valid, mut invalid, mut occluded) = (0, 0, 0);
    for (i, (view, x, g, t)) in rows.iter().enumerate() {
        let (a, b, c) = (gpu[3 * i], gpu[3 * i + 1], gpu[3 * i + 2]);
        let what = format!("row {i}: x {x}, g {g}, resolution {}", view.resolution);
        let Some(want) = lit::shadow_lookup(view, *x, *g) else {
            assert_eq!(a[0], 0.0, "valid on the GPU only, {what}");
            invalid += 1;
            continue;
        };
        assert_eq!(a[0], 1.0, "valid in Rust only, {what}");
        valid += 1;
        // Texel coordinates: the device coordinates' 1e-5 times the map's side, in texels.
        let texels = |a: f32, b: f32| (a - b).abs() <= 1e-5 * view.resolution;
        assert!(texels(a[1], want.u) && texels(a[2], want.v), "u, v {:?} vs {}, {}, {what}", &a[1..3], want.u, want.v);
        assert!(close(a[3], want.z) && close(b[0], want.w), "z, w {}, {} vs {want:?}, {what}", a[3], b[0]);
        assert!(close(b[1], want.slope.x) && close(b[2], want.slope.y), "slope {:?} vs {want:?}, {what}", &b[1..3]);
        assert!(close(b[3], want.bias), "bias {} vs {}, {what}", b[3], want.bias);
        let z = want.z + want.slope.x * (t[0] - want.u) + want.slope.y * (t[1] - want.v) - want.bias;
        if (z - t[2]).abs() > 1e-4 {
            let occludes = lit::occludes(&want, t[0], t[1], t[2]);
            assert_eq!(c[0], f32::from(u8::from(occludes)), "occludes {t:?}, {what}");
            occluded += usize::from(occludes);
        }
    }
    assert!(valid > 150 && invalid > 300 && occluded > 20, "{valid} valid, {invalid} outside, {occluded} occluded");
}

/// `shaders/fragments/cascades.wgsl` as the shaders are built from it (the test hook's file
/// where there is one, as for [`shadow_wgsl`]).
fn cascades_wgsl() -> String {
    std::env::var_os("SHADE_SHADER_DIR")
        .and_then(|dir| std::fs::read_to_string(std::path::Path::new(&dir).join("fragments/cascades.wgsl")).ok())
        .unwrap_or_else(|| shade::shader::fragments::CASCADES.to_owned())
}

const CASCADE_PARITY_MAIN: &str = r#"
@group(0) @binding(0) var<storage, read> cascade_inputs: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> cascade_outputs: array<vec4<f32>>;

// Per row, in: the four columns of view_proj, (x, resolution), (softness, 0, 0, 0); out:
// (cascade_weight(view, x), 0, 0, 0).
@compute @workgroup_size(64)
fn cascade_parity_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 6u * i + 5u >= arrayLength(&cascade_inputs) {
        return;
    }
    let m = mat4x4<f32>(cascade_inputs[6u * i], cascade_inputs[6u * i + 1u], cascade_inputs[6u * i + 2u],
        cascade_inputs[6u * i + 3u]);
    let x = cascade_inputs[6u * i + 4u];
    let s = cascade_inputs[6u * i + 5u];
    let view = ShadowView(m, m, 0.0, x.w, u32(s.x), 0u, vec2<u32>(0u), vec2<u32>(0u));
    cascade_outputs[i] = vec4<f32>(cascade_weight(view, x.xyz), 0.0, 0.0, 0.0);
}
"#;

/// `cascade_weight` of `shaders/fragments/cascades.wgsl` against its Rust twin, on the long
/// street's four cascade views (and narrow ones with PCF radius 8): points through every
/// cascade's core, its blend band, its filter margin and past it, along both axes and the
/// diagonals, and points before and past its depth range. To 1e-4 (the weight's slope is
/// 1 / (CASCADE_BLEND · core) ≈ 10 per unit of NDC, f32 matrix products differ by ~1e-7).
#[test]
fn wgsl_cascade_weight_matches_rust() {
    use shade::lighting::f32::ShadowView;
    let scene = shade::scene::generate::street(4, 1024);
    let plan = shade::prepare::Prepared::new(&scene, &Default::default(), &shade::plan::Capabilities::CPU)
        .expect("prepares")
        .plan()
        .clone();
    let mut views: Vec<ShadowView> = plan
        .shadows
        .views
        .iter()
        .map(|v| ShadowView {
            view_proj: v.view_proj.as_mat4(),
            inverse: v.inverse.as_mat4(),
            texel: v.texel as f32,
            resolution: v.resolution as f32,
            softness: v.softness,
        })
        .collect();
    let narrow: Vec<ShadowView> = views.iter().map(|v| ShadowView { softness: 8, resolution: 64.0, ..*v }).collect();
    views.extend(narrow);
    let mut inputs: Vec<[f32; 4]> = Vec::new();
    let mut expected = Vec::new();
    for view in &views {
        let inverse = view.view_proj.inverse();
        // NDC points: x and y from the centre past the edge, on the axes and diagonals; z inside,
        // just before 0 and past 1 (outside the depth range).
        for step in 0..=60 {
            let e = step as f32 / 50.0;
            for (dx, dy) in [(1.0, 0.0), (0.0, -1.0), (0.7, 1.0), (-1.0, -0.4)] {
                for z in [0.5f32, -0.01, 1.01, 1.5] {
                    let ndc = glam::Vec4::new(e * dx, e * dy, z, 1.0);
                    let w = inverse * ndc;
                    let x = w.truncate() / w.w;
                    let c = view.view_proj.to_cols_array_2d();
                    inputs.extend(c);
                    inputs.push([x.x, x.y, x.z, view.resolution]);
                    inputs.push([view.softness as f32, 0.0, 0.0, 0.0]);
                    expected.push(lit::cascade_weight(view, x));
                }
            }
        }
    }
    let n = expected.len();
    let source =
        [shade::shader::library_source(), shadow_wgsl(), cascades_wgsl(), CASCADE_PARITY_MAIN.to_owned()].join("\n");
    shade::shader::validate("cascade parity", &source).expect("the cascade parity harness validates");
    let bytes = common::run_compute(&source, "cascade_parity_main", bytemuck::cast_slice(&inputs), n, n * 16);
    let gpu: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
    let (mut inside, mut band, mut outside) = (0, 0, 0);
    for (i, &want) in expected.iter().enumerate() {
        let got = gpu[i][0];
        assert!((got - want).abs() <= 1e-4, "row {i}: gpu {got}, rust {want}, x {:?}", inputs[6 * i + 4]);
        match want {
            1.0 => inside += 1,
            0.0 => outside += 1,
            _ => band += 1,
        }
    }
    assert!(inside > 100 && band > 100 && outside > 100, "{inside} in cores, {band} in bands, {outside} outside");
}
