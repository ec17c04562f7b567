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
