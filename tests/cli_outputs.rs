//! End to end: no command destroys a file (issue 31). Devices and pipes are written in place,
//! inputs are never outputs, a killed run leaves no temporary, `codegen --solutions` writes only
//! into the workspace it is run in and reports only what it changed.

use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

mod common;
use common::{ok, refused, twistcar, Scratch};

fn scratch(name: &str) -> Scratch {
    common::scratch(&format!("outputs-{name}"))
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Reads a FIFO to its end on another thread (the writer blocks until a reader opens it).
fn drain(fifo: &Path) -> std::thread::JoinHandle<String> {
    let fifo = fifo.to_path_buf();
    std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
}

#[test]
fn a_device_output_is_written_in_place_not_replaced() {
    let null = "/dev/null";
    ok(&["simulate", "--t-end", "1", "-o", null]);
    ok(&["sweep", "--alpha", "0.1,0.2", "--t", "0:1:3", "--out", null]);
    assert!(std::fs::metadata(null).unwrap().file_type().is_char_device(), "/dev/null was replaced");
}

#[test]
fn a_pipe_output_gets_the_bytes_and_stays_a_pipe() {
    let dir = scratch("pipes");
    let fifo = dir.join("rows.csv");
    mkfifo(&fifo);
    let reader = drain(&fifo);
    ok(&["sweep", "--alpha", "0.1,0.2", "--t", "0:1:3", "--out", fifo.to_str().unwrap()]);
    let piped = reader.join().unwrap();
    assert_eq!(piped, ok(&["sweep", "--alpha", "0.1,0.2", "--t", "0:1:3"]));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // A generated module whose name is taken by a pipe.
    let gen = dir.join("generated");
    std::fs::create_dir_all(&gen).unwrap();
    let module = gen.join("angle_tc.py");
    mkfifo(&module);
    let reader = drain(&module);
    ok(&["codegen", "--lang", "python", "--order", "2", "--out", gen.to_str().unwrap()]);
    assert!(reader.join().unwrap().contains("def coefficients(alpha, beta, v0):"));
    assert!(std::fs::metadata(&module).unwrap().file_type().is_fifo());
    assert_eq!(listing(&gen), ["angle_tc.py"]);
}

#[test]
fn a_pipe_output_of_a_command_that_read_a_model_is_written_not_waited_on() {
    // Comparing the output with the model read opened the FIFO for reading, which blocked
    // until a writer came: this very process. The run is given 30 s, not forever.
    let dir = scratch("pipe-model");
    let fifo = dir.join("run.csv");
    mkfifo(&fifo);
    let reader = drain(&fifo);
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/sleigh-oscillator.toml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_twistcar"))
        .args(["simulate", "--model", model, "--t-end", "1", "-o", fifo.to_str().unwrap()])
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > std::time::Duration::from_secs(30) {
            child.kill().unwrap();
            panic!("simulate --model ... -o FIFO blocked");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert!(status.success());
    assert!(reader.join().unwrap().starts_with("t,x,y,theta,psi"));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn an_input_is_never_overwritten() {
    let dir = scratch("inputs");
    let model = dir.join("my.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/sleigh-oscillator.toml")).unwrap();
    std::fs::write(&model, &text).unwrap();
    let m = model.to_str().unwrap();
    let start = Instant::now();
    refused(&["simulate", "--model", m, "--t-end", "1", "-o", m], "is one of this command's inputs");
    refused(&["verify", "--model", m, "--svg", m], "is one of this command's inputs");
    refused(&["gait", "--model", m, "--svg", m], "is one of this command's inputs");
    // The same file through another path.
    let other = format!("{}/./my.toml", dir.display());
    refused(&["simulate", "--model", m, "--t-end", "1", "-o", &other], "is one of this command's inputs");
    // verify refuses before its integrations, not after.
    assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
    let gaits = dir.join("gaits.txt");
    std::fs::write(&gaits, "psi = sin(t)\n").unwrap();
    let g = format!("@{}", gaits.display());
    refused(
        &["simulate", "--model", m, "--gait", &g, "--t-end", "1", "-o", gaits.to_str().unwrap()],
        "is one of this command's inputs",
    );
    assert_eq!(std::fs::read_to_string(&model).unwrap(), text);
    assert_eq!(std::fs::read_to_string(&gaits).unwrap(), "psi = sin(t)\n");
    assert_eq!(listing(&dir), ["gaits.txt", "my.toml"]);
}

#[test]
fn unreadable_gait_files_are_refused_unread() {
    let dir = scratch("gait-files");
    let fifo = dir.join("gaits");
    mkfifo(&fifo);
    let start = Instant::now();
    for path in ["/dev/zero".to_string(), fifo.display().to_string()] {
        refused(&["expand", "--gait", &format!("@{path}"), "--order", "2"], "not a regular file");
    }
    assert!(start.elapsed() < Duration::from_secs(10));
}

/// Starts a large sweep into `dir/sw.csv`, waits for its temporary, sends `signal`, and returns
/// the exit status.
fn interrupted_sweep(dir: &Path, signal: &str) -> std::process::ExitStatus {
    let out = dir.join("sw.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_twistcar"))
        .args(["sweep", "--alpha", "0.1:0.5:1000", "--beta", "0.2:0.9:1000", "--t", "0:1:100", "--eps", "0.1"])
        .arg("--out")
        .arg(&out)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !listing(dir).iter().any(|n| n.ends_with(".twistcar-tmp")) {
        assert!(start.elapsed() < Duration::from_secs(30), "no temporary appeared");
        std::thread::sleep(Duration::from_millis(20));
    }
    // The shell's builtin kill: present wherever sh is.
    let kill = format!("kill {signal} {}", child.id());
    assert!(Command::new("sh").args(["-c", &kill]).status().unwrap().success());
    child.wait().unwrap()
}

#[test]
fn a_killed_sweep_leaves_no_temporary_and_no_output() {
    for signal in ["-TERM", "-INT"] {
        let dir = scratch(&format!("killed{signal}"));
        let status = interrupted_sweep(&dir, signal);
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        assert!(listing(&dir).is_empty(), "{signal}: left {:?}", listing(&dir));
    }
}

#[test]
fn a_stale_temporary_is_removed_by_the_next_run() {
    let dir = scratch("stale");
    // A temporary of a process that no longer runs (as after kill -9): no pid is this large.
    std::fs::write(dir.join(".sw.csv.999999999-0.twistcar-tmp"), "partial rows").unwrap();
    let out = dir.join("sw.csv");
    ok(&["sweep", "--alpha", "0.1", "--t", "0:1:3", "--out", out.to_str().unwrap()]);
    assert_eq!(listing(&dir), ["sw.csv"]);
}

#[test]
fn codegen_solutions_writes_into_the_workspace_it_is_run_in() {
    // Outside any workspace: refused, nothing written anywhere.
    let foreign = scratch("foreign");
    let out = Command::new(env!("CARGO_BIN_EXE_twistcar"))
        .args(["codegen", "--solutions"])
        .current_dir(&foreign)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("is not inside a twistcar workspace"), "{err}");
    assert!(listing(&foreign).is_empty());
    // A workspace of its own (manifests copied from this one), run from a subdirectory.
    let ws = scratch("workspace");
    std::fs::create_dir_all(ws.join("crates/solutions/src")).unwrap();
    std::fs::create_dir_all(ws.join("sub")).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    std::fs::copy(format!("{root}/Cargo.toml"), ws.join("Cargo.toml")).unwrap();
    std::fs::copy(format!("{root}/crates/solutions/Cargo.toml"), ws.join("crates/solutions/Cargo.toml")).unwrap();
    let run = || {
        let out = Command::new(env!("CARGO_BIN_EXE_twistcar"))
            .args(["codegen", "--solutions"])
            .current_dir(ws.join("sub"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let first = run();
    assert_eq!(first.matches("wrote ").count(), 4, "{first}");
    assert!(first.contains(&ws.join("crates/solutions/src/angle_tc.rs").display().to_string()), "{first}");
    let modified = std::fs::metadata(ws.join("crates/solutions/src/angle_tc.rs")).unwrap().modified().unwrap();
    let second = run();
    assert!(!second.contains("wrote"), "{second}");
    assert!(second.contains("unchanged (left untouched): angle_tc.rs, angle_rr.rs"), "{second}");
    assert_eq!(std::fs::metadata(ws.join("crates/solutions/src/angle_tc.rs")).unwrap().modified().unwrap(), modified);
    // The files it wrote are the checked-in ones.
    for name in ["angle_tc.rs", "angle_rr.rs", "torque_tc.rs", "torque_full_tc.rs"] {
        let generated = std::fs::read(ws.join("crates/solutions/src").join(name)).unwrap();
        assert_eq!(generated, std::fs::read(format!("{root}/crates/solutions/src/{name}")).unwrap(), "{name}");
    }
}

#[test]
fn a_sweep_axis_is_not_formed_before_the_grid_is_checked() {
    let start = Instant::now();
    for flag in ["--alpha", "--beta", "--eps", "--t"] {
        let range = if flag == "--t" { "0:1:1000000000000" } else { "0.1:0.5:1000000000000" };
        let mut args = vec!["sweep", "--t", "0:1:2", "--eps", "0.1", "--out", "/dev/null"];
        if flag == "--t" {
            args[2] = range;
        } else if flag == "--eps" {
            args[4] = range;
        } else {
            args.extend([flag, range]);
        }
        let out = twistcar(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("rows is more than the 100000000 one sweep may write"), "{args:?}: {err}");
    }
    assert!(start.elapsed() < Duration::from_secs(5), "{:?}", start.elapsed());
}

#[test]
fn a_constraint_row_written_small_is_the_same_constraint() {
    let dir = scratch("scaled");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/sleigh-oscillator.toml")).unwrap();
    let row = r#"constraints = [["0", "1", "0", "0"]]"#;
    assert!(text.contains(row));
    let model = dir.join("scaled.toml");
    std::fs::write(&model, text.replace(row, r#"constraints = [["0", "1/10^12", "0", "0"]]"#)).unwrap();
    let simulate = |m: &str| ok(&["simulate", "--model", m, "--t-end", "5", "--format", "json", "--at-times", "1,5"]);
    let (scaled, plain) = (simulate(model.to_str().unwrap()), simulate("sleigh-oscillator"));
    let samples = |text: &str| serde_json::from_str::<serde_json::Value>(text).unwrap()["samples"].clone();
    let (scaled, plain) = (samples(&scaled), samples(&plain));
    assert_eq!(plain.as_array().map(Vec::len), Some(2), "{plain}");
    // The same motion up to rounding (10^-12 is no power of two, so the row is scaled inexactly).
    for (s, p) in scaled.as_array().unwrap().iter().zip(plain.as_array().unwrap()) {
        for (key, value) in p.as_object().unwrap() {
            let (a, b) = (s[key].as_f64().unwrap(), value.as_f64().unwrap());
            assert!((a - b).abs() <= 1e-12 + 1e-9 * b.abs(), "{key}: {a} vs {b}");
        }
    }
}

#[test]
fn a_reader_that_stops_early_ends_the_run_quietly() {
    use std::io::{BufRead, BufReader};
    // As `twistcar sweep ... | head -1`: the reader takes one line and goes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_twistcar"))
        .args(["sweep", "--alpha", "0.1:0.5:200", "--beta", "0.2:0.9:50"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert_eq!(first.trim(), "alpha,beta,v0,eps,t,vx,vy,theta,phi");
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {err}", out.status);
    assert!(!err.contains("error"), "{err}");
}
