//! # twistcar-cli
//!
//! The `twistcar` command line. It only parses arguments, checks them (naming the flag and the
//! allowed range on bad input), calls the crates, and prints. No mechanics or algebra lives here.

#![warn(missing_docs)]
mod analyze_cmd;
mod analyze_model;
mod average_cmd;
mod average_model;
mod codegen_cmd;
mod expand_cmd;
mod gait_arg;
mod gait_cmd;
mod gait_finite;
mod geometry_cmd;
mod model_arg;
pub use model_arg::load_model;
mod papercheck_cmd;
mod point;
mod problem_arg;
mod progress;
mod s0_arg;
mod simplify_cmd;
mod simulate_cmd;
mod simulate_model;
mod sweep_builtin;
mod sweep_cmd;
mod sweep_model;
mod verify_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Symbolic-numeric perturbation engine for the twistcar vehicle.
#[derive(Parser, Debug)]
#[command(
    name = "twistcar",
    version,
    about = "Derives a vehicle's reduced equations (a model file; the twistcar of Chakon & Or 2017 by default), \
             expands its motion in the input amplitude eps to any order, emits the coefficients as code, and checks \
             every series against integration of the full model.",
    long_about = None
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Integrate the full constrained model and print a time series (CSV) or samples + summary (JSON).
    #[command(allow_negative_numbers = true)]
    Simulate(Box<simulate_cmd::SimulateArgs>),
    /// Write the paper's Figs. 2-8 as SVG with the CSV behind each (simulations, and the engine's series beside them).
    #[command(allow_negative_numbers = true)]
    Figures(simulate_cmd::FiguresArgs),
    /// Derive a model's reduced equations (for the default twistcar the paper's (9)-(12) and Table 1) and print them (text, LaTeX, Markdown, JSON).
    #[command(allow_negative_numbers = true)]
    Reduce(expand_cmd::ReduceArgs),
    /// Expand a model's motion in the input amplitude eps to any order (coefficients exact in its parameters, or at a point).
    #[command(allow_negative_numbers = true)]
    Expand(expand_cmd::ExpandArgs),
    /// Derived analysis of the angle expansion: mean acceleration by order, its sign, optimal parameters.
    #[command(allow_negative_numbers = true)]
    Analyze(analyze_cmd::AnalyzeArgs),
    /// The best gait of H harmonics for a given effort at order eps^2, from the exact quadratic form.
    ///
    /// The effort is the mean squared shape rate <(ds/dt)^2>, normalized so that eps*sin(t) has
    /// effort 1; the eps^2 mean forward motion (acceleration, or steady speed with damping) is
    /// averaged over the gait's start phase, and maximized over g = sum over n <= H of
    /// a_n sin(nt) + b_n cos(nt). With --input torque the waveform is the torque tau = eps*g on the
    /// first shape and the effort its mean squared torque <tau^2>. Why these efforts, and what the
    /// answer means: docs/gaits.md.
    #[command(allow_negative_numbers = true)]
    Gait(gait_cmd::GaitArgs),
    /// A generated solution or simulations over a grid of alpha, beta, v0, eps and t, on all cores; or any model over its own parameters (--model, --axis).
    ///
    /// Each axis is a value, a list a,b,c or a range START:END:N. `--source series` evaluates the
    /// closed-form modules of twistcar-solutions (each parameter point's coefficients once, then
    /// every eps and t); `--source simulation` integrates the full equations once per (alpha, beta,
    /// v0, eps), started as the series start, and samples every t. Rows in grid order (alpha
    /// slowest, t fastest) as CSV or JSON: alpha, beta, v0, eps, t, vx, vy, theta, phi (phi - phi0).
    ///
    /// Series are checked against their own error estimate at each point's largest |eps| and t:
    /// where the last order's term is more than 10 % of the sum of the terms' magnitudes, one
    /// warning on stderr names the worst place, and JSON adds "series_out_of_range" (order,
    /// tolerance, at, quantity, last_term_fraction) after the rows.
    #[command(allow_negative_numbers = true)]
    Sweep(sweep_cmd::SweepArgs),
    /// A principally kinematic vehicle's geometry: its local connection, constraint curvature, a gait's displacement per cycle, and sysplotter's pictures.
    ///
    /// For a vehicle whose constraints leave no momentum (the wheeled snake), the body velocity
    /// is -A(s) times the shape rates; a small gait s = s0 + eps*rho(t) moves it per cycle by
    /// -eps^2 S F(s0), S the area rho encloses and F = dA - [A_1, A_2] the constraint curvature
    /// (docs/geometry.md). All exact in the shapes' cosines and sines; --out DIR draws the
    /// connection's vector fields and the curvature's height functions over the two shapes
    /// (SVG, with the gait's path), and writes the values sampled (CSV).
    #[command(allow_negative_numbers = true)]
    Geometry(geometry_cmd::GeometryArgs),
    /// Averaged slow dynamics under torque input: (30), (31), long-time laws of vbar, |phi|, |theta|.
    #[command(allow_negative_numbers = true)]
    Average(average_cmd::AverageArgs),
    /// Emit the coefficient functions as Rust, C, Python, LaTeX or Markdown; --check guards checked-in files.
    #[command(allow_negative_numbers = true)]
    Codegen(codegen_cmd::CodegenArgs),
    /// Hold the paper's printed formulas of Sections 3.1-3.3 against the engine; integrate to decide differences.
    PaperCheck,
    /// Check the expansions against integration of the full model: errors, fitted and predicted slopes.
    #[command(allow_negative_numbers = true)]
    Verify(verify_cmd::VerifyArgs),
    /// Bring a rational expression to lowest terms and print it factored (text, LaTeX or JSON).
    #[command(allow_negative_numbers = true)]
    Simplify(simplify_cmd::SimplifyArgs),
}

/// A failure to report: a one-line message and the exit code.
#[derive(Debug)]
pub struct CliError {
    /// The one line printed after "error: ".
    pub message: String,
    /// The process exit code: 2 for bad usage, 1 for a failure.
    pub code: u8,
}

impl CliError {
    /// Bad input (exit code 2).
    pub fn usage(message: impl Into<String>) -> Self {
        Self { message: message.into(), code: 2 }
    }
    /// The work failed (exit code 1).
    pub fn failed(message: impl Into<String>) -> Self {
        Self { message: message.into(), code: 1 }
    }
    /// A file that could not be written: a refused path (a directory, an input, a dangling
    /// link) is bad usage, a failed write a failure.
    pub(crate) fn write(e: twistcar_files::FileError) -> Self {
        use twistcar_files::FileError;
        match e {
            FileError::Io { .. } => Self::failed(format!("cannot write {e}")),
            _ => Self::usage(format!("cannot write {e}")),
        }
    }
    /// A figure that could not be drawn or written.
    pub(crate) fn figure(e: twistcar_figures::FigureError) -> Self {
        match e {
            twistcar_figures::FigureError::File(e) => Self::write(e),
            e => Self::failed(e.to_string()),
        }
    }
}

/// A simulation as numbers: what `simulate ... --format json` prints, with its samples as one
/// column-major table instead of one JSON object per sample.
#[derive(Debug, Clone)]
pub struct SimulationColumns {
    /// The columns' names, as the JSON samples' keys and the CSV header name them.
    pub names: Vec<String>,
    /// The samples: column after column, `rows` values each.
    pub values: Vec<f64>,
    /// The number of samples.
    pub rows: usize,
    /// The JSON document without its samples: `{"spec": ..., "summary": ...}`.
    pub document: String,
}

impl SimulationColumns {
    /// The table of `rows` samples whose values `row(r)` gives, under `names`.
    fn of(names: Vec<String>, rows: usize, row: impl Fn(usize) -> Vec<f64>, document: String) -> Self {
        let mut values = vec![0.0; rows * names.len()];
        for r in 0..rows {
            for (c, v) in row(r).into_iter().enumerate() {
                values[c * rows + r] = v;
            }
        }
        Self { names, values, rows, document }
    }
}

/// The command `args` give (the first item is the program name), or the one-line usage error.
fn parsed<I, T>(args: I) -> Result<Command, CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    Cli::try_parse_from(args).map(|cli| cli.command).map_err(|e| CliError::usage(one_line(&e.render().to_string())))
}

/// Runs `simulate ...` given by `args` (the first item is the program name; any `--format` is
/// the JSON's) and returns its samples as columns: the same numbers, bit for bit, as its JSON,
/// without writing them as text (the Python package's arrays).
pub fn simulate_columns<I, T>(args: I) -> Result<SimulationColumns, CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let Command::Simulate(args) = parsed(args)? else {
        return Err(CliError::usage("simulate_columns runs `simulate ...` only"));
    };
    if args.out.is_some() {
        return Err(CliError::usage("--out: the samples are returned as columns, not written"));
    }
    Ok(match &args.model {
        Some(model) => {
            let run = simulate_model::run_model(&args, model, true)?;
            let document = run.document_without_samples();
            SimulationColumns::of(run.columns.clone(), run.samples.len(), |r| run.samples[r].values(), document)
        }
        None => {
            let run = simulate_cmd::run_builtin(&args, true)?;
            let names = twistcar_paper_vehicle::Sample::COLUMNS.iter().map(|c| c.to_string()).collect();
            let document = run.document_without_samples();
            SimulationColumns::of(names, run.samples.len(), |r| run.samples[r].values().to_vec(), document)
        }
    })
}

/// Runs `sweep ...` given by `args` (the first item is the program name; `--format` and `--out`
/// do not apply) and returns its columns' names and its rows as native-endian `f64` bytes, row
/// after row: the numbers its CSV prints, without the text (the Python package's tables).
pub fn sweep_rows<I, T>(args: I) -> Result<(Vec<String>, Vec<u8>), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let Command::Sweep(args) = parsed(args)? else {
        return Err(CliError::usage("sweep_rows runs `sweep ...` only"));
    };
    if args.out.is_some() {
        return Err(CliError::usage("--out: the rows are returned, not written"));
    }
    let mut rows = Vec::new();
    let columns = sweep_cmd::sweep_to(&args, sweep_cmd::SweepFormat::Binary, &mut rows)?;
    Ok((columns, rows))
}

/// Runs the command line given by `args` (the first item is the program name), writing results
/// to `out`.
pub fn run<I, T>(args: I, out: &mut dyn std::io::Write) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = write!(out, "{e}");
            return Ok(());
        }
        Err(e) => return Err(CliError::usage(one_line(&e.render().to_string()))),
    };
    match cli.command {
        Command::Simulate(a) => simulate_cmd::simulate(&a, out),
        Command::Figures(a) => simulate_cmd::figures(&a, out),
        Command::Simplify(a) => simplify_cmd::simplify(&a, out),
        Command::Reduce(a) => expand_cmd::reduce_cmd(&a, out),
        Command::Expand(a) => expand_cmd::expand_cmd(&a, out),
        Command::Verify(a) => verify_cmd::verify(&a, out),
        Command::Analyze(a) => analyze_cmd::analyze(&a, out),
        Command::Average(a) => average_cmd::average(&a, out),
        Command::Gait(a) => gait_cmd::gait(&a, out),
        Command::Geometry(a) => geometry_cmd::geometry(&a, out),
        Command::Sweep(a) => sweep_cmd::sweep_cmd(&a, out),
        Command::Codegen(a) => codegen_cmd::codegen(&a, out),
        Command::PaperCheck => papercheck_cmd::paper_check(out),
    }
}

/// A count flag (`--order`, `--max-steps`): a whole number, with negative values refused in words
/// rather than by clap's "unexpected argument".
pub(crate) fn whole_number(text: &str) -> Result<usize, String> {
    match text.trim().parse::<i128>() {
        Ok(v) if v < 0 => Err(format!("{v} is negative: need a whole number >= 1")),
        Ok(v) => usize::try_from(v).map_err(|_| format!("{v} is too large")),
        Err(_) => Err(format!("'{text}' is not a whole number")),
    }
}

/// A number as a person writes it: 1e-12 rather than 0.000000000001.
pub(crate) fn number_text(v: f64) -> String {
    twistcar_numeric::output::message_number(v)
}

/// Clap's multi-line errors folded onto one line.
fn one_line(text: &str) -> String {
    let parts: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("For more information") && !l.starts_with("Usage:"))
        .collect();
    parts.join(" ").trim_start_matches("error: ").to_string()
}

/// Standard output that ends the process quietly when its reader has gone (`| head`): the
/// reader asked for no more, which is no error of the command's (as `cat` and `rg` do).
struct StdoutUntilClosed<W: std::io::Write>(W);

impl<W: std::io::Write> std::io::Write for StdoutUntilClosed<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.write(buf).inspect_err(quit_if_closed)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush().inspect_err(quit_if_closed)
    }
}

fn quit_if_closed(e: &std::io::Error) {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        twistcar_files::temporaries::remove_live();
        std::process::exit(0);
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let stdout = std::io::stdout();
    let mut lock = StdoutUntilClosed(stdout.lock());
    match run(std::env::args_os(), &mut lock) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
