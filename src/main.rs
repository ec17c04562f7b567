//! The `shade` command line: a thin layer over the library.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    quiet_wayland_loader();
    cli::run()
}

/// Points `XDG_RUNTIME_DIR` at a private 0700 folder when it is unset or invalid, so
/// the Vulkan loader's Wayland probe does not print `error: XDG_RUNTIME_DIR is invalid`.
fn quiet_wayland_loader() {
    use std::os::unix::fs::PermissionsExt;
    let valid = std::env::var_os("XDG_RUNTIME_DIR")
        .and_then(|d| std::fs::metadata(d).ok())
        .is_some_and(|m| m.is_dir() && m.permissions().mode() & 0o077 == 0);
    if valid {
        return;
    }
    let dir = std::env::temp_dir().join(format!("shade-runtime-{}", unsafe_free_uid()));
    if std::fs::create_dir_all(&dir).is_ok()
        && std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
    {
        // SAFETY: first thing in main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

/// The owner of the current process's home-less temp folder, as a stable suffix.
fn unsafe_free_uid() -> u32 {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").map(|m| m.uid()).unwrap_or(0)
}
