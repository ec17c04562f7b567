// Without shadowed lights no lookup needs the triangle's plane: no derivatives are taken.
fn surface_derivative(world: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}

fn geometric_normal(d: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return n;
}
