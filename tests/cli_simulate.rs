//! End-to-end: the `twistcar simulate` and `twistcar figures` commands as a user runs them, and the figures `verify --svg` draws.

mod common;
use common::{ok, scratch, twistcar};

#[test]
fn json_contract_samples_at_exact_times_with_summary() {
    let out = twistcar(&["simulate", "--format", "json", "--at-times", "1,5,10"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let samples = doc["samples"].as_array().expect("samples list");
    let ts: Vec<f64> = samples.iter().map(|s| s["t"].as_f64().unwrap()).collect();
    assert_eq!(ts, vec![1.0, 5.0, 10.0]);
    for s in samples {
        for key in ["t", "x", "y", "theta", "phi", "xdot", "ydot", "thetadot", "phidot", "vx", "vy", "tau"] {
            assert!(s[key].as_f64().is_some_and(f64::is_finite), "sample key {key}");
        }
    }
    // φ(5) = 0.6 sin 5 in the default (angle) mode.
    assert!((samples[1]["phi"].as_f64().unwrap() - 0.6 * 5f64.sin()).abs() < 1e-12);
    let summary = &doc["summary"];
    assert!(summary["mean_forward_acceleration"].as_f64().unwrap() > 0.0);
    assert!(summary["steps"].as_u64().unwrap() > 10);
    assert!(summary["rhs_evaluations"].as_u64().unwrap() > summary["steps"].as_u64().unwrap());
}

#[test]
fn json_samples_match_the_library() {
    let out =
        twistcar(&["simulate", "--format", "json", "--at-times", "3.5", "--input", "torque", "--phi-initial", "0.1"]);
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut spec = twistcar::paper_vehicle::SimulationSpec::paper_fig2(20.0);
    spec.actuation = twistcar::paper_vehicle::Actuation::Torque {
        tau: twistcar::numeric::InputSignal::sine(0.0, 1.0, 1.0, 0.0),
        phi_initial: 0.1,
        phidot_initial: 0.0,
    };
    let s = twistcar::paper_vehicle::simulate(&spec, &mut |_| {}).unwrap().sample(3.5).unwrap();
    assert_eq!(doc["samples"][0]["theta"].as_f64().unwrap(), s.theta);
    assert_eq!(doc["samples"][0]["tau"].as_f64().unwrap(), 3.5f64.sin());
}

#[test]
fn csv_time_series_has_a_header_and_a_uniform_grid() {
    let out = twistcar(&["simulate", "--t-end", "2", "--dt", "0.5", "--waveform", "triangle", "--amplitude", "0.925"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,y,theta,phi,xdot,ydot,thetadot,phidot,vx,vy,tau,constraint_residual");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[4][0], 2.0);
    assert!(rows.iter().all(|r| r.len() == 13 && r[12] < 1e-9));
}

fn assert_one_line_error(args: &[&str], must_contain: &[&str]) {
    let out = twistcar(args);
    assert_eq!(out.status.code(), Some(2), "{args:?} should fail with exit code 2");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "one line expected, got: {err}");
    for m in must_contain {
        assert!(err.contains(m), "{args:?}: '{err}' should mention '{m}'");
    }
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_input_is_a_one_line_error_naming_the_flag_and_range() {
    assert_one_line_error(&["simulate", "--m", "0"], &["--m", "m > 0"]);
    assert_one_line_error(&["simulate", "--l1", "0"], &["--l1", "singular"]);
    assert_one_line_error(&["simulate", "--l3", "-0.2"], &["--l3", "l3 > 0"]);
    assert_one_line_error(&["simulate", "--amplitude", "nan"], &["--amplitude", "finite"]);
    assert_one_line_error(&["simulate", "--t-end", "0"], &["--t-end", "> 0"]);
    assert_one_line_error(&["simulate", "--rtol", "1"], &["--rtol", "1e-15"]);
    assert_one_line_error(&["simulate", "--atol", "-1"], &["--atol"]);
    assert_one_line_error(&["simulate", "--waveform", "sawtooth"], &["--waveform", "sine", "triangle", "square"]);
    assert_one_line_error(
        &["simulate", "--waveform", "square"],
        &["--waveform square is a torque input", "--input torque"],
    );
    assert_one_line_error(&["simulate", "--at-times", "1,x"], &["--at-times", "'x'"]);
    assert_one_line_error(&["simulate", "--at-times", "30"], &["--at-times", "outside"]);
    assert_one_line_error(&["simulate", "--harmonics", "0.1:2"], &["--harmonics"]);
}

#[test]
fn step_limit_is_a_clear_failure() {
    let out = twistcar(&["simulate", "--max-steps", "3"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("3 steps"), "{err}");
}

#[test]
fn help_explains_the_flags() {
    let out = twistcar(&["simulate", "--help"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for flag in [
        "--input",
        "--waveform",
        "--amplitude",
        "--offset",
        "--omega",
        "--phase",
        "--m",
        "--l1",
        "--l2",
        "--l3",
        "--phi-initial",
        "--xdot0",
        "--t-end",
        "--rtol",
        "--atol",
        "--format",
        "--at-times",
    ] {
        assert!(text.contains(flag), "--help lacks {flag}");
    }
}

#[test]
fn figures_writes_svg_plots_and_their_csv() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures-e2e");
    let _ = std::fs::remove_dir_all(&dir);
    let out = twistcar(&["figures", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let listing = String::from_utf8_lossy(&out.stdout);
    assert!(listing.lines().last().unwrap().starts_with("units: Figs. 2-4 are the paper's dimensional"), "{listing}");
    for name in [
        "fig2a_vx.svg",
        "fig2b_theta.svg",
        "fig2c_trajectory.svg",
        "fig3_vx.svg",
        "fig4a_angles.svg",
        "fig4b_trajectory.svg",
        "fig4c_vx.svg",
        "fig2.csv",
        "fig3.csv",
        "fig4_phi0_0.csv",
        "fig4_phi0_pi.csv",
    ] {
        let body = std::fs::read_to_string(dir.join(name)).unwrap_or_else(|_| panic!("{name} missing"));
        if name.ends_with(".svg") {
            assert!(body.starts_with("<svg") && body.contains("<polyline"), "{name} is not a drawn SVG");
        } else {
            assert!(body.lines().count() > 100, "{name} too short");
        }
    }
    // Fig. 5c: at small eps the simulated mean acceleration follows the eps^2 law, at large eps
    // the engine's order-6 law is closer than the eps^2 law.
    let csv = std::fs::read_to_string(dir.join("fig5c_mean_acceleration.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    let first = &rows[0];
    assert!((first[1] - first[2]).abs() < 0.01 * first[2], "eps = {}: {first:?}", first[0]);
    let last = rows.last().unwrap();
    assert!((last[1] - last[3]).abs() < (last[1] - last[2]).abs(), "eps = {}: {last:?}", last[0]);
}

/// `verify --svg`: orders whose v_x series are the same (odd orders add nothing to v_x about
/// phi0 = 0) are one curve whose legend names both, so the legend lists what a reader sees; the
/// axes are logarithmic in eps and the error themselves.
#[test]
fn verify_svg_names_orders_with_equal_errors_together() {
    let dir = scratch("verify-svg");
    let path = dir.join("v.svg");
    ok(&["verify", "--orders", "1,2,3", "--no-long-time", "--svg", path.to_str().unwrap()]);
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("N = 2, 3 (the same v_x series)"), "merged legend");
    assert!(svg.contains("\nN = 1\n") && !svg.contains("\nN = 3\n"), "N = 1 alone, N = 3 not apart");
    assert!(svg.contains("ε  [rad]") && !svg.contains("log₁₀"), "log axes, not log10 labels");
}
