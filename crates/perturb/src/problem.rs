//! One expansion problem and the one place that decides how it is expanded.
//!
//! A [`Problem`] is everything an expansion needs: the model, what drives its shapes, the
//! operating angle, the order, the parameter point (symbolic where absent), the initial values
//! and the mode. [`Problem::plan`] reduces the model and chooses the algorithm — the paper's
//! two-constraint reduction in (v, u) where the model has that form and is driven by the sine
//! about 0 or π with no initial values given (its series are the paper's `v, u` view, and its
//! speed is the reduced v0), the general reduction otherwise — and [`Plan::expand`] runs it.
//! Callers look at [`Plan::kind`] (its cost class, for limits on the order) between the two.

use crate::angle::{expand_angle_from, AngleExpansion, V0};
use crate::flow::SteadyConvention;
use crate::gait::Gait;
use crate::general_angle::{GeneralExpansion, GeneralExpansionError, VX0};
use crate::general_drive::{expand_general, expand_general_steady, Drive};
use crate::initial::InitialValues;
use crate::reduced_speed::ReducedSpeed;
use crate::series::Series;
use crate::symbolic_angle::{ExpansionAngle, HALF_ANGLE_TANGENT};
use crate::torque::{expand_torque, expand_torque_at, ExpansionError, Linearization, TorqueExpansion, TorqueMode};
use std::collections::HashMap;
use std::fmt;
use twistcar_algebra::{AlgebraError, Rational, RationalFunction, Ring};
use twistcar_model::{
    reduce, reduce_general, reduce_general_moving, GeneralReduction, GeneralReductionError, ModelFile, ModelFileError,
    ReducedEquations, ReductionError,
};

/// What drives the model's shapes.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Input {
    /// The shapes' angles are prescribed: s = s0 + ε g(t).
    Angle,
    /// Torques on the shapes are prescribed: τ = ε g(t).
    Torque,
}

/// An expansion problem: a model and everything its expansion in ε needs.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The vehicle.
    pub model: ModelFile,
    /// Whether the shapes' angles or the torques on them are prescribed.
    pub input: Input,
    /// The prescribed waveforms, one per driven shape (the shape's motion under angle input, its
    /// torque's under torque input); the shapes without one are held at their operating angle.
    /// Empty: ε sin t on the first shape.
    pub waveforms: Vec<Gait>,
    /// The first shape's operating angle (the others' is 0).
    pub operating_angle: ExpansionAngle,
    /// Every term through ε^order is kept.
    pub order: usize,
    /// Which solution is kept where the series have transients.
    pub mode: TorqueMode,
    /// Exact values of parameters (and of the speed, and of T0 about a symbolic angle); the
    /// names it leaves out stay symbolic. The initial forward speed is `vx0` for every model; a
    /// model expanded by the paper's reduction also takes its reduced speed `v0`.
    pub point: Option<HashMap<String, Rational>>,
    /// Initial values of the free velocities (exact polynomials in ε).
    pub initial: InitialValues,
}

/// Which algorithm expands a problem.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Route {
    /// The paper's reduction in (v, u): one shape, two constraints, the sine about 0 or π.
    Paper,
    /// The general reduction in the model's momentum variables: every other problem.
    General,
}

impl Route {
    /// The one place the algorithm is chosen: the paper's reduction for a model of its form
    /// driven by the sine on its shape about 0 or π from the base state, the general one
    /// otherwise.
    pub fn of(model: &ModelFile, waveforms: &[Gait], operating_angle: ExpansionAngle, initial: &InitialValues) -> Self {
        if waveforms.is_empty() && operating_angle.is_straight() && initial.is_empty() && model.to_body_frame().is_ok()
        {
            Self::Paper
        } else {
            Self::General
        }
    }
}

/// What a planned expansion costs, by algorithm and by what is symbolic (the order's limits
/// are set per kind).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ExpansionKind {
    /// Angle input, symbolic in the parameters.
    Angle,
    /// The paper's angle input with every parameter given (exact constants; v0 may stay symbolic).
    AngleAtParameters,
    /// The paper's torque input, steady, symbolic.
    TorqueSteady,
    /// The paper's torque input, full, symbolic.
    TorqueFull,
    /// The paper's torque input at a whole parameter point (either mode).
    TorqueAtPoint,
    /// The general reduction with two momentum variables, symbolic in the parameters.
    GeneralSymbolicTwoMomenta,
    /// The general reduction under torque input, symbolic in the parameters.
    GeneralTorqueSymbolic,
    /// The general reduction under torque input at a parameter point.
    GeneralTorqueAtPoint,
    /// The general reduction's transient-free series where the transients have no closed form
    /// (irrational or complex rates), symbolic in the parameters.
    GeneralTransientFreeSymbolic,
    /// A gait about a symbolic operating angle (T0 = tan(s0/2) a parameter).
    SymbolicAngle,
}

/// The most harmonic steps (order × highest harmonic / their gcd) a waveform's series may reach:
/// triangle(199) at order 3 (597) takes about 20 s here, order 4 of it (796) over 30 s.
pub const MAX_HARMONIC_REACH: u64 = 640;

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Why a problem cannot be expanded.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemError {
    /// The model file does not have the form the chosen reduction needs.
    Model(ModelFileError),
    /// The paper's reduction of the model failed.
    Reduction {
        /// The model's name.
        model: String,
        /// Why.
        source: ReductionError,
    },
    /// The general reduction of the model failed.
    GeneralReduction(GeneralReductionError),
    /// The point cannot be used (a value the reduction cannot take, or vx0 that cannot be
    /// converted to the paper's v0).
    Point(String),
    /// The paper's angle expansion failed.
    Angle(AlgebraError),
    /// The paper's torque expansion failed, or does not cover the model.
    Torque(ExpansionError),
    /// The torques leave an acceleration undetermined (a shape direction without inertia).
    Undetermined {
        /// The model's name.
        model: String,
        /// Which torque.
        source: twistcar_model::UndeterminedTorque,
    },
    /// The series would be too large to form (said before anything is formed).
    TooLarge(String),
    /// The general expansion failed.
    General {
        /// The model's name.
        model: String,
        /// Why.
        source: GeneralExpansionError,
    },
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Model(e) => write!(f, "{e}"),
            Self::Reduction { model, source } => write!(f, "{model}: {source}"),
            Self::GeneralReduction(e) => write!(f, "{e}"),
            Self::Point(m) | Self::TooLarge(m) => f.write_str(m),
            Self::Undetermined { model, source } => write!(f, "{model}: {source}"),
            Self::Angle(e) => write!(f, "{e}"),
            Self::Torque(e) => write!(f, "{e}"),
            Self::General { model, source } => {
                let m = source.to_string();
                if m.starts_with(&format!("{model}:")) {
                    f.write_str(&m)
                } else {
                    write!(f, "{model}: {m}")
                }
            }
        }
    }
}

impl std::error::Error for ProblemError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Model(e) => Some(e),
            Self::Reduction { source, .. } => Some(source),
            Self::GeneralReduction(e) => Some(e),
            Self::Angle(e) => Some(e),
            Self::Torque(e) => Some(e),
            Self::General { source, .. } => Some(source),
            Self::Undetermined { source, .. } => Some(source),
            Self::Point(_) | Self::TooLarge(_) => None,
        }
    }
}

/// Whether the model is principally kinematic: its constraints fix the whole body velocity
/// from the shape rates (no momentum), so it has no initial speed of its own.
pub fn is_kinematic(model: &ModelFile) -> bool {
    // At least three constraints to fix three body velocities: the reduction only then.
    model.constraints.len() >= 3 && reduce_general(model).is_ok_and(|r| r.is_kinematic())
}

impl Problem {
    /// The sine input ε sin t on the model's first shape about 0, steady, symbolic, from the
    /// base state.
    pub fn new(model: ModelFile, input: Input, order: usize) -> Self {
        Self {
            model,
            input,
            waveforms: Vec::new(),
            operating_angle: ExpansionAngle::Exact(crate::OperatingAngle::ZERO),
            order,
            mode: TorqueMode::Steady,
            point: None,
            initial: InitialValues::none(),
        }
    }

    /// Which algorithm expands this problem ([`Route::of`]).
    pub fn route(&self) -> Route {
        Route::of(&self.model, &self.waveforms, self.operating_angle, &self.initial)
    }

    /// The name the series give the initial speed: the paper's reduced speed v0, or the forward
    /// speed vx0.
    pub fn speed_name(&self) -> &'static str {
        match self.route() {
            Route::Paper => V0,
            Route::General => VX0,
        }
    }

    /// The names a whole point gives: the parameters, the speed ([`Self::speed_name`]; none for a
    /// principally kinematic vehicle, [`is_kinematic`]) and T0 about a symbolic angle.
    pub fn point_names(&self) -> Vec<String> {
        // A principally kinematic vehicle has no initial speed to give: its gait sets it.
        let speed = (self.route() == Route::Paper || !is_kinematic(&self.model)).then(|| self.speed_name().to_string());
        self.model
            .parameters
            .iter()
            .cloned()
            .chain(speed)
            .chain((self.operating_angle == ExpansionAngle::Symbolic).then(|| HALF_ANGLE_TANGENT.to_string()))
            .collect()
    }

    /// The names a point may give: [`Self::point_names`], and vx0 where the speed is the paper's
    /// v0 (converted once, see [`Plan::point`]).
    pub fn accepted_names(&self) -> Vec<String> {
        let mut names = self.point_names();
        if self.route() == Route::Paper {
            names.push(VX0.to_string());
        }
        names
    }

    /// Reduces the model and chooses the algorithm; nothing is expanded yet.
    pub fn plan(&self) -> Result<Plan<'_>, ProblemError> {
        self.check_harmonic_reach()?;
        if self.input == Input::Torque {
            let torqued: Vec<String> = match self.waveforms.as_slice() {
                [] => vec![self.model.shapes[0].clone()],
                given => given.iter().map(|g| g.shape.clone()).collect(),
            };
            self.model
                .check_torque_determined(&torqued)
                .map_err(|source| ProblemError::Undetermined { model: self.model.name.clone(), source })?;
        }
        match self.route() {
            Route::Paper => self.paper_plan(),
            Route::General => self.general_plan(),
        }
    }

    /// Refuses waveforms whose series would reach too many harmonics at this order: order N
    /// reaches harmonics up to N·H (H the waveform's highest) in steps of the gcd d of its
    /// harmonics, and each product of two coefficients costs the square of their terms
    /// (measured: triangle(99) at order 3 takes 2.3 s, triangle(199) 21 s, triangle(999) hours).
    fn check_harmonic_reach(&self) -> Result<(), ProblemError> {
        for g in &self.waveforms {
            let harmonics: Vec<u32> = g.waveform.terms().map(|(k, _)| k.harmonic).filter(|&n| n > 0).collect();
            let Some(&highest) = harmonics.iter().max() else { continue };
            let step = harmonics.iter().fold(0, |d, &n| gcd(d, n));
            let reach = self.order as u64 * u64::from(highest / step);
            if reach > MAX_HARMONIC_REACH {
                return Err(ProblemError::TooLarge(format!(
                    "{}: the series through eps^{} of this waveform reach harmonic {} in {} steps (order x its \
                     highest harmonic {highest} / their gcd {step} = {reach}, more than the {MAX_HARMONIC_REACH} \
                     that finish in about a minute here): lower the order or the waveform's harmonics",
                    g.shape,
                    self.order,
                    self.order as u64 * u64::from(highest),
                    reach
                )));
            }
        }
        Ok(())
    }

    /// The paper's reduction, at the point's parameters where it gives them all (angle input).
    fn paper_plan(&self) -> Result<Plan<'_>, ProblemError> {
        let body = self.model.to_body_frame().map_err(ProblemError::Model)?;
        let reduced =
            reduce(&body).map_err(|source| ProblemError::Reduction { model: self.model.name.clone(), source })?;
        let point = self.point.clone().map(|p| self.reduced_speed(p, &reduced)).transpose()?;
        let parameters: Option<HashMap<String, Rational>> = point
            .as_ref()
            .and_then(|p| self.model.parameters.iter().map(|n| p.get(n).map(|q| (n.clone(), q.clone()))).collect());
        let (kind, work) = match self.input {
            Input::Angle => match parameters {
                Some(p) => {
                    let at = reduced.at_parameters(&p).map_err(|e| ProblemError::Point(e.to_string()))?;
                    // With the speed too, every coefficient is one rational number.
                    let v0 = point.as_ref().and_then(|q| q.get(V0)).cloned();
                    (ExpansionKind::AngleAtParameters, Work::PaperAngle(at, v0))
                }
                None => (ExpansionKind::Angle, Work::PaperAngle(reduced, None)),
            },
            Input::Torque if self.paper_rates_irrational(&reduced) => {
                return self.general_plan_in_reduced_speed(&reduced, point);
            }
            Input::Torque => {
                let whole = point.as_ref().is_some_and(|p| {
                    self.model.parameters.iter().map(String::as_str).chain([V0]).all(|v| p.contains_key(v))
                });
                let kind = match (whole, self.mode) {
                    (true, _) => ExpansionKind::TorqueAtPoint,
                    (false, TorqueMode::Steady) => ExpansionKind::TorqueSteady,
                    (false, TorqueMode::Full) => ExpansionKind::TorqueFull,
                };
                (kind, Work::PaperTorque { reduced, whole })
            }
        };
        Ok(Plan { problem: self, kind, point, work })
    }

    /// A point of the paper's reduction that gives the forward speed vx0 instead of its reduced
    /// speed v0: v0 = vx0 / w_v,x(s0), w_v,x the x component of the permissible direction at the
    /// operating angle and the point's parameters (so that vx0 means the same however the
    /// model's constraint rows are written, as v0 does not). The point keeps vx0 beside v0.
    fn reduced_speed(
        &self,
        point: HashMap<String, Rational>,
        r: &ReducedEquations,
    ) -> Result<HashMap<String, Rational>, ProblemError> {
        with_reduced_speed(point, r, &self.model.shapes[0], self.operating_angle.exact())
    }

    /// Whether the paper's (u, φ) block has irrational eigenvalues (link inertia, say): its torque
    /// path has no closed form then, and the general reduction serves the problem.
    fn paper_rates_irrational(&self, reduced: &ReducedEquations) -> bool {
        self.operating_angle
            .exact()
            .configuration()
            .is_some_and(|c| matches!(crate::torque::linearize(reduced, c), Err(ExpansionError::IrrationalRates)))
    }

    /// The general plan for a model of the paper's form whose series speak of its reduced speed
    /// v0: the point gets vx0 = w_v,x(s0) v0 where it gives v0, and a symbolic speed is written
    /// back as v0 after the expansion ([`Work::General`]'s `reduced_speed`).
    fn general_plan_in_reduced_speed(
        &self,
        reduced: &ReducedEquations,
        point: Option<HashMap<String, Rational>>,
    ) -> Result<Plan<'_>, ProblemError> {
        let mut values: HashMap<String, RationalFunction> = HashMap::new();
        values.insert(twistcar_model::COS.into(), RationalFunction::from_rational(&self.operating_angle.exact().cos()));
        values.insert(twistcar_model::SIN.into(), RationalFunction::from_rational(&self.operating_angle.exact().sin()));
        let mut w = reduced.w_v[0].rf().clone();
        for (name, value) in &values {
            w = w.substitute(name, value).map_err(|e| ProblemError::Point(e.to_string()))?;
        }
        let point = match point {
            Some(mut p) if !p.contains_key(VX0) && p.contains_key(V0) => {
                let at = w.partial_eval(&p).map_err(|e| ProblemError::Point(e.to_string()))?;
                if let Some(w0) = at.as_constant() {
                    let vx0 = w0 * p[V0].clone();
                    p.insert(VX0.into(), vx0);
                }
                Some(p)
            }
            p => p,
        };
        let speed = Self::reduced_speed_of(reduced, point.as_ref())?;
        let mut plan = self.general_plan_at(point)?;
        if let Work::General { speed_start, v0_rewrite, .. } = &mut plan.work {
            *speed_start = Some(speed);
            *v0_rewrite = Some(w);
        }
        Ok(plan)
    }

    /// The paper's reduced speed of `reduced` (at the point's parameters, where given).
    fn reduced_speed_of(
        reduced: &ReducedEquations,
        point: Option<&HashMap<String, Rational>>,
    ) -> Result<ReducedSpeed, ProblemError> {
        let speed =
            ReducedSpeed { w_v_x: reduced.w_v[0].clone(), w_u_x: reduced.w_u[0].clone(), h_u: reduced.h_u.clone() };
        match point {
            Some(p) => speed.at_parameters(p).map_err(|e| ProblemError::Point(e.to_string())),
            None => Ok(speed),
        }
    }

    /// The general reduction with the other shapes held (about a symbolic angle, in the offset
    /// from it); the one with every shape moving is formed when the drive needs it. A model of
    /// the paper's form under a torque on its shape keeps the paper's steady convention (its
    /// reduced speed starts at 0), so the route taken never shows in its series.
    fn general_plan(&self) -> Result<Plan<'_>, ProblemError> {
        let mut plan = self.general_plan_at(self.point.clone())?;
        let paper_convention = self.input == Input::Torque
            && self.initial.is_empty()
            && matches!(self.operating_angle, ExpansionAngle::Exact(_))
            && (self.waveforms.is_empty() || self.first_shape_waveform().is_some());
        if paper_convention {
            if let Ok(body) = self.model.to_body_frame() {
                let reduced = reduce(&body)
                    .map_err(|source| ProblemError::Reduction { model: self.model.name.clone(), source })?;
                if let Work::General { speed_start, .. } = &mut plan.work {
                    *speed_start = Some(Self::reduced_speed_of(&reduced, self.point.as_ref())?);
                }
            }
        }
        Ok(plan)
    }

    fn general_plan_at(&self, point: Option<HashMap<String, Rational>>) -> Result<Plan<'_>, ProblemError> {
        let holding = self.about(reduce_general(&self.model).map_err(ProblemError::GeneralReduction)?)?;
        // A point that leaves parameters out keeps them symbolic: its cost is the symbolic one.
        let whole = point.as_ref().is_some_and(|p| self.model.parameters.iter().all(|n| p.contains_key(n)));
        let kind = match self.input {
            Input::Torque if whole => ExpansionKind::GeneralTorqueAtPoint,
            _ if !whole && self.transient_free_without_closed_form(&holding, point.as_ref())? => {
                ExpansionKind::GeneralTransientFreeSymbolic
            }
            Input::Torque => ExpansionKind::GeneralTorqueSymbolic,
            Input::Angle
                if self.operating_angle == ExpansionAngle::Symbolic
                    && !self.point.as_ref().is_some_and(|p| p.contains_key(HALF_ANGLE_TANGENT)) =>
            {
                ExpansionKind::SymbolicAngle
            }
            Input::Angle if !whole && holding.free.len() > 1 => ExpansionKind::GeneralSymbolicTwoMomenta,
            Input::Angle => ExpansionKind::Angle,
        };
        Ok(Plan { problem: self, kind, point, work: Work::General { holding, speed_start: None, v0_rewrite: None } })
    }

    /// Whether a symbolic steady expansion of the one-shape drive takes the transient-free solver
    /// (no closed form for the transients), whose symbolic cost grows fast with the order.
    fn transient_free_without_closed_form(
        &self,
        holding: &GeneralReduction,
        point: Option<&HashMap<String, Rational>>,
    ) -> Result<bool, ProblemError> {
        if self.mode != TorqueMode::Steady {
            return Ok(false);
        }
        let sine = Gait::sine(&holding.shape);
        let drive = match (self.input, self.first_shape_waveform()) {
            (Input::Torque, Some(g)) => Drive::Torque(Some(g)),
            (Input::Torque, None) if self.waveforms.is_empty() => Drive::Torque(None),
            (Input::Angle, Some(g)) => Drive::Gait(g),
            (Input::Angle, None) if self.waveforms.is_empty() => Drive::Gait(&sine),
            _ => return Ok(false),
        };
        let s0 = self.operating_angle.exact();
        crate::general_drive::steady_without_closed_form(holding, s0, drive, point, &self.initial)
            .map_err(|e| self.general_error(e))
    }

    /// `reduction` about the operating angle (shifted to the offset from a symbolic one).
    fn about(&self, reduction: GeneralReduction) -> Result<GeneralReduction, ProblemError> {
        self.operating_angle.reduction(reduction).map_err(|e| self.general_error(e))
    }

    fn general_error(&self, source: GeneralExpansionError) -> ProblemError {
        ProblemError::General { model: self.model.name.clone(), source }
    }

    /// The one waveform given, where it drives the first shape (else none).
    fn first_shape_waveform(&self) -> Option<&Gait> {
        match self.waveforms.as_slice() {
            [g] if g.shape == self.model.shapes[0] => Some(g),
            _ => None,
        }
    }
}

/// `point` with the paper's reduced speed v0 beside the forward speed vx0 it gives (unchanged
/// where it gives no vx0): v0 = vx0 / w_v,x(s0), w_v,x the x component of the permissible
/// direction of `reduced` at the operating angle `s0` of its shape `shape` and the point's
/// parameters.
pub fn with_reduced_speed(
    mut point: HashMap<String, Rational>,
    reduced: &ReducedEquations,
    shape: &str,
    s0: crate::OperatingAngle,
) -> Result<HashMap<String, Rational>, ProblemError> {
    let Some(vx0) = point.get(VX0).cloned() else { return Ok(point) };
    if point.contains_key(V0) {
        return Err(ProblemError::Point("give v0 (the reduced speed) or vx0 (the forward speed), not both".into()));
    }
    if let Some(missing) = reduced.parameters.iter().find(|n| !point.contains_key(*n)) {
        return Err(ProblemError::Point(format!(
            "vx0 is converted to the reduction's v0 at the parameters: give {missing} too (or give v0)"
        )));
    }
    let mut values = point.clone();
    values.insert(twistcar_model::COS.into(), s0.cos());
    values.insert(twistcar_model::SIN.into(), s0.sin());
    let w = reduced.w_v[0].rf().eval_rational(&values).map_err(|e| ProblemError::Point(e.to_string()))?;
    if w == twistcar_algebra::rational(0, 1) {
        return Err(ProblemError::Point(format!(
            "at {} = {s0} the locked vehicle's forward speed does not move with v0 (w_v,x = 0): give v0",
            shape
        )));
    }
    point.insert(V0.into(), vx0 / w);
    Ok(point)
}

/// A problem with its model reduced and its algorithm chosen.
#[derive(Debug)]
pub struct Plan<'p> {
    problem: &'p Problem,
    kind: ExpansionKind,
    point: Option<HashMap<String, Rational>>,
    work: Work,
}

/// What is left to do.
#[derive(Debug)]
enum Work {
    /// The paper's angle expansion of this reduction (at the parameters, where given), from
    /// the speed v0 where the point gives it with them.
    PaperAngle(ReducedEquations, Option<Rational>),
    /// The paper's torque expansion; `whole`: the point gives every parameter and v0.
    PaperTorque { reduced: ReducedEquations, whole: bool },
    /// The general expansion; the reduction holds the other shapes. For a model of the paper's
    /// form: `speed_start`, its reduced speed (the steady series start it at 0, as the paper's
    /// do), and `v0_rewrite`, w with vx0 = w v0 where a symbolic vx0 is written as the v0 its
    /// other results use.
    General { holding: GeneralReduction, speed_start: Option<ReducedSpeed>, v0_rewrite: Option<RationalFunction> },
}

impl Plan<'_> {
    /// The expansion's cost class (for the order's limits).
    pub fn kind(&self) -> ExpansionKind {
        self.kind
    }

    /// The algorithm chosen.
    pub fn route(&self) -> Route {
        match self.work {
            Work::PaperAngle(..) | Work::PaperTorque { .. } => Route::Paper,
            Work::General { .. } => Route::General,
        }
    }

    /// The point the series are expanded at: the problem's, with v0 beside a given vx0 on the
    /// paper's route.
    pub fn point(&self) -> Option<&HashMap<String, Rational>> {
        self.point.as_ref()
    }

    /// Runs the expansion; `progress(k, order)` after each order.
    pub fn expand(self, progress: &mut dyn FnMut(usize, usize)) -> Result<Expansion, ProblemError> {
        let p = self.problem;
        let configuration = || {
            p.operating_angle.exact().configuration().ok_or_else(|| {
                ProblemError::Point(format!("the paper's reduction expands about 0 or pi, not {}", p.operating_angle))
            })
        };
        let solution = match &self.work {
            Work::PaperAngle(r, v0) => Solution::Angle(Box::new(
                expand_angle_from(r, configuration()?, p.order, v0.as_ref(), progress).map_err(ProblemError::Angle)?,
            )),
            Work::PaperTorque { reduced, whole } => {
                let e = match (&self.point, whole) {
                    (Some(at), true) => expand_torque_at(reduced, configuration()?, p.mode, p.order, at, progress),
                    // A partial point is evaluated at the end (the missing value named there).
                    _ => expand_torque(reduced, configuration()?, p.mode, p.order, progress),
                };
                Solution::Torque(Box::new(e.map_err(ProblemError::Torque)?))
            }
            Work::General { holding, speed_start, v0_rewrite } => {
                let sine = Gait::sine(&holding.shape);
                let moving;
                let (reduction, drive) = match (p.input, p.first_shape_waveform()) {
                    (Input::Torque, Some(g)) => (holding, Drive::Torque(Some(g))),
                    (Input::Torque, None) if p.waveforms.is_empty() => (holding, Drive::Torque(None)),
                    (Input::Angle, Some(g)) => (holding, Drive::Gait(g)),
                    (Input::Angle, None) if p.waveforms.is_empty() => (holding, Drive::Gait(&sine)),
                    (input, None) => {
                        moving = p.about(reduce_general_moving(&p.model).map_err(ProblemError::GeneralReduction)?)?;
                        let drive = match input {
                            Input::Angle => Drive::Gaits(&p.waveforms),
                            Input::Torque => Drive::Torques(&p.waveforms),
                        };
                        (&moving, drive)
                    }
                };
                let s0 = p.operating_angle.exact();
                // `full` keeps the transients exp(mu t) of the start from the base state; `steady`
                // is the transient-free solution (no eigenvalue needed).
                let expand = if p.mode == TorqueMode::Full { expand_general } else { expand_general_steady };
                let initial = match speed_start {
                    Some(speed) => p.initial.clone().with_reduced_speed(speed.clone()),
                    None => p.initial.clone(),
                };
                let mut e = expand(reduction, s0, drive, p.order, self.point.as_ref(), &initial, progress)
                    .map_err(|e| p.general_error(e))?;
                if let Some(w) = v0_rewrite {
                    let speed = RationalFunction::var(V0).mul(w);
                    e = e.substitute(VX0, &speed).map_err(|e| ProblemError::Point(e.to_string()))?;
                }
                Solution::General(Box::new(e))
            }
        };
        let partial = match (&self.point, &solution) {
            (None, _) | (_, Solution::Torque(_)) => false,
            (Some(at), Solution::Angle(_)) => p.point_names().iter().any(|n| !at.contains_key(n)),
            // vx0 too: a point of the parameters alone keeps the series symbolic in the speed;
            // series in Q(√D) keep the symbol sqrtD.
            (Some(at), Solution::General(e)) => {
                e.sqrt_of.is_some() || p.point_names().iter().any(|n| !at.contains_key(n))
            }
        };
        Ok(Expansion { solution, point: self.point, partial, mode: p.mode, input: p.input })
    }
}

/// Expands a problem: [`Problem::plan`], then [`Plan::expand`].
pub fn expand(problem: &Problem, progress: &mut dyn FnMut(usize, usize)) -> Result<Expansion, ProblemError> {
    problem.plan()?.expand(progress)
}

/// A problem's expansion: its series and the point they are at.
#[derive(Clone, Debug)]
pub struct Expansion {
    /// The series, as the algorithm that computed them gives them.
    pub solution: Solution,
    /// The point expanded at ([`Plan::point`]).
    pub point: Option<HashMap<String, Rational>>,
    /// The point leaves names out that the series still hold (they stay symbolic; the printers
    /// substitute the rest).
    pub partial: bool,
    mode: TorqueMode,
    input: Input,
}

/// The series of an expansion, by algorithm.
#[derive(Clone, Debug)]
pub enum Solution {
    /// The paper's angle input: v, u, θ, v_x, v_y, τ, φ.
    Angle(Box<AngleExpansion>),
    /// The paper's torque input, with the linearization (27).
    Torque(Box<TorqueExpansion>),
    /// The general reduction's series in the model's names.
    General(Box<GeneralExpansion>),
}

impl Expansion {
    /// The highest order kept.
    pub fn order(&self) -> usize {
        match &self.solution {
            Solution::Angle(e) => e.order,
            Solution::Torque(e) => e.order,
            Solution::General(e) => e.order,
        }
    }

    /// (name, series) in the order of the JSON contract.
    pub fn quantities(&self) -> Vec<(String, &Series)> {
        fn named<'s>(q: Vec<(&'static str, &'s Series)>) -> Vec<(String, &'s Series)> {
            q.into_iter().map(|(n, s)| (n.to_string(), s)).collect()
        }
        match &self.solution {
            Solution::Angle(e) => named(e.quantities()),
            Solution::Torque(e) => named(e.quantities()),
            Solution::General(e) => e.quantities(),
        }
    }

    /// The paper's torque linearization and mode, where the paper's torque expansion ran.
    pub fn linearization(&self) -> Option<(&Linearization, TorqueMode)> {
        match &self.solution {
            Solution::Torque(e) => Some((&e.linearization, e.mode)),
            _ => None,
        }
    }

    /// Where the series are exact in Q(√D) (irrational rates at a point): D, whose root they
    /// hold as the symbol [`crate::SQRT_D`].
    pub fn sqrt_of(&self) -> Option<&Rational> {
        match &self.solution {
            Solution::General(e) => e.sqrt_of.as_ref(),
            _ => None,
        }
    }

    /// The series for evaluation in floating point: where they are exact in Q(√D), √D replaced
    /// by a rational within 2^−120 of it (invisible in f64), so that code taking exact points
    /// evaluates them; otherwise unchanged.
    pub fn in_floating_point(self) -> Result<Self, ProblemError> {
        let Solution::General(e) = &self.solution else {
            return Ok(self);
        };
        let Some(d) = &e.sqrt_of else {
            return Ok(self);
        };
        if num_traits::Signed::is_negative(d) {
            return Err(ProblemError::Point(format!(
                "the transient rates are complex here (D = {d} < 0): the series are evaluated in their real forms \
                 (Expansion::real_forms), not with a real sqrt(D)"
            )));
        }
        let root = RationalFunction::constant(crate::sqrt_within(d, 120));
        let e = e.substitute(crate::SQRT_D, &root).map_err(|err| ProblemError::Point(err.to_string()))?;
        Ok(Self { solution: Solution::General(Box::new(e)), ..self })
    }

    /// Where the rates are complex at the point (the series in Q(√D), D < 0): the conjugate pair
    /// and every quantity in real forms e^{σ t} cos(k ω t), e^{σ t} sin(k ω t); `None` elsewhere.
    pub fn real_forms(&self) -> Result<Option<crate::RealForms>, ProblemError> {
        let Solution::General(e) = &self.solution else {
            return Ok(None);
        };
        let Some(d) = e.sqrt_of.as_ref().filter(|d| num_traits::Signed::is_negative(*d)) else {
            return Ok(None);
        };
        let failed = |err: crate::RealFormError| ProblemError::Point(err.to_string());
        let rates = crate::ComplexRates::of(&e.rates, d).map_err(failed)?;
        let quantities = self
            .quantities()
            .into_iter()
            .map(|(n, s)| Ok((n, rates.real_forms(s).map_err(failed)?)))
            .collect::<Result<Vec<_>, ProblemError>>()?;
        Ok(Some(crate::RealForms { rates, quantities }))
    }

    /// The general reduction's momentum variables.
    pub fn momenta(&self) -> Option<&[String]> {
        match &self.solution {
            Solution::General(e) => Some(&e.momenta),
            _ => None,
        }
    }

    /// The basis rates μ1, μ2, … of the general series' exp(μ t) factors (at least two, 0 where
    /// unused), where the full series has transients.
    pub fn basis_rates(&self) -> Option<&[RationalFunction]> {
        match &self.solution {
            Solution::General(e) if self.mode == TorqueMode::Full && e.has_transients() => Some(&e.rates),
            _ => None,
        }
    }

    /// The general reduction's torque input mode (the paper's is in [`Self::linearization`]).
    pub fn general_torque(&self) -> Option<TorqueMode> {
        match &self.solution {
            Solution::General(_) if self.input == Input::Torque => Some(self.mode),
            _ => None,
        }
    }

    /// Whether the series are the transient-free (steady) solution of a problem whose full
    /// solution has transients: every torque input, and a model with damping under angle input.
    pub fn drops_transients(&self) -> bool {
        self.mode == TorqueMode::Steady
            && match &self.solution {
                Solution::Angle(_) => false,
                Solution::Torque(_) => true,
                Solution::General(e) => self.input == Input::Torque || e.has_transients(),
            }
    }

    /// How the steady series left the transients out, where [`Self::drops_transients`]: the
    /// paper's route solves each order from the steady ones below with its reduced speed and θ
    /// starting at 0 ([`SteadyConvention::NeutralStart`]), as the general reduction does where the
    /// transients have no closed form; elsewhere the general reduction's steady series are the
    /// full solution's settled part ([`SteadyConvention::Settled`]).
    pub fn steady_convention(&self) -> Option<SteadyConvention> {
        if !self.drops_transients() {
            return None;
        }
        Some(match &self.solution {
            Solution::Angle(_) | Solution::Torque(_) => SteadyConvention::NeutralStart,
            Solution::General(e) => e.convention,
        })
    }

    /// The forward speed v_x.
    pub fn vx(&self) -> &Series {
        match &self.solution {
            Solution::Angle(e) => &e.vx,
            Solution::Torque(e) => &e.vx,
            Solution::General(e) => &e.vx,
        }
    }
}
