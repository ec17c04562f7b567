//! Everything that touches wgpu: device set-up, GPU-layout structs, shader
//! assembly, pipelines specialised per feature set, rendering and readback.

mod context;
mod features;
pub mod half;
pub mod layout;
mod meshes;
pub mod readback;
mod renderer;
pub mod shader;
mod shadows;
pub mod specialize;
mod textures;
mod timing;

pub use context::Context;
pub use features::{Alpha, FeatureSet, Variant};
pub use renderer::{
    Probe, RenderOptions, Rendered, Renderer, draw_order, eye_object, light_lists, object_casts_shadows,
    object_matrices, object_mesh, shadow_caster, surface_alpha,
};
