
// Generated from src/lighting/constants.rs: do not edit.
const MAX_DIRECTIONAL_LIGHTS: u32 = 16u;
const UNIFORM_POINT_LIGHTS: u32 = 128u;
const UNIFORM_SPOT_LIGHTS: u32 = 64u;
const POINT_LIST_VEC4S: u32 = 32u;
const SPOT_LIST_VEC4S: u32 = 16u;
const MAX_RECT_LIGHTS: u32 = 16u;
const MAX_SPHERE_LIGHTS: u32 = 16u;
const MAX_DISC_LIGHTS: u32 = 16u;
const OCTAGON_SCALE: f32 = 1.0539073652554058;
const LTC_MAX_SHININESS: f32 = 10000.0;
const LTC_SHININESS_NODES: u32 = 32u;
const LTC_VIEW_NODES: u32 = 32u;
const LTC_VEC4S: u32 = 2048u;
const MAX_SHADOW_VIEWS: u32 = 256u;
const CASCADE_BLEND: f32 = 0.1;
const SHADOW_NORMAL_OFFSET: f32 = 1.0;
const SHADOW_SLOPE_BIAS: f32 = 0.5;
const SHADOW_DEPTH_BIAS: f32 = 9.5367431640625e-7;
const SHADOW_MAX_SLOPE: f32 = 0.25;
const SOFT_SHADOW_REACH: u32 = 16u;
const SOFT_SHADOW_SEARCH_STEP: u32 = 2u;
const MIN_DIST_SQ: f32 = 1e-12;
const MIN_VEC_LEN_SQ: f32 = 1e-30;
const MAX_RADIANCE: f32 = 65504.0;
const PI: f32 = 3.141592653589793;
const ATAN_POLY: array<f32, 8> = array<f32, 8>(1.0, -0.33331659205, 0.19962706795, -0.13976598326, 0.097942787998, -0.057774212621, 0.023040573143, -0.0043555269538);
const F32_MAX: f32 = 3.4028235e38;

// GPU-layout structs. Each has a Rust twin `<Name>Raw` in src/gpu/layout.rs;
// tests/shader_layout.rs checks sizes and member offsets through naga.

struct Camera {
    view_proj: mat4x4<f32>,
    eye: vec3<f32>,
    directionals: u32,   // directional lights in the frame (the unspecialised baseline's bound)
    ambient: vec3<f32>,  // Σ L_a over ambient lights
    _pad1: f32,
}

struct PointLight {
    position: vec3<f32>,
    range: f32,           // 0 = unlimited
    radiance: vec3<f32>,  // L = colour · intensity
    shadow: u32,          // first of its six shadow views (shadowed lights only)
}

struct SpotLight {
    position: vec3<f32>,
    cos_cutoff: f32,
    axis: vec3<f32>,      // unit, pointing away from the light
    exponent: f32,
    radiance: vec3<f32>,
    range: f32,           // 0 = unlimited
    cos_inner: f32,       // soft edge from here to the cutoff where > cos_cutoff
    shadow: u32,          // its first shadow view (shadowed lights only)
    shadow_cube: u32,     // 1: six views (a cube), 0: one
    _pad0: f32,
}

struct DirectionalLight {
    to_light: vec3<f32>,  // unit, towards the light
    shadow: u32,          // its (first) shadow view (shadowed lights only)
    radiance: vec3<f32>,
    cascades: u32,        // its shadow's cascades from `shadow` on (shadowed lights only)
}

struct Material {
    ambient: vec3<f32>,
    shininess: f32,
    diffuse: vec3<f32>,
    _pad0: f32,
    specular: vec3<f32>,
    _pad1: f32,
    emissive: vec3<f32>,
    _pad2: f32,
}

struct Object {
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,  // inverse transpose of model's upper 3×3
    material: Material,
    surface: vec4<f32>,          // x: opacity, y: alpha cutoff
    eye_object: vec4<f32>,       // xyz: the eye in object space, w: sphere radius (ray-cast spheres)
    light_counts: vec4<u32>,     // x, y: point and spot lights this object evaluates; z, w: how many cast shadows
    point_lights: array<vec4<u32>, POINT_LIST_VEC4S>,  // indices into lights.points, 4 a slot
    spot_lights: array<vec4<u32>, SPOT_LIST_VEC4S>,    // indices into lights.spots
}

// One shadow map: a depth view rendered from a light (see src/lighting/shadow.rs).
struct ShadowView {
    view_proj: mat4x4<f32>,  // world → clip, depth in [0, 1]
    inverse: mat4x4<f32>,    // clip → world
    texel: f32,              // world size of a texel per unit of clip w
    resolution: f32,         // map side in texels
    softness: u32,           // PCF radius r in texels
    layer: u32,              // the atlas layer holding its map
    origin: vec2<u32>,       // its map's first texel in the layer (column, row)
    _pad0: vec2<u32>,
}

struct ShadowViews {
    views: array<ShadowView, MAX_SHADOW_VIEWS>,
}

// Incident light at a point: unit direction towards the light and attenuated radiance.
struct Incident {
    l: vec3<f32>,
    radiance: vec3<f32>,
}

// The lighting maths: pure functions, each the twin of the function of the same
// name in src/lighting/maths.rs (same arguments, same order, same guards).
// tests/lighting_parity.rs runs both over one table of inputs.

// max(base, 0)^e with 0^0 = 1; pow of a non-positive base is never evaluated.
fn safe_pow(base: f32, e: f32) -> f32 {
    // Guards shininess 0 and spot exponent 0: 0^0 = 1.
    if e == 0.0 {
        return 1.0;
    }
    // Guards pow of a negative or zero base (exp2(e·log2(base)) is undefined there).
    if base <= 0.0 {
        return 0.0;
    }
    return pow(base, e);
}

// v / |v|, or fallback where |v|² is below MIN_VEC_LEN_SQ, NaN or infinite.
fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let len_sq = dot(v, v);
    // Guards zero, tiny and NaN vectors (zero-length normals, light at the point).
    if !(len_sq >= MIN_VEC_LEN_SQ) || !(len_sq <= F32_MAX) {
        return fallback;
    }
    return v / sqrt(len_sq);
}

// r = 2(n·l)n − l
fn reflect_about(n: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    return n * (2.0 * dot(n, l)) - l;
}

// Phong lobe max(v·r, 0)^α.
fn phong_lobe(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    return safe_pow(dot(v, reflect_about(n, l)), shininess);
}

// Blinn-Phong lobe max(n·h, 0)^α, h = (l + v)/|l + v|.
fn blinn_lobe(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    // Guards l = −v: h falls back to n.
    let h = normalize_or(l + v, n);
    return safe_pow(dot(n, h), shininess);
}

// R_d max(n·l, 0) + [n·l > 0] R_s lobe(n, l, v, α)
fn reflectance(material: Material, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, blinn: bool) -> vec3<f32> {
    let n_dot_l = dot(n, l);
    // Guards light behind the surface: no diffuse and no specular.
    if !(n_dot_l > 0.0) {
        return vec3<f32>(0.0);
    }
    var lobe: f32;
    if blinn {
        lobe = blinn_lobe(n, l, v, material.shininess);
    } else {
        lobe = phong_lobe(n, l, v, material.shininess);
    }
    return material.diffuse * n_dot_l + material.specular * lobe;
}

// Lambert term alone, for materials without specular: R_d max(n·l, 0).
fn lambert(material: Material, n: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    let n_dot_l = dot(n, l);
    // Guards light behind the surface (and NaN): exactly 0, as in `reflectance`.
    if !(n_dot_l > 0.0) {
        return vec3<f32>(0.0);
    }
    return material.diffuse * n_dot_l;
}

// 1 / max(d², MIN_DIST_SQ)
fn inverse_square(dist_sq: f32) -> f32 {
    // Guards a light at the shaded point: d² → 0 would give +inf.
    return 1.0 / max(dist_sq, MIN_DIST_SQ);
}

// Smooth range window clamp(1 − (d²/range²)², 0, 1)²: exactly 0 from d = range on;
// 1 everywhere for range = 0 (unlimited).
fn range_window(dist_sq: f32, range: f32) -> f32 {
    if range <= 0.0 {
        return 1.0;
    }
    let q = dist_sq / (range * range);
    let w = clamp(1.0 - q * q, 0.0, 1.0);
    return w * w;
}

// t² with t = clamp((cos φ − cos_cutoff) / (cos_inner − cos_cutoff), 0, 1) where
// cos_inner > cos_cutoff, else 1 (a hard edge).
fn spot_edge(cos_phi: f32, cos_cutoff: f32, cos_inner: f32) -> f32 {
    // Guards an inner angle at or beyond the cutoff (and NaN).
    if !(cos_inner > cos_cutoff) {
        return 1.0;
    }
    let t = clamp((cos_phi - cos_cutoff) / (cos_inner - cos_cutoff), 0.0, 1.0);
    return t * t;
}

// cos^e φ · spot_edge where cos φ ≥ cos_cutoff (the cone is closed), else 0.
fn spot_cone(cos_phi: f32, cos_cutoff: f32, cos_inner: f32, exponent: f32) -> f32 {
    if cos_phi < cos_cutoff {
        return 0.0;
    }
    return safe_pow(cos_phi, exponent) * spot_edge(cos_phi, cos_cutoff, cos_inner);
}

// l(x) = w(d) L / d²
fn point_incident(light: PointLight, x: vec3<f32>, n: vec3<f32>) -> Incident {
    let to_light = light.position - x;
    let dist_sq = dot(to_light, to_light);
    // Guards a light at the shaded point: l falls back to n.
    let l = normalize_or(to_light, n);
    return Incident(l, light.radiance * (range_window(dist_sq, light.range) * inverse_square(dist_sq)));
}

// l(x) = L / d² for a light without a range: point_incident with range 0, bit for bit.
fn point_incident_unlimited(light: PointLight, x: vec3<f32>, n: vec3<f32>) -> Incident {
    let to_light = light.position - x;
    let dist_sq = dot(to_light, to_light);
    // Guards a light at the shaded point: l falls back to n.
    let l = normalize_or(to_light, n);
    return Incident(l, light.radiance * inverse_square(dist_sq));
}

// l(x) = w(d) cos^e(φ) L / d² inside the cone, 0 outside.
fn spot_incident(light: SpotLight, x: vec3<f32>) -> Incident {
    let to_light = light.position - x;
    let dist_sq = dot(to_light, to_light);
    // Guards a light at the shaded point: l falls back to the axis.
    let l = normalize_or(to_light, -light.axis);
    let cone = spot_cone(-dot(l, light.axis), light.cos_cutoff, light.cos_inner, light.exponent);
    let falloff = cone * range_window(dist_sq, light.range) * inverse_square(dist_sq);
    return Incident(l, light.radiance * falloff);
}

// l(x) = L, no falloff.
fn directional_incident(light: DirectionalLight) -> Incident {
    return Incident(light.to_light, light.radiance);
}

// Incident light scaled by its visibility V ∈ [0, 1]: (l, V · radiance).
fn shadowed(incident: Incident, visibility: f32) -> Incident {
    return Incident(incident.l, incident.radiance * visibility);
}

// Whether a light's visibility can change the sum: it delivers radiance and n·l > 0.
fn needs_visibility(incident: Incident, n: vec3<f32>) -> bool {
    return dot(n, incident.l) > 0.0 && any(incident.radiance != vec3<f32>(0.0));
}

// One light's contribution: radiance ⊙ reflectance.
fn accumulate(material: Material, incident: Incident, n: vec3<f32>, v: vec3<f32>, blinn: bool) -> vec3<f32> {
    return scale_radiance(incident.radiance, reflectance(material, n, incident.l, v, blinn));
}

// One light's diffuse-only contribution: radiance ⊙ lambert.
fn accumulate_diffuse(material: Material, incident: Incident, n: vec3<f32>) -> vec3<f32> {
    return scale_radiance(incident.radiance, lambert(material, n, incident.l));
}

// radiance ⊙ factor, exactly 0 where a factor component is 0.
fn scale_radiance(radiance: vec3<f32>, factor: vec3<f32>) -> vec3<f32> {
    // Guards lights so bright that radiance overflows to +inf: inf · 0 would be NaN.
    return select(radiance * factor, vec3<f32>(0.0), factor == vec3<f32>(0.0));
}

// Clamps outgoing radiance to [0, MAX_RADIANCE] (the largest finite f16).
fn clamp_radiance(c: vec3<f32>) -> vec3<f32> {
    // Guards overflow (+inf) from extreme lights, and f16 targets that would store inf.
    return min(max(c, vec3<f32>(0.0)), vec3<f32>(MAX_RADIANCE));
}


// Generated by src/shader/specialize.rs for one feature set.
// point lights 1, spot lights 1, directional lights 1, rect lights 0, sphere lights 0, disc lights 0, ambient yes, specular yes (Phong), emission yes, shading per-pixel, textures no, vertex colours no, alpha opaque, shadows none, MSAA 4x, uniform light arrays, per-object light lists
// Variant { gouraud: true, base_texture: false, emissive_texture: false, vertex_colors: false, alpha: Opaque, cull_back: false, raycast: false, light_arrays: false }
const GOURAUD: bool = true;
const ALPHA_BLEND: bool = false;

struct Lights {
    points: array<PointLight, UNIFORM_POINT_LIGHTS>,
    spots: array<SpotLight, UNIFORM_SPOT_LIGHTS>,
    directionals: array<DirectionalLight, MAX_DIRECTIONAL_LIGHTS>,
}
@group(0) @binding(1) var<uniform> lights: Lights;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

fn pass_attributes(in: VertexIn, out: ptr<function, VertexOut>) {
}

fn vertex_material(in: VertexIn) -> Material {
    var m = object.material;
    return m;
}

fn surface(in: VertexOut) -> Surface {
    var s = Surface(object.material, object.surface.x, vec3<f32>(1.0), vec3<f32>(0.0));
    return s;
}

// Opaque and blended draws discard nothing.
fn alpha_test(alpha: f32) {}

// Without shadowed lights no lookup needs the triangle's plane: no derivatives are taken.
fn surface_derivative(world: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}

fn geometric_normal(d: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return n;
}

// I = E + R_a Σ L_a + Σ_lights att L (R_d max(n·l,0) + [n·l>0] R_s lobe); twin of `shade` in Rust.
fn shade(material: Material, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, g: vec3<f32>) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    sum += material.emissive;
    sum += scale_radiance(camera.ambient, material.ambient);
    for (var i = 0u; i < 1u; i++) {
        let light = lights.points[i];
        sum += accumulate(material, point_incident_unlimited(light, x, n), n, v, false);
    }
    for (var k = 0u; k < min(object.light_counts.y, 1u); k++) {
        let i = object.spot_lights[k / 4u][k % 4u];
        let light = lights.spots[i];
        sum += accumulate(material, spot_incident(light, x), n, v, false);
    }
    for (var i = 0u; i < 1u; i++) {
        let light = lights.directionals[i];
        sum += accumulate(material, directional_incident(light), n, v, false);
    }
    return clamp_radiance(sum);
}

// Forward pass: bindings and entry points. Generated per feature set and variant by
// src/shader/specialize.rs: the feature constants (GOURAUD, ALPHA_BLEND, light counts), the
// light arrays' struct and binding (uniform, or storage past the uniform capacity), the
// cluster lookup (clustered scenes), the vertex interface, `surface`, `alpha_test` (a discard
// only for masked draws), `vertex_material` and `shade` (with `surface_derivative` and
// `geometric_normal`, the triangle's plane normal for shadow lookups), so the shader holds
// code only for what the scene and the object use.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(1) @binding(0) var<uniform> object: Object;

// The material at a fragment after texturing, its alpha, and (Gouraud) the factor on the
// interpolated colour and the emission added to it (textured Gouraud surfaces).
struct Surface {
    material: Material,
    alpha: f32,
    factor: vec3<f32>,
    emission: vec3<f32>,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world = object.model * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = object.normal_matrix * in.normal;
    out.color = vec3<f32>(0.0);
    pass_attributes(in, &out);
    if GOURAUD {
        let v = normalize_or(camera.eye - out.world_pos, vec3<f32>(0.0, 0.0, 1.0));
        var n = normalize_or(out.normal, v);
        // Two-sided per vertex: the normal is turned towards the viewer.
        if dot(n, v) < 0.0 {
            n = -n;
        }
        // Shadows per vertex take the vertex normal for the receiver plane.
        out.color = shade(vertex_material(in), out.world_pos, n, v, n);
    }
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow (a no-op without shadowed lights).
    let dg = surface_derivative(in.world_pos);
    let s = surface(in);
    alpha_test(s.alpha);
    // Opaque and masked surfaces cover fully; blended ones carry their alpha to the blender.
    let alpha = select(1.0, s.alpha, ALPHA_BLEND);
    if GOURAUD {
        return vec4<f32>(in.color * s.factor + s.emission, alpha);
    }
    let v = normalize_or(camera.eye - in.world_pos, vec3<f32>(0.0, 0.0, 1.0));
    // Guards zero or NaN interpolated normals: fall back to facing the viewer.
    var n = normalize_or(in.normal, v);
    // Two-sided lighting: back faces are lit as seen from the viewer's side.
    if !front {
        n = -n;
    }
    return vec4<f32>(shade(s.material, in.world_pos, n, v, geometric_normal(dg, n)), alpha);
}

