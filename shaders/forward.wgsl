// Forward pass: bindings and entry points. Generated per feature set and variant by
// src/shader/specialize.rs: the feature constants (GOURAUD, ALPHA_BLEND, light counts), the
// light arrays' struct and binding (uniform, or storage past the uniform capacity), the
// cluster lookup (clustered scenes), the vertex interface, `surface`, `alpha_test` (a discard
// only for masked draws), `vertex_material` and `shade` (with `surface_derivative` and
// `geometric_normal`, the triangle's plane normal for shadow lookups), so the shader holds
// code only for what the scene and the object use.

@group(0) @binding(0) var<uniform> camera: Camera;
@group(1) @binding(0) var<uniform> object: Object;

// The material at a fragment after texturing, its alpha, and (Gouraud) the factor on the
// interpolated colour and the emission added to it (textured Gouraud surfaces).
struct Surface {
    material: Material,
    alpha: f32,
    factor: vec3<f32>,
    emission: vec3<f32>,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world = object.model * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = object.normal_matrix * in.normal;
    out.color = vec3<f32>(0.0);
    pass_attributes(in, &out);
    if GOURAUD {
        let v = normalize_or(camera.eye - out.world_pos, vec3<f32>(0.0, 0.0, 1.0));
        var n = normalize_or(out.normal, v);
        // Two-sided per vertex: the normal is turned towards the viewer.
        if dot(n, v) < 0.0 {
            n = -n;
        }
        // Shadows per vertex take the vertex normal for the receiver plane.
        out.color = shade(vertex_material(in), out.world_pos, n, v, n);
    }
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow (a no-op without shadowed lights).
    let dg = surface_derivative(in.world_pos);
    let s = surface(in);
    alpha_test(s.alpha);
    // Opaque and masked surfaces cover fully; blended ones carry their alpha to the blender.
    let alpha = select(1.0, s.alpha, ALPHA_BLEND);
    if GOURAUD {
        return vec4<f32>(in.color * s.factor + s.emission, alpha);
    }
    let v = normalize_or(camera.eye - in.world_pos, vec3<f32>(0.0, 0.0, 1.0));
    // Guards zero or NaN interpolated normals: fall back to facing the viewer.
    var n = normalize_or(in.normal, v);
    // Two-sided lighting: back faces are lit as seen from the viewer's side.
    if !front {
        n = -n;
    }
    return vec4<f32>(shade(s.material, in.world_pos, n, v, geometric_normal(dg, n)), alpha);
}
