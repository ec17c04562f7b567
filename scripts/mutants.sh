#!/usr/bin/env bash
# Mutation testing of shade's Rust (issues #18 and #24), with cargo-mutants, in two harnesses
# that compile parts of src/ without wgpu (the main crate takes ~4 minutes per mutant on two
# cores; these take seconds to a minute). The results and every survivor's verdict:
# docs/mutants.md. The WGSL has its own mutator: scripts/wgsl_mutants.py.
#
#   scripts/mutants.sh [maths] [ARGS]   the lighting maths, the shadow lookup, the normals, the
#                                       camera and the transform (mutants/Cargo.toml) against
#                                       tests/maths.rs and tests/lighting_props.rs (~30 min)
#   scripts/mutants.sh core GROUP [ARGS]
#                                       every module without wgpu (mutants/core/), GROUP one of
#                                       reach, display, compare, clusters, model, or all, against
#                                       the main suite's files for it, whose GPU tests are skipped
#                                       there (mutants/core/common.rs stands in for tests/common)
#
# ARGS go to cargo-mutants (e.g. --re safe_pow, --shard 1/4). Each run's outcome lands in
# target/mutants/ (maths) or target/mutants-core/GROUP/; builds of the core harness are kept in
# target/mutants-core-target between runs. Not part of CI. Needs `cargo install cargo-mutants`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
mode=maths
if [ "${1:-}" = maths ] || [ "${1:-}" = core ]; then
    mode="$1"
    shift
fi

# A scratch copy of the tracked files (no target/), with a harness manifest as its Cargo.toml
# and the harness's crate root at the tree's root, so mutated files keep their src/ paths.
scratch_tree() {
    local tree="$1" manifest="$2" crate_root="$3"
    rm -rf "$tree"
    mkdir -p "$tree"
    (cd "$root" && git ls-files -z --cached --others --exclude-standard | xargs -0 cp -p --parents -t "$tree")
    cp "$manifest" "$tree/Cargo.toml"
    sed 's|"\.\./src/|"src/|' "$crate_root" >"$tree/lib.rs"
    cp "$root/Cargo.lock" "$tree/Cargo.lock"
}

if [ "$mode" = maths ]; then
    tree="$root/target/mutants-tree"
    scratch_tree "$tree" "$root/mutants/Cargo.toml" "$root/mutants/lib.rs"
    rm -f "$tree/Cargo.lock"
    cd "$tree"
    # lighting::f64 and lighting::f32 compile the same maths files: in this scratch copy f32
    # includes them (include!, which cargo-mutants does not follow), so each mutant is listed
    # once and still changes both (inner doc comments, which include! refuses, become plain).
    sed -i 's|^//!|// |' src/lighting/maths.rs src/lighting/shadow.rs
    perl -0pi -e 's/#\[path = "(\w+)\.rs"\]\nmod (\w+);/mod $2 {\n    include!("$1.rs");\n}/g' src/lighting/f32.rs
    exec cargo mutants --no-shuffle \
        -f src/lighting/maths.rs -f src/lighting/shadow.rs -f src/geometry/normals.rs \
        -f src/scene/camera.rs -f src/geometry/transform.rs \
        --output "$root/target/mutants" "$@"
fi

group="${1:?usage: scripts/mutants.sh core reach|display|compare|clusters|model|all [ARGS]}"
shift
# Per group: the files mutated and the test binaries that should catch them (cargo-mutants
# builds and runs only these for each mutant). The tests skipped are the GPU and command-line
# tests of those files: they cannot run without wgpu and the shade binary.
skip=(
    wgsl_display_transform_matches_rust
    four_thousand_ranged_lights_render_on_both_backends_and_agree
    clustering_and_per_object_lists_draw_the_same_pixels
    no_light_is_missing_where_it_reaches_in_the_hard_cases
    the_culling_error_stays_below_the_stated_bound
    storage_lights_that_nothing_culls_are_looped_without_lists
    shade_info_and_render_v_report_each_lights_reach
    the_last_depth_slice_lists_its_own_lights
)
case "$group" in
    reach) files=(src/plan/reach.rs) tests=(--test=many_lights) ;;
    display) files=(src/output/display.rs) tests=(--test=display) ;;
    compare) files=(src/compare/mod.rs) tests=(--test=compare) ;;
    clusters) files=(src/plan/clusters.rs) tests=(--test=many_lights) ;;
    model) files=(src/budget/model.rs) tests=(--lib --test=budget_model) ;;
    all)
        for g in reach display compare clusters model; do
            "$0" core "$g" "$@"
        done
        exit 0
        ;;
    *)
        echo "unknown group $group: reach, display, compare, clusters, model or all" >&2
        exit 2
        ;;
esac
tree="$root/target/mutants-core-tree"
scratch_tree "$tree" "$root/mutants/core/Cargo.toml" "$root/mutants/core/core.rs"
cp "$root/mutants/core/common.rs" "$tree/tests/common/mod.rs"
cp "$root/mutants/core/common.toml" "$tree/tests/common/Cargo.toml"
cp "$root/mutants/core/main.rs" "$tree/main.rs"
# The two wgpu error types of src/error.rs, replaced by a stand-in of the same names.
sed -i '0,/^use std::fmt;/s//use std::fmt;\n\n\/\/\/ Stand-ins for the wgpu errors (mutation harness).\nmod wgpu {\n    #[derive(Debug, thiserror::Error)]\n    #[error("wgpu stand-in")]\n    pub struct Error;\n    pub type RequestDeviceError = Error;\n}/' \
    "$tree/src/error.rs"
cd "$tree"
skips=()
for s in "${skip[@]}"; do skips+=(--skip "$s"); done
cargo_args=()
for t in "${tests[@]}"; do cargo_args+=("--cargo-arg=$t"); done
mkdir -p "$root/target/mutants-core/$group"
start=$(date +%s)
status=0
CARGO_TARGET_DIR="$root/target/mutants-core-target" cargo mutants --in-place --no-shuffle \
    "${files[@]/#/--file=}" "${cargo_args[@]}" --minimum-test-timeout 60 \
    --output "$root/target/mutants-core/$group" "$@" -- -- "${skips[@]}" || status=$?
echo "core $group: $(($(date +%s) - start)) s (cargo-mutants exit $status; 2 = survivors, 3 = timeouts)"
exit "$status"
