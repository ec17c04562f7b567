//! Exact-match regression hashes of a few GPU frames, keyed by the driver: lavapipe
//! is bit-exact run to run, so any change in output is noticed. A driver with no
//! recorded hashes (another GPU, or lavapipe on a CPU of another vector width) is
//! skipped (`common::skip`: printed, logged, and under CI allowed by `.ci/allowed-skips`);
//! both drivers CI runs (lavapipe, SwiftShader) have theirs.
//! `SHADE_BLESS=1 cargo test --test golden_hashes` records the current hashes, after the
//! oracle tests (`tests/oracle.rs`, `tests/truth.rs`) have explained the change.

use shade_test_common as common;

use shade::{Frame, Scene};
use std::collections::BTreeMap;

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/hashes.toml");
const SCENES: [&str; 5] = ["default", "spot", "all_lights", "shapes", "shadows_point"];

/// FNV-1a over the float frame's bits.
fn hash(frame: &Frame) -> String {
    let bytes: Vec<u8> = frame.pixels.iter().flatten().flat_map(|v| v.to_bits().to_le_bytes()).collect();
    fnv(&bytes)
}

type Table = BTreeMap<String, BTreeMap<String, String>>;

/// The driver library the Vulkan loader was pointed at (`VK_DRIVER_FILES`'s first manifest's
/// `library_path`), named with its size and a hash of its bytes: a driver build. SwiftShader
/// names no version, and a package update may change its output, so hashes are kept per
/// build; an unrecorded build is a listed skip (`.ci/allowed-skips`), not a failure.
fn driver_build() -> String {
    let Ok(files) = std::env::var("VK_DRIVER_FILES") else { return "(loader's default)".into() };
    let manifest = std::path::PathBuf::from(files.split(':').next().unwrap_or_default());
    let text = std::fs::read_to_string(&manifest).unwrap_or_default();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
    let library = json["ICD"]["library_path"].as_str().unwrap_or_default();
    let path = manifest.parent().unwrap_or(std::path::Path::new("/")).join(library);
    let bytes = std::fs::read(&path).unwrap_or_default();
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    format!("{name} {} bytes {}", bytes.len(), fnv(&bytes))
}

fn fnv(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    format!("{h:016x}")
}

#[test]
fn gpu_frames_match_recorded_hashes() {
    let mut renderer = common::renderer();
    let info = renderer.context().adapter.get_info();
    let driver = format!("{} | {} | {}", info.name, info.driver_info, driver_build());
    let mut actual = BTreeMap::new();
    for name in SCENES {
        let mut scene =
            Scene::load(format!("{}/assets/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))).expect("scene");
        scene.output.width = 256;
        scene.output.height = 192;
        actual.insert(name.to_owned(), hash(&common::gpu(&mut renderer, &scene)));
    }
    let text = std::fs::read_to_string(FILE).unwrap_or_default();
    let mut table: Table = toml::from_str(&text).expect("hashes.toml parses");
    if std::env::var_os("SHADE_BLESS").is_some() {
        table.insert(driver.clone(), actual);
        std::fs::write(FILE, toml::to_string(&table).expect("serialises")).expect("hashes.toml written");
        eprintln!("recorded hashes for {driver}");
        return;
    }
    let Some(expected) = table.get(&driver) else {
        return common::skip::skip(
            "golden_hashes/gpu_frames_match_recorded_hashes",
            &format!("no hashes for {driver}"),
        );
    };
    let changed: Vec<&str> = SCENES.iter().copied().filter(|s| actual.get(*s) != expected.get(*s)).collect();
    assert!(
        changed.is_empty(),
        "GPU output changed on {driver} for {changed:?}.\n\
         A hash is a tripwire, not a truth: before re-blessing, run the oracle tests \
         (`cargo test --test oracle --test truth`), which hold every formula to a closed form and an \
         independent ray-caster, and say in the commit which of them explains the change. Only then \
         SHADE_BLESS=1 cargo test --test golden_hashes records the new output."
    );
}
