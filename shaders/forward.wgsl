// Forward pass: bindings, the light loops and the entry points.
// Light counts and switches are pipeline-overridable constants set per feature set,
// so loops run exactly over the lights the scene has.

override POINT_LIGHTS: u32 = 0u;
override SPOT_LIGHTS: u32 = 0u;
override DIRECTIONAL_LIGHTS: u32 = 0u;
override BLINN: bool = false;
// Gouraud: evaluate the model per vertex and interpolate colour.
override GOURAUD: bool = false;

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> lights: Lights;
@group(1) @binding(0) var<uniform> object: Object;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world = object.model * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = object.normal_matrix * in.normal;
    out.color = vec3<f32>(0.0);
    if GOURAUD {
        let v = normalize_or(camera.eye - out.world_pos, vec3<f32>(0.0, 0.0, 1.0));
        var n = normalize_or(out.normal, v);
        // Two-sided per vertex: the normal is turned towards the viewer.
        if dot(n, v) < 0.0 {
            n = -n;
        }
        out.color = shade(object.material, out.world_pos, n, v);
    }
    return out;
}

// I = E + R_a Σ L_a + Σ_lights att L (R_d max(n·l,0) + [n·l>0] R_s lobe); twin of `shade` in Rust.
fn shade(material: Material, x: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    var sum = material.emissive + scale_radiance(camera.ambient, material.ambient);
    for (var i = 0u; i < POINT_LIGHTS; i++) {
        sum += accumulate(material, point_incident(lights.points[i], x, n), n, v, BLINN);
    }
    for (var i = 0u; i < SPOT_LIGHTS; i++) {
        sum += accumulate(material, spot_incident(lights.spots[i], x), n, v, BLINN);
    }
    for (var i = 0u; i < DIRECTIONAL_LIGHTS; i++) {
        sum += accumulate(material, directional_incident(lights.directionals[i]), n, v, BLINN);
    }
    return clamp_radiance(sum);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    if GOURAUD {
        return vec4<f32>(in.color, 1.0);
    }
    let v = normalize_or(camera.eye - in.world_pos, vec3<f32>(0.0, 0.0, 1.0));
    // Guards zero or NaN interpolated normals: fall back to facing the viewer.
    var n = normalize_or(in.normal, v);
    // Two-sided lighting: back faces are lit as seen from the viewer's side.
    if !front {
        n = -n;
    }
    return vec4<f32>(shade(object.material, in.world_pos, n, v), 1.0);
}
