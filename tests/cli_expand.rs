//! End-to-end: `twistcar reduce`, `expand` and `verify`.

mod common;
use common::{json, ok, twistcar as run};

#[test]
fn reduce_prints_the_derived_table() {
    let doc = json(&["reduce", "--format", "json"]);
    assert_eq!(doc["determinant"], "alpha^2*beta^2");
    assert_eq!(doc["v_squared_after_elimination"], "0");
    for f in ["f_v", "f_u", "f_uv", "f_tau", "g_v", "g_u", "g_uv", "g_tau", "h_u", "F", "G"] {
        assert!(doc["functions"][f].as_str().is_some_and(|s| !s.is_empty()), "{f}");
    }
}

#[test]
fn expand_json_contract() {
    let doc = json(&["expand", "--input", "angle", "--phi0", "0", "--order", "3", "--format", "json"]);
    assert_eq!(doc["input"], "angle");
    assert_eq!(doc["phi0"], "0");
    assert_eq!(doc["order"], 3);
    assert!(doc["at"].is_null());
    for q in ["v", "u", "theta", "vx", "vy", "tau", "phi"] {
        let terms = doc["series"][q].as_array().unwrap_or_else(|| panic!("{q}"));
        for t in terms {
            assert!(t["eps"].as_u64().unwrap() <= 3);
            assert!(["cos", "sin"].contains(&t["trig"].as_str().unwrap()));
            assert!(t["t"].is_u64() && t["harmonic"].is_u64() && t["coeff"].is_string());
            assert!(!(t["trig"] == "sin" && t["harmonic"] == 0), "sin(0 t) must not appear");
        }
    }
    // v(0) = v0 exactly: the ε⁰ term of v is the constant v0, and no other order has one at t = 0 …
    let v = doc["series"]["v"].as_array().unwrap();
    assert!(v.iter().any(|t| t["eps"] == 0 && t["coeff"] == "v0"));
    // … the mean growth of v at ε²: αβ(α + β)/(2(1 − α)³) t, the coefficient of (18).
    assert!(v
        .iter()
        .any(|t| t["eps"] == 2 && t["t"] == 1 && t["coeff"] == "alpha*beta*(alpha + beta)/(2*(1 - alpha)^3)"));
}

#[test]
fn expand_at_a_point_gives_exact_rationals_and_names_vanishing_factors() {
    let doc = json(&["expand", "--order", "2", "--format", "json", "--at", "alpha=1/5,beta=1/2,v0=3"]);
    assert_eq!(doc["at"]["alpha"], "1/5");
    let vx = doc["series"]["vx"].as_array().unwrap();
    // a = ε² αβ(α+β)/(2(1−α)²) = (7/100)/(32/25) = 7/128.
    assert!(vx.iter().any(|t| t["eps"] == 2 && t["t"] == 1 && t["coeff"] == "7/128"), "{vx:?}");
    let out = run(&["expand", "--order", "2", "--at", "alpha=1,beta=1/2,v0=1"]);
    assert_eq!(out.status.code(), Some(2));
    // Refused before any formula is evaluated: alpha = 1 is outside the model's domain.
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("alpha = 1 is outside the model's domain") && err.contains("singular"), "{err}");
    let out = run(&["expand", "--order", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn verify_reports_the_predicted_slopes() {
    let doc = json(&["verify", "--orders", "2,3", "--eps", "0.02,0.05,0.1", "--format", "json"]);
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 3 * 2 * 2);
    for f in fits {
        assert_eq!(f["agrees"], true, "{f}");
        let (fitted, predicted) = (f["fitted"].as_f64().unwrap(), f["predicted"].as_f64().unwrap());
        assert!((fitted - predicted).abs() < 0.1, "{f}");
    }
}

#[test]
fn analyze_derives_the_sign_reversal_and_the_optimal_parameters() {
    let doc = json(&["analyze", "--input", "angle", "--order", "4", "--format", "json"]);
    let configs = doc["configurations"].as_array().unwrap();
    let (tc, rr) = (&configs[0], &configs[1]);
    assert_eq!(tc["phi0"], "0");
    assert_eq!(tc["mean_forward_acceleration"][0]["coeff"], "alpha*beta*(alpha + beta)/(2*(1 - alpha)^2)");
    assert!(tc["sign"]["verdict"].as_str().unwrap().starts_with("a2 > 0"));
    assert_eq!(rr["mean_forward_acceleration"][0]["coeff"], "alpha*beta*(alpha - beta)/(2*(alpha + 1)^2)");
    assert!(rr["sign"]["verdict"].as_str().unwrap().contains("alpha - beta"));
    assert_eq!(rr["optimal_beta"]["method"], "exact (linear)");
    assert_eq!(rr["optimal_beta"]["solutions"][0], "1/2*alpha");
    assert_eq!(rr["optimal_alpha"]["solutions"][0], "beta/(beta + 2)");
    assert_eq!(rr["optimal_beta"]["domain"][0], "inside");
    // For the twistcar a2 grows monotonically: the stationary point lies outside the domain.
    assert_eq!(tc["optimal_beta"]["domain"][0], "outside");
    assert_eq!(tc["theta_secular"][0]["coeff"], "-alpha*beta*(alpha + beta)/(2*(1 - alpha)^3)");
    assert_eq!(tc["theta_secular"][0]["trig"], "cos");
}

#[test]
fn expand_torque_json_contract_steady_and_full() {
    let doc = json(&["expand", "--input", "torque", "--mode", "steady", "--order", "2", "--format", "json"]);
    assert_eq!(doc["input"], "torque");
    assert_eq!(doc["mode"], "steady");
    assert_eq!(doc["linearization"]["stability"], "stable");
    // (30): the mean growth of v at eps^2 is (alpha + beta)(1 - alpha)/(2 alpha beta D1 D2).
    let v = doc["series"]["v"].as_array().unwrap();
    let a_v = v.iter().find(|t| t["eps"] == 2 && t["t"] == 1 && t["harmonic"] == 0).expect("secular term");
    assert!(a_v["coeff"].as_str().unwrap().starts_with("(1 - alpha)*(alpha + beta)/(2*alpha*beta*"), "{a_v}");
    assert!(v.iter().all(|t| t.get("exp_rate").is_none()), "steady terms carry no exp_rate");

    // Full mode at the paper's point: the slowest transient is e^{-4.8 t} (28).
    let doc = json(&[
        "expand",
        "--input",
        "torque",
        "--mode",
        "full",
        "--order",
        "1",
        "--format",
        "json",
        "--at",
        "alpha=1/5,beta=1/2,v0=3",
    ]);
    assert_eq!(doc["mode"], "full");
    assert_eq!(doc["linearization"]["eigenvalues"], serde_json::json!(["-24/5", "-12"]));
    let phi = doc["series"]["phi"].as_array().unwrap();
    assert!(phi.iter().all(|t| t["exp_rate"].is_string()));
    assert!(phi.iter().any(|t| t["exp_rate"] == "-24/5"));
    assert!(phi.iter().any(|t| t["exp_rate"] == "0"));
}

#[test]
fn expand_torque_reports_the_roller_racer_instability_and_bad_flags() {
    let out = run(&["expand", "--input", "torque", "--phi0", "pi", "--order", "1"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("unstable") && text.contains("warning"), "{text}");
    let out = run(&["expand", "--input", "angle", "--mode", "full"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["expand", "--input", "torque", "--order", "13"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn average_derives_the_slow_dynamics_and_long_time_laws() {
    let doc = json(&["average", "--format", "json", "--at", "alpha=1/5,beta=1/2", "--times", "0,100"]);
    assert_eq!(doc["growth_exponent"], "1/5");
    assert_eq!(doc["phi_amplitude"]["t_exponent"], "-2/5");
    assert_eq!(doc["theta_amplitude"]["t_exponent"], "-1/5");
    assert_eq!(doc["t2_consistent"], true);
    let rows = doc["vbar_table"]["rows"].as_array().unwrap();
    assert_eq!(rows[0]["vbar"], 3.0);
    assert!(rows[1]["vbar"].as_f64().unwrap() > 3.0);
    let out = run(&["average", "--vbar0", "-1"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn verify_torque_checks_the_full_series_against_the_integration() {
    let doc = json(&["verify", "--input", "torque", "--orders", "1", "--eps", "0.005,0.01", "--format", "json"]);
    assert_eq!(doc["input"], "torque");
    assert_eq!(doc["mode"], "full");
    let fits = doc["fits"].as_array().unwrap();
    assert!(!fits.is_empty());
    for f in fits {
        assert_eq!(f["agrees"], true, "{f}");
        assert!(f["fitted"].is_number(), "{f}");
    }
    // Long runs: the steady phi after the transient (error eps^3, derived), (31), and the decay
    // exponents -2/5, -1/5.
    let long = doc["long_time"].as_array().unwrap();
    assert_eq!(long.len(), 4, "{long:?}");
    let predicted: Vec<f64> = long.iter().map(|c| c["predicted"].as_f64().unwrap()).collect();
    assert_eq!(predicted, [3.0, 0.0, -0.4, -0.2]);
    for c in long {
        assert_eq!(c["agrees"], true, "{c}");
    }
    let out = run(&["verify", "--input", "torque", "--orders", "9"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn verify_torque_about_the_unstable_phi0_cuts_the_window_and_says_why() {
    let doc = json(&[
        "verify",
        "--input",
        "torque",
        "--phi0",
        "pi",
        "--orders",
        "1",
        "--eps",
        "0.005,0.01",
        "--format",
        "json",
    ]);
    // The largest eigenvalue of (28) at alpha = 1/5, beta = 1/2, v0 = 1 about phi0 = pi is 12/5.
    let t_end = doc["t_end"].as_f64().unwrap();
    assert!((t_end - 1.0).abs() < 1e-12, "T = 2.4 / mu = 1: {t_end}");
    let notes = doc["notes"].as_array().unwrap();
    assert!(notes.iter().any(|n| n.as_str().unwrap().contains("unstable")), "{notes:?}");
    for f in doc["fits"].as_array().unwrap() {
        assert_eq!(f["agrees"], true, "{f}");
    }
}

#[test]
fn verify_torque_steady_starts_on_the_steady_solution_and_converges_at_the_predicted_rates() {
    let doc = json(&[
        "verify",
        "--input",
        "torque",
        "--mode",
        "steady",
        "--orders",
        "1,3",
        "--eps",
        "0.005,0.01",
        "--format",
        "json",
    ]);
    assert_eq!(doc["mode"], "steady");
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 2 * 2, "two points, two orders, vx and theta");
    for f in fits {
        assert_eq!(f["agrees"], true, "{f}");
        assert!(f["fitted"].is_number(), "{f}");
    }
    let notes = doc["notes"].as_array().unwrap();
    assert!(notes.iter().any(|n| n.as_str().unwrap().contains("starts on the steady solution")), "{notes:?}");
    let out = run(&["verify", "--mode", "steady"]);
    assert_eq!(out.status.code(), Some(2), "--mode without --input torque is a usage error");
    let out = run(&["verify", "--input", "torque", "--mode", "steady", "--orders", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

/// The default vehicle is the shipped `models/twistcar.toml` (issue 30): `expand` without
/// `--model` and with `--model twistcar` give the same bytes, at a point (where the parameters
/// are substituted before expanding: issue 32's at-a-point path), symbolically, at a partial point.
#[test]
fn the_default_vehicle_is_the_shipped_twistcar_file() {
    for args in [
        vec!["expand", "--order", "6", "--at", "alpha=3/11,beta=5/13,v0=7/4", "--format", "json"],
        vec!["expand", "--phi0", "pi", "--order", "4", "--format", "latex"],
        vec!["expand", "--input", "torque", "--order", "3", "--at", "alpha=1/5,beta=1/2,v0=3"],
        vec!["expand", "--order", "3", "--at", "alpha=1/5,beta=1/2"],
    ] {
        let default = ok(&args);
        let mut with_model = args.clone();
        with_model.extend(["--model", "twistcar"]);
        assert_eq!(default, ok(&with_model), "{args:?}");
    }
    // A partial point leaves the rest symbolic: v0 here.
    let partial = ok(&["expand", "--order", "3", "--at", "alpha=1/5,beta=1/2"]);
    assert!(partial.contains("v[0] = v0") && !partial.contains("alpha"), "{partial}");
}
