//! End to end: vehicles as model files (`--model`), as a user runs them.

mod common;
use common::{csv, json, ok as stdout, refused, scratch, series_value, twistcar};

#[test]
fn the_shipped_twistcar_file_gives_todays_output_byte_for_byte() {
    for (mut with, without) in [
        (vec!["reduce", "--format", "latex"], vec!["reduce", "--format", "latex"]),
        (vec!["expand", "--order", "4"], vec!["expand", "--order", "4"]),
        (
            vec!["expand", "--order", "3", "--phi0", "pi", "--format", "json"],
            vec!["expand", "--order", "3", "--phi0", "pi", "--format", "json"],
        ),
        (
            vec!["expand", "--order", "2", "--at", "alpha=1/5,beta=1/2,v0=1"],
            vec!["expand", "--order", "2", "--at", "alpha=1/5,beta=1/2,v0=1"],
        ),
    ] {
        with.extend(["--model", "twistcar"]);
        assert_eq!(stdout(&with), stdout(&without), "{with:?}");
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml");
    assert_eq!(stdout(&["expand", "--order", "2", "--model", path]), stdout(&["expand", "--order", "2"]));
    assert!(stdout(&["reduce", "--model", "twistcar"]).ends_with("velocity terms B: derived from the mass matrix\n"));
}

#[test]
fn a_vehicle_the_engine_has_never_seen_reduces_and_expands() {
    let r = stdout(&["reduce", "--model", "twistcar-inertia", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&r).unwrap();
    assert!(doc["velocity_terms"].as_str().unwrap().contains("derived"));
    let e = stdout(&[
        "expand",
        "--model",
        "twistcar-inertia",
        "--order",
        "2",
        "--format",
        "json",
        "--at",
        "alpha=1/5,beta=1/2,ib=1/20,mu=1/10,jf=1/200,v0=1",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&e).unwrap();
    assert_eq!(doc["model"], "twistcar-inertia");
    assert!(doc["series"]["vx"].as_array().is_some_and(|t| !t.is_empty()));
}

#[test]
fn bad_models_are_one_line_errors() {
    let dir = scratch("models");
    let bad = dir.join("bad.toml");
    let text = include_str!("../models/twistcar.toml")
        .replace("[\"0\", \"1\", \"0\", \"0\"],", "[\"0\", \"1\", \"2\", \"0\"],");
    std::fs::write(&bad, text).unwrap();
    for (args, says) in [
        (vec!["reduce", "--model", bad.to_str().unwrap()], "mass, row 2, column 3: is not symmetric"),
        (
            vec!["reduce", "--model", "no-such-model"],
            "not a shipped model (twistcar, twistcar-inertia, twistcar-dissipative, sleigh-oscillator, sleigh-drag, snakeboard, wheeled-snake)",
        ),
        (vec!["reduce", "--model", dir.to_str().unwrap()], "not a regular file"),
        (
            vec!["expand", "--model", "twistcar-inertia", "--input", "torque", "--mode", "full", "--order", "2"],
            "block are not rational (--mode steady, the transient-free series, needs no eigenvalue; at a point, --at, \
             the full series is exact where the rates are irrational or complex)",
        ),
        (
            vec!["expand", "--model", "twistcar-inertia", "--input", "torque", "--order", "3"],
            "need 1 <= order <= 2 (the transient-free series where the transients have no closed form",
        ),
        (
            vec!["expand", "--model", "twistcar-inertia", "--at", "alpha=1/5,gamma=1"],
            "unknown name 'gamma' (known here: alpha, beta, ib, mu, jf, v0, vx0)",
        ),
    ] {
        refused(&args, says);
    }
}

#[test]
fn the_generic_simulator_moves_the_twistcar_file_as_the_dedicated_one_moves_the_twistcar() {
    // The dimensional vehicle with m = 1, l1 + l2 = 1 is the nondimensional one of the file's defaults.
    for input in ["angle", "torque"] {
        let common = ["simulate", "--input", input, "--t-end", "10", "--dt", "0.5"];
        let generic = stdout(&[&common[..], &["--model", "twistcar", "--vx0", "0.3"]].concat());
        let dedicated = stdout(
            &[&common[..], &["--m", "1", "--l1", "0.5", "--l2", "0.5", "--l3", "0.2", "--xdot0", "0.3"]].concat(),
        );
        let ((h1, a), (h2, b)) = (csv(&generic), csv(&dedicated));
        assert_eq!(h1, h2, "the same columns");
        assert_eq!(a.len(), 21);
        let worst = a
            .iter()
            .zip(&b)
            .flat_map(|(r, s)| r[..12].iter().zip(&s[..12]).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{input}: largest difference {worst:e}");
    }
}

#[test]
fn a_model_file_is_simulated_and_verified() {
    let json = stdout(&[
        "simulate",
        "--model",
        "twistcar-inertia",
        "--param",
        "mu=1/5",
        "--format",
        "json",
        "--at-times",
        "0,5",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["spec"]["parameters"]["mu"], 0.2);
    assert_eq!(doc["spec"]["parameters"]["ib"], 0.05, "the rest from the file's defaults");
    assert!(doc["samples"][1]["x"].as_f64().unwrap().abs() > 1e-3);
    assert!(doc["summary"]["phi_max"].as_f64().unwrap() > 0.5);
    let report = stdout(&["verify", "--model", "twistcar-inertia", "--orders", "1,2", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(doc["model"], "twistcar-inertia");
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 2 * 2);
    assert!(fits.iter().all(|f| f["agrees"] == true && f["points_fitted"].as_u64().unwrap() >= 3), "{report}");
}

#[test]
fn model_runs_refuse_what_does_not_apply() {
    for (args, says) in [
        (
            vec!["simulate", "--model", "twistcar-inertia", "--l1", "2"],
            "--l1 is a flag of the built-in dimensional twistcar",
        ),
        (vec!["simulate", "--model", "twistcar-inertia", "--param", "gamma=1"], "unknown name 'gamma'"),
        (vec!["simulate", "--model", "twistcar", "--initial", "thetadot=1"], "the constraints cannot hold at t = 0"),
        (
            vec!["simulate", "--model", "twistcar", "--initial", "phidot=1"],
            "with angle input the shape rates come from the input",
        ),
        (vec!["simulate", "--model", "twistcar", "--vx0", "1e300"], "--vx0 1e300 is out of range"),
        (vec!["simulate", "--param", "alpha=1"], "required arguments were not provided"),
        (
            // Symbolically the rates are no rational functions: the full series needs a point
            // (where they are rational, irrational or complex; the steady series do not).
            vec!["expand", "--model", "twistcar-inertia", "--input", "torque", "--mode", "full", "--order", "2"],
            "are not rational",
        ),
        (
            vec!["expand", "--model", "twistcar-dissipative", "--input", "torque", "--order", "2"],
            "not a relative equilibrium",
        ),
        (vec!["average", "--model", "twistcar-inertia"], "its (u, phi) rates are irrational there: not derived yet"),
        (
            vec![
                "codegen",
                "--model",
                "sleigh-oscillator",
                "--input",
                "torque",
                "--gait",
                "psi = sin(t)",
                "--lang",
                "c",
            ],
            "--gait is a shape motion",
        ),
        (vec!["expand", "--torque", "phi = sin(t)"], "give --input torque"),
        (vec!["expand", "--model", "twistcar-dissipative", "--order", "2"], "not a relative equilibrium"),
        // A partial point is refused before any work, naming what it leaves out.
        (vec!["expand", "--mode", "full"], "--mode applies to --input torque, and to models with damping"),
        (vec!["expand", "--model", "sleigh-oscillator", "--order", "6"], "--at"),
        (vec!["expand", "--model", "sleigh-oscillator", "--at", "ib=1/12,v0=1"], "unknown name 'v0'"),
        (vec!["verify", "--model", "twistcar-inertia", "--at", "alpha=1/5,beta=1/2"], "no value for ib"),
        (vec!["verify", "--at", "alpha=1/5"], "give --model (or --gait,"),
        (vec!["analyze", "--at", "alpha=1/5"], "required arguments were not provided"),
    ] {
        let out = twistcar(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn a_one_constraint_vehicle_expands_through_the_general_reduction_and_verifies() {
    let at = "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=0";
    let json = stdout(&["expand", "--model", "sleigh-oscillator", "--order", "3", "--at", at, "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["model"], "sleigh-oscillator");
    let series = doc["series"].as_object().unwrap();
    assert_eq!(
        series.keys().collect::<Vec<_>>(),
        ["psi", "tau", "theta", "thetadot", "vx", "vy"],
        "keyed by the shape's own name, and the momentum variables"
    );
    assert_eq!(doc["momenta"], serde_json::json!(["vx", "thetadot"]), "the momentum variables are named");
    assert!(series["vx"].as_array().is_some_and(|t| !t.is_empty()), "it moves");
    assert!(stdout(&["expand", "--model", "sleigh-oscillator", "--order", "2", "--at", at, "--format", "latex"])
        .contains("\\psi"));
    let reduced = stdout(&["reduce", "--model", "sleigh-oscillator", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&reduced).unwrap();
    assert_eq!(doc["reduction"], "general");
    assert_eq!(doc["momenta"], serde_json::json!(["p_x", "p_theta"]));
    assert_eq!(doc["body"]["vy"], "0", "the knife edge");
    let report = stdout(&["verify", "--model", "sleigh-oscillator", "--orders", "1,2,3", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&report).unwrap();
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 3 * 2);
    assert!(fits.iter().all(|f| f["agrees"] == true), "{report}");
}

#[test]
fn analyze_gives_a_models_mean_motion_by_order() {
    // Damping: no mean acceleration, a steady mean speed, forward at phi0 = 0 and backward at pi.
    let at = "alpha=1/5,beta=1/2,cr=1/10,cf=1/10,vx0=0";
    let json = stdout(&["analyze", "--model", "twistcar-dissipative", "--at", at, "--order", "2", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let configs = doc["configurations"].as_array().unwrap();
    let speed = |c: &serde_json::Value| c["mean_forward_speed_constant_term"][0]["coeff"].as_str().unwrap().to_string();
    assert_eq!(configs[0]["mean_forward_acceleration"][0]["coeff"], "0");
    assert!(!speed(&configs[0]).starts_with('-') && speed(&configs[0]) != "0", "{json}");
    assert!(speed(&configs[1]).starts_with('-'), "reverses at phi0 = pi: {json}");
    // The inertia model with its inertias at zero has the paper's a2 = alpha beta (alpha + beta)/(2 (1 - alpha)^2).
    let json = stdout(&[
        "analyze",
        "--model",
        "twistcar-inertia",
        "--order",
        "2",
        "--format",
        "json",
        "--at",
        "alpha=1/5,beta=1/2,ib=0,mu=0,jf=0,v0=1",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let a2 = doc["configurations"][0]["mean_forward_acceleration"][0]["coeff"].as_str().unwrap().to_string();
    assert_eq!(a2, "7/128", "0.2 * 0.5 * 0.7 / (2 * 0.64) = 7/128");
}

/// Order 4 of a model with two momentum variables (the sleigh; it was capped at 3, order 4 having
/// run past 20 minutes): symbolic in r and vx0, then evaluated at r = 1/4, vx0 = 1, every term
/// equals the expansion at that whole point (the fully symbolic order 4 was checked so too: 41
/// terms, 16 s).
#[test]
fn the_sleighs_order_four_in_symbols_is_its_order_four_at_a_point() {
    use std::collections::HashMap;
    use twistcar::algebra::{Rational, RationalFunction};
    let partial = json(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--order",
        "4",
        "--at",
        "ib=1/12,mp=1/4,b=1/2",
        "--format",
        "json",
    ]);
    let whole = json(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--order",
        "4",
        "--at",
        "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1",
        "--format",
        "json",
    ]);
    let point: HashMap<String, Rational> =
        [("r".to_string(), "1/4".parse().unwrap()), ("vx0".to_string(), "1".parse().unwrap())].into();
    let value = |text: &str| -> Rational { text.parse::<RationalFunction>().unwrap().eval_rational(&point).unwrap() };
    let terms = |doc: &serde_json::Value, q: &str| -> HashMap<String, Rational> {
        let mut out: HashMap<String, Rational> = HashMap::new();
        for t in doc["series"][q].as_array().unwrap() {
            let rate = t.get("exp_rate").map(|r| value(r.as_str().unwrap()).to_string()).unwrap_or_default();
            let key = format!("{} {} {} {} {rate}", t["eps"], t["harmonic"], t["t"], t["trig"]);
            let c = value(t["coeff"].as_str().unwrap());
            let sum = out.get(&key).cloned().map_or(c.clone(), |s| s + c);
            out.insert(key, sum);
        }
        out.retain(|_, c| *c != Rational::from_integer(0.into()));
        out
    };
    let quantities: Vec<&String> = whole["series"].as_object().unwrap().keys().collect();
    assert!(quantities.len() >= 5, "{quantities:?}");
    for q in quantities {
        let (a, b) = (terms(&partial, q), terms(&whole, q));
        assert_eq!(a, b, "{q}");
        // vx's orders are even, theta's odd: each has its top order's terms.
        let top = match q.as_str() {
            "vx" => Some("4 "),
            "theta" => Some("3 "),
            _ => None,
        };
        if let Some(k) = top {
            assert!(a.keys().any(|key| key.starts_with(k)), "{q} has eps^{k}terms");
        }
    }
}

#[test]
fn a_slow_order_is_noted_once_though_analyze_expands_twice() {
    // analyze expands about 0 and about pi: the same order, one note (it printed two).
    let out = twistcar(&["analyze", "--model", "twistcar", "--order", "37", "--at", "alpha=1/5,beta=1/2,vx0=1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches("note: --order 37 is slow here").count(), 1, "{err}");
}

#[test]
fn the_torque_a_models_gait_needs_converges_to_the_simulations() {
    // tau of the general reduction (k^T (M v' + B + D v)) against the torque the generic
    // simulator solves for at every step, for a vehicle the paper never saw.
    let doc: serde_json::Value = serde_json::from_str(&stdout(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--order",
        "3",
        "--format",
        "json",
        "--at",
        "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=0",
    ]))
    .unwrap();
    let times = [1.0, 2.5, 4.0];
    let mut errors = Vec::new();
    for eps in [0.2, 0.1] {
        let csv = stdout(&[
            "simulate",
            "--model",
            "sleigh-oscillator",
            "--amplitude",
            &eps.to_string(),
            "--t-end",
            "4",
            "--at-times",
            "1,2.5,4",
            "--rtol",
            "1e-12",
            "--atol",
            "1e-12",
            "--format",
            "csv",
        ]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header.iter().position(|h| *h == "tau").unwrap();
        let simulated: Vec<f64> = lines.map(|l| l.split(',').nth(col).unwrap().parse().unwrap()).collect();
        let error = times
            .iter()
            .zip(&simulated)
            .map(|(&t, &tau)| (series_value(&doc, "tau", eps, t) - tau).abs())
            .fold(0.0f64, f64::max);
        errors.push(error);
    }
    let slope = (errors[0] / errors[1]).log2();
    eprintln!("sleigh tau errors {errors:?}, slope {slope:.2}");
    assert!(errors[1] < 1e-3 && slope > 3.5, "errors {errors:?}, slope {slope} (order 3 predicts >= 4)");
}

#[test]
fn a_model_with_denominators_in_its_constraints_reduces_through_the_general_path() {
    // A rational constraint entry used to reach the paper's Bareiss determinant and panic there.
    let dir = scratch("rational");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml")).unwrap();
    let rational = text.replace(r#"["0", "-1", "beta", "0"]"#, r#"["0", "-1", "beta/(2 + cos(phi))", "0"]"#);
    assert_ne!(rational, text);
    let path = dir.join("rational.toml");
    std::fs::write(&path, rational).unwrap();
    let p = path.to_str().unwrap();
    assert!(stdout(&["reduce", "--model", p]).contains("general reduction"));
    let e = stdout(&["expand", "--model", p, "--order", "2", "--at", "alpha=1/5,beta=1/2,vx0=1"]);
    assert!(e.contains("vx[2]"), "{e}");
}

#[test]
fn torque_input_on_models_converges_to_the_simulation_in_both_modes() {
    // From rest: the dissipative twistcar (its forward speed decays at -(cr + cf)) and the sleigh.
    for model in ["twistcar-dissipative", "sleigh-oscillator"] {
        for mode in ["full", "steady"] {
            let report = stdout(&[
                "verify", "--model", model, "--input", "torque", "--mode", mode, "--orders", "1,2,3", "--format",
                "json",
            ]);
            let doc: serde_json::Value = serde_json::from_str(&report).unwrap();
            assert_eq!((doc["input"].as_str(), doc["mode"].as_str()), (Some("torque"), Some(mode)));
            let fits = doc["fits"].as_array().unwrap();
            assert_eq!(fits.len(), 2 * 3 * 2, "{model} {mode}");
            assert!(
                fits.iter().all(|f| f["agrees"] == true && f["points_fitted"].as_u64().unwrap() >= 3),
                "{model} {mode}: {report}"
            );
        }
    }
    // The series: tau is the input, the transient's rate is printed, JSON says which input.
    let at = "alpha=1/5,beta=1/2,cr=1/10,cf=1/10,vx0=0";
    let text = stdout(&[
        "expand",
        "--model",
        "twistcar-dissipative",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "2",
        "--at",
        at,
    ]);
    assert!(text.contains("torque tau = eps*sin(t) on the shape about phi = 0, full solution"), "{text}");
    assert!(text.contains("mu1 = -1/5") && text.contains("tau[1] = sin(t)"), "{text}");
    let json = stdout(&[
        "expand",
        "--model",
        "twistcar-dissipative",
        "--input",
        "torque",
        "--order",
        "2",
        "--at",
        at,
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!((doc["input"].as_str(), doc["mode"].as_str()), (Some("torque"), Some("steady")));
    // Any torque waveform (--torque, the --gait syntax): the series converge to the simulation
    // under that torque, and the JSON records it.
    let report = stdout(&[
        "verify",
        "--model",
        "sleigh-oscillator",
        "--input",
        "torque",
        "--torque",
        "psi = sin(t) + 1/2*cos(2*t)",
        "--orders",
        "1,2,3",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&report).unwrap();
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 3 * 2);
    assert!(fits.iter().all(|f| f["agrees"] == true), "{report}");
    assert!(doc["notes"].to_string().contains("tau = eps*(sin(t) + 1/2*cos(2*t)) on psi"), "{report}");
    let json = stdout(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--input",
        "torque",
        "--torque",
        "psi = cos(t)",
        "--order",
        "1",
        "--at",
        "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=0",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["torque"]["psi"], "cos(t)");
    assert!(doc["series"]["tau"].to_string().contains("\"trig\":\"cos\""), "{json}");
    // The twistcar's own file takes the paper's torque path: the built-in output, byte for byte.
    assert_eq!(
        stdout(&["expand", "--model", "twistcar", "--input", "torque", "--order", "3", "--format", "json"]),
        stdout(&["expand", "--input", "torque", "--order", "3", "--format", "json"])
    );
}

#[test]
fn coupled_transients_are_expanded_and_converge() {
    // The sleigh with its centre of mass off the knife edge's line: moving forward, its speed and
    // turning rate are coupled at order eps^0 (J not diagonal), which used to be refused.
    let dir = scratch("coupled");
    let path = dir.join("sleigh-offset.toml");
    let text = include_str!("../models/sleigh-oscillator.toml")
        .replace("[\"1 + mp\", \"0\", \"-mp*r*sin(psi)\"", "[\"1 + mp\", \"0\", \"-1/3 - mp*r*sin(psi)\"")
        .replace(
            "[\"-mp*r*sin(psi)\", \"1 + mp*(b + r*cos(psi))\", \"1 + ib",
            "[\"-1/3 - mp*r*sin(psi)\", \"1 + mp*(b + r*cos(psi))\", \"1 + 1/9 + ib",
        );
    assert_eq!(text.matches("-1/3").count(), 2);
    std::fs::write(&path, text).unwrap();
    let model = path.to_str().unwrap();
    let points = "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1/2;ib=1/8,mp=3/8,b=3/4,r=3/8,vx0=1";
    let report = stdout(&["verify", "--model", model, "--at", points, "--orders", "1,2,3", "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&report).unwrap();
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 3 * 2);
    assert!(fits.iter().all(|f| f["agrees"] == true), "{report}");
    let text = stdout(&[
        "expand",
        "--model",
        model,
        "--order",
        "1",
        "--mode",
        "full",
        "--at",
        "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1/2",
    ]);
    // The offset makes the forward speed respond at order eps, with the decaying turning mode.
    assert!(text.contains("vx[1] = ") && text.contains("exp(mu1*t)"), "{text}");
}

#[test]
fn three_transient_rates_are_named_in_every_output() {
    // The sleigh with drag from rest under a torque on its arm: rates -cx/(1 + mp) = -2/5 and the
    // (thetadot, psidot) block's -2 and -192/13 (models/sleigh-drag.toml derives them).
    let at = "ib=1/12,mp=1/4,b=1/2,r=1/4,cx=1/2,cw=5/2,c=1/5,vx0=0";
    let base = ["expand", "--model", "sleigh-drag", "--input", "torque", "--mode", "full", "--order", "2", "--at", at];
    let text = stdout(&base);
    let header = text.lines().find(|l| l.starts_with("# exp(mu*t)")).unwrap();
    let mut named: Vec<&str> = header.split(": ").nth(1).unwrap().split(", ").collect();
    named.sort();
    assert_eq!(named, ["mu1 = -2/5", "mu2 = -2", "mu3 = -192/13"], "{header}");
    // Products of two different transients appear at order eps^2.
    assert!(text.contains("exp((mu2+mu3)*t)") || text.contains("exp((mu1+mu3)*t)"), "{text}");
    let json = common::json(&[&base[..], &["--format", "json"]].concat());
    let exps: Vec<String> = json["series"]["vx"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|term| term["exp_rate"].as_str().map(String::from))
        .collect();
    for rate in ["-2/5", "-2", "-192/13"] {
        assert!(exps.iter().any(|e| e == rate), "{rate} in {exps:?}");
    }
    let latex = stdout(&[&base[..], &["--format", "latex"]].concat());
    assert!(latex.contains("\\mu_3"), "{latex}");
    // The generated module evaluates mu3 and its exponentials.
    let dir = scratch("three-rates");
    stdout(&[
        "codegen",
        "--model",
        "sleigh-drag",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "2",
        "--at",
        at,
        "--lang",
        "python",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let module = std::fs::read_dir(&dir).unwrap().next().unwrap().unwrap().path();
    let code = std::fs::read_to_string(&module).unwrap();
    assert!(code.contains("mu3"), "{code}");
}

#[test]
fn a_partial_point_keeps_the_parameters_it_leaves_out_symbolic() {
    // From rest (vx0 = 0), the only base motion of the damped vehicle, symbolic in its parameters.
    let mean_speed_term = |doc: &serde_json::Value| -> String {
        let terms = doc["series"]["vx"].as_array().unwrap();
        let t = terms.iter().find(|t| t["eps"] == 2 && t["harmonic"] == 0 && t["t"] == 0).expect("a mean speed term");
        assert!(t.get("exp_rate").is_none(), "steady: no transients");
        t["coeff"].as_str().unwrap().to_string()
    };
    let run = |at: &str| {
        serde_json::from_str::<serde_json::Value>(&stdout(&[
            "expand",
            "--model",
            "twistcar-dissipative",
            "--order",
            "3",
            "--at",
            at,
            "--format",
            "json",
        ]))
        .unwrap()
    };
    let symbolic = run("vx0=0");
    assert_eq!(symbolic["at"], serde_json::json!({"vx0": "0"}));
    let c2 = mean_speed_term(&symbolic);
    for name in ["alpha", "beta", "cr", "cf"] {
        assert!(c2.contains(name), "{c2}");
    }
    // Substituting afterwards (simplify --at) gives what expanding at the whole point gives.
    let point = "alpha=3/10,beta=7/10,cr=1/5,cf=1/20";
    let substituted = stdout(&["simplify", &c2, "--at", point]);
    let at_point = mean_speed_term(&run(&format!("{point},vx0=0")));
    assert_eq!(substituted.trim(), at_point);
    // Half a point: the rest stays symbolic.
    let half = mean_speed_term(&run("vx0=0,cr=1/10"));
    assert!(half.contains("cf") && !half.contains("cr"), "{half}");
}

/// `simulate --at` takes the point as every other command does (issue 30); `--param` and `--vx0`
/// stay as its aliases and give the same run.
#[test]
fn simulate_takes_the_point_as_at_with_param_and_vx0_as_aliases() {
    let run = |flags: &[&str]| {
        let mut args =
            vec!["simulate", "--model", "sleigh-oscillator", "--t-end", "2", "--format", "json", "--at-times", "1,2"];
        args.extend(flags);
        stdout(&args)
    };
    let at = run(&["--at", "mp=1/3,vx0=1/2"]);
    assert_eq!(at, run(&["--param", "mp=1/3", "--vx0", "0.5"]));
    assert_ne!(at, run(&["--at", "mp=1/3"]), "vx0 is read from --at");
    assert_eq!(run(&["--at", "vx0=1/2"]), run(&["--vx0", "0.5"]));
    refused(
        &["simulate", "--model", "sleigh-oscillator", "--at", "mp=1/3", "--param", "mp=1/2"],
        "cannot be used with",
    );
    refused(
        &["simulate", "--model", "sleigh-oscillator", "--at", "gamma=1"],
        "--at: unknown name 'gamma' (known here: ib, mp, b, r, vx0)",
    );
    refused(&["simulate", "--model", "twistcar", "--at", "alpha=2"], "--at: alpha = 2 is outside the model's domain");
}

/// `vx0` on the paper's reduction (issue 30): the default twistcar takes the forward speed as
/// every model does, converted once to its v0; with the constraint rows recombined (a matrix of
/// determinant 3) the physical series at the same vx0 are the twistcar's, while v0 would not be.
#[test]
fn vx0_means_the_forward_speed_however_the_rows_are_written() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml")).unwrap();
    let rows = "constraints = [\n  [\"0\", \"-1\", \"beta\", \"0\"],\n  [\"sin(phi)\", \"-cos(phi)\", \"alpha - (1 - beta)*cos(phi)\", \"alpha\"],\n]";
    assert!(text.contains(rows));
    // Row 1 + row 2, and 3 x row 2.
    let recombined = "constraints = [\n  [\"sin(phi)\", \"-1 - cos(phi)\", \"beta + alpha - (1 - beta)*cos(phi)\", \"alpha\"],\n  [\"3*sin(phi)\", \"-3*cos(phi)\", \"3*alpha - 3*(1 - beta)*cos(phi)\", \"3*alpha\"],\n]";
    let dir = scratch("recombined");
    let path = dir.join("recombined.toml");
    std::fs::write(&path, text.replace(rows, recombined)).unwrap();
    let series = |model: Option<&str>, speed: &str| {
        let at = format!("alpha=1/5,beta=1/2,{speed}");
        let mut args = vec!["expand", "--order", "3", "--format", "json", "--at", &at];
        if let Some(m) = model {
            args.extend(["--model", m]);
        }
        let doc: serde_json::Value = serde_json::from_str(&stdout(&args)).unwrap();
        doc["series"].clone()
    };
    let p = path.to_str().unwrap();
    // The default vehicle: vx0 = (1 - alpha) v0 at phi0 = 0.
    assert_eq!(series(None, "vx0=4/5"), series(None, "v0=1"));
    for q in ["vx", "vy", "theta", "phi", "tau"] {
        assert_eq!(series(Some(p), "vx0=4/5")[q], series(None, "vx0=4/5")[q], "{q}");
    }
    assert_ne!(series(Some(p), "v0=1")["theta"], series(None, "v0=1")["theta"], "v0 depends on the rows");
    refused(&["expand", "--at", "alpha=1/5,beta=1/2,v0=1,vx0=1"], "give v0 (the reduced speed) or vx0");
    refused(&["expand", "--at", "alpha=1/5,vx0=1"], "give beta too (or give v0)");
}

#[test]
fn steady_series_say_how_they_left_the_transients_out() {
    // The paper's route: every order from the steady ones below, v[k](0) = 0.
    let doc = common::json(&["expand", "--input", "torque", "--order", "2", "--format", "json"]);
    assert_eq!(
        (&doc["transient_free"], &doc["steady_convention"]),
        (&serde_json::json!(true), &serde_json::json!("neutral_start"))
    );
    // The sleigh moving forward: the settled part of its full series.
    let at = "ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1";
    let doc = common::json(&[
        "expand",
        "--model",
        "sleigh-oscillator",
        "--input",
        "torque",
        "--order",
        "2",
        "--at",
        at,
        "--format",
        "json",
    ]);
    assert_eq!(doc["steady_convention"], "settled");
    // Link inertia (issue 33): no closed form for the transients, steady series all the same,
    // symbolic in its five parameters and v0, and the text says which convention.
    let text = stdout(&["expand", "--model", "twistcar-inertia", "--input", "torque", "--order", "2"]);
    assert!(
        text.contains("# steady: the transient-free solution, each order solved from the steady ones below"),
        "{text}"
    );
    assert!(text.contains("vx[2] = ") && text.contains("jf") && text.contains("v0"), "{}", &text[..400]);
    // Nothing left out (angle input on the twistcar): no field.
    let doc = common::json(&["expand", "--order", "2", "--format", "json"]);
    assert!(doc.get("steady_convention").is_none() && doc.get("transient_free").is_none(), "{doc}");
}
