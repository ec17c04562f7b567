//! What the GPU runs, for a reviewer to read: the generated forward shaders of three
//! feature sets, checked in under `tests/snapshots/`. A change to the generator or to a
//! WGSL file shows here as a diff; `SHADE_BLESS=1 cargo test --test shader_snapshots`
//! records the new text (after looking at it).

use shade::Scene;
use shade::plan::{Alpha, FeatureSet, Variant};
use shade::shader::forward_source;

fn check(name: &str, source: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots").join(format!("{name}.wgsl"));
    if std::env::var_os("SHADE_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("folder")).expect("snapshot folder");
        std::fs::write(&path, source).expect("snapshot written");
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    if expected != source {
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-output/snapshots");
        std::fs::create_dir_all(&out).expect("output folder");
        std::fs::write(out.join(format!("{name}.wgsl")), source).expect("actual written");
        let line = expected.lines().zip(source.lines()).position(|(a, b)| a != b).unwrap_or(expected.lines().count());
        panic!(
            "{name}: the generated shader differs from tests/snapshots/{name}.wgsl from line {} on \
             (actual in target/test-output/snapshots/{name}.wgsl; SHADE_BLESS=1 records it)",
            line + 1
        );
    }
}

#[test]
fn generated_shaders_match_their_snapshots() {
    // The default scene: one point light without range, an ambient light, per-pixel Phong.
    check("default_phong", &forward_source(&FeatureSet::of(&Scene::default_scene()), &Variant::default()));
    // Every light kind, specular and emission, drawn per vertex.
    check("all_kinds_gouraud", &forward_source(&FeatureSet::of(&shade::bench::all_kinds()), &Variant::gouraud()));
    // Shadowed lights of every kind, an alpha-masked textured draw.
    let shadowed = FeatureSet {
        shadowed_points: 1,
        shadowed_spots: 1,
        shadowed_directionals: 1,
        point_lights: 2,
        spot_lights: 2,
        directional_lights: 1,
        ..FeatureSet::of(&Scene::default_scene())
    };
    let masked = Variant { base_texture: true, alpha: Alpha::Mask, ..Default::default() };
    check("shadowed_masked_textured", &forward_source(&shadowed, &masked));
    // Thousands of ranged lights: the light arrays in storage, read through the clusters.
    let many = FeatureSet {
        point_lights: 4096,
        point_ranges: true,
        spot_lights: 16,
        storage_lights: true,
        clustered: true,
        ..FeatureSet::of(&Scene::default_scene())
    };
    check("clustered_storage", &forward_source(&many, &Variant::default()));
}
