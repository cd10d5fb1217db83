//! One entry point for every expansion of a model's [`GeneralReduction`]: what drives it (a gait
//! of the first shape, gaits of several shapes, or a torque on the first), symbolically or at a
//! parameter point, from given initial values.

use crate::gait::Gait;
use crate::general_angle::{
    assemble, check_gait, expand_general_angle_in, several_shapes, GeneralExpansion, GeneralExpansionError,
    GeneralInput, ShapeMotion, VX0,
};
use crate::general_torque::expand_general_torque_in;
use crate::initial::InitialValues;
use crate::series::{ExpansionCoeff, Series, SeriesOver};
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
        Drive::Torque(g) => Prepared::Torque(g.map_or(&sine, |g| &g.waveform)),
    };
    let mut e = match point {
        None => {
            let (w, mu) = solve::<FactoredFraction>(reduction, s0, &prepared, order, None, initial, progress)?;
            assemble(reduction, s0, input, order, w, mu)
        }
        Some(p) => {
            let at = reduction.at_parameters(p)?;
            let (w, mu) = solve::<RationalFunction>(&at, s0, &prepared, order, p.get(VX0).cloned(), initial, progress)?;
            assemble(reduction, s0, input, order, w, mu)
        }
    };
    e.other_shapes = others
        .into_iter()
        .map(|(shape, g)| {
            let x: Series = EpsSeries::new(vec![PoissonSeries::zero(), g.map(RationalFunction::from_rational)], order);
            (shape, x)
        })
        .collect();
    Ok(e)
}

/// The input as the solvers take it.
enum Prepared<'a> {
    /// The shapes' prescribed motion.
    Angle(ShapeMotion<'a>),
    /// The torque's waveform on the first shape.
    Torque(&'a PoissonSeries<Rational>),
}

/// The expansion over one coefficient field: [s − s0, θ, v_x, v_y, θ̇, τ] and the basis rates.
fn solve<C: ExpansionCoeff>(
    reduction: &GeneralReduction,
    s0: impl Into<OperatingAngle> + Copy,
    input: &Prepared<'_>,
    order: usize,
    vx0: Option<Rational>,
    initial: &InitialValues,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<([SeriesOver<C>; 6], [C; 2]), GeneralExpansionError> {
    match input {
        Prepared::Angle(motion) => expand_general_angle_in::<C>(reduction, s0, motion, order, vx0, initial, progress),
        Prepared::Torque(waveform) => {
            expand_general_torque_in::<C>(reduction, s0, waveform, order, vx0, initial, progress)
        }
    }
}
