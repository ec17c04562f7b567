//! The error budget's proof (`shade bench budget`) judged by the independent truth of the
//! tests (`tests/common/truth.rs`: its own reading of the scene file, exact spheres, planes,
//! boxes and tori, exact shadow rays; no code shared with the renderer) instead of the
//! product's ray-caster, whose agreement with that truth is printed beside each row.
//!
//! `cargo run --release --example budget_proof -- [--quick] [--json] [--scenes N] [--seed S]
//! [--width W] [--height H] [--reps R]` (the defaults of `shade bench budget`). A scene the
//! truth does not model (meshes, textures, alpha) is left out and listed.

// The truth's raster half reads the tests' shared bounds (`crate::common`).
use shade_test_common as common;

#[path = "../tests/common/truth.rs"]
#[allow(dead_code)]
mod truth;

use shade::bench::budget::{self, Judge, Settings, Truth};
use shade::{Result, Scene};

/// The independent truth of `scene` ([`truth::judge`]).
fn independent(scene: &Scene) -> Result<Option<Truth>> {
    Ok(truth::judge(scene).map(|(frame, ids)| Truth::new(frame, ids)))
}

/// `--name value` of the command line, or `default`.
fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> Result<T> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .ok_or(shade::Error::Usage { argument: name.into(), expected: "a number after it" }),
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let settings = Settings {
        scenes: arg(&args, "--scenes", 20)?,
        seed: arg(&args, "--seed", 0)?,
        size: (arg(&args, "--width", 320)?, arg(&args, "--height", 240)?),
        reps: arg(&args, "--reps", 5)?,
        quick: args.iter().any(|a| a == "--quick"),
    };
    let mut renderer = shade::Renderer::headless()?;
    let judge = Judge { name: "the independent truth (tests/common/truth.rs)", truth: &independent, independent: true };
    let cost = shade::budget::CostModel::default();
    let proof = budget::run(&mut renderer, settings, &cost, &judge, &|line| eprintln!("{line}"))?;
    if args.iter().any(|a| a == "--json") {
        println!("{}", serde_json::to_string_pretty(&proof).map_err(|e| shade::Error::Internal(leak(e.to_string())))?);
    } else {
        println!("{}", budget::report(&proof));
    }
    Ok(())
}

/// A message for [`shade::Error::Internal`], which holds a `&'static str`.
fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}
