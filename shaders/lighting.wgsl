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
