//! # twistcar-paper-vehicle
//!
//! The paper's twistcar (Chakon & Or 2017) written out from its own equations and integrated
//! numerically: the dimensional model — nonholonomic constraints (2), singular mass matrix (3),
//! the 6×6 constrained system (4) solved with nalgebra at every right-hand-side evaluation — and
//! the nondimensional body-frame model (5)–(7) with the reduced (v, u, φ) equations (8)–(11)
//! evaluated *numerically*, so the symbolic engine's reduction of `models/twistcar.toml` can be
//! checked against them.
//!
//! It is the default vehicle's oracle: `simulate`, `verify` and `sweep --source simulation`
//! without `--model`, and the paper's figures, run it; every model file (the twistcar's
//! included) runs through `twistcar-numeric`'s matrix simulator instead, so the two integrations
//! of the same vehicle are independent of each other as well as of the symbolic crates.
//!
//! It owns the paper vehicle's mechanics as plain f64 code, its runs (angle or torque input,
//! corners of the input, sampling, summary) and their CSV/JSON. It is built on
//! `twistcar-numeric` (integrator, input signals) and must not know the symbolic crates.
//!
//! ```
//! use twistcar_paper_vehicle::{simulate, SimulationSpec};
//! let run = simulate(&SimulationSpec::paper_fig2(2.0), &mut |_| {}).unwrap();
//! let s = run.sample(1.0).unwrap();
//! assert!(s.constraint_residual < 1e-9);
//! ```

#![warn(missing_docs)]
pub mod body;
pub mod output;
pub mod simulation;
pub mod vehicle;

pub use body::{BodyModel, BodyVelocity, ReducedRates};
pub use simulation::{simulate, simulate_samples, Actuation, Sample, SampledRun, Simulation, SimulationSpec, Summary};
pub use vehicle::{Coords, Dynamics, Vehicle};
