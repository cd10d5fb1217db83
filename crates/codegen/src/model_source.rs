//! A model file's expansion (angle or torque input) as a module: the coefficients are functions of the
//! model's own parameters (those not fixed by a point) and of its initial speed, and the
//! quantities carry the model's shape name.
//!
//! Models of the paper's form (one shape, two constraints, no damping) go through the paper's
//! reduction, as `expand --model` does, and keep its reduced coordinates v, u and speed v0;
//! every other model goes through the general reduction from its initial forward speed vx0.

use crate::ir::{CodegenError, Module, ModuleSpec, Oscillating, SpecSeries};
use std::collections::HashMap;
use twistcar_algebra::{EpsSeries, PoissonSeries, Rational, RationalFunction};
use twistcar_model::ModelFile;
use twistcar_perturb::{
    waveform_text, ExpansionAngle, Gait, InitialValues, Input, OperatingAngle, Problem, ProblemError, Route, Series,
    Solution, TorqueMode, HALF_ANGLE_TANGENT, SQRT_D, V0, VX0,
};

/// A model's expansion to generate code from.
#[derive(Clone, Debug)]
pub struct ModelSource<'a> {
    /// The vehicle.
    pub model: &'a ModelFile,
    /// The driven shape's operating angle s0: exact, or symbolic (the coefficients then take
    /// T0 = tan(s0/2) as an argument, so any angle but π is one call away).
    pub operating_angle: ExpansionAngle,
    /// Highest order of ε.
    pub order: usize,
    /// Keep the transients exp(μ t) of a damped model (else its steady part).
    pub full: bool,
    /// Values fixed before generating (parameters, the initial speed); the rest stay arguments.
    pub point: HashMap<String, Rational>,
    /// The shapes' motions, one gait each, where they are not the first shape's ε sin t (always
    /// through the general reduction; several shapes through the one with every shape moving).
    pub gaits: Vec<Gait>,
    /// The torque is the input (`gaits` is then empty): τ = ε sin t on the first shape, or
    /// `torques`.
    pub torque: bool,
    /// With `torque`: the torques' waveforms, one per shape (the shapes without one held), where
    /// they are not ε sin t on the first shape (always through the general reduction).
    pub torques: Vec<Gait>,
}

impl ModelSource<'_> {
    /// The expansion problem this module is generated from (its point fixed where it gives
    /// values).
    pub fn problem(&self) -> Problem {
        let input = if self.torque { Input::Torque } else { Input::Angle };
        let mut problem = Problem::new(self.model.clone(), input, self.order);
        problem.waveforms = if self.torque { self.torques.clone() } else { self.gaits.clone() };
        problem.operating_angle = self.operating_angle;
        problem.mode = if self.full { TorqueMode::Full } else { TorqueMode::Steady };
        problem.point = (!self.point.is_empty()).then(|| self.point.clone());
        problem
    }

    /// Whether the model takes the paper's reduction (and its speed v0) rather than the general one
    /// (vx0): paper-form models under the sine input about 0 or π ([`Route::of`]).
    pub fn paper_form(&self) -> bool {
        let waveforms = if self.torque { &self.torques } else { &self.gaits };
        Route::of(self.model, waveforms, self.operating_angle, &InitialValues::none()) == Route::Paper
    }

    /// The initial-speed name of this model's expansion: v0 (paper form) or vx0.
    pub fn speed_name(&self) -> &'static str {
        if self.paper_form() {
            V0
        } else {
            VX0
        }
    }

    /// Module name: the model's name as an identifier, `_angle` or `_torque`, `_gait` under a gait
    /// other than the sine, `_full` for the transients, and the operating angle where it is not 0:
    /// `_pi`, `_pi_2`, `_minus_pi_2`, `_atan2_4_3`, `_atan2_m4_3`, `_symbolic`; e.g. `twistcar_inertia_angle`,
    /// `twistcar_dissipative_angle_full_pi`, `twistcar_angle_gait`, `sleigh_oscillator_torque_full`.
    pub fn module_name(&self) -> String {
        let stem: String = self
            .model
            .name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
            .collect();
        let stem = if stem.starts_with(|c: char| c.is_ascii_alphabetic()) { stem } else { format!("model_{stem}") };
        let full = if self.full { "_full" } else { "" };
        let gait = if self.gaits.is_empty() && self.torques.is_empty() { "" } else { "_gait" };
        let s0 = angle_suffix(self.operating_angle);
        let input = if self.torque { "torque" } else { "angle" };
        format!("{stem}_{input}{gait}{full}{s0}")
    }

    /// `s0 + ` before the input's ε term, or nothing about 0.
    fn offset_text(&self) -> String {
        match self.operating_angle {
            ExpansionAngle::Exact(a) if a == OperatingAngle::ZERO => String::new(),
            ExpansionAngle::Exact(a) => format!("{a} + "),
            ExpansionAngle::Symbolic => format!("{} + ", self.s0_text()),
        }
    }

    /// The operating angle as the module's text names it.
    fn s0_text(&self) -> String {
        match self.operating_angle {
            ExpansionAngle::Exact(a) => a.to_string(),
            ExpansionAngle::Symbolic => format!("2 atan({HALF_ANGLE_TANGENT})"),
        }
    }

    /// Runs the expansion and builds the module.
    pub fn module(&self, command: &str) -> Result<Module, CodegenError> {
        let model = self.model;
        let err = |e: &dyn std::fmt::Display| CodegenError(format!("{}: {e}", model.name));
        let speed = self.speed_name();
        let symbolic = self.operating_angle == ExpansionAngle::Symbolic;
        let angle_parameter = symbolic.then(|| HALF_ANGLE_TANGENT.to_string());
        // The paper's v0 may be given as the forward speed vx0 (converted by the plan).
        let forward_speed = (speed == V0).then_some(VX0);
        for name in self.point.keys() {
            if name != speed
                && Some(name.as_str()) != forward_speed
                && !model.parameters.contains(name)
                && angle_parameter.as_ref() != Some(name)
            {
                return Err(err(&format!(
                    "no parameter {name} (the model's are {}, and {speed}{})",
                    model.parameters.join(", "),
                    if symbolic { format!(", {HALF_ANGLE_TANGENT}") } else { String::new() }
                )));
            }
        }
        if self.paper_form() && self.full && !self.torque {
            return Err(err(&"the angle input of an undamped model has no transients: generate it without full"));
        }
        let problem_error = |e| match e {
            // The general expansion's message, prefixed here as everywhere in this module.
            ProblemError::General { source, .. } => err(&source),
            e => err(&e),
        };
        let problem = self.problem();
        let plan = problem.plan().map_err(problem_error)?;
        // The values fixed: the point's, with v0 beside a given vx0 on the paper's route.
        let point = plan.point().cloned().unwrap_or_default();
        let parameters: Vec<String> = model
            .parameters
            .iter()
            .cloned()
            .chain([speed.to_string()])
            .chain(angle_parameter)
            .filter(|p| !point.contains_key(p))
            .collect();
        let shape = &model.shapes[0];
        let motion_of =
            |s: &str| self.gaits.iter().find(|g| g.shape == s).map(|g| format!("({})", waveform_text(&g.waveform)));
        let first_only = self.gaits.iter().all(|g| g.shape == *shape);
        let motion = motion_of(shape).unwrap_or_else(|| if first_only { "sin t".into() } else { "0".into() });
        let shape_description = format!("Driven shape angle {shape} - {shape}0 = eps {motion}");
        let mut rates = None;
        let mut sqrt_of: Option<Rational> = None;
        let torque_of = |s: &str| self.torques.iter().find(|g| g.shape == s);
        let torque_description = match (self.torques.is_empty(), torque_of(shape)) {
            (false, None) => format!("Torque tau on {shape} holding it"),
            _ => format!("Torque tau on {shape} (the input)"),
        };
        let expansion = plan.expand(&mut |_, _| {}).map_err(problem_error)?;
        let quantities: Vec<(String, String, Series)> = match expansion.solution {
            Solution::Torque(e) => {
                let e = *e;
                if self.full {
                    rates = Some(e.linearization.eigenvalues.to_vec());
                }
                paper_quantities(
                    [e.v, e.u, e.theta, e.vx, e.vy],
                    (shape, format!("Shape angle {shape} - {shape}0"), e.phi),
                    (torque_description, e.tau),
                )
            }
            Solution::Angle(e) => {
                let e = *e;
                paper_quantities(
                    [e.v, e.u, e.theta, e.vx, e.vy],
                    (shape, shape_description, e.phi),
                    (format!("Torque tau on {shape} the motion needs"), e.tau),
                )
            }
            Solution::General(e) => {
                let e = *e;
                if self.full && e.has_transients() {
                    rates = Some(e.rates.clone());
                }
                sqrt_of = e.sqrt_of.clone();
                vec![
                    ("vx".into(), "Body-frame forward velocity v_x".into(), e.vx),
                    ("vy".into(), "Body-frame lateral velocity v_y".into(), e.vy),
                    ("theta".into(), "Body angle theta".into(), e.theta),
                    ("thetadot".into(), "Body rotation rate thetadot".into(), e.thetadot),
                    (
                        shape.clone(),
                        if self.torque { format!("Shape angle {shape} - {shape}0") } else { shape_description },
                        e.phi.clone(),
                    ),
                ]
                .into_iter()
                .chain(e.other_shapes.iter().map(|(s, series)| {
                    let description = match (self.torque, torque_of(s)) {
                        (true, Some(_)) => format!("Shape angle {s} (torque-driven)"),
                        (true, None) => format!("Shape angle {s} (held at 0)"),
                        (false, _) => {
                            format!("Driven shape angle {s} = eps {}", motion_of(s).unwrap_or_else(|| "0".into()))
                        }
                    };
                    (s.clone(), description, series.clone())
                }))
                .chain([(
                    "tau".into(),
                    if self.torque { torque_description } else { format!("Torque tau on {shape} the motion needs") },
                    e.tau,
                )])
                .chain(e.other_torques.iter().map(|(s, series)| {
                    let description = match (torque_of(s), self.torque) {
                        (Some(_), _) => format!("Torque tau_{s} on {s} (the input)"),
                        (None, true) => format!("Torque tau_{s} on {s} holding it"),
                        (None, false) => format!("Torque tau_{s} on {s} its gait needs"),
                    };
                    (format!("tau_{s}"), description, series.clone())
                }))
                .collect()
            }
        };
        // Values the expansion kept symbolic (the paper's v0, say) are substituted now.
        let at = |s: &Series| -> Result<Series, CodegenError> {
            let coeffs = s
                .coefficients()
                .iter()
                .map(|ts| ts.try_map(|c: &RationalFunction| c.partial_eval(&point)))
                .collect::<Result<Vec<PoissonSeries<RationalFunction>>, _>>()
                .map_err(|e| err(&e))?;
            Ok(EpsSeries::new(coeffs, s.order()))
        };
        let quantities: Vec<(String, String, Series)> =
            quantities.into_iter().map(|(n, d, s)| Ok((n, d, at(&s)?))).collect::<Result<_, CodegenError>>()?;
        let mut rates: Option<Vec<RationalFunction>> = match rates {
            Some(mu) => Some(mu.iter().map(|m| m.partial_eval(&point).map_err(|e| err(&e))).collect::<Result<_, _>>()?),
            None => None,
        };
        // Complex rates (D < 0): the series in real forms, the rates collapsed to their real
        // parts (σ in the pair's first slot), ω a constant of each entry point.
        let complex = match (&sqrt_of, &rates) {
            (Some(d), Some(mu)) if num_traits::Signed::is_negative(d) => {
                Some(twistcar_perturb::ComplexRates::of(mu, d).map_err(|e| err(&e))?)
            }
            _ => None,
        };
        let real_forms: Vec<twistcar_perturb::RealSeries> = match &complex {
            Some(pair) => {
                quantities.iter().map(|(_, _, s)| pair.real_forms(s).map_err(|e| err(&e))).collect::<Result<_, _>>()?
            }
            None => Vec::new(),
        };
        if let Some(pair) = &complex {
            rates = Some(pair.collapsed_real_parts().into_iter().map(RationalFunction::constant).collect());
        }
        let fixed = if point.is_empty() {
            String::new()
        } else {
            let mut p: Vec<String> = point.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            p.sort();
            format!(" at {}", p.join(", "))
        };
        let input = if self.torque && !self.torques.is_empty() {
            let each: Vec<String> = self
                .torques
                .iter()
                .map(|g| {
                    let name = if g.shape == *shape { "tau".to_string() } else { format!("tau_{}", g.shape) };
                    format!("{name} = eps ({}) on {}", waveform_text(&g.waveform), g.shape)
                })
                .collect();
            format!(
                "the torque inputs {} about {shape}0 = {} (shapes without one held)",
                each.join(", "),
                self.s0_text()
            )
        } else if self.torque {
            format!("the torque input tau = eps sin t on {shape} about {shape}0 = {}", self.s0_text())
        } else if !first_only || self.gaits.len() > 1 {
            let each: Vec<String> = self
                .gaits
                .iter()
                .map(|g| {
                    let s0 = if g.shape == *shape { self.offset_text() } else { String::new() };
                    format!("{} = {s0}eps ({})", g.shape, waveform_text(&g.waveform))
                })
                .collect();
            format!("the shape inputs {}", each.join(", "))
        } else {
            format!("the shape input {shape} = {}eps {motion}", self.offset_text())
        };
        // Where the module does not hold: the denominators' factors that vanish inside the
        // parameters' domains or at a speed 0 (its functions refuse such arguments).
        let conditions = twistcar_perturb::conditions(
            quantities.iter().flat_map(|(_, _, s)| s.coefficients().iter().flat_map(|p| p.terms().map(|(_, c)| c))),
            &model.domains,
            &[V0, VX0, HALF_ANGLE_TANGENT],
        );
        let singular = if conditions.is_empty() {
            String::new()
        } else {
            let zeros: Vec<String> = conditions.iter().map(|c| format!("{} = 0", c.factor)).collect();
            format!(
                " Not defined where {} (factors of the coefficients' denominators that vanish inside the parameters' \
                 domains or at a speed 0): the functions refuse those arguments.",
                zeros.join(", ")
            )
        };
        let irrational = match (&sqrt_of, &complex) {
            (Some(_), Some(pair)) => format!(
                " The transient rates are complex here, sigma +- i omega with sigma = {} and omega = {}: the series \
                 are in real forms exp(sigma t) cos(omega t), exp(sigma t) sin(omega t), with omega a constant each \
                 entry point defines once (correctly rounded).",
                pair.sigma,
                pair.omega_expression()
            ),
            (Some(d), None) => format!(
                " The transient rates are irrational here: the coefficients are exact in Q(sqrtD), sqrtD = sqrt({d}), \
                 which each entry point defines once (correctly rounded)."
            ),
            _ => String::new(),
        };
        let root_name = if complex.is_some() { crate::ir::OMEGA.to_string() } else { SQRT_D.to_string() };
        let title = format!(
            "{} ({}) under {input}{fixed}: {} series through eps^{}.{singular}{irrational}",
            model.name,
            model.description,
            if self.full { "full (transients exp(mu t) included)" } else { "steady" },
            self.order
        );
        Module::new(ModuleSpec {
            name: self.module_name(),
            title,
            command: command.to_string(),
            order: self.order,
            phi0: match self.operating_angle {
                ExpansionAngle::Exact(a) => Some(a.radians()),
                ExpansionAngle::Symbolic => None,
            },
            parameters: parameters.into_iter().chain(sqrt_of.iter().map(|_| root_name.clone())).collect(),
            quantities: quantities
                .iter()
                .enumerate()
                .map(|(i, (n, d, s))| {
                    let series = real_forms.get(i).map_or(SpecSeries::Poisson(s), SpecSeries::Real);
                    (n.as_str(), d.as_str(), series)
                })
                .collect(),
            rates,
            // Series in Q(√D): √D, correctly rounded, defined once in each entry point.
            derived: match (&sqrt_of, &complex) {
                (Some(_), Some(pair)) => vec![(root_name, pair.omega(), pair.omega_expression())],
                (Some(d), None) => {
                    let root = twistcar_algebra::rational_to_f64(&twistcar_perturb::sqrt_within(d, 120));
                    vec![(SQRT_D.to_string(), root, format!("sqrt({d})"))]
                }
                _ => Vec::new(),
            },
            oscillating: complex.as_ref().map(|pair| Oscillating { sigma: pair.first, unused: pair.second }),
        })
    }
}

/// The module-name suffix of an operating angle: its `--phi0` name as an identifier.
fn angle_suffix(s0: ExpansionAngle) -> String {
    let s0 = match s0 {
        ExpansionAngle::Exact(a) if a == OperatingAngle::ZERO => return String::new(),
        ExpansionAngle::Exact(a) => a,
        ExpansionAngle::Symbolic => return format!("_{}", ExpansionAngle::SYMBOLIC),
    };
    let name = s0.to_string().replace("-pi", "minus_pi").replace('-', "m");
    let mut out = String::from("_");
    for c in name.chars() {
        match c {
            c if c.is_ascii_alphanumeric() => out.push(c),
            '/' | '(' | ',' => out.push('_'),
            _ => {}
        }
    }
    out
}

/// The paper's reduction's quantities, in the built-in modules' order: v, u, θ, v_x, v_y, the
/// shape (name, description, series), τ (description, series).
fn paper_quantities(
    [v, u, theta, vx, vy]: [Series; 5],
    (shape, shape_description, phi): (&str, String, Series),
    (tau_description, tau): (String, Series),
) -> Vec<(String, String, Series)> {
    vec![
        ("v".into(), "Reduced forward speed v".into(), v),
        ("u".into(), "Reduced steering rate u".into(), u),
        ("theta".into(), "Body angle theta".into(), theta),
        ("vx".into(), "Body-frame forward velocity v_x".into(), vx),
        ("vy".into(), "Body-frame lateral velocity v_y".into(), vy),
        (shape.to_string(), shape_description, phi),
        ("tau".into(), tau_description, tau),
    ]
}
