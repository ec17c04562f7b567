//! The Slurm example (`examples/batch/slurm_turntable.sbatch`) run as written on a
//! single-node Slurm that the test starts (`scripts/slurm_single_node.sh`: munged,
//! slurmctld and slurmd in a private folder): a job array of three tasks renders a
//! turntable in shards, and their union is, bit for bit, the frames of one unsharded run.
//! Skipped with one line where Slurm cannot start here (not installed, not root);
//! `.ci/test` installs `slurm-wlm` and `munge`.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
                .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).expect("readable")))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn a_slurm_job_array_renders_the_turntable_in_shards() {
    let root = env!("CARGO_MANIFEST_DIR");
    let work = std::env::temp_dir().join(format!("shade_slurm_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("work dir");
    let (sharded, whole) = (work.join("sharded"), work.join("whole"));
    let size = "--width 40 --height 30";
    let out = Command::new("bash")
        .current_dir(root)
        .arg(format!("{root}/scripts/slurm_single_node.sh"))
        .arg(work.join("slurm"))
        .args(["timeout", "300", "sbatch", "--wait", "--array=0-2", "--quiet"])
        .arg(format!("--output={}/task-%a.log", work.display()))
        .arg("examples/batch/slurm_turntable.sbatch")
        .env("SHADE", env!("CARGO_BIN_EXE_shade"))
        .env("SCENE", "assets/scenes/spot.toml")
        .env("FRAMES", "7")
        .env("OUT", &sharded)
        .env("EXTRA_ARGS", size)
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    if out.status.code() == Some(77) {
        eprintln!("notice: the Slurm test is skipped: {}", stdout.trim());
        return;
    }
    let logs: String =
        (0..3).map(|i| std::fs::read_to_string(work.join(format!("task-{i}.log"))).unwrap_or_default()).collect();
    assert!(out.status.success(), "the job array failed: {stdout}{}\n{logs}", String::from_utf8_lossy(&out.stderr));
    // Each task wrote its shard: 3 + 2 + 2 lines, one per frame.
    assert_eq!(logs.lines().filter(|l| l.starts_with("wrote ")).count(), 7, "{logs}");
    let mut args = vec!["render", "assets/scenes/spot.toml", "--orbit", "7", "-q", "-o"];
    let whole_s = whole.to_str().expect("utf-8").to_owned();
    args.push(&whole_s);
    args.extend(size.split(' '));
    let status = Command::new(env!("CARGO_BIN_EXE_shade")).current_dir(root).args(&args).status().expect("runs");
    assert!(status.success());
    let (a, b) = (files(&whole), files(&sharded));
    assert_eq!(a.len(), 7);
    assert!(a == b, "the shards' union differs from the unsharded run: {:?} vs {:?}", a.keys(), b.keys());
    let _ = std::fs::remove_dir_all(&work);
}
