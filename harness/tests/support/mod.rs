//! What the command-line tests share: running the `harness` binary of this
//! build, checking that it succeeded, a fresh scratch folder, and the
//! knee-rotation system `cargo xtask dist` writes.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `harness ARGS...` in `cwd`.
pub fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap_or_else(|e| panic!("harness {args:?}: {e}"))
}

/// Its standard output, after asserting it succeeded (`what` names the call).
pub fn ok(o: Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what}: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard output and error together.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// An empty folder of this test process named `name`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("harness-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `dist/systems/knee_rotation.ssp`, which the test command builds before the tests.
pub fn dist_ssp() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist/systems/knee_rotation.ssp");
    assert!(
        p.is_file(),
        "{} is missing: the test command builds it with `cargo xtask dist` before the tests",
        p.display()
    );
    p
}
