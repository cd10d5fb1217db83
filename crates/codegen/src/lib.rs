//! # twistcar-codegen
//!
//! Turns an expansion the engine computed into code other people import: a std-only Rust
//! module, a C99 header, a plain-Python module (floats or NumPy arrays), and LaTeX / Markdown
//! coefficient tables. Each coefficient is written from its exact rational function: the
//! numerator and denominator are split into shared factors (computed once, denominators checked
//! for zero), rational constants at full f64 precision. The Rust module holds them as tables
//! ([`Tabulated`]: monomials, sparse factor terms summed in double-double, signed factor powers)
//! walked by one small evaluator, so that a crate importing it compiles in seconds; C and Python
//! write each factor out in (compensated) multivariate Horner form. Evaluators build sin(nt),
//! cos(nt) by recurrence from one sin t, cos t and sum the ε-series by Horner. Terms of the full
//! torque series carry e^{(a₁ μ1 + a₂ μ2 + …) t}: the rates μ1, μ2, … are coefficient functions too, and
//! each evaluator computes one exponential per
//! distinct rate. Every evaluator checks its series' range as `twistcar-numeric` defines it (the
//! last order's term against the sum of the terms' magnitudes) and, the first time a series is
//! evaluated out of its range, warns once on stderr (Rust, C) or with a `SeriesRangeWarning`
//! (Python); each module has its switch to turn that off. Output is deterministic: the same
//! expansion gives the same bytes.
//!
//! It owns: the language-neutral module form ([`Module`]), the emitters, the set of modules
//! checked into `crates/solutions` ([`solutions`]), its writes (through `twistcar-files`, files
//! whose content is unchanged left untouched) and the drift check. It must
//! not know the mechanics (it receives expansions) or how results are verified, nor any vehicle
//! (it is handed a model, or the reduction of one).
//!
//! ```
//! use twistcar_codegen::{generate, Lang, Source};
//! let twistcar = twistcar_model::reduce(&twistcar_shipped::twistcar()).unwrap();
//! let file = generate(Lang::Python, &twistcar, &Source::angle_tc(2), "twistcar codegen (doc example)").unwrap();
//! assert_eq!(file.name, "angle_tc.py");
//! assert!(file.contents.contains("def coefficients(alpha, beta, v0):"));
//! ```

#![warn(missing_docs)]

mod builtin;
mod c;
mod files;
mod identifiers;
mod ir;
mod model_source;
mod python;
mod rust;
mod tables;
mod tabulated;
mod text;

pub use builtin::{Input, Source};
pub use files::{check, write_atomic, GeneratedFile, MAX_CHECKED_FILE};
pub use ir::{
    float_literal, horner, CodegenError, Coefficient, Exponential, Factor, Module, ModuleSpec, Needs, Oscillating,
    Oscillation, Quantity, SpecSeries, Term, OMEGA,
};
pub use model_source::ModelSource;
pub use tabulated::Tabulated;

use twistcar_model::ReducedEquations;
use twistcar_perturb::Configuration;

/// Output language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// A std-only Rust module.
    Rust,
    /// A C99 header.
    C,
    /// A plain-Python module (floats or NumPy arrays).
    Python,
    /// A LaTeX coefficient table.
    Latex,
    /// A Markdown coefficient table.
    Markdown,
}

impl Lang {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Rust => "rs",
            Self::C => "h",
            Self::Python => "py",
            Self::Latex => "tex",
            Self::Markdown => "md",
        }
    }
    /// The `--lang` value.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rust => "rust",
            Self::C => "c",
            Self::Python => "python",
            Self::Latex => "latex",
            Self::Markdown => "markdown",
        }
    }
}

/// Emits one module in one language.
pub fn emit(lang: Lang, m: &Module) -> GeneratedFile {
    let contents = match lang {
        Lang::Rust => rust::emit(m),
        Lang::C => c::emit(m),
        Lang::Python => python::emit(m),
        Lang::Latex => tables::latex(m),
        Lang::Markdown => tables::markdown(m),
    };
    GeneratedFile { name: format!("{}.{}", m.name, lang.extension()), contents }
}

/// Expands `reduced` as `source` says and emits.
pub fn generate(
    lang: Lang,
    reduced: &ReducedEquations,
    source: &Source,
    command: &str,
) -> Result<GeneratedFile, CodegenError> {
    Ok(emit(lang, &source.module(reduced, command)?))
}

/// The command that regenerates the checked-in `twistcar-solutions` modules.
pub const SOLUTIONS_COMMAND: &str = "cargo run --release -- codegen --solutions";
/// Where they live, relative to the workspace root.
pub const SOLUTIONS_DIR: &str = "crates/solutions/src";

/// The modules of `twistcar-solutions`: angle_tc and angle_rr through ε⁸, torque_tc (steady)
/// through ε⁴, torque_full_tc (from rest, with the transients) through ε³.
pub fn solutions_sources() -> Vec<Source> {
    vec![
        Source { input: Input::Angle, configuration: Configuration::Zero, order: 8 },
        Source { input: Input::Angle, configuration: Configuration::Pi, order: 8 },
        Source { input: Input::TorqueSteady, configuration: Configuration::Zero, order: 4 },
        Source { input: Input::TorqueFull, configuration: Configuration::Zero, order: 3 },
    ]
}

/// The checked-in generated files, regenerated in memory from `reduced`, the default vehicle's
/// reduction (`twistcar_shipped::twistcar()`).
pub fn solutions(reduced: &ReducedEquations) -> Result<Vec<GeneratedFile>, CodegenError> {
    solutions_sources().iter().map(|s| generate(Lang::Rust, reduced, s, SOLUTIONS_COMMAND)).collect()
}
