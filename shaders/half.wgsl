// Half-precision shading (RenderOptions::half): the incident light is computed in f32
// (positions need its range), the reflectance — dot products, lobes, pow — in f16 by the
// `_h` twins that src/shader/half.rs derives mechanically from lighting.wgsl.

// One light's contribution: radiance ⊙ reflectance_h, the reflectance in f16.
fn accumulate_h(material: Material_h, incident: Incident, n: vec3<f16>, v: vec3<f16>, blinn: bool) -> vec3<f32> {
    return scale_radiance(incident.radiance, vec3<f32>(reflectance_h(material, n, vec3<f16>(incident.l), v, blinn)));
}

// One light's diffuse-only contribution: radiance ⊙ lambert_h.
fn accumulate_diffuse_h(material: Material_h, incident: Incident, n: vec3<f16>) -> vec3<f32> {
    return scale_radiance(incident.radiance, vec3<f32>(lambert_h(material, n, vec3<f16>(incident.l))));
}
