//! The WGSL files under `shaders/`, included at build time.

/// `shaders/types.wgsl`: the GPU-layout structs.
pub const TYPES_WGSL: &str = include_str!("../../shaders/types.wgsl");

/// `shaders/lighting.wgsl`: the pure lighting functions.
pub const LIGHTING_WGSL: &str = include_str!("../../shaders/lighting.wgsl");

/// `shaders/forward.wgsl`: bindings and entry points of the forward pass.
pub const FORWARD_WGSL: &str = include_str!("../../shaders/forward.wgsl");

/// `shaders/shadow.wgsl`: shadow-map lookups (in shaders with shadowed lights only).
pub const SHADOW_WGSL: &str = include_str!("../../shaders/shadow.wgsl");

/// `shaders/shadow_pass.wgsl`: the depth-only shadow pass.
pub const SHADOW_PASS_WGSL: &str = include_str!("../../shaders/shadow_pass.wgsl");

/// `shaders/raycast.wgsl`: the fragment stage of ray-cast spheres.
pub const RAYCAST_WGSL: &str = include_str!("../../shaders/raycast.wgsl");

/// `shaders/probes.wgsl`: the benchmark probes' fragment entry points.
pub const PROBES_WGSL: &str = include_str!("../../shaders/probes.wgsl");

/// `shaders/parity.wgsl`: the compute harness of the lighting parity test.
pub const PARITY_WGSL: &str = include_str!("../../shaders/parity.wgsl");

/// `shaders/present.wgsl`: the viewer's sRGB present pass (standalone).
pub const PRESENT_WGSL: &str = include_str!("../../shaders/present.wgsl");

/// `shaders/lines.wgsl`: the viewer's normals overlay (standalone).
pub const LINES_WGSL: &str = include_str!("../../shaders/lines.wgsl");

/// `shaders/half.wgsl`: the mixed-precision accumulation.
pub const HALF_WGSL: &str = include_str!("../../shaders/half.wgsl");
