//! Batches across machines: `--shard I/N` splits a turntable or a multi-scene batch
//! deterministically, the shards together write exactly the frames of an unsharded run
//! (bit for bit), and `--resume` renders only the frames not already there whole.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn shade(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shade")).args(args).output().expect("shade runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn fresh(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shade_shards_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Every file under `dir` (one level of sub-folders), by relative path, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir).expect("dir").flatten() {
        let path = entry.path();
        if path.is_dir() {
            for (name, bytes) in files(&path) {
                out.insert(format!("{}/{name}", entry.file_name().to_string_lossy()), bytes);
            }
        } else {
            out.insert(entry.file_name().to_string_lossy().into_owned(), std::fs::read(&path).expect("readable"));
        }
    }
    out
}

const SIZE: [&str; 4] = ["--width", "40", "--height", "30"];

fn turntable(dir: &Path, extra: &[&str]) -> String {
    let mut args = vec!["render", "--orbit", "7", "-o", dir.to_str().expect("utf-8")];
    args.extend(SIZE);
    args.extend(extra);
    let (ok, out, err) = shade(&args);
    assert!(ok, "{args:?}: {err}");
    out
}

#[test]
fn the_shards_of_a_turntable_are_the_whole_run_bit_for_bit() {
    let (whole, sharded) = (fresh("whole"), fresh("sharded"));
    turntable(&whole, &[]);
    let mut counts = Vec::new();
    for i in 0..3 {
        let out = turntable(&sharded, &["--shard", &format!("{i}/3")]);
        counts.push(out.lines().count());
    }
    assert_eq!(counts, [3, 2, 2], "frames 1, 4, 7 | 2, 5 | 3, 6");
    let (a, b) = (files(&whole), files(&sharded));
    assert_eq!(a.len(), 7);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "the same frames");
    for (name, bytes) in &a {
        assert!(b[name] == *bytes, "{name} differs from the unsharded run");
    }

    // Resume: a missing frame and one of the wrong size are rendered again, nothing else.
    std::fs::remove_file(sharded.join("frame_0003.png")).expect("removed");
    image::RgbImage::new(10, 10).save(sharded.join("frame_0005.png")).expect("written");
    let before = std::fs::metadata(sharded.join("frame_0001.png")).and_then(|m| m.modified()).expect("mtime");
    let out = turntable(&sharded, &["--resume"]);
    let mut written: Vec<&str> = out.lines().map(|l| l.split(' ').nth(1).unwrap_or_default()).collect();
    written.sort();
    let expect = |k: u32| sharded.join(format!("frame_{k:04}.png")).display().to_string();
    assert_eq!(written, [expect(3), expect(5)], "{out}");
    assert_eq!(files(&sharded), a, "resumed = the whole run");
    let after = std::fs::metadata(sharded.join("frame_0001.png")).and_then(|m| m.modified()).expect("mtime");
    assert_eq!(before, after, "a whole frame is not written again");
    let (ok, out, err) = shade(&[
        "render",
        "--orbit",
        "7",
        "-o",
        sharded.to_str().expect("utf-8"),
        "--resume",
        "--width",
        "40",
        "--height",
        "30",
    ]);
    assert!(ok && out.is_empty(), "{out}");
    assert_eq!(err.trim(), "nothing to render: 7 of 7 frames are this run's, 7 of them already written");
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&sharded);
}

#[test]
fn a_multi_scene_batch_splits_by_scene_and_refuses_a_bad_shard() {
    let scenes = ["assets/scenes/point.toml", "assets/scenes/spot.toml", "assets/scenes/directional.toml"];
    let root = env!("CARGO_MANIFEST_DIR");
    let paths: Vec<String> = scenes.iter().map(|s| format!("{root}/{s}")).collect();
    let (whole, sharded) = (fresh("batch_whole"), fresh("batch_sharded"));
    let run = |dir: &Path, extra: &[&str]| {
        let mut args: Vec<&str> = vec!["render"];
        args.extend(paths.iter().map(String::as_str));
        args.extend(["-o", dir.to_str().expect("utf-8")]);
        args.extend(SIZE);
        args.extend(extra);
        let (ok, _, err) = shade(&args);
        assert!(ok, "{err}");
    };
    run(&whole, &[]);
    run(&sharded, &["--shard", "1/2"]);
    assert_eq!(files(&sharded).keys().collect::<Vec<_>>(), ["spot.png"], "shard 1 of 2: the second scene");
    run(&sharded, &["--shard", "0/2"]);
    assert_eq!(files(&sharded), files(&whole));
    for bad in ["3/3", "1", "a/2", "1/0"] {
        let (ok, _, err) = shade(&["render", "--orbit", "2", "-o", sharded.to_str().expect("utf-8"), "--shard", bad]);
        assert!(!ok);
        assert_eq!(err.trim(), format!("error: --shard {bad}: expected I/N with 0 <= I < N, e.g. 0/4"));
    }
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&sharded);
}

/// The Kubernetes example's command, as its manifest writes it, for each completion index
/// of its Indexed Job (paths mapped from the image onto this checkout; the frames made
/// small): the four pods together write the whole turntable. No cluster is needed to
/// check that the command the pods run does what the manifest says.
#[test]
fn the_kubernetes_indexed_job_command_renders_the_whole_turntable() {
    let root = env!("CARGO_MANIFEST_DIR");
    let manifest =
        std::fs::read_to_string(format!("{root}/examples/batch/turntable-indexed-job.yaml")).expect("manifest");
    let completions: u32 = manifest
        .lines()
        .find_map(|l| l.trim().strip_prefix("completions:"))
        .and_then(|v| v.trim().parse().ok())
        .expect("completions");
    assert!(manifest.contains("completionMode: Indexed"));
    // The container's shell command: the `args` item, folded over its lines as YAML does.
    let start = manifest.find("- exec shade render").expect("the pod's command");
    let block: Vec<&str> = manifest[start..].lines().take_while(|l| !l.trim().ends_with(':')).collect();
    let command = block.join(" ").trim_start_matches(['-', ' ']).split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(command.contains(&format!("--shard \"${{JOB_COMPLETION_INDEX}}/{completions}\"")), "{command}");
    let frames = fresh("k8s");
    let local = command
        .replace("exec shade", &format!("exec {}", env!("CARGO_BIN_EXE_shade")))
        .replace("/opt/shade/", &format!("{root}/"))
        .replace("-o /frames", &format!("-o {}", frames.display()));
    for index in 0..completions {
        let out = Command::new("sh")
            .args(["-c", &format!("{local} --width 32 --height 24 -q")])
            .env("JOB_COMPLETION_INDEX", index.to_string())
            .output()
            .expect("sh runs");
        assert!(out.status.success(), "pod {index}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let orbit: usize = command
        .split("--orbit ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("--orbit N");
    let written = files(&frames);
    assert_eq!(written.len(), orbit, "the pods wrote every frame once");
    assert!((1..=orbit).all(|k| written.contains_key(&format!("frame_{k:04}.png"))));
    let _ = std::fs::remove_dir_all(&frames);
}
