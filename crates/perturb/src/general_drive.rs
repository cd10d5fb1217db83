//! One entry point for every expansion of a model's [`GeneralReduction`]: what drives it (a gait
//! of the first shape, gaits of several shapes, a torque on the first, or torques on several), symbolically or at a
//! parameter point, from given initial values.

use crate::flow::Solve;
use crate::gait::Gait;
use crate::general_angle::{
    assemble, check_gait, expand_general_angle_in, several_shapes, GeneralExpansion, GeneralExpansionError,
    GeneralInput, ShapeMotion, VX0,
};
use crate::general_torque::{expand_general_torque_in, ModelSolution};
use crate::initial::InitialValues;
use crate::series::{canonical, ExpansionCoeff, Series, SeriesOver};
use crate::surd::{Surd, SurdField};
use crate::torque::TorqueMode;
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{
    EpsSeries, FactoredFraction, FactoredNumber, NumberBase, PoissonSeries, Rational, RationalFunction, Ring,
};
use twistcar_model::{momentum_name, GeneralReduction};

/// What drives a general expansion.
#[derive(Clone, Copy, Debug)]
pub enum Drive<'a> {
    /// s = s0 + ε g(t) of the reduction's (first) shape, the others held at 0
    /// ([`GeneralReduction::holding`]).
    Gait(&'a Gait),
    /// Gaits of several shapes, each at most once, those without one held at 0; the reduction
    /// is the one with every shape moving ([`twistcar_model::reduce_general_moving`]).
    Gaits(&'a [Gait]),
    /// τ = ε g(t) on the first shape, g the gait's waveform (its shape must be the first);
    /// `None` is τ = ε sin t.
    Torque(Option<&'a Gait>),
    /// τ_j = ε g_j(t) on several shapes, each at most once, those without one held at their
    /// angles; the reduction is the one with every shape moving
    /// ([`twistcar_model::reduce_general_moving`]).
    Torques(&'a [Gait]),
}

/// Expands the model's motion under `drive` through ε^order: symbolically in the parameters and
/// vx0, or with `point`'s values (parameters, vx0) as exact constants where it gives them, which
/// is far faster. The free velocities other than vx (and under torque input the shape's rate)
/// start at `initial`; the series keep the transients of that start ([`expand_general_steady`]
/// gives the transient-free ones).
pub fn expand_general(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    drive: Drive<'_>,
    order: usize,
    point: Option<&HashMap<String, Rational>>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general_in_mode(reduction, s0, drive, order, point, initial, TorqueMode::Full, progress)
}

/// [`expand_general`]'s transient-free series (`--mode steady`): every order solved from the
/// steady orders below it in Poisson series without exponentials ([`crate::SteadyFlow`]), the
/// neutral directions (the linearization's generalized kernel) starting where `initial`'s do. No
/// eigenvalue is needed, so a model whose rates are irrational or complex is served too.
pub fn expand_general_steady(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    drive: Drive<'_>,
    order: usize,
    point: Option<&HashMap<String, Rational>>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    expand_general_in_mode(reduction, s0, drive, order, point, initial, TorqueMode::Steady, progress)
}

#[allow(clippy::too_many_arguments)]
fn expand_general_in_mode(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    drive: Drive<'_>,
    order: usize,
    point: Option<&HashMap<String, Rational>>,
    initial: &InitialValues,
    mode: TorqueMode,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
    let sine = PoissonSeries::sin(1);
    let (input, prepared, others) = prepare(reduction, drive, &sine)?;
    check_not_singular(reduction, s0.into())?;
    let at;
    let (reduction_used, vx0) = match point {
        None => (reduction, None),
        Some(p) => {
            at = reduction.at_parameters(p)?;
            (&at, p.get(VX0).cloned())
        }
    };
    let how = match mode {
        TorqueMode::Full => Solve::Full,
        TorqueMode::Steady => steady_solve_prepared(reduction, s0, &prepared, vx0.clone(), initial),
    };
    // At a point that gives every parameter and vx0, every coefficient is a number: numbers
    // over a base of denominator integers (no GCD per operation) instead of rational functions.
    let numbers = point.is_some() && vx0.is_some() && parameter_free(reduction_used);
    let by_numbers = numbers.then(|| {
        let base = NumberBase::enter();
        let run = solve::<FactoredNumber>(reduction_used, s0, &prepared, order, vx0.clone(), initial, how, progress)
            .map(|solved| finished(reduction, s0, input.clone(), order, solved));
        // A value that is not a number after all: the rational functions' run decides.
        (!base.spoiled()).then_some(run)
    });
    let solved = match by_numbers.flatten() {
        Some(run) => run,
        None => solve::<FactoredFraction>(reduction_used, s0, &prepared, order, vx0.clone(), initial, how, progress)
            .map(|solved| finished(reduction, s0, input.clone(), order, solved)),
    };
    let (mut e, solved_others) = match solved {
        Ok(done) => done,
        // At a point whose rates are irrational (real, or complex: D < 0) the series are exact
        // in Q(√D) (complex ones are written in real forms by `crate::RealForms`).
        Err(GeneralExpansionError::Linearization { source: crate::FlowError::Full(flow), prefix, suffix })
            if flow.1.as_deref().is_some_and(|d| !d.is_zero()) =>
        {
            let d = flow.1.as_deref().cloned().unwrap_or_default();
            let unusable = || GeneralExpansionError::Linearization {
                source: crate::FlowError::Full(flow.clone()),
                prefix: prefix.clone(),
                suffix: suffix.clone(),
            };
            let field = SurdField::enter(&d).ok_or_else(unusable)?;
            let _base = NumberBase::enter();
            let solved = solve::<Surd>(reduction_used, s0, &prepared, order, vx0, initial, how, progress)?;
            if field.spoiled() {
                // A parameter left symbolic: Q(√D) has no place for it.
                return Err(unusable());
            }
            let (mut e, others) = finished(reduction, s0, input, order, solved);
            e.sqrt_of = Some(d);
            (e, others)
        }
        Err(e) => return Err(e),
    };
    if matches!(drive, Drive::Gaits(_)) {
        // The torques the other driven shapes need (their motion is their gaits').
        e.other_torques = solved_others.iter().map(|(shape, _, tau)| (shape.clone(), tau.clone())).collect();
    }
    if how == Solve::Settled {
        // The steady series are the full solution's terms without exponential factors.
        e = e.steady();
    }
    e.other_shapes = others
        .into_iter()
        .map(|(shape, g)| {
            let x: Series = EpsSeries::new(vec![PoissonSeries::zero(), g.map(RationalFunction::from_rational)], order);
            (shape, x)
        })
        .collect();
    if matches!(drive, Drive::Torques(_)) {
        e.other_shapes = solved_others.iter().map(|(shape, x, _)| (shape.clone(), x.clone())).collect();
        e.other_torques = solved_others.into_iter().map(|(shape, _, tau)| (shape, tau)).collect();
    }
    Ok(e)
}

/// Refuses an operating point (the first shape at `s0`, the others at 0) where the
/// elimination's pivots vanish for every value of the parameters: the constraints do not
/// determine the body velocity there (the straight wheeled snake). Named in one line, before any
/// expansion divides by them.
fn check_not_singular(reduction: &GeneralReduction, s0: OperatingAngle) -> Result<(), GeneralExpansionError> {
    let constant = |q: Rational| RationalFunction::constant(q);
    let mut pivots = reduction.pivots.rf().substitute(twistcar_model::COS, &constant(s0.cos()))?;
    pivots = pivots.substitute(twistcar_model::SIN, &constant(s0.sin()))?;
    for (_, names) in &reduction.others {
        pivots = pivots.substitute(&names[0], &RationalFunction::one())?;
        pivots = pivots.substitute(&names[1], &RationalFunction::zero())?;
    }
    if !pivots.is_zero() {
        return Ok(());
    }
    let point = std::iter::once(format!("{} = {s0}", reduction.shape))
        .chain(reduction.others.iter().map(|(shape, _)| format!("{shape} = 0")))
        .collect::<Vec<_>>()
        .join(", ");
    let names = twistcar_model::display_names(reduction);
    let shown = reduction.pivots.rf();
    let text = RationalFunction::new(shown.numer().rename(&names), shown.denom().rename(&names))
        .map_or_else(|_| shown.to_string(), |r| r.to_string());
    Err(GeneralExpansionError::Singular {
        point,
        pivots: if text.len() <= 100 { format!("{text} = 0") } else { String::new() },
    })
}

/// Whether the steady series of `drive` (from `point`'s vx0, where it gives one) come without
/// a closed form for the transients ([`crate::SteadyConvention::NeutralStart`]): decided on the
/// symbolic linearization, so that every point of a model gets the same convention.
pub fn steady_without_closed_form(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    drive: Drive<'_>,
    point: Option<&HashMap<String, Rational>>,
    initial: &InitialValues,
) -> Result<bool, GeneralExpansionError> {
    let sine = PoissonSeries::sin(1);
    let (_, prepared, _) = prepare(reduction, drive, &sine)?;
    let vx0 = point.and_then(|p| p.get(VX0).cloned());
    Ok(steady_solve_prepared(reduction, s0, &prepared, vx0, initial) == Solve::NeutralStart)
}

/// One convention for the whole model, whatever the point: the settled motion where the symbolic
/// linearization has a closed form (so at every point), else the transient-free solution from
/// the start (a point whose rates happen to be rational gets it too).
fn steady_solve_prepared(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    prepared: &Prepared<'_>,
    vx0: Option<Rational>,
    initial: &InitialValues,
) -> Solve {
    let probe = solve::<FactoredFraction>(reduction, s0, prepared, 0, vx0, initial, Solve::Settled, &mut |_, _| {});
    match probe {
        Err(GeneralExpansionError::Linearization { source: crate::FlowError::Full(_), .. }) => Solve::NeutralStart,
        _ => Solve::Settled,
    }
}

/// The input's description, the solvers' form of it, and the other shapes' gaits.
fn prepare<'a>(
    reduction: &GeneralReduction,
    drive: Drive<'a>,
    sine: &'a PoissonSeries<Rational>,
) -> Result<(GeneralInput, Prepared<'a>, crate::general_angle::OtherShapes), GeneralExpansionError> {
    let input = match drive {
        Drive::Gait(g) => {
            check_gait(reduction, g)?;
            GeneralInput::Gait(g.clone())
        }
        Drive::Gaits(gaits) => GeneralInput::Gaits(gaits.to_vec()),
        Drive::Torque(None) => GeneralInput::Torque,
        Drive::Torque(Some(g)) => {
            if g.shape != reduction.shape {
                return Err(GeneralExpansionError::Gait(format!(
                    "the torque acts on the first shape, {}, not on {}",
                    reduction.shape, g.shape
                )));
            }
            GeneralInput::TorqueGait(g.clone())
        }
        Drive::Torques(gaits) => GeneralInput::Torques(gaits.to_vec()),
    };
    let mut others = Vec::new();
    let prepared = match drive {
        Drive::Gait(g) => Prepared::Angle(ShapeMotion::First(&g.waveform)),
        Drive::Gaits(gaits) => {
            let (motion, other) = several_shapes(reduction, gaits)?;
            others = other;
            Prepared::Angle(motion)
        }
        Drive::Torque(g) => Prepared::Torque(vec![(0, g.map_or(sine, |g| &g.waveform))]),
        Drive::Torques(gaits) => Prepared::Torque(torqued_shapes(reduction, gaits)?),
    };
    Ok((input, prepared, others))
}

/// The expansion and the other shapes' (s, τ) from a solution over a working field, in
/// canonical form (numbers leave their base here: call it while the base lives).
fn finished<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    input: GeneralInput,
    order: usize,
    mut solved: ModelSolution<C>,
) -> (GeneralExpansion, Vec<(String, Series, Series)>) {
    let others = canonical_others(std::mem::take(&mut solved.others));
    (assemble(reduction, s0, input, order, solved), others)
}

/// Whether the reduction's functions are of the shapes and momenta alone (every parameter
/// given a value).
fn parameter_free(reduction: &GeneralReduction) -> bool {
    let mut known: std::collections::HashSet<String> =
        reduction.shape_variables().into_iter().flat_map(|(_, names)| names).collect();
    known.extend(reduction.free.iter().map(|v| momentum_name(v)));
    let functions = reduction.body.iter().chain(&reduction.rates).chain(&reduction.torques).chain([&reduction.pivots]);
    functions.flat_map(|f| f.rf().variables()).all(|v| known.contains(&v))
}

/// The solver's other shapes (s, τ) in canonical form.
fn canonical_others<C: ExpansionCoeff>(
    o: Vec<(String, SeriesOver<C>, SeriesOver<C>)>,
) -> Vec<(String, Series, Series)> {
    o.into_iter().map(|(shape, x, tau)| (shape, canonical(&x), canonical(&tau))).collect()
}

/// Each torque gait's shape index in `moving` (0 the first, i its other shape i) and waveform,
/// checked: a shape of the model, at most once.
fn torqued_shapes<'g>(
    moving: &GeneralReduction,
    gaits: &'g [Gait],
) -> Result<Vec<(usize, &'g PoissonSeries<Rational>)>, GeneralExpansionError> {
    let mut out: Vec<(usize, &PoissonSeries<Rational>)> = Vec::new();
    for g in gaits {
        let index = std::iter::once(&moving.shape)
            .chain(moving.others.iter().map(|(s, _)| s))
            .position(|s| *s == g.shape)
            .ok_or_else(|| {
                GeneralExpansionError::Gait(format!("{} is not a shape of {}", g.shape, moving.model_name))
            })?;
        if out.iter().any(|(i, _)| *i == index) {
            return Err(GeneralExpansionError::Gait(format!("two torques on {}: give one per shape", g.shape)));
        }
        out.push((index, &g.waveform));
    }
    if out.is_empty() {
        return Err(GeneralExpansionError::Gait("no torque given: give one per driven shape".into()));
    }
    Ok(out)
}

/// The input as the solvers take it.
enum Prepared<'a> {
    /// The shapes' prescribed motion.
    Angle(ShapeMotion<'a>),
    /// The torques' waveforms: (shape index, g), index 0 the first shape.
    Torque(Vec<(usize, &'a PoissonSeries<Rational>)>),
}

/// The expansion over one coefficient field: [s − s0, θ, v_x, v_y, θ̇, τ], the basis rates, and
/// under torque input the other shapes' s and τ.
#[allow(clippy::too_many_arguments)]
fn solve<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    input: &Prepared<'_>,
    order: usize,
    vx0: Option<Rational>,
    initial: &InitialValues,
    how: Solve,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ModelSolution<C>, GeneralExpansionError> {
    match input {
        Prepared::Angle(motion) => {
            expand_general_angle_in::<C>(reduction, s0, motion, order, vx0, initial, how, progress)
        }
        Prepared::Torque(torques) => {
            expand_general_torque_in::<C>(reduction, s0, torques, order, vx0, initial, how, progress)
        }
    }
}
