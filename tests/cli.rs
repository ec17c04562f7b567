//! What `shade render` says on success: one line per image written (path, size in pixels
//! and bytes, time), nothing with `-q`; `--set` takes bare words for strings.

use std::path::Path;
use std::process::Command;

/// Runs `shade`; returns whether it succeeded, its stdout and its stderr.
fn shade(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shade")).args(args).output().expect("shade runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("shade_cli_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// `wrote PATH (WxH, N KiB) in T s`, checked against the file on disk.
fn assert_written_line(line: &str, path: &Path, size: (u32, u32)) {
    let prefix = format!("wrote {} ({}x{}, ", path.display(), size.0, size.1);
    assert!(line.starts_with(&prefix), "{line:?} does not start with {prefix:?}");
    let kib = (std::fs::metadata(path).expect("written").len() as f64 / 1024.0).ceil();
    let rest = &line[prefix.len()..];
    assert!(rest.starts_with(&format!("{kib:.0} KiB) in ")), "{line:?}: the file has {kib} KiB");
    let seconds: f64 =
        rest.rsplit(" in ").next().and_then(|t| t.strip_suffix(" s")).and_then(|t| t.parse().ok()).expect("a time");
    assert!((0.0..60.0).contains(&seconds), "{line:?}");
}

#[test]
fn render_prints_one_line_per_image_unless_quiet() {
    let dir = temp_dir("lines");
    let png = dir.join("one.png");
    let png_s = png.to_str().expect("utf-8");
    let (ok, out, err) = shade(&["render", "-o", png_s, "--width", "64", "--height", "48"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1, "{out}");
    assert_written_line(lines[0], &png, (64, 48));

    let (ok, out, err) = shade(&["render", "-q", "-o", png_s, "--width", "64", "--height", "48"]);
    assert!(ok, "{err}");
    assert!(out.is_empty() && err.is_empty(), "quiet: {out:?} {err:?}");

    // A turntable: one line per frame, in any order (frames are written by several threads).
    let orbit = dir.join("orbit");
    let orbit_s = orbit.to_str().expect("utf-8");
    let (ok, out, err) = shade(&["render", "--orbit", "3", "-o", orbit_s, "--width", "32", "--height", "24"]);
    assert!(ok, "{err}");
    let mut lines: Vec<&str> = out.lines().collect();
    lines.sort();
    assert_eq!(lines.len(), 3, "{out}");
    for (k, line) in lines.iter().enumerate() {
        assert_written_line(line, &orbit.join(format!("frame_{:04}.png", k + 1)), (32, 24));
    }
    let (ok, out, err) = shade(&["render", "-q", "--orbit", "3", "-o", orbit_s, "--width", "32", "--height", "24"]);
    assert!(ok && out.is_empty() && err.is_empty(), "quiet orbit: {out:?} {err:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn set_takes_a_bare_word_where_the_field_wants_a_string() {
    let dir = temp_dir("bare");
    let (bare, quoted) = (dir.join("bare.png"), dir.join("quoted.png"));
    let common = ["--width", "48", "--height", "32", "-q"];
    let run = |out: &Path, value: &str| {
        let set = format!("objects[0].shading={value}");
        let mut args = vec!["render", "-o", out.to_str().expect("utf-8"), "--set", &set];
        args.extend(common);
        let (ok, _, err) = shade(&args);
        assert!(ok, "--set {set}: {err}");
    };
    run(&bare, "flat");
    run(&quoted, "\"flat\"");
    let (a, b) = (image::open(&bare).expect("png").to_rgb8(), image::open(&quoted).expect("png").to_rgb8());
    assert_eq!(a, b, "a bare word renders as the quoted string does");
    let default = dir.join("default.png");
    let (ok, _, err) =
        shade(&["render", "-o", default.to_str().expect("utf-8"), "--width", "48", "--height", "32", "-q"]);
    assert!(ok, "{err}");
    assert_ne!(image::open(&default).expect("png").to_rgb8(), a, "flat shading changed the picture");

    let (ok, _, err) = shade(&["render", "-o", "x.png", "--set", "objects[0].shading=smooth"]);
    assert!(!ok);
    assert_eq!(
        err.trim(),
        "error: --set: objects[0].shading: expected \"flat\", \"gouraud\", \"phong\" or \"raycast\""
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Exposure and tone map apply where a PNG is encoded (the same numbers as the library's
/// display transform on the linear frame); an EXR stays linear, before them.
#[test]
fn exposure_and_tone_map_apply_to_png_and_leave_exr_linear() {
    use shade::output::{Display, ToneMap};
    let dir = temp_dir("tone");
    let size = ["--width", "64", "--height", "48", "-q"];
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec!["render", "-o", out.to_str().expect("utf-8")];
        args.extend(size);
        args.extend(extra);
        let (ok, _, err) = shade(&args);
        assert!(ok, "{args:?}: {err}");
    };
    let toned = ["--set", "output.tone_map=aces", "--exposure", "1.5"];
    let (exr, exr_toned, png_toned) = (dir.join("plain.exr"), dir.join("toned.exr"), dir.join("toned.png"));
    run(&exr, &[]);
    run(&exr_toned, &toned);
    run(&png_toned, &toned);
    let linear = shade::Frame::load(&exr).expect("exr");
    assert_eq!(shade::Frame::load(&exr_toned).expect("exr").pixels, linear.pixels, "EXR stays linear");
    let expected = linear.to_srgb8_displayed(&Display { exposure: 1.5, tone_map: ToneMap::Aces });
    assert_eq!(image::open(&png_toned).expect("png").to_rgb8(), expected, "PNG = display transform, then encode");
    assert_ne!(expected, linear.to_srgb8(), "the tone map changed the picture");
    // A negative exposure is a value, not a flag.
    run(&dir.join("dark.png"), &["--exposure", "-2"]);
    std::fs::remove_dir_all(&dir).ok();
}
