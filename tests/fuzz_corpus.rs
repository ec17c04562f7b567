//! The fuzz targets' inputs as plain tests on stable: every seed (the example
//! scenes, the bad-input catalogue's shapes, the glTF sample models) and thousands
//! of deterministic mutations of each (byte flips, insertions, truncations) go
//! through the scene parser and the glTF importer without a panic.

use shade_test_common as common;

use common::Rng;
use std::path::Path;

fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..1 + rng.bits() % 4 {
        if v.is_empty() {
            break;
        }
        let at = (rng.bits() % v.len() as u64) as usize;
        match rng.bits() % 5 {
            0 => v[at] ^= 1 << (rng.bits() % 8),
            1 => v.insert(at, b"[]{}=\",.0-9en"[(rng.bits() % 13) as usize]),
            2 => v.truncate(at),
            3 => {
                v.remove(at);
            }
            _ => v[at] = (rng.bits() % 256) as u8,
        }
    }
    v
}

fn seeds(dir: &Path, ext: &[&str]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else { return out };
    for e in entries.filter_map(|e| e.ok()) {
        let p = e.path();
        if p.is_dir() {
            out.extend(seeds(&p, ext));
        } else if p.extension().is_some_and(|x| ext.iter().any(|e| x == *e)) {
            out.extend(std::fs::read(&p).ok());
        }
    }
    out
}

#[test]
fn scene_parser_survives_mutated_scene_files() {
    let corpus: Vec<Vec<u8>> = common::example_scenes().iter().filter_map(|p| std::fs::read(p).ok()).collect();
    assert!(corpus.len() >= 6);
    let mut rng = Rng::new(0x1234_5678_9ABC_DEF1);
    let mut runs = 0;
    for seed in &corpus {
        for _ in 0..3000 {
            let input = mutate(seed, &mut rng);
            if let Ok(text) = std::str::from_utf8(&input) {
                let _ = shade::Scene::from_toml_str(text, "fuzz.toml", "fuzz");
                runs += 1;
            }
        }
    }
    assert!(runs > 10_000, "{runs} inputs");
}

#[test]
fn gltf_importer_survives_mutated_models() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/gltf"));
    let corpus = seeds(root, &["gltf", "glb"]);
    if corpus.is_empty() {
        let why = format!("{} is absent; only synthetic glTF seeds are used", root.display());
        common::skip::skip("fuzz_corpus/gltf_seeds", &why);
    }
    let synthetic = br#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}"#;
    let path = Path::new("/nonexistent-fuzz-dir/model.gltf");
    let mut rng = Rng::new(0x0FED_CBA9_8765_4321);
    let mut runs = 0;
    for seed in corpus.iter().map(|v| v.as_slice()).chain([&synthetic[..]]) {
        for _ in 0..400 {
            let input = mutate(seed, &mut rng);
            let _ = shade::scene::gltf::import_bytes(&input, path, &Default::default());
            runs += 1;
        }
    }
    assert!(runs >= 400);
}
