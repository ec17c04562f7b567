// Lighting parity harness (tests only): evaluates every lighting.wgsl function over
// a table of inputs so tests/lighting_parity.rs can compare them with the Rust twins.

struct ParityInput {
    n: vec3<f32>,
    shininess: f32,
    l: vec3<f32>,
    base: f32,
    v: vec3<f32>,
    exponent: f32,
    x: vec3<f32>,
    cos_cutoff: f32,
    light_position: vec3<f32>,
    cos_phi: f32,
    axis: vec3<f32>,
    dist_sq: f32,
    diffuse: vec3<f32>,
    range: f32,
    specular: vec3<f32>,
    cos_inner: f32,
}

struct ParityOutput {
    safe_pow: f32,
    phong_lobe: f32,
    blinn_lobe: f32,
    spot_cone: f32,
    reflectance_phong: vec3<f32>,
    inverse_square: f32,
    reflectance_blinn: vec3<f32>,
    range_window: f32,
    point_l: vec3<f32>,
    _pad1: f32,
    point_radiance: vec3<f32>,
    _pad2: f32,
    spot_l: vec3<f32>,
    _pad3: f32,
    spot_radiance: vec3<f32>,
    _pad4: f32,
    point_unlimited_radiance: vec3<f32>,
    _pad5: f32,
}

@group(0) @binding(0) var<storage, read> inputs: array<ParityInput>;
@group(0) @binding(1) var<storage, read_write> outputs: array<ParityOutput>;

@compute @workgroup_size(64)
fn parity_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&inputs) {
        return;
    }
    let p = inputs[i];
    let material = Material(p.diffuse, p.shininess, p.diffuse, 0.0, p.specular, 0.0, vec3<f32>(0.0), 0.0);
    var o: ParityOutput;
    o.safe_pow = safe_pow(p.base, p.exponent);
    o.phong_lobe = phong_lobe(p.n, p.l, p.v, p.shininess);
    o.blinn_lobe = blinn_lobe(p.n, p.l, p.v, p.shininess);
    o.spot_cone = spot_cone(p.cos_phi, p.cos_cutoff, p.cos_inner, p.exponent);
    o.reflectance_phong = reflectance(material, p.n, p.l, p.v, false);
    o.reflectance_blinn = reflectance(material, p.n, p.l, p.v, true);
    o.inverse_square = inverse_square(p.dist_sq);
    o.range_window = range_window(p.dist_sq, p.range);
    let point = point_incident(PointLight(p.light_position, p.range, vec3<f32>(10.0), 0u), p.x, p.n);
    o.point_l = point.l;
    o.point_radiance = point.radiance;
    let spot = spot_incident(SpotLight(p.light_position, p.cos_cutoff, p.axis, p.exponent, vec3<f32>(10.0), p.range, p.cos_inner, 0u, 0u, 0.0), p.x);
    o.point_unlimited_radiance = point_incident_unlimited(PointLight(p.light_position, p.range, vec3<f32>(10.0), 0u), p.x, p.n).radiance;
    o.spot_l = spot.l;
    o.spot_radiance = spot.radiance;
    outputs[i] = o;
}
