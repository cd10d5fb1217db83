//! One entry point for every expansion of a model's [`GeneralReduction`]: what drives it (a gait
//! of the first shape, gaits of several shapes, a torque on the first, or torques on several), symbolically or at a
//! parameter point, from given initial values.

use crate::gait::Gait;
use crate::general_angle::{
    assemble, check_gait, expand_general_angle_in, several_shapes, GeneralExpansion, GeneralExpansionError,
    GeneralInput, ShapeMotion, VX0,
};
use crate::general_torque::{expand_general_torque_in, TorqueSolution};
use crate::initial::InitialValues;
use crate::series::{canonical, ExpansionCoeff, Series, SeriesOver};
use crate::OperatingAngle;
use std::collections::HashMap;
use twistcar_algebra::{EpsSeries, FactoredFraction, PoissonSeries, Rational, RationalFunction, Ring};
use twistcar_model::GeneralReduction;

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
/// start at `initial`.
pub fn expand_general(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    drive: Drive<'_>,
    order: usize,
    point: Option<&HashMap<String, Rational>>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<GeneralExpansion, GeneralExpansionError> {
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
    let sine = PoissonSeries::sin(1);
    let mut others = Vec::new();
    let prepared = match drive {
        Drive::Gait(g) => Prepared::Angle(ShapeMotion::First(&g.waveform)),
        Drive::Gaits(gaits) => {
            let (motion, other) = several_shapes(reduction, gaits)?;
            others = other;
            Prepared::Angle(motion)
        }
        Drive::Torque(g) => Prepared::Torque(vec![(0, g.map_or(&sine, |g| &g.waveform))]),
        Drive::Torques(gaits) => Prepared::Torque(torqued_shapes(reduction, gaits)?),
    };
    let (mut e, solved_others) = match point {
        None => {
            let (w, mu, o) = solve::<FactoredFraction>(reduction, s0, &prepared, order, None, initial, progress)?;
            (assemble(reduction, s0, input, order, w, mu), canonical_others(o))
        }
        Some(p) => {
            let at = reduction.at_parameters(p)?;
            let (w, mu, o) =
                solve::<FactoredFraction>(&at, s0, &prepared, order, p.get(VX0).cloned(), initial, progress)?;
            (assemble(reduction, s0, input, order, w, mu), canonical_others(o))
        }
    };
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
fn solve<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    input: &Prepared<'_>,
    order: usize,
    vx0: Option<Rational>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<TorqueSolution<C>, GeneralExpansionError> {
    match input {
        Prepared::Angle(motion) => {
            let (w, mu) = expand_general_angle_in::<C>(reduction, s0, motion, order, vx0, initial, progress)?;
            Ok((w, mu, Vec::new()))
        }
        Prepared::Torque(torques) => {
            expand_general_torque_in::<C>(reduction, s0, torques, order, vx0, initial, progress)
        }
    }
}
