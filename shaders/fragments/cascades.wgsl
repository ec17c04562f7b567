// Cascaded shadow maps of directional lights (in shaders whose scene has a directional light
// with more than one cascade): cascade_weight is the twin of the function of that name in
// src/lighting/shadow.rs, directional_cascaded the blend over a light's cascades that
// cascade_blend there computes.

// Weight in [0, 1] of the cascade `view` at x: 1 where its slice of the camera's view lies,
// falling linearly to 0 across its blend band, 0 at its map's filter margin.
fn cascade_weight(view: ShadowView, x: vec3<f32>) -> f32 {
    let ndc = view.view_proj * vec4<f32>(x, 1.0);
    // Guards receivers outside the view's depth range (and NaN): the map knows nothing there.
    if !(ndc.z >= 0.0 && ndc.z <= 1.0) {
        return 0.0;
    }
    let e = max(abs(ndc.x), abs(ndc.y));
    let core = 1.0 - 2.0 * (f32(view.softness) + 2.0) / view.resolution;
    return clamp((core - e) / (CASCADE_BLEND * core), 0.0, 1.0);
}

// A shadowed directional light's incident light, its visibility blended over its cascades:
// each cascade takes its weight of what the finer ones left; past the last, the point is lit.
fn directional_cascaded(
    light: DirectionalLight,
    incident: Incident,
    x: vec3<f32>,
    n: vec3<f32>,
    g: vec3<f32>,
) -> Incident {
    if !needs_visibility(incident, n) {
        return incident;
    }
    let facing = facing_light(g, incident.l);
    if light.cascades <= 1u {
        return shadowed(incident, view_visibility(light.shadow, x, facing));
    }
    var visibility = 0.0;
    var rest = 1.0;
    for (var c = 0u; c < light.cascades && rest > 0.0; c++) {
        let w = cascade_weight(shadow_views.views[light.shadow + c], x) * rest;
        if w > 0.0 {
            visibility += w * view_visibility(light.shadow + c, x, facing);
            rest -= w;
        }
    }
    return shadowed(incident, visibility + rest);
}
