//! End to end: the Python package (issue 36) builds from the repository with pip, and its
//! pytest suite (`python/tests`) passes against this build's command line.
//!
//! The package is built by pip (maturin) into the workspace's target directory in the dev profile
//! (what `cargo test` compiled is reused: cargo holds no lock while the tests run), installed
//! into a virtual environment under `target/python` that sees the system's NumPy, pytest, SymPy
//! and maturin (`.ci/run` installs them), and tested there.

use std::path::Path;
use std::process::Command;

fn run(what: &str, command: &mut Command) {
    let out = command.output().unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_python_package_installs_with_pip_and_its_tests_pass() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target").join("python");
    let venv = dir.join("venv");
    if !venv.join("bin").join("python").exists() {
        run("python3 -m venv", Command::new("python3").args(["-m", "venv", "--system-site-packages"]).arg(&venv));
    }
    let python = venv.join("bin").join("python");
    run(
        "pip install .",
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps", "--force-reinstall"])
            .arg(root)
            .env("CARGO_TARGET_DIR", root.join("target"))
            .env("MATURIN_PEP517_ARGS", "--profile dev"),
    );
    run(
        "pytest python/tests",
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root.join("python").join("tests"))
            .env("TWISTCAR_BIN", env!("CARGO_BIN_EXE_twistcar"))
            .current_dir(&dir),
    );
}
