//! End to end: gaits (`--gait "phi = sin(t) + 1/3*sin(3*t)"`) on expand, simulate and verify.

mod common;
use common::{
    fraction, json, ok, period_mean_acceleration, refused, series_value, simulated_mean_acceleration_of, twistcar,
};

#[test]
fn gait_series_converge_to_the_simulation_under_the_same_input() {
    for (model, gait, phi0) in [
        ("twistcar", "phi = sin(t) + 1/3*sin(3*t)", "0"),
        ("twistcar", "phi = cos(2*t)/2 - 0.25*sin(t)", "pi"),
        ("sleigh-oscillator", "psi = sin(t) + 1/2*cos(2*t)", "0"),
    ] {
        let report = json(&[
            "verify", "--model", model, "--gait", gait, "--phi0", phi0, "--orders", "1,2,3", "--format", "json",
        ]);
        let fits = report["fits"].as_array().unwrap();
        let points: std::collections::BTreeSet<&str> = fits.iter().map(|f| f["point"].as_str().unwrap()).collect();
        assert_eq!(points.len(), 2, "{model}: two parameter points");
        assert_eq!(fits.len(), 2 * 3 * 2, "{model}: every point, order and quantity fitted");
        for f in fits {
            let (predicted, fitted) = (f["predicted"].as_f64().unwrap(), f["fitted"].as_f64().unwrap());
            assert!(f["agrees"].as_bool().unwrap() && (fitted - predicted).abs() < 0.3, "{model} {gait}: {f}");
        }
        let notes = report["notes"].to_string();
        assert!(notes.contains("gait:"), "{notes}");
    }
}

#[test]
fn expand_records_the_gait_and_the_sine_output_is_unchanged() {
    let doc = json(&[
        "expand",
        "--gait",
        "phi = sin(t) + 1/3*sin(3*t)",
        "--order",
        "2",
        "--format",
        "json",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
    ]);
    assert_eq!(doc["gait"]["phi"], "sin(t) + 1/3*sin(3*t)");
    let phi = doc["series"]["phi"].as_array().unwrap();
    assert_eq!(phi.len(), 2, "{phi:?}");
    assert!(phi.iter().any(|t| t["harmonic"] == 3 && t["coeff"] == "1/3"));
    // Without --gait the document has no "gait" key: today's contract.
    let plain = json(&["expand", "--order", "2", "--format", "json"]);
    assert!(plain.get("gait").is_none());
}

#[test]
fn simulate_takes_the_gait_as_the_same_input_as_its_harmonics() {
    let common = ["simulate", "--t-end", "6", "--dt", "1", "--format", "csv", "--amplitude", "0.2"];
    let with_gait: Vec<&str> = common.iter().copied().chain(["--gait", "phi = sin(t) + 1/2*sin(3*t)"]).collect();
    let with_harmonics: Vec<&str> = common.iter().copied().chain(["--harmonics", "0.1:3:0"]).collect();
    assert_eq!(ok(&with_gait), ok(&with_harmonics));
}

#[test]
fn bad_gaits_are_one_line_errors() {
    for (args, why) in [
        (vec!["expand", "--gait", "phi = sin(x)"], "sin(K*t) with an integer K"),
        (vec!["expand", "--gait", "sin(t)"], "expected SHAPE ="),
        (vec!["expand", "--gait", "psi = sin(t)"], "not a shape of this model"),
        (vec!["expand", "--gait", "phi = sin(t)", "--input", "torque"], "applies to --input angle"),
        (vec!["simulate", "--gait", "phi = sin(2000*t)"], "above 1000"),
        (vec!["verify", "--gait", "phi = 0*sin(t)"], "identically zero"),
        (vec!["simulate", "--gait", "phi = sin(t)", "--waveform", "triangle"], "cannot be used with"),
    ] {
        let out = twistcar(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(why), "{args:?}: {err}");
        assert!(err.trim().lines().count() <= 3, "{args:?}: {err}");
    }
}

/// The mean forward acceleration of a simulated run: the change of v_x's period mean between the
/// first and the last period, over the time between them.
fn simulated_mean_acceleration(gait: &str, eps: f64, periods: usize) -> f64 {
    simulated_mean_acceleration_of(&["--model", "twistcar", "--vx0", "0", "--gait", gait], eps, periods)
}

#[test]
fn the_best_gait_claim_holds_in_simulation() {
    // The twistcar's eps^2 mean acceleration is the same for every gait of equal effort
    // <(ds/dt)^2> (the command says the maximum is attained by a whole family, the sine among
    // them): a two-harmonic gait of effort 0.6^2 + 4*0.4^2 = 1 accelerates as the sine does, to
    // within the eps^4 correction, and as the predicted eps^2 * 7/128 at the defaults.
    let doc = json(&["gait", "--format", "json", "--harmonics", "2"]);
    assert_eq!(doc["gait"]["phi"], "1.000000*sin(t)");
    assert_eq!(doc["gain"].as_f64().unwrap(), 1.0);
    assert_eq!(doc["maximizers"], 4);
    assert_eq!(doc["start_phase_dependent"], false);
    let predicted = doc["mean_acceleration_eps2"].as_f64().unwrap();
    assert!((predicted - 7.0 / 128.0).abs() < 1e-15, "{predicted}");
    let eps = 0.1;
    let sine = simulated_mean_acceleration("phi = sin(t)", eps, 8);
    let mixed = simulated_mean_acceleration("phi = 0.6*sin(t) + 0.4*sin(2*t)", eps, 8);
    let single = simulated_mean_acceleration("phi = sin(2*t)", eps, 8);
    eprintln!(
        "mean acceleration / eps^2: sine {}, mixed {}, sin 2t {}, predicted {predicted} (sin 2t: 4x)",
        sine / eps / eps,
        mixed / eps / eps,
        single / eps / eps
    );
    for (what, measured, want) in
        [("sine", sine, predicted), ("mixed", mixed, predicted), ("sin 2t", single, 4.0 * predicted)]
    {
        let relative = (measured / (eps * eps) - want) / want;
        assert!(
            relative.abs() < 0.01,
            "{what}: measured {measured}, predicted {}, relative {relative}",
            want * eps * eps
        );
    }
    // The gait's text is the --gait syntax: simulate reads it back.
    ok(&["simulate", "--gait", &format!("phi = {}", doc["gait"]["phi"].as_str().unwrap()), "--t-end", "1"]);
}

#[test]
fn the_truncated_triangle_wave_predicts_the_exact_waves_mean_acceleration() {
    // The twistcar's eps^2 mean acceleration is (7/128) sum n^2 (a_n^2 + b_n^2) eps^2 at the
    // defaults; the triangle wave of peak A is eps * sum_k odd (-1)^((k-1)/2) sin(kt)/k^2 with
    // eps = 8A/pi^2, so the whole wave gives (7/128)(pi^2/8) eps^2 = (7/128)(8/pi^2) A^2, and
    // triangle(K) keeps the fraction the command reports. The exact triangle-wave simulation judges.
    let doc = json(&[
        "expand",
        "--gait",
        "phi = triangle(7)",
        "--order",
        "2",
        "--format",
        "json",
        "--at",
        "alpha=1/5,beta=1/2,vx0=0",
    ]);
    let truncation = &doc["truncation"][0];
    assert_eq!(truncation["triangle"], 7);
    let kept = truncation["rate_power_kept"].as_f64().unwrap();
    let pi2 = std::f64::consts::PI.powi(2);
    assert!((kept - (1.0 + 1.0 / 9.0 + 1.0 / 25.0 + 1.0 / 49.0) / (pi2 / 8.0)).abs() < 1e-15);
    // The engine's eps^2 t-coefficient against the area rule (7/128) sum over odd k <= 7 of 1/k^2.
    let secular = doc["series"]["vx"].as_array().unwrap().iter().find(|t| t["t"] == 1).unwrap()["coeff"].clone();
    let secular = fraction(secular.as_str().unwrap());
    let area_rule = 7.0 / 128.0 * (1.0 + 1.0 / 9.0 + 1.0 / 25.0 + 1.0 / 49.0);
    assert!((secular - area_rule).abs() < 1e-15, "{secular} vs {area_rule}");
    // The dedicated simulator integrates the exact wave (its corners as velocity jumps); ratios
    // of mean accelerations are free of its dimensional scale.
    let peak = 0.1;
    let eps = 8.0 * peak / pi2;
    let exact = simulated_mean_acceleration_of(&["--waveform", "triangle"], peak, 8);
    let truncated = simulated_mean_acceleration_of(&["--gait", "phi = triangle(7)"], eps, 8);
    let sine = simulated_mean_acceleration_of(&[], eps, 8);
    eprintln!(
        "triangle of peak {peak}: exact/sine {} (eps^2: pi^2/8 = {}), triangle(7)/exact {} (reported kept {kept})",
        exact / sine,
        pi2 / 8.0,
        truncated / exact
    );
    // The whole wave is the sine's first harmonic plus harmonics 3, 5, ... of weights 1/k^2:
    // at eps^2 its mean acceleration is the sine's times sum 1/k^2 = pi^2/8.
    assert!((exact / sine - pi2 / 8.0).abs() < 0.02 * pi2 / 8.0, "exact/sine {}", exact / sine);
    // The truncation's effect is what the report says: triangle(7) keeps `kept` of it.
    assert!((truncated / exact - kept).abs() < 0.01, "ratio {} vs kept {kept}", truncated / exact);
}

#[test]
fn the_snakeboard_is_driven_by_both_shapes_in_phase_as_its_eps2_form_predicts() {
    // Two shapes, one gait each: the series converge to the simulation under the same inputs.
    let report = json(&[
        "verify",
        "--model",
        "snakeboard",
        "--gait",
        "psi = sin(t)",
        "--gait",
        "phi = sin(t)",
        "--orders",
        "1,2,3",
        "--format",
        "json",
    ]);
    let fits = report["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 3 * 2);
    assert!(fits.iter().all(|f| f["agrees"] == true), "{report}");
    // psi = eps sin t, phi = eps sin(t + delta): the form says the mean forward acceleration is
    // (jr/2) cos(delta) eps^2 (jr = 1/10 at the defaults). The simulation at eps = 0.05 over ten
    // periods, read at whole periods (where the eps^2 oscillation -jr/4 sin 2t vanishes):
    let eps = 0.05;
    let predicted = 0.1 / 2.0 * eps * eps;
    let t_end = 20.0 * std::f64::consts::PI;
    let t_text = t_end.to_string();
    let measured = |phi: &str| -> f64 {
        let csv = ok(&[
            "simulate",
            "--model",
            "snakeboard",
            "--gait",
            "psi = sin(t)",
            "--gait",
            phi,
            "--amplitude",
            "0.05",
            "--t-end",
            &t_text,
            "--dt",
            &t_text,
            "--rtol",
            "1e-11",
            "--atol",
            "1e-12",
            "--format",
            "csv",
        ]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let last: Vec<f64> = lines.last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
        last[header.iter().position(|h| *h == "vx").unwrap()] / t_end
    };
    let (in_phase, quarter, opposite) = (measured("phi = sin(t)"), measured("phi = cos(t)"), measured("phi = -sin(t)"));
    assert!((in_phase / predicted - 1.0).abs() < 0.02, "in phase: {in_phase} vs {predicted}");
    assert!(quarter.abs() < 0.02 * predicted, "a quarter period apart: {quarter}");
    assert!((opposite / predicted + 1.0).abs() < 0.02, "opposite: {opposite} vs {}", -predicted);
    // The best gait for the effort: both shapes, in phase (any common waveform ties, by
    // Cauchy-Schwarz on <psi' phi'>), so its gain over the reference is 1.
    let best = json(&["gait", "--model", "snakeboard", "--harmonics", "2", "--format", "json"]);
    assert_eq!(
        (best["gait"]["psi"].as_str(), best["gait"]["phi"].as_str()),
        (Some("1.000000*sin(t)"), Some("1.000000*sin(t)"))
    );
    assert!((best["mean_acceleration_eps2"].as_f64().unwrap() - 0.05).abs() < 1e-12, "{best}");
    assert_eq!(best["gain"].as_f64(), Some(1.0));
    // `reduce` shows the reduction with both shapes moving, in the model's own names.
    let reduced = json(&["reduce", "--model", "snakeboard", "--format", "json"]);
    assert_eq!(reduced["variables"]["cos_psi"], "cos(psi)");
    assert_eq!(reduced["variables"]["cos_phi"], "cos(phi)");
    assert_eq!(reduced["body"]["thetadot"], "p_x*sin_phi/cos_phi", "theta' = vx tan(phi)");
    // The expansion records both gaits.
    let doc = json(&[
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
    assert_eq!((doc["gait"]["psi"].as_str(), doc["gait"]["phi"].as_str()), (Some("sin(t)"), Some("cos(t)")));
    assert!(doc["series"]["phi"].is_array() && doc["series"]["psi"].is_array());
}

#[test]
fn a_truncated_square_wave_torque_is_its_harmonics_with_the_truncation_reported() {
    let expand = |torque: &str| {
        json(&[
            "expand",
            "--model",
            "twistcar-dissipative",
            "--input",
            "torque",
            "--torque",
            torque,
            "--order",
            "2",
            "--at",
            "alpha=1/5,beta=1/2,cr=1/10,cf=1/10,vx0=0",
            "--format",
            "json",
        ])
    };
    let square = expand("phi = square(5)");
    let written = expand("phi = sin(t) + 1/3*sin(3*t) + 1/5*sin(5*t)");
    assert_eq!(square["series"], written["series"]);
    assert_eq!(square["torque"]["phi"], "sin(t) + 1/3*sin(3*t) + 1/5*sin(5*t)");
    let t = &square["truncation"][0];
    assert_eq!(t["square"], 5);
    // 1 + 1/9 + 1/25 of pi^2/8, and half the rest.
    let kept_sum = 1.0 + 1.0 / 9.0 + 1.0 / 25.0;
    let whole = std::f64::consts::PI.powi(2) / 8.0;
    assert!((t["power_kept"].as_f64().unwrap() - kept_sum / whole).abs() < 1e-12, "{t}");
    assert!((t["mean_square_deviation"].as_f64().unwrap() - 0.5 * (whole - kept_sum)).abs() < 1e-12, "{t}");
    assert!(written.get("truncation").is_none());
}

/// The built-in twistcar's simulated (t, vx, phi) under torque input flags, on a grid of dt = 0.05.
fn torque_run(input: &[&str], amplitude: f64, rtol: &str) -> Vec<(f64, f64, f64)> {
    let amplitude = amplitude.to_string();
    let mut args = vec!["simulate", "--input", "torque", "--amplitude", &amplitude, "--t-end", "6", "--dt", "0.05"];
    args.extend(["--rtol", rtol, "--atol", "1e-13", "--format", "csv"]);
    args.extend(input);
    let csv = ok(&args);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, vx, phi) = (col("t"), col("vx"), col("phi"));
    lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[t], f[vx], f[phi])
        })
        .collect()
}

fn largest_difference(a: &[(f64, f64, f64)], b: &[(f64, f64, f64)]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(p, q)| (p.1 - q.1).abs().max((p.2 - q.2).abs())).fold(0.0, f64::max)
}

#[test]
fn the_exact_square_wave_torque_is_the_limit_of_its_truncations() {
    // A square torque of height A is (4A/pi) sum over odd k of sin(kt)/k: square(K) at eps = 4A/pi.
    let height = 0.05;
    let eps = 4.0 * height / std::f64::consts::PI;
    let exact = torque_run(&["--waveform", "square"], height, "1e-11");
    // The judge is converged: integrated piece by piece between the jumps, a tighter tolerance
    // changes nothing visible.
    let tighter = torque_run(&["--waveform", "square"], height, "1e-13");
    assert!(largest_difference(&exact, &tighter) < 1e-8);
    let motion = exact.iter().map(|p| p.1.abs().max(p.2.abs())).fold(0.0, f64::max);
    let gaps: Vec<f64> = [1, 3, 7, 15]
        .iter()
        .map(|k| {
            let torque = format!("phi = square({k})");
            largest_difference(&exact, &torque_run(&["--torque", &torque], eps, "1e-11"))
        })
        .collect();
    eprintln!("square wave of height {height}: motion {motion:.3e}, truncation gaps K = 1, 3, 7, 15: {gaps:?}");
    // The motion integrates the torque, so the truncations converge to the exact wave's motion.
    assert!(gaps.windows(2).all(|w| w[1] < 0.7 * w[0]), "{gaps:?}");
    assert!(gaps[3] < 0.02 * motion, "{gaps:?} against {motion}");
}

#[test]
fn the_prototypes_53_degree_triangle_gait_at_its_own_amplitude() {
    // The paper's prototype steered by a triangle wave of peak 0.925 rad (±53°), far from small:
    // eps = 8A/pi^2 = 0.75. The exact wave (corners integrated as corners) against the series of
    // triangle(15) at orders 2 and 6, through the same period-mean estimate of the acceleration
    // from rest over 8 periods, about phi0 = 0 (the twistcar) and pi (the roller racer).
    let peak = 0.925;
    let eps = 8.0 * peak / std::f64::consts::PI.powi(2);
    let periods = 8;
    let times: Vec<f64> = (0..=common::SAMPLES_PER_PERIOD * periods)
        .map(|k| k as f64 * 2.0 * std::f64::consts::PI / common::SAMPLES_PER_PERIOD as f64)
        .collect();
    for (phi0, offset, forward) in [("0", "0", true), ("pi", "3.141592653589793", false)] {
        let exact = simulated_mean_acceleration_of(&["--waveform", "triangle", "--offset", offset], peak, periods);
        let series_at = |order: &str| {
            let doc = json(&[
                "expand",
                "--gait",
                "phi = triangle(15)",
                "--phi0",
                phi0,
                "--order",
                order,
                "--at",
                "alpha=1/5,beta=1/2,vx0=0",
                "--format",
                "json",
            ]);
            let vx: Vec<f64> = times.iter().map(|&t| series_value(&doc, "vx", eps, t)).collect();
            period_mean_acceleration(&vx, periods)
        };
        let (second, sixth) = (series_at("2"), series_at("6"));
        eprintln!(
            "phi0 = {phi0}: exact triangle {exact:.5e}; triangle(15) series order 2 {second:.5e}, order 6 {sixth:.5e}"
        );
        // The direction of the experiments (forward about 0; backward about pi at these parameters).
        assert_eq!(exact > 0.0, forward, "{exact}");
        assert_eq!(second > 0.0, forward);
        // At this amplitude eps^2 alone is 25-35% short; the higher orders close most of the gap.
        let (gap2, gap6) = ((second - exact).abs() / exact.abs(), (sixth - exact).abs() / exact.abs());
        assert!(gap2 > 0.2 && gap6 < 0.08 && gap6 < gap2 / 4.0, "gaps: order 2 {gap2}, order 6 {gap6}");
    }
}

#[test]
fn the_eps4_form_closes_the_gap_to_the_simulation() {
    let doc = json(&["gait", "--harmonics", "2", "--eps4", "--format", "json"]);
    let quartic = &doc["form_eps4"];
    assert_eq!(quartic["measure"], "mean_acceleration");
    // The sine's eps^4 coefficient is the paper reduction's a4 (analyze), a different derivation.
    let sine_term =
        quartic["terms"].as_array().unwrap().iter().find(|t| t["exponents"] == serde_json::json!([4, 0, 0, 0]));
    let analyzed = json(&["analyze", "--format", "json"]);
    let a4 = analyzed["configurations"][0]["mean_forward_acceleration"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["eps"] == 4)
        .unwrap()["coeff"]
        .as_str()
        .unwrap()
        .to_string();
    let a4_at_defaults = ok(&["simplify", &a4, "--at", "alpha=1/5,beta=1/2"]);
    assert_eq!(sine_term.unwrap()["coeff"].as_str().unwrap(), a4_at_defaults.trim());
    // phi = sin t + 1/2 sin 2t: the simulated mean acceleration against a2 eps^2 and a2 eps^2 + a4 eps^4.
    the_eps4_form_closes_the_gap(
        &doc,
        &[1.0, 0.0, 0.5, 0.0],
        &["--model", "twistcar", "--gait", "phi = sin(t) + 1/2*sin(2*t)"],
        20.0,
    );
    refused(&["gait", "--eps4", "--harmonics", "5"], "--harmonics 1 to 4");
    refused(&["gait", "--eps4", "--model", "snakeboard", "--harmonics", "3"], "--harmonics 1 to 2");
}

/// The gait `x` over the `gait --eps4` report's basis (given to `simulate` as `input`) from rest:
/// its simulated mean acceleration against a2 eps^2 and a2 eps^2 + a4 eps^4, the forms' values;
/// what the eps^4 form leaves must be `closer` times smaller at each eps and scale like eps^6.
fn the_eps4_form_closes_the_gap(doc: &serde_json::Value, x: &[f64], input: &[&str], closer: f64) {
    let d = x.len();
    let q: Vec<Vec<f64>> = doc["form"]["forward"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|c| fraction(c.as_str().unwrap())).collect())
        .collect();
    assert_eq!(q.len(), d);
    let a2: f64 = (0..d).map(|i| (0..d).map(|j| x[i] * q[i][j] * x[j]).sum::<f64>()).sum();
    let a4: f64 = doc["form_eps4"]["terms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            let e: Vec<i32> = t["exponents"].as_array().unwrap().iter().map(|k| k.as_i64().unwrap() as i32).collect();
            fraction(t["coeff"].as_str().unwrap()) * e.iter().zip(x).map(|(&k, v)| v.powi(k)).product::<f64>()
        })
        .sum();
    let mut gaps = Vec::new();
    for eps in [0.2, 0.4] {
        let mut args = vec!["--vx0", "0"];
        args.extend(input);
        let measured = simulated_mean_acceleration_of(&args, eps, 8);
        let (gap2, gap4) = ((measured - a2 * eps * eps).abs(), (measured - a2 * eps * eps - a4 * eps.powi(4)).abs());
        eprintln!("eps {eps}: measured {measured:.6e}; eps^2 law off by {gap2:.3e}, with the eps^4 form by {gap4:.3e}");
        assert!(gap4 < gap2 / closer, "eps {eps}: {gap4} vs {gap2}");
        gaps.push(gap4);
    }
    let slope = (gaps[1] / gaps[0]).log2();
    assert!((5.0..7.0).contains(&slope), "what is left scales like eps^6: slope {slope}");
}

#[test]
fn the_eps4_form_of_two_shapes_closes_the_gap_to_the_simulation() {
    // The snakeboard's rotor and wheels together, one harmonic each: the basis psi: sin t, cos t,
    // phi: sin t, cos t; psi = sin t, phi = 1/2 sin t + cos t (neither in phase nor a quarter off).
    let doc = json(&["gait", "--model", "snakeboard", "--harmonics", "1", "--eps4", "--format", "json"]);
    assert_eq!(doc["form_eps4"]["terms"].as_array().unwrap().len(), 35, "every quartic monomial in 4 coefficients");
    the_eps4_form_closes_the_gap(
        &doc,
        &[1.0, 0.0, 0.5, 1.0],
        &["--model", "snakeboard", "--gait", "psi = sin(t)", "--gait", "phi = 1/2*sin(t) + cos(t)"],
        // Its eps^4 part is small beside the eps^6 one (the gap 15x smaller at eps = 0.2, 4.4x at
        // 0.4): the slope is the evidence.
        4.0,
    );
}

#[test]
fn the_eps4_tie_break_beats_the_sine_at_equal_effort_in_simulation() {
    // Every gait of H harmonics of the twistcar's effort 1 accelerates alike at eps^2; the eps^4 form
    // picks one, and the simulation must see it gain over the sine by the predicted eps^4 amount.
    let sine = |eps: f64| {
        simulated_mean_acceleration_of(&["--model", "twistcar", "--vx0", "0", "--gait", "phi = sin(t)"], eps, 8)
    };
    let sines = [(0.2, sine(0.2)), (0.3, sine(0.3))];
    for harmonics in ["2", "3", "4"] {
        let doc = json(&["gait", "--harmonics", harmonics, "--eps4", "--format", "json"]);
        let quartic = &doc["form_eps4"];
        let tie = &quartic["tie_break"];
        let gait = format!("phi = {}", tie["gait"]["phi"].as_str().unwrap());
        let predicted = tie["value"].as_f64().unwrap() - quartic["sine"].as_f64().unwrap();
        assert!(predicted > 1e-3, "a real tie-break: {predicted}");
        for (eps, sine) in sines {
            let chosen =
                simulated_mean_acceleration_of(&["--model", "twistcar", "--vx0", "0", "--gait", &gait], eps, 8);
            let (measured, want) = (chosen - sine, predicted * eps.powi(4));
            eprintln!("H = {harmonics}, eps {eps}: {gait} gains {measured:.4e} over the sine, predicted {want:.4e}");
            assert!(
                measured > 0.0 && (measured / want - 1.0).abs() < 0.15,
                "H {harmonics} eps {eps}: {measured} vs {want}"
            );
        }
    }
    // The figure of it beside the sine.
    let svg = std::env::temp_dir().join(format!("twistcar-best-gait-{}.svg", std::process::id()));
    ok(&["gait", "--harmonics", "2", "--eps4", "--svg", svg.to_str().unwrap()]);
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.contains("best gait (ε⁴ tie-break)") && drawn.contains("ε sin t"), "legend names both curves");
    std::fs::remove_file(&svg).unwrap();
}

/// The simulated mean forward acceleration under the torque waveform `torque` at amplitude eps
/// from vx0 = 1: between the periods `skip` and `skip + 1` (the ones before hold the shape's
/// transient, which decays like e^(-8t/5) at the defaults: by e^(-10) a period).
fn torque_mean_acceleration_after(torque: &str, eps: f64, skip: usize) -> f64 {
    let n = common::SAMPLES_PER_PERIOD;
    let dt = 2.0 * std::f64::consts::PI / n as f64;
    let csv = common::simulated_csv(
        &["--model", "twistcar", "--vx0", "1", "--input", "torque", "--torque", torque],
        eps,
        dt * ((skip + 2) * n) as f64,
        dt,
    );
    period_mean_acceleration(&common::csv_column(&csv, "vx")[skip * n..], 2)
}

/// [`torque_mean_acceleration_after`] one period.
fn torque_mean_acceleration(torque: &str, eps: f64) -> f64 {
    torque_mean_acceleration_after(torque, eps, 1)
}

#[test]
fn the_best_torque_waveform_at_equal_mean_squared_torque_beats_the_sine_by_the_predicted_gain() {
    let doc = json(&[
        "gait",
        "--input",
        "torque",
        "--harmonics",
        "3",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
        "--format",
        "json",
    ]);
    assert_eq!(doc["input"], "torque");
    assert!(doc["effort"].as_str().unwrap().starts_with("mean squared torque"));
    let gait = doc["gait"]["phi"].as_str().unwrap().to_string();
    let (best, sine, gain) = (
        doc["mean_acceleration_eps2"].as_f64().unwrap(),
        doc["sine_mean_acceleration_eps2"].as_f64().unwrap(),
        doc["gain"].as_f64().unwrap(),
    );
    assert!((best / sine - gain).abs() < 1e-12 && gain > 1.0, "{doc}");
    // At equal effort: the reported waveform has the sine's mean squared torque.
    let eps = 0.005;
    let measured_sine = torque_mean_acceleration("phi = sin(t)", eps) / (eps * eps);
    let measured_best = torque_mean_acceleration(&format!("phi = {gait}"), eps) / (eps * eps);
    eprintln!("{gait}: measured {measured_best} (predicted {best}), sine {measured_sine} (predicted {sine})");
    assert!((measured_sine / sine - 1.0).abs() < 0.005, "sine: measured {measured_sine}, predicted {sine}");
    assert!((measured_best / best - 1.0).abs() < 0.005, "best: measured {measured_best}, predicted {best}");
    let ratio = measured_best / measured_sine;
    assert!((ratio / gain - 1.0).abs() < 0.005, "measured gain {ratio}, predicted {gain}");
    // A higher harmonic is not always better: the gain of harmonic n peaks (at 3 here), so the
    // optimum is a real waveform, not the highest harmonic allowed.
    let six = json(&[
        "gait",
        "--input",
        "torque",
        "--harmonics",
        "6",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
        "--format",
        "json",
    ]);
    assert_eq!(six["gait"]["phi"], doc["gait"]["phi"], "{six}");
}

#[test]
fn a_torque_from_rest_has_no_mean_motion_to_optimize_and_says_why() {
    refused(&["gait", "--input", "torque"], "is not periodic");
    refused(
        &["gait", "--model", "snakeboard", "--input", "torque", "--at", "vx0=1/2"],
        "is not periodic (psi grows like t",
    );
    refused(&["gait", "--model", "snakeboard", "--input", "torque", "--eps4"], "derived for one-shape models");
    refused(&["gait", "--input", "torque", "--eps4", "--harmonics", "4", "--at", "vx0=1"], "--harmonics 1 to 3");
}

#[test]
fn the_eps4_form_of_torque_waveforms_is_the_expansions_and_the_simulations_next_correction() {
    // The twistcar moving at vx0 = 1 under tau = eps g(t).
    let at = "alpha=1/5,beta=1/2,vx0=1";
    let doc = json(&["gait", "--input", "torque", "--harmonics", "1", "--eps4", "--at", at, "--format", "json"]);
    assert_eq!(doc["form_eps4"]["measure"], "mean_acceleration");
    // The form (interpolated from 5 expansions) at the sine is the t-coefficient of v_x at eps^4
    // of the sine's own expansion, exactly.
    let series = json(&[
        "expand",
        "--input",
        "torque",
        "--torque",
        "phi = sin(t)",
        "--order",
        "4",
        "--at",
        at,
        "--format",
        "json",
    ]);
    let secular: Vec<&serde_json::Value> = series["series"]["vx"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|term| term["eps"] == 4 && term["t"] == 1 && term["harmonic"] == 0)
        .collect();
    let sine_term =
        doc["form_eps4"]["terms"].as_array().unwrap().iter().find(|q| q["exponents"] == serde_json::json!([4, 0]));
    assert_eq!(secular.len(), 1);
    assert_eq!(secular[0]["coeff"], sine_term.unwrap()["coeff"], "m4(sine) = q_(4,0)");
    // Against the simulation: the speed gained over two periods after four (the transient,
    // e^(-8t/5), gone), less what the series through eps^2 and through eps^4 predict for the same
    // estimate. Through eps^2 the rest is the eps^4 motion (slope 4); through eps^4 it is eps^6.
    let n = common::SAMPLES_PER_PERIOD;
    let dt = 2.0 * std::f64::consts::PI / n as f64;
    let times: Vec<f64> = (4 * n..=6 * n).map(|k| k as f64 * dt).collect();
    let (mut rest2, mut rest4) = (Vec::new(), Vec::new());
    for eps in [0.004, 0.002] {
        let measured = torque_mean_acceleration_after("phi = sin(t)", eps, 4);
        let predicted = |order: i64| {
            let vx: Vec<f64> =
                times.iter().map(|&t| common::series_value_through(&series, "vx", eps, t, order)).collect();
            period_mean_acceleration(&vx, 2)
        };
        let (r2, r4) = (measured - predicted(2), measured - predicted(4));
        eprintln!("torque eps^4: eps {eps}: measured {measured:.6e}, less the series through eps^2 {r2:.3e}, through eps^4 {r4:.3e}");
        rest2.push(r2.abs());
        rest4.push(r4.abs());
    }
    let (slope2, slope4) = ((rest2[0] / rest2[1]).log2(), (rest4[0] / rest4[1]).log2());
    eprintln!("slopes {slope2:.2} (eps^2 left out eps^4), {slope4:.2} (eps^4 left out eps^6)");
    assert!(rest4[0] < 0.2 * rest2[0], "eps^4 accounts for the rest: {rest2:?} {rest4:?}");
    assert!(slope2 > 3.5 && slope4 > 5.0, "slopes {slope2}, {slope4}");
}

/// The snakeboard with viscous damping c on both shapes' joints (its torques then have a steady,
/// periodic response; the shipped snakeboard's drift).
const DAMPED_SNAKEBOARD: &str = r#"
name = "snakeboard-damped"
description = "the snakeboard with damping c in its rotor and axle joints"
parameters = ["jb", "jr", "jw", "c"]
shapes = ["psi", "phi"]
mass = [
  ["1", "0", "0", "0", "0"],
  ["0", "1", "0", "0", "0"],
  ["0", "0", "jb + jr + 2*jw", "jr", "0"],
  ["0", "0", "jr", "jr", "0"],
  ["0", "0", "0", "0", "2*jw"],
]
constraints = [
  ["-sin(phi)", "cos(phi)", "cos(phi)", "0", "0"],
  ["sin(phi)", "cos(phi)", "-cos(phi)", "0", "0"],
]
damping = [
  ["0", "0", "0", "0", "0"],
  ["0", "0", "0", "0", "0"],
  ["0", "0", "0", "0", "0"],
  ["0", "0", "0", "c", "0"],
  ["0", "0", "0", "0", "c"],
]
[defaults]
jb = "1/3"
jr = "1/10"
jw = "1/100"
c = "1/10"
"#;

#[test]
fn the_best_torques_on_two_shapes_beat_the_sines_by_the_predicted_gain() {
    let path = std::env::temp_dir().join(format!("snakeboard-damped-{}.toml", std::process::id()));
    std::fs::write(&path, DAMPED_SNAKEBOARD).unwrap();
    let model = path.to_str().unwrap();
    let doc = json(&[
        "gait",
        "--model",
        model,
        "--input",
        "torque",
        "--harmonics",
        "1",
        "--at",
        "vx0=1/2",
        "--format",
        "json",
    ]);
    assert!(doc["effort"].as_str().unwrap().starts_with("mean squared torque averaged over the k shapes"));
    let (best, sine, gain) = (
        doc["mean_acceleration_eps2"].as_f64().unwrap(),
        doc["sine_mean_acceleration_eps2"].as_f64().unwrap(),
        doc["gain"].as_f64().unwrap(),
    );
    assert!(gain > 1.2, "a real gain: {doc}");
    // The coefficients (a, b) of a sin t + b cos t of each shape's reported torque.
    let coefficients = |text: &str| -> (f64, f64) {
        let (mut a, mut b) = (0.0, 0.0);
        for term in text.replace(" - ", " + -").split(" + ") {
            let (c, f) = term.split_once('*').unwrap();
            match f {
                "sin(t)" => a = c.parse().unwrap(),
                "cos(t)" => b = c.parse().unwrap(),
                other => panic!("harmonic 1 only: {other}"),
            }
        }
        (a, b)
    };
    let reported =
        [coefficients(doc["gait"]["psi"].as_str().unwrap()), coefficients(doc["gait"]["phi"].as_str().unwrap())];
    // The form is the mean over start phases: the simulated mean acceleration (after the joints'
    // transients, e^(-t) and faster) averaged over four starts delta, the torques g(t + delta).
    let eps = 0.005;
    let measured = |torques: [(f64, f64); 2]| -> f64 {
        let mut sum = 0.0;
        for k in 0..4 {
            let delta = k as f64 * std::f64::consts::FRAC_PI_2;
            let shifted: Vec<String> = ["psi", "phi"]
                .iter()
                .zip(torques)
                .map(|(s, (a, b))| {
                    let (sa, ca) = (a * delta.cos() - b * delta.sin(), a * delta.sin() + b * delta.cos());
                    format!("{s} = ({sa:.9})*sin(t) + ({ca:.9})*cos(t)")
                })
                .collect();
            let n = common::SAMPLES_PER_PERIOD;
            let dt = 2.0 * std::f64::consts::PI / n as f64;
            let input = [
                "--model",
                model,
                "--input",
                "torque",
                "--vx0",
                "0.5",
                "--torque",
                &shifted[0],
                "--torque",
                &shifted[1],
            ];
            let csv = common::simulated_csv(&input, eps, dt * (8 * n) as f64, dt);
            sum += period_mean_acceleration(&common::csv_column(&csv, "vx")[6 * n..], 2);
        }
        sum / 4.0 / (eps * eps)
    };
    let (measured_best, measured_sine) = (measured(reported), measured([(1.0, 0.0), (1.0, 0.0)]));
    eprintln!("damped snakeboard torques: best measured {measured_best} (predicted {best}), sines {measured_sine} (predicted {sine})");
    std::fs::remove_file(&path).unwrap();
    assert!((measured_sine / sine - 1.0).abs() < 0.02, "sines: measured {measured_sine}, predicted {sine}");
    assert!((measured_best / best - 1.0).abs() < 0.02, "best: measured {measured_best}, predicted {best}");
    assert!(((measured_best / measured_sine) / gain - 1.0).abs() < 0.02, "gain {}", measured_best / measured_sine);
}

#[test]
fn the_text_names_the_mean_it_maximizes() {
    // The label of the gait named and the measure are two words (the fifteenth session printed the
    // label in the measure's place: "mean forward best gait:  / eps^2").
    let text = common::ok(&["gait", "--harmonics", "2"]);
    assert!(text.contains("\nmean forward acceleration / eps^2: best "), "{text}");
    let text = common::ok(&["gait", "--model", "twistcar-dissipative", "--at", "vx0=0"]);
    assert!(text.contains("\nmean forward speed / eps^2: best "), "{text}");
}

/// Issue 33: the torque waveform of a link with inertia where its transients have no closed form
/// (complex rates at this point): the steady series need no eigenvalue, so the form is found.
#[test]
fn a_torque_waveform_is_optimized_where_the_transients_have_no_closed_form() {
    let at = "alpha=1/3,beta=1/2,ib=1/10,mu=1/10,jf=1/10,vx0=2/3";
    let doc = json(&["gait", "--model", "twistcar-inertia", "--input", "torque", "--at", at, "--format", "json"]);
    // The form at the sine is the secular term of v_x at eps^2 of the sine's own expansion.
    let series = json(&[
        "expand",
        "--model",
        "twistcar-inertia",
        "--input",
        "torque",
        "--order",
        "2",
        "--at",
        at,
        "--format",
        "json",
    ]);
    let secular: Vec<f64> = series["series"]["vx"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|term| term["eps"] == 2 && term["t"] == 1 && term["harmonic"] == 0)
        .map(|term| common::fraction(term["coeff"].as_str().unwrap()))
        .collect();
    assert_eq!(secular.len(), 1);
    let sine = doc["sine_mean_acceleration_eps2"].as_f64().unwrap();
    assert!((sine - secular[0]).abs() < 1e-12 && sine > 0.0, "{sine} vs {secular:?}");
}

/// `gait --amplitude` on a vehicle with momentum (issue 34 item 4 on the twistcar): at eps = 0.5
/// the search on the order-6 series finds the gait the brute-force search on the simulation
/// finds (their simulated mean accelerations over the first period agree to 1e-5), the series'
/// prediction of it agrees with its simulation within 0.1 % at order 6 (not at order 2: the
/// eps^2 value is 7 % off there), and it beats the eps^2 optimum (the sine) in simulation.
#[test]
fn the_finite_amplitude_search_on_the_twistcar_agrees_with_brute_force() {
    let search = |how: &str, order: &str| {
        common::json(&[
            "gait",
            "--harmonics",
            "2",
            "--at",
            "alpha=1/5,beta=1/2,vx0=1",
            "--amplitude",
            "0.5",
            "--order",
            order,
            "--search",
            how,
            "--evaluations",
            "400",
            "--format",
            "json",
        ])["finite_amplitude"]
            .clone()
    };
    let (series, brute) = (search("series", "6"), search("simulation", "2"));
    let value = |f: &serde_json::Value| f["best"]["simulated"].as_f64().unwrap();
    assert!((value(&series) - value(&brute)).abs() <= 1e-5 * value(&brute), "{series} against {brute}");
    let predicted = |order: &str| series["best"]["predicted_by_order"][order].as_f64().unwrap();
    assert!((predicted("6") - value(&series)).abs() <= 1e-3 * value(&series), "{series}");
    assert!((predicted("2") - value(&series)).abs() >= 0.05 * value(&series), "{series}");
    assert_eq!(series["best"]["agreement_order"], 4);
    assert!(value(&series) > 1.002 * series["eps2_optimum"]["simulated"].as_f64().unwrap(), "{series}");
}
