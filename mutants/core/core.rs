//! shade without its GPU: every module of the main crate's `src/` that does not use wgpu,
//! compiled from the same files (see Cargo.toml beside this file), for `scripts/mutants.sh core`.
#![allow(dead_code, missing_docs)]

#[path = "../src/budget/mod.rs"]
pub mod budget;
#[path = "../src/compare/mod.rs"]
pub mod compare;
#[path = "../src/counters.rs"]
pub mod counters;
#[path = "../src/error.rs"]
pub mod error;
#[path = "../src/geometry/mod.rs"]
pub mod geometry;
#[path = "../src/input.rs"]
pub mod input;
#[path = "../src/lighting/mod.rs"]
pub mod lighting;
#[path = "../src/output/mod.rs"]
pub mod output;
#[path = "../src/plan/mod.rs"]
pub mod plan;
#[path = "../src/prepare/mod.rs"]
pub mod prepare;
#[path = "../src/random.rs"]
pub mod random;
#[path = "../src/reference/mod.rs"]
pub mod reference;
#[path = "../src/scene/mod.rs"]
pub mod scene;
#[path = "../src/shader/mod.rs"]
pub mod shader;
#[path = "../src/texture.rs"]
pub mod texture;

pub use error::{Error, FieldError, Result};
pub use output::Frame;
pub use scene::Scene;
