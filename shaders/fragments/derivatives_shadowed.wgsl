// The plane of the triangle at a fragment, for shadow lookups: x's screen derivatives span it.
fn surface_derivative(world: vec3<f32>) -> vec3<f32> {
    return cross(dpdx(world), dpdy(world));
}

fn geometric_normal(d: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return normalize_or(d, n);
}
