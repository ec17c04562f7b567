//! Constants shared by the Rust lighting maths and the WGSL shaders.
//!
//! `crate::gpu::shader` writes each of these into the WGSL prelude, so the
//! shaders never spell a number of their own.

/// Capacity of the uniform point-light array.
pub const MAX_POINT_LIGHTS: u32 = 128;
/// Capacity of the uniform spot-light array.
pub const MAX_SPOT_LIGHTS: u32 = 64;
/// Capacity of the uniform directional-light array.
pub const MAX_DIRECTIONAL_LIGHTS: u32 = 16;

/// Lower bound on `d²` (length²) in the inverse-square falloff, so a light at
/// the shaded point gives a large but finite value.
pub const MIN_DIST_SQ: f64 = 1e-12;
/// Squared length below which a vector is treated as zero when normalising.
pub const MIN_VEC_LEN_SQ: f64 = 1e-30;

/// Largest outgoing radiance: the largest finite `f16`, so every float target stores it.
pub const MAX_RADIANCE: f64 = 65504.0;

/// Every constant above as `(name, WGSL type, value)`, for the WGSL prelude.
pub fn wgsl_constants() -> Vec<(&'static str, &'static str, String)> {
    vec![
        ("MAX_POINT_LIGHTS", "u32", format!("{MAX_POINT_LIGHTS}u")),
        ("MAX_SPOT_LIGHTS", "u32", format!("{MAX_SPOT_LIGHTS}u")),
        ("MAX_DIRECTIONAL_LIGHTS", "u32", format!("{MAX_DIRECTIONAL_LIGHTS}u")),
        ("POINT_LIST_VEC4S", "u32", format!("{}u", MAX_POINT_LIGHTS / 4)),
        ("SPOT_LIST_VEC4S", "u32", format!("{}u", MAX_SPOT_LIGHTS / 4)),
        ("MIN_DIST_SQ", "f32", format!("{MIN_DIST_SQ:e}")),
        ("MIN_VEC_LEN_SQ", "f32", format!("{MIN_VEC_LEN_SQ:e}")),
        ("MAX_RADIANCE", "f32", format!("{MAX_RADIANCE:?}")),
    ]
}
