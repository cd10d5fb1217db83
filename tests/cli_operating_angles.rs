//! Operating angles other than 0 and π (issue 11): s0 with rational cosine and sine, expanded
//! through the model file's general reduction about the locked vehicle's circular motion.

mod common;
use common::{fraction, json, ok, refused, simulated_mean_acceleration_of};

/// (eps, harmonic, t, trig) -> exact coefficient, of one quantity's JSON terms.
fn terms(doc: &serde_json::Value, quantity: &str) -> std::collections::BTreeMap<(u64, u64, u64, String), String> {
    doc["series"][quantity]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            let key = (
                t["eps"].as_u64().unwrap(),
                t["harmonic"].as_u64().unwrap(),
                t["t"].as_u64().unwrap(),
                t["trig"].as_str().unwrap().to_string(),
            );
            (key, t["coeff"].as_str().unwrap().to_string())
        })
        .collect()
}

fn negated(q: &str) -> String {
    q.strip_prefix('-').map_or_else(|| format!("-{q}"), str::to_string)
}

#[test]
fn series_about_a_turning_angle_converge_to_the_simulation_at_every_order() {
    // No parity: each order N leaves an error of order N + 1, odd ones too.
    let report = json(&[
        "verify",
        "--phi0",
        "atan2(4, 3)",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1;alpha=3/10,beta=7/10,vx0=1/2",
        "--orders",
        "1,2,3,4,5",
        "--format",
        "json",
    ]);
    assert_eq!(report["configuration"], "atan2(4, 3)");
    let fits = report["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2 * 5 * 2, "two points, five orders, vx and theta");
    for f in fits {
        assert_eq!(f["predicted"], f["order"].as_u64().unwrap() + 1, "{f}");
        assert_eq!(f["agrees"], true, "{f}");
    }
    let vanishing: Vec<&str> =
        report["vanishing_orders"].as_array().unwrap().iter().filter_map(|v| v.as_str()).collect();
    for quantity in ["vx", "theta"] {
        let line = format!("{quantity} vanishes at every point checked at orders []");
        assert!(vanishing.contains(&line.as_str()), "no order vanishes about a turning angle: {vanishing:?}");
    }
}

#[test]
fn the_mirrored_angle_gives_the_mirrored_motion_exactly() {
    // The twistcar is symmetric under reflection: s0 -> -s0 with eps -> -eps (phi -> -phi) leaves
    // vx and mirrors theta. The engine knows nothing of this symmetry; it is a check of the
    // expansion about two different circles.
    let at = "alpha=1/5,beta=1/2,vx0=1";
    let run = |s0: &str| json(&["expand", "--phi0", s0, "--order", "5", "--at", at, "--format", "json"]);
    let (left, right) = (run("atan2(4, 3)"), run("atan2(-4, 3)"));
    for (quantity, mirror) in [("vx", 1), ("theta", -1), ("vy", -1)] {
        let (l, r) = (terms(&left, quantity), terms(&right, quantity));
        assert_eq!(l.len(), r.len(), "{quantity}");
        assert!(l.keys().any(|k| k.0 % 2 == 1), "{quantity} has odd orders");
        for (key, q) in &l {
            let sign = if (key.0 % 2 == 1) == (mirror == 1) { -1 } else { 1 };
            let expected = if sign == 1 { q.clone() } else { negated(q) };
            assert_eq!(r.get(key), Some(&expected), "{quantity} {key:?}");
        }
    }
}

#[test]
fn the_base_motion_is_the_locked_vehicles_circle() {
    // From the constraints alone: -vy + beta thetadot = 0 and
    // sin(s0) vx + (alpha - cos(s0)) thetadot = 0, so thetadot = sin(s0) vx0 / (cos(s0) - alpha).
    let doc =
        json(&["expand", "--phi0", "pi/2", "--order", "1", "--at", "alpha=1/5,beta=1/2,vx0=3", "--format", "json"]);
    let theta = terms(&doc, "theta");
    // 1 * 3 / (0 - 1/5) = -15.
    assert_eq!(theta.get(&(0, 0, 1, "cos".into())), Some(&"-15".to_string()), "{theta:?}");
    let vy = terms(&doc, "vy");
    assert_eq!(vy.get(&(0, 0, 0, "cos".into())), Some(&"-15/2".to_string()), "{vy:?}");
    // And at order eps the turning vehicle already gains speed on average (no parity).
    assert!(terms(&doc, "vx").keys().any(|k| k.0 == 1 && k.1 == 0), "a mean term at order eps");
    let text = ok(&["expand", "--phi0", "pi/2", "--order", "1"]);
    assert!(text.contains("phi0 = pi/2 is not 0 or pi") && text.contains("odd orders"), "{text}");
}

#[test]
fn angles_without_a_rational_cosine_and_commands_that_take_0_or_pi_are_refused_in_one_line() {
    for (args, needle) in [
        (vec!["expand", "--phi0", "atan2(1, 1)"], "not rational"),
        (vec!["expand", "--phi0", "pi/3"], "atan2(Y, X)"),
        (vec!["expand", "--phi0", "atan2(0, 0)"], "no angle"),
        (vec!["sweep", "--phi0", "pi/2"], "0 or pi only"),
        (vec!["expand", "--input", "torque", "--phi0", "pi/2", "--order", "2"], "not a relative equilibrium"),
    ] {
        refused(&args, needle);
    }
}

#[test]
fn the_eps2_form_about_a_turning_angle_predicts_the_simulated_mean_acceleration() {
    // The form is derived from the expansion about the circle; the simulation knows only the
    // model file and the input phi = s0 + eps sin t with s0 = atan2(4, 3) in floating point
    // (`--offset` reads the same angle names as `--phi0`).
    let doc = json(&["gait", "--harmonics", "1", "--phi0", "atan2(4, 3)", "--at", "vx0=1", "--format", "json"]);
    assert_eq!(doc["phi0"], "atan2(4, 3)");
    let sine = fraction(doc["form"]["forward"][0][0].as_str().unwrap());
    // The gap is the eps^4 correction: it shrinks fourfold as eps halves.
    let mut gaps = Vec::new();
    for eps in [0.1, 0.05] {
        let measured = simulated_mean_acceleration_of(
            &["--model", "twistcar", "--vx0", "1", "--offset", "atan2(4, 3)", "--gait", "phi = sin(t)"],
            eps,
            8,
        );
        let relative = (measured / (eps * eps) - sine) / sine;
        eprintln!("eps {eps}: mean acceleration / eps^2 measured {}, predicted {sine}", measured / eps / eps);
        assert!(relative.abs() < 0.02, "measured {measured}, predicted {}, relative {relative}", sine * eps * eps);
        gaps.push(relative.abs());
    }
    let ratio = gaps[0] / gaps[1];
    assert!((3.0..5.0).contains(&ratio), "the gap shrinks like eps^2: ratio {ratio}");
}

#[test]
fn simulate_reads_the_operating_angle_by_name() {
    let run = |offset: &str| ok(&["simulate", "--offset", offset, "--t-end", "2", "--dt", "1", "--format", "csv"]);
    assert_eq!(run("atan2(4, 3)"), run(&4f64.atan2(3.0).to_string()));
    assert_eq!(run("-pi/2"), run(&(-std::f64::consts::FRAC_PI_2).to_string()));
    refused(&["simulate", "--offset", "atan2(1, 1)"], "not rational");
}

#[test]
fn a_symbolic_angle_at_a_rational_point_is_the_exact_angles_expansion() {
    // Two derivations: the reduction rewritten in x = phi - phi0 with cos phi0, sin phi0 functions of
    // T0 = tan(phi0/2), then T0 given; against the addition theorem inside the expansion.
    for (t0, angle) in [("1/2", "atan2(4, 3)"), ("-1/3", "atan2(-3, 4)"), ("3", "atan2(3, -4)")] {
        let at = format!("T0={t0}");
        let symbolic = json(&["expand", "--phi0", "symbolic", "--order", "3", "--at", &at, "--format", "json"]);
        let exact = json(&["expand", "--phi0", angle, "--order", "3", "--format", "json"]);
        assert_eq!(symbolic["phi0"], "symbolic");
        assert_eq!(symbolic["phi0_symbol"]["name"], "T0");
        for q in ["vx", "vy", "theta", "phi", "tau"] {
            assert_eq!(terms(&symbolic, q), terms(&exact, q), "{q} at T0 = {t0} against {angle}");
        }
    }
    // T0 = 0 is phi0 = 0 through the same general reduction (a gait forces that path).
    let symbolic = json(&["expand", "--phi0", "symbolic", "--order", "3", "--at", "T0=0", "--format", "json"]);
    let straight = json(&["expand", "--gait", "phi = sin(t)", "--order", "3", "--format", "json"]);
    for q in ["vx", "vy", "theta", "phi", "tau"] {
        assert_eq!(terms(&symbolic, q), terms(&straight, q), "{q} at T0 = 0");
    }
}

#[test]
fn a_symbolic_angle_reaches_irrational_angles_and_its_series_converge_there() {
    // phi0 = 1 rad has no rational cosine: only the symbolic series describe it. Evaluated at
    // T0 = tan(1/2), order N leaves an error of order N + 1 against the simulation.
    let doc =
        json(&["expand", "--phi0", "symbolic", "--order", "4", "--at", "alpha=1/5,beta=1/2,vx0=1", "--format", "json"]);
    let point: std::collections::HashMap<String, f64> = [("T0".to_string(), 0.5f64.tan())].into();
    let series = |q: &str, order: i64, eps: f64, t: f64| -> f64 {
        doc["series"][q]
            .as_array()
            .unwrap()
            .iter()
            .filter(|term| term["eps"].as_i64().unwrap() <= order)
            .map(|term| {
                let c: twistcar_algebra::RationalFunction = term["coeff"].as_str().unwrap().parse().unwrap();
                let c = c.eval_f64(&point).unwrap();
                let h = term["harmonic"].as_f64().unwrap();
                let trig = if term["trig"] == "sin" { (h * t).sin() } else { (h * t).cos() };
                c * eps.powi(term["eps"].as_i64().unwrap() as i32) * t.powi(term["t"].as_i64().unwrap() as i32) * trig
            })
            .sum()
    };
    let error = |q: &str, order: i64, eps: f64| -> f64 {
        let csv = common::simulated_csv(
            &["--model", "twistcar", "--vx0", "1", "--offset", "1", "--gait", "phi = sin(t)"],
            eps,
            6.0,
            0.5,
        );
        let (times, values) = (common::csv_column(&csv, "t"), common::csv_column(&csv, q));
        times.iter().zip(&values).map(|(&t, v)| (series(q, order, eps, t) - v).abs()).fold(0.0, f64::max)
    };
    for q in ["vx", "theta"] {
        for order in 1..=4 {
            let slope = (error(q, order, 0.04) / error(q, order, 0.02)).log2();
            eprintln!("{q} order {order}: slope {slope:.2}");
            assert!((slope - (order + 1) as f64).abs() < 0.4, "{q} at order {order}: slope {slope}");
        }
    }
}

#[test]
fn the_documented_mean_acceleration_as_a_function_of_the_angle_is_the_engines() {
    // docs/gaits.md: a2 = alpha beta (c - alpha)(beta - alpha^2 + alpha (1 - beta) c) /
    // (2 ((c - alpha)^2 + beta^2 s^2)^2), c = cos phi0, s = sin phi0; 7/128 at 0 and 13/128 at
    // atan2(4, 3) are known independently (the paper; the simulation about that circle).
    use twistcar_algebra::{rational, Rational, RationalFunction};
    let doc = json(&["expand", "--phi0", "symbolic", "--order", "2", "--format", "json"]);
    let terms: Vec<&serde_json::Value> =
        doc["series"]["vx"].as_array().unwrap().iter().filter(|t| t["eps"] == 2 && t["t"] == 1).collect();
    assert_eq!(terms.len(), 1);
    assert_eq!((terms[0]["harmonic"].as_u64(), terms[0]["trig"].as_str()), (Some(0), Some("cos")));
    let a2: RationalFunction = terms[0]["coeff"].as_str().unwrap().parse().unwrap();
    for (alpha, beta) in
        [(rational(1, 5), rational(1, 2)), (rational(3, 10), rational(7, 10)), (rational(1, 2), rational(1, 5))]
    {
        for t0 in [rational(0, 1), rational(1, 2), rational(-1, 3), rational(3, 1), rational(7, 5)] {
            let one = rational(1, 1);
            let c = (&one - &t0 * &t0) / (&one + &t0 * &t0);
            let s = rational(2, 1) * &t0 / (&one + &t0 * &t0);
            let d = (&c - &alpha) * (&c - &alpha) + &beta * &beta * &s * &s;
            let closed: Rational =
                &alpha * &beta * (&c - &alpha) * (&beta - &alpha * &alpha + &alpha * (&one - &beta) * &c)
                    / (rational(2, 1) * &d * &d);
            let point =
                [("alpha".to_string(), alpha.clone()), ("beta".into(), beta.clone()), ("T0".into(), t0.clone())];
            assert_eq!(a2.eval_rational(&point.into()).unwrap(), closed, "alpha {alpha}, beta {beta}, T0 {t0}");
        }
    }
}

#[test]
fn a_symbolic_angle_refuses_what_it_cannot_expand_in_one_line() {
    // A model whose own parameter is called T0 would be confused with tan(phi0/2).
    let twistcar = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/twistcar.toml")).unwrap();
    let path = std::env::temp_dir().join(format!("twistcar-t0-{}.toml", std::process::id()));
    std::fs::write(&path, twistcar.replace("beta", "T0")).unwrap();
    refused(&["expand", "--model", path.to_str().unwrap(), "--phi0", "symbolic", "--order", "1"], "uses the name T0");
    std::fs::remove_file(&path).unwrap();
    // T0 is a point's name only where the angle is symbolic; torque about a turning circle is no equilibrium.
    refused(&["expand", "--gait", "phi = sin(t)", "--at", "T0=1/2"], "unknown name 'T0'");
    refused(&["expand", "--phi0", "symbolic", "--input", "torque", "--order", "1"], "not a relative equilibrium");
    // Commands that need numbers say where a symbolic angle is expanded.
    refused(&["gait", "--phi0", "symbolic"], "twistcar expand --phi0 symbolic");
}

#[test]
fn the_text_header_names_the_driven_shape_and_its_angle() {
    // The paper's path about pi keeps the paper's wording; a model's own shape is named as it is.
    let pi = ok(&["expand", "--phi0", "pi", "--order", "1"]);
    assert!(pi.starts_with("# twistcar, steering angle phi = pi + eps*sin(t), through eps^1"), "{pi}");
    let sleigh = ok(&["expand", "--model", "sleigh-oscillator", "--order", "1", "--at", "vx0=0"]);
    assert!(sleigh.starts_with("# sleigh-oscillator, driven shape psi = 0 + eps*sin(t)"), "{sleigh}");
    let symbolic =
        ok(&["expand", "--model", "sleigh-oscillator", "--phi0", "symbolic", "--order", "1", "--at", "vx0=0"]);
    assert!(symbolic.starts_with("# sleigh-oscillator, driven shape psi = psi0 + eps*sin(t)"), "{symbolic}");
    assert!(symbolic.contains("psi0 is symbolic: the coefficients are functions of T0 = tan(psi0/2)"), "{symbolic}");
}

#[test]
fn verify_takes_a_symbolic_angle_at_points_that_name_t0() {
    // T0 = 1/3 is the angle atan2(3, 4): the series in T0 evaluated there, against the
    // simulation about 2 atan(1/3), fit as the exact angle's do.
    let symbolic = json(&[
        "verify",
        "--phi0",
        "symbolic",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1,T0=1/3",
        "--orders",
        "1,2,3",
        "--format",
        "json",
    ]);
    let exact = json(&[
        "verify",
        "--phi0",
        "atan2(3, 4)",
        "--at",
        "alpha=1/5,beta=1/2,vx0=1",
        "--orders",
        "1,2,3",
        "--format",
        "json",
    ]);
    assert_eq!(symbolic["configuration"], "symbolic");
    let (a, b) = (symbolic["fits"].as_array().unwrap(), exact["fits"].as_array().unwrap());
    assert_eq!(a.len(), 6);
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x["agrees"], true, "{x}");
        let (fx, fy) = (x["fitted"].as_f64().unwrap(), y["fitted"].as_f64().unwrap());
        assert!((fx - fy).abs() < 1e-6, "{x} vs {y}");
    }
    refused(&["verify", "--phi0", "symbolic"], "give --at with T0");
    refused(&["verify", "--phi0", "symbolic", "--at", "alpha=1/5,beta=1/2,vx0=1"], "no value for T0");
}
