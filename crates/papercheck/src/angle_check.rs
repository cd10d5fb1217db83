//! The built-in twistcar under the steering angle: its series against the dedicated simulator,
//! and the data of the paper's Fig. 5.

use crate::{track_of, ParameterPoint};
use serde::Serialize;
use twistcar_numeric::{InputSignal, IntegratorOptions};
use twistcar_paper_vehicle::{simulate, Actuation, Simulation, SimulationSpec, Vehicle};
use twistcar_perturb::{at_point, expand_angle, AngleExpansion, Configuration};
use twistcar_verify::{compare, eval, vanishing, PointSeries, VerifyError, VerifyReport};

/// Simulates the nondimensional vehicle (m = 1, l = 1, ω = 1) under φ = φ0 + ε sin t with v(0) = v0.
pub fn simulate_angle(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
) -> Result<Simulation, VerifyError> {
    let (a, b, v0) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.beta), ParameterPoint::f(point.v0));
    let options = IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() };
    simulate(&angle_spec(config, [a, b, v0], eps, t_end, options), &mut |_| {}).map_err(VerifyError::from)
}

/// The run the angle input's series describe: the nondimensional vehicle at (α, β) under
/// φ = φ0 + ε sin t from pose 0 with the reduced speed v(0) = v0 (the series' initial state).
pub fn angle_spec(
    config: Configuration,
    [alpha, beta, v0]: [f64; 3],
    eps: f64,
    t_end: f64,
    options: IntegratorOptions,
) -> SimulationSpec {
    let phi0 = config.phi0();
    SimulationSpec {
        vehicle: Vehicle::nondimensional(alpha, beta),
        actuation: Actuation::Angle { phi: InputSignal::sine(phi0, eps, 1.0, 0.0) },
        initial_pose: [0.0; 3],
        // v(0) = v0 and u(0) = φ̇(0)/h_u: v_x(0) = (cos φ0 − α) v0 since sin φ0 = 0.
        xdot_initial: (phi0.cos() - alpha) * v0,
        t_end,
        options,
    }
}

/// Runs the comparison for the angle input. `progress(done, total)` after each simulation.
pub fn verify_angle(
    config: Configuration,
    points: &[ParameterPoint],
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<VerifyReport, VerifyError> {
    let max_order = orders.iter().copied().max().unwrap_or(1);
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    // Two orders beyond the largest, to know which omitted orders vanish.
    let e: AngleExpansion = expand_angle(&reduced, config, max_order + 2, &mut |_, _| {})?;
    // 100x the largest integration error seen at these tolerances (1.4e-14 on [0, 10]).
    let floor = 1e-12;
    let series_at = |p: &ParameterPoint| -> Result<PointSeries, VerifyError> {
        let exact = p.exact();
        Ok(PointSeries::exact(at_point(&e.vx, &exact)?, at_point(&e.theta, &exact)?, Vec::new()))
    };
    let track_at = |p: &ParameterPoint, eps: f64, times: &[f64]| track_of(simulate_angle(config, p, eps, t_end), times);
    let (rows, fits) =
        compare(points, &ParameterPoint::label, orders, eps_list, t_end, floor, &series_at, &track_at, progress)?;
    Ok(VerifyReport {
        model: None,
        input: "angle",
        mode: None,
        configuration: config.phi0_name().into(),
        t_end,
        eps: eps_list.to_vec(),
        orders: orders.to_vec(),
        accuracy_floor: floor,
        rows,
        fits,
        vanishing_orders: vanishing(&[(&e.vx, &e.theta)], "identically", max_order + 2, "reason: phi -> 2 phi0 - phi (eps -> -eps) maps solutions to mirror images, under which vx is even and theta odd"),
        notes: Vec::new(),
        long_time: Vec::new(),
    })
}

/// The data of the paper's Fig. 5 (α = 0.2, β = 0.5, φ0 = 0, v0 = 0, as in Fig. 2).
#[derive(Clone, Debug, Serialize)]
pub struct Fig5Data {
    /// Amplitude of Figs. 5a, 5b.
    pub eps: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// θ from the integration.
    pub theta_simulated: Vec<f64>,
    /// θ through ε³ (the paper's leading order (17)).
    pub theta_series: Vec<f64>,
    /// v_x from the integration.
    pub vx_simulated: Vec<f64>,
    /// v_x through ε² (the paper's leading order (16)).
    pub vx_series: Vec<f64>,
    /// Fig. 5c: amplitudes.
    pub eps_sweep: Vec<f64>,
    /// Least-squares slope of the simulated v_x over [0, 10π].
    pub mean_acceleration_simulated: Vec<f64>,
    /// a₂ ε².
    pub mean_acceleration_eps2: Vec<f64>,
    /// a₂ ε² + a₄ ε⁴ + a₆ ε⁶ from the engine.
    pub mean_acceleration_order6: Vec<f64>,
}

/// Computes Fig. 5's curves.
pub fn fig5_data(progress: &mut dyn FnMut(usize, usize)) -> Result<Fig5Data, VerifyError> {
    let point = ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (0, 1) };
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    let e = expand_angle(&reduced, Configuration::Zero, 6, &mut |_, _| {})?;
    let exact = point.exact();
    let vx = at_point(&e.vx, &exact)?;
    let theta = at_point(&e.theta, &exact)?;
    let eps = 0.5;
    let sim = simulate_angle(Configuration::Zero, &point, eps, 20.0)?;
    let t: Vec<f64> = (0..=800).map(|i| i as f64 * 0.025).collect();
    let samples: Vec<_> = t.iter().map(|&x| sim.sample(x).expect("inside")).collect();
    let sweep: Vec<f64> = (0..12).map(|i| 0.05 * (20f64).powf(i as f64 / 11.0)).collect();
    let rate = |k: usize| -> f64 {
        let c = twistcar_perturb::mean_rate(&e.vx, k);
        c.eval_rational(&exact).map(|q| twistcar_algebra::rational_to_f64(&q)).unwrap_or(f64::NAN)
    };
    let (a2, a4, a6) = (rate(2), rate(4), rate(6));
    let mut measured = Vec::new();
    for (i, &x) in sweep.iter().enumerate() {
        let run = simulate_angle(Configuration::Zero, &point, x, 10.0 * std::f64::consts::PI)?;
        let s = run.uniform_samples(4001);
        let ts: Vec<f64> = s.iter().map(|p| p.t).collect();
        let vs: Vec<f64> = s.iter().map(|p| p.vx).collect();
        measured.push(twistcar_numeric::least_squares_slope(&ts, &vs));
        progress(i + 1, sweep.len());
    }
    Ok(Fig5Data {
        eps,
        theta_simulated: samples.iter().map(|s| s.theta).collect(),
        theta_series: t.iter().map(|&x| eval(&theta, 3, eps, x, &[])).collect(),
        vx_simulated: samples.iter().map(|s| s.vx).collect(),
        vx_series: t.iter().map(|&x| eval(&vx, 2, eps, x, &[])).collect(),
        t,
        mean_acceleration_simulated: measured,
        mean_acceleration_eps2: sweep.iter().map(|x| a2 * x * x).collect(),
        mean_acceleration_order6: sweep.iter().map(|x| a2 * x * x + a4 * x.powi(4) + a6 * x.powi(6)).collect(),
        eps_sweep: sweep,
    })
}
