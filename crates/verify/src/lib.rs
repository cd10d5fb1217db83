//! # twistcar-verify
//!
//! Independent evidence for the expansions: the series of `twistcar-perturb`, evaluated exactly
//! at a parameter point, against the numeric crate's integration of the full dimensional model
//! (constraints, singular mass matrix, 6×6 solve — no shared derivation). Reports the maximum
//! error over a time window for a grid of ε, the fitted log-log slope, and the slope the series
//! predicts: the first omitted order whose coefficient does not vanish (found by expanding
//! further, not assumed).
//!
//! It owns the comparison and its report; it must not derive anything itself.

#![warn(missing_docs)]

mod error;
mod file_vehicle;
mod model_check;
mod torque_figures;

pub use error::VerifyError;
pub use file_vehicle::FileVehicle;
pub use model_check::{verify_model_angle, ModelPoint, ModelReduction};
pub use torque_figures::{fig6_data, fig7_data, fig8_data, Fig6Data, Fig7Data, Fig8Data};

use serde::Serialize;
use std::collections::HashMap;
use twistcar_algebra::{rational, EpsSeries, PoissonSeries, Rational, Ring};
use twistcar_numeric::{simulate, Actuation, InputSignal, IntegratorOptions, Simulation, SimulationSpec, Vehicle};
use twistcar_perturb::{at_point, expand_angle, expand_torque_at, AngleExpansion, Configuration, TorqueMode};

/// A parameter point, exact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterPoint {
    /// α as (numerator, denominator).
    pub alpha: (i64, i64),
    /// β as (numerator, denominator).
    pub beta: (i64, i64),
    /// The reduced speed v0 as (numerator, denominator).
    pub v0: (i64, i64),
}

impl ParameterPoint {
    pub(crate) fn exact(&self) -> HashMap<String, Rational> {
        [
            ("alpha".to_string(), rational(self.alpha.0, self.alpha.1)),
            ("beta".to_string(), rational(self.beta.0, self.beta.1)),
            ("v0".to_string(), rational(self.v0.0, self.v0.1)),
        ]
        .into()
    }
    fn f(x: (i64, i64)) -> f64 {
        x.0 as f64 / x.1 as f64
    }
    /// `alpha=1/5,beta=1/2,v0=1/2`.
    pub fn label(&self) -> String {
        let s = |x: (i64, i64)| if x.1 == 1 { x.0.to_string() } else { format!("{}/{}", x.0, x.1) };
        format!("alpha={},beta={},v0={}", s(self.alpha), s(self.beta), s(self.v0))
    }
}

/// The three default points (the paper's α = 0.2, β = 0.5 among them).
pub fn default_points() -> Vec<ParameterPoint> {
    vec![
        ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (1, 2) },
        ParameterPoint { alpha: (3, 10), beta: (2, 5), v0: (1, 1) },
        ParameterPoint { alpha: (1, 2), beta: (1, 4), v0: (1, 5) },
    ]
}

/// One error measurement.
#[derive(Clone, Debug, Serialize)]
pub struct ErrorRow {
    /// The parameter point's label.
    pub point: String,
    /// The order N of the series.
    pub order: usize,
    /// The input amplitude ε.
    pub eps: f64,
    /// max |v_x series − simulation| over the window.
    pub error_vx: f64,
    /// max |θ series − simulation| over the window.
    pub error_theta: f64,
}

/// Fitted against predicted scaling for one (point, order, quantity).
#[derive(Clone, Debug, Serialize)]
pub struct SlopeFit {
    /// The parameter point's label.
    pub point: String,
    /// The order N of the series.
    pub order: usize,
    /// "vx" or "theta".
    pub quantity: &'static str,
    /// First omitted order with a nonzero coefficient at this point.
    pub predicted: usize,
    /// Least-squares slope of log error vs log ε, over the ε where the error is above the
    /// integration's accuracy; `None` when fewer than two such ε remain.
    pub fitted: Option<f64>,
    /// How many ε entered the fit.
    pub points_fitted: usize,
    /// |fitted − predicted| ≤ tolerance; false when nothing could be fitted (nothing shown).
    pub agrees: bool,
}

/// The whole comparison.
#[derive(Clone, Debug, Serialize)]
pub struct VerifyReport {
    /// The model file's name, for a model other than the built-in twistcar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// "angle" or "torque".
    pub input: &'static str,
    /// "full" or "steady" for the torque input.
    pub mode: Option<&'static str>,
    /// φ0: "0" or "pi".
    pub configuration: &'static str,
    /// End of the comparison window [0, t_end].
    pub t_end: f64,
    /// The amplitudes simulated.
    pub eps: Vec<f64>,
    /// The orders N checked.
    pub orders: Vec<usize>,
    /// Errors below this are at the integrator's accuracy and are not fitted.
    pub accuracy_floor: f64,
    /// Every error measured.
    pub rows: Vec<ErrorRow>,
    /// The fitted slopes against the predicted ones.
    pub fits: Vec<SlopeFit>,
    /// Why some orders vanish (derived from the series).
    pub vanishing_orders: Vec<String>,
    /// Anything else the reader needs to trust the window (e.g. why it was cut).
    pub notes: Vec<String>,
    /// The averaged slow dynamics against long runs (torque input about φ0 = 0); empty otherwise.
    pub long_time: Vec<LongTimeCheck>,
}

/// One long-time prediction of the averaged dynamics against a long integration.
#[derive(Clone, Debug, Serialize)]
pub struct LongTimeCheck {
    /// What is compared, with the run's parameters.
    pub what: String,
    /// The averaged dynamics' prediction.
    pub predicted: f64,
    /// What the long integration gives.
    pub measured: f64,
    /// |measured − predicted| allowed.
    pub tolerance: f64,
    /// Whether |measured − predicted| ≤ tolerance.
    pub agrees: bool,
}

impl LongTimeCheck {
    fn new(what: String, predicted: f64, measured: f64, tolerance: f64) -> Self {
        let agrees = measured.is_finite() && (measured - predicted).abs() <= tolerance;
        Self { what, predicted, measured, tolerance, agrees }
    }
}

/// The steady series of order N from rest once the transient has decayed (the paper's α = 0.2,
/// β = 0.5, v0 = 3; slowest transient e^{−4.8t}; t in [5, 5 + 2π]): the error slope of φ in ε
/// against the one derived from the series: the first order where the full series without its
/// decayed terms differs from the steady one (the transient's integral shifts v, which the steady
/// convention cannot carry).
pub fn steady_after_transient(order: usize) -> Result<LongTimeCheck, VerifyError> {
    let p = ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (3, 1) };
    let exact = p.exact();
    let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())?;
    let expand = |mode| {
        expand_torque_at(&reduced, Configuration::Twistcar, mode, order + 2, &exact, &mut |_, _| {})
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
        let sim = simulate_torque(Configuration::Twistcar, &p, eps, t1)?;
        let mut err = 0.0f64;
        for i in 0..=400 {
            let t = t0 + (t1 - t0) * i as f64 / 400.0;
            let got = sim.sample(t).ok_or_else(|| VerifyError::Request("sample outside the run".into()))?.phi;
            err = err.max((got - eval(&s, order, eps, t, [0.0; 2])).abs());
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

pub(crate) fn eval(s: &EpsSeries<PoissonSeries<Rational>>, order: usize, eps: f64, t: f64, rates: [f64; 2]) -> f64 {
    s.coefficients()
        .iter()
        .take(order + 1)
        .enumerate()
        .map(|(k, c)| c.eval_f64_with_rates(t, rates) * eps.powi(k as i32))
        .sum()
}

/// Simulates the nondimensional vehicle (m = 1, l = 1, ω = 1) under φ = φ0 + ε sin t with v(0) = v0.
pub fn simulate_angle(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
) -> Result<Simulation, VerifyError> {
    let (a, b, v0) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.beta), ParameterPoint::f(point.v0));
    let phi0 = config.phi0();
    let spec = SimulationSpec {
        vehicle: Vehicle::nondimensional(a, b),
        actuation: Actuation::Angle { phi: InputSignal::sine(phi0, eps, 1.0, 0.0) },
        initial_pose: [0.0; 3],
        // v(0) = v0 and u(0) = φ̇(0)/h_u: v_x(0) = (cos φ0 − α) v0 since sin φ0 = 0.
        xdot_initial: (phi0.cos() - a) * v0,
        t_end,
        options: IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() },
    };
    simulate(&spec, &mut |_| {}).map_err(VerifyError::from)
}

pub(crate) type Exact = EpsSeries<PoissonSeries<Rational>>;

/// The series of one parameter point: v_x, θ, and the basis rates of exponential factors.
pub(crate) struct PointSeries {
    pub(crate) vx: Exact,
    pub(crate) theta: Exact,
    pub(crate) rates: [f64; 2],
}

/// (v_x, θ) of a simulation at requested times.
pub(crate) type Track = Vec<(f64, f64)>;

/// How a point's simulation at an amplitude is sampled at given times.
pub(crate) type TrackFn<'a, P> = dyn Fn(&P, f64, &[f64]) -> Result<Track, VerifyError> + 'a;

/// (v_x, θ) of a dedicated-simulator run at `times`.
fn track_of(sim: Result<Simulation, VerifyError>, times: &[f64]) -> Result<Track, VerifyError> {
    let sim = sim?;
    times
        .iter()
        .map(|&t| {
            sim.sample(t)
                .map(|s| (s.vx, s.theta))
                .ok_or_else(|| VerifyError::Request(format!("t = {t} is outside the simulated window")))
        })
        .collect()
}

/// Errors and fits for every point, order and ε.
#[allow(clippy::too_many_arguments)]
pub(crate) fn compare<P>(
    points: &[P],
    label: &dyn Fn(&P) -> String,
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    floor: f64,
    series_at: &dyn Fn(&P) -> Result<PointSeries, VerifyError>,
    track_at: &TrackFn<'_, P>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<(Vec<ErrorRow>, Vec<SlopeFit>), VerifyError> {
    let times: Vec<f64> = (0..=400).map(|i| t_end * i as f64 / 400.0).collect();
    let max_order = orders.iter().copied().max().unwrap_or(1);
    let mut rows = Vec::new();
    let mut fits = Vec::new();
    let total = points.len() * eps_list.len();
    let mut done = 0;
    for p in points {
        let ps = series_at(p)?;
        let sims: Vec<Track> = eps_list
            .iter()
            .map(|&eps| {
                let s = track_at(p, eps, &times);
                done += 1;
                progress(done, total);
                s
            })
            .collect::<Result<_, _>>()?;
        for &n in orders {
            let mut errs = (Vec::new(), Vec::new());
            for (sim, &eps) in sims.iter().zip(eps_list) {
                let (mut ex, mut et) = (0.0f64, 0.0f64);
                for (&t, &(vx, theta)) in times.iter().zip(sim) {
                    ex = ex.max((vx - eval(&ps.vx, n, eps, t, ps.rates)).abs());
                    et = et.max((theta - eval(&ps.theta, n, eps, t, ps.rates)).abs());
                }
                rows.push(ErrorRow { point: label(p), order: n, eps, error_vx: ex, error_theta: et });
                errs.0.push(ex);
                errs.1.push(et);
            }
            for (quantity, series, err) in [("vx", &ps.vx, &errs.0), ("theta", &ps.theta, &errs.1)] {
                let predicted = (n + 1..=max_order + 2).find(|k| !series.coeff(*k).is_zero()).unwrap_or(max_order + 3);
                let used: Vec<(f64, f64)> = eps_list
                    .iter()
                    .zip(err.iter())
                    .filter(|(_, e)| **e > floor)
                    .map(|(x, e)| (x.ln(), e.ln()))
                    .collect();
                let fitted = (used.len() >= 2).then(|| {
                    let (x, y): (Vec<f64>, Vec<f64>) = used.iter().copied().unzip();
                    twistcar_numeric::least_squares_slope(&x, &y)
                });
                // Nothing fitted is nothing shown: such a row never agrees.
                let agrees = fitted.is_some_and(|s| (s - predicted as f64).abs() <= 0.5);
                fits.push(SlopeFit {
                    point: label(p),
                    order: n,
                    quantity,
                    predicted,
                    fitted,
                    points_fitted: used.len(),
                    agrees,
                });
            }
        }
    }
    Ok((rows, fits))
}

/// The orders at which v_x, θ vanish in every one of `series` (one pair, symbolic: "identically";
/// one pair per parameter point: "at every point checked"), and why.
pub(crate) fn vanishing(
    series: &[(&twistcar_perturb::Series, &twistcar_perturb::Series)],
    scope: &str,
    upto: usize,
    reason: &str,
) -> Vec<String> {
    let orders = |theta: bool| {
        let zero = |s: &(&twistcar_perturb::Series, &twistcar_perturb::Series), k| {
            if theta { s.1 } else { s.0 }.coeff(k).is_zero()
        };
        (0..=upto).filter(|&k| series.iter().all(|s| zero(s, k))).collect::<Vec<_>>()
    };
    vec![
        format!("vx vanishes {scope} at orders {:?}", orders(false)),
        format!("theta vanishes {scope} at orders {:?}", orders(true)),
        reason.to_string(),
    ]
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
    let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())?;
    // Two orders beyond the largest, to know which omitted orders vanish.
    let e: AngleExpansion = expand_angle(&reduced, config, max_order + 2, &mut |_, _| {})?;
    // 100x the largest integration error seen at these tolerances (1.4e-14 on [0, 10]).
    let floor = 1e-12;
    let series_at = |p: &ParameterPoint| -> Result<PointSeries, VerifyError> {
        let exact = p.exact();
        Ok(PointSeries { vx: at_point(&e.vx, &exact)?, theta: at_point(&e.theta, &exact)?, rates: [0.0, 0.0] })
    };
    let track_at = |p: &ParameterPoint, eps: f64, times: &[f64]| track_of(simulate_angle(config, p, eps, t_end), times);
    let (rows, fits) =
        compare(points, &ParameterPoint::label, orders, eps_list, t_end, floor, &series_at, &track_at, progress)?;
    Ok(VerifyReport {
        model: None,
        input: "angle",
        mode: None,
        configuration: config.phi0_name(),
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

/// Simulates the nondimensional vehicle under τ = ε sin t from φ(0) = φ0, u(0) = 0, v(0) = v0.
pub fn simulate_torque(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
) -> Result<Simulation, VerifyError> {
    let (a, v0) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.v0));
    let start = TorqueStart { phi: 0.0, phidot: 0.0, vx: (config.phi0().cos() - a) * v0 };
    simulate_torque_from(config, point, eps, t_end, start)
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

/// Simulates the nondimensional vehicle under τ = ε sin t from a given initial state.
pub fn simulate_torque_from(
    config: Configuration,
    point: &ParameterPoint,
    eps: f64,
    t_end: f64,
    start: TorqueStart,
) -> Result<Simulation, VerifyError> {
    let (a, b) = (ParameterPoint::f(point.alpha), ParameterPoint::f(point.beta));
    let spec = SimulationSpec {
        vehicle: Vehicle::nondimensional(a, b),
        actuation: Actuation::Torque {
            tau: InputSignal::sine(0.0, eps, 1.0, 0.0),
            phi_initial: config.phi0() + start.phi,
            phidot_initial: start.phidot,
        },
        initial_pose: [0.0; 3],
        xdot_initial: start.vx,
        t_end,
        options: IntegratorOptions { rtol: 1e-13, atol: 1e-15, ..Default::default() },
    };
    simulate(&spec, &mut |_| {}).map_err(VerifyError::from)
}

/// The default points of the torque comparison (the forcing is 1/(αβ)² times the input).
pub fn default_torque_points() -> Vec<ParameterPoint> {
    vec![
        ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (1, 1) },
        ParameterPoint { alpha: (3, 10), beta: (2, 5), v0: (1, 2) },
    ]
}

/// The window [0, T] of the torque comparison: T = 4 where φ0 is stable; where an eigenvalue μ of (28)
/// is positive (φ0 = π), the order-k terms grow like e^{kμt}, so the series is asymptotic only while
/// ε e^{μt} stays small, and T = min(4, 2.4 / max μ) over the points (e^{μT} ≈ 11).
///
/// Returns T and, when it was cut, a sentence saying why.
pub fn torque_window(config: Configuration, points: &[ParameterPoint]) -> Result<(f64, Option<String>), VerifyError> {
    const STABLE_T_END: f64 = 4.0;
    const UNSTABLE_GROWTH: f64 = 2.4;
    let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())?;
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
    let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())?;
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
        let mut rates = [0.0; 2];
        for (r, l) in rates.iter_mut().zip(&e.linearization.eigenvalues) {
            *r = twistcar_algebra::rational_to_f64(&l.eval_rational(&exact)?);
        }
        Ok(PointSeries { vx: at_point(&e.vx, &exact)?, theta: at_point(&e.theta, &exact)?, rates })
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
                let at0 = |s: &Exact| eval(s, max_order + 2, eps, 0.0, [0.0; 2]);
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
        configuration: config.phi0_name(),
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

impl VerifyReport {
    /// " of <model>" for a model file's report, else nothing (the built-in twistcar's titles stay).
    fn model_title(&self) -> String {
        self.model.as_ref().map(|m| format!(" of {m}")).unwrap_or_default()
    }

    /// Whether every fitted slope and long-time check agrees with its prediction.
    pub fn all_agree(&self) -> bool {
        self.fits.iter().all(|f| f.agrees) && self.long_time.iter().all(|c| c.agrees)
    }

    /// A Markdown report: slope table, then the error table.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# Series vs integration{} ({} input, phi0 = {}, t in [0, {}])\n\nErrors are max |series - simulation| over the window; slopes are fitted on the eps with error > {:e} (the integration's accuracy).\n\n",
            self.model_title(),
            self.input,
            self.configuration,
            self.t_end,
            self.accuracy_floor
        );
        for v in self.vanishing_orders.iter().chain(&self.notes) {
            out.push_str(&format!("- {v}\n"));
        }
        out.push_str("\n| point | N | quantity | predicted slope | fitted slope | eps fitted | agrees |\n|---|---|---|---|---|---|---|\n");
        for f in &self.fits {
            let fitted = f.fitted.map_or("below accuracy".to_string(), |s| format!("{s:.2}"));
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                f.point,
                f.order,
                f.quantity,
                f.predicted,
                fitted,
                f.points_fitted,
                if f.agrees { "yes" } else { "NO" }
            ));
        }
        if !self.long_time.is_empty() {
            out.push_str("\n| long-time check | predicted | measured | tolerance | agrees |\n|---|---|---|---|---|\n");
            for c in &self.long_time {
                out.push_str(&format!(
                    "| {} | {:.4} | {:.4} | {} | {} |\n",
                    c.what.replace('|', "\\|"),
                    c.predicted,
                    c.measured,
                    c.tolerance,
                    if c.agrees { "yes" } else { "NO" }
                ));
            }
        }
        out.push_str("\n| point | N | eps | error vx | error theta |\n|---|---|---|---|---|\n");
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {} | {} | {:.3e} | {:.3e} |\n",
                r.point, r.order, r.eps, r.error_vx, r.error_theta
            ));
        }
        out
    }

    /// Plain text (the same tables, fixed-width).
    pub fn text(&self) -> String {
        let mut out = format!(
            "series vs integration{}, {} input, phi0 = {}, t in [0, {}]\n",
            self.model_title(),
            self.input,
            self.configuration,
            self.t_end
        );
        let width = self.fits.iter().map(|f| f.point.len()).max().unwrap_or(0).max(32);
        for v in self.vanishing_orders.iter().chain(&self.notes) {
            out.push_str(&format!("  {v}\n"));
        }
        out.push_str(&format!(
            "{:<width$} {:>2} {:>6} {:>9} {:>14} {:>6}\n",
            "point", "N", "qty", "predicted", "fitted", "agrees"
        ));
        for f in &self.fits {
            let fitted = f.fitted.map_or("below-accuracy".to_string(), |s| format!("{s:.2}"));
            out.push_str(&format!(
                "{:<width$} {:>2} {:>6} {:>9} {:>14} {:>6}\n",
                f.point,
                f.order,
                f.quantity,
                f.predicted,
                fitted,
                if f.agrees { "yes" } else { "NO" }
            ));
        }
        for c in &self.long_time {
            out.push_str(&format!(
                "long time: {}: predicted {:.4}, measured {:.4} (tolerance {}) {}\n",
                c.what,
                c.predicted,
                c.measured,
                c.tolerance,
                if c.agrees { "yes" } else { "NO" }
            ));
        }
        out
    }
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
    let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())?;
    let e = expand_angle(&reduced, Configuration::Twistcar, 6, &mut |_, _| {})?;
    let exact = point.exact();
    let vx = at_point(&e.vx, &exact)?;
    let theta = at_point(&e.theta, &exact)?;
    let eps = 0.5;
    let sim = simulate_angle(Configuration::Twistcar, &point, eps, 20.0)?;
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
        let run = simulate_angle(Configuration::Twistcar, &point, x, 10.0 * std::f64::consts::PI)?;
        let s = run.uniform_samples(4001);
        let ts: Vec<f64> = s.iter().map(|p| p.t).collect();
        let vs: Vec<f64> = s.iter().map(|p| p.vx).collect();
        measured.push(twistcar_numeric::least_squares_slope(&ts, &vs));
        progress(i + 1, sweep.len());
    }
    Ok(Fig5Data {
        eps,
        theta_simulated: samples.iter().map(|s| s.theta).collect(),
        theta_series: t.iter().map(|&x| eval(&theta, 3, eps, x, [0.0, 0.0])).collect(),
        vx_simulated: samples.iter().map(|s| s.vx).collect(),
        vx_series: t.iter().map(|&x| eval(&vx, 2, eps, x, [0.0, 0.0])).collect(),
        t,
        mean_acceleration_simulated: measured,
        mean_acceleration_eps2: sweep.iter().map(|x| a2 * x * x).collect(),
        mean_acceleration_order6: sweep.iter().map(|x| a2 * x * x + a4 * x.powi(4) + a6 * x.powi(6)).collect(),
        eps_sweep: sweep,
    })
}
