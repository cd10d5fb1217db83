//! # twistcar-sweep
//!
//! Design sweeps: a vehicle's motion over a grid of named parameters, amplitudes ε and times t,
//! from what the caller hands it — a closed form evaluated at every (ε, t) of a point (a
//! generated module, an exact expansion at the point), or one simulation per point and
//! amplitude — spread over all cores with rayon, its rows written block by block as CSV or JSON.
//!
//! It owns: the grid ([`Axis`], [`Grid`]: named axes, ε, t, their size and range checks), the
//! parallel run with progress ([`sweep`], [`sweep_into`], [`Source`]), the series' range check
//! ([`series_range`]: the last order's term against the sum), its cut into shards for
//! schedulers ([`Shard`], [`sweep_shard_into`]) and the rows' text
//! ([`TableCsv`], [`TableJson`]). It must not know any vehicle, its parameters' names or
//! domains, nor how the series are derived or the equations integrated: the CLI builds the
//! sources from the model, the generated modules and the simulator.
//!
//! ```
//! use twistcar_sweep::{sweep, Axis, Grid, PointEvaluator, Source, SourceError};
//! let grid = Grid {
//!     axes: vec![("v0".to_string(), Axis::list(vec![1.0, 2.0]))],
//!     eps: Axis::range(0.05, 0.2, 4).unwrap(),
//!     t: Axis::range(0.0, 10.0, 11).unwrap(),
//! };
//! // x(t) = v0 t + eps sin t, say.
//! let series = |p: &[f64]| -> Result<PointEvaluator, SourceError> {
//!     let v0 = p[0];
//!     Ok(Box::new(move |eps, t| vec![v0 * t + eps * t.sin()]))
//! };
//! let rows = sweep(&grid, Source::Series(&series), &|_, _| {}).unwrap();
//! assert_eq!(rows.len(), 2 * 4 * 11);
//! assert_eq!(rows[1], [1.0, 0.05, 1.0, 1.0 + 0.05 * 1f64.sin()]); // v0, eps, t, x
//! ```

#![warn(missing_docs)]

mod grid;
mod output;
mod run;
pub mod series_range;
mod source;

pub use grid::{Axis, AxisError, Grid, MAX_ROWS, MAX_SIMULATED_TIME};
pub use output::{TableBinary, TableCsv, TableJson, TableWriter};
pub use run::{sweep, sweep_into, sweep_shard_into, Shard, SweepError, SweepReport, MAX_SIMULATED_TIMES};
pub use series_range::{RangeExcess, SERIES_RANGE_TOLERANCE};
pub use source::{PointEvaluator, PointSource, RunSource, Source, SourceError};
