//! `twistcar gait --amplitude EPS`: the best gait at a finite amplitude. The objective is the
//! ε² search's measure over one period T = 2π at effort 1 (the ε² search's effort, so the two
//! compare): a principally kinematic vehicle's mean velocity x(T)/T in the frame it started in,
//! another vehicle's mean acceleration (v_x(T) − v_x(0))/T from its base state. The search
//! (numeric's simplex) climbs either the order-N series at the gait — expanded exactly at the
//! point, its world motion integrated in floating point (the model) — or the simulation of the
//! full model (brute force); the simulation judges either way, and the series' prediction of
//! the best gait is reported at every order 2..N beside it.

use crate::CliError;
use std::collections::HashMap;
use std::f64::consts::TAU;
use twistcar_algebra::{Rational, Trig};
use twistcar_model::{GeneralReduction, ModelFile};
use twistcar_numeric::{
    maximize_simplex, simulate_matrix_vehicle, InputSignal, IntegratorOptions, MatrixRunSpec, ShapeInput,
    SimplexOptions,
};
use twistcar_perturb::{expand_general_gaits, Gait, MeanMeasure, OperatingAngle};

/// The series' prediction agrees with the simulation where they differ by at most this share.
pub(crate) const AGREEMENT: f64 = 0.01;

/// What the search climbs.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Search {
    /// The order-N series at the gait (an exact expansion per step; the simulation judges).
    Series,
    /// The simulation of the full model (brute force: one integration per step).
    Simulation,
}

/// A gait over the ε² search's basis: coefficient i drives `shapes[i]` with `basis[i]`.
pub(crate) struct FiniteAmplitude<'a> {
    pub model: &'a ModelFile,
    pub moving: &'a GeneralReduction,
    pub point: &'a HashMap<String, Rational>,
    pub s0: OperatingAngle,
    pub basis: &'a [(u32, Trig)],
    pub shapes: &'a [String],
    /// The effort's weights: effort(x) = Σ weights[i] x[i]².
    pub weights: &'a [f64],
    pub eps: f64,
    pub order: usize,
    /// Velocity (x(T)/T) or Acceleration ((v_x(T) − v_x(0))/T).
    pub measure: MeanMeasure,
    /// v_x(0) of the simulation (a kinematic vehicle's comes from its constraints).
    pub vx0: f64,
}

/// One gait's objective, both ways.
#[derive(Clone, Debug)]
pub(crate) struct Judged {
    /// The coefficients at effort 1.
    pub x: Vec<f64>,
    /// The series' mean velocity at orders 2..=N.
    pub predicted: Vec<f64>,
    /// The simulation's.
    pub simulated: f64,
}

impl Judged {
    /// The lowest order whose prediction agrees with the simulation within [`AGREEMENT`].
    pub fn agreement_order(&self) -> Option<usize> {
        let scale = self.simulated.abs().max(f64::MIN_POSITIVE);
        self.predicted.iter().position(|p| (p - self.simulated).abs() <= AGREEMENT * scale).map(|i| i + 2)
    }
}

/// Where the search ended.
pub(crate) struct FiniteOptimum {
    pub start: Judged,
    pub best: Judged,
    pub evaluations: usize,
    pub converged: bool,
}

impl FiniteAmplitude<'_> {
    /// x scaled to effort 1.
    fn normalized(&self, x: &[f64]) -> Vec<f64> {
        let effort: f64 = x.iter().zip(self.weights).map(|(v, w)| w * v * v).sum();
        let scale = if effort > 0.0 { effort.sqrt() } else { 1.0 };
        x.iter().map(|v| v / scale).collect()
    }

    /// The gaits of x (at effort 1): each shape's part with its coefficients as exact decimals
    /// of 10 places; a shape with no part is held.
    pub fn gaits(&self, x: &[f64]) -> Result<Vec<Gait>, CliError> {
        let x = self.normalized(x);
        let mut gaits = Vec::new();
        for shape in &self.model.shapes {
            let terms: Vec<String> = (0..x.len())
                .filter(|&i| self.shapes[i] == *shape && x[i].abs() >= 1e-10)
                .map(|i| {
                    let (n, trig) = self.basis[i];
                    format!("({:.10})*{}({n}*t)", x[i], if trig == Trig::Sin { "sin" } else { "cos" })
                })
                .collect();
            if !terms.is_empty() {
                let gait = Gait::parse(&format!("{shape} = {}", terms.join(" + ")), &self.model.shapes)
                    .map_err(|e| CliError::failed(format!("the gait at {x:?}: {e}")))?;
                gaits.push(gait);
            }
        }
        Ok(gaits)
    }

    /// The series' objective at orders 2..=N from one exact expansion at the point through ε^N:
    /// for the mean velocity the world motion ẋ = v_x cos θ − v_y sin θ integrated over a period
    /// (Simpson, 512 steps) for each truncation; for the mean acceleration v_x's change over it.
    pub fn predicted(&self, x: &[f64]) -> Result<Vec<f64>, CliError> {
        let gaits = self.gaits(x)?;
        let e = expand_general_gaits(self.moving, self.s0, &gaits, self.order, Some(self.point), &mut |_, _| {})
            .map_err(|e| CliError::usage(format!("{}: {e}", self.model.name)))?;
        let at = |s| {
            twistcar_perturb::at_point(s, self.point).map_err(|e| CliError::failed(format!("{}: {e}", self.model.name)))
        };
        let (vx, vy, theta) = (at(&e.vx)?, at(&e.vy)?, at(&e.theta)?);
        if self.measure == MeanMeasure::Acceleration {
            // v_x's change over the period through each order (its periodic parts change by 0).
            let change = |k: usize| {
                vx.coefficients().get(k).map_or(0.0, |c| self.eps.powi(k as i32) * (c.eval_f64(TAU) - c.eval_f64(0.0)))
            };
            let mut sum = change(0) + change(1);
            return Ok((2..=self.order)
                .map(|k| {
                    sum += change(k);
                    sum / TAU
                })
                .collect());
        }
        let steps = 512;
        let h = TAU / steps as f64;
        // Each order's part at each node, so every truncation is a partial sum.
        let parts = |s: &twistcar_algebra::EpsSeries<twistcar_algebra::PoissonSeries<Rational>>, t: f64| -> Vec<f64> {
            let mut power = 1.0;
            (0..=self.order)
                .map(|k| {
                    let v = s.coefficients().get(k).map_or(0.0, |c| power * c.eval_f64(t));
                    power *= self.eps;
                    v
                })
                .collect()
        };
        let mut integrals = vec![0.0; self.order + 1];
        for i in 0..=steps {
            let t = i as f64 * h;
            let w = if i == 0 || i == steps {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let (a, b, c) = (parts(&vx, t), parts(&vy, t), parts(&theta, t));
            let (mut u, mut v, mut th) = (0.0, 0.0, 0.0);
            for m in 0..=self.order {
                u += a[m];
                v += b[m];
                th += c[m];
                integrals[m] += w * (u * th.cos() - v * th.sin());
            }
        }
        Ok(integrals[2..].iter().map(|s| s * h / 3.0 / TAU).collect())
    }

    /// The simulation's objective (the full model from v_x(0) = vx0, or for a kinematic vehicle
    /// from the velocities its constraints give for the gait's initial rates).
    pub fn simulated(&self, x: &[f64]) -> Result<f64, CliError> {
        let gaits = self.gaits(x)?;
        let vehicle = twistcar_verify::FileVehicle::new(self.model, self.point)
            .map_err(|e| CliError::usage(format!("{}: {e}", self.model.name)))?;
        let signals = self
            .model
            .shapes
            .iter()
            .enumerate()
            .map(|(i, shape)| {
                let offset = if i == 0 { self.s0.radians() } else { 0.0 };
                match gaits.iter().find(|g| g.shape == *shape) {
                    Some(g) => twistcar_verify::gait_signal(g, offset, self.eps, 1.0),
                    None => InputSignal::constant(offset),
                }
            })
            .collect();
        let options = IntegratorOptions { rtol: 1e-10, atol: 1e-12, ..Default::default() };
        let spec = MatrixRunSpec {
            input: ShapeInput::Angles(signals),
            vx_initial: self.vx0,
            velocities_initial: Vec::new(),
            t_end: TAU,
            options,
        };
        let run = simulate_matrix_vehicle(&vehicle, &spec, &[0.0, TAU], &mut |_| {})
            .map_err(|e| CliError::failed(format!("{}: {e}", self.model.name)))?;
        let (start, end) = (&run.samples[0], &run.samples[1]);
        Ok(match self.measure {
            MeanMeasure::Acceleration => (end.velocity[0] - start.velocity[0]) / TAU,
            _ => end.pose[0] / TAU,
        })
    }

    /// Both ways, at effort 1.
    pub fn judge(&self, x: &[f64]) -> Result<Judged, CliError> {
        Ok(Judged { x: self.normalized(x), predicted: self.predicted(x)?, simulated: self.simulated(x)? })
    }

    /// The search from `x0` (the ε² optimum), climbing `search`, at most `evaluations` steps.
    pub fn optimize(
        &self,
        x0: &[f64],
        search: Search,
        evaluations: usize,
        progress: &mut dyn FnMut(usize),
    ) -> Result<FiniteOptimum, CliError> {
        let mut count = 0;
        let mut objective = |x: &[f64]| -> Result<f64, CliError> {
            count += 1;
            progress(count);
            match search {
                Search::Series => Ok(*self.predicted(x)?.last().unwrap_or(&f64::NAN)),
                Search::Simulation => self.simulated(x),
            }
        };
        let options = SimplexOptions { step: 0.2, tolerance: 1e-7, max_evaluations: evaluations };
        let found = maximize_simplex(&mut objective, &self.normalized(x0), options)?;
        Ok(FiniteOptimum {
            start: self.judge(x0)?,
            best: self.judge(&found.argument)?,
            evaluations: found.evaluations,
            converged: found.converged,
        })
    }
}
