//! The C header and the Python module the generator emits agree with the Rust module (and so
//! with the engine's exact coefficients, which `generated.rs` checks): the header compiles with
//! `cc -std=c99 -Wall -Werror`, the Python module runs where python3 exists (skipped, saying
//! so, where it does not).

use std::path::PathBuf;
use std::process::Command;
use twistcar_codegen::{generate, Lang, Source};
use twistcar_solutions::{angle_tc, torque_full_tc, torque_tc};

const POINTS: [[f64; 3]; 3] = [[0.2, 0.5, 1.0], [0.3, 0.4, 1.0 / 3.0], [0.7, 0.45, 3.25]];
const SAMPLES: [[f64; 2]; 3] = [[0.05, 0.0], [0.1, 2.5], [0.2, 7.0]];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("twistcar-codegen-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The tool must be there: a missing one fails the test (`.ci/run` installs both), it never
/// silently skips it.
fn require(name: &str) {
    let found = Command::new(name).arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(found, "`{name}` is needed to run the generated code (`.ci/run` installs it)");
}

/// Rust's numbers in the order both scripts print them: all coefficients, then v, theta, vx, tau
/// at every (eps, t), per point.
fn rust_numbers(module: &str) -> Vec<f64> {
    let mut out = Vec::new();
    for p in POINTS {
        match module {
            "angle_tc" => {
                let c = angle_tc::coefficients(p[0], p[1], p[2]).unwrap();
                out.extend(c.values());
                for s in SAMPLES {
                    out.extend([c.v(s[0], s[1]), c.theta(s[0], s[1]), c.vx(s[0], s[1]), c.tau(s[0], s[1])]);
                }
            }
            "torque_tc" => {
                let c = torque_tc::coefficients(p[0], p[1], p[2]).unwrap();
                out.extend(c.values());
                for s in SAMPLES {
                    out.extend([c.v(s[0], s[1]), c.theta(s[0], s[1]), c.vx(s[0], s[1]), c.tau(s[0], s[1])]);
                }
            }
            _ => {
                let c = torque_full_tc::coefficients(p[0], p[1], p[2]).unwrap();
                out.extend(c.values());
                for s in SAMPLES {
                    out.extend([c.v(s[0], s[1]), c.theta(s[0], s[1]), c.vx(s[0], s[1]), c.tau(s[0], s[1])]);
                }
            }
        }
    }
    out
}

fn parse(text: &str) -> Vec<f64> {
    text.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

fn agree(lang: &str, module: &str, got: &[f64]) {
    let want = rust_numbers(module);
    assert_eq!(got.len(), want.len(), "{lang} {module}: count");
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        let err = (g - w).abs() / w.abs().max(1e-300);
        // Values that vanish exactly (θ at t = 0 from rest) come out of sums of O(1) terms, so
        // a few units of rounding, 1e-15 each, are all either language can promise there.
        assert!(err < 1e-13 || (g - w).abs() < 1e-14, "{lang} {module} number {i}: {g} vs Rust {w}");
    }
}

/// A point where a denominator factor vanishes, and that factor.
fn bad_point(module: &str) -> ([f64; 3], &'static str) {
    if module == "angle_tc" {
        ([1.0, 0.5, 1.0], "1 - alpha")
    } else {
        ([0.0, 0.5, 1.0], "alpha")
    }
}

/// The shipped twistcar's reduction, which the checked-in modules expand.
fn twistcar() -> twistcar_model::ReducedEquations {
    twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap()
}

/// The module's generator input (the transients' exponentials are exercised by `torque_full_tc`).
fn source(module: &str) -> Source {
    let i = ["angle_tc", "angle_rr", "torque_tc", "torque_full_tc"].iter().position(|m| *m == module).unwrap();
    twistcar_codegen::solutions_sources()[i]
}

const MODULES: [&str; 3] = ["angle_tc", "torque_tc", "torque_full_tc"];

#[test]
fn c_header_compiles_strictly_and_agrees_with_rust() {
    require("cc");
    for module in MODULES {
        let dir = scratch(&format!("c-{module}"));
        let header = generate(Lang::C, &twistcar(), &source(module), "test").unwrap();
        std::fs::write(dir.join(&header.name), &header.contents).unwrap();
        let p = format!("twistcar_{module}");
        let points: Vec<String> = POINTS.iter().map(|p| format!("{{{:?}, {:?}, {:?}}}", p[0], p[1], p[2])).collect();
        let samples: Vec<String> = SAMPLES.iter().map(|s| format!("{{{:?}, {:?}}}", s[0], s[1])).collect();
        let main = format!(
            r#"#include <stdio.h>
#include "{module}.h"
int main(void) {{
    const double points[3][3] = {{{}}};
    const double samples[3][2] = {{{}}};
    for (int i = 0; i < 3; i++) {{
        {p}_coefficients k;
        const char *error = 0;
        if ({p}_compute(points[i][0], points[i][1], points[i][2], &k, &error)) {{ fprintf(stderr, "%s\n", error); return 1; }}
        for (int j = 0; j < {p_upper}_COEFFICIENTS; j++) printf("%.17g\n", k.values[j]);
        for (int s = 0; s < 3; s++) {{
            const double e = samples[s][0], t = samples[s][1];
            printf("%.17g\n%.17g\n%.17g\n%.17g\n", {p}_v(&k, e, t), {p}_theta(&k, e, t), {p}_vx(&k, e, t), {p}_tau(&k, e, t));
        }}
    }}
    const char *error = 0;
    {p}_coefficients k;
    if (!{p}_compute({bad0:?}, {bad1:?}, {bad2:?}, &k, &error)) return 2;
    fprintf(stderr, "%s\n", error);
    return 0;
}}
"#,
            points.join(", "),
            samples.join(", "),
            p_upper = p.to_uppercase(),
            bad0 = bad_point(module).0[0],
            bad1 = bad_point(module).0[1],
            bad2 = bad_point(module).0[2],
        );
        std::fs::write(dir.join("main.c"), main).unwrap();
        let exe = dir.join("main");
        let out = Command::new("cc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O0", "-o"])
            .arg(&exe)
            .arg(dir.join("main.c"))
            .arg("-lm")
            .output()
            .unwrap();
        assert!(out.status.success(), "cc failed:\n{}", String::from_utf8_lossy(&out.stderr));
        let run = Command::new(&exe).output().unwrap();
        assert!(run.status.success(), "{module}: {}", String::from_utf8_lossy(&run.stderr));
        let want = format!("factor {} vanishes", bad_point(module).1);
        assert!(String::from_utf8_lossy(&run.stderr).contains(&want), "{}", String::from_utf8_lossy(&run.stderr));
        agree("C", module, &parse(&String::from_utf8_lossy(&run.stdout)));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn python_module_runs_and_agrees_with_rust() {
    require("python3");
    for module in MODULES {
        let dir = scratch(&format!("py-{module}"));
        let file = generate(Lang::Python, &twistcar(), &source(module), "test").unwrap();
        std::fs::write(dir.join(&file.name), &file.contents).unwrap();
        let script = format!(
            r#"import sys
sys.path.insert(0, {dir:?})
import {module} as m
for (a, b, v) in {points:?}:
    k = m.coefficients(a, b, v)
    for x in k.values:
        print(repr(x))
    for (e, t) in {samples:?}:
        for f in (k.v, k.theta, k.vx, k.tau):
            print(repr(f(e, t)))
try:
    m.coefficients{bad:?}
    sys.exit(2)
except m.DomainError as err:
    assert "factor {factor} vanishes" in str(err), err
import numpy  # required: array evaluation is part of the contract (.ci/run installs NumPy)
t = numpy.linspace(0.0, 5.0, 7)
k = m.coefficients(0.2, 0.5, 1.0)
got = k.vx(0.1, t)
assert all(abs(got[i] - k.vx(0.1, float(t[i]))) < 1e-13 for i in range(7))
print("numpy ok", file=sys.stderr)
"#,
            dir = dir.display().to_string(),
            points = POINTS.map(|p| (p[0], p[1], p[2])),
            samples = SAMPLES.map(|s| (s[0], s[1])),
            bad = {
                let b = bad_point(module).0;
                (b[0], b[1], b[2])
            },
            factor = bad_point(module).1,
        );
        let run = Command::new("python3").arg("-c").arg(&script).output().unwrap();
        assert!(run.status.success(), "{module}: {}", String::from_utf8_lossy(&run.stderr));
        eprintln!("python3 {module}: {}", String::from_utf8_lossy(&run.stderr).trim());
        agree("Python", module, &parse(&String::from_utf8_lossy(&run.stdout)));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn generation_is_deterministic() {
    for lang in [Lang::Rust, Lang::C, Lang::Python, Lang::Latex, Lang::Markdown] {
        let a = generate(lang, &twistcar(), &Source::angle_tc(3), "cmd").unwrap();
        let b = generate(lang, &twistcar(), &Source::angle_tc(3), "cmd").unwrap();
        assert_eq!(a, b, "{lang:?}");
        assert!(a.contents.contains("Generated by `cmd`"), "{lang:?} preamble");
    }
}
