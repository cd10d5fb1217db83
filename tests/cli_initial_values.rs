//! `expand --initial`: free velocities (and under torque input the shape's rate) that start at
//! an exact polynomial in eps, checked against `simulate --initial` started at that number.

mod common;
use common::{json, ok, refused, series_errors, series_value};

const SLEIGH: &str = "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1";

/// [`series_errors`] with `--initial <start(eps)>` added to each simulation.
fn errors(
    doc: &serde_json::Value,
    simulate: &[&str],
    quantities: &[&str],
    amplitudes: [f64; 2],
    start: &dyn Fn(f64) -> String,
) -> Vec<f64> {
    let columns: Vec<(&str, &str)> = quantities.iter().map(|q| (*q, *q)).collect();
    series_errors(doc, simulate, &columns, amplitudes, &|eps| vec!["--initial".into(), start(eps)])
}

#[test]
fn a_sleigh_started_turning_at_order_eps_converges_to_the_simulation() {
    let order = 3;
    let doc = json(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--order",
        "3",
        "--mode",
        "full",
        "--at",
        SLEIGH,
        "--initial",
        "thetadot=eps/3",
        "--format",
        "json",
    ]);
    assert_eq!(doc["momenta"], serde_json::json!(["vx", "thetadot"]));
    assert_eq!(doc["initial"]["thetadot"], "1/3*eps");
    // The series start where they were told to, at every amplitude.
    for eps in [0.3, 0.01] {
        assert!((series_value(&doc, "thetadot", eps, 0.0) - eps / 3.0).abs() < 1e-14);
        assert!((series_value(&doc, "vx", eps, 0.0) - 1.0).abs() < 1e-14);
    }
    let simulate = ["--model", "sleigh-oscillator", "--vx0", "1"];
    let e = errors(&doc, &simulate, &["vx", "thetadot", "theta"], [0.2, 0.1], &|eps| format!("thetadot={}", eps / 3.0));
    let slope = (e[0] / e[1]).log2();
    eprintln!("sleigh from thetadot = eps/3: errors {e:?}, slope {slope:.2}");
    assert!(e[1] < 1e-3 && slope > order as f64 + 0.5, "errors {e:?}, slope {slope} (order 3 predicts 4)");
    // Without the initial turn the series differ (the test measures the start), and a zero start
    // is the plain expansion exactly.
    let plain_args = ["expand", "--model", "sleigh-oscillator", "--order", "3", "--mode", "full", "--at", SLEIGH];
    let plain = json(&[&plain_args[..], &["--format", "json"]].concat());
    assert_ne!(plain["series"], doc["series"]);
    let zero = json(&[&plain_args[..], &["--initial", "thetadot=0", "--format", "json"]].concat());
    assert_eq!(plain["series"], zero["series"]);
}

#[test]
fn a_steering_rate_started_at_order_eps_under_torque_converges_to_the_simulation() {
    let doc = json(&[
        "expand",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "3",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
        "--initial",
        "phidot=eps/2 - eps^2",
        "--format",
        "json",
    ]);
    assert_eq!(doc["initial"]["phidot"], "-eps^2 + 1/2*eps", "the value as the engine reads it");
    let simulate = ["--model", "twistcar", "--input", "torque", "--vx0", "1"];
    // About 0 the torque-driven twistcar is unstable at these parameters: small amplitudes.
    let e =
        errors(&doc, &simulate, &["vx", "vy", "phi"], [0.02, 0.01], &|eps| format!("phidot={}", eps / 2.0 - eps * eps));
    let slope = (e[0] / e[1]).log2();
    eprintln!("twistcar torque from phidot = eps/2 - eps^2: errors {e:?}, slope {slope:.2}");
    assert!(e[1] < 1e-3 && slope > 3.5, "errors {e:?}, slope {slope}");
    // The text output says where it started.
    let text = ok(&[
        "expand",
        "--input",
        "torque",
        "--order",
        "2",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
        "--initial",
        "phidot=eps/2",
    ]);
    assert!(text.contains("# initial values: phidot(0) = 1/2*eps"), "{text}");
}

#[test]
fn initial_values_the_engine_cannot_take_are_refused_with_the_reason() {
    let sleigh = ["expand", "--model", "sleigh-oscillator", "--at", SLEIGH, "--order", "2"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [&sleigh[..], extra].concat() };
    refused(&with(&["--initial", "vy=eps"]), "not free here (free: thetadot");
    refused(&with(&["--initial", "vx=eps"]), "vx(0) is vx0");
    // An O(1) turn: the locked sleigh is then not in relative equilibrium.
    refused(&with(&["--initial", "thetadot=1/3"]), "thetadot = 1/3, the other free velocities 0");
    refused(&with(&["--initial", "thetadot=alpha*eps"]), "polynomial in eps");
    refused(&with(&["--initial", "thetadot=eps,thetadot=0"]), "given twice");
    refused(&["expand", "--initial", "thetadot=eps"], "no free velocity besides vx");
    refused(&["expand", "--input", "torque", "--at", "alpha=1/5,beta=1/2,vx0=1", "--initial", "phidot=1"], "order eps");
}
