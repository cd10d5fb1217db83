//! End to end: a principally kinematic vehicle (issue 34), the shipped three-link wheeled snake.
//! Its reduction says it has no momentum and prints its local connection; `gait` measures what
//! moves such a vehicle (its mean velocity: it has no momentum to accelerate) and names a gait
//! that moves it; the simulation starts from the velocities the constraints give for the gait's
//! initial rates and moves as the ε² prediction says.

mod common;
use common::{csv, json, ok, refused};

const AT: &str = "j=1/3";

#[test]
fn the_reduction_says_it_is_kinematic_and_gives_the_connection() {
    let text = ok(&["reduce", "--model", "wheeled-snake"]);
    assert!(text.contains("no momentum variables") && text.contains("principally kinematic"), "{text}");
    let doc = json(&["reduce", "--model", "wheeled-snake", "--format", "json"]);
    assert_eq!(doc["kinematic"], true);
    assert_eq!(doc["momenta"].as_array().map(Vec::len), Some(0));
    assert_eq!(doc["body"]["vy"], "0", "the middle wheel does not slip");
    // A vehicle with a momentum is not kinematic.
    let sleigh = json(&["reduce", "--model", "sleigh-oscillator", "--format", "json"]);
    assert_eq!(sleigh["kinematic"], false);
}

/// The ε² gait form of both joints about (s1, s2) = (pi/2, 0) (off the singular s1 + s2 = 0):
/// the best gait moves the snake (the old measure, the mean acceleration, was identically zero
/// and named a gait that does not move), and a simulation over one period moves it by the
/// predicted mean velocity within 2 % (0.01 % at eps = 0.05).
#[test]
fn the_best_gait_moves_the_snake_as_the_simulation_confirms() {
    let doc = json(&[
        "gait",
        "--model",
        "wheeled-snake",
        "--harmonics",
        "2",
        "--phi0",
        "pi/2",
        "--at",
        AT,
        "--format",
        "json",
    ]);
    let predicted = doc["mean_velocity_eps2"].as_f64().expect("the measure is the mean velocity");
    assert!((predicted - 0.5).abs() < 1e-12, "{predicted}");
    assert!(doc.get("mean_acceleration_eps2").is_none());
    let text = ok(&["gait", "--model", "wheeled-snake", "--harmonics", "1", "--phi0", "pi/2", "--at", AT]);
    assert!(text.contains("mean forward velocity / eps^2: best 5.000000e-1"), "{text}");
    // The named gait (s1 = pi/2 + eps cos t, s2 = eps sin t), simulated from the constraints'
    // velocities at t = 0 (no vx0 asked for), over one period.
    assert!(text.contains("s1 = 1.000000*cos(t)") && text.contains("s2 = 1.000000*sin(t)"), "{text}");
    let period = std::f64::consts::TAU.to_string();
    for (eps, tolerance) in [("0.05", 1e-3), ("0.2", 0.02)] {
        let run = ok(&[
            "simulate",
            "--model",
            "wheeled-snake",
            "--gait",
            "s1 = cos(t)",
            "--gait",
            "s2 = sin(t)",
            "--amplitude",
            eps,
            "--offset",
            &std::f64::consts::FRAC_PI_2.to_string(),
            "--t-end",
            &period,
            "--dt",
            &period,
            "--rtol",
            "1e-12",
            "--atol",
            "1e-14",
        ]);
        let (header, rows) = csv(&run);
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let last = rows.last().unwrap();
        let e: f64 = eps.parse().unwrap();
        let simulated = last[col("x")] / (std::f64::consts::TAU * e * e);
        assert!((simulated - predicted).abs() < tolerance * predicted, "eps {eps}: {simulated} vs {predicted}");
        // It started where the constraints put it: moving, with no slip at any wheel.
        assert!(rows[0][col("xdot")].abs() > 0.1 * e, "v_x(0) from the gait's initial rates");
        assert!(rows.iter().all(|r| r[col("constraint_residual")] < 1e-9));
    }
}

/// The series of both joints' gait converge to the model file's simulation, started from the
/// constraints' velocities, at the rate their order predicts.
#[test]
fn the_snakes_series_converge_to_its_simulation() {
    let text = ok(&[
        "verify",
        "--model",
        "wheeled-snake",
        "--s0",
        "s1=pi/2",
        "--gait",
        "s1 = cos(t)",
        "--gait",
        "s2 = sin(t)",
        "--orders",
        "1,2,3",
        "--at",
        "j=1/3",
        "--format",
        "json",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let fits = doc["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 6, "vx and theta at N = 1, 2, 3");
    for f in fits {
        assert_eq!(f["agrees"], true, "{f}");
        assert_eq!(f["predicted"].as_f64().unwrap(), f["order"].as_f64().unwrap() + 1.0, "{f}");
    }
}

/// Both joints' torques (tau for s1, tau_s2 for s2: the second is new with several gaits) against
/// the torques the simulator solves for at every step: order 3 errs like eps^4.
#[test]
fn the_torques_both_joints_need_converge_to_the_simulation() {
    let gait = ["--gait", "s1 = cos(t)", "--gait", "s2 = sin(t)"];
    let mut args = vec!["expand", "--model", "wheeled-snake", "--s0", "s1=pi/2", "--order", "3", "--at", AT];
    args.extend(gait);
    args.extend(["--format", "json"]);
    let doc = json(&args);
    let times = [1.0, 2.5, 4.0];
    for (series, column) in [("tau", "tau_s1"), ("tau_s2", "tau_s2")] {
        let mut errors = Vec::new();
        for eps in [0.1, 0.05] {
            let amplitude = eps.to_string();
            let offset = std::f64::consts::FRAC_PI_2.to_string();
            let mut run = vec!["simulate", "--model", "wheeled-snake", "--amplitude", &amplitude, "--offset", &offset];
            run.extend(gait);
            run.extend(["--t-end", "4", "--at-times", "1,2.5,4", "--rtol", "1e-12", "--atol", "1e-14", "--at", AT]);
            let (header, rows) = csv(&ok(&run));
            let col = header.iter().position(|h| h == column).unwrap_or_else(|| panic!("{column} in {header:?}"));
            let error = times
                .iter()
                .zip(&rows)
                .map(|(&t, r)| (common::series_value(&doc, series, eps, t) - r[col]).abs())
                .fold(0.0f64, f64::max);
            errors.push(error);
        }
        let slope = (errors[0] / errors[1]).log2();
        assert!(errors[1] < 1e-3 && slope > 3.5, "{series}: errors {errors:?}, slope {slope} (order 3 predicts 4)");
    }
}

/// One period of the snake's simulation under `gaits` at `eps` about (pi/2, 0): (x, theta) at its
/// end and the mean over the period of tau_s1^2 + tau_s2^2, each over eps^2.
fn one_period(g1: &str, g2: &str, eps: f64) -> (f64, f64, f64) {
    let period = std::f64::consts::TAU;
    let times: Vec<String> = (0..=400).map(|k| (period * k as f64 / 400.0).to_string()).collect();
    let (amplitude, offset, t_end, at_times) =
        (eps.to_string(), std::f64::consts::FRAC_PI_2.to_string(), period.to_string(), times.join(","));
    let run = ok(&[
        "simulate",
        "--model",
        "wheeled-snake",
        "--gait",
        g1,
        "--gait",
        g2,
        "--amplitude",
        &amplitude,
        "--offset",
        &offset,
        "--t-end",
        &t_end,
        "--at-times",
        &at_times,
        "--rtol",
        "1e-12",
        "--atol",
        "1e-14",
        "--at",
        AT,
    ]);
    let (header, rows) = csv(&run);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let last = rows.last().unwrap();
    let squared: f64 =
        rows[..400].iter().map(|r| r[col("tau_s1")].powi(2) + r[col("tau_s2")].powi(2)).sum::<f64>() / 400.0;
    (last[col("x")] / (period * eps * eps), last[col("theta")] / (period * eps * eps), squared / (eps * eps))
}

/// `gait --objective`: turning maximizes the turning rate, efficiency the motion per mean squared
/// torque, displacement is the kinematic snake's forward measure and is refused for a vehicle
/// that accelerates. Each best gait, simulated, does what its headline says.
#[test]
fn each_objective_names_a_gait_that_does_what_it_says() {
    let best = |objective: &str| {
        json(&[
            "gait",
            "--model",
            "wheeled-snake",
            "--phi0",
            "pi/2",
            "--harmonics",
            "1",
            "--at",
            AT,
            "--objective",
            objective,
            "--format",
            "json",
        ])
    };
    let gaits = |doc: &serde_json::Value| {
        let g = |s: &str| format!("{s} = {}", doc["gait"][s].as_str().unwrap());
        (g("s1"), g("s2"))
    };
    // Turning: 1/4 eps^2 per unit time at unit effort; one period turns the snake by that.
    let turning = best("turning");
    assert_eq!(turning["objective"], "turning");
    let rate = turning["mean_turning_rate_eps2"].as_f64().unwrap();
    let (g1, g2) = gaits(&turning);
    let (_, theta, _) = one_period(&g1, &g2, 0.02);
    assert!((theta - rate).abs() < 0.01 * rate, "turning {theta} simulated vs {rate}");
    // Efficiency: the reported motion per mean squared torque is the simulation's as eps -> 0
    // (the error falls like eps^2), and it is several times the forward gait's.
    let efficient = best("efficiency");
    let ratio = efficient["mean_velocity_per_mean_squared_torque"].as_f64().unwrap();
    let (g1, g2) = gaits(&efficient);
    let simulated = |eps: f64| {
        let (x, _, squared) = one_period(&g1, &g2, eps);
        x / squared
    };
    let (coarse, fine) = (simulated(0.02), simulated(0.01));
    assert!((fine - ratio).abs() < 0.01 * ratio, "efficiency {fine} simulated at eps = 0.01 vs {ratio}");
    assert!(((coarse - ratio) / (fine - ratio)).log2() > 1.5, "converges: {coarse}, {fine} -> {ratio}");
    let forward = best("forward");
    let (f1, f2) = gaits(&forward);
    let (x, _, squared) = one_period(&f1, &f2, 0.01);
    assert!(x / squared < 0.5 * fine, "the forward gait moves less per torque: {} vs {fine}", x / squared);
    // Displacement is the kinematic vehicle's forward measure; a vehicle that accelerates has none.
    let displacement = best("displacement");
    assert_eq!(displacement["mean_velocity_eps2"], forward["mean_velocity_eps2"]);
    refused(&["gait", "--objective", "displacement"], "accelerates at eps^2");
    refused(&["gait", "--objective", "turning", "--eps4"], "--eps4 with --objective turning");
}

/// An operating point on the singular set (the straight snake, s1 = s2 = 0: the default) is
/// refused in one line naming the point and the pivots that vanish there (it said "division by
/// zero: a function of the model vanishes at the operating angle").
#[test]
fn the_straight_snake_is_refused_as_a_singular_configuration() {
    let says = "the operating point s1 = 0, s2 = 0 is a singular configuration: the elimination's pivots";
    refused(&["gait", "--model", "wheeled-snake", "--harmonics", "1"], says);
    let gaits = ["--gait", "s1 = cos(t)", "--gait", "s2 = sin(t)"];
    refused(&[&["expand", "--model", "wheeled-snake", "--order", "2"][..], &gaits].concat(), says);
    refused(
        &["expand", "--model", "wheeled-snake", "--order", "2"],
        "the operating point s1 = 0 is a singular configuration",
    );
    // Off it, the same gaits expand.
    ok(&[&["expand", "--model", "wheeled-snake", "--order", "2", "--s0", "s1=pi/2"][..], &gaits].concat());
}

/// No command asks a kinematic vehicle for an initial speed, and one given is refused in words
/// (it was silently not used).
#[test]
fn no_command_takes_a_speed_the_vehicle_does_not_have() {
    let says = "principally kinematic";
    refused(&["expand", "--model", "wheeled-snake", "--s0", "s1=pi/2", "--order", "2", "--at", "j=1/3,vx0=1"], says);
    refused(&["simulate", "--model", "wheeled-snake", "--vx0", "1", "--t-end", "1"], says);
    refused(&["simulate", "--model", "wheeled-snake", "--at", "j=1/3,vx0=1", "--t-end", "1"], says);
    let text = ok(&["gait", "--model", "wheeled-snake", "--phi0", "pi/2", "--harmonics", "1"]);
    assert!(text.lines().next().unwrap().ends_with("at j=1/3"), "no vx0 in the point: {text}");
    // A vehicle with a momentum keeps its speed.
    ok(&["expand", "--model", "sleigh-oscillator", "--order", "1", "--at", "vx0=1"]);
}

/// `gait --amplitude`: the best gait at a finite amplitude (issue 34 item 4). At eps = 0.5 the
/// search on the order-4 series finds a gait whose simulated mean velocity beats the eps^2
/// optimum's by more than 10 %; a fresh simulation of the printed gait gives the reported value
/// within 1 %; the brute-force search on the simulation itself finds no better gait (within 1 %);
/// and the series' prediction converges to the simulation as its order says (its error relative
/// to the eps^2 motion falls like eps^2 at order 2 and eps^4 at order 4).
#[test]
fn the_finite_amplitude_search_beats_the_eps2_optimum_in_simulation() {
    let search = |how: &str, eps: &str, evaluations: &str| {
        json(&[
            "gait",
            "--model",
            "wheeled-snake",
            "--s0",
            "s1=pi/2",
            "--harmonics",
            "1",
            "--at",
            AT,
            "--amplitude",
            eps,
            "--order",
            "4",
            "--search",
            how,
            "--evaluations",
            evaluations,
            "--format",
            "json",
        ])
    };
    let doc = search("series", "0.5", "200");
    let f = &doc["finite_amplitude"];
    let (start, best) = (f["eps2_optimum"]["simulated"].as_f64().unwrap(), f["best"]["simulated"].as_f64().unwrap());
    assert!(best > 1.1 * start, "the search's gait {best} against the eps^2 optimum's {start}");
    // A fresh simulation of the gait as printed (6 decimals).
    let gait = |s: &str| format!("{s} = {}", f["best_gait"][s].as_str().unwrap());
    let (x, _, _) = one_period(&gait("s1"), &gait("s2"), 0.5);
    let fresh = x * 0.25; // one_period divides by eps^2
    assert!((fresh - best).abs() <= 0.01 * best, "fresh simulation {fresh} against the reported {best}");
    // Brute force: the simplex on the simulation from the same start.
    let brute = search("simulation", "0.5", "300");
    let optimum = brute["finite_amplitude"]["best"]["simulated"].as_f64().unwrap();
    assert!(best >= 0.99 * optimum, "series search {best}, simulation search {optimum}");
    // The model converges: relative errors at eps = 0.05 and 0.1 for the eps^2 optimum.
    let errors = |eps: &str| -> (f64, f64) {
        let d = &search("series", eps, "10")["finite_amplitude"]["eps2_optimum"];
        let s = d["simulated"].as_f64().unwrap();
        let rel = |k: &str| ((d["predicted_by_order"][k].as_f64().unwrap() - s) / s).abs();
        (rel("2"), rel("4"))
    };
    let ((a2, a4), (b2, b4)) = (errors("0.05"), errors("0.1"));
    let (slope2, slope4) = ((b2 / a2).log2(), (b4 / a4).log2());
    assert!((1.7..2.3).contains(&slope2), "order 2: relative error slope {slope2} ({a2:e}, {b2:e})");
    assert!((3.5..4.5).contains(&slope4), "order 4: relative error slope {slope4} ({a4:e}, {b4:e})");
    // Outside its class, refused in one line.
    refused(&["gait", "--model", "twistcar-dissipative", "--amplitude", "0.5"], "is damped");
    refused(
        &["gait", "--model", "wheeled-snake", "--s0", "s1=pi/2", "--amplitude", "2"],
        "--amplitude 2 is out of range",
    );
}
