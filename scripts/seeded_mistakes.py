#!/usr/bin/env python3
"""Seeds each of issue #18's mistakes into the code (Rust and WGSL alike), runs the
suite with the tests that only catch a shared mistake by accident skipped (golden hashes,
the benchmark's probe, GPU-vs-CPU agreement), and reports which tests failed. Every
mistake must be caught by an oracle test named for what it checks.

Usage: python3 scripts/seeded_mistakes.py [--only NAME] [--tests "--test oracle ..."]
The files are restored afterwards (also on Ctrl-C). Each mistake rebuilds the crate.
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name -> list of (file, old, new): every `old` must occur in its file.
MISTAKES = {
    "normals through the model matrix": [
        ("src/geometry/transform.rs", "DMat3::from_mat4(self.matrix()).inverse().transpose()", "DMat3::from_mat4(self.matrix())"),
    ],
    "range window 1 - q for 1 - q^2": [
        ("src/lighting/maths.rs", "let w = (1.0 - q * q).clamp(0.0, 1.0);", "let w = (1.0 - q).clamp(0.0, 1.0);"),
        ("shaders/lighting.wgsl", "let w = clamp(1.0 - q * q, 0.0, 1.0);", "let w = clamp(1.0 - q, 0.0, 1.0);"),
    ],
    "rotations composed Rx.Ry.Rz": [
        ("src/geometry/transform.rs",
         "* DMat4::from_rotation_z(r.z)\n            * DMat4::from_rotation_y(r.y)\n            * DMat4::from_rotation_x(r.x)",
         "* DMat4::from_rotation_x(r.x)\n            * DMat4::from_rotation_y(r.y)\n            * DMat4::from_rotation_z(r.z)"),
    ],
    "1/d for 1/d^2": [
        ("src/lighting/maths.rs", "1.0 / dist_sq.max(MIN_DIST_SQ as Real)", "1.0 / dist_sq.max(MIN_DIST_SQ as Real).sqrt()"),
        ("shaders/lighting.wgsl", "return 1.0 / max(dist_sq, MIN_DIST_SQ);", "return 1.0 / sqrt(max(dist_sq, MIN_DIST_SQ));"),
    ],
    "specular gate n.l > 0 dropped": [
        ("src/lighting/maths.rs",
         "    if !(n_dot_l > 0.0) {\n        return Vec3::ZERO;\n    }\n    let lobe =",
         "    let lobe ="),
        ("src/lighting/maths.rs", "material.diffuse * n_dot_l + material.specular * lobe",
         "material.diffuse * n_dot_l.max(0.0) + material.specular * lobe"),
        ("shaders/lighting.wgsl",
         "    if !(n_dot_l > 0.0) {\n        return vec3<f32>(0.0);\n    }\n    var lobe: f32;",
         "    var lobe: f32;"),
        ("shaders/lighting.wgsl", "return material.diffuse * n_dot_l + material.specular * lobe;",
         "return material.diffuse * max(n_dot_l, 0.0) + material.specular * lobe;"),
    ],
    "spot exponent on phi instead of cos phi": [
        ("src/lighting/maths.rs", "safe_pow(cos_phi, exponent) * spot_edge(", "safe_pow(cos_phi.clamp(-1.0, 1.0).acos(), exponent) * spot_edge("),
        ("shaders/lighting.wgsl", "safe_pow(cos_phi, exponent) * spot_edge(", "safe_pow(acos(clamp(cos_phi, -1.0, 1.0)), exponent) * spot_edge("),
    ],
    "sRGB without its linear segment": [
        ("src/output/mod.rs", "if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }",
         "(1.055 * c.powf(1.0 / 2.4) - 0.055).max(0.0)"),
    ],
}

SKIPS = ["gpu_frames_match_recorded_hashes", "the_minimal_phong_yardstick_draws_the_same_image",
         "match_the_cpu_rasteriser", "matches_the_cpu_rasteriser"]


def apply(edits):
    saved = {}
    for path, old, new in edits:
        full = os.path.join(ROOT, path)
        text = saved.get(full) or open(full).read()
        saved.setdefault(full, text)
        current = open(full).read()
        if old not in current:
            raise SystemExit(f"{path}: the text to mutate is gone: {old!r}")
        open(full, "w").write(current.replace(old, new, 1))
    return saved


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only")
    ap.add_argument("--tests", default="--all-targets", help="cargo test target selection")
    args = ap.parse_args()
    failures = {}
    for name, edits in MISTAKES.items():
        if args.only and args.only not in name:
            continue
        saved = apply(edits)
        try:
            cmd = ["cargo", "test", *args.tests.split(), "--no-fail-fast", "--", *sum((["--skip", s] for s in SKIPS), [])]
            out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True).stdout
            failed = sorted(set(re.findall(r"^test (\S+) \.\.\. FAILED", out, re.M)))
            failures[name] = failed
            print(f"{name}: {len(failed)} failed: {', '.join(failed) or 'NONE (not caught)'}", flush=True)
        finally:
            for full, text in saved.items():
                open(full, "w").write(text)
    caught = all(failures.values())
    print("every mistake caught" if caught else "some mistakes were not caught")
    sys.exit(0 if caught else 1)


if __name__ == "__main__":
    main()
