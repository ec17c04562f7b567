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
        if let Err(e) = shader::validate(name, &source) {
            panic!("{e}");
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
    // Every fragment file is one the generator knows, by its file name.
    let known: Vec<&str> = shader::fragments::ALL.iter().map(|(name, _)| *name).collect();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/fragments");
    for e in std::fs::read_dir(dir).expect("shaders/fragments exists").filter_map(|e| e.ok()) {
        let stem = e.path().file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_owned();
        assert!(known.contains(&stem.as_str()), "shaders/fragments/{stem}.wgsl is not in shader::fragments::ALL");
        let text = std::fs::read_to_string(e.path()).expect("readable");
        assert_eq!(shader::fragments::ALL.iter().find(|(n, _)| *n == stem).map(|(_, t)| *t), Some(text.as_str()));
    }
}

/// Fragments that need only the library validate on their own; the others (they read the
/// object's uniforms) validate inside every generated module (`every_specialisation_validates`).
#[test]
fn fragments_validate_where_they_stand_alone() {
    use shader::fragments::*;
    for (name, fragment) in [
        ("derivatives_shadowed", DERIVATIVES_SHADOWED),
        ("derivatives_plain", DERIVATIVES_PLAIN),
        ("base_alpha_none", BASE_ALPHA_NONE),
        ("base_alpha_textured", BASE_ALPHA_TEXTURED),
        ("base_texture", BASE_TEXTURE),
        ("emissive_texture", EMISSIVE_TEXTURE),
        ("alpha_none", ALPHA_NONE),
    ] {
        let source = [shader::library_source().as_str(), fragment].join("\n");
        if let Err(e) = shader::validate(name, &source) {
            panic!("fragment {name} does not validate with the library alone:\n{e}");
        }
    }
}

#[test]
fn every_specialisation_validates() {
    let mut errors = Vec::new();
    let mut count = 0;
    for point_lights in [0, 1, 7, shade::lighting::constants::UNIFORM_POINT_LIGHTS] {
        for spot_lights in [0, 2, shade::lighting::constants::UNIFORM_SPOT_LIGHTS] {
            for directional_lights in [0, 1, shade::lighting::constants::MAX_DIRECTIONAL_LIGHTS] {
                for bits in 0..64u32 {
                    let on = |k: u32| bits & (1 << k) != 0;
                    let sphere_lights = if on(3) && on(4) == on(5) { 2 } else { 0 };
                    let rect_lights = if on(2) && on(4) != on(5) { 3 } else { 0 };
                    let disc_lights = if on(1) && on(3) != on(5) { 2 } else { 0 };
                    let f = FeatureSet {
                        point_lights,
                        point_ranges: on(5),
                        spot_lights,
                        directional_lights,
                        // Rect lights with and without specular, per pixel and per vertex.
                        rect_lights,
                        sphere_lights,
                        disc_lights,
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
                        area_samples: if on(2) && on(3) { 4 } else { 0 },
                        // Shadowed lights in a spread of combinations with the rest.
                        shadowed_points: if on(1) { point_lights.min(2) } else { 0 },
                        shadowed_spots: if on(2) { spot_lights.min(1) } else { 0 },
                        shadowed_directionals: if on(0) { directional_lights.min(1) } else { 0 },
                        shadowed_spheres: if on(1) { sphere_lights.min(1) } else { 0 },
                        shadowed_rects: if on(0) { rect_lights.min(2) } else { 0 },
                        shadowed_discs: if on(2) { disc_lights.min(1) } else { 0 },
                        cascades: on(0) && on(4) && directional_lights > 0,
                        storage_lights: false,
                        clustered: false,
                        object_lists: false,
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
                light_arrays: on(0),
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

/// The WGSL lighting, shadow and display functions and their Rust twins keep their names in
/// step: every `pub fn` of `src/lighting/{maths,shadow}.rs` and `src/output/display.rs` has a
/// WGSL function of that name and every WGSL function of `shaders/{lighting,shadow,display}.wgsl`
/// a Rust one, except the named few
/// that exist on one side by design.
#[test]
fn the_wgsl_and_rust_twins_have_the_same_names() {
    let names = |text: &str, prefix: &str| -> std::collections::BTreeSet<String> {
        text.lines()
            .filter_map(|l| l.strip_prefix(prefix))
            .map(|l| l.split('(').next().unwrap_or_default().trim().to_owned())
            .collect()
    };
    let dir = env!("CARGO_MANIFEST_DIR");
    let read = |p: &str| std::fs::read_to_string(format!("{dir}/{p}")).expect("readable");
    for (rust, wgsl) in [
        ("src/lighting/maths.rs", "shaders/lighting.wgsl"),
        ("src/lighting/shadow.rs", "shaders/shadow.wgsl shaders/fragments/cascades.wgsl"),
        ("src/output/display.rs", "shaders/display.wgsl"),
    ] {
        let wgsl_text: String = wgsl.split(' ').map(read).collect();
        let (r, w) = (names(&read(rust), "pub fn "), names(&wgsl_text, "fn "));
        // `shade` and `shade_visible` are generated per feature set on the GPU (src/shader/specialize.rs);
        // the `*_shadowed` lookups and `stored_depth` read the frame's maps, which the CPU reads in
        // src/reference/shadow.rs.
        // `wgsl_constants` writes the WGSL's constants. `cascade_blend`'s loop is written out in
        // `directional_cascaded`, the cascades' lookup. `perp_dot` is glam's `Vec2::perp_dot` in Rust.
        let rust_only = ["shade", "shade_visible", "wgsl_constants", "cascade_blend"];
        let wgsl_only = [
            "point_shadowed",
            "spot_shadowed",
            "directional_shadowed",
            "directional_cascaded",
            "soft_shadowed",
            "stored_depth",
            "perp_dot",
        ];
        let missing_wgsl: Vec<_> = r.iter().filter(|n| !w.contains(*n) && !rust_only.contains(&n.as_str())).collect();
        let missing_rust: Vec<_> = w.iter().filter(|n| !r.contains(*n) && !wgsl_only.contains(&n.as_str())).collect();
        assert!(missing_wgsl.is_empty(), "{rust} functions without a twin in {wgsl}: {missing_wgsl:?}");
        assert!(missing_rust.is_empty(), "{wgsl} functions without a twin in {rust}: {missing_rust:?}");
    }
}
