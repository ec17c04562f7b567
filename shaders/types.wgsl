// GPU-layout structs. Each has a Rust twin `<Name>Raw` in src/gpu/layout.rs;
// tests/shader_layout.rs checks sizes and member offsets through naga.

struct Camera {
    view_proj: mat4x4<f32>,
    eye: vec3<f32>,
    directionals: u32,   // directional lights in the frame (the unspecialised baseline's bound)
    ambient: vec3<f32>,  // Σ L_a over ambient lights
    _pad1: f32,
}

struct PointLight {
    position: vec3<f32>,
    range: f32,           // 0 = unlimited
    radiance: vec3<f32>,  // L = colour · intensity
    shadow: u32,          // first of its six shadow views (shadowed lights only)
}

struct SpotLight {
    position: vec3<f32>,
    cos_cutoff: f32,
    axis: vec3<f32>,      // unit, pointing away from the light
    exponent: f32,
    radiance: vec3<f32>,
    range: f32,           // 0 = unlimited
    cos_inner: f32,       // soft edge from here to the cutoff where > cos_cutoff
    shadow: u32,          // its first shadow view (shadowed lights only)
    shadow_cube: u32,     // 1: six views (a cube), 0: one
    _pad0: f32,
}

struct DirectionalLight {
    to_light: vec3<f32>,  // unit, towards the light
    shadow: u32,          // its (first) shadow view (shadowed lights only)
    radiance: vec3<f32>,
    cascades: u32,        // its shadow's cascades from `shadow` on (shadowed lights only)
}

struct Material {
    ambient: vec3<f32>,
    shininess: f32,
    diffuse: vec3<f32>,
    _pad0: f32,
    specular: vec3<f32>,
    _pad1: f32,
    emissive: vec3<f32>,
    _pad2: f32,
}

struct Object {
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,  // inverse transpose of model's upper 3×3
    material: Material,
    surface: vec4<f32>,          // x: opacity, y: alpha cutoff
    eye_object: vec4<f32>,       // xyz: the eye in object space, w: sphere radius (ray-cast spheres)
    light_counts: vec4<u32>,     // x, y: point and spot lights this object evaluates; z, w: how many cast shadows
    point_lights: array<vec4<u32>, POINT_LIST_VEC4S>,  // indices into lights.points, 4 a slot
    spot_lights: array<vec4<u32>, SPOT_LIST_VEC4S>,    // indices into lights.spots
}

// One shadow map: a depth view rendered from a light (see src/lighting/shadow.rs).
struct ShadowView {
    view_proj: mat4x4<f32>,  // world → clip, depth in [0, 1]
    inverse: mat4x4<f32>,    // clip → world
    texel: f32,              // world size of a texel per unit of clip w
    resolution: f32,         // map side in texels
    softness: u32,           // PCF radius r in texels
    layer: u32,              // the atlas layer holding its map
    origin: vec2<u32>,       // its map's first texel in the layer (column, row)
    _pad0: vec2<u32>,
}

struct ShadowViews {
    views: array<ShadowView, MAX_SHADOW_VIEWS>,
}

// Incident light at a point: unit direction towards the light and attenuated radiance.
struct Incident {
    l: vec3<f32>,
    radiance: vec3<f32>,
}
