//! Build script of the `vdyn` command-line package: it finds out whether a headless Chromium is
//! installed, so that the browser tests (`tests/cli/browser.rs`) either run or are listed by
//! `cargo test` as ignored, with the reason, instead of passing without having run.
//!
//! Sets `cfg(vdyn_chromium)` when `VDYN_CHROMIUM` names a browser, when `chromium` or
//! `chromium-browser` is on `PATH`, or when `CI=true` (in CI a missing browser is a failure, which
//! the tests report by name). Cargo reruns this script when that answer can change: when one of
//! those variables changes, when the browser found disappears, or when a directory on `PATH`
//! gains or loses an entry (installing Chromium).

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(vdyn_chromium)");
    // `cfg(fuzzing)`, set by cargo-fuzz, in the explorer's request parser that the fuzz crate includes.
    println!("cargo::rustc-check-cfg=cfg(fuzzing)");
    println!("cargo::rerun-if-changed=build.rs");
    for var in ["VDYN_CHROMIUM", "PATH", "CI"] {
        println!("cargo::rerun-if-env-changed={var}");
    }
    let in_ci = std::env::var("CI").is_ok_and(|v| v == "true");
    match chromium() {
        Some(browser) => {
            println!("cargo::rerun-if-changed={}", browser.display());
            println!("cargo::rustc-cfg=vdyn_chromium");
        }
        None => {
            // Not a relative entry or one inside the package: its target directory changes on
            // every build, and so the script would rerun every time.
            let package = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
            for dir in path_dirs() {
                if dir.is_absolute() && !dir.starts_with(&package) && dir.is_dir() {
                    println!("cargo::rerun-if-changed={}", dir.display());
                }
            }
            if in_ci {
                println!("cargo::rustc-cfg=vdyn_chromium");
            }
        }
    }
}

/// The browser the tests will use: `VDYN_CHROMIUM`, else the first `chromium` or
/// `chromium-browser` on `PATH` (the tests look it up the same way).
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("VDYN_CHROMIUM") {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    path_dirs()
        .into_iter()
        .flat_map(|d| [d.join("chromium"), d.join("chromium-browser")])
        .find(|p| p.is_file())
}

fn path_dirs() -> Vec<PathBuf> {
    std::env::var_os("PATH").map(|p| std::env::split_paths(&p).collect()).unwrap_or_default()
}
