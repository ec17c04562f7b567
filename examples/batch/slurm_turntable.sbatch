#!/usr/bin/env bash
# A turntable split across a Slurm job array: each array task renders one shard
# (`--shard I/N`: every N-th frame from the I-th), and `--resume` lets a requeued or
# restarted task skip the frames it already wrote. The union of the shards is, bit for
# bit, the frames of one unsharded run (tests/shards.rs; tests/slurm.rs runs this file
# on a single-node Slurm).
#
#   sbatch examples/batch/slurm_turntable.sbatch                 # 4 tasks, from the repository root
#   sbatch --array=0-15 examples/batch/slurm_turntable.sbatch    # 16 shards
#   SCENE=my.toml FRAMES=360 OUT=/shared/turntable sbatch examples/batch/slurm_turntable.sbatch
#
# OUT must be a folder every node sees (a shared file system). SHADE names the binary
# (default: `shade` on PATH, else target/release/shade).
#SBATCH --job-name=shade-turntable
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --output=shade-turntable-%A_%a.log
set -euo pipefail

scene="${SCENE:-assets/scenes/all_lights.toml}"
frames="${FRAMES:-120}"
out="${OUT:-turntable}"
shade="${SHADE:-$(command -v shade || echo target/release/shade)}"
index="${SLURM_ARRAY_TASK_ID:?run me with sbatch (a job array)}"
# Slurm gives the array's size; the highest index + 1 where it does not.
count="${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}"

mkdir -p "$out"
exec "$shade" render "$scene" --orbit "$frames" -o "$out" --shard "$index/$count" --resume ${EXTRA_ARGS:-}
