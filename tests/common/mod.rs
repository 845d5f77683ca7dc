//! Helpers shared by the CLI integration tests.
// Each test binary uses only some of these.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `mothnav` binary built for these tests.
pub fn mothnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mothnav"))
        .args(args)
        .output()
        .expect("run mothnav")
}

/// A command's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `toml` as `short.toml` in `dir` (a scenario override that keeps tests quick) and
/// returns its path.
pub fn write_config(dir: &Path, toml: &str) -> String {
    let path = dir.join("short.toml");
    std::fs::write(&path, toml).expect("write the test scenario");
    path.to_str().expect("UTF-8 path").to_string()
}
