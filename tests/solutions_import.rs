//! End to end: the generated `twistcar_solutions` imported as a user would, against the numeric
//! crate's integration of the full constrained model.

use twistcar::numeric::{InputSignal, IntegratorOptions};
use twistcar::paper_vehicle::{simulate, Actuation, SimulationSpec, Vehicle};
use twistcar_solutions::{angle_rr, angle_tc, torque_full_tc, torque_tc};

fn spec(alpha: f64, beta: f64, v0: f64, actuation: Actuation, phi0: f64, t_end: f64) -> SimulationSpec {
    SimulationSpec {
        vehicle: Vehicle { m: 1.0, l1: beta, l2: 1.0 - beta, l3: alpha },
        actuation,
        initial_pose: [0.0; 3],
        xdot_initial: (phi0.cos() - alpha) * v0,
        t_end,
        options: IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() },
    }
}

/// Max |series − integration| of v_x and θ on [t0, t1].
fn max_errors(
    sim: &twistcar::paper_vehicle::Simulation,
    t0: f64,
    t1: f64,
    vx: impl Fn(f64) -> f64,
    theta: impl Fn(f64) -> f64,
) -> (f64, f64) {
    let (mut ex, mut et) = (0.0f64, 0.0f64);
    for i in 0..=400 {
        let t = t0 + (t1 - t0) * i as f64 / 400.0;
        let s = sim.sample(t).unwrap();
        ex = ex.max((s.vx - vx(t)).abs());
        et = et.max((s.theta - theta(t)).abs());
    }
    (ex, et)
}

#[test]
fn angle_series_of_order_8_match_the_integration() {
    for (phi0, alpha, beta, v0) in [(0.0, 0.2, 0.5, 1.0), (std::f64::consts::PI, 0.3, 0.4, 0.5)] {
        let eps = 0.1;
        let phi = InputSignal::sine(phi0, eps, 1.0, 0.0);
        let sim = simulate(&spec(alpha, beta, v0, Actuation::Angle { phi }, phi0, 10.0), &mut |_| {}).unwrap();
        let (ex, et) = if phi0 == 0.0 {
            let c = angle_tc::coefficients(alpha, beta, v0).unwrap();
            max_errors(&sim, 0.0, 10.0, |t| c.vx(eps, t), |t| c.theta(eps, t))
        } else {
            let c = angle_rr::coefficients(alpha, beta, v0).unwrap();
            max_errors(&sim, 0.0, 10.0, |t| c.vx(eps, t), |t| c.theta(eps, t))
        };
        eprintln!("phi0 = {phi0}: order-8 series vs integration at eps = {eps}: vx {ex:e}, theta {et:e}");
        // The first omitted orders are eps^10 (v_x) and eps^9 (theta).
        assert!(ex < 1e-10 && et < 1e-9, "vx {ex}, theta {et}");
    }
}

#[test]
fn steady_torque_series_match_after_the_transient() {
    let (alpha, beta, v0, eps) = (0.2, 0.5, 3.0, 0.01);
    let tau = InputSignal::sine(0.0, eps, 1.0, 0.0);
    let act = Actuation::Torque { tau, phi_initial: 0.0, phidot_initial: 0.0 };
    let sim = simulate(&spec(alpha, beta, v0, act, 0.0, 12.0), &mut |_| {}).unwrap();
    let c = torque_tc::coefficients(alpha, beta, v0).unwrap();
    // Slowest transient e^{-4.8 t}: gone by t = 6. The steady phi is then right to O(eps^3).
    let mut e = 0.0f64;
    for i in 0..=200 {
        let t = 6.0 + 6.0 * i as f64 / 200.0;
        e = e.max((sim.sample(t).unwrap().phi - c.phi(eps, t)).abs());
    }
    eprintln!("steady torque series vs integration at eps = {eps}, t in [6, 12]: phi {e:e}");
    assert!(e < 1e-6, "phi error {e}");
}

#[test]
fn full_torque_series_converge_to_the_integration_from_rest() {
    // Through eps^3 with the transients: v_x's first omitted order is eps^4, theta's eps^5.
    let (alpha, beta, v0) = (0.2, 0.5, 1.0);
    let c = torque_full_tc::coefficients(alpha, beta, v0).unwrap();
    let errors: Vec<(f64, f64)> = [0.005, 0.01]
        .iter()
        .map(|&eps| {
            let tau = InputSignal::sine(0.0, eps, 1.0, 0.0);
            let act = Actuation::Torque { tau, phi_initial: 0.0, phidot_initial: 0.0 };
            let sim = simulate(&spec(alpha, beta, v0, act, 0.0, 4.0), &mut |_| {}).unwrap();
            max_errors(&sim, 0.0, 4.0, |t| c.vx(eps, t), |t| c.theta(eps, t))
        })
        .collect();
    let slope = |a: f64, b: f64| (b / a).log2();
    let (sx, st) = (slope(errors[0].0, errors[1].0), slope(errors[0].1, errors[1].1));
    eprintln!("full torque series vs integration at eps = 0.005, 0.01: {errors:?}, slopes vx {sx:.2}, theta {st:.2}");
    assert!((sx - 4.0).abs() < 0.3 && (st - 5.0).abs() < 0.3, "slopes {sx}, {st}; errors {errors:?}");
}
