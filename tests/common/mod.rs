//! What the end-to-end tests share: running the built binary, and its output as text or JSON.

#![allow(dead_code)]

use std::process::{Command, Output};

/// The binary's result for `args`.
pub fn twistcar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_twistcar")).args(args).output().expect("binary runs")
}

/// The standard output of a run that must succeed (its stderr in the failure message).
pub fn ok(args: &[&str]) -> String {
    let out = twistcar(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// The standard output of a run that must succeed, read as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).expect("JSON")
}

/// Asserts that `args` is refused as bad input: exit 2, one line on stderr that says `says`.
pub fn refused(args: &[&str], says: &str) {
    let out = twistcar(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
}
