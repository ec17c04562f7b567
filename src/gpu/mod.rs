//! Everything that touches wgpu: device set-up, GPU-layout structs, pipelines specialised
//! per feature set, uniform packing, recording a frame's passes from its plan, readback.

mod assign;
mod context;
mod encode;
pub mod layout;
mod meshes;
mod options;
mod pack;
mod pipelines;
pub mod readback;
mod renderer;
mod shadows;
mod textures;
mod timing;
mod uniforms;

pub use context::Context;
pub use options::{Probe, Recording, Rendered};
pub use renderer::Renderer;
pub use uniforms::{eye_object, object_matrices, surface_alpha};
