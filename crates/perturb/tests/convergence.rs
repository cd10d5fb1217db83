//! The angle expansion against the numeric crate's integration of the full constrained model
//! (independent code: no derivation is shared). Errors must scale like ε^(first omitted order).

use std::collections::HashMap;
use twistcar_algebra::{rational, EpsSeries, PoissonSeries, Rational};
use twistcar_numeric::{InputSignal, IntegratorOptions};
use twistcar_paper_vehicle::{simulate, Actuation, SimulationSpec, Vehicle};
use twistcar_perturb::{at_point, expand_angle, Configuration};

fn eval(s: &EpsSeries<PoissonSeries<Rational>>, eps: f64, t: f64) -> f64 {
    s.coefficients().iter().enumerate().map(|(k, c)| c.eval_f64(t) * eps.powi(k as i32)).sum()
}

/// Max errors of (v_x, θ) over t ∈ [0, 10] for the series through `order`.
fn errors(
    config: Configuration,
    order: usize,
    eps: f64,
    alpha: (i64, i64),
    beta: (i64, i64),
    v0: (i64, i64),
) -> (f64, f64) {
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
    let e = expand_angle(&reduced, config, order, &mut |_, _| {}).unwrap();
    let point: HashMap<String, Rational> = [
        ("alpha".to_string(), rational(alpha.0, alpha.1)),
        ("beta".to_string(), rational(beta.0, beta.1)),
        ("v0".to_string(), rational(v0.0, v0.1)),
    ]
    .into();
    let vx = at_point(&e.vx, &point).unwrap();
    let theta = at_point(&e.theta, &point).unwrap();
    let (a, b, v) = (alpha.0 as f64 / alpha.1 as f64, beta.0 as f64 / beta.1 as f64, v0.0 as f64 / v0.1 as f64);
    let phi0 = config.phi0();
    // Nondimensional vehicle: m = 1, l = 1; v(0) = v0 gives v_x(0) = (cos φ0 − α) v0.
    let spec = SimulationSpec {
        vehicle: Vehicle::nondimensional(a, b),
        actuation: Actuation::Angle { phi: InputSignal::sine(phi0, eps, 1.0, 0.0) },
        initial_pose: [0.0; 3],
        xdot_initial: (phi0.cos() - a) * v,
        t_end: 10.0,
        options: IntegratorOptions { rtol: 1e-13, atol: 1e-14, ..Default::default() },
    };
    let sim = simulate(&spec, &mut |_| {}).unwrap();
    let (mut ex, mut et) = (0.0f64, 0.0f64);
    for i in 0..=200 {
        let t = i as f64 * 0.05;
        let s = sim.sample(t).unwrap();
        ex = ex.max((s.vx - eval(&vx, eps, t)).abs());
        et = et.max((s.theta - eval(&theta, eps, t)).abs());
    }
    (ex, et)
}

fn slope(eps: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = eps.iter().map(|e| e.ln()).collect();
    let y: Vec<f64> = err.iter().map(|e| e.ln()).collect();
    twistcar_numeric::least_squares_slope(&x, &y)
}

fn check(config: Configuration, alpha: (i64, i64), beta: (i64, i64), v0: (i64, i64)) {
    let eps = [0.025, 0.05, 0.1];
    // v_x has only even orders and θ only odd ones (φ → −φ symmetry with t → t + π), so the
    // first omitted nonzero order of v_x through N = 2 is 4, of θ through N = 3 is 5, etc.
    for (order, want_vx, want_theta) in [(2usize, 4.0, 3.0), (3, 4.0, 5.0), (4, 6.0, 5.0)] {
        let errs: Vec<(f64, f64)> = eps.iter().map(|&e| errors(config, order, e, alpha, beta, v0)).collect();
        let (ex, et): (Vec<f64>, Vec<f64>) = errs.into_iter().unzip();
        let (sx, st) = (slope(&eps, &ex), slope(&eps, &et));
        eprintln!("{config:?} N={order}: vx errors {ex:?} slope {sx:.2}; theta errors {et:?} slope {st:.2}");
        assert!((sx - want_vx).abs() < 0.35, "{config:?} N={order}: v_x slope {sx}, want {want_vx}, errors {ex:?}");
        assert!(
            (st - want_theta).abs() < 0.35,
            "{config:?} N={order}: theta slope {st}, want {want_theta}, errors {et:?}"
        );
    }
}

#[test]
fn twistcar_series_converge_at_their_order() {
    check(Configuration::Zero, (1, 5), (1, 2), (1, 2));
}

#[test]
fn roller_racer_series_converge_at_their_order() {
    check(Configuration::Pi, (3, 10), (2, 5), (1, 3));
}
