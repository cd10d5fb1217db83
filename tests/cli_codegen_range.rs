//! End to end: a generated module says, once, when it is evaluated outside its series' range
//! (issue 31: "sweep and the generated modules warn"), by the same estimate the sweep uses, so
//! the two agree on where a series is out of range. Python, NumPy and a C compiler are required
//! (`.ci/run` installs them): a missing tool fails the test.

use std::path::{Path, PathBuf};

mod common;
use common::{ok, tool as run, twistcar, Scratch};

fn scratch(name: &str) -> Scratch {
    common::scratch(&format!("codegen-range-{name}"))
}

/// The paper's full torque series through eps^3 (the sweep's `--input torque --mode full`
/// source), written as Python and C into `dir`.
fn torque_modules(dir: &Path) {
    for lang in ["python", "c"] {
        ok(&[
            "codegen",
            "--lang",
            lang,
            "--input",
            "torque",
            "--mode",
            "full",
            "--order",
            "3",
            "--out",
            dir.to_str().unwrap(),
        ]);
    }
}

/// What the Python module prints on stderr after evaluating (vx, vy, theta, phi) at
/// alpha = 0.2, beta = 0.5, v0 = 1 at each (eps, t), twice, with `prelude` run first.
fn python_stderr(dir: &Path, prelude: &str, points: &[(f64, f64)]) -> String {
    let script = format!(
        "import sys; sys.path.insert(0, '.')\nimport torque_full_tc as m\n{prelude}\nk = m.coefficients(0.2, 0.5, 1.0)\n\
         for _ in range(2):\n    for eps, t in {points:?}:\n        [q(eps, t) for q in (k.vx, k.vy, k.theta, k.phi)]\n"
    );
    String::from_utf8(run("python3", &["-c", &script], dir).stderr).unwrap()
}

/// The C program that does the same, its points and the switch's value taken from its
/// arguments (`main WARNINGS EPS T EPS T ...`): compiled once.
fn c_program(dir: &Path) -> PathBuf {
    let p = "twistcar_torque_full_tc";
    let main = format!(
        r#"#include <stdio.h>
#include <stdlib.h>
#include "torque_full_tc.h"
int main(int argc, char **argv) {{
    {p}_range_warnings = atoi(argv[1]);
    {p}_coefficients k;
    const char *error = 0;
    if ({p}_compute(0.2, 0.5, 1.0, &k, &error)) {{ fprintf(stderr, "%s\n", error); return 1; }}
    double sum = 0.0;
    for (int r = 0; r < 2; r++) for (int i = 2; i + 1 < argc; i += 2) {{
        const double eps = atof(argv[i]), t = atof(argv[i + 1]);
        sum += {p}_vx(&k, eps, t) + {p}_vy(&k, eps, t) + {p}_theta(&k, eps, t) + {p}_phi(&k, eps, t);
    }}
    printf("%g\n", sum);
    return 0;
}}
"#
    );
    std::fs::write(dir.join("main.c"), main).unwrap();
    run("cc", &["-std=c99", "-Wall", "-Wextra", "-Werror", "-O0", "main.c", "-o", "main", "-lm"], dir);
    dir.join("main")
}

/// What the C program prints on stderr for these points, the warnings on or off.
fn c_stderr(program: &Path, warnings: bool, points: &[(f64, f64)]) -> String {
    let mut args = vec![if warnings { "1" } else { "0" }.to_string()];
    for (eps, t) in points {
        args.push(eps.to_string());
        args.push(t.to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    String::from_utf8(run(program.to_str().unwrap(), &args, program.parent().unwrap()).stderr).unwrap()
}

/// Whether `twistcar sweep` of the same series warns at one (eps, t).
fn sweep_warns(eps: f64, t: f64) -> bool {
    let out =
        twistcar(&["sweep", "--input", "torque", "--mode", "full", "--eps", &eps.to_string(), "--t", &t.to_string()]);
    assert!(out.status.success());
    String::from_utf8_lossy(&out.stderr).contains("outside their range")
}

#[test]
fn generated_modules_warn_once_where_the_sweep_says_the_series_are_out_of_range() {
    let dir = scratch("torque");
    torque_modules(&dir);
    let c = c_program(&dir);
    // Far out (the issue's t = 1e6), just out, and in range at small eps and t.
    let cases = [((0.1, 1e6), true), ((0.3, 5.0), true), ((0.05, 2.0), false), ((0.01, 0.5), false)];
    for ((eps, t), out) in cases {
        assert_eq!(sweep_warns(eps, t), out, "the sweep at eps = {eps}, t = {t}");
        for (lang, err) in [("python", python_stderr(&dir, "", &[(eps, t)])), ("c", c_stderr(&c, true, &[(eps, t)]))] {
            let warnings = err.matches("outside their range").count();
            assert_eq!(warnings, usize::from(out), "{lang} at eps = {eps}, t = {t}: {err}");
            if out {
                assert!(err.contains("torque_full_tc: the series are outside their range at eps = "), "{lang}: {err}");
                assert!(err.contains("the eps^3 term of"), "{lang}: {err}");
            }
        }
    }
    // In-range points first, then one out: the warning names the point that is out.
    let points = [(0.01, 0.5), (0.05, 2.0), (0.1, 1e6), (0.3, 5.0)];
    for (lang, err) in [("python", python_stderr(&dir, "", &points)), ("c", c_stderr(&c, true, &points))] {
        assert_eq!(err.matches("outside their range").count(), 1, "{lang}: {err}");
        assert!(err.contains("at eps = 0.1, t = 1e+06"), "{lang}: {err}");
    }
    // Each module's switch turns the warning off.
    assert_eq!(python_stderr(&dir, "m.RANGE_WARNINGS = False", &points), "");
    assert_eq!(c_stderr(&c, false, &points), "");
}

#[test]
fn python_modules_find_the_point_out_of_range_among_arrays() {
    let dir = scratch("arrays");
    torque_modules(&dir);
    let script = "import sys, warnings; sys.path.insert(0, '.')\nimport numpy\nimport torque_full_tc as m\n\
                  k = m.coefficients(0.2, 0.5, 1.0)\n\
                  with warnings.catch_warnings(record=True) as w:\n    warnings.simplefilter('always')\n    \
                  k.phi(numpy.array([0.01, 0.05, 0.3]), numpy.array([[0.5], [5.0]]))\n    k.vx(0.3, 5.0)\n\
                  print(len(w), w[0].category.__name__ if w else '')\nprint(w[0].message if w else '')\n\
                  print(m.last_term_fraction((1.0, -0.5, 0.5), 1.0), m.last_term_fraction((0.0, 0.0, 0.0), 0.3))\n";
    let out = String::from_utf8(run("python3", &["-c", script], &dir).stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "1 SeriesRangeWarning", "{out}");
    assert!(lines[1].contains("at eps = 0.3, t = 5: the eps^3 term of phi"), "{out}");
    assert_eq!(lines[2], "0.25 0.0", "{out}");
}
