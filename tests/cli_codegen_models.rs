//! End to end: `codegen --model` emits a model's series as code whose arguments are the model's
//! own parameters, and the emitted code, compiled or run as a user would, converges to the
//! generic simulation of the model at the rate its order predicts. Python and a C compiler are
//! required (`.ci/run` installs them): a missing tool fails the test.

use std::path::Path;

mod common;
use common::{json, ok, twistcar, Scratch};

fn scratch(name: &str) -> Scratch {
    common::scratch(&format!("codegen-models-{name}"))
}

/// (vx, theta) at `t_end` from the generic simulation of `model` under psi = eps sin t.
fn simulated(model: &str, vx0: &str, eps: f64, t_end: f64) -> (f64, f64) {
    simulated_with(model, vx0, eps, t_end, &[])
}

/// The same with more input flags (a `--gait`).
fn simulated_with(model: &str, vx0: &str, eps: f64, t_end: f64, input: &[&str]) -> (f64, f64) {
    let (amplitude, t_end_text) = (eps.to_string(), t_end.to_string());
    let mut args = vec![
        "simulate",
        "--model",
        model,
        "--vx0",
        vx0,
        "--amplitude",
        &amplitude,
        "--t-end",
        &t_end_text,
        "--dt",
        &t_end_text,
        "--rtol",
        "1e-12",
        "--atol",
        "1e-12",
        "--format",
        "csv",
    ];
    args.extend(input);
    let csv = ok(&args);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<f64> = lines.last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    let col = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("t"), t_end);
    (col("vx"), col("theta"))
}

/// log2 of the error ratio between ε and ε/2: about order + 1 (or + 2 where the next order vanishes).
fn slope(errors: [f64; 2]) -> f64 {
    (errors[0] / errors[1]).log2()
}

fn run(program: &str, args: &[&str], dir: &Path) -> String {
    String::from_utf8(common::tool(program, args, dir).stdout).unwrap()
}

/// The errors of a generated Python module's v_x and θ at time t against the simulation of
/// `model` from `vx0` (with the extra `input` flags), at two amplitudes: [[vx; 2], [theta; 2]].
#[allow(clippy::too_many_arguments)]
fn python_errors(
    dir: &Path,
    module: &str,
    arguments: &str,
    amplitudes: [f64; 2],
    t: f64,
    model: &str,
    vx0: &str,
    input: &[&str],
) -> [[f64; 2]; 2] {
    let d = dir.to_str().unwrap();
    let script = format!(
        "import sys; sys.path.insert(0, {d:?})\n\
         import {module} as m\n\
         k = m.coefficients({arguments})\n\
         for eps in {amplitudes:?}:\n    print(repr(k.vx(eps, {t})), repr(k.theta(eps, {t})))\n"
    );
    let printed = run("python3", &["-c", &script], dir);
    let series: Vec<Vec<f64>> = printed.lines().map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect();
    let mut errors = [[0.0; 2]; 2];
    for (i, eps) in amplitudes.into_iter().enumerate() {
        let (vx, theta) = simulated_with(model, vx0, eps, t, input);
        errors[0][i] = (series[i][0] - vx).abs();
        errors[1][i] = (series[i][1] - theta).abs();
    }
    errors
}

#[test]
fn a_python_module_of_the_sleigh_converges_to_its_simulation() {
    let dir = scratch("python");
    let d = dir.to_str().unwrap();
    // Symbolic in the sleigh's four parameters and vx0; the moving sleigh's transients kept.
    let wrote = ok(&[
        "codegen",
        "--model",
        "sleigh-oscillator",
        "--lang",
        "python",
        "--order",
        "2",
        "--mode",
        "full",
        "--out",
        d,
    ]);
    assert!(wrote.contains("sleigh_oscillator_angle_full.py"), "{wrote}");
    let errors = python_errors(
        &dir,
        "sleigh_oscillator_angle_full",
        "1/12, 1/4, 1/2, 1/4, 0.5",
        [0.2, 0.1],
        6.0,
        "sleigh-oscillator",
        "0.5",
        &[],
    );
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("sleigh {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-2, "{name}: error {e:?}");
        assert!(slope(e) > 2.5, "{name}: errors {e:?}, slope {} (order 2 predicts >= 3)", slope(e));
    }
    // The arguments are the file's parameters, and the symbolic module runs at another point.
    let text = std::fs::read_to_string(dir.join("sleigh_oscillator_angle_full.py")).unwrap();
    assert!(text.contains("def coefficients(ib, mp, b, r, vx0):"));
}

#[test]
fn a_c_header_of_the_dissipative_twistcar_compiles_strictly_and_converges() {
    let dir = scratch("c");
    let d = dir.to_str().unwrap();
    ok(&[
        "codegen",
        "--model",
        "twistcar-dissipative",
        "--lang",
        "c",
        "--order",
        "3",
        "--mode",
        "full",
        "--at",
        "vx0=0",
        "--out",
        d,
    ]);
    let p = "twistcar_twistcar_dissipative_angle_full";
    let t = 5.0;
    let main = format!(
        r#"#include <stdio.h>
#include "twistcar_dissipative_angle_full.h"
int main(void) {{
    {p}_coefficients k;
    const char *error = 0;
    if ({p}_compute(0.2, 0.5, 0.1, 0.1, &k, &error)) {{ fprintf(stderr, "%s\n", error); return 1; }}
    const double eps[2] = {{0.2, 0.1}};
    for (int i = 0; i < 2; i++) printf("%.17g %.17g\n", {p}_vx(&k, eps[i], {t:?}), {p}_theta(&k, eps[i], {t:?}));
    return 0;
}}
"#
    );
    std::fs::write(dir.join("main.c"), main).unwrap();
    run("cc", &["-std=c99", "-Wall", "-Werror", "-O1", "main.c", "-o", "main", "-lm"], &dir);
    let printed = run(dir.join("main").to_str().unwrap(), &[], &dir);
    let series: Vec<Vec<f64>> = printed.lines().map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect();
    let mut errors = [[0.0; 2]; 2];
    for (i, eps) in [0.2, 0.1].into_iter().enumerate() {
        let (vx, theta) = simulated("twistcar-dissipative", "0", eps, t);
        errors[0][i] = (series[i][0] - vx).abs();
        errors[1][i] = (series[i][1] - theta).abs();
    }
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("dissipative {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-3, "{name}: error {e:?}");
        assert!(slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts >= 4)", slope(e));
    }
}

#[test]
fn names_that_cannot_be_code_are_refused_with_the_reason() {
    let dir = scratch("names");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml")).unwrap();
    let path = dir.join("lambda.toml");
    std::fs::write(&path, text.replace("alpha", "lambda")).unwrap();
    let out =
        twistcar(&["codegen", "--model", path.to_str().unwrap(), "--lang", "rust", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("'lambda'") && err.contains("keyword") && err.contains("rename it"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // The same file still expands: only code generation needs identifiers.
    ok(&["expand", "--model", path.to_str().unwrap(), "--order", "2"]);
    // A model of the paper's form keeps v0 and has no transients to keep.
    let out = twistcar(&["codegen", "--model", "twistcar-inertia", "--lang", "rust", "--mode", "full"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("no damping"));
}

#[test]
fn a_gaits_module_converges_to_the_simulation_under_that_gait() {
    let dir = scratch("gait");
    let d = dir.to_str().unwrap();
    let gait = "phi = sin(t) + 1/3*sin(3*t)";
    ok(&["codegen", "--gait", gait, "--lang", "python", "--order", "3", "--at", "alpha=1/5,beta=1/2", "--out", d]);
    let errors = python_errors(&dir, "twistcar_angle_gait", "0.0", [0.2, 0.1], 5.0, "twistcar", "0", &["--gait", gait]);
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("gait module {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-3 && slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts >= 4)", slope(e));
    }
}

#[test]
fn a_torque_module_of_the_sleigh_converges_to_its_simulation_under_that_torque() {
    let dir = scratch("torque");
    let d = dir.to_str().unwrap();
    // tau = eps sin t on the arm from rest: the arm drifts, so the series holds on short times
    // and small eps (verify picks its amplitudes from the series' scale for the same reason).
    let wrote = ok(&[
        "codegen",
        "--model",
        "sleigh-oscillator",
        "--lang",
        "python",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "3",
        "--at",
        "vx0=0",
        "--out",
        d,
    ]);
    assert!(wrote.contains("sleigh_oscillator_torque_full.py"), "{wrote}");
    let errors = python_errors(
        &dir,
        "sleigh_oscillator_torque_full",
        "1/12, 1/4, 1/2, 1/4",
        [0.002, 0.001],
        2.0,
        "sleigh-oscillator",
        "0",
        &["--input", "torque"],
    );
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("sleigh torque {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-6, "{name}: error {e:?}");
        assert!(slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts >= 4)", slope(e));
    }
}

#[test]
fn a_module_of_two_shapes_gaits_converges_to_the_simulation_under_both() {
    let dir = scratch("two-shapes");
    let d = dir.to_str().unwrap();
    let wrote = ok(&[
        "codegen",
        "--model",
        "snakeboard",
        "--gait",
        "psi = sin(t)",
        "--gait",
        "phi = sin(t) + 1/2*cos(2*t)",
        "--lang",
        "python",
        "--order",
        "3",
        "--at",
        "jb=1/3,jr=1/10,jw=1/100",
        "--out",
        d,
    ]);
    assert!(wrote.contains("snakeboard_angle_gait.py"), "{wrote}");
    let text = std::fs::read_to_string(dir.join("snakeboard_angle_gait.py")).unwrap();
    assert!(text.contains("def coefficients(vx0):") && text.contains("def psi(") && text.contains("def phi("));
    assert!(text.contains(r#"--gait "psi = sin(t)" --gait "phi = sin(t) + 1/2*cos(2*t)""#), "the command records both");
    let errors = python_errors(
        &dir,
        "snakeboard_angle_gait",
        "0.5",
        [0.2, 0.1],
        5.0,
        "snakeboard",
        "0.5",
        &["--gait", "psi = sin(t)", "--gait", "phi = sin(t) + 1/2*cos(2*t)"],
    );
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("snakeboard module {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-3 && slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts >= 4)", slope(e));
    }
}

#[test]
fn a_module_about_a_turning_angle_converges_to_the_simulation_about_its_phi0() {
    // No --model: an operating angle other than 0 and pi takes the twistcar's file. The module's
    // PHI0 (a float) is the offset the simulation drives phi about.
    let dir = scratch("turning");
    let d = dir.to_str().unwrap();
    let wrote = ok(&["codegen", "--phi0", "atan2(4, 3)", "--lang", "python", "--order", "3", "--out", d]);
    assert!(wrote.contains("twistcar_angle_atan2_4_3.py"), "{wrote}");
    let text = std::fs::read_to_string(dir.join("twistcar_angle_atan2_4_3.py")).unwrap();
    assert!(text.contains("PHI0 = 0.9272952180016122"), "the module carries its angle");
    assert!(text.contains("def coefficients(alpha, beta, vx0):"));
    let s0 = 4f64.atan2(3.0).to_string();
    let errors = python_errors(
        &dir,
        "twistcar_angle_atan2_4_3",
        "0.2, 0.5, 1.0",
        [0.1, 0.05],
        4.0,
        "twistcar",
        "1",
        &["--offset", &s0, "--param", "alpha=0.2,beta=0.5"],
    );
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("turning module {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-3 && slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts 4)", slope(e));
    }
}

#[test]
fn a_module_about_a_symbolic_angle_converges_at_an_irrational_one() {
    // `--phi0 symbolic`: the coefficients take T0 = tan(phi0/2), so phi0 = 0.7 rad (no rational
    // cosine) is one call away; the simulation drives phi about 0.7.
    let dir = scratch("symbolic-angle");
    let d = dir.to_str().unwrap();
    let wrote = ok(&["codegen", "--phi0", "symbolic", "--lang", "python", "--order", "3", "--out", d]);
    assert!(wrote.contains("twistcar_angle_symbolic.py"), "{wrote}");
    let text = std::fs::read_to_string(dir.join("twistcar_angle_symbolic.py")).unwrap();
    assert!(text.contains("def coefficients(alpha, beta, vx0, T0):"), "T0 is an argument");
    assert!(!text.contains("PHI0 ="), "no fixed angle");
    assert!(text.contains("--phi0 symbolic"), "the command records the angle");
    let arguments = format!("0.2, 0.5, 1.0, {:?}", 0.35f64.tan());
    let errors = python_errors(
        &dir,
        "twistcar_angle_symbolic",
        &arguments,
        [0.1, 0.05],
        4.0,
        "twistcar",
        "1",
        &["--offset", "0.7", "--param", "alpha=0.2,beta=0.5"],
    );
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("symbolic-angle module at phi0 = 0.7, {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-4 && slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts 4)", slope(e));
    }
    // T0 may be fixed like any parameter; the module then has the angle's three arguments left.
    ok(&["codegen", "--phi0", "symbolic", "--lang", "python", "--order", "2", "--at", "T0=1/2", "--out", d]);
    let fixed = std::fs::read_to_string(dir.join("twistcar_angle_symbolic.py")).unwrap();
    assert!(fixed.contains("def coefficients(alpha, beta, vx0):"));
}

#[test]
fn a_module_of_torques_on_two_shapes_converges_to_the_simulation_of_those_torques() {
    let dir = scratch("torques");
    let d = dir.to_str().unwrap();
    let torques = ["--torque", "psi = sin(t)", "--torque", "phi = cos(t)"];
    let mut args = vec!["codegen", "--model", "snakeboard", "--input", "torque", "--lang", "python", "--order", "3"];
    args.extend(["--at", "jb=1/3,jr=1/10,jw=1/100", "--out", d]);
    args.extend(torques);
    let wrote = ok(&args);
    assert!(wrote.contains("snakeboard_torque_gait.py"), "{wrote}");
    let text = std::fs::read_to_string(dir.join("snakeboard_torque_gait.py")).unwrap();
    assert!(text.contains("def coefficients(vx0):") && text.contains("def tau_phi("));
    assert!(text.contains(r#"--torque "psi = sin(t)" --torque "phi = cos(t)""#), "the command records both");
    let simulate = [&["--input", "torque"][..], &torques[..]].concat();
    // The axle angle is 50 eps at these parameters: small amplitudes.
    let errors =
        python_errors(&dir, "snakeboard_torque_gait", "0.5", [0.004, 0.002], 4.0, "snakeboard", "0.5", &simulate);
    for (name, e) in ["vx", "theta"].iter().zip(errors) {
        eprintln!("snakeboard torques module {name}: errors {e:?}, slope {:.2}", slope(e));
        assert!(e[1] < 1e-4 && slope(e) > 3.5, "{name}: errors {e:?}, slope {} (order 3 predicts >= 4)", slope(e));
    }
}

/// Issue 33: the steady torque module of a link with inertia where its transients have no closed
/// form (complex rates at these parameters), as Python and as C, gives the series `expand` prints
/// at the point to 1e-13.
#[test]
fn steady_torque_modules_without_a_closed_form_for_the_transients_agree_with_the_series() {
    let dir = scratch("inertia-torque");
    let d = dir.to_str().unwrap();
    let parameters = "alpha=1/3,beta=1/2,ib=1/10,mu=1/10,jf=1/10";
    for lang in ["python", "c"] {
        let wrote = ok(&[
            "codegen",
            "--model",
            "twistcar-inertia",
            "--input",
            "torque",
            "--order",
            "3",
            "--at",
            parameters,
            "--lang",
            lang,
            "--out",
            d,
        ]);
        assert!(wrote.contains("twistcar_inertia_torque"), "{wrote}");
    }
    let at = format!("{parameters},v0=1");
    let series = json(&[
        "expand",
        "--model",
        "twistcar-inertia",
        "--input",
        "torque",
        "--order",
        "3",
        "--at",
        &at,
        "--format",
        "json",
    ]);
    let times = [0.0, 0.7, 2.5, 6.0];
    let amplitudes = [0.05, 0.2];
    let script = format!(
        "import sys; sys.path.insert(0, {d:?})\nimport twistcar_inertia_torque as m\nk = m.coefficients(1.0)\n\
         for eps in {amplitudes:?}:\n    for t in {times:?}:\n        print(repr(k.vx(eps, t)), repr(k.theta(eps, t)))\n"
    );
    let python = run("python3", &["-c", &script], &dir);
    let p = "twistcar_twistcar_inertia_torque";
    let main = format!(
        r#"#include <stdio.h>
#include "twistcar_inertia_torque.h"
int main(void) {{
    {p}_coefficients k;
    const char *error = 0;
    if ({p}_compute(1.0, &k, &error)) {{ fprintf(stderr, "%s\n", error); return 1; }}
    const double eps[2] = {{{}, {}}};
    const double t[4] = {{{}, {}, {}, {}}};
    for (int i = 0; i < 2; i++) for (int j = 0; j < 4; j++) printf("%.17g %.17g\n", {p}_vx(&k, eps[i], t[j]), {p}_theta(&k, eps[i], t[j]));
    return 0;
}}
"#,
        amplitudes[0], amplitudes[1], times[0], times[1], times[2], times[3]
    );
    std::fs::write(dir.join("main.c"), main).unwrap();
    run("cc", &["-std=c99", "-Wall", "-Werror", "-O1", "main.c", "-o", "main", "-lm"], &dir);
    let c = run(dir.join("main").to_str().unwrap(), &[], &dir);
    let rows = |text: &str| -> Vec<Vec<f64>> {
        text.lines().map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect()
    };
    let (python, c) = (rows(&python), rows(&c));
    assert_eq!((python.len(), c.len()), (8, 8));
    let mut row = 0;
    for eps in amplitudes {
        for t in times {
            for (q, name) in ["vx", "theta"].iter().enumerate() {
                let exact = common::series_value_through(&series, name, eps, t, 3);
                for (lang, got) in [("python", python[row][q]), ("c", c[row][q])] {
                    assert!(
                        (got - exact).abs() <= 1e-13 * (1.0 + exact.abs()),
                        "{lang} {name} eps {eps} t {t}: {got} vs {exact}"
                    );
                }
            }
            row += 1;
        }
    }
}
