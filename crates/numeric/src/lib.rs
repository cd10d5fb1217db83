//! # twistcar-numeric
//!
//! The numerical ground truth of the project for any vehicle: a [`MatrixVehicle`] gives its
//! body-frame matrices M(s), W(s), D(s) at a shape, from which the constrained accelerations are
//! solved at every right-hand-side evaluation (with B from M by Euler–Poincaré, in floating
//! point) and integrated by an own DOP853 with dense output; each shape is driven by its angle or
//! by its torque ([`ShapeInput`], [`ShapeDrive`]).
//!
//! It owns: the constrained mechanics of a matrix vehicle as plain f64 code, input signals, the
//! integrator, sampling, the CSV/JSON output of runs, the least-squares slope measurements are
//! fitted with, a truncated series' range estimate ([`series_range`]), and the floating-point
//! linear algebra other crates need (the constrained maximum of a quadratic form behind the best
//! gait, the simplex search behind its finite-amplitude optimum). It must not know the symbolic crates (algebra,
//! model, perturbation) — it shares no derivation code with them, which is what makes it
//! independent evidence — nor any particular vehicle: the paper's twistcar, integrated from its
//! own equations, is `twistcar-paper-vehicle`, built on this crate.
//!
//! ```
//! use twistcar_numeric::{integrate, DynamicsError, IntegratorOptions, OdeSystem};
//! // y' = -y from y(0) = 1: y(1) = 1/e.
//! struct Decay;
//! impl OdeSystem for Decay {
//!     fn dim(&self) -> usize { 1 }
//!     fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), DynamicsError> {
//!         dy[0] = -y[0];
//!         Ok(())
//!     }
//! }
//! let run = integrate(&mut Decay, 0.0, &[1.0], 1.0, &IntegratorOptions::default(), &mut |_| {}).unwrap();
//! assert!((run.y_end()[0] - (-1.0f64).exp()).abs() < 1e-9);
//! ```

#![warn(missing_docs)]
mod dop853_tableau;
pub mod dynamics_error;
pub mod fit;
pub mod input;
pub mod integrator;
pub mod matrix_simulation;
pub mod matrix_vehicle;
pub mod nelder_mead;
pub mod output;
pub mod quadratic;
pub mod series_range;
pub mod simulation_error;

pub use dynamics_error::DynamicsError;
pub use fit::least_squares_slope;
pub use input::{Harmonic, InputSignal, InvalidSignal, Shape};
pub use integrator::{
    integrate, integrate_streaming, DenseStep, IntegrationError, IntegratorOptions, OdeSystem, Stats, Trajectory,
};
pub use matrix_simulation::{simulate_matrix_vehicle, MatrixRun, MatrixRunSpec, MatrixSample, ShapeDrive, ShapeInput};
pub use matrix_vehicle::{MatrixVehicle, ShapeForcing, ShapeValue, VehicleMatrices};
pub use nelder_mead::{maximize_simplex, SimplexMaximum, SimplexOptions};
pub use quadratic::{maximize_on_family, maximize_quadratic, maximize_ratio, ConstrainedMaximum, QuadraticError};
pub use series_range::{last_term_fraction, SERIES_RANGE_TOLERANCE};
pub use simulation_error::SimulationError;
