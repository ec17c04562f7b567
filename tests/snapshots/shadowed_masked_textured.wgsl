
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

// Shadow-map lookups: cube_face, receiver_slope, pcf_weight, facing_light, shadow_lookup,
// occludes, view_visibility, stored_distance, soft_visibility, soft_distance, soft_radius, soft_quad, filter_quad,
// quad_extent and quad_distance (its edges written out with perp_dot and edge_inside) are twins of
// those of the same name in src/lighting/shadow.rs (which documents the method); the rest read
// this frame's maps.
// Included only in shaders whose feature set has shadowed lights. The views are read from a
// read-only storage buffer, not a uniform: lavapipe (Mesa 22.3.6) crashes in its draw path
// (stack smashing, or SIGSEGV) when a uniform array of these structs is indexed dynamically
// by a Gouraud vertex shader or a ray-cast sphere's fragment shader.

@group(0) @binding(2) var<storage, read> shadow_views: ShadowViews;
@group(0) @binding(3) var shadow_maps: texture_depth_2d_array;

// The cube face direction d falls in: +X, −X, +Y, −Y, +Z, −Z (ties: x, then y).
fn cube_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return select(1u, 0u, d.x >= 0.0);
    }
    if a.y >= a.z {
        return select(3u, 2u, d.y >= 0.0);
    }
    return select(5u, 4u, d.z >= 0.0);
}

// Depth slope per texel (u right, v down) of a device-space plane, limited to ±SHADOW_MAX_SLOPE.
fn receiver_slope(plane: vec4<f32>, resolution: f32) -> vec2<f32> {
    // Guards a plane seen edge-on by the light (c = 0) and NaN: no slope.
    if !(abs(plane.z) > 0.0) {
        return vec2<f32>(0.0);
    }
    let s = vec2<f32>(-plane.x, plane.y) * (2.0 / resolution);
    let limit = abs(plane.z) * SHADOW_MAX_SLOPE;
    return clamp(s, vec2<f32>(-limit), vec2<f32>(limit)) / plane.z;
}

// Weight of column (or row) k of the last + 1 a PCF footprint reads: 1 − frac, 1s, frac.
fn pcf_weight(k: u32, last: u32, frac: f32) -> f32 {
    if k == 0u {
        return 1.0 - frac;
    }
    if k == last {
        return frac;
    }
    return 1.0;
}

// The geometric normal g turned to face the light direction l.
fn facing_light(g: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    return select(g, -g, dot(g, l) < 0.0);
}

// Where a lookup of x (geometric normal g facing the light) reads a view (`valid` false
// behind a perspective view or outside its frustum): texel coordinates, device depth, clip w,
// receiver-plane slope and bias.
struct Lookup {
    valid: bool,
    u: f32,
    v: f32,
    z: f32,
    w: f32,
    slope: vec2<f32>,
    bias: f32,
}

// Whether `stored`, the depth at texel (tx, ty), occludes the receiver plane there.
fn occludes(at: Lookup, tx: f32, ty: f32, stored: f32) -> bool {
    let z = at.z + at.slope.x * (tx - at.u) + at.slope.y * (ty - at.v);
    return !(z - at.bias <= stored);
}

fn shadow_lookup(view: ShadowView, x: vec3<f32>, g: vec3<f32>) -> Lookup {
    var out = Lookup(false, 0.0, 0.0, 0.0, 0.0, vec2<f32>(0.0), 0.0);
    let w = (view.view_proj * vec4<f32>(x, 1.0)).w;
    // Guards points behind a perspective view or at its eye: no map covers them.
    if !(w > 0.0) {
        return out;
    }
    let p = x + g * (SHADOW_NORMAL_OFFSET * view.texel * w);
    let clip = view.view_proj * vec4<f32>(p, 1.0);
    let ndc = clip.xyz / clip.w;
    // Outside the view's frustum: nothing is known to occlude it.
    if !(clip.w > 0.0 && abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0 && ndc.z >= 0.0 && ndc.z <= 1.0) {
        return out;
    }
    let res = view.resolution;
    out.slope = receiver_slope(vec4<f32>(g, -dot(g, p)) * view.inverse, res);
    out.bias = SHADOW_DEPTH_BIAS + SHADOW_SLOPE_BIAS * (abs(out.slope.x) + abs(out.slope.y));
    out.u = (ndc.x * 0.5 + 0.5) * res - 0.5;
    out.v = (0.5 - ndc.y * 0.5) * res - 0.5;
    out.z = ndc.z;
    out.w = clip.w;
    out.valid = true;
    return out;
}

// The stored depth at texel (tx, ty) of a view, clamped to its map, read at its atlas tile.
fn stored_depth(view: ShadowView, tx: f32, ty: f32) -> f32 {
    let texel = vec2<i32>(clamp(vec2<f32>(tx, ty), vec2<f32>(0.0), vec2<f32>(view.resolution - 1.0)));
    return textureLoad(shadow_maps, texel + vec2<i32>(view.origin), i32(view.layer), 0);
}

// Visibility at x (geometric normal g facing the light) in shadow view `index`: 1 − the
// PCF mean of [z_plane − bias > z_stored] (occluded taps); exactly 1 unoccluded or outside.
// Texels are clamped to the view's map, then read at its tile of the atlas.
fn view_visibility(index: u32, x: vec3<f32>, g: vec3<f32>) -> f32 {
    let view = shadow_views.views[index];
    let at = shadow_lookup(view, x, g);
    if !at.valid {
        return 1.0;
    }
    let u0 = floor(at.u);
    let v0 = floor(at.v);
    let r = view.softness;
    let last = 2u * r + 1u;
    var occluded = 0.0;
    for (var j = 0u; j <= last; j++) {
        let ty = v0 - f32(r) + f32(j);
        let wy = pcf_weight(j, last, at.v - v0);
        for (var i = 0u; i <= last; i++) {
            let tx = u0 - f32(r) + f32(i);
            if occludes(at, tx, ty, stored_depth(view, tx, ty)) {
                occluded += pcf_weight(i, last, at.u - u0) * wy;
            }
        }
    }
    // Summing the occluded weight keeps a fully lit point at exactly 1.
    let taps = f32(2u * r + 1u);
    return max(1.0 - occluded / (taps * taps), 0.0);
}

// The clip w of the point stored at texel (tx, ty) with device depth z: 1 / (P⁻¹ ndc).w.
fn stored_distance(view: ShadowView, tx: f32, ty: f32, z: f32) -> f32 {
    let res = view.resolution;
    let ndc = vec4<f32>(((tx + 0.5) / res - 0.5) * 2.0, (0.5 - (ty + 0.5) / res) * 2.0, z, 1.0);
    return 1.0 / (view.inverse * ndc).w;
}

// An area light as its soft shadow sees it: a sphere (radius > 0) or a rect (radius 0,
// corners centre ± half_width ± half_height), or (round) the disc inscribed in that rect.
// A value, never in a buffer.
struct SoftLight {
    centre: vec3<f32>,
    radius: f32,
    half_width: vec3<f32>,
    half_height: vec3<f32>,
    round: bool,
}

// An area light's visibility at x in shadow view `index` (a face of its cube): percentage-
// closer soft shadows (blocker search inside the light's shape at each blocker's depth, then a
// filter that shape at the mean blocker depth: a sphere's disc, a rect's quad).
fn soft_visibility(index: u32, x: vec3<f32>, g: vec3<f32>, light: SoftLight) -> f32 {
    let view = shadow_views.views[index];
    let at = shadow_lookup(view, x, g);
    if !at.valid {
        return 1.0;
    }
    let u0 = round(at.u);
    let v0 = round(at.v);
    let reach = max(f32(view.softness), 0.5);
    let cone = light.radius / view.texel;
    let quad = soft_quad(view, at, x, g, light);
    let step = f32(SOFT_SHADOW_SEARCH_STEP);
    let taps = i32(view.softness / SOFT_SHADOW_SEARCH_STEP);
    // Blockers inside their depth's shape (count, Σ w_b), and within a tap's spacing of it.
    var inside = vec2<f32>(0.0);
    var near = vec2<f32>(0.0);
    for (var j = -taps; j <= taps; j++) {
        let ty = v0 + f32(j) * step;
        for (var i = -taps; i <= taps; i++) {
            let tx = u0 + f32(i) * step;
            let stored = stored_depth(view, tx, ty);
            if !occludes(at, tx, ty, stored) {
                continue;
            }
            let wb = stored_distance(view, tx, ty, stored);
            // Only a blocker between the light and x counts (the receiver plane may pass behind x).
            if !(wb < at.w) {
                continue;
            }
            let d = vec2<f32>(tx - at.u, ty - at.v);
            let kb = (at.w - wb) / (at.w * wb);
            let e = soft_distance(light, quad, cone * kb, kb, d);
            if e >= 0.0 {
                // Weighted towards the line of sight to the light's centre.
                let central = 1.0 - min(soft_radius(light, quad, cone * kb, kb, d), 1.0);
                inside += vec2<f32>(1.0, wb) * (central * central + 1e-3);
            } else if e >= -step {
                near += vec2<f32>(1.0, wb);
            }
        }
    }
    let found = select(near, inside, inside.x > 0.0);
    // Guards receivers no blocker can shade: fully lit, exactly.
    if !(found.x > 0.0) {
        return 1.0;
    }
    let wb = found.y / found.x;
    let k = (at.w - wb) / (at.w * wb);
    let h = clamp(cone * k, 0.5, reach);
    let kernel = filter_quad(quad, k, reach);
    let m = i32(ceil(select(quad_extent(kernel), h, light.radius > 0.0) + 1.0));
    var total = 0.0;
    var occluded = 0.0;
    for (var j = -m; j <= m; j++) {
        let ty = v0 + f32(j);
        for (var i = -m; i <= m; i++) {
            let tx = u0 + f32(i);
            let e = soft_distance(light, kernel, h, 1.0, vec2<f32>(tx - at.u, ty - at.v));
            let weight = clamp(e + 0.5, 0.0, 1.0);
            if weight > 0.0 {
                total += weight;
                if occludes(at, tx, ty, stored_depth(view, tx, ty)) {
                    occluded += weight;
                }
            }
        }
    }
    // Guards a filter that covers no texel centre: the nearest texel's own comparison.
    if !(total > 0.0) {
        return select(1.0, 0.0, occludes(at, u0, v0, stored_depth(view, u0, v0)));
    }
    return max(1.0 - occluded / total, 0.0);
}

// How far (texels) offset d lies inside the light's shape scaled to a depth: a sphere's disc of
// radius radius_k, a rect's quad scaled by k, a disc's ellipse inscribed in it.
fn soft_distance(light: SoftLight, quad: array<vec2<f32>, 4>, radius_k: f32, k: f32, d: vec2<f32>) -> f32 {
    if light.radius > 0.0 {
        return radius_k - length(d);
    }
    let scaled = array<vec2<f32>, 4>(quad[0] * k, quad[1] * k, quad[2] * k, quad[3] * k);
    if light.round {
        return ellipse_distance(scaled, d);
    }
    return quad_distance(scaled, d);
}

// (s, t, det): d as c + s W + t H of the quad's centre and half-axes, det = W × H; s = t = 0
// where det = 0 (seen edge-on).
fn quad_coordinates(quad: array<vec2<f32>, 4>, d: vec2<f32>) -> vec3<f32> {
    let c = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
    let w = (quad[2] + quad[3] - quad[0] - quad[1]) * 0.25;
    let h = (quad[1] + quad[2] - quad[0] - quad[3]) * 0.25;
    let det = w.x * h.y - w.y * h.x;
    // Guards a shape seen edge-on (no area).
    if !(abs(det) > 0.0) {
        return vec3<f32>(0.0);
    }
    let r = d - c;
    return vec3<f32>((r.x * h.y - r.y * h.x) / det, (w.x * r.y - w.y * r.x) / det, det);
}

// How far (texels) d lies inside the ellipse inscribed in quad, along the line from its centre:
// (1 − ρ) |d − c| / ρ, ρ = √(s² + t²); the smaller half-axis at the centre; seen edge-on, minus
// the distance from the centre.
fn ellipse_distance(quad: array<vec2<f32>, 4>, d: vec2<f32>) -> f32 {
    let q = quad_coordinates(quad, d);
    let r = length(d - (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25);
    if q.z == 0.0 {
        return -r;
    }
    let rho = length(q.xy);
    if rho > 0.0 {
        return (1.0 - rho) * r / rho;
    }
    let w = (quad[2] + quad[3] - quad[0] - quad[1]) * 0.25;
    let h = (quad[1] + quad[2] - quad[0] - quad[3]) * 0.25;
    return min(length(w), length(h));
}

// Where offset d lies in the light's shape scaled to a depth, as a fraction of its size (1 on
// its edge): a sphere's |d| / radius_k; a rect's max(|s|, |t|) of d / k's quad_coordinates, a
// disc's √(s² + t²).
fn soft_radius(light: SoftLight, quad: array<vec2<f32>, 4>, radius_k: f32, k: f32, d: vec2<f32>) -> f32 {
    if light.radius > 0.0 {
        return length(d) / radius_k;
    }
    let q = quad_coordinates(quad, d / k);
    // Guards a shape seen edge-on (no area): every offset is at its edge.
    if q.z == 0.0 {
        return 1.0;
    }
    if light.round {
        return length(q.xy);
    }
    return max(abs(q.x), abs(q.y));
}

// A rect light's shape in texels per unit of k_b (zeros for a sphere): its corners moved along the
// lines from the lookup point to them to half the receiver's clip w, projected, over that k = 1/w.
fn soft_quad(view: ShadowView, at: Lookup, x: vec3<f32>, g: vec3<f32>, light: SoftLight) -> array<vec2<f32>, 4> {
    var quad = array<vec2<f32>, 4>(vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0));
    if light.radius > 0.0 {
        return quad;
    }
    let p = x + g * (SHADOW_NORMAL_OFFSET * view.texel * (view.view_proj * vec4<f32>(x, 1.0)).w);
    let w = light.half_width;
    let h = light.half_height;
    let corners = array<vec3<f32>, 4>(light.centre - w - h, light.centre - w + h, light.centre + w + h, light.centre + w - h);
    let res = view.resolution;
    for (var k = 0u; k < 4u; k++) {
        let c = corners[k];
        let wc = (view.view_proj * vec4<f32>(c, 1.0)).w;
        // Guards a corner at or past the receiver's depth: the line meets that depth at p itself.
        let s = select(0.0, min(0.5 * at.w / (at.w - wc), 1.0), at.w - wc > 0.0);
        let clip = view.view_proj * vec4<f32>(p + (c - p) * s, 1.0);
        let ndc = clip.xyz / clip.w;
        let offset = vec2<f32>((ndc.x * 0.5 + 0.5) * res - 0.5 - at.u, (0.5 - ndc.y * 0.5) * res - 0.5 - at.v);
        // Over the k of the depth it reached: w/2, or the corner's own where it is nearer.
        let wq = at.w + (wc - at.w) * s;
        quad[k] = select(vec2<f32>(0.0), offset * (at.w * wq / (at.w - wq)), at.w - wq > 0.0);
    }
    return quad;
}

// The rect's filter: quad scaled by k, corners clamped to reach texels along each axis of the
// map, grown about the lookup to ½ texel where smaller.
fn filter_quad(quad: array<vec2<f32>, 4>, k: f32, reach: f32) -> array<vec2<f32>, 4> {
    var kernel: array<vec2<f32>, 4>;
    for (var i = 0u; i < 4u; i++) {
        kernel[i] = clamp(quad[i] * k, vec2<f32>(-reach), vec2<f32>(reach));
    }
    let extent = quad_extent(kernel);
    // Guards a quad collapsed onto the lookup (and NaN): left as it is.
    if !(extent > 0.0 && extent < 0.5) {
        return kernel;
    }
    for (var i = 0u; i < 4u; i++) {
        kernel[i] = kernel[i] * (0.5 / extent);
    }
    return kernel;
}

// How far a quad's corners reach from the lookup along either axis of the map (texels).
fn quad_extent(quad: array<vec2<f32>, 4>) -> f32 {
    let a = max(abs(quad[0]), abs(quad[1]));
    let b = max(abs(quad[2]), abs(quad[3]));
    let c = max(a, b);
    return max(c.x, c.y);
}

// The least signed distance of d inside a quad's edges (either winding; an edge of length 0
// bounds nothing): positive inside.
fn quad_distance(quad: array<vec2<f32>, 4>, d: vec2<f32>) -> f32 {
    // The edges written out, not looped: no loop iterations (llvmpipe counts them, all loops together).
    let area = ((perp_dot(quad[0], quad[1]) + perp_dot(quad[1], quad[2])) + perp_dot(quad[2], quad[3])) + perp_dot(quad[3], quad[0]);
    let winding = select(1.0, -1.0, area < 0.0);
    let inside = min(edge_inside(quad[0], quad[1], d, winding), edge_inside(quad[1], quad[2], d, winding));
    return min(min(inside, edge_inside(quad[2], quad[3], d, winding)), edge_inside(quad[3], quad[0], d, winding));
}

// a.x b.y − a.y b.x.
fn perp_dot(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.y - a.y * b.x;
}

// How far d lies inside the edge a → b of a quad of this winding (the f32 maximum for an edge of
// length 0: it bounds nothing).
fn edge_inside(a: vec2<f32>, b: vec2<f32>, d: vec2<f32>, winding: f32) -> f32 {
    let e = b - a;
    let length_e = length(e);
    if !(length_e > 0.0) {
        return 3.4028234e38;
    }
    let r = d - a;
    return winding * (e.x * r.y - e.y * r.x) / length_e;
}

// A shadowed area light's contribution `c` (not 0) scaled by its soft visibility from its view
// (`first`), or its cube's face x falls in.
fn soft_shadowed(light: SoftLight, cube: bool, first: u32, c: vec3<f32>, x: vec3<f32>, g: vec3<f32>) -> vec3<f32> {
    let view = first + select(0u, cube_face(x - light.centre), cube);
    let l = normalize_or(light.centre - x, g);
    return c * soft_visibility(view, x, facing_light(g, l), light);
}

// A shadowed point light's incident light: its visibility from the cube face x falls in.
fn point_shadowed(light: PointLight, incident: Incident, x: vec3<f32>, n: vec3<f32>, g: vec3<f32>) -> Incident {
    // Guards lookups that cannot change the sum (no light arrives, or it is behind): V = 1.
    if !needs_visibility(incident, n) {
        return incident;
    }
    let view = light.shadow + cube_face(x - light.position);
    return shadowed(incident, view_visibility(view, x, facing_light(g, incident.l)));
}

// A shadowed spot light's incident light: from its one view, or its cube's face.
fn spot_shadowed(light: SpotLight, incident: Incident, x: vec3<f32>, n: vec3<f32>, g: vec3<f32>) -> Incident {
    if !needs_visibility(incident, n) {
        return incident;
    }
    let face = select(0u, cube_face(x - light.position), light.shadow_cube != 0u);
    return shadowed(incident, view_visibility(light.shadow + face, x, facing_light(g, incident.l)));
}

// A shadowed directional light's incident light.
fn directional_shadowed(
    light: DirectionalLight,
    incident: Incident,
    x: vec3<f32>,
    n: vec3<f32>,
    g: vec3<f32>,
) -> Incident {
    if !needs_visibility(incident, n) {
        return incident;
    }
    return shadowed(incident, view_visibility(light.shadow, x, facing_light(g, incident.l)));
}

// Generated by src/shader/specialize.rs for one feature set.
// point lights 2, spot lights 2, directional lights 1, rect lights 0, sphere lights 0, disc lights 0, ambient yes, specular yes (Phong), emission no, shading per-pixel, textures no, vertex colours no, alpha opaque, shadows 1 point, 1 spot, 1 directional, MSAA 4x, uniform light arrays, per-object light lists
// Variant { gouraud: false, base_texture: true, emissive_texture: false, vertex_colors: false, alpha: Mask, cull_back: false, raycast: false, light_arrays: false }
const GOURAUD: bool = false;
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
    @location(2) uv: vec2<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
}

fn pass_attributes(in: VertexIn, out: ptr<function, VertexOut>) {
    (*out).uv = in.uv;
}
// The base colour texture (variants that sample it).
@group(2) @binding(0) var base_texture: texture_2d<f32>;
@group(2) @binding(1) var base_sampler: sampler;

fn vertex_material(in: VertexIn) -> Material {
    var m = object.material;
    return m;
}

fn surface(in: VertexOut) -> Surface {
    var s = Surface(object.material, object.surface.x, vec3<f32>(1.0), vec3<f32>(0.0));
    let base = textureSample(base_texture, base_sampler, in.uv);
    s.alpha *= base.a;
    s.material.diffuse *= base.rgb;
    s.material.ambient *= base.rgb;
    return s;
}

// Alpha mask (masked draws only): fragments below the object's cutoff are discarded.
fn alpha_test(alpha: f32) {
    if alpha < object.surface.y {
        discard;
    }
}

// The plane of the triangle at a fragment, for shadow lookups: x's screen derivatives span it.
fn surface_derivative(world: vec3<f32>) -> vec3<f32> {
    return cross(dpdx(world), dpdy(world));
}

fn geometric_normal(d: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return normalize_or(d, n);
}

// I = E + R_a Σ L_a + Σ_lights att L (R_d max(n·l,0) + [n·l>0] R_s lobe); twin of `shade` in Rust.
fn shade(material: Material, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, g: vec3<f32>) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    sum += scale_radiance(camera.ambient, material.ambient);
    for (var i = 0u; i < 1u; i++) {
        let light = lights.points[i];
        sum += accumulate(material, point_shadowed(light, point_incident_unlimited(light, x, n), x, n, g), n, v, false);
    }
    for (var i = 1u; i < 2u; i++) {
        let light = lights.points[i];
        sum += accumulate(material, point_incident_unlimited(light, x, n), n, v, false);
    }
    for (var k = 0u; k < min(object.light_counts.w, 1u); k++) {
        let i = object.spot_lights[k / 4u][k % 4u];
        let light = lights.spots[i];
        sum += accumulate(material, spot_shadowed(light, spot_incident(light, x), x, n, g), n, v, false);
    }
    for (var k = object.light_counts.w; k < min(object.light_counts.y, 2u); k++) {
        let i = object.spot_lights[k / 4u][k % 4u];
        let light = lights.spots[i];
        sum += accumulate(material, spot_incident(light, x), n, v, false);
    }
    for (var i = 0u; i < 1u; i++) {
        let light = lights.directionals[i];
        sum += accumulate(material, directional_shadowed(light, directional_incident(light), x, n, g), n, v, false);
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

