//! Finding Radiance's own programs (the peer that conformance tests
//! compare with), for the end-to-end tests and, through `#[path]`, for the
//! library's unit tests: one rule for every test that needs them.
//!
//! - `../shared/tools/radiance-peer` present (as in CI): the programs are
//!   installed into `target/radiance` on first use, and a failed install
//!   fails the test.
//! - absent, with `CI` set in the environment: the test fails; CI must
//!   never pass a conformance test that did not run.
//! - absent elsewhere: the test prints `radiance peer absent: skipped
//!   TEST` straight to standard error (not to the test harness's captured
//!   output), so every skip shows in `cargo test`'s output and can be
//!   counted with `grep -c 'radiance peer absent'`.

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The directory of Radiance's programs, or `None` (after saying so) when
/// `../shared` is not there outside CI.
pub fn radiance_bin() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tool = root.join("../shared/tools/radiance-peer");
    if !tool.exists() {
        let test = std::thread::current()
            .name()
            .unwrap_or("a test")
            .to_string();
        assert!(
            std::env::var_os("CI").is_none(),
            "{test} needs Radiance's programs, and {} is absent in CI",
            tool.display()
        );
        let _ = writeln!(
            std::io::stderr().lock(),
            "radiance peer absent: skipped {test} ({} not found)",
            tool.display()
        );
        return None;
    }
    let dir = root.join("target/radiance");
    if !dir.join("bin/rpict").exists() {
        let out = std::process::Command::new("bash")
            .arg(&tool)
            .arg(&dir)
            .output()
            .expect("run radiance-peer");
        assert!(
            out.status.success(),
            "radiance-peer failed to install into {}: {}",
            dir.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Some(dir.join("bin"))
}
