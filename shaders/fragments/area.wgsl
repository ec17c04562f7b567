// Rect lights (in shaders whose scene has area lights): each function is the twin of the
// function of that name in src/lighting/area.rs. The diffuse factor is Lambert's polygon
// formula, exact; the specular one integrates the clamped cosine over the polygon moved by
// the LTC table's M⁻¹ (area_lights.ltc, fitted to the scene's lobe by src/lighting/ltc.rs).

// GPU-layout structs of area lights (Rust twins RectLightRaw and AreaLightsRaw in
// src/gpu/layout.rs, checked by tests/shader_layout.rs).
// A one-sided rect light: centre ± half_width ± half_height, emitting to half_width × half_height.
struct RectLight {
    centre: vec3<f32>,
    _pad0: f32,
    half_width: vec3<f32>,
    _pad1: f32,
    half_height: vec3<f32>,
    _pad2: f32,
    radiance: vec3<f32>,  // L, the radiance of its surface
    _pad3: f32,
}

// The rect lights and the LTC table of the scene's lobe (src/lighting/ltc.rs): per node
// (shininess row, view column) [i00, i02, i20, i22] of M⁻¹, then [norm, 0, 0, 0].
struct AreaLights {
    rects: array<RectLight, MAX_RECT_LIGHTS>,
    ltc: array<vec4<f32>, LTC_VEC4S>,
}

// A polygon of up to 6 vertices: a quad clipped to two horizons.
struct Polygon {
    vertices: array<vec3<f32>, 6>,
    count: u32,
}

// The light's corners relative to x, wound so that Lambert's sum is positive on its lit side.
fn rect_corners(light: RectLight, x: vec3<f32>) -> array<vec3<f32>, 4> {
    let c = light.centre - x;
    let w = light.half_width;
    let h = light.half_height;
    return array<vec3<f32>, 4>(c - w - h, c - w + h, c + w + h, c + w - h);
}

// Whether x lies strictly on the side the light emits to.
fn rect_faces(light: RectLight, x: vec3<f32>) -> bool {
    return dot(x - light.centre, cross(light.half_width, light.half_height)) > 0.0;
}

// The quad p as a polygon.
fn quad(p: array<vec3<f32>, 4>) -> Polygon {
    let zero = vec3<f32>(0.0);
    return Polygon(array<vec3<f32>, 6>(p[0], p[1], p[2], p[3], zero, zero), 4u);
}

// The part of p on or above the plane n·ω = 0 (Sutherland–Hodgman).
fn clip_to_horizon(p: Polygon, n: vec3<f32>) -> Polygon {
    var out: Polygon;
    out.count = 0u;
    for (var i = 0u; i < p.count; i++) {
        let a = p.vertices[i];
        let b = p.vertices[(i + 1u) % p.count];
        let ha = dot(n, a);
        let hb = dot(n, b);
        if ha >= 0.0 {
            out.vertices[out.count] = a;
            out.count += 1u;
        }
        // The edge crosses the plane: its point there.
        if (ha >= 0.0) != (hb >= 0.0) {
            out.vertices[out.count] = a + (b - a) * (ha / (ha - hb));
            out.count += 1u;
        }
    }
    return out;
}

// θ (n·(a × b)) / |a × b|, θ = atan2(|a × b|, a·b): one edge of Lambert's formula.
fn edge_integral(a: vec3<f32>, b: vec3<f32>, n: vec3<f32>) -> f32 {
    let c = cross(a, b);
    let s = length(c);
    // Guards a degenerate edge (a ∥ b, or a vertex at the point).
    if !(s > 0.0) {
        return 0.0;
    }
    return atan2(s, dot(a, b)) * (dot(n, c) / s);
}

// ∫ max(n·ω, 0) dω over the polygon p clipped to n·ω ≥ 0: ½ Σ θᵢ (n·Γᵢ).
fn polygon_cosine(p: Polygon, n: vec3<f32>) -> f32 {
    let q = clip_to_horizon(p, n);
    var sum = 0.0;
    for (var i = 0u; i < q.count; i++) {
        sum += edge_integral(q.vertices[i], q.vertices[(i + 1u) % q.count], n);
    }
    // Guards rounding turning a vanishing polygon slightly negative.
    return max(0.5 * sum, 0.0);
}

// E = ∫_P max(n·ω, 0) dω of a rect light at x (0 behind it).
fn rect_diffuse(light: RectLight, x: vec3<f32>, n: vec3<f32>) -> f32 {
    if !rect_faces(light, x) {
        return 0.0;
    }
    return polygon_cosine(quad(rect_corners(light, x)), n);
}

// A unit vector perpendicular to unit n.
fn perpendicular(n: vec3<f32>) -> vec3<f32> {
    var axis = vec3<f32>(0.0, 1.0, 0.0);
    if abs(n.x) < 0.9 {
        axis = vec3<f32>(1.0, 0.0, 0.0);
    }
    return normalize(cross(n, axis));
}

// The table coordinates of α and cos θ_v: log2(1 + α) / log2(1 + α_max) and √(1 − cos θ_v).
fn ltc_coordinates(shininess: f32, cos_view: f32) -> vec2<f32> {
    let a = min(log2(1.0 + max(shininess, 0.0)) / log2(1.0 + LTC_MAX_SHININESS), 1.0);
    let v = sqrt(1.0 - clamp(cos_view, 0.0, 1.0));
    return vec2<f32>(a, v);
}

// Node (i, j)'s M⁻¹ entries [i00, i02, i20, i22] (xyzw) and its norm (w of the result's
// second half): returned as the two table entries.
fn ltc_node(i: u32, j: u32) -> array<vec4<f32>, 2> {
    let at = 2u * (i * LTC_VIEW_NODES + j);
    return array<vec4<f32>, 2>(area_lights.ltc[at], area_lights.ltc[at + 1u]);
}

// The LTC of α seen at cos θ_v, bilinear between nodes: M⁻¹'s [i00, i02, i20, i22] and the norm.
fn ltc_lookup(shininess: f32, cos_view: f32) -> LtcEntry {
    let c = ltc_coordinates(shininess, cos_view);
    let fa = c.x * f32(LTC_SHININESS_NODES - 1u);
    let fv = c.y * f32(LTC_VIEW_NODES - 1u);
    let i = min(u32(fa), LTC_SHININESS_NODES - 2u);
    let j = min(u32(fv), LTC_VIEW_NODES - 2u);
    let ta = fa - f32(i);
    let tv = fv - f32(j);
    let n00 = ltc_node(i, j);
    let n01 = ltc_node(i, j + 1u);
    let n10 = ltc_node(i + 1u, j);
    let n11 = ltc_node(i + 1u, j + 1u);
    let m = (n00[0] * (1.0 - tv) + n01[0] * tv) * (1.0 - ta) + (n10[0] * (1.0 - tv) + n11[0] * tv) * ta;
    let norm = (n00[1].x * (1.0 - tv) + n01[1].x * tv) * (1.0 - ta) + (n10[1].x * (1.0 - tv) + n11[1].x * tv) * ta;
    return LtcEntry(m, norm);
}

struct LtcEntry {
    inverse: vec4<f32>,
    norm: f32,
}

// S ≈ ∫_P [n·ω > 0] lobe dω = norm · E(M⁻¹ (P ∩ H)) / π in the frame (tangent towards v,
// bitangent, n), the polygon clipped to the surface's horizon H before the transform.
fn ltc_specular(light: RectLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    if !rect_faces(light, x) {
        return 0.0;
    }
    let cos_view = dot(n, v);
    // Guards v ∥ n: the lobe is symmetric about n, any tangent will do.
    let t = normalize_or(v - n * cos_view, perpendicular(n));
    let b = cross(n, t);
    let e = ltc_lookup(shininess, cos_view);
    let m = e.inverse;
    var p = clip_to_horizon(quad(rect_corners(light, x)), n);
    for (var k = 0u; k < p.count; k++) {
        let c = p.vertices[k];
        let lx = dot(c, t);
        let ly = dot(c, b);
        let lz = dot(c, n);
        p.vertices[k] = vec3<f32>(m.x * lx + m.y * lz, ly, m.z * lx + m.w * lz);
    }
    return e.norm * polygon_cosine(p, vec3<f32>(0.0, 0.0, 1.0)) / PI;
}

// L ⊙ (R_d E + R_s S).
fn rect_contribution(material: Material, light: RectLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    // Guards the table lookup of materials without specular.
    if all(material.specular == vec3<f32>(0.0)) {
        return rect_contribution_diffuse(material, light, x, n);
    }
    let reflected = material.diffuse * rect_diffuse(light, x, n)
        + material.specular * ltc_specular(light, x, n, v, material.shininess);
    return scale_radiance(light.radiance, reflected);
}

// L ⊙ R_d E.
fn rect_contribution_diffuse(material: Material, light: RectLight, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return scale_radiance(light.radiance, material.diffuse * rect_diffuse(light, x, n));
}
