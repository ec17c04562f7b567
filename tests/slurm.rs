//! The Slurm example (`examples/batch/slurm_turntable.sbatch`) run as written on a
//! single-node Slurm that the test starts (`scripts/slurm_single_node.sh`: munged,
//! slurmctld and slurmd in a private folder): a job array of three tasks renders a
//! turntable in shards, and their union is, bit for bit, the frames of one unsharded run.
//! The array runs twice: as root, and as an unprivileged user (`sbatch --uid nobody`: the
//! frames are then owned by that user). Skipped (`common::skip`; under CI an error) where
//! Slurm cannot start here (not installed, not root); `.ci/test` installs `slurm-wlm` and `munge`.

use shade_test_common as common;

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

/// Runs the example job array on a single-node Slurm started in `work/slurm`, writing the
/// shards to `out`; `as_user` submits it as that user (root only). `None` where Slurm cannot
/// start here (the script's exit 77), with the reason. The job runs in `job_dir` (which holds
/// `examples/batch/` and the scene) with the binary `shade`.
fn job_array(
    root: &str,
    work: &Path,
    out: &Path,
    as_user: Option<&str>,
    (job_dir, shade): (&Path, &Path),
) -> Result<(), String> {
    // The tasks' logs go to `out`, which Slurm opens before the script runs.
    std::fs::create_dir_all(out).expect("output folder");
    let mut sbatch = vec!["timeout".to_string(), "300".into(), "sbatch".into(), "--wait".into(), "--array=0-2".into()];
    sbatch.push("--quiet".into());
    if let Some(user) = as_user {
        sbatch.push(format!("--uid={user}"));
    }
    sbatch.push(format!("--output={}/task-%a.log", out.display()));
    sbatch.push("examples/batch/slurm_turntable.sbatch".into());
    let result = Command::new("bash")
        .current_dir(job_dir)
        .arg(format!("{root}/scripts/slurm_single_node.sh"))
        .arg(work.join("slurm"))
        .args(&sbatch)
        .env("SHADE", shade)
        .env("SCENE", "assets/scenes/spot.toml")
        .env("FRAMES", "7")
        .env("OUT", out)
        .env("EXTRA_ARGS", SIZE)
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&result.stdout);
    if result.status.code() == Some(77) {
        return Err(stdout.trim().to_owned());
    }
    let logs: String =
        (0..3).map(|i| std::fs::read_to_string(out.join(format!("task-{i}.log"))).unwrap_or_default()).collect();
    assert!(
        result.status.success(),
        "the job array failed: {stdout}{}\n{logs}",
        String::from_utf8_lossy(&result.stderr)
    );
    // Each task wrote its shard: 3 + 2 + 2 lines, one per frame.
    assert_eq!(logs.lines().filter(|l| l.starts_with("wrote ")).count(), 7, "{logs}");
    Ok(())
}

const SIZE: &str = "--width 40 --height 30";

#[test]
fn a_slurm_job_array_renders_the_turntable_in_shards() {
    use std::os::unix::fs::{MetadataExt, PermissionsExt};
    let root = env!("CARGO_MANIFEST_DIR");
    let work = std::env::temp_dir().join(format!("shade_slurm_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("work dir");
    let (sharded, as_user, whole) = (work.join("sharded"), work.join("as_user"), work.join("whole"));
    let here = (Path::new(root), Path::new(env!("CARGO_BIN_EXE_shade")));
    if let Err(why) = job_array(root, &work, &sharded, None, here) {
        return common::skip::skip("slurm/a_slurm_job_array_renders_the_turntable_in_shards", &why);
    }
    let mut args = vec!["render", "assets/scenes/spot.toml", "--orbit", "7", "-q", "-o"];
    let whole_s = whole.to_str().expect("utf-8").to_owned();
    args.push(&whole_s);
    args.extend(SIZE.split(' '));
    let out = Command::new(env!("CARGO_BIN_EXE_shade")).current_dir(root).args(&args).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (a, b) = (files(&whole), files(&sharded));
    assert_eq!(a.len(), 7);
    assert!(a == b, "the shards' union differs from the unsharded run: {:?} vs {:?}", a.keys(), b.keys());
    // Again as an unprivileged user, into a folder anyone may write: the same frames, theirs.
    std::fs::create_dir_all(&as_user).expect("folder");
    std::fs::set_permissions(&as_user, std::fs::Permissions::from_mode(0o777)).expect("chmod");
    std::fs::set_permissions(&work, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    // The user may not reach the checkout (a clone in a private temporary folder): the job's
    // files and the binary are staged where anyone may read them.
    let stage = work.join("stage");
    for file in ["examples/batch/slurm_turntable.sbatch", "assets/scenes/spot.toml"] {
        let to = stage.join(file);
        std::fs::create_dir_all(to.parent().expect("a folder")).expect("stage");
        std::fs::copy(Path::new(root).join(file), &to).expect("stage");
    }
    let binary = stage.join("shade");
    std::fs::copy(env!("CARGO_BIN_EXE_shade"), &binary).expect("stage the binary");
    for dir in ["", "examples", "examples/batch", "assets", "assets/scenes"] {
        std::fs::set_permissions(stage.join(dir), std::fs::Permissions::from_mode(0o755)).expect("chmod");
    }
    std::fs::set_permissions(&binary, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    job_array(root, &work, &as_user, Some("nobody"), (&stage, &binary)).expect("Slurm came up a moment ago");
    assert!(files(&as_user) == a, "as nobody: {:?}", files(&as_user).keys());
    let owner = std::fs::metadata(as_user.join("frame_0001.png")).expect("a frame").uid();
    assert_eq!(owner, 65534, "the user's job wrote the frames as that user (nobody)");
    let _ = std::fs::remove_dir_all(&work);
}
