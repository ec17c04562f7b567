// Benchmark probes (`shade bench scaling`): fragment entry points that share the
// forward pass's vertex stage, bindings and generated interface.

// The yardstick: the Phong loop over the point lights as one would write it by hand —
// no guards, no light lists — against which the specialised shader's per-light cost is
// measured; `windowed`, for lights with a range: out of range skipped, in range faded by the
// window clamp(1 − (d²/range²)², 0, 1)² (range 0: unlimited). Each entry point passes a
// constant, which the compiler folds.
fn minimal_phong(in: VertexOut, windowed: bool) -> vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(camera.eye - in.world_pos);
    let m = object.material;
    var sum = m.emissive + m.ambient * camera.ambient;
    for (var i = 0u; i < object.light_counts.x; i++) {
        let light = lights.points[i];
        let d = light.position - in.world_pos;
        let d2 = dot(d, d);
        var window = 1.0;
        if windowed && light.range > 0.0 {
            let q = d2 / (light.range * light.range);
            if q >= 1.0 {
                continue;
            }
            window = (1.0 - q * q) * (1.0 - q * q);
        }
        let l = d * inverseSqrt(d2);
        let n_dot_l = dot(n, l);
        if n_dot_l > 0.0 {
            let r = reflect(-l, n);
            let lobe = pow(max(dot(r, v), 0.0), m.shininess);
            sum += light.radiance * (window / d2) * (m.diffuse * n_dot_l + m.specular * lobe);
        }
    }
    return vec4<f32>(sum, 1.0);
}

// The yardstick without the range window (`shade bench scaling`: lights without a range).
@fragment
fn fs_minimal_phong(in: VertexOut) -> @location(0) vec4<f32> {
    return minimal_phong(in, false);
}

// The yardstick for ranged lights (`shade bench lights`).
@fragment
fn fs_minimal_windowed(in: VertexOut) -> @location(0) vec4<f32> {
    return minimal_phong(in, true);
}

// The floor: the same geometry with a trivial fragment shader.
@fragment
fn fs_trivial() -> @location(0) vec4<f32> {
    return vec4<f32>(object.material.diffuse, 1.0);
}
