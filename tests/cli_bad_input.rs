//! End-to-end: hostile input through the binary (issue 14). Every case must end quickly with a
//! one-line error that says what is wrong (exit 2 for bad input, 1 for work that failed), and
//! never with a panic, an abort, a wrong answer or a runaway.

use std::time::{Duration, Instant};

mod common;
use common::{scratch, twistcar};

/// Runs `args`, expecting exit `code` and an error message containing `says`, within `secs`.
fn refused(args: &[&str], code: i32, says: &str, secs: u64) {
    let start = Instant::now();
    let out = twistcar(args);
    let took = start.elapsed();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: exit {:?}, stderr: {err}", out.status);
    assert!(err.contains(says), "{args:?}: stderr does not say '{says}': {err}");
    assert!(!err.contains("panicked") && err.lines().count() == 1, "{args:?}: {err}");
    assert!(err.len() < 600, "{args:?}: the message quotes too much ({} bytes)", err.len());
    assert!(took < Duration::from_secs(secs), "{args:?} took {took:?}");
}

#[test]
fn exponent_overflow_is_refused_not_wrapped() {
    refused(&["simplify", "(((x^1000)^1000)^1000)^10"], 2, "degree", 5);
    let mut nested = "x".to_string();
    for _ in 0..32 {
        nested = format!("({nested})^2");
    }
    refused(&["simplify", &nested], 2, "degree", 5);
}

#[test]
fn deep_or_long_expressions_do_not_overflow_the_stack() {
    let deep = format!("{}x{}", "(".repeat(6200), ")".repeat(6200));
    refused(&["simplify", &deep], 2, "nested deeper than", 5);
    refused(
        &["expand", "--order", "1", "--at", &format!("alpha={}1/5{}", "(".repeat(6200), ")".repeat(6200))],
        2,
        "nested deeper than",
        5,
    );
    let minus = format!("{}x", "-".repeat(50_000));
    let out = twistcar(&["simplify", &minus]);
    assert!(out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "x");
    let sum = vec!["x"; 20_000].join("+");
    let out = twistcar(&["simplify", &sum]);
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "20000*x");
    let product = vec!["2"; 20_000].join("*");
    assert!(twistcar(&["simplify", &product]).status.success());
}

#[test]
fn runaway_algebra_is_refused() {
    for e in ["(alpha+beta+v0+x)^100", "((x^1000)^1000)^1000/x", "(x+1)^10000", "((2^1000)^1000)^1000"] {
        refused(&["simplify", e], 2, "too large to compute here", 10);
    }
}

#[test]
fn simulate_refuses_what_double_precision_cannot_represent() {
    refused(&["simulate", "--phase", "1e16"], 2, "--phase 1e16 is out of range", 5);
    refused(&["simulate", "--offset", "1e17"], 2, "--offset 1e17 is out of range", 5);
    refused(&["simulate", "--dt", "1.9e-7", "--t-end", "2"], 2, "at most 1000001", 5);
    refused(&["simulate", "--dt", "1e-20", "--t-end", "2"], 2, "at most 1000001", 5);
    refused(&["simulate", "--dt", "0.3", "--t-end", "1"], 2, "does not divide t-end", 5);
    refused(&["simulate", "--omega", "1e9", "--max-steps", "100000000"], 2, "omega * t-end <= 1e7", 5);
    refused(&["simulate", "--l3", "1"], 1, "alpha = l3/(l1 + l2) = 1", 5);
    refused(&["simulate", "--phi-initial", "1"], 2, "--phi-initial applies to --input torque only", 5);
}

#[test]
fn errors_blame_the_flag_that_caused_them_and_shorten_long_numbers() {
    // The run is too long: both flags of the product are named (it blamed --omega alone).
    refused(&["simulate", "--t-end", "1e300"], 2, "--omega 1 with --t-end 1e300 is out of range", 5);
    // A vehicle length double precision cannot hold (it asked "heading along the y axis?").
    refused(&["simulate", "--l1", "1e300"], 1, "l1 = 1e300 is out of range: need 1e-6 <= l1 <= 1e6 (m)", 5);
    refused(&["simulate", "--amplitude", "1e300"], 2, "--amplitude 1e300 is out of range", 5);
    // Numbers in messages in exponent form, not 300 digits.
    refused(&["simulate", "--t-end", "1e-300"], 2, "does not divide t-end = 1e-300 (t-end/dt = 2e-299)", 5);
    refused(&["sweep", "--t", "1e300", "--eps", "0.1"], 2, "t = 1e300 is outside 0 <= t <= 1e6", 5);
    // A sweep of simulations past its budget of simulated time is refused before any run or
    // header (it ran past 60 s with no message off a terminal).
    let long =
        ["sweep", "--model", "sleigh-oscillator", "--source", "simulation", "--t", "0:1000000:3", "--eps", "0.1"];
    refused(
        &long,
        2,
        "1 simulation to t = 1000000 integrate 1000000 units of time, more than the 500000 one sweep may",
        5,
    );
    assert!(twistcar(&long).stdout.is_empty(), "no header before the refusal");
    refused(
        &["sweep", "--source", "simulation", "--alpha", "0.1:0.5:100", "--t", "0:1000:3"],
        2,
        "more than the 500000",
        5,
    );
    // --at-times replaces the output grid: a --dt that does not divide t-end is no error then.
    let out = twistcar(&["simulate", "--t-end", "1e-9", "--at-times", "0,1e-9"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 3, "the header and the two times asked");
    refused(&["simulate", "--at-times", "0,1e300"], 2, "--at-times: 1e300 is outside [0, t-end = 20]", 5);
}

#[test]
fn average_and_expand_refuse_points_outside_the_domain() {
    for (at, says) in [
        ("alpha=1/5,beta=0", "beta = 0 is outside the model's domain"),
        ("alpha=0,beta=1/2", "alpha = 0 is outside"),
        ("alpha=-1/5,beta=1/2", "alpha = -1/5 is outside"),
        ("alpha=2,beta=1/2", "alpha = 2 is outside"),
    ] {
        refused(&["average", "--at", at], 2, says, 30);
    }
    refused(&["expand", "--order", "1", "--at", "alpha=1/5,alpha=1/4,beta=1/2,v0=1"], 2, "alpha is given twice", 5);
    refused(&["expand", "--order", "1", "--at", "alpha=1/5,gamma=3,beta=1/2,v0=1"], 2, "unknown name 'gamma'", 5);
    refused(&["expand", "--order", "1", "--at", "alpha=1/5,,beta=1/2"], 2, "entry 2 is empty", 5);
    refused(&["expand", "--order", "1", "--at", ""], 2, "--at is empty", 5);
    // Past the full series' cap, the refusal names the way on: a point.
    refused(
        &["expand", "--input", "torque", "--mode", "full", "--order", "7"],
        2,
        "--at alpha=..,beta=..,v0=.. expands at a point in seconds)",
        5,
    );
    refused(&["simplify", "x+y", "--at", "z=1"], 2, "unknown name 'z'", 5);
}

#[test]
fn verify_never_passes_vacuously() {
    refused(&["verify", "--eps", "0.1", "--orders", "1"], 2, "at least two distinct amplitudes", 5);
    refused(&["verify", "--eps", "0.1,0.1", "--orders", "1"], 2, "at least two distinct", 5);
    refused(&["verify", "--eps", "1e-300,1e-200", "--orders", "1"], 2, "--eps: 1e-300 is out of range", 5);
    refused(&["verify", "--orders", "1,2", "--t-end", "1e-300"], 2, "--t-end 1e-300 is out of range", 5);
    refused(
        &["verify", "--input", "torque", "--orders", "1", "--t-end", "1e-100"],
        2,
        "--t-end 1e-100 is out of range",
        5,
    );
    // Amplitudes so small that no error rises above the integrator's accuracy: nothing is fitted,
    // so nothing agrees and the run fails.
    let out = twistcar(&["verify", "--eps", "1e-6,2e-6", "--orders", "8", "--format", "json"]);
    assert_eq!(out.status.code(), Some(1));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for f in doc["fits"].as_array().unwrap() {
        if f["points_fitted"].as_u64() < Some(2) {
            assert_eq!(f["agrees"], false, "{f}");
        }
    }
}

#[test]
fn torque_series_at_coinciding_eigenvalues_is_finite() {
    let out = twistcar(&["expand", "--input", "torque", "--order", "2", "--at", "alpha=1/2,beta=1/2,v0=1"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("u[1] = -8*sin(t)"), "{text}");
    let out =
        twistcar(&["expand", "--input", "torque", "--mode", "full", "--order", "2", "--at", "alpha=1/5,beta=1/2,v0=0"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("marginal"));
}

#[test]
fn negative_numbers_get_a_range_not_a_parse_error() {
    refused(&["simulate", "--max-steps", "-1"], 2, "-1 is negative", 5);
    refused(&["expand", "--order", "-1"], 2, "-1 is negative", 5);
    refused(&["codegen", "--order", "-3"], 2, "-3 is negative", 5);
    refused(&["average", "--vbar0", "-1"], 2, "--vbar0 -1 is out of range", 5);
    refused(&["average", "--eps", "-0.5"], 2, "--eps -0.5 is out of range", 5);
    refused(&["simulate", "--amplitude", "-inf"], 2, "--amplitude -inf is out of range", 5);
    refused(&["simulate", "--at-times", "-1,2"], 2, "-1 is outside", 5);
    refused(&["verify", "--eps", "-1,2"], 2, "--eps: -1 is out of range", 5);
}

#[test]
fn messages_name_the_problem() {
    refused(&["simplify", "x^(1/2)"], 2, "only integer powers", 5);
    refused(&["simplify", "inf*x"], 2, "'inf' is not allowed", 5);
    refused(&["simplify", "NaN"], 2, "'NaN' is not allowed", 5);
    refused(&["simplify", "ωx + 1"], 2, "ASCII letters", 5);
    let long = format!("{}+)", "x+".repeat(50_000));
    refused(&["simplify", &long], 2, "unexpected ')'", 5);
    refused(&["verify", "--orders", "1", "--eps", "0.1,0.2", "--svg", "/proc/x/y.svg"], 1, "/proc/x/y.svg", 30);
}

/// An output directory given as a file or a device is refused by name (the system's own error
/// said "File exists"), and the file is left as it was.
#[test]
fn an_output_directory_that_is_a_file_is_refused() {
    let dir = scratch("not-a-dir");
    let file = dir.join("notes.txt");
    std::fs::write(&file, "mine").unwrap();
    let f = file.to_str().unwrap();
    refused(&["codegen", "--lang", "rust", "--order", "2", "--out", f], 2, "not a directory", 30);
    refused(&["codegen", "--lang", "c", "--order", "2", "--out", "/dev/stdout"], 2, "/dev/stdout: not a directory", 30);
    refused(&["figures", "--out", f], 2, "not a directory", 30);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
}

#[test]
fn failed_writes_leave_no_temporary_behind() {
    let dir = scratch("bad-write");
    // The target is a directory: refused as a bad output path (exit 2), nothing written.
    let target = dir.join("out.csv");
    std::fs::create_dir_all(&target).unwrap();
    let out = twistcar(&["simulate", "--t-end", "1", "--out", target.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write"));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("out.csv")], "{left:?}");
}

#[cfg(unix)]
#[test]
fn codegen_check_reads_only_regular_files() {
    let dir = scratch("check");
    let gen = twistcar(&["codegen", "--lang", "python", "--order", "2", "--out", dir.to_str().unwrap()]);
    assert!(gen.status.success(), "{}", String::from_utf8_lossy(&gen.stderr));
    let file = std::fs::read_dir(&dir).unwrap().next().unwrap().unwrap().path();
    std::fs::remove_file(&file).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &file).unwrap();
    let start = Instant::now();
    let out = twistcar(&["codegen", "--lang", "python", "--order", "2", "--out", dir.to_str().unwrap(), "--check"]);
    assert!(start.elapsed() < Duration::from_secs(10));
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("not a regular file"), "{text}");
}

#[test]
fn model_syntax_errors_give_line_and_column_not_the_line() {
    let dir = scratch("toml-errors");
    let long = dir.join("long.toml");
    let names = vec!["\"a\""; 30_000].join(",");
    std::fs::write(&long, format!("name = \"x\"\nparameters = [{names}\n")).unwrap();
    refused(&["reduce", "--model", long.to_str().unwrap()], 2, "line 2, column 120014: unclosed array", 5);
    // A file that is no model: its content (here the environment) is not echoed.
    let out = twistcar(&["reduce", "--model", "/proc/self/environ"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error: /proc/self/environ: line 1, column") && !err.contains("PATH="), "{err}");
}

#[test]
fn a_gait_file_error_names_the_file_and_line() {
    let dir = scratch("gait-file");
    let file = dir.join("gaits.txt");
    std::fs::write(&file, "psi = sin(t)\n# a comment\n\nphi = cos(t) +\n").unwrap();
    let at = format!("@{}", file.display());
    refused(
        &["expand", "--model", "snakeboard", "--gait", &at, "--order", "2"],
        2,
        &format!("--gait: {}:4: expected", file.display()),
        5,
    );
    std::fs::write(&file, "psi = sin(t)\npsi = cos(t)\n").unwrap();
    refused(&["expand", "--model", "snakeboard", "--gait", &at, "--order", "2"], 2, ":2: two gaits for psi", 5);
}

#[test]
fn a_mass_matrix_that_is_not_positive_semidefinite_is_refused_by_its_minor() {
    let dir = scratch("negative-mass");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml")).unwrap();
    let last = "  [\"0\", \"0\", \"0\", \"0\"],\n]";
    assert!(text.contains(last));
    let file = dir.join("negative.toml");
    // A negative steering inertia: only a non-leading principal minor shows it.
    std::fs::write(&file, text.replace(last, "  [\"0\", \"0\", \"0\", \"-1/100\"],\n]")).unwrap();
    for command in ["reduce", "expand", "simulate"] {
        refused(
            &[command, "--model", file.to_str().unwrap()],
            2,
            "mass: is not positive semi-definite at the defaults and phi = 0: the principal minor of rows and columns 4 is -1/100",
            5,
        );
    }
}

/// Issue 31's runaways inside the limits: a point value of ten thousand digits (10 s at order 2
/// before, more at every order) and a gait whose series reach thousands of harmonics (triangle(999)
/// at order 3 would take hours) are refused at once, saying why; what finishes stays allowed.
#[test]
fn work_that_would_run_away_is_refused_before_it_starts() {
    refused(&["expand", "--order", "2", "--at", "alpha=1/10^10000,beta=1/2,v0=1"], 2, "has about 10001 digits", 5);
    refused(&["simulate", "--model", "sleigh-oscillator", "--at", "vx0=10^400", "--t-end", "1"], 2, "at most 300", 5);
    let at = "alpha=1/5,beta=1/2,vx0=1";
    refused(&["expand", "--gait", "phi = triangle(999)", "--order", "3", "--at", at], 2, "reach harmonic 2997", 5);
    refused(
        &["expand", "--input", "torque", "--torque", "phi = square(999)", "--order", "2", "--at", at],
        2,
        "reach harmonic 1998",
        5,
    );
    refused(&["codegen", "--gait", "phi = triangle(999)", "--lang", "python", "--order", "3"], 2, "reach harmonic", 5);
    // A single high harmonic reaches few distinct ones (multiples of 20): allowed.
    assert!(twistcar(&["expand", "--gait", "phi = sin(20*t)", "--order", "8", "--at", at]).status.success());
    assert!(twistcar(&["expand", "--gait", "phi = triangle(99)", "--order", "2", "--at", at]).status.success());
}

/// Issue 31: an input the integrator cannot follow (a gait whose peak is 4^8 radians, a forward
/// speed of 10^6) ran 18-69 s before the old fixed step limit of 5 million ended it; the default
/// limit now grows with the window's input periods (200000 + 2000 per period) and ends it in
/// seconds, saying why, while the longest shipped runs (t = 1000 under the triangle wave, t = 3000
/// under torque) take a tenth of their limit.
#[test]
fn an_input_the_integrator_cannot_follow_stops_in_seconds() {
    let fast = "phi = (sin(t) + sin(2*t) + sin(3*t) + sin(4*t))^8";
    refused(
        &["simulate", "--gait", fast, "--t-end", "1"],
        1,
        "changes faster there than the tolerances can follow",
        15,
    );
    refused(&["simulate", "--xdot0", "1e6", "--t-end", "1"], 1, "after 200318 steps", 15);
    // Where it stops is a number in exponent form (it printed 37 zeros after the point).
    let huge = "phi = 1234567890123456789012345678901234567890*sin(t)";
    refused(&["simulate", "--gait", huge, "--t-end", "1"], 1, "e-37 after 200318 steps", 15);
    for long in [
        vec![
            "simulate",
            "--amplitude",
            "0.925",
            "--waveform",
            "triangle",
            "--t-end",
            "1000",
            "--format",
            "json",
            "--at-times",
            "1000",
        ],
        vec!["simulate", "--input", "torque", "--t-end", "3000", "--format", "json", "--at-times", "3000"],
    ] {
        assert!(twistcar(&long).status.success(), "{long:?}");
    }
}

#[test]
fn simplify_gives_up_at_its_timeout_and_says_so() {
    // Lowest terms of this sum take about 0.3 s here: a 0.05 s limit stops it, the default not.
    let hard = "((a+b+c+d+e)^10 - (a-b+c-d+e)^10)/((a+b+e)^7*(c-d)^6) + 1/(a+b+c+e)^8";
    refused(&["simplify", "--timeout", "0.05", hard], 1, "gave up after 0.05 s", 5);
    let out = twistcar(&["simplify", hard]);
    assert!(out.status.success() && out.stdout.len() > 1000, "{}", String::from_utf8_lossy(&out.stderr));
}
