//! The torque expansion (Proposition 2) against the numeric crate's integration of the full
//! constrained model, which shares no derivation code with it: the `full` series must converge
//! at the rate of its first omitted nonzero order on a short window, the `steady` series once
//! the transient has decayed.

use std::collections::HashMap;
use twistcar_algebra::{rational, rational_to_f64, EpsSeries, PoissonSeries, Rational};
use twistcar_numeric::{InputSignal, IntegratorOptions};
use twistcar_paper_vehicle::{simulate, Actuation, Simulation, SimulationSpec, Vehicle};
use twistcar_perturb::{at_point, expand_torque, Configuration, TorqueExpansion, TorqueMode};

type Exact = EpsSeries<PoissonSeries<Rational>>;

struct Point {
    alpha: Rational,
    beta: Rational,
    v0: Rational,
}

impl Point {
    fn map(&self) -> HashMap<String, Rational> {
        [("alpha", &self.alpha), ("beta", &self.beta), ("v0", &self.v0)]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect()
    }
}

fn expansion(config: Configuration, mode: TorqueMode, order: usize) -> TorqueExpansion {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
    expand_torque(&reduced, config, mode, order, &mut |_, _| {}).unwrap()
}

fn rates(e: &TorqueExpansion, p: &Point) -> [f64; 2] {
    let m = p.map();
    e.linearization.eigenvalues.each_ref().map(|l| rational_to_f64(&l.eval_rational(&m).unwrap()))
}

fn eval(s: &Exact, eps: f64, t: f64, mu: [f64; 2], through: usize) -> f64 {
    s.coefficients()
        .iter()
        .enumerate()
        .take(through + 1)
        .map(|(k, c)| c.eval_f64_with_rates(t, &mu) * eps.powi(k as i32))
        .sum()
}

fn simulation(config: Configuration, p: &Point, eps: f64, t_end: f64) -> Simulation {
    let f = rational_to_f64;
    let (a, b, v0) = (f(&p.alpha), f(&p.beta), f(&p.v0));
    let phi0 = config.phi0();
    let spec = SimulationSpec {
        vehicle: Vehicle::nondimensional(a, b),
        actuation: Actuation::Torque {
            tau: InputSignal::sine(0.0, eps, 1.0, 0.0),
            phi_initial: phi0,
            phidot_initial: 0.0,
        },
        initial_pose: [0.0; 3],
        xdot_initial: (phi0.cos() - a) * v0,
        t_end,
        options: IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() },
    };
    simulate(&spec, &mut |_| {}).unwrap()
}

fn slope(eps: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = eps.iter().map(|e| e.ln()).collect();
    let y: Vec<f64> = err.iter().map(|e| e.ln()).collect();
    twistcar_numeric::least_squares_slope(&x, &y)
}

/// The first k > n with a nonzero coefficient, if the series (computed further) has one.
fn first_omitted(s: &Exact, n: usize) -> Option<usize> {
    (n + 1..s.coefficients().len()).find(|&k| !s.coeff(k).is_empty())
}

/// Max errors of (φ − φ0, θ, v_x) on `window` for the series through `order`.
fn errors(
    config: Configuration,
    e: &TorqueExpansion,
    p: &Point,
    order: usize,
    eps: f64,
    window: (f64, f64),
) -> [f64; 3] {
    let m = p.map();
    let mu = rates(e, p);
    let series: Vec<Exact> = [&e.phi, &e.theta, &e.vx].iter().map(|s| at_point(s, &m).unwrap()).collect();
    let sim = simulation(config, p, eps, window.1);
    let phi0 = config.phi0();
    let mut out = [0.0f64; 3];
    for i in 0..=200 {
        let t = window.0 + (window.1 - window.0) * i as f64 / 200.0;
        let s = sim.sample(t).unwrap();
        for (j, value) in [s.phi - phi0, s.theta, s.vx].into_iter().enumerate() {
            out[j] = out[j].max((value - eval(&series[j], eps, t, mu, order)).abs());
        }
    }
    out
}

/// Every (order, quantity) whose first omitted order lies within the expansion is checked.
fn check_full(config: Configuration, p: Point, window: (f64, f64), expanded: usize, eps: [f64; 3]) {
    let e = expansion(config, TorqueMode::Full, expanded);
    let m = p.map();
    let mut checked = 0;
    for order in 1..expanded {
        let errs: Vec<[f64; 3]> = eps.iter().map(|&x| errors(config, &e, &p, order, x, window)).collect();
        for (j, name) in ["phi", "theta", "vx"].iter().enumerate() {
            let s = [&e.phi, &e.theta, &e.vx][j];
            let Some(want) = first_omitted(&at_point(s, &m).unwrap(), order) else { continue };
            let want = want as f64;
            checked += 1;
            let col: Vec<f64> = errs.iter().map(|r| r[j]).collect();
            let got = slope(&eps, &col);
            eprintln!("{config:?} full N={order} {name}: errors {col:?} slope {got:.2} (want {want})");
            assert!((got - want).abs() < 0.35, "{config:?} N={order} {name}: slope {got}, want {want}, errors {col:?}");
        }
    }
    assert!(checked >= 5, "only {checked} fits");
}

#[test]
fn full_twistcar_series_converge_at_their_order() {
    let p = Point { alpha: rational(1, 5), beta: rational(1, 2), v0: rational(1, 1) };
    // The forcing is 1/(alpha beta)^2 = 100 times the input: eps must be small.
    check_full(Configuration::Zero, p, (0.0, 4.0), 4, [0.0025, 0.005, 0.01]);
}

#[test]
fn full_roller_racer_series_converge_on_a_short_window() {
    // Unstable: a positive eigenvalue, so only a short window.
    let p = Point { alpha: rational(3, 10), beta: rational(2, 5), v0: rational(1, 3) };
    check_full(Configuration::Pi, p, (0.0, 2.0), 3, [0.001, 0.002, 0.004]);
}

#[test]
fn every_full_order_vanishes_at_t_zero() {
    let e = expansion(Configuration::Zero, TorqueMode::Full, 3);
    for (name, s) in [("phi", &e.phi), ("u", &e.u), ("v", &e.v), ("theta", &e.theta)] {
        for k in 1..=3 {
            assert!(s.coeff(k).at_zero().is_zero(), "{name}[{k}](0) != 0");
        }
    }
}

#[test]
fn steady_series_match_once_the_transient_has_decayed() {
    // Slowest transient e^{-4.8 t} for alpha = 0.2, beta = 0.5, v0 = 3 (the paper's case).
    let p = Point { alpha: rational(1, 5), beta: rational(1, 2), v0: rational(3, 1) };
    let e = expansion(Configuration::Zero, TorqueMode::Steady, 3);
    let eps = [0.02, 0.04, 0.08];
    // After the transient the steady phi series is right to O(eps^3) at N = 1 (phi_2 = 0); the
    // transient's integral shifts v by O(eps^2), which the steady series cannot know, so its
    // phi stays O(eps^3) wrong at N = 3 as well.
    let col: Vec<f64> = eps.iter().map(|&x| errors(Configuration::Zero, &e, &p, 1, x, (5.0, 5.0 + 6.3))[0]).collect();
    let got = slope(&eps, &col);
    eprintln!("steady N=1 phi after the transient: errors {col:?} slope {got:.2}");
    assert!((got - 3.0).abs() < 0.3, "slope {got}, errors {col:?}");
}

/// (31) against the integration (Fig. 7a): the growth of the mean forward speed between t = 20
/// and t = 200 at the paper's point, eps = 0.25. The engine's (31) carries the 1/5 and 1/3 of
/// the integral of 1/a_v; the printed (31) without them predicts less than a third of the growth.
#[test]
fn averaged_mean_speed_follows_the_integration() {
    let p = Point { alpha: rational(1, 5), beta: rational(1, 2), v0: rational(3, 1) };
    let e = expansion(Configuration::Zero, TorqueMode::Steady, 2);
    let s = twistcar_perturb::slow_dynamics(&e).unwrap();
    let m: HashMap<String, Rational> =
        [("alpha", &p.alpha), ("beta", &p.beta)].into_iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    let coeffs = |cs: &[twistcar_algebra::RationalFunction]| -> Vec<f64> {
        cs.iter().map(|c| rational_to_f64(&c.eval_rational(&m).unwrap())).collect()
    };
    let (pc, qc) = (coeffs(&s.inverse_rate), coeffs(&s.implicit));
    let horner = |cs: &[f64], x: f64| cs.iter().rev().fold(0.0, |acc, c| acc * x + c);
    let eps = 0.25;
    let vbar = |t: f64| twistcar_perturb::mean_speed(&|x| horner(&qc, x), &|x| horner(&pc, x), 3.0, eps, t);
    let sim = simulation(Configuration::Zero, &p, eps, 210.0);
    // Mean of v_x/(1 - alpha) over one period around t.
    let mean = |t0: f64| -> f64 {
        let n = 400;
        (0..n).map(|i| sim.sample(t0 + std::f64::consts::TAU * i as f64 / n as f64).unwrap().vx).sum::<f64>()
            / n as f64
            / 0.8
    };
    let simulated = mean(200.0) - mean(20.0);
    let engine = vbar(200.0 + std::f64::consts::PI) - vbar(20.0 + std::f64::consts::PI);
    eprintln!("growth of the mean speed from t = 20 to 200: simulated {simulated:.4}, engine (31) {engine:.4}");
    assert!((simulated - engine).abs() < 0.1 * engine, "simulated {simulated}, engine {engine}");
}

/// The expansion at a point (exact constants) is the symbolic expansion evaluated there, in both
/// modes and both configurations, transients and their rates included.
#[test]
fn expansion_at_a_point_equals_the_symbolic_one_evaluated_there() {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
    let p = Point { alpha: rational(2, 7), beta: rational(3, 5), v0: rational(4, 3) }.map();
    for config in [Configuration::Zero, Configuration::Pi] {
        for mode in [TorqueMode::Steady, TorqueMode::Full] {
            let symbolic = expand_torque(&reduced, config, mode, 3, &mut |_, _| {}).unwrap();
            let at = twistcar_perturb::expand_torque_at(&reduced, config, mode, 3, &p, &mut |_, _| {}).unwrap();
            for ((name, s), (_, a)) in symbolic.quantities().into_iter().zip(at.quantities()) {
                assert_eq!(at_point(s, &p).unwrap(), at_point(a, &p).unwrap(), "{name}, {config:?}, {mode:?}");
            }
            for (l, m) in symbolic.linearization.eigenvalues.iter().zip(&at.linearization.eigenvalues) {
                assert_eq!(l.eval_rational(&p).unwrap(), m.as_constant().unwrap());
            }
        }
    }
    let partial: HashMap<String, Rational> = [("alpha".to_string(), rational(1, 5))].into();
    let err = twistcar_perturb::expand_torque_at(
        &reduced,
        Configuration::Zero,
        TorqueMode::Full,
        2,
        &partial,
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(err.to_string().contains("beta"), "{err}");
}
