//! End to end: a sweep says where its series leave their range (issue 31: `sweep --input torque
//! --mode full --eps 0.1 --t 1e6` printed phi = 68,344 rad with no word). The warning must be
//! right both ways: where it is given the series is far from the simulation, where it is not
//! the series is close.

mod common;
use common::{csv, twistcar};

/// The stderr and the rows of a sweep that must succeed.
fn sweep(args: &[&str]) -> (String, Vec<Vec<f64>>) {
    let out = twistcar(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{args:?}: {err}");
    (err, csv(&String::from_utf8_lossy(&out.stdout)).1)
}

#[test]
fn a_series_far_outside_its_range_is_said_once_on_stderr_and_in_the_json() {
    let args = ["sweep", "--input", "torque", "--mode", "full", "--eps", "0.1", "--t", "1e6"];
    let (err, _) = sweep(&args);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(
            "warning: the series are outside their range at alpha=0.2, beta=0.5, v0=1, eps = 0.1, t = 1000000"
        ),
        "{err}"
    );
    assert!(err.contains("the eps^3 term of phi is 100% of its terms' sum"), "{err}");
    let out = twistcar(&[&args[..], &["--format", "json"]].concat());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let range = &doc["series_out_of_range"];
    assert_eq!(range["order"], 3);
    assert_eq!(range["tolerance"], 0.1);
    assert_eq!(range["quantity"], "phi");
    assert_eq!(range["at"]["t"], 1e6);
    assert!(range["last_term_fraction"].as_f64().unwrap() > 0.99, "{range}");
    assert_eq!(doc["rows"].as_array().unwrap().len(), 1, "the rows are still written");
}

#[test]
fn the_warning_marks_the_series_that_disagree_with_the_simulation_and_only_those() {
    // The sleigh from vx0 = 1 under a torque, full series through eps^2, at t = 2: at eps = 0.1
    // the warning is given (the series' vx is 11, the simulation's 0.9); at eps = 0.001 not
    // (they agree to 4e-6; the arm's small inertia makes eps psi large even at eps = 0.01,
    // where vx is 4 % off and its eps^2 term 9 % of the sum: under the 10 % warned at).
    let grid = |eps: &'static str| {
        [
            "sweep",
            "--model",
            "sleigh-oscillator",
            "--input",
            "torque",
            "--mode",
            "full",
            "--axis",
            "mp=0.1",
            "--axis",
            "vx0=1",
            "--order",
            "2",
            "--t",
            "2",
            "--eps",
            eps,
        ]
    };
    for (eps, warned) in [("0.1", true), ("0.001", false)] {
        let (err, series) = sweep(&grid(eps));
        let (_, runs) = sweep(&[&grid(eps)[..], &["--source", "simulation"]].concat());
        let vx = 7; // after ib, mp, b, r, vx0, eps, t
        let gap = (series[0][vx] - runs[0][vx]).abs() / runs[0][vx].abs();
        assert_eq!(err.contains("outside their range"), warned, "eps = {eps}: {err}");
        if warned {
            assert!(gap > 1.0, "eps = {eps}: warned, yet the series is within {gap} of the simulation");
        } else {
            assert!(gap < 1e-4, "eps = {eps}: not warned, yet the series is {gap} off the simulation");
        }
    }
    // The built-in angle series through eps^8 over the README's grid (eps to 0.5, t to 20) are
    // in range: no warning.
    let (err, rows) = sweep(&["sweep", "--alpha", "0.05:0.5:4", "--beta", "0.2:0.9:3", "--eps", "0.05:0.5:4"]);
    assert!(err.is_empty(), "{err}");
    assert_eq!(rows.len(), 4 * 3 * 4 * 201);
}
