//! Why a simulation could not run or finish: the error of every simulator built on this crate.

use crate::dynamics_error::DynamicsError;
use crate::integrator::IntegrationError;
use std::fmt;

/// Why a simulation could not run or finish.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulationError {
    /// A parameter is out of range (the message names it).
    InvalidParameter(String),
    /// The vehicle or its start is unusable: a parameter out of range, or a start the
    /// constraints cannot hold.
    Dynamics(DynamicsError),
    /// The integrator stopped.
    Integration(IntegrationError),
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter(m) => f.write_str(m),
            Self::Dynamics(e) => e.fmt(f),
            Self::Integration(e) => write!(f, "integration failed: {e}"),
        }
    }
}

impl std::error::Error for SimulationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Dynamics(e) => Some(e),
            Self::Integration(e) => Some(e),
            Self::InvalidParameter(_) => None,
        }
    }
}

impl From<IntegrationError> for SimulationError {
    fn from(e: IntegrationError) -> Self {
        Self::Integration(e)
    }
}
