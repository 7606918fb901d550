//! `vdyn fmu export`: the archive and its errors. The FMU's contents are validated and run by
//! fmpy in the Python suite (`crates/vdyn-py/tests/test_fmu.py`); the safe core and
//! modelDescription.xml by the unit tests of `crates/vdyn-fmu`.

#![allow(clippy::expect_used, reason = "a test helper fails loudly on a broken fixture")]

use crate::util::{fails_with, vdyn};
use std::path::PathBuf;

/// The FMU library cargo built as a dependency of this binary (always current; the copy beside
/// the binary is refreshed only when the workspace or `-p vdyn-fmu` is built).
fn library() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_vdyn")).parent().expect("bin dir").join("deps").join("libvdyn_fmu.so")
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vdyn-cli-fmu-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// The file names of a ZIP archive, from its central directory (PKWARE APPNOTE 4.3.12).
fn zip_names(bytes: &[u8]) -> Vec<String> {
    let end = bytes.len() - 22;
    assert_eq!(&bytes[end..end + 4], b"PK\x05\x06", "end of central directory");
    let count = u16::from_le_bytes([bytes[end + 10], bytes[end + 11]]) as usize;
    let mut at = u32::from_le_bytes(bytes[end + 16..end + 20].try_into().expect("4 bytes")) as usize;
    let mut names = Vec::new();
    for _ in 0..count {
        assert_eq!(&bytes[at..at + 4], b"PK\x01\x02");
        let n = u16::from_le_bytes([bytes[at + 28], bytes[at + 29]]) as usize;
        let m = u16::from_le_bytes([bytes[at + 30], bytes[at + 31]]) as usize;
        let k = u16::from_le_bytes([bytes[at + 32], bytes[at + 33]]) as usize;
        names.push(String::from_utf8(bytes[at + 46..at + 46 + n].to_vec()).expect("UTF-8 name"));
        at += 46 + n + m + k;
    }
    names
}

#[test]
fn export_writes_an_fmu_archive_with_the_standard_layout() {
    let dir = scratch("ok");
    let out = dir.join("st.fmu");
    let run = vdyn()
        .args(["fmu", "export", "--model", "st", "--vehicle", "bmw-320i", "-o"])
        .arg(&out)
        .env("VDYN_FMU_LIBRARY", library())
        .output()
        .expect("vdyn runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("FMI 2.0 Co-Simulation and Model Exchange, model st on bmw-320i, 7 states, 2 inputs"),
        "{stderr}"
    );
    let bytes = std::fs::read(&out).expect("the fmu");
    assert_eq!(
        zip_names(&bytes),
        [
            "modelDescription.xml",
            "binaries/linux64/vdyn_fmu.so",
            "resources/vdyn-fmu.toml",
            "resources/vehicle.toml",
            "documentation/index.html"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn export_errors_name_the_flag_the_value_and_what_was_expected() {
    let dir = scratch("err");
    let out = dir.join("x.fmu");
    let out = out.to_str().expect("UTF-8 path");
    let lib = library();
    let lib = lib.to_str().expect("UTF-8 path");
    let base = ["fmu", "export", "--library", lib, "-o", out];
    let with = |extra: &[&str]| -> Vec<String> { base.iter().chain(extra).map(|s| s.to_string()).collect() };
    fails_with(&with(&["--model", "st", "--fmi", "3"]), &["--fmi", "FMI 3.0 is not built", "FMI 2.0 only"]);
    fails_with(&with(&["--model", "st", "--fmi", "1"]), &["--fmi: `1` is invalid: expected 2"]);
    fails_with(&with(&["--model", "bicycle"]), &["--model", "unknown model `bicycle`"]);
    fails_with(
        &with(&["--model", "mb", "--vehicle", "semi-trailer-truck"]),
        &["semi-trailer-truck", "`multibody`"],
    );
    fails_with(&with(&["--model", "st", "--max-step=-1ms"]), &["--max-step", "-1ms", "expected 0"]);
    fails_with(
        &with(&["--model", "st", "--rtol", "0"]),
        &["--rtol: `0` is invalid: expected a positive number"],
    );
    fails_with(
        &with(&["--model", "st", "--low-speed", "slow"]),
        &["--low-speed", "slow", "physical, commonroad"],
    );
    fails_with(&with(&["--model", "st", "--vehicle", "bmw-330i"]), &["--vehicle", "bmw-330i"]);
    fails_with(
        &["fmu", "export", "--model", "st", "--library", "/no/such/lib.so", "-o", out],
        &["--library: `/no/such/lib.so` is not a file"],
    );
    // A file that is no shared library, and a shared library of another build.
    let text = dir.join("not.so");
    std::fs::write(&text, "hello").expect("write");
    fails_with(
        &["fmu", "export", "--model", "st", "--library", text.to_str().expect("UTF-8"), "-o", out],
        &["no ELF header"],
    );
    let elf = dir.join("other.so");
    std::fs::write(&elf, b"\x7fELF\x02\x01\x01 another build").expect("write");
    fails_with(
        &["fmu", "export", "--model", "st", "--library", elf.to_str().expect("UTF-8"), "-o", out],
        &["not the one built with this vdyn", "cargo build -p vdyn-cli -p vdyn-fmu"],
    );
    let env = vdyn()
        .args(["fmu", "export", "--model", "st", "-o", out])
        .env("VDYN_FMU_LIBRARY", "/no/such/lib.so")
        .output()
        .expect("vdyn runs");
    let err = String::from_utf8_lossy(&env.stderr);
    assert!(
        !env.status.success() && err.contains("VDYN_FMU_LIBRARY: `/no/such/lib.so` is not a file"),
        "{err}"
    );
    assert!(!std::path::Path::new(out).exists(), "no file is written on an error");
    let _ = std::fs::remove_dir_all(&dir);
}
