// The shadow pass: depth only, one draw per casting object and shadow view.

@group(0) @binding(0) var<uniform> view: ShadowView;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return view.view_proj * (object.model * vec4<f32>(position, 1.0));
}
