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
//! torque series carry e^{(a μ1 + b μ2) t}: the rates μ1, μ2 are coefficient functions too, and
//! each evaluator computes one exponential per
//! distinct rate. Output is deterministic: the same expansion gives the same bytes.
//!
//! It owns: the language-neutral module form ([`Module`]), the emitters, the set of modules
//! checked into `crates/solutions` ([`solutions`]), atomic writes and the drift check. It must
//! not know the mechanics (it receives expansions) or how results are verified.
//!
//! ```
//! use twistcar_codegen::{generate, Lang, Source};
//! let file = generate(Lang::Python, &Source::angle_tc(2), "twistcar codegen (doc example)").unwrap();
//! assert_eq!(file.name, "angle_tc.py");
//! assert!(file.contents.contains("def coefficients(alpha, beta, v0):"));
//! ```

#![warn(missing_docs)]

mod c;
mod identifiers;
mod ir;
mod model_source;
mod python;
mod rust;
mod tables;
mod tabulated;
mod text;

pub use ir::{float_literal, horner, CodegenError, Coefficient, Factor, Module, ModuleSpec, Needs, Quantity, Term};
pub use model_source::ModelSource;
pub use tabulated::Tabulated;

use std::path::{Path, PathBuf};
use twistcar_perturb::{expand_angle, expand_torque, Configuration, Series, TorqueMode};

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

/// Which expansion a module holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// φ = φ0 + ε sin t.
    Angle,
    /// τ = ε sin t, steady solution.
    TorqueSteady,
    /// τ = ε sin t from rest (φ(0) = φ0, u(0) = 0, v(0) = v0), transients e^{(aμ1 + bμ2)t} included.
    TorqueFull,
}

/// An expansion to generate code from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Source {
    /// Which input.
    pub input: Input,
    /// The operating angle.
    pub configuration: Configuration,
    /// The order of ε.
    pub order: usize,
}

impl Source {
    /// The twistcar angle expansion (φ0 = 0).
    pub fn angle_tc(order: usize) -> Self {
        Self { input: Input::Angle, configuration: Configuration::Twistcar, order }
    }
    /// Module name: `angle_tc`, `angle_rr`, `torque_tc`, `torque_rr`, `torque_full_tc`, `torque_full_rr`.
    pub fn module_name(&self) -> String {
        let i = match self.input {
            Input::Angle => "angle",
            Input::TorqueSteady => "torque",
            Input::TorqueFull => "torque_full",
        };
        let c = match self.configuration {
            Configuration::Twistcar => "tc",
            Configuration::RollerRacer => "rr",
        };
        format!("{i}_{c}")
    }
    /// Builds the language-neutral module (runs the expansion).
    pub fn module(&self, command: &str) -> Result<Module, CodegenError> {
        let reduced = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar())
            .map_err(|e| CodegenError(e.to_string()))?;
        let err = |e: &dyn std::fmt::Display| CodegenError(e.to_string());
        let mut rates = None;
        let (title, quantities): (String, Vec<(&'static str, &'static str, Series)>) = match self.input {
            Input::Angle => {
                let e = expand_angle(&reduced, self.configuration, self.order, &mut |_, _| {}).map_err(|e| err(&e))?;
                let title = format!(
                    "Twistcar under the steering angle phi = {} + eps sin t: closed-form series through eps^{}.",
                    self.configuration.phi0_name(),
                    self.order
                );
                let q = vec![
                    ("v", "Reduced forward speed v", e.v),
                    ("u", "Reduced steering rate u", e.u),
                    ("theta", "Body angle theta", e.theta),
                    ("vx", "Body-frame forward velocity v_x", e.vx),
                    ("vy", "Body-frame lateral velocity v_y", e.vy),
                    ("phi", "Steering angle phi - phi0", e.phi),
                    ("tau", "Steering torque tau the motion needs", e.tau),
                ];
                (title, q)
            }
            Input::TorqueSteady | Input::TorqueFull => {
                let mode = if self.input == Input::TorqueFull { TorqueMode::Full } else { TorqueMode::Steady };
                let e = expand_torque(&reduced, self.configuration, mode, self.order, &mut |_, _| {})
                    .map_err(|e| err(&e))?;
                let title = match mode {
                    TorqueMode::Steady => format!(
                        "Twistcar under the steering torque tau = eps sin t about phi0 = {}: steady (transient-free) series through eps^{}.",
                        self.configuration.phi0_name(),
                        self.order
                    ),
                    TorqueMode::Full => format!(
                        "Twistcar under the steering torque tau = eps sin t from rest at phi0 = {}: full series (transients exp(mu t) included) through eps^{}.",
                        self.configuration.phi0_name(),
                        self.order
                    ),
                };
                if mode == TorqueMode::Full {
                    rates = Some(e.linearization.eigenvalues.clone());
                }
                let q = vec![
                    ("v", "Reduced forward speed v", e.v),
                    ("u", "Reduced steering rate u", e.u),
                    ("theta", "Body angle theta", e.theta),
                    ("vx", "Body-frame forward velocity v_x", e.vx),
                    ("vy", "Body-frame lateral velocity v_y", e.vy),
                    ("phi", "Steering angle phi - phi0", e.phi),
                    ("tau", "Steering torque tau (the input)", e.tau),
                ];
                (title, q)
            }
        };
        let phi0 = self.configuration.phi0();
        Module::new(ModuleSpec {
            name: self.module_name(),
            title,
            command: command.to_string(),
            order: self.order,
            phi0,
            parameters: ["alpha", "beta", "v0"].map(String::from).to_vec(),
            quantities: quantities.iter().map(|(n, d, s)| (*n, *d, s)).collect(),
            rates,
        })
    }
}

/// A generated file: its name (relative to the output directory) and contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// File name, relative to the output directory.
    pub name: String,
    /// The file's text.
    pub contents: String,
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

/// Expands and emits.
pub fn generate(lang: Lang, source: &Source, command: &str) -> Result<GeneratedFile, CodegenError> {
    Ok(emit(lang, &source.module(command)?))
}

/// The command that regenerates the checked-in `twistcar-solutions` modules.
pub const SOLUTIONS_COMMAND: &str = "cargo run --release -- codegen --solutions";
/// Where they live, relative to the workspace root.
pub const SOLUTIONS_DIR: &str = "crates/solutions/src";

/// The modules of `twistcar-solutions`: angle_tc and angle_rr through ε⁸, torque_tc (steady)
/// through ε⁴, torque_full_tc (from rest, with the transients) through ε³.
pub fn solutions_sources() -> Vec<Source> {
    vec![
        Source { input: Input::Angle, configuration: Configuration::Twistcar, order: 8 },
        Source { input: Input::Angle, configuration: Configuration::RollerRacer, order: 8 },
        Source { input: Input::TorqueSteady, configuration: Configuration::Twistcar, order: 4 },
        Source { input: Input::TorqueFull, configuration: Configuration::Twistcar, order: 3 },
    ]
}

/// The checked-in generated files, regenerated in memory.
pub fn solutions() -> Result<Vec<GeneratedFile>, CodegenError> {
    solutions_sources().iter().map(|s| generate(Lang::Rust, s, SOLUTIONS_COMMAND)).collect()
}

/// Writes a file atomically: a temporary file in the same directory, then a rename; the
/// temporary is removed if either fails. A file whose content is already identical is left
/// untouched (its modification time too, so builds that depend on it stay fresh).
pub fn write_atomic(dir: &Path, file: &GeneratedFile) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(&file.name);
    if read_bounded(&path, file.contents.len() as u64).is_ok_and(|old| old == file.contents) {
        return Ok(path);
    }
    let tmp = dir.join(format!(".{}.tmp{}", file.name, std::process::id()));
    std::fs::write(&tmp, &file.contents).and_then(|_| std::fs::rename(&tmp, &path)).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })?;
    Ok(path)
}

/// Largest checked-in file `check` reads (the biggest generated module is ~2 MB).
pub const MAX_CHECKED_FILE: u64 = 64 << 20;

/// Reads a regular file of at most `limit` bytes: a FIFO, a device (a symlink to /dev/zero) or
/// a huge file is refused without reading it, so a check can neither hang nor exhaust memory.
fn read_bounded(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind, Read};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    if meta.len() > limit {
        return Err(Error::new(ErrorKind::InvalidInput, format!("larger than {limit} bytes")));
    }
    let mut text = String::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_string(&mut text)?;
    if text.len() as u64 > limit {
        return Err(Error::new(ErrorKind::InvalidInput, format!("larger than {limit} bytes")));
    }
    Ok(text)
}

/// The files in `dir` that differ from (or are missing for) the generated ones, each with a reason.
pub fn check(dir: &Path, files: &[GeneratedFile]) -> Vec<String> {
    let mut out = Vec::new();
    for f in files {
        let path = dir.join(&f.name);
        match read_bounded(&path, MAX_CHECKED_FILE) {
            Err(e) => out.push(format!("{}: cannot be read ({e})", path.display())),
            Ok(text) if text != f.contents => {
                let line = text
                    .lines()
                    .zip(f.contents.lines())
                    .position(|(a, b)| a != b)
                    .map_or_else(|| text.lines().count().min(f.contents.lines().count()) + 1, |i| i + 1);
                out.push(format!("{}: differs from the generator's output (first at line {line})", path.display()));
            }
            Ok(_) => {}
        }
    }
    out
}
