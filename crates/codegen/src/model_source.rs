//! A model file's angle-input expansion as a module: the coefficients are functions of the
//! model's own parameters (those not fixed by a point) and of its initial speed, and the
//! quantities carry the model's shape name.
//!
//! Models of the paper's form (one shape, two constraints, no damping) go through the paper's
//! reduction, as `expand --model` does, and keep its reduced coordinates v, u and speed v0;
//! every other model goes through the general reduction from its initial forward speed vx0.

use crate::ir::{CodegenError, Module, ModuleSpec};
use std::collections::HashMap;
use twistcar_algebra::{EpsSeries, PoissonSeries, Rational, RationalFunction};
use twistcar_model::{reduce, reduce_general, ModelFile};
use twistcar_perturb::{
    expand_angle, expand_general_gait, expand_general_gait_at, waveform_text, Configuration, Gait, Series, V0, VX0,
};

/// A model's angle-input expansion to generate code from.
#[derive(Clone, Debug)]
pub struct ModelSource<'a> {
    /// The vehicle.
    pub model: &'a ModelFile,
    /// The driven shape's operating angle (0 or π).
    pub configuration: Configuration,
    /// Highest order of ε.
    pub order: usize,
    /// Keep the transients exp(μ t) of a damped model (else its steady part).
    pub full: bool,
    /// Values fixed before generating (parameters, the initial speed); the rest stay arguments.
    pub point: HashMap<String, Rational>,
    /// The driven shape's motion, where it is not ε sin t (always through the general reduction).
    pub gait: Option<Gait>,
}

impl ModelSource<'_> {
    /// Whether the model takes the paper's reduction (and its speed v0) rather than the general one
    /// (vx0): paper-form models under the sine input.
    pub fn paper_form(&self) -> bool {
        self.gait.is_none() && self.model.to_body_frame().is_ok()
    }

    /// The initial-speed name of this model's expansion: v0 (paper form) or vx0.
    pub fn speed_name(&self) -> &'static str {
        if self.paper_form() {
            V0
        } else {
            VX0
        }
    }

    /// Module name: the model's name as an identifier, `_angle`, `_gait` under a gait other than
    /// the sine, `_full` for the transients, and `_pi` about s0 = π; e.g. `twistcar_inertia_angle`,
    /// `twistcar_dissipative_angle_full_pi`, `twistcar_angle_gait`.
    pub fn module_name(&self) -> String {
        let stem: String = self
            .model
            .name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
            .collect();
        let stem = if stem.starts_with(|c: char| c.is_ascii_alphabetic()) { stem } else { format!("model_{stem}") };
        let full = if self.full { "_full" } else { "" };
        let gait = if self.gait.is_some() { "_gait" } else { "" };
        let pi = if self.configuration == Configuration::RollerRacer { "_pi" } else { "" };
        format!("{stem}_angle{gait}{full}{pi}")
    }

    /// Runs the expansion and builds the module.
    pub fn module(&self, command: &str) -> Result<Module, CodegenError> {
        let model = self.model;
        let err = |e: &dyn std::fmt::Display| CodegenError(format!("{}: {e}", model.name));
        let speed = self.speed_name();
        for name in self.point.keys() {
            if name != speed && !model.parameters.contains(name) {
                return Err(err(&format!(
                    "no parameter {name} (the model's are {}, and {speed})",
                    model.parameters.join(", ")
                )));
            }
        }
        let parameters: Vec<String> = model
            .parameters
            .iter()
            .cloned()
            .chain([speed.to_string()])
            .filter(|p| !self.point.contains_key(p))
            .collect();
        let shape = &model.shapes[0];
        let motion = self.gait.as_ref().map_or("sin t".to_string(), |g| format!("({})", waveform_text(&g.waveform)));
        let shape_description = format!("Driven shape angle {shape} - {shape}0 = eps {motion}");
        let mut rates = None;
        let quantities: Vec<(String, String, Series)> = if self.paper_form() {
            if self.full {
                return Err(err(&"the angle input of an undamped model has no transients: generate it without full"));
            }
            let body = model.to_body_frame().map_err(|e| err(&e))?;
            let reduced = reduce(&body).map_err(|e| err(&e))?;
            let e = expand_angle(&reduced, self.configuration, self.order, &mut |_, _| {}).map_err(|e| err(&e))?;
            vec![
                ("v".into(), "Reduced forward speed v".into(), e.v),
                ("u".into(), "Reduced steering rate u".into(), e.u),
                ("theta".into(), "Body angle theta".into(), e.theta),
                ("vx".into(), "Body-frame forward velocity v_x".into(), e.vx),
                ("vy".into(), "Body-frame lateral velocity v_y".into(), e.vy),
                (shape.clone(), shape_description, e.phi),
                ("tau".into(), format!("Torque tau on {shape} the motion needs"), e.tau),
            ]
        } else {
            let reduction = reduce_general(model).map_err(|e| err(&e))?;
            let sine = Gait::sine(&reduction.shape);
            let gait = self.gait.as_ref().unwrap_or(&sine);
            let e = if self.point.is_empty() {
                expand_general_gait(&reduction, self.configuration, gait, self.order, &mut |_, _| {})
            } else {
                expand_general_gait_at(&reduction, self.configuration, gait, self.order, &self.point, &mut |_, _| {})
            }
            .map_err(|e| err(&e))?;
            let e = if self.full { e } else { e.steady() };
            if self.full && e.has_transients() {
                rates = Some(e.rates.clone());
            }
            vec![
                ("vx".into(), "Body-frame forward velocity v_x".into(), e.vx),
                ("vy".into(), "Body-frame lateral velocity v_y".into(), e.vy),
                ("theta".into(), "Body angle theta".into(), e.theta),
                ("thetadot".into(), "Body rotation rate thetadot".into(), e.thetadot),
                (shape.clone(), shape_description, e.phi),
                ("tau".into(), format!("Torque tau on {shape} the motion needs"), e.tau),
            ]
        };
        // Values the expansion kept symbolic (the paper's v0, say) are substituted now.
        let at = |s: &Series| -> Result<Series, CodegenError> {
            let coeffs = s
                .coefficients()
                .iter()
                .map(|ts| ts.try_map(|c: &RationalFunction| c.partial_eval(&self.point)))
                .collect::<Result<Vec<PoissonSeries<RationalFunction>>, _>>()
                .map_err(|e| err(&e))?;
            Ok(EpsSeries::new(coeffs, s.order()))
        };
        let quantities: Vec<(String, String, Series)> =
            quantities.into_iter().map(|(n, d, s)| Ok((n, d, at(&s)?))).collect::<Result<_, CodegenError>>()?;
        let rates = match rates {
            Some([a, b]) => Some([
                a.partial_eval(&self.point).map_err(|e| err(&e))?,
                b.partial_eval(&self.point).map_err(|e| err(&e))?,
            ]),
            None => None,
        };
        let fixed = if self.point.is_empty() {
            String::new()
        } else {
            let mut p: Vec<String> = self.point.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            p.sort();
            format!(" at {}", p.join(", "))
        };
        let title = format!(
            "{} ({}) under the shape input {shape} = {}eps {motion}{fixed}: {} series through eps^{}.",
            model.name,
            model.description,
            if self.configuration == Configuration::RollerRacer { "pi + " } else { "" },
            if self.full { "full (transients exp(mu t) included)" } else { "steady" },
            self.order
        );
        Module::new(ModuleSpec {
            name: self.module_name(),
            title,
            command: command.to_string(),
            order: self.order,
            phi0: self.configuration.phi0(),
            parameters,
            quantities: quantities.iter().map(|(n, d, s)| (n.as_str(), d.as_str(), s)).collect(),
            rates,
        })
    }
}
