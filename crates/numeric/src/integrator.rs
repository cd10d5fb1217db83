//! An adaptive DOP853 integrator (Dormand–Prince 8(5,3)) with 7th-order dense output.
//!
//! Written here rather than taken from a crate: `ode_solvers` 0.6's DOP853 evaluates its last
//! stages at the wrong times (so it is wrong for non-autonomous systems like ours), and the
//! alternatives pull in a large framework or their own vector types for what is ~300 lines.
//! The tableau is Hairer's; the order is checked by tests on problems with known solutions.

use crate::dop853_tableau::{A, C, D, E3, E5, STAGES, STAGES_EXTENDED};
use crate::dynamics_error::DynamicsError;
use crate::output::message_number;
use std::fmt;

/// A first-order system y' = f(t, y).
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dy`. An `Err` aborts the integration with that message.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError>;
}

/// Settings of one integration.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegratorOptions {
    /// Relative tolerance of the local error, in [1e-15, 1e-1].
    pub rtol: f64,
    /// Absolute tolerance of the local error, > 0.
    pub atol: f64,
    /// Largest number of accepted plus rejected steps before giving up.
    pub max_steps: usize,
    /// Largest step size (∞ for none).
    pub max_step: f64,
    /// Take steps of exactly this size without error control (for order studies).
    pub fixed_step: Option<f64>,
}

impl Default for IntegratorOptions {
    fn default() -> Self {
        Self { rtol: 1e-12, atol: 1e-12, max_steps: 5_000_000, max_step: f64::INFINITY, fixed_step: None }
    }
}

impl IntegratorOptions {
    /// Checks the settings, naming the one that is out of range.
    pub fn validate(&self) -> Result<(), IntegrationError> {
        let bad = |what: &str| Err(IntegrationError::InvalidOptions(what.to_string()));
        if !(self.rtol.is_finite() && (1e-15..=1e-1).contains(&self.rtol)) {
            return bad("rtol must be in [1e-15, 1e-1]");
        }
        if !(self.atol.is_finite() && self.atol > 0.0 && self.atol <= 1.0) {
            return bad("atol must be in (0, 1]");
        }
        if self.max_steps == 0 {
            return bad("max_steps must be positive");
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step must be positive");
        }
        if let Some(h) = self.fixed_step {
            if !(h.is_finite() && h > 0.0) {
                return bad("fixed_step must be positive and finite");
            }
        }
        Ok(())
    }
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrationError {
    /// The settings are unusable.
    InvalidOptions(String),
    /// The step size fell below what f64 can resolve at `t`.
    StepSizeUnderflow {
        /// Where it stopped.
        t: f64,
        /// The step size it needed.
        h: f64,
    },
    /// `max_steps` were taken before reaching the end.
    TooManySteps {
        /// Where it stopped.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// The right-hand side failed (for example a singular constraint system).
    RightHandSide {
        /// Where it failed.
        t: f64,
        /// Why.
        source: DynamicsError,
    },
    /// The state became infinite or NaN.
    NonFinite {
        /// Where.
        t: f64,
    },
    /// The interval is empty or not finite.
    InvalidInterval {
        /// Start.
        t0: f64,
        /// End.
        t_end: f64,
    },
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidOptions(m) => write!(f, "invalid integrator options: {m}"),
            Self::StepSizeUnderflow { t, h } => {
                write!(
                    f,
                    "step size underflow at t = {} (h = {h:e}): the solution is not smooth there",
                    message_number(*t)
                )
            }
            Self::TooManySteps { t, max_steps } => {
                write!(
                    f,
                    "stopped at t = {} after {max_steps} steps: the solution changes faster there than the \
                     tolerances can follow (a very large amplitude, rate or speed?); raise the step limit or loosen rtol",
                    message_number(*t)
                )
            }
            Self::RightHandSide { t, source } => write!(f, "at t = {}: {source}", message_number(*t)),
            Self::NonFinite { t } => write!(f, "the state became non-finite at t = {}", message_number(*t)),
            Self::InvalidInterval { t0, t_end } => {
                write!(f, "invalid time interval [{t0}, {t_end}]: need finite t0 < t_end")
            }
        }
    }
}

impl std::error::Error for IntegrationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::RightHandSide { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Work counters of an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Right-hand-side evaluations, dense output included.
    pub rhs_evaluations: usize,
}

/// One accepted step's interpolant: y(t0 + s h) = y0 + Σ coefficients (Hairer's contd8 form).
#[derive(Clone, Debug)]
pub struct DenseStep {
    t0: f64,
    h: f64,
    y0: Vec<f64>,
    /// 7 rows of `dim` values.
    coeffs: Vec<f64>,
}

impl DenseStep {
    /// Where the step starts.
    pub fn start(&self) -> f64 {
        self.t0
    }
    /// The interpolated state at `t` (meant for t in [start, start + h]).
    pub fn eval_into(&self, t: f64, out: &mut [f64]) {
        let n = self.y0.len();
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        for (i, o) in out.iter_mut().enumerate() {
            let c = |k: usize| self.coeffs[k * n + i];
            // Horner in the alternating factors s, (1-s) of Hairer's contd8.
            let mut y = c(6);
            y = y * s + c(5);
            y = y * s1 + c(4);
            y = y * s + c(3);
            y = y * s1 + c(2);
            y = y * s + c(1);
            y = y * s1 + c(0);
            *o = self.y0[i] + s * y;
        }
    }
}

/// A continuous solution over [t_start, t_end], made of the accepted steps' interpolants.
#[derive(Clone, Debug)]
pub struct Trajectory {
    dim: usize,
    segments: Vec<DenseStep>,
    y_end: Vec<f64>,
    t_end: f64,
    /// Work done to compute it.
    pub stats: Stats,
}

impl Trajectory {
    /// Dimension of the state.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// First time covered.
    pub fn t_start(&self) -> f64 {
        self.segments.first().map_or(self.t_end, |s| s.t0)
    }
    /// Last time covered.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// State at the last time.
    pub fn y_end(&self) -> &[f64] {
        &self.y_end
    }
    /// Start times of the accepted steps (the mesh).
    pub fn mesh(&self) -> impl Iterator<Item = f64> + '_ {
        self.segments.iter().map(|s| s.t0)
    }
    /// The state at `t` from the dense output, or `None` outside [t_start, t_end].
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        let mut out = vec![0.0; self.dim];
        self.eval_into(t, &mut out).then_some(out)
    }
    /// Like [`Trajectory::eval`], writing into `out`; returns false outside the interval.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) -> bool {
        if !(t >= self.t_start() && t <= self.t_end) {
            return false;
        }
        if t == self.t_end {
            out.copy_from_slice(&self.y_end);
            return true;
        }
        // The segment with the largest t0 <= t.
        let idx = self.segments.partition_point(|s| s.t0 <= t).saturating_sub(1);
        self.segments[idx].eval_into(t, out);
        true
    }
    /// Appends a trajectory that starts where this one ends (used across input kinks).
    pub fn append(&mut self, other: Trajectory) {
        self.segments.extend(other.segments);
        self.y_end = other.y_end;
        self.t_end = other.t_end;
        self.stats.steps += other.stats.steps;
        self.stats.rejected += other.stats.rejected;
        self.stats.rhs_evaluations += other.stats.rhs_evaluations;
    }
}

/// Integrates `sys` from (t0, y0) to t_end, keeping every step's interpolant. `progress` is
/// called with t after every accepted step.
pub fn integrate(
    sys: &mut dyn OdeSystem,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opts: &IntegratorOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, IntegrationError> {
    let mut segments = Vec::new();
    let (y_end, stats) = integrate_streaming(sys, t0, y0, t_end, opts, &mut |step, t, _| {
        segments.push(step.clone());
        progress(t);
    })?;
    Ok(Trajectory { dim: y0.len(), segments, y_end, t_end, stats })
}

/// Integrates `sys` from (t0, y0) to t_end in memory independent of the step count: each
/// accepted step is handed to `on_step` with the time and state it ends at, then dropped.
/// Returns the final state and the work counters.
pub fn integrate_streaming(
    sys: &mut dyn OdeSystem,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opts: &IntegratorOptions,
    on_step: &mut dyn FnMut(&DenseStep, f64, &[f64]),
) -> Result<(Vec<f64>, Stats), IntegrationError> {
    opts.validate()?;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(IntegrationError::InvalidInterval { t0, t_end });
    }
    let n = sys.dim();
    assert_eq!(y0.len(), n, "initial state has the wrong dimension");
    if y0.iter().any(|v| !v.is_finite()) {
        return Err(IntegrationError::NonFinite { t: t0 });
    }
    let mut stats = Stats::default();
    let mut k = vec![vec![0.0; n]; STAGES_EXTENDED];
    let mut ytmp = vec![0.0; n];
    let mut y = y0.to_vec();
    let mut y_new = vec![0.0; n];
    let mut t = t0;
    let mut eval = |sys: &mut dyn OdeSystem, stats: &mut Stats, t: f64, y: &[f64], dy: &mut [f64]| {
        stats.rhs_evaluations += 1;
        sys.rhs(t, y, dy).map_err(|source| IntegrationError::RightHandSide { t, source })
    };
    eval(sys, &mut stats, t, &y, &mut k[0])?;
    let mut h = match opts.fixed_step {
        Some(h) => h,
        None => initial_step(sys, t, &y, &k[0].clone(), opts, &mut stats, &mut eval)?,
    }
    .min(opts.max_step);
    let mut reject_streak = false;
    loop {
        if stats.steps + stats.rejected >= opts.max_steps {
            return Err(IntegrationError::TooManySteps { t, max_steps: opts.max_steps });
        }
        // Stretch a step that would end just short of t_end.
        let last = t + h * 1.01 >= t_end;
        if last {
            h = t_end - t;
        }
        if t + h == t || h.abs() < 10.0 * f64::EPSILON * t.abs() {
            return Err(IntegrationError::StepSizeUnderflow { t, h });
        }
        // Stages 1..=11, then y_new, then stage 12 = f(t+h, y_new).
        for s in 1..STAGES {
            for i in 0..n {
                let mut acc = 0.0;
                for (j, kj) in k.iter().enumerate().take(s) {
                    acc += A[s][j] * kj[i];
                }
                ytmp[i] = y[i] + h * acc;
            }
            eval(sys, &mut stats, t + C[s] * h, &ytmp, &mut k[s])?;
        }
        for i in 0..n {
            let mut acc = 0.0;
            for (j, kj) in k.iter().enumerate().take(STAGES) {
                acc += A[12][j] * kj[i];
            }
            y_new[i] = y[i] + h * acc;
        }
        if y_new.iter().any(|v| !v.is_finite()) {
            if opts.fixed_step.is_some() {
                return Err(IntegrationError::NonFinite { t });
            }
            h *= 0.2;
            stats.rejected += 1;
            reject_streak = true;
            continue;
        }
        eval(sys, &mut stats, t + h, &y_new, &mut k[12])?;
        let err = if opts.fixed_step.is_some() { 0.0 } else { error_norm(&k, &y, &y_new, h, opts) };
        if err <= 1.0 {
            // Dense output: three extra stages, then the interpolant's 7 coefficient rows.
            for s in 13..STAGES_EXTENDED {
                for i in 0..n {
                    let mut acc = 0.0;
                    for (j, kj) in k.iter().enumerate().take(s) {
                        acc += A[s][j] * kj[i];
                    }
                    ytmp[i] = y[i] + h * acc;
                }
                eval(sys, &mut stats, t + C[s] * h, &ytmp, &mut k[s])?;
            }
            let mut coeffs = vec![0.0; 7 * n];
            for i in 0..n {
                let dy = y_new[i] - y[i];
                let bspl = h * k[0][i] - dy;
                coeffs[i] = dy;
                coeffs[n + i] = bspl;
                coeffs[2 * n + i] = dy - h * k[12][i] - bspl;
                for (r, drow) in D.iter().enumerate() {
                    let mut acc = 0.0;
                    for (j, kj) in k.iter().enumerate() {
                        acc += drow[j] * kj[i];
                    }
                    coeffs[(3 + r) * n + i] = h * acc;
                }
            }
            let step = DenseStep { t0: t, h, y0: y.clone(), coeffs };
            stats.steps += 1;
            t = if last { t_end } else { t + h };
            std::mem::swap(&mut y, &mut y_new);
            let f_new = k[12].clone();
            k[0].copy_from_slice(&f_new);
            on_step(&step, t, &y);
            if last {
                break;
            }
            if opts.fixed_step.is_none() {
                let mut fac = if err == 0.0 { 10.0 } else { (0.9 * err.powf(-1.0 / 8.0)).min(10.0) };
                if reject_streak {
                    fac = fac.min(1.0);
                }
                h = (h * fac.max(0.2)).min(opts.max_step);
            }
            reject_streak = false;
        } else {
            stats.rejected += 1;
            reject_streak = true;
            h *= (0.9 * err.powf(-1.0 / 8.0)).max(0.2);
        }
    }
    Ok((y, stats))
}

type EvalFn<'a> =
    dyn FnMut(&mut dyn OdeSystem, &mut Stats, f64, &[f64], &mut [f64]) -> Result<(), IntegrationError> + 'a;

/// Hairer's starting-step heuristic (`hinit` of dop853.f).
fn initial_step(
    sys: &mut dyn OdeSystem,
    t: f64,
    y: &[f64],
    f0: &[f64],
    opts: &IntegratorOptions,
    stats: &mut Stats,
    eval: &mut EvalFn<'_>,
) -> Result<f64, IntegrationError> {
    let n = y.len();
    let sc: Vec<f64> = y.iter().map(|v| opts.atol + opts.rtol * v.abs()).collect();
    let rms = |v: &[f64]| (v.iter().zip(&sc).map(|(a, s)| (a / s).powi(2)).sum::<f64>() / n as f64).sqrt();
    let d0 = rms(y);
    let d1 = rms(f0);
    let h0 = if d0 < 1e-10 || d1 < 1e-10 { 1e-6 } else { 0.01 * d0 / d1 };
    let h0 = h0.min(opts.max_step);
    let y1: Vec<f64> = y.iter().zip(f0).map(|(a, b)| a + h0 * b).collect();
    let mut f1 = vec![0.0; n];
    eval(sys, stats, t + h0, &y1, &mut f1)?;
    let diff: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let d2 = rms(&diff) / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(1.0 / 8.0) };
    Ok((100.0 * h0).min(h1).min(opts.max_step))
}

/// Hairer's combined 5th/3rd-order error norm.
fn error_norm(k: &[Vec<f64>], y: &[f64], y_new: &[f64], h: f64, opts: &IntegratorOptions) -> f64 {
    let n = y.len();
    let (mut e5, mut e3) = (0.0, 0.0);
    for i in 0..n {
        let sc = opts.atol + opts.rtol * y[i].abs().max(y_new[i].abs());
        let (mut a5, mut a3) = (0.0, 0.0);
        for (j, kj) in k.iter().enumerate().take(STAGES + 1) {
            a5 += E5[j] * kj[i];
            a3 += E3[j] * kj[i];
        }
        e5 += (a5 / sc).powi(2);
        e3 += (a3 / sc).powi(2);
    }
    if e5 == 0.0 && e3 == 0.0 {
        return 0.0;
    }
    let deno = (e5 + 0.01 * e3).max(1e-300);
    h.abs() * e5 / (deno * n as f64).sqrt()
}
