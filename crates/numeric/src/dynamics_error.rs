//! Why the equations of motion could not be evaluated at a state: the one error every
//! right-hand side, vehicle and matrix solve of this crate returns, each case with its data.

use std::fmt;

/// Why the equations of motion (or a consistent start) could not be formed at a state.
#[derive(Clone, Debug, PartialEq)]
pub enum DynamicsError {
    /// A vehicle parameter is out of range.
    Parameter {
        /// Its name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        range: &'static str,
    },
    /// A linear system of the motion has no (finite) solution; says which and why.
    Singular(&'static str),
    /// The constrained system for the accelerations is singular at these shape angles.
    Undetermined {
        /// The shape angles.
        shape: Vec<f64>,
    },
    /// The accelerations came out infinite or NaN at these shape angles.
    NotFinite {
        /// The shape angles.
        shape: Vec<f64>,
    },
    /// The velocities left to solve for cannot meet the constraints at t = 0.
    Inconsistent {
        /// The rank the free velocities span.
        rank: usize,
        /// The number of constraints.
        constraints: usize,
    },
    /// The vehicle's own evaluation refused the state, with its message: a model file's entry
    /// dividing by zero there, or a dedicated vehicle's own singular configuration.
    Model(String),
}

impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter { name, value, range } => {
                write!(f, "{name} = {} is out of range: need {range}", crate::output::message_number(*value))
            }
            Self::Singular(why) => f.write_str(why),
            Self::Undetermined { shape } => {
                write!(f, "the accelerations are not determined at shape {shape:?}: the constrained system is singular")
            }
            Self::NotFinite { shape } => write!(f, "the accelerations are not finite at shape {shape:?}"),
            Self::Inconsistent { rank, constraints } => write!(
                f,
                "the constraints cannot hold at t = 0: the velocities left to solve for span rank {rank} of the \
                 {constraints} constraints (a singular configuration, or an initial value given that the \
                 constraints determine)"
            ),
            Self::Model(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for DynamicsError {}
