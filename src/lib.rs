//! # twistcar
//!
//! Facade of the twistcar workspace: re-exports the focused crates so that users (and the
//! top-level end-to-end tests) reach everything through one dependency.
//!
//! - [`numeric`]: the full-model simulator, the independent numerical ground truth.
//! - [`algebra`]: the exact term algebra.
//! - [`model`]: the vehicle as symbolic data and its reduction (Table 1).
//! - [`perturb`]: ε-expansions of the reduced equations.
//! - [`verify`]: series against integration of the full model.
//! - [`codegen`]: the coefficient functions emitted as Rust, C, Python, LaTeX, Markdown.
//! - [`solutions`]: the generated series, checked in, std only.
//! - [`papercheck`]: the paper's printed formulas against the engine.
//! - [`figures`]: SVG figures of simulations.
//! - [`cli`]: the `twistcar` command line.

pub use twistcar_algebra as algebra;
pub use twistcar_cli as cli;
pub use twistcar_codegen as codegen;
pub use twistcar_figures as figures;
pub use twistcar_model as model;
pub use twistcar_numeric as numeric;
pub use twistcar_papercheck as papercheck;
pub use twistcar_perturb as perturb;
pub use twistcar_solutions as solutions;
pub use twistcar_verify as verify;
