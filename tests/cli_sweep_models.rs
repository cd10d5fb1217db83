//! End to end: `sweep --model` (issue 30 item 5), a model's motion over its own named axes, each
//! point's series the engine's exact expansion there.

mod common;
use common::{csv, json, ok, refused, series_value};

/// The twistcar through its model file, expanded at each point, against the generated module
/// `angle_tc` (through eps^8, evaluated by its own code) on the same grid: the same rows to
/// rounding, column for column.
#[test]
fn the_twistcar_swept_as_a_model_is_the_generated_solution() {
    let grid = ["--eps", "0.05:0.2:3", "--t", "0:20:6"];
    let mut by_model = vec!["sweep", "--model", "twistcar", "--order", "8"];
    by_model.extend(["--axis", "alpha=0.1:0.4:3", "--axis", "beta=0.5,0.7", "--axis", "v0=1"]);
    by_model.extend(grid);
    let mut built_in = vec!["sweep", "--alpha", "0.1:0.4:3", "--beta", "0.5,0.7", "--v0", "1"];
    built_in.extend(grid);
    let ((h1, a), (h2, b)) = (csv(&ok(&by_model)), csv(&ok(&built_in)));
    assert_eq!(h1, h2);
    assert_eq!(a.len(), 3 * 2 * 3 * 6);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        for (u, v) in x.iter().zip(y) {
            assert!((u - v).abs() < 1e-13, "{x:?} vs {y:?}");
        }
    }
}

/// The sleigh over its own parameters (its defaults where no axis is given): each row is
/// `expand --model sleigh-oscillator --at <that point> --mode full` evaluated there, and a row
/// from rest (vx0 = 0, where the symbolic series divide by zero) is as exact as any other.
#[test]
fn the_sleigh_sweeps_its_own_parameters_and_each_row_is_its_series_there() {
    let text = ok(&[
        "sweep",
        "--model",
        "sleigh-oscillator",
        "--axis",
        "mp=0.25,0.5",
        "--axis",
        "vx0=0,1",
        "--eps",
        "0.2",
        "--t",
        "0:3:4",
        "--order",
        "4",
    ]);
    let (header, rows) = csv(&text);
    assert_eq!(header, ["ib", "mp", "b", "r", "vx0", "eps", "t", "vx", "vy", "theta", "psi"]);
    assert_eq!(rows.len(), 2 * 2 * 4);
    for row in [&rows[3], &rows[6], &rows[13]] {
        let at = format!("ib=1/12,mp={},b=1/2,r=1/4,vx0={}", row[1], row[4]);
        let doc = json(&[
            "expand",
            "--model",
            "sleigh-oscillator",
            "--order",
            "4",
            "--mode",
            "full",
            "--at",
            &at,
            "--format",
            "json",
        ]);
        for (i, q) in ["vx", "vy", "theta", "psi"].iter().enumerate() {
            let want = series_value(&doc, q, row[5], row[6]);
            assert!((row[7 + i] - want).abs() < 1e-12, "{q} at {at}, t = {}: {} vs {want}", row[6], row[7 + i]);
        }
    }
    // JSON names the same columns.
    let doc = json(&[
        "sweep",
        "--model",
        "sleigh-oscillator",
        "--axis",
        "vx0=1",
        "--eps",
        "0.1",
        "--t",
        "0,1",
        "--format",
        "json",
    ]);
    assert_eq!(doc["columns"].as_array().unwrap().len(), 11);
    assert_eq!(doc["rows"].as_array().unwrap().len(), 2);
}

#[test]
fn a_model_sweep_refuses_what_it_cannot_do_in_one_line() {
    let m = ["sweep", "--model", "sleigh-oscillator"];
    let with = |extra: &[&'static str]| m.iter().copied().chain(extra.iter().copied()).collect::<Vec<_>>();
    refused(&with(&["--axis", "gamma=1"]), "--axis gamma: not one of ib, mp, b, r, vx0");
    refused(&with(&["--axis", "mp=1", "--axis", "mp=2"]), "--axis mp is given twice");
    refused(&with(&["--source", "simulation"]), "not built yet");
    refused(&["sweep", "--model", "twistcar", "--axis", "alpha=1.5"], "outside the model's domain");
    refused(&["sweep", "--model", "twistcar", "--alpha", "0.3"], "cannot be used with");
    refused(&["sweep", "--axis", "alpha=0.3"], "--model");
}
