//! Why the paper check could not be made: the transcription is malformed, the engine failed,
//! or a simulation failed.

use std::fmt;

/// Why the paper check could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum PaperCheckError {
    /// The transcription in `data/` is malformed (a line, a key, a printed formula).
    Transcription(String),
    /// The engine could not derive what a formula is held against.
    Engine(String),
    /// A simulation behind a verdict failed.
    Simulation(twistcar_verify::VerifyError),
}

impl fmt::Display for PaperCheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Transcription(m) | Self::Engine(m) => f.write_str(m),
            Self::Simulation(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PaperCheckError {}

impl From<twistcar_verify::VerifyError> for PaperCheckError {
    fn from(e: twistcar_verify::VerifyError) -> Self {
        Self::Simulation(e)
    }
}

impl From<twistcar_algebra::AlgebraError> for PaperCheckError {
    fn from(e: twistcar_algebra::AlgebraError) -> Self {
        Self::Engine(e.to_string())
    }
}

impl From<twistcar_model::ReductionError> for PaperCheckError {
    fn from(e: twistcar_model::ReductionError) -> Self {
        Self::Engine(e.to_string())
    }
}

impl From<twistcar_perturb::ExpansionError> for PaperCheckError {
    fn from(e: twistcar_perturb::ExpansionError) -> Self {
        Self::Engine(e.to_string())
    }
}
