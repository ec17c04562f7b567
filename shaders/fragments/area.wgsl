// Rect lights (in shaders whose scene has area lights): each function is the twin of the
// function of that name in src/lighting/area.rs. The diffuse factor is Lambert's polygon
// formula, exact; the specular one integrates the clamped cosine over the polygon moved by
// the LTC table's M⁻¹ (area_lights.ltc, fitted to the scene's lobe by src/lighting/ltc.rs).

// GPU-layout structs of area lights (Rust twins RectLightRaw and AreaLightsRaw in
// src/gpu/layout.rs, checked by tests/shader_layout.rs).
// A one-sided rect light: centre ± half_width ± half_height, emitting to half_width × half_height.
struct RectLight {
    centre: vec3<f32>,
    shadow: u32,  // the first of its cube's shadow views (shadowed rects only)
    half_width: vec3<f32>,
    _pad1: f32,
    half_height: vec3<f32>,
    _pad2: f32,
    radiance: vec3<f32>,  // L, the radiance of its surface
    _pad3: f32,
}

// The rect lights and the LTC table of the scene's lobe (src/lighting/ltc.rs): per node
// (shininess row, view column) [i00, i02, i20, i22] of M⁻¹, then [norm, 0, 0, 0].
// A sphere light: radiance L over the sphere |p − centre| = radius.
struct SphereLight {
    centre: vec3<f32>,
    radius: f32,
    radiance: vec3<f32>,
    shadow: u32,  // its first shadow view (shadowed spheres only)
    axis: vec3<f32>,  // its cone (a spot light with a radius; cos_cutoff −2: none)
    cos_cutoff: f32,
    cos_inner: f32,
    exponent: f32,
    cube: u32,  // its views are a cube of six (else one down its axis)
    _pad0: f32,
}

// The factor on a sphere light's radiance towards x: its cone's spot_cone at the direction from
// its centre to x; exactly 1 without a cone.
fn sphere_cone(light: SphereLight, x: vec3<f32>) -> f32 {
    let l = normalize_or(light.centre - x, -light.axis);
    return spot_cone(-dot(l, light.axis), light.cos_cutoff, light.cos_inner, light.exponent);
}

// A one-sided disc light of radius about centre, perpendicular to normal, emitting to its side.
struct DiscLight {
    centre: vec3<f32>,
    shadow: u32,  // the first of its cube's shadow views (shadowed discs only)
    normal: vec3<f32>,  // unit, towards the side it emits to
    radius: f32,
    radiance: vec3<f32>,  // L, the radiance of its surface
    _pad0: f32,
}

struct AreaLights {
    rects: array<RectLight, MAX_RECT_LIGHTS>,
    spheres: array<SphereLight, MAX_SPHERE_LIGHTS>,
    discs: array<DiscLight, MAX_DISC_LIGHTS>,
    ltc: array<vec4<f32>, LTC_VEC4S>,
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

// atan2(s, c) for s > 0: the octant's atan t (t ≤ 1) by the polynomial ATAN_POLY, reflected.
fn edge_angle(s: f32, c: f32) -> f32 {
    let small = min(s, abs(c));
    let big = max(s, abs(c));
    let t = small / big;
    let t2 = t * t;
    let p = t * (ATAN_POLY[0] + t2 * (ATAN_POLY[1] + t2 * (ATAN_POLY[2] + t2 * (ATAN_POLY[3] + t2 * (ATAN_POLY[4]
        + t2 * (ATAN_POLY[5] + t2 * (ATAN_POLY[6] + t2 * ATAN_POLY[7])))))));
    let half_pi = 0.5 * PI;
    let a = select(p, half_pi - p, s > abs(c));
    return select(a, 2.0 * half_pi - a, c < 0.0);
}

// θ (n·(a × b)) / |a × b|, θ = atan2(|a × b|, a·b): one edge of Lambert's formula.
fn edge_integral(a: vec3<f32>, b: vec3<f32>, n: vec3<f32>) -> f32 {
    let c = cross(a, b);
    let s = length(c);
    // Guards a degenerate edge (a ∥ b, or a vertex at the point): the unselected value may be NaN.
    return select(edge_angle(s, dot(a, b)) * (dot(n, c) / s), 0.0, !(s > 0.0));
}

// Lambert's sum over a convex polygon clipped to n·ω ≥ 0, fed one edge at a time.
struct EdgeSum {
    n: vec3<f32>,
    sum: f32,
    exit: vec3<f32>,
    entry: vec3<f32>,
    crossed: bool,
}

fn edge_sum(n: vec3<f32>) -> EdgeSum {
    return EdgeSum(n, 0.0, vec3<f32>(0.0), vec3<f32>(0.0), false);
}

// The part of edge a → b (heights ha, hb) on or above a plane: start, end, crossing point,
// and whether any of it is visible. Branch-free: lanes run one path.
struct Clipped {
    start: vec3<f32>,
    end: vec3<f32>,
    p: vec3<f32>,
    visible: bool,
}

fn clip_edge(a: vec3<f32>, b: vec3<f32>, ha: f32, hb: f32) -> Clipped {
    let a_in = ha >= 0.0;
    let b_in = hb >= 0.0;
    // Guards the division of an edge that does not cross.
    let t = select(0.0, ha / (ha - hb), a_in != b_in);
    let p = a + (b - a) * t;
    return Clipped(select(p, a, a_in), select(p, b, b_in), p, a_in || b_in);
}

// Adds the part of edge a → b on or above acc.n's plane.
fn add_edge(acc: ptr<function, EdgeSum>, a: vec3<f32>, b: vec3<f32>) {
    let n = (*acc).n;
    let ha = dot(n, a);
    let hb = dot(n, b);
    let c = clip_edge(a, b, ha, hb);
    (*acc).sum += select(0.0, edge_integral(c.start, c.end, n), c.visible);
    track_crossing(acc, c.p, ha >= 0.0, hb >= 0.0);
}

// Records where a boundary edge leaves (exit) or enters (entry) the upper side at p.
fn track_crossing(acc: ptr<function, EdgeSum>, p: vec3<f32>, a_in: bool, b_in: bool) {
    (*acc).exit = select((*acc).exit, p, a_in && !b_in);
    (*acc).entry = select((*acc).entry, p, b_in && !a_in);
    (*acc).crossed = (*acc).crossed || a_in != b_in;
}

// ½ Σ θᵢ (n·Γᵢ) of the polygon fed to acc, the plane's edge closed.
fn edge_sum_cosine(acc: EdgeSum) -> f32 {
    let closing = select(0.0, edge_integral(acc.exit, acc.entry, acc.n), acc.crossed);
    // Guards rounding turning a vanishing polygon slightly negative.
    return max(0.5 * (acc.sum + closing), 0.0);
}

// Feeds the quad q to acc, clipped first to the heights h above a second plane.
fn add_clipped_quad(acc: ptr<function, EdgeSum>, q: array<vec3<f32>, 4>, h: vec4<f32>) {
    var first = edge_sum(vec3<f32>(0.0));
    for (var i = 0u; i < 4u; i++) {
        let ha = h[i];
        let hb = h[(i + 1u) % 4u];
        // An edge wholly below comes out as a point (start = end), which adds nothing.
        let c = clip_edge(q[i], q[(i + 1u) % 4u], ha, hb);
        add_edge(acc, c.start, c.end);
        track_crossing(&first, c.p, ha >= 0.0, hb >= 0.0);
    }
    // Without a crossing, exit = entry = 0: an empty edge.
    add_edge(acc, first.exit, first.entry);
}

// ∫ max(n·ω, 0) dω over the quad p clipped to n·ω ≥ 0.
fn polygon_cosine(p: array<vec3<f32>, 4>, n: vec3<f32>) -> f32 {
    // The common case, wholly above: no clipping.
    let h = vec4<f32>(dot(n, p[0]), dot(n, p[1]), dot(n, p[2]), dot(n, p[3]));
    if all(h >= vec4<f32>(0.0)) {
        return quad_cosine(p, n);
    }
    var acc = edge_sum(n);
    for (var i = 0u; i < 4u; i++) {
        add_edge(&acc, p[i], p[(i + 1u) % 4u]);
    }
    return edge_sum_cosine(acc);
}

// ½ Σ θᵢ (n·Γᵢ) over the quad p, wholly on or above n·ω = 0.
fn quad_cosine(p: array<vec3<f32>, 4>, n: vec3<f32>) -> f32 {
    let sum = edge_integral(p[0], p[1], n) + edge_integral(p[1], p[2], n) + edge_integral(p[2], p[3], n)
        + edge_integral(p[3], p[0], n);
    // Guards rounding turning a vanishing polygon slightly negative.
    return max(0.5 * sum, 0.0);
}

// E = ∫_P max(n·ω, 0) dω of a rect light at x (0 behind it).
fn rect_diffuse(light: RectLight, x: vec3<f32>, n: vec3<f32>) -> f32 {
    if !rect_faces(light, x) {
        return 0.0;
    }
    return polygon_cosine(rect_corners(light, x), n);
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
    return ltc_quad(rect_corners(light, x), n, v, shininess);
}

// The frame (tangent towards v, bitangent, n) and the table's entry at the shaded point.
struct LtcFrame {
    t: vec3<f32>,
    b: vec3<f32>,
    entry: LtcEntry,
}

fn ltc_frame(n: vec3<f32>, v: vec3<f32>, shininess: f32) -> LtcFrame {
    let cos_view = dot(n, v);
    // Guards v ∥ n: the lobe is symmetric about n, any tangent will do.
    let t = normalize_or(v - n * cos_view, perpendicular(n));
    return LtcFrame(t, cross(n, t), ltc_lookup(shininess, cos_view));
}

// A corner c in the frame, moved by M⁻¹.
fn ltc_vertex(f: LtcFrame, n: vec3<f32>, c: vec3<f32>) -> vec3<f32> {
    let m = f.entry.inverse;
    let lx = dot(c, f.t);
    let lz = dot(c, n);
    return vec3<f32>(m.x * lx + m.y * lz, dot(c, f.b), m.z * lx + m.w * lz);
}

// norm · E(M⁻¹ (P ∩ H)) / π for a quad (the Rust twin's ltc_polygon with 4 corners).
fn ltc_quad(corners: array<vec3<f32>, 4>, n: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    let f = ltc_frame(n, v, shininess);
    var q: array<vec3<f32>, 4>;
    for (var k = 0u; k < 4u; k++) {
        q[k] = ltc_vertex(f, n, corners[k]);
    }
    // Clipped to the surface's horizon (heights n·c), then to the clamped cosine's.
    let h = vec4<f32>(dot(corners[0], n), dot(corners[1], n), dot(corners[2], n), dot(corners[3], n));
    let z = vec3<f32>(0.0, 0.0, 1.0);
    // The common case, wholly above both horizons: no clipping.
    if all(h >= vec4<f32>(0.0)) && all(vec4<f32>(q[0].z, q[1].z, q[2].z, q[3].z) >= vec4<f32>(0.0)) {
        return f.entry.norm * quad_cosine(q, z) / PI;
    }
    var acc = edge_sum(z);
    add_clipped_quad(&acc, q, h);
    return f.entry.norm * edge_sum_cosine(acc) / PI;
}

// norm · E(M⁻¹ (P ∩ H)) / π for an octagon (ltc_polygon with 8 corners).
fn ltc_octagon(corners: array<vec3<f32>, 8>, n: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    let f = ltc_frame(n, v, shininess);
    var q: array<vec3<f32>, 8>;
    var h: array<f32, 8>;
    var above = true;
    for (var k = 0u; k < 8u; k++) {
        q[k] = ltc_vertex(f, n, corners[k]);
        h[k] = dot(corners[k], n);
        above = above && h[k] >= 0.0 && q[k].z >= 0.0;
    }
    let z = vec3<f32>(0.0, 0.0, 1.0);
    // The common case, wholly above both horizons: no clipping.
    if above {
        return f.entry.norm * octagon_cosine(q, z) / PI;
    }
    var acc = edge_sum(z);
    add_clipped_octagon(&acc, q, h);
    return f.entry.norm * edge_sum_cosine(acc) / PI;
}

// ½ Σ θᵢ (n·Γᵢ) over the octagon p, wholly on or above n·ω = 0.
fn octagon_cosine(p: array<vec3<f32>, 8>, n: vec3<f32>) -> f32 {
    var sum = 0.0;
    for (var i = 0u; i < 8u; i++) {
        sum += edge_integral(p[i], p[(i + 1u) % 8u], n);
    }
    // Guards rounding turning a vanishing polygon slightly negative.
    return max(0.5 * sum, 0.0);
}

// Feeds the octagon q to acc, clipped first to the heights h (add_clipped_quad's twin).
fn add_clipped_octagon(acc: ptr<function, EdgeSum>, q: array<vec3<f32>, 8>, h: array<f32, 8>) {
    var first = edge_sum(vec3<f32>(0.0));
    for (var i = 0u; i < 8u; i++) {
        let ha = h[i];
        let hb = h[(i + 1u) % 8u];
        let c = clip_edge(q[i], q[(i + 1u) % 8u], ha, hb);
        add_edge(acc, c.start, c.end);
        track_crossing(&first, c.p, ha >= 0.0, hb >= 0.0);
    }
    add_edge(acc, first.exit, first.entry);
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

// E = ∫_cap max(n·ω, 0) dω of a sphere light, exactly: π sin²σ cos θ with the cap above the
// horizon, Snyder's formula where it cuts it, π inside the sphere.
fn sphere_diffuse(light: SphereLight, x: vec3<f32>, n: vec3<f32>) -> f32 {
    let to = light.centre - x;
    let d2 = dot(to, to);
    let r2 = light.radius * light.radius;
    // Guards a receiver inside (or on) the sphere: the light fills its hemisphere.
    if !(d2 > r2) {
        return PI;
    }
    let sin2 = r2 / d2;
    let cos_t = clamp(dot(n, to) / sqrt(d2), -1.0, 1.0);
    if cos_t * cos_t > sin2 {
        return select(0.0, PI * sin2 * cos_t, cos_t > 0.0);
    }
    let sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
    // cot σ = √(d² − r²) / r (not √(1/sin²σ − 1), which overflows for tiny spheres).
    let cot_s = sqrt(d2 - r2) / light.radius;
    // sin θ ≥ cos σ > 0 here: y is finite, within [−1, 1] but for rounding.
    let y = clamp(-cot_s * cos_t / sin_t, -1.0, 1.0);
    let root = sqrt(max(1.0 - y * y, 0.0));
    let s = sin_t * root;
    let e = sin2 * (cos_t * edge_angle(root, y) - cot_s * s) + edge_angle(s, cot_s);
    return max(e, 0.0);
}

// The cap as an octagon of the same area in the plane through the centre, across the view of it.
fn sphere_octagon(light: SphereLight, x: vec3<f32>) -> array<vec3<f32>, 8> {
    let c = light.centre - x;
    let d2 = dot(c, c);
    let axis = c / sqrt(d2);
    let u = perpendicular(axis);
    let w = cross(u, axis);
    let rho = OCTAGON_SCALE * light.radius * sqrt(d2 / (d2 - light.radius * light.radius));
    let k = 0.70710678118654752;
    let a = u * rho;
    let b = w * rho;
    let d = (u + w) * (k * rho);
    let e = (w - u) * (k * rho);
    return array<vec3<f32>, 8>(c + a, c - e, c - b, c - d, c - a, c + e, c + b, c + d);
}

// The sphere light's specular factor: the LTC over its octagon; inside, the lobe's whole integral.
fn sphere_specular(light: SphereLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    let to = light.centre - x;
    // Guards a receiver inside (or on) the sphere.
    if !(dot(to, to) > light.radius * light.radius) {
        return ltc_lookup(shininess, dot(n, v)).norm;
    }
    return ltc_octagon(sphere_octagon(light, x), n, v, shininess);
}

// L ⊙ (R_d E + R_s S) of a sphere light.
fn sphere_contribution(material: Material, light: SphereLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    // Guards the table lookup of materials without specular.
    if all(material.specular == vec3<f32>(0.0)) {
        return sphere_contribution_diffuse(material, light, x, n);
    }
    let cone = sphere_cone(light, x);
    // Guards the work outside a cone: nothing arrives.
    if cone == 0.0 {
        return vec3<f32>(0.0);
    }
    let reflected = material.diffuse * sphere_diffuse(light, x, n)
        + material.specular * sphere_specular(light, x, n, v, material.shininess);
    return scale_radiance(light.radiance * cone, reflected);
}

// L c ⊙ R_d E of a sphere light (c its cone's factor).
fn sphere_contribution_diffuse(material: Material, light: SphereLight, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let cone = sphere_cone(light, x);
    return scale_radiance(light.radiance * cone, material.diffuse * sphere_diffuse(light, x, n));
}

// Whether x lies strictly on the side the disc emits to.
fn disc_faces(light: DiscLight, x: vec3<f32>) -> bool {
    return dot(x - light.centre, light.normal) > 0.0;
}

// atan(z) / z, 1 at z = 0, through edge_angle's polynomial.
fn atan_ratio(z: f32) -> f32 {
    let a = abs(z);
    if a == 0.0 {
        return 1.0;
    }
    return edge_angle(a, 1.0) / a;
}

// ln(1 + z) / z, 1 at z = 0: the series 1 − z/2 + z²/3 − z³/4 for |z| < 1/64 (WGSL bounds log
// only absolutely), else ln(u)/(u − 1).
fn log_ratio(z: f32) -> f32 {
    if abs(z) < 1.0 / 64.0 {
        return 1.0 - z * (0.5 - z * (1.0 / 3.0 - z * 0.25));
    }
    let u = 1.0 + z;
    return log(u) / (u - 1.0);
}

// G(t) = atan(β sin t / (1 − β cos t)) / B (β = −κB) at the rim's point (cos t, sin t),
// finite as B → 0.
fn disc_rim_term(at: vec2<f32>, kappa: f32, b: f32) -> f32 {
    let q = 1.0 + kappa * b * at.x;
    return atan_ratio(-kappa * b * at.y / q) * (-kappa * at.y / q);
}

// The rim's part above the horizon: its ends (cos t, sin t), the angle it spans, the horizon
// chord's term of Lambert's sum.
struct DiscArc {
    start: vec2<f32>,
    end: vec2<f32>,
    span: f32,
    chord: f32,
}

// The arc where the horizon cuts the disc: its ends by angle addition (no trigonometric call),
// the span through edge_angle.
fn disc_arc(d: vec3<f32>, u: vec3<f32>, v: vec3<f32>, r: f32, n: vec3<f32>, nd: f32, m: f32) -> DiscArc {
    let cg = dot(n, u) / m;
    let sg = dot(n, v) / m;
    let ch = clamp(-nd / (r * m), -1.0, 1.0);
    let sh = sqrt(max(1.0 - ch * ch, 0.0));
    let start = vec2<f32>(cg * ch + sg * sh, sg * ch - cg * sh);
    let end = vec2<f32>(cg * ch - sg * sh, sg * ch + cg * sh);
    let a = d + (u * end.x + v * end.y) * r;
    let b = d + (u * start.x + v * start.y) * r;
    return DiscArc(start, end, 2.0 * edge_angle(sh, ch), edge_integral(a, b, n));
}

// E = ∫_disc max(n·ω, 0) dω of a disc light at x in closed form (0 behind it): Lambert's
// formula along the rim r(t) = d + R (cos t u + sin t v), |r|² = A + B cos t, its three
// elementary integrals (the Rust twin's doc states them), plus the horizon's chord.
fn disc_diffuse(light: DiscLight, x: vec3<f32>, n: vec3<f32>) -> f32 {
    if !disc_faces(light, x) {
        return 0.0;
    }
    let r = light.radius;
    let normal = light.normal;
    let d = light.centre - x;
    let height = dot(normal, d);
    // Projected twice: near the axis the first projection's rounding is as large as what is left.
    let along1 = d - normal * height;
    let along = along1 - normal * dot(normal, along1);
    let rho = length(along);
    // Guards the disc's axis (no in-plane part): any u in the plane will do.
    let u = select(perpendicular(normal), along / rho, rho > 0.0);
    let v = cross(u, normal);
    let nu = dot(n, u);
    let nv = dot(n, v);
    let nd = dot(n, d);
    let m = sqrt(nu * nu + nv * nv);
    // Wholly below the horizon.
    if nd <= -r * m {
        return 0.0;
    }
    let minus = (rho - r) * (rho - r) + height * height;
    let plus = (rho + r) * (rho + r) + height * height;
    let a = dot(d, d) + r * r;
    let b = 2.0 * r * rho;
    let root = sqrt(minus * plus);
    let p = -r * r * dot(n, normal);
    let qc = r * dot(n, cross(d, v));
    let qs = -r * dot(n, cross(d, u));
    // The common case, wholly above the horizon: the whole rim, no trigonometry.
    if nd >= r * m {
        return max(PI / root * (p - qc * b / (a + root)), 0.0);
    }
    let arc = disc_arc(d, u, v, r, n, nd, m);
    let ss = sqrt(minus) + sqrt(plus);
    let kappa = 2.0 / (ss * ss);
    let dg = disc_rim_term(arc.end, kappa, b) - disc_rim_term(arc.start, kappa, b);
    let j0 = (arc.span + 2.0 * b * dg) / root;
    let j1 = -arc.span * b / (root * (a + root)) - 2.0 * a * dg / root;
    let c1 = arc.start.x;
    let c2 = arc.end.x;
    let q1 = a + b * c1;
    let j2 = -(c2 - c1) / q1 * log_ratio(b * (c2 - c1) / q1);
    return max(0.5 * (p * j0 + qc * j1 + qs * j2 + arc.chord), 0.0);
}

// The disc as a regular octagon of its area in its own plane, relative to x.
fn disc_octagon(light: DiscLight, x: vec3<f32>) -> array<vec3<f32>, 8> {
    let c = light.centre - x;
    let u = perpendicular(light.normal);
    let w = cross(light.normal, u);
    let rho = OCTAGON_SCALE * light.radius;
    let k = 0.70710678;
    return array<vec3<f32>, 8>(
        c + u * rho,
        c + (u * k - w * k) * rho,
        c - w * rho,
        c + (-u * k - w * k) * rho,
        c - u * rho,
        c + (-u * k + w * k) * rho,
        c + w * rho,
        c + (u * k + w * k) * rho,
    );
}

// S of a disc light: the LTC over its octagon (0 behind it).
fn disc_specular(light: DiscLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, shininess: f32) -> f32 {
    if !disc_faces(light, x) {
        return 0.0;
    }
    return ltc_octagon(disc_octagon(light, x), n, v, shininess);
}

// L ⊙ (R_d E + R_s S).
fn disc_contribution(material: Material, light: DiscLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    // Guards the table lookup of materials without specular.
    if all(material.specular == vec3<f32>(0.0)) {
        return disc_contribution_diffuse(material, light, x, n);
    }
    let reflected = material.diffuse * disc_diffuse(light, x, n)
        + material.specular * disc_specular(light, x, n, v, material.shininess);
    return scale_radiance(light.radiance, reflected);
}

// L ⊙ R_d E.
fn disc_contribution_diffuse(material: Material, light: DiscLight, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return scale_radiance(light.radiance, material.diffuse * disc_diffuse(light, x, n));
}


// PCG's output hash of one u32 (Jarzynski & Olano 2020): the Monte Carlo's random numbers.
fn pcg_hash(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// A rect light's contribution by Monte Carlo, for shade bench area (a render option, no Rust
// twin: the CPU references evaluate the closed forms): k × k cells of the rect, one point each
// jittered by random numbers seeded from x's bits (the same pattern wherever the camera is),
// L A/k² Σ reflectance(l) cos θ′ / d² over the points on the lit side.
fn rect_sampled(material: Material, light: RectLight, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>, k: u32, blinn: bool) -> vec3<f32> {
    if !rect_faces(light, x) {
        return vec3<f32>(0.0);
    }
    let axis = cross(light.half_width, light.half_height);
    let normal = normalize(axis);
    var seed = pcg_hash(bitcast<u32>(x.x) ^ pcg_hash(bitcast<u32>(x.y) ^ pcg_hash(bitcast<u32>(x.z))));
    let cell = 2.0 / f32(k);
    var sum = vec3<f32>(0.0);
    for (var j = 0u; j < k; j++) {
        for (var i = 0u; i < k; i++) {
            seed = pcg_hash(seed);
            let ju = f32(seed >> 8u) / 16777216.0;
            seed = pcg_hash(seed);
            let jv = f32(seed >> 8u) / 16777216.0;
            let s = (f32(i) + ju) * cell - 1.0;
            let t = (f32(j) + jv) * cell - 1.0;
            let to = light.centre + light.half_width * s + light.half_height * t - x;
            let d2 = dot(to, to);
            let l = to * inverseSqrt(d2);
            let cos_light = -dot(l, normal);
            if cos_light > 0.0 {
                sum += reflectance(material, n, l, v, blinn) * (cos_light / d2);
            }
        }
    }
    return scale_radiance(light.radiance, sum * (4.0 * length(axis) / f32(k * k)));
}
