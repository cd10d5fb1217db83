//! The built-in twistcar under the steering torque: the comparison window, the full and steady
//! series against the dedicated simulator, and the long-time checks of the averaged dynamics.

use crate::{fig7_data, fig8_data, track_of, ParameterPoint};
use std::collections::HashMap;
use twistcar_algebra::Ring;
use twistcar_numeric::{InputSignal, IntegratorOptions};
use twistcar_paper_vehicle::{simulate, Actuation, Simulation, SimulationSpec, Vehicle};
use twistcar_perturb::{at_point, expand_torque_at, Configuration, TorqueMode};
use twistcar_verify::{compare, eval, vanishing, Exact, LongTimeCheck, PointSeries, VerifyError, VerifyReport};

/// The steady series of order N from rest once the transient has decayed (the paper's α = 0.2,
/// β = 0.5, v0 = 3; slowest transient e^{−4.8t}; t in [5, 5 + 2π]): the error slope of φ in ε
/// against the one derived from the series: the first order where the full series without its
/// decayed terms differs from the steady one (the transient's integral shifts v, which the steady
/// convention cannot carry).
pub fn steady_after_transient(order: usize) -> Result<LongTimeCheck, VerifyError> {
    let p = ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (3, 1) };
    let exact = p.exact();
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    let expand = |mode| {
        expand_torque_at(&reduced, Configuration::Zero, mode, order + 2, &exact, &mut |_, _| {})
            .map_err(VerifyError::from)
    };
    let (steady, full) = (expand(TorqueMode::Steady)?, expand(TorqueMode::Full)?);
    let s: Exact = at_point(&steady.phi, &exact)?;
    let f: Exact = at_point(&full.phi, &exact)?;
    let predicted = (0..=order + 2)
        .find(|&k| {
            let persistent = f.coeff(k).without_exponentials();
            if k <= order {
                !persistent.sub(&s.coeff(k)).is_zero()
            } else {
                !persistent.is_zero()
            }
        })
        .unwrap_or(order + 3);
    let eps_list = [0.005, 0.01, 0.02];
    let (t0, t1) = (5.0, 5.0 + std::f64::consts::TAU);
    let mut points = Vec::new();
    for &eps in &eps_list {
        let sim = simulate_torque(Configuration::Zero, &p, eps, t1)?;
        let mut err = 0.0f64;
        for i in 0..=400 {
            let t = t0 + (t1 - t0) * i as f64 / 400.0;
            let got = sim.sample(t).ok_or_else(|| VerifyError::Request("sample outside the run".into()))?.phi;
            err = err.max((got - eval(&s, order, eps, t, &[])).abs());
        }
        points.push((eps.ln(), err.ln()));
    }
    let (x, y): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
    let slope = twistcar_numeric::least_squares_slope(&x, &y);
    Ok(LongTimeCheck::new(
        format!(
            "steady phi of order {order} from rest after the transient, t in [5, 11.3], error slope in eps = 0.005..0.02 (alpha=1/5, beta=1/2, v0=3)"
        ),
        predicted as f64,
        slope,
        0.3,
    ))
}

/// The steady series after the transient ([`steady_after_transient`] at N = 3), then the averaged
/// dynamics (30)–(31) and the long-time laws against long integrations, as in Figs. 7a and 8: v̄(t) from (31) against the moving average of the extrema of v (relative RMS
/// over t > 50, predicted 0), and the decay exponents fitted to the peaks of |φ| and of
/// |θ − mean| over t in [300, 3000] against the derived −2/5 and −1/5.
pub fn long_time_torque() -> Result<Vec<LongTimeCheck>, VerifyError> {
    let f7 = fig7_data()?;
    let f8 = fig8_data(3000.0)?;
    Ok(vec![
        steady_after_transient(3)?,
        LongTimeCheck::new(
            format!(
                "vbar(t) of (31) vs moving average of the extrema of v, relative RMS over t in [50, 400] (alpha=1/5, beta=1/2, eps={}, vbar0={})",
                f7.eps, f7.vbar0
            ),
            0.0,
            f7.vbar_relative_rms,
            0.02,
        ),
        LongTimeCheck::new(
            format!(
                "decay exponent of the peaks of |phi| over t in [300, 3000] (eps={}, vbar0={})",
                f8.eps, f8.vbar0
            ),
            f8.phi_exponent,
            f8.phi_fitted,
            0.03,
        ),
        LongTimeCheck::new(
            format!(
                "decay exponent of the half-jumps of theta over t in [300, 3000] (eps={}, vbar0={})",
                f8.eps, f8.vbar0
            ),
            f8.theta_exponent,
            f8.theta_fitted,
            0.03,
        ),
    ])
}

/// Simulates the nondimensional vehicle under τ = ε sin t from φ(0) = φ0, u(0) = 0, v(0) = v0.
pub fn simulate_torque(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
) -> Result<Simulation, VerifyError> {
    let (a, v0) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.v0));
    simulate_torque_from(config, point, eps, t_end, TorqueStart::from_rest(config, a, v0))
}

/// The initial state of a torque simulation, θ(0) = 0: φ(0) − φ0, φ̇(0) and v_x(0) (with the
/// constraints, they fix v(0) and u(0)).
#[derive(Clone, Copy, Debug)]
pub struct TorqueStart {
    /// φ(0) − φ0.
    pub phi: f64,
    /// φ̇(0).
    pub phidot: f64,
    /// v_x(0).
    pub vx: f64,
}

impl TorqueStart {
    /// The full torque series' start: φ(0) = φ0, u(0) = 0, v(0) = v0, so v_x(0) = (cos φ0 − α) v0.
    pub fn from_rest(config: Configuration, alpha: f64, v0: f64) -> Self {
        Self { phi: 0.0, phidot: 0.0, vx: (config.phi0().cos() - alpha) * v0 }
    }
}

/// Simulates the nondimensional vehicle under τ = ε sin t from a given initial state.
pub fn simulate_torque_from(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
    start: TorqueStart,
) -> Result<Simulation, VerifyError> {
    let (a, b) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.beta));
    let options = IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() };
    simulate(&torque_spec(config, [a, b], eps, t_end, start, options), &mut |_| {}).map_err(VerifyError::from)
}

/// The run the torque input's series describe: the nondimensional vehicle at (α, β) under
/// τ = ε sin t from pose 0 and the given start.
pub fn torque_spec(
    config: Configuration,
    [alpha, beta]: [f64; 2],
    eps: f64,
    t_end: f64,
    start: TorqueStart,
    options: IntegratorOptions,
) -> SimulationSpec {
    SimulationSpec {
        vehicle: Vehicle::nondimensional(alpha, beta),
        actuation: Actuation::Torque {
            tau: InputSignal::sine(0.0, eps, 1.0, 0.0),
            phi_initial: config.phi0() + start.phi,
            phidot_initial: start.phidot,
        },
        initial_pose: [0.0; 3],
        xdot_initial: start.vx,
        t_end,
        options,
    }
}

/// The window [0, T] of the torque comparison: T = 4 where φ0 is stable; where an eigenvalue μ of (28)
/// is positive (φ0 = π), the order-k terms grow like e^{kμt}, so the series is asymptotic only while
/// ε e^{μt} stays small, and T = min(4, 2.4 / max μ) over the points (e^{μT} ≈ 11).
///
/// Returns T and, when it was cut, a sentence saying why.
pub fn torque_window(config: Configuration, points: &[ParameterPoint]) -> Result<(f64, Option<String>), VerifyError> {
    const STABLE_T_END: f64 = 4.0;
    const UNSTABLE_GROWTH: f64 = 2.4;
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    let lin = twistcar_perturb::linearize(&reduced, config)?;
    let mut fastest: Option<(f64, String)> = None;
    for p in points {
        for l in &lin.eigenvalues {
            let mu = twistcar_algebra::rational_to_f64(&l.eval_rational(&p.exact())?);
            if mu > 0.0 && fastest.as_ref().is_none_or(|(m, _)| mu > *m) {
                fastest = Some((mu, p.label()));
            }
        }
    }
    Ok(match fastest {
        Some((mu, at)) if UNSTABLE_GROWTH / mu < STABLE_T_END => {
            let t = UNSTABLE_GROWTH / mu;
            let why = format!(
                "phi0 = {} is unstable under torque (eigenvalue mu = {mu:.4} at {at}): the window is cut to T = {t:.4}, where e^(mu T) = {:.0}",
                config.phi0_name(),
                UNSTABLE_GROWTH.exp()
            );
            (t, Some(why))
        }
        _ => (STABLE_T_END, None),
    })
}

/// Runs the comparison for the torque input.
///
/// - [`TorqueMode::Full`]: the series with its transients, from rest (φ(0) = φ0, u(0) = 0, v(0) = v0),
///   must converge at the rate of the first omitted nonzero order from t = 0.
/// - [`TorqueMode::Steady`]: the transient-free series is an exact solution of its own initial state,
///   so the simulation starts there (φ(0), φ̇(0), v_x(0) from the steady series through two orders
///   past the largest checked, which excites transients only beyond the orders that are fitted) and
///   the same convergence rates must follow. Started from rest instead, the decayed transient leaves
///   shifts the steady series cannot know (see the notes of the report).
pub fn verify_torque(
    config: Configuration,
    mode: TorqueMode,
    points: &[ParameterPoint],
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<VerifyReport, VerifyError> {
    let max_order = orders.iter().copied().max().unwrap_or(1);
    let reduced = twistcar_model::reduce(&twistcar_shipped::twistcar())?;
    // Expanded at each point with exact constants (milliseconds where the symbolic full series
    // takes minutes), two orders past the largest checked, to know which omitted orders vanish.
    let mut expansions = HashMap::new();
    for p in points {
        let e = expand_torque_at(&reduced, config, mode, max_order + 2, &p.exact(), &mut |_, _| {})?;
        expansions.insert(p.label(), e);
    }
    let expansion = |p: &ParameterPoint| {
        expansions.get(&p.label()).ok_or_else(|| VerifyError::Request(format!("no expansion at {p:?}")))
    };
    let floor = 1e-10;
    let series_at = |p: &ParameterPoint| -> Result<PointSeries, VerifyError> {
        let e = expansion(p)?;
        let exact = p.exact();
        let rates = e
            .linearization
            .eigenvalues
            .iter()
            .map(|l| Ok(twistcar_algebra::rational_to_f64(&l.eval_rational(&exact)?)))
            .collect::<Result<_, VerifyError>>()?;
        Ok(PointSeries::exact(at_point(&e.vx, &exact)?, at_point(&e.theta, &exact)?, rates))
    };
    let simulate_at = |p: &ParameterPoint, eps: f64| -> Result<Simulation, VerifyError> {
        match mode {
            TorqueMode::Full => simulate_torque(config, p, eps, t_end),
            TorqueMode::Steady => {
                let e = expansion(p)?;
                let exact = p.exact();
                let phi = at_point(&e.phi, &exact)?;
                let vx = at_point(&e.vx, &exact)?;
                let phidot = phi.map(|c| c.derivative());
                let at0 = |s: &Exact| eval(s, max_order + 2, eps, 0.0, &[]);
                let start = TorqueStart { phi: at0(&phi), phidot: at0(&phidot), vx: at0(&vx) };
                simulate_torque_from(config, p, eps, t_end, start)
            }
        }
    };
    let track_at = |p: &ParameterPoint, eps: f64, times: &[f64]| track_of(simulate_at(p, eps), times);
    let (rows, fits) =
        compare(points, &ParameterPoint::label, orders, eps_list, t_end, floor, &series_at, &track_at, progress)?;
    let notes = match mode {
        TorqueMode::Full => Vec::new(),
        TorqueMode::Steady => vec![format!(
            "the simulation starts on the steady solution: phi(0), phidot(0), vx(0) from the steady series through eps^{}; \
             from rest, the transient's integral would shift v and theta by amounts the steady series does not carry",
            max_order + 2
        )],
    };
    Ok(VerifyReport {
        model: None,
        input: "torque",
        mode: Some(mode.name()),
        configuration: config.phi0_name().into(),
        t_end,
        eps: eps_list.to_vec(),
        orders: orders.to_vec(),
        accuracy_floor: floor,
        rows,
        fits,
        vanishing_orders: vanishing(
            &expansions.values().map(|e| (&e.vx, &e.theta)).collect::<Vec<_>>(),
            "at every point checked",
            max_order + 2,
            "reason: tau -> -tau (eps -> -eps) maps solutions to mirror images, under which vx is even and theta odd",
        ),
        notes,
        long_time: Vec::new(),
    })
}
