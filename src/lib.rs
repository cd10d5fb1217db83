//! # twistcar
//!
//! Facade of the twistcar workspace: re-exports the focused crates so that users (and the
//! top-level end-to-end tests) reach everything through one dependency. Data flows one way,
//! model → reduction → expansion → code generation / verification:
//!
//! - [`model`]: vehicles as model files, their reduction (Table 1), parameter domains.
//! - [`algebra`]: the exact term algebra (polynomials, rational functions, Poisson series).
//! - [`perturb`]: ε-expansions of the reduced equations, to any order.
//! - [`codegen`]: the coefficient functions emitted as Rust, C, Python, LaTeX, Markdown.
//! - [`numeric`]: the full-model simulator of any vehicle, the independent numerical ground truth.
//! - [`paper_vehicle`]: the paper's twistcar integrated from its own equations, the default
//!   vehicle's oracle.
//! - [`verify`]: series against integration of the full model, error slopes.
//! - [`shipped`]: the shipped vehicles' model files, by name (the paper's twistcar among them).
//! - [`sweep`]: what the caller evaluates (a closed form, simulations) over a grid, on all cores.
//! - [`geometry`]: a kinematic vehicle's local connection, constraint curvature and displacement
//!   per gait cycle, exactly.
//! - [`papercheck`]: the paper's printed formulas against the engine.
//! - [`figures`]: SVG figures of simulations and series (the paper's Figs. 2–8).
//! - [`files`]: outputs that never destroy a file, bounded inputs.
//! - [`cli`]: the `twistcar` command line.
//!
//! The generated series are not re-exported: `twistcar-solutions` (std only) is a dependency
//! of its own, so that neither the binary nor a user of the engine compiles them unasked.
//!
//! ```
//! use twistcar::paper_vehicle::{simulate, SimulationSpec};
//! let run = simulate(&SimulationSpec::paper_fig2(2.0), &mut |_| {}).unwrap();
//! assert!(run.summary(201).mean_forward_acceleration.is_finite());
//! ```

// Inlined, so that each crate's items are listed (and searchable) on this crate's pages.
#[doc(inline)]
pub use twistcar_algebra as algebra;
#[doc(inline)]
pub use twistcar_cli as cli;
#[doc(inline)]
pub use twistcar_codegen as codegen;
#[doc(inline)]
pub use twistcar_figures as figures;
#[doc(inline)]
pub use twistcar_files as files;
#[doc(inline)]
pub use twistcar_geometry as geometry;
#[doc(inline)]
pub use twistcar_model as model;
#[doc(inline)]
pub use twistcar_numeric as numeric;
#[doc(inline)]
pub use twistcar_paper_vehicle as paper_vehicle;
#[doc(inline)]
pub use twistcar_papercheck as papercheck;
#[doc(inline)]
pub use twistcar_perturb as perturb;
#[doc(inline)]
pub use twistcar_shipped as shipped;
#[doc(inline)]
pub use twistcar_sweep as sweep;
#[doc(inline)]
pub use twistcar_verify as verify;

/// The README's Rust snippets, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeSnippets;
