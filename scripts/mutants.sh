#!/usr/bin/env bash
# Mutation testing of shade's maths (issue #18): cargo-mutants over the lighting maths, the
# shadow lookup, the normals, the camera and the transform, against the tests that check
# them against closed forms (tests/maths.rs) and f32 against f64 (tests/lighting_props.rs).
# The files are compiled alone (mutants/Cargo.toml: no wgpu), so a mutant takes seconds.
# Not part of CI (a full run takes ~30 minutes on 2 cores). Needs `cargo install cargo-mutants`.
# Usage: scripts/mutants.sh [extra cargo-mutants arguments, e.g. --re safe_pow]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tree="$root/target/mutants-tree"
rm -rf "$tree"
mkdir -p "$tree"
# The tracked files (no target/), with the harness manifest in place of the main one.
(cd "$root" && git ls-files -z --cached --others --exclude-standard | xargs -0 -I{} cp --parents {} "$tree")
cp "$root/mutants/Cargo.toml" "$tree/Cargo.toml"
# The harness's crate root at the tree's root, so mutated files keep their src/ paths.
sed 's|"\.\./src/|"src/|' "$root/mutants/lib.rs" > "$tree/lib.rs"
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
