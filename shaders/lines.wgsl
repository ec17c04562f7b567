// Normals overlay of the viewer: world-space line segments (vertex → vertex + n·len),
// projected with the scene camera, drawn over the scene without depth test.

@group(0) @binding(0) var<uniform> view_proj: mat4x4<f32>;

@vertex
fn vs_line(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return view_proj * vec4<f32>(position, 1.0);
}

@fragment
fn fs_line() -> @location(0) vec4<f32> {
    return vec4<f32>(1.0, 0.85, 0.1, 1.0);
}
