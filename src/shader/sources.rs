//! The WGSL files under `shaders/`, included at build time; [`file`] is how the shader
//! builders read them (with the debug-only test hook of the module doc of [`crate::shader`]).

use std::borrow::Cow;

/// The environment variable of the test hook (debug builds only): a folder whose `*.wgsl`
/// files replace the built-in files of the same path relative to `shaders/`.
pub const SHADER_DIR_VAR: &str = "SHADE_SHADER_DIR";

/// The text of `shaders/{path}`: `builtin` (its `include_str!`), or, in debug builds where
/// [`SHADER_DIR_VAR`] names a folder holding `path`, that file's text instead (a test hook
/// for mutation testing, `scripts/wgsl_mutants.py`). Release builds always return `builtin`.
#[cfg(debug_assertions)]
pub(crate) fn file(path: &str, builtin: &'static str) -> Cow<'static, str> {
    let Some(dir) = std::env::var_os(SHADER_DIR_VAR) else {
        return Cow::Borrowed(builtin);
    };
    match std::fs::read_to_string(std::path::Path::new(&dir).join(path)) {
        Ok(text) => Cow::Owned(text),
        Err(_) => Cow::Borrowed(builtin),
    }
}

/// The text of `shaders/{path}`: always `builtin` (the test hook exists in debug builds only).
#[cfg(not(debug_assertions))]
#[inline(always)]
pub(crate) fn file(_path: &str, builtin: &'static str) -> Cow<'static, str> {
    Cow::Borrowed(builtin)
}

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

/// `shaders/display.wgsl`: exposure and tone maps (after [`crate::output::display::wgsl_constants`]).
pub const DISPLAY_WGSL: &str = include_str!("../../shaders/display.wgsl");

/// `shaders/present.wgsl`: the viewer's present pass (after the display transform).
pub const PRESENT_WGSL: &str = include_str!("../../shaders/present.wgsl");

/// `shaders/lines.wgsl`: the viewer's normals overlay (standalone).
pub const LINES_WGSL: &str = include_str!("../../shaders/lines.wgsl");

/// `shaders/assign.wgsl`: the cluster assignment's compute passes (standalone).
pub const ASSIGN_WGSL: &str = include_str!("../../shaders/assign.wgsl");

/// `shaders/half.wgsl`: the mixed-precision accumulation.
pub const HALF_WGSL: &str = include_str!("../../shaders/half.wgsl");

/// The generator's fragments, `shaders/fragments/NAME.wgsl`: each alternative a feature
/// set or variant picks between, listed here once.
pub mod fragments {
    /// Masked draws: `alpha_test` discards below the cutoff.
    pub const ALPHA_MASK: &str = include_str!("../../shaders/fragments/alpha_mask.wgsl");
    /// Every other draw: `alpha_test` does nothing (the module holds no `discard`).
    pub const ALPHA_NONE: &str = include_str!("../../shaders/fragments/alpha_none.wgsl");
    /// With shadowed lights: the triangle's plane from screen derivatives.
    pub const DERIVATIVES_SHADOWED: &str = include_str!("../../shaders/fragments/derivatives_shadowed.wgsl");
    /// Without: no derivatives.
    pub const DERIVATIVES_PLAIN: &str = include_str!("../../shaders/fragments/derivatives_plain.wgsl");
    /// The base colour texture's bindings.
    pub const BASE_TEXTURE: &str = include_str!("../../shaders/fragments/base_texture.wgsl");
    /// The emissive texture's bindings.
    pub const EMISSIVE_TEXTURE: &str = include_str!("../../shaders/fragments/emissive_texture.wgsl");
    /// Shadow pass: a masked caster's base-texture alpha.
    pub const BASE_ALPHA_TEXTURED: &str = include_str!("../../shaders/fragments/base_alpha_textured.wgsl");
    /// Shadow pass: casters without a base texture.
    pub const BASE_ALPHA_NONE: &str = include_str!("../../shaders/fragments/base_alpha_none.wgsl");
    /// Clustered scenes: the cluster grid's bindings and `cluster_cell`.
    pub const CLUSTERS: &str = include_str!("../../shaders/fragments/clusters.wgsl");
    /// Directional lights with cascades: `cascade_weight` and `directional_cascaded`.
    pub const CASCADES: &str = include_str!("../../shaders/fragments/cascades.wgsl");
    /// Scenes with rect lights: Lambert's polygon formula and the LTC specular.
    pub const AREA: &str = include_str!("../../shaders/fragments/area.wgsl");

    /// Every fragment by name (its file stem), for the tests.
    pub const ALL: [(&str, &str); 11] = [
        ("alpha_mask", ALPHA_MASK),
        ("alpha_none", ALPHA_NONE),
        ("derivatives_shadowed", DERIVATIVES_SHADOWED),
        ("derivatives_plain", DERIVATIVES_PLAIN),
        ("base_texture", BASE_TEXTURE),
        ("emissive_texture", EMISSIVE_TEXTURE),
        ("base_alpha_textured", BASE_ALPHA_TEXTURED),
        ("base_alpha_none", BASE_ALPHA_NONE),
        ("clusters", CLUSTERS),
        ("cascades", CASCADES),
        ("area", AREA),
    ];
}
