//! Every WGSL file and every specialisation parses and validates with naga; no GPU needed.

use shade::plan::FeatureSet;
use shade::plan::{Alpha, Variant};
use shade::shader::reach::specialized_module;
use shade::shader::{self, FORWARD_WGSL, LIGHTING_WGSL, TYPES_WGSL};

#[test]
fn library_and_forward_shaders_validate() {
    let mut sources = shader::all_sources();
    sources.push(("library", shader::library_source()));
    for (name, source) in sources {
        if let Err(e) = shader::validate(&source) {
            panic!("{name} shader does not validate:\n{e}");
        }
    }
}

#[test]
fn shader_files_are_all_included() {
    let source = shader::forward_source_example();
    for file in [TYPES_WGSL, LIGHTING_WGSL, FORWARD_WGSL] {
        assert!(source.contains(file));
    }
    let files: Vec<_> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders"))
        .expect("shaders/ exists")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "wgsl"))
        .collect();
    for f in files {
        let text = std::fs::read_to_string(f.path()).expect("readable shader");
        let used = source.contains(&text) || shade::shader::all_sources().iter().any(|(_, s)| s.contains(&text));
        assert!(used, "{} is not part of any shader shade builds", f.path().display());
    }
}

#[test]
fn every_specialisation_validates() {
    let mut errors = Vec::new();
    let mut count = 0;
    for point_lights in [0, 1, 7, shade::lighting::constants::MAX_POINT_LIGHTS] {
        for spot_lights in [0, 2, shade::lighting::constants::MAX_SPOT_LIGHTS] {
            for directional_lights in [0, 1, shade::lighting::constants::MAX_DIRECTIONAL_LIGHTS] {
                for bits in 0..64u32 {
                    let on = |k: u32| bits & (1 << k) != 0;
                    let f = FeatureSet {
                        point_lights,
                        point_ranges: on(5),
                        spot_lights,
                        directional_lights,
                        ambient: on(0),
                        specular: on(1),
                        emission: on(2),
                        blinn: on(3),
                        gouraud: false,
                        flat: false,
                        textures: false,
                        vertex_colors: false,
                        alpha_mask: false,
                        alpha_blend: false,
                        msaa: 4,
                        half: on(3) && on(5),
                        // Shadowed lights in a spread of combinations with the rest.
                        shadowed_points: if on(1) { point_lights.min(2) } else { 0 },
                        shadowed_spots: if on(2) { spot_lights.min(1) } else { 0 },
                        shadowed_directionals: if on(0) { directional_lights.min(1) } else { 0 },
                        runtime: false,
                    };
                    let variant = if on(4) { Variant::gouraud() } else { Variant::default() };
                    count += 1;
                    if let Err(e) = specialized_module(&f, &variant) {
                        errors.push(format!("{f}, {variant:?}: {e}"));
                    }
                }
            }
        }
    }
    assert!(errors.is_empty(), "{} of {count} specialisations fail validation:\n{}", errors.len(), errors.join("\n"));
}

#[test]
fn prelude_carries_the_rust_constants() {
    let prelude = shader::prelude();
    for (name, _, value) in shade::lighting::constants::wgsl_constants() {
        assert!(prelude.contains(&format!("const {name}")) && prelude.contains(&value), "{name} missing");
    }
    // No shader file spells a constant of its own.
    for file in [TYPES_WGSL, LIGHTING_WGSL, FORWARD_WGSL] {
        assert!(!file.contains("const MAX_"), "a shader file defines a MAX_ constant itself");
    }
}

#[test]
fn every_draw_variant_validates() {
    let f = FeatureSet::of(&shade::Scene::default_scene());
    let mut errors = Vec::new();
    for bits in 0..32u32 {
        let on = |k: u32| bits & (1 << k) != 0;
        for alpha in [Alpha::Opaque, Alpha::Mask, Alpha::Blend] {
            let variant = Variant {
                gouraud: on(0),
                base_texture: on(1),
                emissive_texture: on(2),
                vertex_colors: on(3),
                alpha,
                cull_back: on(4),
                raycast: false,
            };
            if let Err(e) = specialized_module(&f, &variant) {
                errors.push(format!("{variant:?}: {e}"));
            }
        }
    }
    for msaa in [1, 4] {
        let f = FeatureSet { msaa, ..f };
        let variant = Variant { raycast: true, ..Default::default() };
        if let Err(e) = specialized_module(&f, &variant) {
            errors.push(format!("ray-cast sphere, MSAA {msaa}: {e}"));
        }
    }
    assert!(errors.is_empty(), "{} of 98 variants fail validation:\n{}", errors.len(), errors.join("\n"));
}
