//! Simulating any [`MatrixVehicle`]: the initial state from the constraints, DOP853 on the pose
//! and the velocities (and the shapes, under torque input), samples at requested times.

use crate::dynamics_error::DynamicsError;
use crate::input::InputSignal;
use crate::integrator::{integrate_streaming, IntegratorOptions, OdeSystem, Stats};
use crate::matrix_vehicle::{
    accelerations, consistent_velocity, constraint_residual, MatrixVehicle, ShapeForcing, ShapeValue,
};
use crate::output::message_number;
use crate::simulation_error::SimulationError;
use nalgebra::DVector;

/// What drives the shapes.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeInput {
    /// Each shape's angle s_i(t) is prescribed.
    Angles(Vec<InputSignal>),
    /// Each shape's torque τ_i(t) is prescribed, with s(0) and ṡ(0).
    Torques {
        /// τ_i(t).
        torques: Vec<InputSignal>,
        /// s(0).
        shapes_initial: Vec<f64>,
        /// ṡ(0).
        rates_initial: Vec<f64>,
    },
    /// Some shapes driven by torques, the others' angles prescribed (e.g. held: a constant).
    Mixed {
        /// Each shape's drive.
        drives: Vec<ShapeDrive>,
        /// s(0) of the torque-driven shapes (a prescribed one starts where its signal does).
        shapes_initial: Vec<f64>,
        /// ṡ(0) of the torque-driven shapes.
        rates_initial: Vec<f64>,
    },
}

/// What drives one shape in [`ShapeInput::Mixed`].
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeDrive {
    /// Its torque τ(t).
    Torque(InputSignal),
    /// Its angle s(t).
    Angle(InputSignal),
}

impl ShapeDrive {
    /// The signal, torque or angle.
    pub fn signal(&self) -> &InputSignal {
        match self {
            Self::Torque(g) | Self::Angle(g) => g,
        }
    }
}

/// One run of a matrix vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixRunSpec {
    /// The input.
    pub input: ShapeInput,
    /// v_x(0) (ignored where the constraints fix the body velocity from the shape rates: a
    /// principally kinematic vehicle's v_x(0) is what its gait's initial rates give).
    pub vx_initial: f64,
    /// Other initial velocity components fixed by the user (index into v, value).
    pub velocities_initial: Vec<(usize, f64)>,
    /// Final time, > 0.
    pub t_end: f64,
    /// Integrator settings.
    pub options: IntegratorOptions,
}

/// One instant of a matrix vehicle's motion.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixSample {
    /// Time.
    pub t: f64,
    /// World pose (x, y, θ) of the body frame.
    pub pose: [f64; 3],
    /// Body velocity v = (v_x, v_y, θ̇, ṡ…).
    pub velocity: Vec<f64>,
    /// Shapes s.
    pub shapes: Vec<f64>,
    /// Shape torques (input, or what the prescribed angles need).
    pub torques: Vec<f64>,
    /// max |W(s) v|.
    pub constraint_residual: f64,
}

impl MatrixSample {
    /// Column names of [`MatrixSample::values`] for a vehicle: those of a one-shape vehicle's samples,
    /// with each shape's own name (`t, x, y, theta, <s>…, xdot, ydot, thetadot, <s>dot…, vx, vy,
    /// tau (tau_<s>… for several shapes), constraint_residual`).
    pub fn columns(vehicle: &dyn MatrixVehicle) -> Vec<String> {
        let k = vehicle.shape_count();
        let shapes: Vec<String> = (0..k).map(|i| vehicle.shape_name(i)).collect();
        let mut c: Vec<String> = ["t", "x", "y", "theta"].map(String::from).to_vec();
        c.extend(shapes.iter().cloned());
        c.extend(["xdot", "ydot", "thetadot"].map(String::from));
        c.extend(shapes.iter().map(|s| format!("{s}dot")));
        c.extend(["vx", "vy"].map(String::from));
        if k == 1 {
            c.push("tau".into());
        } else {
            c.extend(shapes.iter().map(|s| format!("tau_{s}")));
        }
        c.push("constraint_residual".into());
        c
    }

    /// The values, in [`MatrixSample::columns`] order (world rates from the body velocity).
    pub fn values(&self) -> Vec<f64> {
        let v = &self.velocity;
        let (sin, cos) = self.pose[2].sin_cos();
        let mut out = vec![self.t, self.pose[0], self.pose[1], self.pose[2]];
        out.extend(&self.shapes);
        out.extend([cos * v[0] - sin * v[1], sin * v[0] + cos * v[1], v[2]]);
        out.extend(&v[3..]);
        out.extend([v[0], v[1]]);
        out.extend(&self.torques);
        out.push(self.constraint_residual);
        out
    }
}

/// The samples of a run, in the order of the requested times, with the work done.
#[derive(Clone, Debug)]
pub struct MatrixRun {
    /// One sample per requested time.
    pub samples: Vec<MatrixSample>,
    /// Integrator counters.
    pub stats: Stats,
}

struct System<'a> {
    vehicle: &'a dyn MatrixVehicle,
    input: &'a ShapeInput,
}

impl System<'_> {
    /// (s, v, forcing values) from the state: angles from the input, or from the state.
    fn unpack(&self, t: f64, y: &[f64]) -> (Vec<f64>, DVector<f64>, Vec<ShapeValue>) {
        let k = self.vehicle.shape_count();
        match self.input {
            ShapeInput::Angles(sig) => {
                let e: Vec<(f64, f64, f64)> = sig.iter().map(|g| g.eval(t)).collect();
                let mut v = DVector::zeros(3 + k);
                v.rows_mut(0, 3).copy_from_slice(&y[3..6]);
                for (i, (_, d, _)) in e.iter().enumerate() {
                    v[3 + i] = *d;
                }
                (e.iter().map(|x| x.0).collect(), v, e.iter().map(|x| ShapeValue::Acceleration(x.2)).collect())
            }
            ShapeInput::Torques { torques, .. } => {
                let s = y[3..3 + k].to_vec();
                let v = DVector::from_column_slice(&y[3 + k..]);
                (s, v, torques.iter().map(|g| ShapeValue::Torque(g.value(t))).collect())
            }
            ShapeInput::Mixed { drives, .. } => {
                let mut s = y[3..3 + k].to_vec();
                let mut v = DVector::from_column_slice(&y[3 + k..]);
                let mut f = Vec::with_capacity(k);
                for (l, drive) in drives.iter().enumerate() {
                    f.push(match drive {
                        ShapeDrive::Torque(g) => ShapeValue::Torque(g.value(t)),
                        // A prescribed shape follows its signal exactly, whatever its state holds.
                        ShapeDrive::Angle(g) => {
                            let (angle, rate, acceleration) = g.eval(t);
                            s[l] = angle;
                            v[3 + l] = rate;
                            ShapeValue::Acceleration(acceleration)
                        }
                    });
                }
                (s, v, f)
            }
        }
    }

    fn sample(&self, t: f64, y: &[f64]) -> Result<MatrixSample, DynamicsError> {
        let (s, v, f) = self.unpack(t, y);
        let a = accelerations(self.vehicle, &s, &v, ShapeForcing::Mixed(&f))?;
        let m = self.vehicle.matrices(&s)?;
        Ok(MatrixSample {
            t,
            pose: [y[0], y[1], y[2]],
            velocity: v.as_slice().to_vec(),
            shapes: s,
            torques: a.torques.as_slice().to_vec(),
            constraint_residual: constraint_residual(&m, &v),
        })
    }
}

impl OdeSystem for System<'_> {
    fn dim(&self) -> usize {
        let k = self.vehicle.shape_count();
        match self.input {
            ShapeInput::Angles(_) => 6,
            ShapeInput::Torques { .. } | ShapeInput::Mixed { .. } => 3 + k + 3 + k,
        }
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
        let k = self.vehicle.shape_count();
        let (s, v, f) = self.unpack(t, y);
        let a = accelerations(self.vehicle, &s, &v, ShapeForcing::Mixed(&f))?;
        let (sin, cos) = y[2].sin_cos();
        dy[0] = cos * v[0] - sin * v[1];
        dy[1] = sin * v[0] + cos * v[1];
        dy[2] = v[2];
        match self.input {
            ShapeInput::Angles(_) => dy[3..6].copy_from_slice(&a.vdot.as_slice()[..3]),
            ShapeInput::Torques { .. } | ShapeInput::Mixed { .. } => {
                dy[3..3 + k].copy_from_slice(&v.as_slice()[3..]);
                dy[3 + k..].copy_from_slice(a.vdot.as_slice());
            }
        }
        Ok(())
    }
}

/// Simulates from pose 0, sampling at `times` (any order, within [0, t_end]); memory does not
/// grow with the step count. Inputs must be smooth (no triangle corners).
pub fn simulate_matrix_vehicle(
    vehicle: &dyn MatrixVehicle,
    spec: &MatrixRunSpec,
    times: &[f64],
    progress: &mut dyn FnMut(f64),
) -> Result<MatrixRun, SimulationError> {
    let bad = |m: String| SimulationError::InvalidParameter(m);
    let k = vehicle.shape_count();
    if !(spec.t_end.is_finite() && spec.t_end > 0.0) {
        return Err(bad(format!("t_end = {} is out of range: need t_end > 0", spec.t_end)));
    }
    if let Some(t) = times.iter().find(|t| !(**t >= 0.0 && **t <= spec.t_end)) {
        return Err(bad(format!("time {} is outside [0, {}]", message_number(*t), message_number(spec.t_end))));
    }
    spec.options.validate()?;
    let signals: Vec<&InputSignal> = match &spec.input {
        ShapeInput::Angles(s) => s.iter().collect(),
        ShapeInput::Torques { torques, .. } => torques.iter().collect(),
        ShapeInput::Mixed { drives, .. } => drives.iter().map(ShapeDrive::signal).collect(),
    };
    if signals.len() != k {
        return Err(bad(format!("{} inputs given for {k} shapes", signals.len())));
    }
    for g in signals {
        g.validate().map_err(|e| bad(e.to_string()))?;
        if !g.kinks(0.0, spec.t_end).is_empty() {
            return Err(bad(
                "inputs with corners or jumps (triangle and square waves) are not supported for model files yet".into(),
            ));
        }
    }
    let n = 3 + k;
    let mut given = vec![(0, spec.vx_initial)];
    for &(i, x) in &spec.velocities_initial {
        if i == 0 || i >= n || !x.is_finite() {
            return Err(bad(format!("initial velocity component {i} = {x} is out of range")));
        }
        given.push((i, x));
    }
    let s0: Vec<f64> = match &spec.input {
        ShapeInput::Angles(sig) => {
            for (i, g) in sig.iter().enumerate() {
                given.push((3 + i, g.eval(0.0).1));
            }
            sig.iter().map(|g| g.value(0.0)).collect()
        }
        ShapeInput::Torques { shapes_initial, rates_initial, .. } => {
            if shapes_initial.len() != k || rates_initial.len() != k {
                return Err(bad(format!("initial shapes and rates need {k} values each")));
            }
            for (i, r) in rates_initial.iter().enumerate() {
                given.push((3 + i, *r));
            }
            shapes_initial.clone()
        }
        ShapeInput::Mixed { drives, shapes_initial, rates_initial } => {
            if shapes_initial.len() != k || rates_initial.len() != k {
                return Err(bad(format!("initial shapes and rates need {k} values each")));
            }
            let mut s0 = shapes_initial.clone();
            for (i, drive) in drives.iter().enumerate() {
                let rate = match drive {
                    ShapeDrive::Torque(_) => rates_initial[i],
                    ShapeDrive::Angle(g) => {
                        s0[i] = g.value(0.0);
                        g.eval(0.0).1
                    }
                };
                given.push((3 + i, rate));
            }
            s0
        }
    };
    if given.iter().any(|(_, x)| !x.is_finite()) || s0.iter().any(|x| !x.is_finite()) {
        return Err(bad("initial values must be finite".into()));
    }
    let m0 = vehicle.matrices(&s0).map_err(SimulationError::Dynamics)?;
    // Where the constraints fix the whole body velocity (v_x, v_y, θ̇) from the shape rates (a
    // principally kinematic vehicle away from its singular configurations), v_x(0) is theirs.
    // (At least three rows first: nalgebra's SVD refuses an empty matrix; rows scaled to largest
    // entry 1, so that a row written small is not taken for none.)
    if m0.constraints.nrows() >= 3 && m0.clone().equilibrated().constraints.columns(0, 3).rank(1e-10) == 3 {
        given.retain(|&(i, _)| i != 0);
    }
    let v0 = consistent_velocity(&m0, &given).map_err(SimulationError::Dynamics)?;
    let mut y0 = vec![0.0; 3];
    if let ShapeInput::Torques { .. } | ShapeInput::Mixed { .. } = spec.input {
        y0.extend_from_slice(&s0);
        y0.extend_from_slice(v0.as_slice());
    } else {
        y0.extend_from_slice(&v0.as_slice()[..3]);
    }
    let mut system = System { vehicle, input: &spec.input };
    let mut order: Vec<(f64, usize)> = times.iter().copied().zip(0..).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut states: Vec<Option<Vec<f64>>> = vec![None; times.len()];
    let mut next = 0;
    let mut y = vec![0.0; y0.len()];
    while next < order.len() && order[next].0 == 0.0 {
        states[order[next].1] = Some(y0.clone());
        next += 1;
    }
    let (_, stats) = integrate_streaming(&mut system, 0.0, &y0, spec.t_end, &spec.options, &mut |step, t1, y1| {
        while next < order.len() && (order[next].0 < t1 || t1 == spec.t_end) {
            let (t, i) = order[next];
            if t == t1 {
                y.copy_from_slice(y1);
            } else {
                step.eval_into(t, &mut y);
            }
            states[i] = Some(y.clone());
            next += 1;
        }
        progress(t1 / spec.t_end);
    })?;
    let system = System { vehicle, input: &spec.input };
    let samples = states
        .into_iter()
        .zip(times)
        .map(|(state, &t)| {
            let state = state.ok_or_else(|| bad(format!("time {t} was not reached")))?;
            system.sample(t, &state).map_err(SimulationError::Dynamics)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MatrixRun { samples, stats })
}
