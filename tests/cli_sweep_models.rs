//! End to end: `sweep --model` (issue 30 item 5), a model's motion over its own named axes, each
//! point's series the engine's exact expansion there, or the model file's own simulation.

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
    refused(&with(&["--source", "simulation", "--t", "0"]), "a simulation needs some t > 0");
    refused(&["sweep", "--model", "twistcar", "--axis", "alpha=1.5"], "outside the model's domain");
    refused(&["sweep", "--model", "twistcar", "--alpha", "0.3"], "cannot be used with");
    refused(&["sweep", "--axis", "alpha=0.3"], "--model");
}

/// The largest |series - simulation| of the motion columns (vx, vy, theta, the shape) of two
/// sweeps of the same grid, for each eps in `eps` (rows' grid columns equal, checked).
fn worst_by_eps(series: &str, simulated: &str, eps_column: usize, eps: &[f64]) -> Vec<f64> {
    let ((h1, a), (h2, b)) = (csv(series), csv(simulated));
    assert_eq!(h1, h2, "the same columns");
    assert_eq!(a.len(), b.len());
    eps.iter()
        .map(|&e| {
            a.iter()
                .zip(&b)
                .filter(|(x, _)| x[eps_column] == e)
                .map(|(x, y)| {
                    assert_eq!(x[..eps_column + 2], y[..eps_column + 2], "the same grid point");
                    x[eps_column + 2..].iter().zip(&y[eps_column + 2..]).map(|(u, v)| (u - v).abs()).fold(0.0, f64::max)
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

/// `sweep --model M --source simulation` runs the model file's generic simulation at each point
/// and eps, started where the series start: the series of order N (the same grid, columns
/// equal) converge to it at rate N + 1 at least, for a general model (the sleigh, two points)
/// and a model of the paper's form (the twistcar, whose speed column is v0: the simulation
/// must start at the v_x that v0 means).
#[test]
fn a_model_sweep_of_simulations_is_what_its_series_converge_to() {
    let eps = ["--eps", "0.05,0.1", "--t", "0:6:13"];
    let sleigh = ["sweep", "--model", "sleigh-oscillator", "--axis", "mp=0.2,0.4", "--axis", "vx0=0.5", "--order", "3"];
    let twistcar = ["sweep", "--model", "twistcar", "--axis", "alpha=0.2,0.3", "--axis", "v0=1", "--order", "3"];
    for (base, eps_column) in [(&sleigh[..], 5), (&twistcar[..], 3)] {
        let series: Vec<&str> = base.iter().chain(&eps).copied().collect();
        let simulated: Vec<&str> = series.iter().copied().chain(["--source", "simulation"]).collect();
        let worst = worst_by_eps(&ok(&series), &ok(&simulated), eps_column, &[0.05, 0.1]);
        let slope = (worst[1] / worst[0]).log2();
        assert!(worst[1] > 1e-9 && worst[1] < 1e-3, "{base:?}: errors {worst:?} (something was measured)");
        assert!(slope > 3.5, "{base:?}: errors {worst:?}, slope {slope} (order 3 leaves eps^4 out)");
    }
    let doc = json(&[
        "sweep",
        "--model",
        "sleigh-oscillator",
        "--source",
        "simulation",
        "--eps",
        "0.1",
        "--t",
        "0:1:2",
        "--format",
        "json",
    ]);
    let source = doc["source"].as_str().unwrap();
    assert!(source.starts_with("simulation: sleigh-oscillator") && source.contains("rtol = 1e-10"), "{source}");
}
