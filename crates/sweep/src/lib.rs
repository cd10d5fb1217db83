//! # twistcar-sweep
//!
//! Design sweeps: the twistcar's motion over a grid of parameters (α, β, v0), amplitudes ε and
//! times t, from a generated closed-form solution (`twistcar-solutions`) or from simulations of
//! the full constrained equations (`twistcar-numeric`, started as the series are, by
//! `twistcar-verify`'s run specs), spread over all cores with rayon.
//!
//! It owns: the grid ([`Axis`], [`Grid`]), what is evaluated ([`Source`]), the parallel run with
//! progress ([`sweep`], [`sweep_into`]) and its rows as CSV or JSON, written block by block
//! ([`CsvWriter`], [`JsonWriter`]); and any model's sweep over its own named axes
//! ([`ModelGrid`], [`sweep_model_into`], [`TableCsv`], [`TableJson`]), each point evaluated by
//! what the caller hands it. It must not
//! know how the series are derived or generated, nor how the equations are integrated: it calls
//! the generated modules and the simulator as any user would.
//!
//! ```
//! use twistcar_sweep::{sweep, Axis, Grid, Source, Solution};
//! let grid = Grid {
//!     alpha: Axis::list(vec![0.2]),
//!     beta: Axis::list(vec![0.5]),
//!     v0: Axis::list(vec![1.0]),
//!     eps: Axis::range(0.05, 0.2, 4).unwrap(),
//!     t: Axis::range(0.0, 10.0, 11).unwrap(),
//! };
//! let rows = sweep(&Source::Series(Solution::AngleTwistcar), &grid, &|_, _| {}).unwrap();
//! assert_eq!(rows.len(), 4 * 11);
//! assert!((rows[0].vx - 0.8).abs() < 1e-12); // (1 - alpha) v0 at t = 0
//! ```

#![warn(missing_docs)]

mod grid;
mod model;
mod output;
mod run;
mod source;

pub use grid::{Axis, AxisError, Grid, MAX_ROWS};
pub use model::{sweep_model_into, ModelGrid, PointEvaluator, PointSource};
pub use output::{CsvWriter, JsonWriter, RowWriter, TableCsv, TableJson, TableWriter, COLUMNS};
pub use run::{sweep, sweep_into, Row, SweepError};
pub use source::{SimulatedInput, Solution, Source};
