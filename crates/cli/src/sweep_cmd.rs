//! `twistcar sweep`: a generated solution or simulations over a grid of (α, β, v0, ε, t), on
//! all cores, with progress, as CSV or JSON.

use crate::expand_cmd::{configuration, InputKind, ModeArg, Phi0};
use crate::progress::Progress;
use crate::sweep_builtin::{SimulatedInput, Solution, QUANTITIES};
use crate::CliError;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;
use twistcar_numeric::IntegratorOptions;
use twistcar_sweep::{
    sweep_shard_into, Axis, Grid, RangeExcess, Shard, Source, SweepError, SweepReport, TableBinary, TableCsv,
    TableJson, SERIES_RANGE_TOLERANCE,
};

/// What is evaluated at each grid point.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum SweepSource {
    /// A generated closed-form solution (twistcar-solutions: angle_tc, angle_rr, torque_tc, torque_full_tc).
    Series,
    /// The full constrained equations, integrated, started as the series start.
    Simulation,
}

/// Output format.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum SweepFormat {
    /// One header line, one line per row.
    Csv,
    /// {"source", "columns", "rows"}.
    Json,
    /// Native-endian f64 rows, no header: [`crate::sweep_columns`] only, not a flag value.
    #[value(skip)]
    Binary,
}

/// Flags of `twistcar sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Evaluate the generated series or simulate.
    #[arg(long, value_enum, default_value_t = SweepSource::Series)]
    source: SweepSource,
    /// What is prescribed: the steering angle phi = phi0 + eps sin t, or the torque tau = eps sin t.
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// Torque input: the steady solution (series only) or the one from rest with its transients
    /// [default: steady for series, full for simulations; with --model full, the motion from the
    /// point's base state, for either input].
    #[arg(long, value_enum)]
    mode: Option<ModeArg>,
    /// Operating angle (the generated torque solutions are about phi0 = 0 only).
    #[arg(long, default_value = "0", value_parser = crate::expand_cmd::phi0_value, value_name = "ANGLE", allow_hyphen_values = true)]
    phi0: Phi0,
    #[arg(long, conflicts_with = "phi0", value_parser = crate::s0_arg::named_angle_value, value_name = "SHAPE=ANGLE",
          allow_hyphen_values = true, help = crate::s0_arg::S0_HELP)]
    s0: Option<crate::s0_arg::NamedAngle>,
    /// alpha = l3/l: a value, a list a,b,c, or START:END:N (N values, ends included), 0 < alpha < 1.
    #[arg(long, default_value = "0.2", allow_hyphen_values = true)]
    alpha: String,
    /// beta = l1/l, 0 < beta <= 1 (same forms).
    #[arg(long, default_value = "0.5", allow_hyphen_values = true)]
    beta: String,
    /// The reduced initial speed v0 (same forms).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    v0: String,
    /// Input amplitudes eps (same forms).
    #[arg(long, default_value = "0.05:0.3:6", allow_hyphen_values = true)]
    eps: String,
    /// Times t >= 0, in units of 1/omega (same forms).
    #[arg(long, default_value = "0:20:201", allow_hyphen_values = true)]
    t: String,
    /// Simulations: relative tolerance.
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Simulations: absolute tolerance.
    #[arg(long, default_value_t = 1e-10)]
    atol: f64,
    /// Sweep this model over its own parameters instead (a shipped name or a model file): each
    /// point's series are expanded exactly there (through --order) and evaluated at every eps
    /// and t, or with --source simulation the model file's own simulation is run at each point
    /// and eps, started where those series start; columns: the parameters, the speed (vx0, or
    /// the paper's v0 for a model of its form), eps, t, vx, vy, theta and the driven shape
    /// (its excursion from the operating angle). --axis gives the values.
    #[arg(long, value_name = "NAME|PATH", conflicts_with_all = ["alpha", "beta", "v0"])]
    model: Option<String>,
    /// With --model: a parameter's or the speed's values, NAME=VALUES in the forms above
    /// (mp=0.1:0.5:5, vx0=1); repeat it. A parameter not given takes the model's [defaults],
    /// the speed 1.
    #[arg(long, value_name = "NAME=VALUES", requires = "model", allow_hyphen_values = true)]
    axis: Vec<String>,
    /// With --model: the series' order.
    #[arg(long, default_value_t = 4, value_parser = crate::whole_number, requires = "model")]
    order: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = SweepFormat::Csv)]
    format: SweepFormat,
    /// Only shard K of N (for SLURM arrays, Dask, any scheduler): the grid's points cut into N
    /// contiguous runs of nearly equal size, each point's rows whole. A CSV shard after the first
    /// has no header line, so the shards' outputs concatenated in order are the whole sweep's,
    /// byte for byte; a JSON shard is a document of its own rows.
    #[arg(long, value_name = "K/N", value_parser = shard_value)]
    shard: Option<Shard>,
    /// Write to this file instead of standard output.
    /// A regular file there is replaced only when the output is complete (a failed or interrupted run leaves it as it was); a device or pipe (/dev/null, a FIFO) is written in place; a file the command reads (its model, a gait file) is refused.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
}

fn shard_value(text: &str) -> Result<Shard, String> {
    Shard::parse(text).map_err(|e| e.to_string())
}

fn axis(flag: &str, text: &str) -> Result<Axis, CliError> {
    Axis::parse(text).map_err(|e| CliError::usage(format!("--{flag}: {e}")))
}

/// What the default vehicle's sweep evaluates.
enum BuiltinSource {
    Series(Solution),
    Simulation { input: SimulatedInput, options: IntegratorOptions },
}

/// The source the flags ask for, and its description for the JSON.
fn source(args: &SweepArgs) -> Result<(BuiltinSource, String), CliError> {
    let phi0 = crate::s0_arg::exact_operating_angle(args.phi0, args.s0.as_ref(), &["phi".to_string()])?;
    let config = configuration(phi0, "the sweep's sources are")?;
    let pi = phi0 == Phi0::PI;
    match args.source {
        SweepSource::Series => {
            let solution = match (args.input, args.mode, pi) {
                (InputKind::Angle, Some(_), _) => {
                    return Err(CliError::usage("--mode applies to --input torque (the angle input has no transients)"))
                }
                (InputKind::Angle, None, false) => Solution::AngleAtZero,
                (InputKind::Angle, None, true) => Solution::AngleAtPi,
                (InputKind::Torque, _, true) => {
                    return Err(CliError::usage(
                        "--phi0 pi: the generated torque solutions are about phi0 = 0 (phi0 = pi is unstable); use --source simulation",
                    ))
                }
                (InputKind::Torque, None | Some(ModeArg::Steady), false) => Solution::TorqueSteady,
                (InputKind::Torque, Some(ModeArg::Full), false) => Solution::TorqueFull,
            };
            Ok((BuiltinSource::Series(solution), format!("series: twistcar_solutions::{}", solution.module())))
        }
        SweepSource::Simulation => {
            for (flag, v) in [("rtol", args.rtol), ("atol", args.atol)] {
                if !(v.is_finite() && v > 0.0 && v <= 0.1) {
                    return Err(CliError::usage(format!("--{flag} {v} is out of range: need 0 < {flag} <= 0.1")));
                }
            }
            let input = match (args.input, args.mode) {
                (InputKind::Angle, Some(_)) => {
                    return Err(CliError::usage("--mode applies to --input torque (the angle input has no transients)"))
                }
                (InputKind::Angle, None) => SimulatedInput::Angle(config),
                (InputKind::Torque, Some(ModeArg::Steady)) => return Err(CliError::usage(
                    "--mode steady: a simulation starts from rest, which is the full solution's start (omit --mode)",
                )),
                (InputKind::Torque, _) => SimulatedInput::Torque(config),
            };
            let options = IntegratorOptions { rtol: args.rtol, atol: args.atol, ..Default::default() };
            let what = match input {
                SimulatedInput::Angle(_) => "steering angle phi = phi0 + eps sin t",
                SimulatedInput::Torque(_) => "steering torque tau = eps sin t from rest",
            };
            Ok((
                BuiltinSource::Simulation { input, options },
                format!(
                    "simulation: {what}, phi0 = {}, rtol = {:e}, atol = {:e}",
                    config.phi0_name(),
                    args.rtol,
                    args.atol
                ),
            ))
        }
    }
}

/// `twistcar sweep`.
pub fn sweep_cmd(args: &SweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    sweep_to(args, args.format, out).map(|_| ())
}

/// The sweep `args` give, written in `format` to `--out` or `out`; its columns.
pub(crate) fn sweep_to(args: &SweepArgs, format: SweepFormat, out: &mut dyn Write) -> Result<Vec<String>, CliError> {
    if let Some(model) = &args.model {
        let flags = crate::sweep_model::ModelSweepFlags {
            model,
            axes: &args.axis,
            input: args.input,
            mode: args.mode,
            phi0: args.phi0,
            s0: args.s0.as_ref(),
            order: args.order,
            eps: &args.eps,
            t: &args.t,
            simulate: (args.source == SweepSource::Simulation).then_some((args.rtol, args.atol)),
        };
        let (grid, source, columns, description) = crate::sweep_model::prepare(&flags)?;
        deliver(
            args.out.as_deref(),
            out,
            (format, args.shard.unwrap_or(Shard::WHOLE)),
            &grid,
            source.source(),
            &columns,
            &description,
        )?;
        return Ok(columns);
    }
    let grid = crate::sweep_builtin::grid(
        axis("alpha", &args.alpha)?,
        axis("beta", &args.beta)?,
        axis("v0", &args.v0)?,
        axis("eps", &args.eps)?,
        axis("t", &args.t)?,
    )
    .map_err(|e| CliError::usage(e.to_string()))?;
    let (source, description) = source(args)?;
    let columns = grid.columns(&QUANTITIES.map(String::from));
    let delivered = match source {
        BuiltinSource::Series(solution) => {
            let at = move |p: &[f64]| solution.at(p);
            deliver(
                args.out.as_deref(),
                out,
                (format, args.shard.unwrap_or(Shard::WHOLE)),
                &grid,
                Source::Truncated { at: &at, order: solution.order() },
                &columns,
                &description,
            )
        }
        BuiltinSource::Simulation { input, options } => {
            let run = move |p: &[f64], eps: f64, times: &[f64]| {
                crate::sweep_builtin::simulate(input, &options, p, eps, times)
            };
            deliver(
                args.out.as_deref(),
                out,
                (format, args.shard.unwrap_or(Shard::WHOLE)),
                &grid,
                Source::Simulation(&run),
                &columns,
                &description,
            )
        }
    };
    delivered.map(|()| columns)
}

/// Sweeps `grid` with `source` and writes the rows in `format`, with progress, to `--out`
/// (through twistcar_files: a temporary beside it, renamed at the end, removed on failure or on
/// SIGINT/SIGTERM) or to `out`.
fn deliver(
    path: Option<&std::path::Path>,
    out: &mut dyn Write,
    (format, shard): (SweepFormat, Shard),
    grid: &Grid,
    source: Source<'_>,
    columns: &[String],
    description: &str,
) -> Result<(), CliError> {
    // What the sweep would refuse, refused before a header is written.
    grid.check().map_err(|e| CliError::usage(e.to_string()))?;
    if let Source::Simulation(_) = source {
        let points = shard.points(grid.point_count()).len();
        grid.check_simulated_time(points).map_err(|e| CliError::usage(e.to_string()))?;
    }
    let progress = Mutex::new(Progress::new());
    let tick = |done: usize, total: usize| {
        if let Ok(mut p) = progress.lock() {
            p.update(&format!("sweep {done}/{total}"), done as f64 / total as f64);
        }
    };
    let run = |w: &mut dyn Write| -> Result<SweepReport, SweepError> {
        match format {
            SweepFormat::Csv if shard.is_first() => {
                let mut table = TableCsv::new(w, columns).map_err(SweepError::Output)?;
                sweep_shard_into(grid, shard, source, &tick, &mut table)
            }
            SweepFormat::Csv => sweep_shard_into(grid, shard, source, &tick, &mut TableCsv::continuing(w)),
            SweepFormat::Binary => sweep_shard_into(grid, shard, source, &tick, &mut TableBinary::new(w)),
            SweepFormat::Json => sweep_shard_into(
                grid,
                shard,
                source,
                &tick,
                &mut TableJson::new(w, description, columns).map_err(SweepError::Output)?,
            ),
        }
    };
    let output = path.map(twistcar_files::Output::create).transpose().map_err(CliError::write)?;
    let result = match output {
        Some(mut file) => run(&mut file).and_then(|report| {
            file.commit().map(|_| report).map_err(|e| SweepError::Output(std::io::Error::other(e.to_string())))
        }),
        None => run(&mut std::io::BufWriter::new(out)),
    };
    if let Ok(mut p) = progress.lock() {
        p.finish();
    }
    let report = result.map_err(|e| match e {
        SweepError::Grid(m) => CliError::usage(m.to_string()),
        other => CliError::failed(other.to_string()),
    })?;
    if let Some(excess) = &report.out_of_range {
        eprintln!("{}", out_of_range_warning(excess, grid, columns));
    }
    Ok(())
}

/// The one line a sweep prints where its series left their range.
fn out_of_range_warning(excess: &RangeExcess, grid: &Grid, columns: &[String]) -> String {
    let quantity = columns.get(excess.point.len() + 2 + excess.quantity).map_or("a quantity", String::as_str);
    format!(
        "warning: the series are outside their range at {}, eps = {}, t = {}: the eps^{} term of {quantity} is {:.0}% \
         of its terms' sum there (more than the {:.0}% this warns at), so rows at large eps and t are not to be trusted; \
         sweep smaller eps or t, a higher --order, or --source simulation",
        grid.point_text(&excess.point),
        crate::number_text(excess.eps),
        crate::number_text(excess.t),
        excess.order,
        100.0 * excess.fraction,
        100.0 * SERIES_RANGE_TOLERANCE,
    )
}
