//! # twistcar-numeric
//!
//! The numerical ground truth of the project: the full, dimensional twistcar model — nonholonomic
//! constraints (2), singular mass matrix (3), the 6×6 constrained system (4) solved with nalgebra
//! at every right-hand-side evaluation — integrated by an own DOP853 with dense output.
//! It also evaluates the nondimensional body-frame model (5)–(7) and the reduced (v, u, φ)
//! equations (8)–(11) *numerically*, so the symbolic engine can be checked against it.
//!
//! Any other vehicle comes as a [`MatrixVehicle`]: its body-frame matrices M(s), W(s), D(s) at a
//! shape, from which the constrained accelerations are solved the same way (with B from M by
//! Euler–Poincaré, in floating point) and integrated by the same DOP853; each shape is driven by
//! its angle or by its torque ([`ShapeInput`], [`ShapeDrive`]).
//!
//! It owns: the vehicle's mechanics as plain f64 code, inputs, the integrator, sampling, the
//! CSV/JSON output of runs, and the floating-point linear algebra other crates need (the
//! constrained maximum of a quadratic form behind the best gait). It must not know the symbolic crates (algebra, model, perturbation):
//! it shares no derivation code with them, which is what makes it independent evidence.
//!
//! ```
//! use twistcar_numeric::{simulate, SimulationSpec};
//! let run = simulate(&SimulationSpec::paper_fig2(2.0), &mut |_| {}).unwrap();
//! let s = run.sample(1.0).unwrap();
//! assert!(s.constraint_residual < 1e-9);
//! ```

#![warn(missing_docs)]
pub mod body;
mod dop853_tableau;
pub mod dynamics_error;
pub mod input;
pub mod integrator;
pub mod matrix_simulation;
pub mod matrix_vehicle;
pub mod output;
pub mod quadratic;
pub mod simulation;
pub mod vehicle;

pub use body::{BodyModel, BodyVelocity, ReducedRates};
pub use dynamics_error::DynamicsError;
pub use input::{Harmonic, InputSignal, InvalidSignal, Shape};
pub use integrator::{
    integrate, integrate_streaming, DenseStep, IntegrationError, IntegratorOptions, OdeSystem, Stats, Trajectory,
};
pub use matrix_simulation::{simulate_matrix_vehicle, MatrixRun, MatrixRunSpec, MatrixSample, ShapeDrive, ShapeInput};
pub use matrix_vehicle::{MatrixVehicle, ShapeForcing, ShapeValue, VehicleMatrices};
pub use quadratic::{maximize_on_family, maximize_quadratic, ConstrainedMaximum, QuadraticError};
pub use simulation::{
    least_squares_slope, simulate, simulate_samples, Actuation, Sample, SampledRun, Simulation, SimulationError,
    SimulationSpec, Summary,
};
pub use vehicle::{Coords, Dynamics, Vehicle};
