// Ray-cast spheres (shading = "raycast"): the proxy cube's back faces cover the sphere's
// silhouette; each fragment intersects view rays with the implicit sphere |p| = r in
// object space, covers the samples whose rays hit (exact, antialiased silhouette), and
// shades the exact hit with the exact normal, writing its depth. RAYCAST_SAMPLES and
// RAYCAST_OFFSETS (the MSAA sample positions) are generated.

struct RaycastOut {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
    @builtin(sample_mask) mask: u32,
}

// Distance along the unit ray o + t d to its first hit of |p| = r, or −1 for a miss
// (or an eye inside the sphere). Stable at any distance: the ray's closest point to the
// centre, q = o − (o·d) d, and the half-chord √(r² − |q|²), instead of the cancelling b² − c.
fn sphere_hit(o: vec3<f32>, d: vec3<f32>, r: f32) -> f32 {
    let b = dot(o, d);
    let q = o - b * d;
    let h2 = r * r - dot(q, q);
    let t = -b - sqrt(max(h2, 0.0));
    if h2 < 0.0 || t < 0.0 {
        return -1.0;
    }
    return t;
}

@fragment
fn fs_raycast_sphere(in: VertexOut) -> RaycastOut {
    let r = object.eye_object.w;
    let o = object.eye_object.xyz;
    // The proxy is planar per triangle: a sample's point on it is the centre's plus the
    // screen-space derivatives times the sample's offset.
    let dx = dpdx(in.object_pos);
    let dy = dpdy(in.object_pos);
    let fallback = vec3<f32>(0.0, 0.0, -1.0);
    var d = normalize_or(in.object_pos - o, fallback);
    var t = sphere_hit(o, d, r);
    var mask = 0u;
    for (var k = 0u; k < RAYCAST_SAMPLES; k++) {
        let offset = RAYCAST_OFFSETS[k] - vec2<f32>(0.5);
        let dk = normalize_or(in.object_pos + dx * offset.x + dy * offset.y - o, fallback);
        let tk = sphere_hit(o, dk, r);
        if tk >= 0.0 {
            mask |= 1u << k;
            // An edge pixel whose centre misses is shaded at its first covered sample.
            if t < 0.0 {
                d = dk;
                t = tk;
            }
        }
    }
    if mask == 0u {
        discard;
    }
    let p = o + t * d;
    let world = (object.model * vec4<f32>(p, 1.0)).xyz;
    let clip = camera.view_proj * vec4<f32>(world, 1.0);
    let v = normalize_or(camera.eye - world, vec3<f32>(0.0, 0.0, 1.0));
    // ∇(p·p − r²) = 2p, through the normal matrix.
    let n = normalize_or(object.normal_matrix * p, v);
    var out: RaycastOut;
    out.color = vec4<f32>(shade(object.material, world, n, v, n), 1.0);
    out.depth = clip.z / clip.w;
    out.mask = mask;
    return out;
}
