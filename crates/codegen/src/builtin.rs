//! Expansions of a model in the paper's (v, u) form as modules: which input, operating angle and
//! order (the model's reduction is the caller's: the checked-in set is the default vehicle's).

use crate::{CodegenError, Module, ModuleSpec, SpecSeries};
use twistcar_model::ReducedEquations;
use twistcar_perturb::{expand_angle, expand_torque, Configuration, Series, TorqueMode, V0};

/// Which expansion a module holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// φ = φ0 + ε sin t.
    Angle,
    /// τ = ε sin t, steady solution.
    TorqueSteady,
    /// τ = ε sin t from rest (φ(0) = φ0, u(0) = 0, v(0) = v0), transients e^{(aμ1 + bμ2)t} included.
    TorqueFull,
}

/// An expansion to generate code from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Source {
    /// Which input.
    pub input: Input,
    /// The operating angle.
    pub configuration: Configuration,
    /// The order of ε.
    pub order: usize,
}

impl Source {
    /// The angle expansion about φ0 = 0.
    pub fn angle_tc(order: usize) -> Self {
        Self { input: Input::Angle, configuration: Configuration::Zero, order }
    }
    /// Module name: `angle_tc`, `angle_rr`, `torque_tc`, `torque_rr`, `torque_full_tc`,
    /// `torque_full_rr` (the paper's names of the two configurations, φ0 = 0 and π, kept: they
    /// are file names others import).
    pub fn module_name(&self) -> String {
        let i = match self.input {
            Input::Angle => "angle",
            Input::TorqueSteady => "torque",
            Input::TorqueFull => "torque_full",
        };
        let c = match self.configuration {
            Configuration::Zero => "tc",
            Configuration::Pi => "rr",
        };
        format!("{i}_{c}")
    }
    /// Builds the language-neutral module of `reduced`'s expansion (runs it); its title names
    /// the model.
    pub fn module(&self, reduced: &ReducedEquations, command: &str) -> Result<Module, CodegenError> {
        let vehicle = capitalized(&reduced.model_name);
        let err = |e: &dyn std::fmt::Display| CodegenError(e.to_string());
        let mut rates = None;
        let (title, quantities): (String, Vec<(&'static str, &'static str, Series)>) = match self.input {
            Input::Angle => {
                let e = expand_angle(reduced, self.configuration, self.order, &mut |_, _| {}).map_err(|e| err(&e))?;
                let title = format!(
                    "{vehicle} under the steering angle phi = {} + eps sin t: closed-form series through eps^{}.",
                    self.configuration.phi0_name(),
                    self.order
                );
                (
                    title,
                    quantities([e.v, e.u, e.theta, e.vx, e.vy, e.phi, e.tau], "Steering torque tau the motion needs"),
                )
            }
            Input::TorqueSteady | Input::TorqueFull => {
                let mode = if self.input == Input::TorqueFull { TorqueMode::Full } else { TorqueMode::Steady };
                let e = expand_torque(reduced, self.configuration, mode, self.order, &mut |_, _| {})
                    .map_err(|e| err(&e))?;
                let title = match mode {
                    TorqueMode::Steady => format!(
                        "{vehicle} under the steering torque tau = eps sin t about phi0 = {}: steady (transient-free) series through eps^{}.",
                        self.configuration.phi0_name(),
                        self.order
                    ),
                    TorqueMode::Full => format!(
                        "{vehicle} under the steering torque tau = eps sin t from rest at phi0 = {}: full series (transients exp(mu t) included) through eps^{}.",
                        self.configuration.phi0_name(),
                        self.order
                    ),
                };
                if mode == TorqueMode::Full {
                    rates = Some(e.linearization.eigenvalues.to_vec());
                }
                (title, quantities([e.v, e.u, e.theta, e.vx, e.vy, e.phi, e.tau], "Steering torque tau (the input)"))
            }
        };
        let phi0 = self.configuration.phi0();
        Module::new(ModuleSpec {
            name: self.module_name(),
            title,
            command: command.to_string(),
            order: self.order,
            phi0: Some(phi0),
            parameters: reduced.parameters.iter().cloned().chain([V0.to_string()]).collect(),
            quantities: quantities.iter().map(|(n, d, s)| (*n, *d, SpecSeries::Poisson(s))).collect(),
            rates,
            derived: Vec::new(),
            oscillating: None,
        })
    }
}

/// "Sleigh" of "sleigh": a title's first word.
fn capitalized(name: &str) -> String {
    let mut chars = name.chars();
    chars.next().map(|c| c.to_uppercase().chain(chars).collect()).unwrap_or_default()
}

/// The paper form's quantities (v, u, θ, v_x, v_y, φ, τ) with their descriptions, τ's as given.
fn quantities(series: [Series; 7], tau: &'static str) -> Vec<(&'static str, &'static str, Series)> {
    let names = [
        ("v", "Reduced forward speed v"),
        ("u", "Reduced steering rate u"),
        ("theta", "Body angle theta"),
        ("vx", "Body-frame forward velocity v_x"),
        ("vy", "Body-frame lateral velocity v_y"),
        ("phi", "Steering angle phi - phi0"),
        ("tau", tau),
    ];
    names.into_iter().zip(series).map(|((n, d), s)| (n, d, s)).collect()
}
