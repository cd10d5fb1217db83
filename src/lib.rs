//! # twistcar
//!
//! Facade of the twistcar workspace: re-exports the focused crates so that users (and the
//! top-level end-to-end tests) reach everything through one dependency.
//!
//! - [`numeric`]: the full-model simulator, the independent numerical ground truth.
//! - [`algebra`]: the exact term algebra.
//! - [`figures`]: SVG figures of simulations.
//! - [`cli`]: the `twistcar` command line.

pub use twistcar_algebra as algebra;
pub use twistcar_cli as cli;
pub use twistcar_figures as figures;
pub use twistcar_numeric as numeric;
