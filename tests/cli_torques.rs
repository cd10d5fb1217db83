//! Torques on several shapes (issue 11): `expand`, `simulate` and `verify` take one `--torque`
//! per shape, the shapes without one held; the series converge to the simulation of the same
//! torques at the rate their order predicts.

mod common;
use common::{json, ok, refused, series_errors, series_value};

/// The snakeboard's defaults, moving forward at vx0 = 1/2.
const SNAKEBOARD: &str = "jb=1/3,jr=1/10,jw=1/100,vx0=1/2";

fn expand(torques: &[&str], order: &str) -> serde_json::Value {
    let mut args = vec!["expand", "--model", "snakeboard", "--input", "torque", "--order", order, "--at", SNAKEBOARD];
    for t in torques {
        args.extend(["--torque", t]);
    }
    args.extend(["--format", "json"]);
    json(&args)
}

fn simulate_flags<'a>(torques: &[&'a str]) -> Vec<&'a str> {
    let mut flags = vec!["--model", "snakeboard", "--input", "torque", "--vx0", "0.5"];
    for t in torques {
        flags.extend(["--torque", *t]);
    }
    flags
}

#[test]
fn torques_on_the_rotor_and_the_axles_converge_to_the_simulation() {
    let torques = ["psi = sin(t)", "phi = cos(t)"];
    let doc = expand(&torques, "3");
    assert_eq!(doc["input"], "torque");
    assert_eq!(doc["torque"], serde_json::json!({"psi": "sin(t)", "phi": "cos(t)"}));
    for key in ["vx", "vy", "theta", "psi", "phi", "tau", "tau_phi"] {
        assert!(doc["series"].get(key).is_some(), "no series {key}");
    }
    // The axles' own equation is 2 jw phi'' = tau_phi (the constraints do not involve phidot):
    // phi = eps (1 - cos t)/(2 jw) = 50 eps (1 - cos t) exactly, at order 1 alone.
    for t in [0.0, 0.7, 2.0, 5.0] {
        let exact = 50.0 * (1.0 - f64::cos(t));
        assert!((series_value(&doc, "phi", 1.0, t) - exact).abs() < 1e-12, "phi at t = {t}");
    }
    assert!(doc["series"]["phi"].as_array().unwrap().iter().all(|term| term["eps"] == 1));
    // Against the simulation of the same torques (the axle angle is 50 eps: small amplitudes).
    let quantities =
        [("vx", "vx"), ("theta", "theta"), ("psi", "psi"), ("phi", "phi"), ("tau", "tau_psi"), ("tau_phi", "tau_phi")];
    let e = series_errors(&doc, &simulate_flags(&torques), &quantities, [0.004, 0.002], &|_| vec![]);
    let slope = (e[0] / e[1]).log2();
    eprintln!("snakeboard, two torques, order 3: errors {e:?}, slope {slope:.2}");
    assert!(e[1] < 1e-4 && slope > 3.5, "errors {e:?}, slope {slope} (order 3 predicts >= 4)");
}

#[test]
fn a_torque_on_the_second_shape_alone_holds_the_first_and_reports_the_holding_torque() {
    let torques = ["phi = cos(t)"];
    let doc = expand(&torques, "3");
    assert!(doc["series"]["psi"].as_array().unwrap().is_empty(), "psi is held at 0");
    let text = ok(&[
        "expand",
        "--model",
        "snakeboard",
        "--input",
        "torque",
        "--torque",
        "phi = cos(t)",
        "--order",
        "2",
        "--at",
        SNAKEBOARD,
    ]);
    assert!(text.contains("shapes without a torque held there"), "{text}");
    // The torque holding the rotor (tau, on psi) is the simulation's tau_psi.
    let quantities = [("vx", "vx"), ("theta", "theta"), ("tau", "tau_psi"), ("psi", "psi")];
    let e = series_errors(&doc, &simulate_flags(&torques), &quantities, [0.004, 0.002], &|_| vec![]);
    let slope = (e[0] / e[1]).log2();
    eprintln!("snakeboard, axle torque, rotor held, order 3: errors {e:?}, slope {slope:.2}");
    assert!(e[1] < 1e-4 && slope > 3.5, "errors {e:?}, slope {slope}");
    // The simulation's JSON says how each shape was driven.
    let run = json(&[
        "simulate",
        "--model",
        "snakeboard",
        "--input",
        "torque",
        "--torque",
        "phi = cos(t)",
        "--amplitude",
        "0.001",
        "--t-end",
        "1",
        "--format",
        "json",
    ]);
    let drives: Vec<&str> =
        run["spec"]["shapes"].as_array().unwrap().iter().map(|s| s["drive"].as_str().unwrap()).collect();
    assert_eq!(drives, ["held", "torque"]);
    // The holding torque is not zero: the rotor would turn if it were free.
    assert!(series_value(&doc, "tau", 0.01, 1.0).abs() > 1e-4);
}

#[test]
fn verify_takes_torques_on_several_shapes() {
    let doc = json(&[
        "verify",
        "--model",
        "snakeboard",
        "--input",
        "torque",
        "--torque",
        "psi = sin(t)",
        "--torque",
        "phi = cos(t)",
        "--orders",
        "1,2,3",
        "--at",
        // Two parameter points.
        &format!("{SNAKEBOARD};jb=1/2,jr=1/5,jw=1/50,vx0=1"),
        "--format",
        "json",
    ]);
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 12);
    for f in fits {
        assert_eq!(f["agrees"], true, "{f}");
    }
    let notes = doc["notes"].as_array().unwrap();
    assert!(notes.iter().any(|n| n.as_str().unwrap().contains("tau_phi = eps*(cos(t)) on phi")), "{notes:?}");
}

#[test]
fn torques_the_engine_cannot_take_are_refused_with_the_reason() {
    let base = ["expand", "--model", "snakeboard", "--input", "torque", "--at", SNAKEBOARD];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [&base[..], extra].concat() };
    refused(&with(&["--torque", "phi = cos(t)", "--torque", "phi = sin(t)"]), "two torques on phi");
    refused(&with(&["--torque", "chi = cos(t)"]), "'chi' is not a shape");
    // A held shape has no rate of its own to start.
    refused(&with(&["--torque", "phi = cos(t)", "--initial", "psidot=eps"]), "initial value of psidot");
    refused(
        &[
            "simulate",
            "--model",
            "snakeboard",
            "--input",
            "torque",
            "--torque",
            "phi = cos(t)",
            "--initial",
            "psidot=0.1",
        ],
        "psi carries no torque, so it is held",
    );
    refused(&["expand", "--model", "snakeboard", "--torque", "phi = cos(t)"], "give --input torque");
}

#[test]
fn gaits_and_torques_may_come_from_a_file() {
    let path = std::env::temp_dir().join(format!("twistcar-torques-{}.txt", std::process::id()));
    std::fs::write(&path, "# the drive pair\npsi = sin(t)\n\nphi = cos(t)   # the axles\n").unwrap();
    let file = format!("@{}", path.display());
    let from_file = json(&[
        "expand",
        "--model",
        "snakeboard",
        "--input",
        "torque",
        "--torque",
        &file,
        "--order",
        "2",
        "--at",
        SNAKEBOARD,
        "--format",
        "json",
    ]);
    assert_eq!(from_file, expand(&["psi = sin(t)", "phi = cos(t)"], "2"), "the file is the flags");
    let gaits = json(&["expand", "--model", "snakeboard", "--gait", &file, "--order", "2", "--format", "json"]);
    let flags = json(&[
        "expand",
        "--model",
        "snakeboard",
        "--gait",
        "psi = sin(t)",
        "--gait",
        "phi = cos(t)",
        "--order",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(gaits, flags);
    std::fs::write(&path, "# nothing\n").unwrap();
    refused(&["expand", "--model", "snakeboard", "--gait", &file], "the file holds no gait");
    std::fs::remove_file(&path).unwrap();
    refused(&["expand", "--model", "snakeboard", "--gait", &file], "cannot read");
}
