//! # twistcar-geometry
//!
//! The geometric view of a principally kinematic vehicle (one whose constraints leave no body
//! velocity free: the wheeled snake, trailers): its body velocity is the gait's alone,
//! ξ = (v_x, v_y, θ̇) = −A(s) ṡ, and a small gait's net motion per cycle is the area it
//! encloses in shape space times the constraint curvature. What the MATLAB toolbox sysplotter
//! draws from grids, exactly: rational functions of the shapes' cosines and sines.
//!
//! It owns: the local connection read off the general reduction with every shape moving
//! ([`Connection`]), its constraint curvature for two shapes ([`Connection::curvature`], the
//! exterior derivative minus the Lie bracket, in the body frame), the signed area a gait
//! encloses ([`enclosed_area_over_pi`]) and the displacement per cycle to ε²
//! ([`CycleDisplacement`]), and the fields sampled over the shape space for pictures
//! ([`ShapeGrid`]). It must not know any vehicle, how the reduction was derived, how the
//! pictures are drawn, or the command line.
//!
//! Convention (derived in docs/geometry.md, checked there against the series and the
//! simulation): for s(t) = s0 + ε ρ(t) over one period, the body-frame displacement is
//! g(0)⁻¹ g(T) = exp(−ε² S F(s0)) + O(ε³), with S = ∮ ρ₁ dρ₂ (counterclockwise positive) and
//! F = ∂₁A₂ − ∂₂A₁ − [A₁, A₂], [·,·] the matrix commutator of se(2):
//! [(x₁, y₁, θ₁), (x₂, y₂, θ₂)] = (θ₂ y₁ − θ₁ y₂, θ₁ x₂ − θ₂ x₁, 0).

#![warn(missing_docs)]

mod connection;
mod curvature;
mod cycle;
mod field;
mod trig;

pub use connection::Connection;
pub use cycle::{enclosed_area_over_pi, CycleDisplacement};
pub use field::{ShapeGrid, COMPONENTS};

use std::fmt;

/// Why a geometric quantity cannot be formed.
#[derive(Debug)]
pub enum GeometryError {
    /// The vehicle has momentum variables: its motion is not the gait's alone.
    NotKinematic {
        /// The model's name.
        model: String,
        /// Its momentum variables' velocities.
        free: Vec<String>,
    },
    /// The curvature is defined here for two shapes (a 2-form on a plane of shapes).
    ShapeCount {
        /// The model's name.
        model: String,
        /// How many shapes it has.
        shapes: usize,
    },
    /// The body velocity is not linear in the shape rates (accelerations or products appear).
    NotLinearInRates {
        /// The model's name.
        model: String,
    },
    /// A gait is not a periodic trigonometric polynomial in t.
    NotPeriodic {
        /// Which shape's gait.
        shape: String,
    },
    /// The connection or curvature is not defined at the operating point: the constraints
    /// do not determine the body velocity there (a singular configuration).
    Singular {
        /// The point, `s1 = ..., s2 = ...`.
        point: String,
    },
    /// The exact arithmetic failed (a size limit, a value missing).
    Algebra(twistcar_algebra::AlgebraError),
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotKinematic { model, free } => write!(
                f,
                "{model} is not principally kinematic: its constraints leave {} free (momentum variables), so its \
                 motion is not the gait's alone and has no local connection of this kind",
                free.join(", ")
            ),
            Self::ShapeCount { model, shapes } => write!(
                f,
                "{model} has {shapes} shape{}: the constraint curvature and the displacement per cycle are formed \
                 for two shapes (a plane of shapes)",
                if *shapes == 1 { "" } else { "s" }
            ),
            Self::NotLinearInRates { model } => {
                write!(f, "{model}: the body velocity is not linear in the shape rates, so it has no local connection")
            }
            Self::NotPeriodic { shape } => {
                write!(f, "the gait of {shape} is not periodic (it grows with t or decays): it encloses no area")
            }
            Self::Singular { point } => write!(
                f,
                "the constraints do not determine the body velocity at {point} (a singular configuration: the \
                 pivots vanish there); choose an operating point off it"
            ),
            Self::Algebra(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for GeometryError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Algebra(e) => Some(e),
            _ => None,
        }
    }
}

impl From<twistcar_algebra::AlgebraError> for GeometryError {
    fn from(e: twistcar_algebra::AlgebraError) -> Self {
        Self::Algebra(e)
    }
}
