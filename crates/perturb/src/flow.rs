//! Which solver an order of a general expansion goes through. With the linearization's
//! eigenvalues rational, [`LinearFlow`] gives the full solution from the start, transients
//! e^{μt} included; the steady series is then that solution without its exponential terms — the
//! motion a start from the base state settles into, the offset the transients leave in the
//! neutral directions included. Where they are not (irrational or complex rates, blocks larger
//! than 2×2), the steady series come from [`SteadyFlow`], which needs no eigenvalue: the
//! transient-free solution whose neutral part starts at the start's (the transients' offset,
//! which has no closed form there, is left out) — the `--mode full` / `--mode steady` choice.

use crate::linear_flow::{LinearFlow, LinearFlowError};
use crate::series::ExpansionCoeff;
use crate::steady_flow::{SteadyFlow, SteadyFlowError};
use twistcar_algebra::PoissonSeries;

/// What each order of a general expansion is solved for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Solve {
    /// The full solution from the start (`--mode full`).
    Full,
    /// The steady series as the full solution without its exponential terms (dropped by the
    /// caller at the end): [`SteadyConvention::Settled`].
    Settled,
    /// The transient-free solution directly: [`SteadyConvention::NeutralStart`].
    NeutralStart,
}

/// Why a flow could not be prepared or an order not solved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FlowError {
    /// The full solution's closed form (the eigenvalues) is out of reach.
    Full(LinearFlowError),
    /// The transient-free solution does not exist (a resonance) or failed.
    Steady(SteadyFlowError),
}

impl std::fmt::Display for FlowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FlowError::Full(e) => e.fmt(f),
            FlowError::Steady(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for FlowError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FlowError::Full(e) => Some(e),
            FlowError::Steady(e) => Some(e),
        }
    }
}

/// The solver of ż = A z + r for one expansion.
pub(crate) enum Flow<C> {
    /// z(0) given, transients e^{μt} included (in steady mode the caller drops them at the end).
    Full(LinearFlow<C>),
    /// The transient-free solution, its neutral part starting where the start's does.
    Steady(SteadyFlow<C>),
}

/// How the steady series of a general expansion were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SteadyConvention {
    /// The full solution from the base state without its exponential terms: the motion it
    /// settles into (the transients' offset in the neutral directions kept).
    Settled,
    /// The transient-free solution with its neutral part starting at the given start (no closed
    /// form for the transients: the offset they leave is not included).
    NeutralStart,
}

impl<C: ExpansionCoeff> Flow<C> {
    /// The solver for A; `names` name the variables in refusals.
    pub(crate) fn new(a: Vec<Vec<C>>, names: &[String], solve: Solve) -> Result<Self, FlowError> {
        Ok(match solve {
            Solve::Full | Solve::Settled => Flow::Full(LinearFlow::new(a, names).map_err(FlowError::Full)?),
            Solve::NeutralStart => Flow::Steady(SteadyFlow::new(a).map_err(FlowError::Steady)?),
        })
    }

    /// How a steady series from this flow is found.
    pub(crate) fn convention(&self) -> SteadyConvention {
        match self {
            Flow::Full(_) => SteadyConvention::Settled,
            Flow::Steady(_) => SteadyConvention::NeutralStart,
        }
    }

    /// The basis rates of the series' exponential factors (none in the steady series).
    pub(crate) fn rates(&self) -> Vec<C> {
        match self {
            Flow::Full(f) => f.rates().to_vec(),
            Flow::Steady(_) => Vec::new(),
        }
    }

    /// Whether a start off the steady solution carries transients (a nonzero eigenvalue).
    pub(crate) fn has_transients(&self) -> bool {
        match self {
            Flow::Full(f) => !f.rates().is_empty(),
            Flow::Steady(f) => f.has_transients(),
        }
    }

    /// Order k's solution from its forcing `r` and the start's ε^k part.
    pub(crate) fn solve_from(&self, r: &[PoissonSeries<C>], start: &[C]) -> Result<Vec<PoissonSeries<C>>, FlowError> {
        match self {
            Flow::Full(f) => Ok(f.solve_from(r, start)),
            Flow::Steady(f) => f.solve_from(r, start).map_err(FlowError::Steady),
        }
    }
}
