// The shadow pass: depth only, one draw per casting object and shadow view. Alpha-masked
// casters discard where the surface's alpha is below its cutoff, as the forward pass does:
// alpha = opacity × base texture alpha × vertex alpha (`base_alpha` is generated: the
// texture's alpha for textured casters, else 1).

@group(0) @binding(0) var<uniform> view: ShadowView;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return view.view_proj * (object.model * vec4<f32>(position, 1.0));
}

struct MaskedIn {
    @location(0) position: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
}

struct MaskedOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) alpha: f32,
}

@vertex
fn vs_shadow_masked(in: MaskedIn) -> MaskedOut {
    var out: MaskedOut;
    out.clip = view.view_proj * (object.model * vec4<f32>(in.position, 1.0));
    out.uv = in.uv;
    out.alpha = in.color.a;
    return out;
}

@fragment
fn fs_shadow_masked(in: MaskedOut) {
    let alpha = (object.surface.x * base_alpha(in.uv)) * in.alpha;
    if alpha < object.surface.y {
        discard;
    }
}
