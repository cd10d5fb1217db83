//! Driving the full model: initial conditions, integration across input kinks, sampling, summary.

use crate::vehicle::{Coords, Vehicle};
use serde::Serialize;
use twistcar_numeric::least_squares_slope;
use twistcar_numeric::output::message_number;
use twistcar_numeric::{
    integrate, integrate_streaming, DynamicsError, InputSignal, IntegrationError, IntegratorOptions, OdeSystem, Shape,
    SimulationError, Stats, Trajectory,
};

/// What is prescribed.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "input", rename_all = "lowercase")]
pub enum Actuation {
    /// The steering angle φ(t) is given (kinematic input); τ(t) is an output.
    Angle {
        /// φ(t).
        phi: InputSignal,
    },
    /// The steering torque τ(t) is given (mechanical input), with φ(0) and φ̇(0).
    Torque {
        /// τ(t).
        tau: InputSignal,
        /// φ(0).
        phi_initial: f64,
        /// φ̇(0).
        phidot_initial: f64,
    },
}

/// Everything one simulation needs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulationSpec {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The input.
    pub actuation: Actuation,
    /// Initial (x, y, θ) of **p** and the body.
    pub initial_pose: [f64; 3],
    /// Initial ẋ; ẏ(0), θ̇(0) follow from the constraints.
    pub xdot_initial: f64,
    /// Final time (s), > 0.
    pub t_end: f64,
    /// Integrator settings.
    #[serde(skip)]
    pub options: IntegratorOptions,
}

impl SimulationSpec {
    /// The paper's Fig. 2 run: nominal vehicle, φ(t) = 0.6 sin t, q(0) = 0, ẋ(0) = 0.
    pub fn paper_fig2(t_end: f64) -> Self {
        Self {
            vehicle: Vehicle::NOMINAL,
            actuation: Actuation::Angle { phi: InputSignal::sine(0.0, 0.6, 1.0, 0.0) },
            initial_pose: [0.0; 3],
            xdot_initial: 0.0,
            t_end,
            options: IntegratorOptions::default(),
        }
    }
}

/// One instant of a simulated motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// World x of **p** (m).
    pub x: f64,
    /// World y of **p** (m).
    pub y: f64,
    /// Body angle θ (rad).
    pub theta: f64,
    /// Steering angle φ (rad).
    pub phi: f64,
    /// ẋ (m/s).
    pub xdot: f64,
    /// ẏ (m/s).
    pub ydot: f64,
    /// θ̇ (rad/s).
    pub thetadot: f64,
    /// φ̇ (rad/s).
    pub phidot: f64,
    /// Forward speed of **p** in the body frame.
    pub vx: f64,
    /// Lateral speed of **p** in the body frame.
    pub vy: f64,
    /// Steering torque (input or, in angle mode, the torque the input needs).
    pub tau: f64,
    /// |W(q) q̇|, the drift off the constraints.
    pub constraint_residual: f64,
}

impl Sample {
    /// Column names, in [`Sample::values`] order.
    pub const COLUMNS: [&'static str; 13] =
        ["t", "x", "y", "theta", "phi", "xdot", "ydot", "thetadot", "phidot", "vx", "vy", "tau", "constraint_residual"];

    /// The values, in [`Sample::COLUMNS`] order.
    pub fn values(&self) -> [f64; 13] {
        [
            self.t,
            self.x,
            self.y,
            self.theta,
            self.phi,
            self.xdot,
            self.ydot,
            self.thetadot,
            self.phidot,
            self.vx,
            self.vy,
            self.tau,
            self.constraint_residual,
        ]
    }

    /// The generalized coordinates q.
    pub fn q(&self) -> Coords {
        Coords::new(self.x, self.y, self.theta, self.phi)
    }
}

/// The right-hand side of the full model as a first-order system.
struct FullModel<'a> {
    vehicle: Vehicle,
    actuation: &'a Actuation,
    /// A time inside the piece being integrated: which side of a jump the input takes there.
    inside: Option<f64>,
}

impl FullModel<'_> {
    /// Splits a state into (q, q̇); in angle mode φ, φ̇ come from the input.
    fn unpack(&self, t: f64, y: &[f64]) -> (Coords, Coords, f64) {
        match self.actuation {
            Actuation::Angle { phi } => {
                let (p, pd, pdd) = phi.eval(t);
                (Coords::new(y[0], y[1], y[2], p), Coords::new(y[3], y[4], y[5], pd), pdd)
            }
            Actuation::Torque { tau, .. } => {
                let tau = tau.value_within(t, self.inside.unwrap_or(t));
                (Coords::new(y[0], y[1], y[2], y[3]), Coords::new(y[4], y[5], y[6], y[7]), tau)
            }
        }
    }
}

impl FullModel<'_> {
    /// The motion at time t from the state y.
    fn sample(&self, t: f64, y: &[f64]) -> Sample {
        let (q, qd, forcing) = self.unpack(t, y);
        let tau = match self.actuation {
            Actuation::Torque { .. } => forcing,
            Actuation::Angle { .. } => self.vehicle.dynamics_angle(&q, &qd, forcing).map(|d| d.tau).unwrap_or(f64::NAN),
        };
        let (vx, vy) = Vehicle::body_velocity(&q, &qd);
        Sample {
            t,
            x: q[0],
            y: q[1],
            theta: q[2],
            phi: q[3],
            xdot: qd[0],
            ydot: qd[1],
            thetadot: qd[2],
            phidot: qd[3],
            vx,
            vy,
            tau,
            constraint_residual: self.vehicle.constraint_residual(&q, &qd),
        }
    }
}

impl OdeSystem for FullModel<'_> {
    fn dim(&self) -> usize {
        match self.actuation {
            Actuation::Angle { .. } => 6,
            Actuation::Torque { .. } => 8,
        }
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        let (q, qd, forcing) = self.unpack(t, y);
        match self.actuation {
            Actuation::Angle { .. } => {
                let d = self.vehicle.dynamics_angle(&q, &qd, forcing)?;
                dy[..3].copy_from_slice(&[qd[0], qd[1], qd[2]]);
                dy[3..6].copy_from_slice(&[d.qddot[0], d.qddot[1], d.qddot[2]]);
            }
            Actuation::Torque { .. } => {
                let d = self.vehicle.dynamics_torque(&q, &qd, forcing)?;
                dy[..4].copy_from_slice(qd.as_slice());
                dy[4..].copy_from_slice(d.qddot.as_slice());
            }
        }
        Ok(())
    }
}

/// A finished simulation: the spec and its dense trajectory.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// What was simulated.
    pub spec: SimulationSpec,
    /// Dense solution (state (x, y, θ, ẋ, ẏ, θ̇) in angle mode, (q, q̇) in torque mode).
    pub trajectory: Trajectory,
}

/// Runs a simulation, keeping the dense trajectory; `progress` gets the fraction done (0..=1)
/// after each step. Memory grows with the step count: for samples at known times, use
/// [`simulate_samples`].
pub fn simulate(spec: &SimulationSpec, progress: &mut dyn FnMut(f64)) -> Result<Simulation, SimulationError> {
    let mut trajectory: Option<Trajectory> = None;
    drive(spec, &mut |model, a, state, b| {
        let piece = integrate(model, a, state, b, &spec.options, &mut |t| progress(t / spec.t_end))?;
        let y_end = piece.y_end().to_vec();
        match &mut trajectory {
            None => trajectory = Some(piece),
            Some(tr) => tr.append(piece),
        }
        Ok(y_end)
    })?;
    let trajectory = trajectory.ok_or(SimulationError::InvalidParameter("empty time interval".into()))?;
    Ok(Simulation { spec: spec.clone(), trajectory })
}

/// Samples of one run at each of several lists of times, with the work counters.
#[derive(Clone, Debug)]
pub struct SampledRun {
    /// One list of samples per requested list of times, in the order the times were given.
    pub samples: Vec<Vec<Sample>>,
    /// Work counters of the integration.
    pub stats: Stats,
}

/// Runs a simulation in memory independent of the step count: each list in `times` (any order,
/// within [0, t_end]) is sampled from each step's interpolant as the step is taken. The values
/// are those [`Simulation::sample`] gives, bit for bit.
pub fn simulate_samples(
    spec: &SimulationSpec,
    times: &[&[f64]],
    progress: &mut dyn FnMut(f64),
) -> Result<SampledRun, SimulationError> {
    if let Some(t) = times.iter().flat_map(|l| l.iter()).find(|t| !(**t >= 0.0 && **t <= spec.t_end)) {
        return Err(SimulationError::InvalidParameter(format!(
            "time {} is outside [0, {}]",
            message_number(*t),
            message_number(spec.t_end)
        )));
    }
    // All requested times in increasing order, with where each result goes.
    let mut order: Vec<(f64, usize, usize)> =
        times.iter().enumerate().flat_map(|(l, ts)| ts.iter().enumerate().map(move |(i, t)| (*t, l, i))).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut samples: Vec<Vec<Option<Sample>>> = times.iter().map(|ts| vec![None; ts.len()]).collect();
    let mut next = 0;
    let mut stats = Stats::default();
    let mut y = Vec::new();
    let sampler = FullModel { vehicle: spec.vehicle, actuation: &spec.actuation, inside: None };
    drive(spec, &mut |model, a, state, b| {
        let last_piece = b == spec.t_end;
        let (y_end, piece_stats) = integrate_streaming(model, a, state, b, &spec.options, &mut |step, t1, y1| {
            // As Trajectory::eval: the step with the largest start <= t; the end state at t_end.
            let run_end = last_piece && t1 == b;
            while next < order.len() && (order[next].0 < t1 || run_end) {
                let (t, l, i) = order[next];
                if run_end && t == spec.t_end {
                    y = y1.to_vec();
                } else {
                    y.resize(y1.len(), 0.0);
                    step.eval_into(t, &mut y);
                }
                samples[l][i] = Some(sampler.sample(t, &y));
                next += 1;
            }
            progress(t1 / spec.t_end);
        })?;
        stats.steps += piece_stats.steps;
        stats.rejected += piece_stats.rejected;
        stats.rhs_evaluations += piece_stats.rhs_evaluations;
        Ok(y_end)
    })?;
    let samples = samples
        .into_iter()
        .map(|l| l.into_iter().collect::<Option<Vec<Sample>>>())
        .collect::<Option<Vec<_>>>()
        .ok_or(SimulationError::InvalidParameter("a requested time was not reached".into()))?;
    Ok(SampledRun { samples, stats })
}

/// Integrates the model over [a, b] from a state and returns the state at b.
type Piece<'p> = dyn for<'m> FnMut(&mut FullModel<'m>, f64, &[f64], f64) -> Result<Vec<f64>, IntegrationError> + 'p;

/// Checks the spec, then integrates piece by piece between the input's kinks.
fn drive(spec: &SimulationSpec, piece: &mut Piece<'_>) -> Result<(), SimulationError> {
    spec.vehicle.validate().map_err(SimulationError::Dynamics)?;
    let input = match &spec.actuation {
        Actuation::Angle { phi } => phi,
        Actuation::Torque { tau, .. } => tau,
    };
    input.validate().map_err(|e| SimulationError::InvalidParameter(e.to_string()))?;
    if !(spec.t_end.is_finite() && spec.t_end > 0.0) {
        return Err(SimulationError::InvalidParameter(format!(
            "t_end = {} is out of range: need t_end > 0",
            spec.t_end
        )));
    }
    let finite = spec.initial_pose.iter().chain([&spec.xdot_initial]).all(|v| v.is_finite());
    if !finite {
        return Err(SimulationError::InvalidParameter("the initial pose and xdot(0) must be finite".into()));
    }
    spec.options.validate()?;
    let [x0, y0, th0] = spec.initial_pose;
    let v = spec.vehicle;
    let (state0, kinks) = match &spec.actuation {
        Actuation::Angle { phi: InputSignal { shape: Shape::Square { .. }, .. } } => {
            return Err(SimulationError::InvalidParameter(
                "a square wave is a torque input: a prescribed angle cannot jump".into(),
            ));
        }
        Actuation::Angle { phi } => {
            let (p, pd, _) = phi.eval(0.0);
            let q = Coords::new(x0, y0, th0, p);
            let qd = v.consistent_velocity(&q, spec.xdot_initial, pd).map_err(SimulationError::Dynamics)?;
            (vec![x0, y0, th0, qd[0], qd[1], qd[2]], phi.kinks(0.0, spec.t_end))
        }
        Actuation::Torque { tau, phi_initial, phidot_initial } => {
            if !(phi_initial.is_finite() && phidot_initial.is_finite()) {
                return Err(SimulationError::InvalidParameter("phi(0) and phidot(0) must be finite".into()));
            }
            let q = Coords::new(x0, y0, th0, *phi_initial);
            let qd =
                v.consistent_velocity(&q, spec.xdot_initial, *phidot_initial).map_err(SimulationError::Dynamics)?;
            let mut s = q.as_slice().to_vec();
            s.extend_from_slice(qd.as_slice());
            (s, tau.kinks(0.0, spec.t_end))
        }
    };
    let mut model = FullModel { vehicle: v, actuation: &spec.actuation, inside: None };
    let mut bounds = vec![0.0];
    bounds.extend(kinks);
    bounds.push(spec.t_end);
    let mut state = state0;
    for (k, w) in bounds.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        if let (true, Actuation::Angle { phi }) = (k > 0, &spec.actuation) {
            // A corner of the prescribed angle: φ̇ jumps, so the velocities jump by an impulse.
            let q = Coords::new(state[0], state[1], state[2], phi.value(a));
            let qd = Coords::new(state[3], state[4], state[5], phi.eval(a - 1e-12).1);
            let (after, _) = v.velocity_jump(&q, &qd, phi.rate_after(a)).map_err(SimulationError::Dynamics)?;
            state = vec![state[0], state[1], state[2], after[0], after[1], after[2]];
        }
        model.inside = Some(0.5 * (a + b));
        state = piece(&mut model, a, &state, b)?;
    }
    Ok(())
}

impl Simulation {
    /// The motion at time t in [0, t_end], from the dense output.
    pub fn sample(&self, t: f64) -> Option<Sample> {
        let y = self.trajectory.eval(t)?;
        let model = FullModel { vehicle: self.spec.vehicle, actuation: &self.spec.actuation, inside: None };
        Some(model.sample(t, &y))
    }

    /// `n` ≥ 2 samples evenly spaced over [0, t_end].
    pub fn uniform_samples(&self, n: usize) -> Vec<Sample> {
        let n = n.max(2);
        let t_end = self.spec.t_end;
        (0..n).filter_map(|i| self.sample(t_end * i as f64 / (n - 1) as f64)).collect()
    }

    /// Summary over a uniform grid of `n` samples.
    pub fn summary(&self, n: usize) -> Summary {
        Summary::of(&self.uniform_samples(n), self.trajectory.stats)
    }
}

/// Key numbers of a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Least-squares slope of v_x(t) over the run (the paper's Fig. 5c measure).
    pub mean_forward_acceleration: f64,
    /// Accepted integration steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Smallest θ on the grid.
    pub theta_min: f64,
    /// Largest θ on the grid.
    pub theta_max: f64,
    /// Smallest φ on the grid.
    pub phi_min: f64,
    /// Largest φ on the grid.
    pub phi_max: f64,
    /// x(t_end) − x(0).
    pub displacement_x: f64,
    /// y(t_end) − y(0).
    pub displacement_y: f64,
    /// Largest |W q̇| on the sample grid.
    pub max_constraint_residual: f64,
}

impl Summary {
    /// The summary of a run from its uniform samples (at least one) and its work counters.
    pub fn of(samples: &[Sample], stats: Stats) -> Self {
        let ts: Vec<f64> = samples.iter().map(|s| s.t).collect();
        let vx: Vec<f64> = samples.iter().map(|s| s.vx).collect();
        let fold = |f: fn(&Sample) -> f64| {
            samples.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
        };
        let (theta_min, theta_max) = fold(|s| s.theta);
        let (phi_min, phi_max) = fold(|s| s.phi);
        let (first, last) = (samples[0], samples[samples.len() - 1]);
        Summary {
            mean_forward_acceleration: least_squares_slope(&ts, &vx),
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_evaluations: stats.rhs_evaluations,
            theta_min,
            theta_max,
            phi_min,
            phi_max,
            displacement_x: last.x - first.x,
            displacement_y: last.y - first.y,
            max_constraint_residual: samples.iter().map(|s| s.constraint_residual).fold(0.0, f64::max),
        }
    }
}
