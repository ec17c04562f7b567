//! Skipping a test where this machine cannot run it — never silently. A skip is printed
//! (`SKIP test (driver): reason`), written to the run's skip log (`SHADE_SKIP_LOG`, which
//! `.ci/test` summarises per driver), and under CI (`SHADE_STRICT_SKIPS=1`) it is an error
//! unless `.ci/allowed-skips` lists the test for this driver with its reason.

use std::io::Write;

/// The Vulkan driver the suite runs on, as `.ci/test` names it (`SHADE_DRIVER`), else from
/// `VK_DRIVER_FILES`: `lavapipe`, `swiftshader` or `other`.
pub fn driver() -> String {
    if let Some(name) = std::env::var_os("SHADE_DRIVER") {
        return name.to_string_lossy().into_owned();
    }
    let files = std::env::var("VK_DRIVER_FILES").unwrap_or_default().to_ascii_lowercase();
    if files.contains("swiftshader") {
        "swiftshader".into()
    } else if files.contains("lvp") {
        "lavapipe".into()
    } else {
        "other".into()
    }
}

/// One line of `.ci/allowed-skips`: `test | driver | reason`, where `test` matches the
/// test's name or a prefix of it ending in `/`, and `driver` is a driver's name or `*`.
pub fn allows(line: &str, test: &str, driver: &str) -> bool {
    let fields: Vec<&str> = line.split('|').map(str::trim).collect();
    let [pattern, on, reason] = fields[..] else { return false };
    let named = pattern == test || (pattern.ends_with('/') && test.starts_with(pattern));
    named && (on == "*" || on == driver) && !reason.is_empty()
}

/// Whether `.ci/allowed-skips` lets `test` skip on `driver`.
pub fn allowed(test: &str, driver: &str) -> bool {
    let file = crate::root().join(".ci/allowed-skips");
    let text = std::fs::read_to_string(file).unwrap_or_default();
    text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')).any(|l| allows(l, test, driver))
}

/// Skips `test` (named `binary/function`) for `reason`: printed and logged; a panic under
/// CI where the skip is not allowed.
pub fn skip(test: &str, reason: &str) {
    let driver = driver();
    eprintln!("SKIP {test} ({driver}): {reason}");
    if let Some(path) = std::env::var_os("SHADE_SKIP_LOG") {
        let line = format!("{test} | {driver} | {reason}\n");
        let file = std::fs::OpenOptions::new().create(true).append(true).open(&path);
        let _ = file.and_then(|mut f| f.write_all(line.as_bytes()));
    }
    let strict = std::env::var_os("SHADE_STRICT_SKIPS").is_some_and(|v| v == "1");
    assert!(
        !strict || allowed(test, &driver),
        "{test} was skipped on {driver} ({reason}), and .ci/allowed-skips does not allow it: under CI every skip is an error unless listed there with its reason"
    );
}
