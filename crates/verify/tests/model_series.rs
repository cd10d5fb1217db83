//! A vehicle the engine has never seen: the inertia twistcar's angle-input series converge to the
//! generic simulation of its model file at the rate their order predicts, at two parameter
//! points and both operating angles.

use twistcar_algebra::{rational, Rational};
use twistcar_model::ModelFile;
use twistcar_perturb::Configuration;
use twistcar_perturb::{Input, Problem, TorqueMode};
use twistcar_verify::{verify_model, ModelPoint};

/// The angle input on the model's first shape about `config`, its series with their transients
/// (the simulation starts at the base state).
fn angle_problem(model: &ModelFile, config: Configuration) -> Problem {
    let mut p = Problem::new(model.clone(), Input::Angle, 1);
    p.operating_angle = config.into();
    p.mode = TorqueMode::Full;
    p
}

fn inertia_model() -> ModelFile {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/twistcar-inertia.toml");
    ModelFile::parse("twistcar-inertia", &std::fs::read_to_string(path).unwrap()).unwrap()
}

fn point(values: [(i64, i64); 6]) -> ModelPoint {
    let names = ["alpha", "beta", "ib", "mu", "jf", "v0"];
    ModelPoint { values: names.iter().zip(values).map(|(n, (p, q))| (n.to_string(), rational(p, q))).collect() }
}

#[test]
fn inertia_series_converge_at_their_predicted_rates() {
    let model = inertia_model();
    let points = [
        point([(1, 5), (1, 2), (1, 20), (1, 10), (1, 200), (1, 2)]),
        point([(3, 10), (2, 5), (1, 10), (1, 5), (1, 100), (1, 1)]),
    ];
    for config in [Configuration::Zero, Configuration::Pi] {
        let problem = angle_problem(&model, config);
        assert_eq!(problem.route(), twistcar_perturb::Route::Paper);
        let report =
            verify_model(&problem, &points, &[1, 2, 3, 4], &[0.05, 0.1, 0.2, 0.3], 6.0, &mut |_, _| {}).unwrap();
        for f in &report.fits {
            assert!(
                f.agrees,
                "{config:?} {} N = {} {}: fitted {:?}, predicted {}",
                f.point, f.order, f.quantity, f.fitted, f.predicted
            );
            assert!(f.points_fitted >= 3, "{f:?}");
        }
        assert_eq!(report.fits.len(), 2 * 4 * 2);
        assert_eq!(report.model.as_deref(), Some("twistcar-inertia"));
    }
}

/// The general reduction (one constraint, two momentum variables): the sleigh driven from rest and
/// while moving.
#[test]
fn sleigh_series_from_the_general_reduction_converge_at_their_predicted_rates() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/sleigh-oscillator.toml");
    let model = ModelFile::parse("sleigh-oscillator", &std::fs::read_to_string(path).unwrap()).unwrap();
    let general = twistcar_model::reduce_general(&model).unwrap();
    assert_eq!(general.free, ["vx", "thetadot"]);
    let names = ["ib", "mp", "b", "r", "vx0"];
    let point = |v: [(i64, i64); 5]| ModelPoint {
        values: names.iter().zip(v).map(|(n, (p, q))| (n.to_string(), rational(p, q))).collect(),
    };
    // From rest (neutral) and moving forward (the turning decays: a transient exp(mu t)).
    let points = [point([(1, 12), (1, 4), (1, 2), (1, 4), (0, 1)]), point([(1, 5), (1, 2), (1, 3), (2, 5), (1, 2)])];
    for config in [Configuration::Zero, Configuration::Pi] {
        let problem = angle_problem(&model, config);
        assert_eq!(problem.route(), twistcar_perturb::Route::General);
        let report =
            verify_model(&problem, &points, &[1, 2, 3, 4], &[0.05, 0.1, 0.2, 0.3], 6.0, &mut |_, _| {}).unwrap();
        for f in &report.fits {
            assert!(f.agrees && f.points_fitted >= 3, "{config:?} {f:?}");
        }
        assert_eq!(report.fits.len(), 16);
    }
}

/// Damping (the dissipative twistcar from rest): the series carry the transient exp(mu t), and their
/// steady part's mean speed c2 eps^2 is what the simulation settles to, with an error of order eps^4.
#[test]
fn the_dissipative_twistcar_settles_to_its_steady_mean_speed() {
    use twistcar_numeric::{simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, ShapeInput};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/twistcar-dissipative.toml");
    let model = ModelFile::parse("twistcar-dissipative", &std::fs::read_to_string(path).unwrap()).unwrap();
    let general = twistcar_model::reduce_general(&model).unwrap();
    let mut point: std::collections::HashMap<String, twistcar_algebra::Rational> =
        model.defaults.clone().into_iter().collect();
    point.insert("vx0".into(), rational(0, 1));
    let e =
        twistcar_perturb::expand_general_angle_at(&general, Configuration::Zero, 4, &point, &mut |_, _| {}).unwrap();
    assert!(e.has_transients(), "damping brings exp(mu t)");
    let mean2 = twistcar_algebra::rational_to_f64(&e.steady().vx.coeff(2).mean().as_constant().unwrap());
    assert!(mean2 > 0.0, "it moves forward from rest");
    let vehicle = twistcar_verify::FileVehicle::new(&model, &point).unwrap();
    // Mean of v_x over ten periods after the transient (mu = -1/5: e^(-0.2 * 100) ~ 2e-9).
    let mean_speed = |eps: f64| {
        let spec = MatrixRunSpec {
            input: ShapeInput::Angles(vec![InputSignal::sine(0.0, eps, 1.0, 0.0)]),
            vx_initial: 0.0,
            velocities_initial: vec![],
            t_end: 100.0 + 20.0 * std::f64::consts::PI,
            options: IntegratorOptions::default(),
        };
        let ts: Vec<f64> = (0..2000).map(|i| 100.0 + 20.0 * std::f64::consts::PI * i as f64 / 2000.0).collect();
        let run = simulate_matrix_vehicle(&vehicle, &spec, &ts, &mut |_| {}).unwrap();
        run.samples.iter().map(|s| s.velocity[0]).sum::<f64>() / ts.len() as f64
    };
    let errors: Vec<f64> = [0.05, 0.1].iter().map(|&eps| (mean_speed(eps) - mean2 * eps * eps).abs()).collect();
    let slope = (errors[1] / errors[0]).log2();
    assert!(errors[1] < 0.05 * mean2 * 0.01, "eps = 0.1: error {:e} vs mean {:e}", errors[1], mean2 * 0.01);
    assert!((slope - 4.0).abs() < 0.3, "error of the eps^2 law scales like eps^{slope:.2}, expected eps^4");
}

/// Three transient rates (the sleigh with drag, a torque on its arm from rest): vx decays at
/// -cx/(1 + mp) on its own and (thetadot, psidot) at the roots of a quadratic, all rational at the
/// model's defaults. The full series, with every product of the three exponentials, converges to
/// the simulation at the rate its order predicts.
#[test]
fn three_transient_rates_under_torque_converge_at_their_predicted_rates() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/sleigh-drag.toml");
    let model = ModelFile::parse("sleigh-drag", &std::fs::read_to_string(path).unwrap()).unwrap();
    let mut values: std::collections::HashMap<String, twistcar_algebra::Rational> =
        model.defaults.clone().into_iter().collect();
    values.insert("vx0".into(), rational(0, 1));
    let mut problem = Problem::new(model, Input::Torque, 1);
    problem.mode = TorqueMode::Full;
    problem.point = Some(values.clone());
    // The rates, from the linearization -M^-1 D at rest written out by hand (the file's comment).
    let q = |n: &str| values[n].clone();
    let (ib, mp, b, r, cx, cw, c) = (q("ib"), q("mp"), q("b"), q("r"), q("cx"), q("cw"), q("c"));
    let one = rational(1, 1);
    let a = one.clone() + ib + mp.clone() * (b.clone() + r.clone()) * (b.clone() + r.clone());
    let bb = mp.clone() * (r.clone() * r.clone() + b * r.clone());
    let cc = mp.clone() * r.clone() * r;
    let (qa, qb, qc) = (a.clone() * cc.clone() - bb.clone() * bb, cw.clone() * cc + c.clone() * a, cw * c);
    let disc = qb.clone() * qb.clone() - rational(4, 1) * qa.clone() * qc;
    assert_eq!(disc, rational(6889, 147456), "the defaults make it the square of 83/384");
    let root = rational(83, 384);
    let two = rational(2, 1);
    let mut expected =
        vec![-cx / (one + mp), -(qb.clone() + root.clone()) / (two.clone() * qa.clone()), -(qb - root) / (two * qa)];
    expected.sort();
    let e = twistcar_perturb::expand(&problem, &mut |_, _| {}).unwrap();
    let mut rates: Vec<_> = e.basis_rates().unwrap().iter().map(|m| m.as_constant().unwrap()).collect();
    rates.sort();
    assert_eq!(rates, expected, "three distinct rates: -2/5, -2, -192/13");
    let point = ModelPoint { values: values.into_iter().collect() };
    let report = verify_model(&problem, &[point], &[1, 2, 3], &[0.01, 0.02, 0.04, 0.08], 4.0, &mut |_, _| {}).unwrap();
    for f in &report.fits {
        assert!(f.agrees && f.points_fitted >= 3, "{f:?}");
    }
    assert_eq!(report.fits.len(), 6);
}

/// Issue 33: a motor-driven twistcar with link inertia. Its transients have no rational closed
/// form at these points (complex rates at the first, real irrational ones at the second), and its steady
/// (transient-free) torque series, found without eigenvalues, converge to the simulation started
/// on them at the rate their order predicts.
#[test]
fn the_inertia_twistcar_steady_torque_series_converge_without_eigenvalues() {
    let model = inertia_model();
    let mut problem = Problem::new(model, Input::Torque, 1);
    problem.mode = TorqueMode::Steady;
    let complex = point([(1, 3), (1, 2), (1, 10), (1, 10), (1, 10), (1, 1)]);
    let irrational = point([(1, 4), (2, 3), (1, 2), (1, 2), (1, 3), (2, 1)]);
    let report = verify_model(&problem, &[complex, irrational], &[1, 2, 3, 4], &[], 4.0, &mut |_, _| {}).unwrap();
    for f in &report.fits {
        assert!(f.agrees && f.points_fitted >= 3, "{f:?}");
    }
    assert_eq!(report.fits.len(), 2 * 4 * 2);
}

/// The inertia twistcar's full torque series at `at`: its order-2 expansion there (for the
/// caller's checks of the field), after checking that N = 1..3 converge to the simulation from
/// the base state at the rates their orders predict.
fn full_torque_series_converge_at(at: &ModelPoint) -> twistcar_perturb::Expansion {
    let mut problem = Problem::new(inertia_model(), Input::Torque, 1);
    problem.mode = TorqueMode::Full;
    let report = verify_model(&problem, std::slice::from_ref(at), &[1, 2, 3], &[], 4.0, &mut |_, _| {}).unwrap();
    for f in &report.fits {
        assert!(f.agrees && f.points_fitted >= 3, "{f:?}");
    }
    assert_eq!(report.fits.len(), 3 * 2);
    problem.order = 2;
    problem.point = Some(at.values.iter().cloned().collect());
    twistcar_perturb::expand(&problem, &mut |_, _| {}).unwrap()
}

/// Issue 33 item 2: at a point whose transient rates are real and irrational the full torque
/// series is exact in Q(√D) (D the (φ, φ̇) block's discriminant), and converges to the
/// simulation from the base state at the rate its order predicts.
#[test]
fn the_inertia_twistcar_full_torque_series_at_irrational_rates_converge() {
    let e = full_torque_series_converge_at(&point([(1, 4), (2, 3), (1, 2), (1, 2), (1, 3), (2, 1)]));
    let d = e.sqrt_of().cloned().expect("the series are in Q(sqrt(D))");
    assert_eq!(d, Rational::new(1164681.into(), 850084.into()));
}

/// Issue 33 items 2 and 4: at a point whose transient rates are complex (D < 0) the full torque
/// series, exact in Q(√D) and compared in their real forms e^{σt} cos(ωt), e^{σt} sin(ωt),
/// converge to the simulation from the base state at the rate their order predicts.
#[test]
fn the_inertia_twistcar_full_torque_series_at_complex_rates_converge() {
    let e = full_torque_series_converge_at(&point([(1, 3), (1, 2), (1, 10), (1, 10), (1, 10), (1, 1)]));
    assert_eq!(e.sqrt_of().cloned(), Some(Rational::new((-1084).into(), 2601.into())));
    let forms = e.real_forms().unwrap().expect("complex rates have real forms");
    assert_eq!(forms.rates.sigma, Rational::new((-35).into(), 51.into()));
}
