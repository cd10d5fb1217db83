//! What a sweep evaluates: a generated solution, or a simulation started as the series start.

use twistcar_numeric::IntegratorOptions;
use twistcar_perturb::Configuration;
use twistcar_solutions::{angle_rr, angle_tc, torque_full_tc, torque_tc};

/// A generated closed-form solution (a module of `twistcar-solutions`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solution {
    /// `angle_tc`: φ = ε sin t, φ0 = 0, through ε⁸.
    AngleTwistcar,
    /// `angle_rr`: φ = π + ε sin t, through ε⁸.
    AngleRollerRacer,
    /// `torque_tc`: τ = ε sin t about φ0 = 0, steady solution, through ε⁴.
    TorqueSteady,
    /// `torque_full_tc`: τ = ε sin t from rest at φ0 = 0, transients included, through ε³.
    TorqueFull,
}

/// (v_x, v_y, θ, φ − φ0) at (ε, t) for one parameter point.
pub(crate) type Evaluator = Box<dyn Fn(f64, f64) -> [f64; 4] + Send + Sync>;

impl Solution {
    /// The module's name.
    pub fn module(self) -> &'static str {
        match self {
            Self::AngleTwistcar => "angle_tc",
            Self::AngleRollerRacer => "angle_rr",
            Self::TorqueSteady => "torque_tc",
            Self::TorqueFull => "torque_full_tc",
        }
    }

    /// The module's coefficients at a parameter point, as an evaluator; the module's domain
    /// error (a vanishing factor, a parameter that is not finite) as text.
    pub(crate) fn at(self, [a, b, v0]: [f64; 3]) -> Result<Evaluator, String> {
        macro_rules! evaluator {
            ($m:ident) => {{
                let c = $m::coefficients(a, b, v0).map_err(|e| e.to_string())?;
                Box::new(move |eps: f64, t: f64| [c.vx(eps, t), c.vy(eps, t), c.theta(eps, t), c.phi(eps, t)])
                    as Evaluator
            }};
        }
        Ok(match self {
            Self::AngleTwistcar => evaluator!(angle_tc),
            Self::AngleRollerRacer => evaluator!(angle_rr),
            Self::TorqueSteady => evaluator!(torque_tc),
            Self::TorqueFull => evaluator!(torque_full_tc),
        })
    }
}

/// The simulated input, as the series it is compared with start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SimulatedInput {
    /// φ = φ0 + ε sin t from the reduced speed v0.
    Angle(Configuration),
    /// τ = ε sin t from rest at φ0 with the reduced speed v0 (what the full torque series describe).
    Torque(Configuration),
}

/// What a sweep evaluates.
#[derive(Clone, Debug)]
pub enum Source {
    /// A generated solution: each parameter point's coefficients once, then every (ε, t).
    Series(Solution),
    /// One simulation of the full constrained equations per (α, β, v0, ε), sampled at every t.
    Simulation {
        /// The input.
        input: SimulatedInput,
        /// Integrator tolerances.
        options: IntegratorOptions,
    },
}
