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
    // A library loaded with dlopen gets only glibc's static TLS surplus (about 1.6 KB) for its
    // thread-locals: a 2 KB table, then nalgebra's matrix product (matrixmultiply's 1 KB
    // buffer), each made `import twistcar` fail with "cannot allocate memory in static TLS
    // block". Keep well inside it.
    let extension = std::fs::read_dir(venv.join("lib"))
        .unwrap()
        .filter_map(Result::ok)
        .map(|python| python.path().join("site-packages").join("twistcar"))
        .flat_map(|package| std::fs::read_dir(package).into_iter().flatten().filter_map(Result::ok))
        .map(|entry| entry.path())
        .find(|path| path.extension().is_some_and(|e| e == "so"))
        .expect("the installed extension module");
    let tls = tls_size(&std::fs::read(&extension).unwrap());
    assert!(
        tls > 0 && tls < 1024,
        "{}: {tls} bytes of thread-local storage; the static TLS surplus is about 1600",
        extension.display()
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

/// The size in memory of an ELF64 little-endian file's PT_TLS segment (0 without one).
fn tls_size(elf: &[u8]) -> u64 {
    let word = |at: usize, n: usize| -> u64 { elf[at..at + n].iter().rev().fold(0, |a, b| (a << 8) | u64::from(*b)) };
    assert_eq!(&elf[..5], b"\x7fELF\x02", "an ELF64 file");
    let (table, size, count) = (word(0x20, 8) as usize, word(0x36, 2) as usize, word(0x38, 2) as usize);
    (0..count)
        .map(|k| table + k * size)
        .find(|&header| word(header, 4) == 7) // PT_TLS
        .map_or(0, |header| word(header + 0x28, 8)) // p_memsz
}
