//! Why a comparison could not be made: the failing step (reduction, expansion, exact
//! evaluation, simulation, the model at a point, or the request), with its own message.

use std::fmt;

/// Why a comparison could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum VerifyError {
    /// The reduced equations could not be derived.
    Reduction(String),
    /// The series to check could not be formed.
    Expansion(String),
    /// A series could not be evaluated exactly at a point (a missing value, a vanishing
    /// denominator).
    Evaluation(twistcar_algebra::AlgebraError),
    /// A simulation failed; the message names the run.
    Simulation(String),
    /// A model file's entries cannot be evaluated at a point.
    Model(String),
    /// The request does not fit the method (a gait the reduction cannot expand, a time outside
    /// the window).
    Request(String),
}

impl fmt::Display for VerifyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Reduction(m) | Self::Expansion(m) | Self::Simulation(m) | Self::Model(m) | Self::Request(m) => {
                f.write_str(m)
            }
            Self::Evaluation(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for VerifyError {}

impl VerifyError {
    /// The same error with `context` (a point, a run) in front of its message.
    pub fn at(self, context: &str) -> Self {
        let with = |m: String| format!("{context}: {m}");
        match self {
            Self::Reduction(m) => Self::Reduction(with(m)),
            Self::Expansion(m) => Self::Expansion(with(m)),
            Self::Evaluation(e) => Self::Expansion(with(e.to_string())),
            Self::Simulation(m) => Self::Simulation(with(m)),
            Self::Model(m) => Self::Model(with(m)),
            Self::Request(m) => Self::Request(with(m)),
        }
    }
}

impl From<twistcar_algebra::AlgebraError> for VerifyError {
    fn from(e: twistcar_algebra::AlgebraError) -> Self {
        Self::Evaluation(e)
    }
}

impl From<twistcar_model::ReductionError> for VerifyError {
    fn from(e: twistcar_model::ReductionError) -> Self {
        Self::Reduction(e.to_string())
    }
}

impl From<twistcar_perturb::ExpansionError> for VerifyError {
    fn from(e: twistcar_perturb::ExpansionError) -> Self {
        Self::Expansion(e.to_string())
    }
}

impl From<twistcar_perturb::GeneralExpansionError> for VerifyError {
    fn from(e: twistcar_perturb::GeneralExpansionError) -> Self {
        Self::Expansion(e.to_string())
    }
}

impl From<twistcar_numeric::SimulationError> for VerifyError {
    fn from(e: twistcar_numeric::SimulationError) -> Self {
        Self::Simulation(e.to_string())
    }
}

impl From<twistcar_perturb::ProblemError> for VerifyError {
    fn from(e: twistcar_perturb::ProblemError) -> Self {
        use twistcar_perturb::ProblemError as P;
        match e {
            P::Angle(a) => Self::Evaluation(a),
            P::Torque(t) => Self::from(t),
            P::General { source, .. } => Self::from(source),
            P::Reduction { source, .. } => Self::from(source),
            P::Model(m) => Self::Model(m.to_string()),
            P::GeneralReduction(m) => Self::Model(m.to_string()),
            P::Point(m) | P::TooLarge(m) => Self::Request(m),
            e @ P::Undetermined { .. } => Self::Request(e.to_string()),
        }
    }
}
