//! WGSL assembly and validation: the files under `shaders/` joined with what
//! [`specialize`] generates for a feature set and variant.
//!
//! A forward shader is the generated prelude (constants from [`crate::lighting::constants`]),
//! `shaders/types.wgsl`, `shaders/lighting.wgsl`, `shaders/shadow.wgsl` (with shadowed
//! lights), the generated constants, interface, `surface` and `shade`, `shaders/forward.wgsl`
//! and `shaders/raycast.wgsl` (ray-cast spheres). [`reach`] asks naga what a module contains.
//!
//! **Test hook (debug builds only).** Where the environment variable `SHADE_SHADER_DIR`
//! ([`SHADER_DIR_VAR`]) names a folder, each file there replaces the built-in `shaders/` file
//! of the same relative path (`lighting.wgsl`, `fragments/clusters.wgsl`) in every shader this
//! module builds; the other files stay built in. It lets `scripts/wgsl_mutants.py` run
//! already-built test binaries against a mutated shader without a rebuild. The `*_WGSL`
//! constants stay the built-in text; release builds (`cfg(not(debug_assertions))`) have no
//! hook and always use the built-in files.

pub mod half;
pub mod reach;
mod sources;
pub mod specialize;

pub use sources::*;

use crate::error::{Error, Result};
use crate::lighting::constants::wgsl_constants;
use crate::plan::{Alpha, FeatureSet, Variant};

/// The WGSL `const` declarations generated from the Rust constants.
pub fn prelude() -> String {
    let mut out = String::from("// Generated from src/lighting/constants.rs: do not edit.\n");
    for (name, ty, value) in wgsl_constants() {
        out.push_str(&format!("const {name}: {ty} = {value};\n"));
    }
    out.push_str(&format!("const F32_MAX: f32 = {:e};\n", f32::MAX));
    out
}

/// The prelude, types and lighting functions: the library every entry-point file builds on.
pub fn library_source() -> String {
    [prelude().as_str(), &file("types.wgsl", TYPES_WGSL), &file("lighting.wgsl", LIGHTING_WGSL)].join("\n")
}

/// The display transform: its generated constants and `shaders/display.wgsl`.
pub fn display_source() -> String {
    [crate::output::display::wgsl_constants().as_str(), &file("display.wgsl", DISPLAY_WGSL)].join("\n")
}

/// The viewer's present pass: the display transform, then the sRGB encode.
pub fn present_source() -> String {
    [display_source().as_str(), &file("present.wgsl", PRESENT_WGSL)].join("\n")
}

/// The shadow pass's shader; `textured`: alpha-masked casters read their base texture's alpha.
pub fn shadow_pass_source(textured: bool) -> String {
    let base_alpha = if textured {
        file("fragments/base_alpha_textured.wgsl", fragments::BASE_ALPHA_TEXTURED)
    } else {
        file("fragments/base_alpha_none.wgsl", fragments::BASE_ALPHA_NONE)
    };
    [library_source().as_str(), &base_alpha, &file("shadow_pass.wgsl", SHADOW_PASS_WGSL)].join("\n")
}

/// The complete forward-pass shader specialised for `features`, drawn as `variant`
/// (with the ray-cast sphere's fragment stage where the variant ray-casts).
pub fn forward_source(features: &FeatureSet, variant: &Variant) -> String {
    let generated = specialize::features_wgsl(features, variant);
    let raycast = if variant.raycast { file("raycast.wgsl", RAYCAST_WGSL) } else { "".into() };
    let shadows = if features.shadows() { file("shadow.wgsl", SHADOW_WGSL) } else { "".into() };
    // Directives come before every declaration.
    let enable = if features.half { "enable f16;\n" } else { "" };
    [enable, library_source().as_str(), &shadows, generated.as_str(), &file("forward.wgsl", FORWARD_WGSL), &raycast]
        .join("\n")
}

/// The forward shader for a representative feature set (every light kind, specular,
/// textures, vertex colours, alpha mask, per pixel): for tests and tools that need one module.
pub fn forward_source_example() -> String {
    let f = FeatureSet {
        point_lights: 2,
        point_ranges: true,
        spot_lights: 2,
        directional_lights: 1,
        rect_lights: 1,
        sphere_lights: 1,
        disc_lights: 1,
        ambient: true,
        specular: true,
        emission: true,
        blinn: false,
        gouraud: false,
        flat: false,
        textures: true,
        vertex_colors: true,
        alpha_mask: true,
        alpha_blend: false,
        msaa: 4,
        half: false,
        area_samples: 0,
        shadowed_points: 0,
        shadowed_spots: 0,
        shadowed_directionals: 0,
        shadowed_spheres: 0,
        shadowed_rects: 0,
        shadowed_discs: 0,
        cascades: false,
        storage_lights: false,
        clustered: false,
        object_lists: false,
        runtime: false,
    };
    let variant = Variant {
        base_texture: true,
        emissive_texture: true,
        vertex_colors: true,
        alpha: Alpha::Mask,
        ..Default::default()
    };
    forward_source(&f, &variant)
}

/// The forward shader with every kind of shadowed light, cascades included (for tests that
/// need one module).
pub fn forward_source_shadows() -> String {
    let f = FeatureSet {
        shadowed_points: 1,
        shadowed_spots: 1,
        shadowed_directionals: 1,
        shadowed_spheres: 1,
        sphere_lights: 2,
        shadowed_rects: 1,
        rect_lights: 2,
        shadowed_discs: 1,
        disc_lights: 2,
        cascades: true,
        point_lights: 2,
        spot_lights: 2,
        directional_lights: 2,
        ..FeatureSet::of(&crate::Scene::default_scene())
    };
    forward_source(&f, &Default::default())
}

/// The forward shader of a ray-cast sphere (for tests that need one module).
pub fn forward_source_raycast() -> String {
    let variant = Variant { raycast: true, ..Default::default() };
    forward_source(&FeatureSet::of(&crate::Scene::default_scene()), &variant)
}

/// The forward shader with the benchmark probes' entry points added (`fs_minimal_phong`, `fs_trivial`).
pub fn probe_source(features: &FeatureSet, variant: &Variant) -> String {
    [forward_source(features, variant).as_str(), &file("probes.wgsl", PROBES_WGSL)].join("\n")
}

/// The cluster assignment's compute shader: its constants from `plan::gpu_lists`, then
/// `shaders/assign.wgsl`.
pub fn assign_source() -> String {
    [crate::plan::gpu_lists::wgsl_constants().as_str(), &file("assign.wgsl", ASSIGN_WGSL)].join("\n")
}

/// The lighting parity compute shader (tests only).
pub fn parity_source() -> String {
    [library_source().as_str(), &file("parity.wgsl", PARITY_WGSL)].join("\n")
}

/// Every complete shader shade builds, by name (each is validated by the tests).
pub fn all_sources() -> Vec<(&'static str, String)> {
    vec![
        ("forward", forward_source_example()),
        ("raycast", forward_source_raycast()),
        (
            "half",
            forward_source(
                &FeatureSet { half: true, ..FeatureSet::of(&crate::Scene::default_scene()) },
                &Default::default(),
            ),
        ),
        ("probes", probe_source(&FeatureSet::of(&crate::Scene::default_scene()), &Default::default())),
        ("parity", parity_source()),
        ("shadow_pass", shadow_pass_source(false)),
        ("shadow_pass_textured", shadow_pass_source(true)),
        ("shadows", forward_source_shadows()),
        ("display", display_source()),
        ("present", present_source()),
        ("lines", file("lines.wgsl", LINES_WGSL).into_owned()),
        ("assign", assign_source()),
    ]
}

/// Parses and validates the WGSL module `name` with naga, as wgpu would; a refusal is
/// [`Error::Shader`] with naga's report.
pub fn validate(name: &str, source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo)> {
    let refused = |message: String| Error::Shader { module: name.to_owned(), message };
    let module = naga::front::wgsl::parse_str(source).map_err(|e| refused(e.emit_to_string(source)))?;
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .map_err(|e| refused(e.emit_to_string(source)))?;
    Ok((module, info))
}
