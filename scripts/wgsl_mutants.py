#!/usr/bin/env python3
"""Mutation testing of shade's WGSL (issue #24): mutates the shaders that decide a pixel and
runs the already-built test binaries against each mutant through the debug-only test hook
`SHADE_SHADER_DIR` (src/shader/mod.rs), so no mutant needs a rebuild.

Usage: scripts/wgsl_mutants.py [--quick] [--file lighting.wgsl] [--function NAME] [--list] [--timeout S] [--jobs N]

Mutations (comments skipped): binary operator swaps (+ <-> -, * <-> /, < <-> <=, > <-> >=,
&& <-> ||, == <-> !=, += <-> -=), numeric literals +-1 ulp (f32; integers +-1) and x2, a
clamp/max/min/saturate call replaced by its first argument, the first two arguments of
pow/max/min/mix/select/step/cross swapped, a unary minus or logical not removed.
`--quick` drops the +-1 ulp mutants (most of the count, and the slowest verdicts).

A mutant is `invalid` when naga refuses a shader built from it (the validation gate: the
shader_validation and shader_layout binaries), `caught` when a test binary fails or runs past
its timeout, `survived` when every binary passes. Binaries run fastest first, stopping at the
first failure. The test binaries are built first (`cargo test --no-run`, test profile with
debug assertions: the hook exists there only). Results: target/wgsl-mutants/<file>[.quick].json and a summary on
stdout; docs/mutants.md records a run and explains each survivor. Runs in the environment the
tests need (lavapipe is picked where VK_DRIVER_FILES is unset).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# The validation gate: a mutant whose shaders naga refuses is invalid, not caught.
GATE = [
    ("shader_validation", ["library_and_forward_shaders_validate", "every_draw_variant_validates"]),
    ("shader_layout", ["rust_and_wgsl_layouts_agree"]),
]
GATE_SPECIALISATIONS = ("shader_validation", ["every_specialisation_validates"])

# Per shader: the test binaries (and optional test-name filters) that should catch its
# mutants, fastest first.
def each(binary: str, *tests: str) -> list[tuple[str, list[str]]]:
    """Tests of `binary` run one by one (a failure stops the mutant's run early)."""
    return [(binary, [t]) for t in tests]


TESTS = {
    "lighting.wgsl": [
        ("lighting_parity", []),
        ("oracle", []),
        ("golden_hashes", []),
        ("analytic_sphere", []),
        ("half", []),
        ("gpu_vs_cpu", []),
        ("stability", []),
    ],
    "shadow.wgsl": [("lighting_parity", ["wgsl_shadow_lookup_matches_rust", "wgsl_shadow_lookup_guards_match_rust"])]
    + each(
        "shadows",
        "shadow_passes_only_for_lights_that_ask",
        "shadows_hold_at_extreme_scene_scales",
        "unoccluded_surfaces_are_exactly_unshadowed_no_acne",
        "masked_casters_cast_the_shadow_of_their_mask",
        "every_shadow_path_matches_the_cpu_rasteriser",
        "gpu_matches_the_cpu_rasteriser_for_each_light_kind",
        "shadow_maps_agree_with_exact_shadow_rays_without_leaks",
    )
    + [("stability", [])]
    + each(
        "soft_shadows",
        "eight_soft_shadowed_rect_lights_are_all_drawn",
        "gpu_matches_the_cpu_rasteriser",
        "penumbrae_grow_from_the_foot_as_the_truth_says",
        "a_rect_lights_penumbrae_follow_its_extent_across_the_edge",
        "a_disc_lights_penumbrae_grow_as_the_truth_says",
    ),
    "raycast.wgsl": [
        ("raycast_sphere", []),
        ("oracle", []),
        ("golden_hashes", []),
        ("truth", []),
        ("stability", []),
    ],
    "display.wgsl": [
        ("display", []),
    ],
    "fragments/area.wgsl": [("area_lights", [])],
    "fragments/cascades.wgsl": [("lighting_parity", ["wgsl_cascade_weight_matches_rust"])]
    + each(
        "cascades",
        "the_cpu_rasteriser_mirrors_the_gpu_cascades",
        "the_far_cascades_mirror_the_cpu_rasteriser",
        "mixed_cascade_counts_and_a_near_far_end_mirror_the_cpu_rasteriser",
        "four_cascades_keep_every_third_of_the_long_street_within_half_a_percent_of_exact_shadows",
        "only_the_cascades_whose_view_changed_are_rendered_again",
    ),
    "fragments/clusters.wgsl": each(
        "many_lights",
        "clustering_and_per_object_lists_draw_the_same_pixels",
        "the_last_depth_slice_lists_its_own_lights",
        "no_light_is_missing_where_it_reaches_in_the_hard_cases",
        "the_culling_error_stays_within_the_bound_and_near_it",
        "four_thousand_ranged_lights_render_on_both_backends_and_agree",
    ),
    "assign.wgsl": each(
        "gpu_lists",
        "gpu_lists_past_their_room_are_drawn_again_with_room_for_them",
        "gpu_lists_hold_every_light_that_reaches_and_draw_the_cpu_frame_bit_for_bit",
        "crowded_clusters_get_their_whole_lists_in_order",
    ),
}
TIMEOUT_FACTOR = 3  # a binary's timeout: this times its clean run, plus 20 s

KEYWORDS = {
    "return", "if", "else", "let", "var", "const", "for", "while", "switch", "case", "loop",
    "break", "continue", "fn", "struct", "default", "override", "discard", "continuing",
}
TEMPLATED = re.compile(r"^(vec[234]|mat[234]x[234]|array|ptr|atomic|texture_\w+|var|bitcast|sampler\w*)$")
TOKEN = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<line_comment>//[^\n]*)
  | (?P<block_comment>/\*)
  | (?P<number>0[xX][0-9a-fA-F]+[iu]?|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?[fhiu]?)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>->|<<=|>>=|<<|<=|>=|==|!=|&&|\|\||\+\+|--|\+=|-=|\*=|/=|%=|&=|\|=|\^=|[-+*/%<>=!&|^~(){}\[\],;:.@])
    """,
    re.VERBOSE,
)


@dataclass
class Tok:
    kind: str
    text: str
    start: int
    end: int
    template: bool = False  # a < or > of a template list (vec3<f32>)
    attribute: bool = False  # inside @attr(...)


def tokenize(src: str) -> list[Tok]:
    toks: list[Tok] = []
    i = 0
    while i < len(src):
        m = TOKEN.match(src, i)
        if not m:
            raise SyntaxError(f"cannot tokenize at {i}: {src[i:i + 20]!r}")
        kind = m.lastgroup
        if kind == "block_comment":
            depth, j = 1, i + 2
            while depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            i = j
            continue
        if kind not in ("ws", "line_comment"):
            toks.append(Tok(kind, m.group(), i, m.end()))
        i = m.end()
    mark_templates(toks)
    mark_attributes(toks)
    return toks


def mark_templates(toks: list[Tok]) -> None:
    """Marks the < > of template lists: a < after a templated type name, to its match."""
    for k, t in enumerate(toks):
        if t.text != "<" or k == 0 or toks[k - 1].kind != "ident" or not TEMPLATED.match(toks[k - 1].text):
            continue
        depth = 0
        for u in toks[k:]:
            if u.text == "<":
                depth += 1
                u.template = True
            elif u.text == ">":
                depth -= 1
                u.template = True
                if depth == 0:
                    break
            elif u.text in (";", "{", "=", "<=", ">=", "&&", "||"):
                raise SyntaxError(f"unclosed template list at {t.start}")


def mark_attributes(toks: list[Tok]) -> None:
    for k, t in enumerate(toks):
        if t.text == "@" and k + 2 < len(toks) and toks[k + 2].text == "(":
            depth = 0
            for u in toks[k + 2 :]:
                u.attribute = True
                depth += {"(": 1, ")": -1}.get(u.text, 0)
                if depth == 0:
                    break


def is_operand_end(t: Tok) -> bool:
    return (t.kind in ("ident", "number") and t.text not in KEYWORDS) or t.text in (")", "]")


F32_MAX = 3.4028234663852886e38


def f32(x: float) -> float:
    return struct.unpack("<f", struct.pack("<f", x))[0]


def f32_step(x: float, up: bool) -> float:
    """The next f32 after x towards +inf (up) or -inf."""
    (bits,) = struct.unpack("<I", struct.pack("<f", x))
    if x == 0.0:
        bits = 0x00000001 if up else 0x80000001
    elif (x > 0) == up:
        bits += 1
    else:
        bits -= 1
    return struct.unpack("<f", struct.pack("<I", bits))[0]


def f32_literal(x: float) -> str:
    """The shortest decimal that is exactly the f32 x, as a WGSL float literal."""
    for p in range(1, 10):
        s = f"{x:.{p}g}"
        if f32(float(s)) == x:
            break
    if "e" in s:
        mant, exp = s.split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}e{int(exp)}"
    return s if "." in s else s + ".0"


@dataclass
class Mutant:
    kind: str
    start: int
    end: int
    replacement: str
    line: int = 0
    original: str = ""

    def apply(self, src: str) -> str:
        return src[: self.start] + self.replacement + src[self.end :]


SWAPS = {"+": "-", "-": "+", "*": "/", "/": "*", "<": "<=", "<=": "<", ">": ">=", ">=": ">",
         "&&": "||", "||": "&&", "==": "!=", "!=": "==", "+=": "-=", "-=": "+=", "*=": "/=", "/=": "*="}
DROPPED = {"clamp", "max", "min", "saturate"}
SWAPPED = {"pow", "max", "min", "mix", "select", "step", "cross", "atan2"}


def call_args(toks: list[Tok], open_k: int) -> tuple[list[tuple[int, int]], int]:
    """The token ranges [a, b) of the arguments of the call whose ( is toks[open_k], and the
    index of its )."""
    depth, args, first = 0, [], open_k + 1
    for k in range(open_k, len(toks)):
        t = toks[k].text
        if t in ("(", "[") or (t == "<" and toks[k].template):
            depth += 1
        elif t in (")", "]") or (t == ">" and toks[k].template):
            depth -= 1
            if depth == 0:
                if k > first:
                    args.append((first, k))
                return args, k
        elif t == "," and depth == 1:
            args.append((first, k))
            first = k + 1
    raise SyntaxError("unclosed call")


def mutants_of(src: str, quick: bool) -> list[Mutant]:
    toks = tokenize(src)
    out: list[Mutant] = []
    for k, t in enumerate(toks):
        prev = toks[k - 1] if k else None
        if t.attribute:
            continue
        if t.kind == "op" and t.text in SWAPS and not t.template:
            binary = prev is not None and is_operand_end(prev)
            if t.text in ("-", "+") and not binary:
                if t.text == "-":
                    out.append(Mutant("negation removed", t.start, t.end, ""))
                continue
            out.append(Mutant("operator", t.start, t.end, SWAPS[t.text]))
        elif t.text == "!" and t.kind == "op":
            out.append(Mutant("negation removed", t.start, t.end, ""))
        elif t.kind == "number":
            m = re.fullmatch(r"(.*?)([fhiu]?)", t.text)
            body, suffix = m.group(1), m.group(2)
            if suffix == "h" or body.lower().startswith("0x"):
                continue
            is_float = suffix == "f" or any(c in body for c in ".eE")
            if is_float:
                x = f32(float(body))
                values = [] if quick else [f32_step(x, True), f32_step(x, False)]
                if abs(2 * x) <= F32_MAX:  # twice the largest f32 is no f32 literal: no mutant
                    values.append(f32(2 * x))
                for v in values:
                    out.append(Mutant("constant", t.start, t.end, f32_literal(v) + suffix))
            else:
                n = int(body)
                values = [n + 1, n * 2] + ([n - 1] if n > 0 or suffix != "u" else [])
                for v in values:
                    out.append(Mutant("constant", t.start, t.end, f"{v}{suffix}"))
        elif t.kind == "ident" and k + 1 < len(toks) and toks[k + 1].text == "(" and (t.text in DROPPED or t.text in SWAPPED):
            args, close = call_args(toks, k + 1)
            text = lambda a: src[toks[a[0]].start : toks[a[1] - 1].end]
            if t.text in DROPPED and args:
                out.append(Mutant("call dropped", t.start, toks[close].end, f"({text(args[0])})"))
            if t.text in SWAPPED and len(args) >= 2:
                a, b = args[0], args[1]
                swapped = text(b) + src[toks[a[1] - 1].end : toks[b[0]].start] + text(a)
                out.append(Mutant("arguments swapped", toks[a[0]].start, toks[b[1] - 1].end, swapped))
    seen, unique = set(), []
    for m in out:
        m.original = src[m.start : m.end]
        m.line = src.count("\n", 0, m.start) + 1
        text = m.apply(src)
        if text != src and text not in seen:
            seen.add(text)
            unique.append(m)
    return unique


BINARIES: dict[str, Path] = {}


def build(names: list[str]) -> None:
    """Builds the test binaries `names` (debug profile: the hook exists there only) and
    records their paths from cargo's messages (other worktrees' or cargo-mutants' builds of
    the same tests may sit beside them in target/)."""
    cmd = ["cargo", "test", "--no-run", "--message-format=json-render-diagnostics"]
    for n in names:
        cmd += ["--test", n]
    out = subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable"):
            BINARIES[msg["target"]["name"]] = Path(msg["executable"])
    missing = [n for n in names if n not in BINARIES]
    if missing:
        sys.exit(f"cargo built no test binary for {missing}")


def listed_tests(name: str, filters: list[str], env: dict) -> int:
    """How many tests of binary `name` the exact `filters` name (a filter naming none would pass)."""
    args = [str(BINARIES[name]), "--list", *filters, "--exact"]
    out = subprocess.run(args, env=env, cwd=ROOT, capture_output=True, text=True).stdout
    return sum(line.endswith(": test") for line in out.splitlines())


def run_binary(name: str, filters: list[str], env: dict, timeout: float) -> tuple[str, float]:
    """'pass', 'fail' or 'timeout', and the seconds it took."""
    start = time.monotonic()
    args = [str(BINARIES[name]), "-q", *filters]
    if filters:
        args.append("--exact")
    try:
        r = subprocess.run(args, env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=timeout, start_new_session=True)
        verdict = "pass" if r.returncode == 0 else "fail"
    except subprocess.TimeoutExpired:
        verdict = "timeout"
    return verdict, time.monotonic() - start


def function_lines(src: str, name: str) -> tuple[int, int]:
    """The first and last line (1-based) of the module-scope WGSL function `name` (its `fn` line
    to the next line that is a lone `}`)."""
    lines = src.splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith(f"fn {name}(")), None)
    if start is None:
        sys.exit(f"no function {name} in the shader")
    end = next(i for i in range(start, len(lines)) if lines[i] == "}")
    return start + 1, end + 1


def in_functions(src: str, names: list[str], mutants: list[Mutant]) -> list[Mutant]:
    """The mutants inside the functions `names` of `src` (all of them where `names` is empty)."""
    spans = [function_lines(src, name) for name in names]
    return [m for m in mutants if not spans or any(a <= m.line <= b for a, b in spans)]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="no +-1 ulp mutants")
    ap.add_argument("--file", action="append", help="only this shader (path under shaders/); repeatable")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--full-gate", action="store_true", help="also validate all 2 304 specialisations per mutant")
    ap.add_argument("--function", action="append", default=[],
                    help="only the mutants inside this WGSL function (by name); repeatable")
    ap.add_argument("--survivors-of", metavar="JSON", action="append", default=[],
                    help="only the mutants that survived in this earlier result (after adding tests); repeatable")
    args = ap.parse_args()
    files = args.file or list(TESTS)
    if args.list:
        for f in files:
            src = (ROOT / "shaders" / f).read_text()
            for m in in_functions(src, args.function, mutants_of(src, args.quick)):
                print(f"{f}:{m.line}: {m.kind}: {m.original!r} -> {m.replacement!r}")
        return 0
    gate = GATE + ([GATE_SPECIALISATIONS] if args.full_gate else [])
    names = sorted({n for n, _ in gate} | {n for f in files for n, _ in TESTS[f]})
    build(names)
    base_env = dict(os.environ)
    base_env.pop("SHADE_SHADER_DIR", None)
    # Lavapipe, as .ci/test forces it, unless a driver is named.
    lavapipe = sorted(Path("/usr/share/vulkan/icd.d").glob("lvp_icd.*.json"))
    if lavapipe and "VK_DRIVER_FILES" not in base_env and "VK_ICD_FILENAMES" not in base_env:
        base_env["VK_DRIVER_FILES"] = str(lavapipe[0])
    if "XDG_RUNTIME_DIR" not in base_env:
        xdg = Path(tempfile.gettempdir()) / f"xdg-wgsl-mutants-{os.getuid()}"
        xdg.mkdir(mode=0o700, exist_ok=True)
        base_env["XDG_RUNTIME_DIR"] = str(xdg)
    base_env.setdefault("RUST_BACKTRACE", "0")
    out_dir = ROOT / "target" / "wgsl-mutants"
    out_dir.mkdir(parents=True, exist_ok=True)
    # Clean runs: each binary must pass unmutated; its time sets its timeout.
    clean: dict[tuple, float] = {}
    for n, flt in sorted({(n, tuple(flt)) for f in files for n, flt in TESTS[f]} | {(n, tuple(flt)) for n, flt in gate}):
        if flt and listed_tests(n, list(flt), base_env) != len(flt):
            sys.exit(f"{n}: the filters {' '.join(flt)} do not each name one test")
        verdict, secs = run_binary(n, list(flt), base_env, 1200)
        if verdict != "pass":
            sys.exit(f"{n} {' '.join(flt)} fails without a mutant: fix that first")
        clean[(n, flt)] = secs
        print(f"clean run: {n} {' '.join(flt)} {secs:.1f} s", flush=True)
    summary = []
    for f in files:
        src = (ROOT / "shaders" / f).read_text()
        mutants = mutants_of(src, args.quick)
        earlier = [json.loads(Path(j).read_text()) for j in args.survivors_of]
        earlier = [r for e in earlier if e["file"] == f for r in e["mutants"] if r["status"] == "survived"]
        if args.survivors_of:
            keep = {(r["line"], r["kind"], r["from"], r["to"]) for r in earlier}
            mutants = [m for m in mutants if (m.line, m.kind, m.original, m.replacement) in keep]
        mutants = in_functions(src, args.function, mutants)
        tests = sorted(TESTS[f], key=lambda nt: clean[(nt[0], tuple(nt[1]))])
        results, counts, t0 = [], {"invalid": 0, "caught": 0, "survived": 0}, time.monotonic()
        print(f"== shaders/{f}: {len(mutants)} mutants", flush=True)
        with tempfile.TemporaryDirectory(prefix="wgsl-mutant-") as tmp:
            path = Path(tmp) / f
            path.parent.mkdir(parents=True, exist_ok=True)
            env = dict(base_env, SHADE_SHADER_DIR=tmp)
            for i, m in enumerate(mutants):
                path.write_text(m.apply(src))
                status, by = "survived", None
                for n, flt in gate:
                    if run_binary(n, flt, env, 600)[0] != "pass":
                        status, by = "invalid", n
                        break
                if status != "invalid":
                    for n, flt in tests:
                        limit = TIMEOUT_FACTOR * clean[(n, tuple(flt))] + 20
                        verdict, _ = run_binary(n, flt, env, limit)
                        if verdict != "pass":
                            status, by = "caught", f"{n} ({verdict})"
                            break
                counts[status] += 1
                rec = {"line": m.line, "kind": m.kind, "from": m.original, "to": m.replacement, "status": status, "by": by}
                results.append(rec)
                print(f"[{i + 1}/{len(mutants)}] {f}:{m.line} {m.kind}: {m.original!r} -> {m.replacement!r}: {status}"
                      + (f" by {by}" if by else ""), flush=True)
        secs = time.monotonic() - t0
        name = f.replace("/", "_") + (".quick" if args.quick else "") + (".functions" if args.function else "") + ".json"
        (out_dir / name).write_text(json.dumps(
            {"file": f, "quick": args.quick, "seconds": round(secs), "counts": counts, "mutants": results}, indent=1))
        summary.append((f, len(mutants), counts, secs))
        shutil.rmtree(out_dir / "tmp", ignore_errors=True)
    print("\n| file | mutants | invalid | caught | survived | time |\n|---|---|---|---|---|---|")
    for f, n, c, secs in summary:
        print(f"| shaders/{f} | {n} | {c['invalid']} | {c['caught']} | {c['survived']} | {secs / 60:.0f} min |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
