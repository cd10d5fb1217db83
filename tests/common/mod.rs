//! What the end-to-end tests share: running the built binary, and its output as text or JSON.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// A test's scratch directory (`twistcar-{name}-…` in the system's temporary directory): removed
/// when the test ends, kept (and its path printed) when the test fails, to be looked at.
pub struct Scratch(Option<tempfile::TempDir>);

/// A new, empty scratch directory whose name starts `twistcar-{name}-`.
pub fn scratch(name: &str) -> Scratch {
    let dir = tempfile::Builder::new().prefix(&format!("twistcar-{name}-")).tempdir();
    Scratch(Some(dir.expect("a scratch directory in the system's temporary directory")))
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.as_ref().expect("held until dropped").path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            if let Some(dir) = self.0.take() {
                eprintln!("the failed test's files are kept in {}", dir.keep().display());
            }
        }
    }
}

/// Another program's result (python3, cc, a compiled test program) run in `dir`; it must
/// succeed, and a missing program fails the test (`.ci/run` installs what the tests need).
pub fn tool(program: &str, args: &[&str], dir: &std::path::Path) -> Output {
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("{program} must be installed for this test (.ci/run installs it): {e}"));
    assert!(out.status.success(), "{program} {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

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

/// The mean forward acceleration of a simulated run under `input` (the `simulate` flags of the
/// vehicle and its input) at amplitude `eps`: the change of v_x's period mean between the first
/// and the last of `periods` periods, over the time between them.
pub fn simulated_mean_acceleration_of(input: &[&str], eps: f64, periods: usize) -> f64 {
    let dt = 2.0 * std::f64::consts::PI / SAMPLES_PER_PERIOD as f64;
    let t_end = dt * (SAMPLES_PER_PERIOD * periods) as f64;
    let (amplitude, t_end_text, dt_text) = (eps.to_string(), t_end.to_string(), dt.to_string());
    let mut args = vec!["simulate", "--amplitude", &amplitude, "--t-end"];
    args.extend([t_end_text.as_str(), "--dt", &dt_text, "--rtol", "1e-11", "--atol", "1e-12", "--format", "csv"]);
    args.extend(input);
    period_mean_acceleration(&csv_column(&ok(&args), "vx"), periods)
}

/// The CSV of `simulate` under `input` (the vehicle and its input flags) at amplitude `eps`, sampled
/// every `dt` through `t_end`, integrated to rtol 1e-12, atol 1e-13.
pub fn simulated_csv(input: &[&str], eps: f64, t_end: f64, dt: f64) -> String {
    let (amplitude, t_end, dt) = (eps.to_string(), t_end.to_string(), dt.to_string());
    let mut args = vec!["simulate", "--amplitude", &amplitude, "--t-end", &t_end, "--dt", &dt];
    args.extend(["--rtol", "1e-12", "--atol", "1e-13", "--format", "csv"]);
    args.extend(input);
    ok(&args)
}

/// The largest error of each series (JSON name) against its simulated column (CSV name) at
/// t = 0.5, 1, ..., 4, at each amplitude: `simulate` the vehicle and input flags, `extra(eps)`
/// flags that depend on the amplitude.
pub fn series_errors(
    doc: &serde_json::Value,
    simulate: &[&str],
    quantities: &[(&str, &str)],
    amplitudes: [f64; 2],
    extra: &dyn Fn(f64) -> Vec<String>,
) -> Vec<f64> {
    amplitudes
        .iter()
        .map(|&eps| {
            let flags = extra(eps);
            let mut input = simulate.to_vec();
            input.extend(flags.iter().map(String::as_str));
            let csv = simulated_csv(&input, eps, 4.0, 0.5);
            let times = csv_column(&csv, "t");
            quantities
                .iter()
                .flat_map(|(q, column)| {
                    let simulated = csv_column(&csv, column);
                    times.iter().zip(simulated).map(move |(&t, x)| (series_value(doc, q, eps, t) - x).abs())
                })
                .fold(0.0f64, f64::max)
        })
        .collect()
}

/// A CSV table of numbers: its header and its rows.
pub fn csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

/// The values of the column `name` of a `simulate --format csv` output.
pub fn csv_column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let col = lines.next().unwrap().split(',').position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    lines.map(|l| l.split(',').nth(col).unwrap().parse().unwrap()).collect()
}

/// Samples per period of the mean-acceleration estimates.
pub const SAMPLES_PER_PERIOD: usize = 400;

/// The change of v_x's period mean between the first and the last of `periods` periods, over the
/// time between them, from samples at t = k 2π/[`SAMPLES_PER_PERIOD`], k = 0..=n·periods.
pub fn period_mean_acceleration(vx: &[f64], periods: usize) -> f64 {
    let n = SAMPLES_PER_PERIOD;
    assert_eq!(vx.len(), n * periods + 1);
    // Trapezoid means over one period (n intervals).
    let mean = |from: usize| (0..n).map(|k| 0.5 * (vx[from + k] + vx[from + k + 1])).sum::<f64>() / n as f64;
    (mean(n * (periods - 1)) - mean(0)) / (2.0 * std::f64::consts::PI * (periods - 1) as f64)
}

/// An exact number as printed (`-7/128`, `3`) as f64.
pub fn fraction(q: &str) -> f64 {
    match q.split_once('/') {
        Some((p, r)) => p.parse::<f64>().unwrap() / r.parse::<f64>().unwrap(),
        None => q.parse::<f64>().unwrap(),
    }
}

/// A quantity's series from `expand ... --at ... --format json` (every coefficient and
/// transient rate a number), evaluated at amplitude `eps` and time `t`.
pub fn series_value(doc: &serde_json::Value, quantity: &str, eps: f64, t: f64) -> f64 {
    series_value_through(doc, quantity, eps, t, i64::MAX)
}

/// [`series_value`] of the terms through eps^`order`.
pub fn series_value_through(doc: &serde_json::Value, quantity: &str, eps: f64, t: f64, order: i64) -> f64 {
    // Series in Q(sqrt(D)) (JSON "sqrt_discriminant") write their numbers with sqrtD: read them as
    // rational functions with sqrtD a rational within 2^-120 of it.
    let root = doc["sqrt_discriminant"]["square"].as_str().map(|d| {
        let d: twistcar::algebra::Rational = d.parse().unwrap();
        twistcar::algebra::RationalFunction::constant(twistcar::perturb::sqrt_within(&d, 120))
    });
    let fraction = |text: &str| -> f64 {
        match &root {
            None => fraction(text),
            Some(root) => {
                let r: twistcar::algebra::RationalFunction = text.parse().unwrap();
                twistcar::algebra::ToF64::to_f64(&r.substitute("sqrtD", root).unwrap())
            }
        }
    };
    doc["series"][quantity]
        .as_array()
        .unwrap()
        .iter()
        .filter(|term| term["eps"].as_i64().unwrap() <= order)
        .map(|term| {
            // A transient's factor exp(rate t), the rate a number at a point.
            let decay = term.get("exp_rate").map_or(1.0, |r| (fraction(r.as_str().unwrap()) * t).exp());
            let c = decay * fraction(term["coeff"].as_str().unwrap());
            let h = term["harmonic"].as_f64().unwrap();
            let trig = if term["trig"] == "sin" { (h * t).sin() } else { (h * t).cos() };
            c * eps.powi(term["eps"].as_i64().unwrap() as i32) * t.powi(term["t"].as_i64().unwrap() as i32) * trig
        })
        .sum()
}
