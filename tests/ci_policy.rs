//! The CI's skip policy (`tests/common/skip.rs`): `.ci/allowed-skips` is well formed, and its
//! lines match tests by name or prefix, per driver, only with a reason.

use shade_test_common as common;

use common::skip::allows;

#[test]
fn allowed_skips_match_by_name_prefix_and_driver() {
    assert!(allows("viewer/ | swiftshader | cannot present", "viewer/panel", "swiftshader"));
    assert!(!allows("viewer/ | swiftshader | cannot present", "viewer/panel", "lavapipe"));
    assert!(allows("gltf/samples | * | absent", "gltf/samples", "lavapipe"));
    assert!(!allows("gltf/samples | * | absent", "gltf/samples_more", "lavapipe"));
    assert!(!allows("gltf/samples | * |", "gltf/samples", "lavapipe"), "a reason is required");
    assert!(!allows("gltf/samples | absent", "gltf/samples", "lavapipe"), "three fields");
}

#[test]
fn every_allowed_skip_names_a_test_a_driver_and_a_reason() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/.ci/allowed-skips")).expect("reads");
    let lines: Vec<&str> = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')).collect();
    assert!(!lines.is_empty());
    for line in lines {
        let fields: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(fields.len(), 3, "{line}");
        assert!(["lavapipe", "swiftshader", "*"].contains(&fields[1]), "{line}: unknown driver");
        assert!(fields[2].len() > 20, "{line}: say why");
        let binary = fields[0].split('/').next().unwrap_or_default();
        let file = format!("{}/tests/{binary}.rs", env!("CARGO_MANIFEST_DIR"));
        assert!(std::path::Path::new(&file).exists(), "{line}: no test binary {binary}");
    }
}
