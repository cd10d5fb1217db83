//! `twistcar simulate` and `twistcar figures`.

use crate::progress::Progress;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use twistcar_numeric::{Harmonic, InputSignal, IntegratorOptions, Shape, Stats};
use twistcar_paper_vehicle::output;
use twistcar_paper_vehicle::{simulate_samples, Actuation, Sample, SimulationSpec, Summary, Vehicle};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputKind {
    /// Steering angle φ(t) prescribed; the torque it needs is reported.
    Angle,
    /// Steering torque τ(t) prescribed.
    Torque,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Waveform {
    /// offset + amplitude · sin(ω t + phase)
    Sine,
    /// Triangle wave with the zeros and peaks of the sine (the prototype's ±53° steering).
    Triangle,
    /// Square wave offset ± amplitude with the zeros of the sine (torque input only; the
    /// integration stops at each jump).
    Square,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum SeriesFormat {
    Csv,
    Json,
}

/// Flags of `twistcar simulate`. Defaults: the paper's Fig. 2 run (nominal vehicle, φ = 0.6 sin t).
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Simulate this model instead of the built-in dimensional twistcar: a shipped model's name
    /// (twistcar, twistcar-inertia, twistcar-dissipative, sleigh-oscillator, sleigh-drag, snakeboard, wheeled-snake) or a model file (docs/models.md).
    /// Nondimensional; its parameters come from --param and the file's [defaults]; the input acts
    /// on its first shape (--gait on any).
    #[arg(long, value_name = "NAME|PATH")]
    pub(crate) model: Option<String>,
    /// With --model: the point, as every other command takes it: parameter values and the
    /// initial forward speed vx0 (v_x(0) of the body frame), NAME=VALUE,... exact, e.g.
    /// alpha=1/5,vx0=1/2; the file's [defaults] fill the parameters it leaves out, vx0 is 0 unless
    /// given. --param and --vx0 are the older spellings of the same, kept as aliases.
    #[arg(long, value_name = "NAME=VALUE,...", requires = "model", conflicts_with_all = ["param", "vx0"], allow_hyphen_values = true)]
    pub(crate) at: Option<String>,
    /// With --model: parameter values NAME=VALUE,... (exact, e.g. alpha=1/5); the file's
    /// [defaults] fill the rest. An alias of --at without vx0.
    #[arg(long, value_name = "NAME=VALUE,...", requires = "model")]
    pub(crate) param: Option<String>,
    /// With --model: initial forward speed v_x(0) of the body frame [default: 0]. An alias of
    /// --at vx0=VALUE.
    #[arg(long, allow_hyphen_values = true, requires = "model")]
    pub(crate) vx0: Option<f64>,
    /// With --model: other initial body velocities the constraints leave free, NAME=VALUE,...
    /// (vy, thetadot, or a shape rate under torque input); the rest follow from the constraints.
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true, requires = "model")]
    pub(crate) initial: Option<String>,
    /// What is prescribed: the steering angle or the steering torque.
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    pub(crate) input: InputKind,
    /// Shape of the input.
    #[arg(long, value_enum, default_value_t = Waveform::Sine)]
    pub(crate) waveform: Waveform,
    /// Input amplitude A: rad for angle input (default 0.6), N·m for torque input (default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) amplitude: Option<f64>,
    /// Input offset C: φ0 in angle mode (0 = twistcar, 3.14159… = roller racer), τ0 in torque mode.
    /// A number, or an angle as --phi0 of expand reads it (pi, pi/2, atan2(4, 3)), so that the
    /// simulation runs about exactly the expansion's operating angle.
    #[arg(long, default_value = "0", allow_hyphen_values = true, value_parser = offset_value)]
    pub(crate) offset: f64,
    /// Input angular frequency ω (rad/s), > 0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) omega: f64,
    /// Input phase ψ (rad): input = C + A sin(ω t + ψ).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) phase: f64,
    /// Extra harmonics added to a sine input, as AMPLITUDE:MULTIPLE:PHASE,... (frequency MULTIPLE·ω).
    #[arg(long, value_name = "A:N:PSI,...", allow_hyphen_values = true)]
    pub(crate) harmonics: Option<String>,
    /// Angle input as a gait, the syntax of `expand --gait`: SHAPE = C + A*g(omega t) with g the
    /// trig polynomial given, A the --amplitude (eps) and C the --offset (the first shape's; the
    /// others oscillate about 0), e.g. "phi = sin(t) + 1/3*sin(3*t)". Repeat it to drive several
    /// shapes of a model, one gait each; shapes without one are held at C (the first) or 0.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH", conflicts_with_all = ["harmonics", "waveform", "phase"])]
    pub(crate) gait: Vec<String>,
    /// Torque input as a waveform on a shape, in the --gait syntax: tau = A*g(omega t), A the
    /// --amplitude (eps), e.g. "phi = sin(t) + 1/3*sin(3*t)". Repeat it for torques on several
    /// shapes of a model, one each. Under torque input the shapes without a torque are held (the
    /// first at --phi-initial, the others at 0), as `expand --input torque` holds them.
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH", conflicts_with_all = ["harmonics", "waveform", "phase", "gait"])]
    pub(crate) torque: Vec<String>,
    /// Mass at p (kg), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.m, allow_negative_numbers = true)]
    pub(crate) m: f64,
    /// Rear axle to p (m), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l1, allow_negative_numbers = true)]
    pub(crate) l1: f64,
    /// p to steering joint (m), >= 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l2, allow_negative_numbers = true)]
    pub(crate) l2: f64,
    /// Steering link length (m), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l3, allow_negative_numbers = true)]
    pub(crate) l3: f64,
    /// Initial steering angle φ(0) (rad), torque mode only [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) phi_initial: Option<f64>,
    /// Initial steering rate φ̇(0) (rad/s), torque mode only [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) phidot_initial: Option<f64>,
    /// Initial ẋ (m/s); ẏ(0) and θ̇(0) follow from the constraints.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) xdot0: f64,
    /// Initial x of p (m).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) x0: f64,
    /// Initial y of p (m).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) y0: f64,
    /// Initial body angle θ(0) (rad).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) theta0: f64,
    /// Final time (s), > 0.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub(crate) t_end: f64,
    /// Relative tolerance, in [1e-15, 1e-1].
    #[arg(long, default_value = "1e-12", allow_negative_numbers = true)]
    pub(crate) rtol: f64,
    /// Absolute tolerance, in (0, 1].
    #[arg(long, default_value = "1e-12", allow_negative_numbers = true)]
    pub(crate) atol: f64,
    /// Step limit of the integrator [default: 200000 + 2000 per input period in the window,
    /// omega * t-end / 2 pi: ten times what the longest shipped runs take per period, so that an
    /// input the integrator cannot follow (a huge amplitude or rate) stops in seconds, saying so].
    #[arg(long, value_parser = crate::whole_number)]
    pub(crate) max_steps: Option<usize>,
    /// Output format: csv (time series) or json (samples and summary).
    #[arg(long, value_enum, default_value_t = SeriesFormat::Csv)]
    pub(crate) format: SeriesFormat,
    /// Sample at exactly these times (comma-separated, within [0, t-end]) instead of a uniform grid.
    #[arg(long, value_name = "T1,T2,...", allow_hyphen_values = true)]
    pub(crate) at_times: Option<String>,
    /// Spacing of the uniform output grid (s), > 0.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub(crate) dt: f64,
    /// Write to this file instead of stdout.
    /// A regular file there is replaced only when the output is complete (a failed or interrupted run leaves it as it was); a device or pipe (/dev/null, a FIFO) is written in place; a file the command reads (its model, a gait file) is refused.
    #[arg(long, short)]
    pub(crate) out: Option<PathBuf>,
}

/// Flags of `twistcar figures`.
#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// Directory for the SVG plots and CSV data (created if missing).
    #[arg(long, default_value = "figures")]
    out: PathBuf,
}

fn check(flag: &str, value: f64, ok: bool, range: &str) -> Result<(), CliError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(CliError::usage(format!("--{flag} {} is out of range: {range}", crate::number_text(value))))
    }
}

fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|s| {
            s.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                CliError::usage(format!(
                    "--{flag}: '{}' is not a finite number (expected a comma-separated list)",
                    s.trim()
                ))
            })
        })
        .collect()
}

fn parse_harmonics(text: &str) -> Result<Vec<Harmonic>, CliError> {
    text.split(',')
        .map(|item| {
            let parts: Vec<&str> = item.split(':').map(str::trim).collect();
            let nums: Option<Vec<f64>> =
                parts.iter().map(|p| p.parse::<f64>().ok().filter(|v| v.is_finite())).collect();
            match nums.as_deref() {
                Some([a, n, psi]) if *n >= 0.0 => Ok(Harmonic { amplitude: *a, multiple: *n, phase: *psi }),
                _ => Err(CliError::usage(format!(
                    "--harmonics: '{item}' must be AMPLITUDE:MULTIPLE:PHASE with finite numbers and MULTIPLE >= 0"
                ))),
            }
        })
        .collect()
}

impl SimulateArgs {
    /// Checks every flag and builds the simulation.
    fn spec(&self) -> Result<SimulationSpec, CliError> {
        check("m", self.m, self.m > 0.0, "need m > 0 (kg)")?;
        check("l1", self.l1, self.l1 > 0.0, "need l1 > 0 (m); l1 = 0 (beta = 0) makes the system singular")?;
        check("l2", self.l2, self.l2 >= 0.0, "need l2 >= 0 (m)")?;
        check("l3", self.l3, self.l3 > 0.0, "need l3 > 0 (m)")?;
        let (signals, _, options) = self.input_and_options(&["phi".to_string()])?;
        let signal = signals.into_iter().next().unwrap_or_else(|| InputSignal::constant(self.offset));
        let (phi_initial, phidot_initial) = (self.phi_initial.unwrap_or(0.0), self.phidot_initial.unwrap_or(0.0));
        let actuation = match self.input {
            InputKind::Angle => Actuation::Angle { phi: signal },
            InputKind::Torque => Actuation::Torque { tau: signal, phi_initial, phidot_initial },
        };
        Ok(SimulationSpec {
            vehicle: Vehicle { m: self.m, l1: self.l1, l2: self.l2, l3: self.l3 },
            actuation,
            initial_pose: [self.x0, self.y0, self.theta0],
            xdot_initial: self.xdot0,
            t_end: self.t_end,
            options,
        })
    }

    /// Checks the flags every vehicle shares and builds each shape's input signal (the first's
    /// from the waveform flags, or every shape's from its gait) and the integrator settings.
    /// `shapes` are the vehicle's shape names.
    pub(crate) fn input_and_options(
        &self,
        shapes: &[String],
    ) -> Result<(Vec<InputSignal>, Vec<bool>, IntegratorOptions), CliError> {
        check("omega", self.omega, self.omega > 0.0, "need omega > 0 (rad/s)")?;
        check("t-end", self.t_end, self.t_end > 0.0, "need t-end > 0 (s)")?;
        check("rtol", self.rtol, (1e-15..=1e-1).contains(&self.rtol), "need 1e-15 <= rtol <= 0.1")?;
        check("atol", self.atol, self.atol > 0.0 && self.atol <= 1.0, "need 0 < atol <= 1")?;
        check("dt", self.dt, self.dt > 0.0, "need dt > 0 (s)")?;
        if self.max_steps == Some(0) {
            return Err(CliError::usage("--max-steps 0 is out of range: need max-steps >= 1"));
        }
        if self.input == InputKind::Angle {
            if let Some(flag) = [("phi-initial", self.phi_initial), ("phidot-initial", self.phidot_initial)]
                .iter()
                .find_map(|(f, v)| v.map(|_| *f))
            {
                return Err(CliError::usage(format!(
                    "--{flag} applies to --input torque only: with angle input phi(t) is the input"
                )));
            }
        }
        let (phi_initial, phidot_initial) = (self.phi_initial.unwrap_or(0.0), self.phidot_initial.unwrap_or(0.0));
        // Beyond these, double precision cannot resolve the motion they describe: at |angle| = 1e6
        // the spacing of doubles is 1e-10 rad; past 1e16 sin(t + phase) is constant over a period.
        let angle_range = "need |value| <= 1e6 (rad): beyond that double precision cannot resolve the angle's changes";
        let mut angles = vec![("phase", self.phase), ("phi-initial", phi_initial), ("theta0", self.theta0)];
        if self.input == InputKind::Angle {
            angles.push(("offset", self.offset));
        }
        for (flag, v) in angles {
            check(flag, v, v.abs() <= 1e6, angle_range)?;
        }
        for (flag, v) in [("offset", self.offset), ("phidot-initial", phidot_initial), ("xdot0", self.xdot0)] {
            check(flag, v, v.abs() <= 1e6, "need |value| <= 1e6")?;
        }
        for (flag, v) in [("x0", self.x0), ("y0", self.y0)] {
            check(flag, v, v.abs() <= 1e9, "need |value| <= 1e9 (m): beyond that the motion is lost in rounding")?;
        }
        // Both are finite and positive here (checked above): the product is a number.
        if self.omega * self.t_end > 1e7 {
            return Err(CliError::usage(format!(
                "--omega {} with --t-end {} is out of range: need omega * t-end <= 1e7 (at most 1.6 million input \
                 periods in the run)",
                crate::number_text(self.omega),
                crate::number_text(self.t_end)
            )));
        }
        let amplitude = self.amplitude.unwrap_or(match self.input {
            InputKind::Angle => 0.6,
            InputKind::Torque => 1.0,
        });
        // As for the angles above: past 1e6 (rad, or N·m) double precision cannot resolve the motion.
        check("amplitude", amplitude, amplitude.abs() <= 1e6, "need a finite |amplitude| <= 1e6")?;
        let mut signal = match self.waveform {
            Waveform::Sine => InputSignal::sine(self.offset, amplitude, self.omega, self.phase),
            Waveform::Triangle => InputSignal::triangle(self.offset, amplitude, self.omega, self.phase),
            Waveform::Square if self.input == InputKind::Angle => {
                return Err(CliError::usage(
                    "--waveform square is a torque input (a prescribed angle cannot jump): give --input torque",
                ));
            }
            Waveform::Square => InputSignal::square(self.offset, amplitude, self.omega, self.phase),
        };
        let mut signals: Vec<InputSignal> = Vec::new();
        if !self.gait.is_empty() {
            if self.input != InputKind::Angle {
                return Err(CliError::usage("--gait is a shape motion: it applies to --input angle"));
            }
            let gaits = crate::gait_arg::parse_gaits(&self.gait, shapes)?;
            for (i, shape) in shapes.iter().enumerate() {
                let offset = if i == 0 { self.offset } else { 0.0 };
                signals.push(match gaits.iter().find(|g| &g.shape == shape) {
                    Some(g) => twistcar_verify::gait_signal(g, offset, amplitude, self.omega),
                    None => InputSignal::constant(offset),
                });
            }
            signal = signals.remove(0);
        }
        // Under torque input, which shapes carry a torque (the first unless --torque says).
        let mut torqued: Vec<bool> = (0..shapes.len()).map(|i| i == 0 && self.input == InputKind::Torque).collect();
        if !self.torque.is_empty() {
            if self.input != InputKind::Torque {
                return Err(CliError::usage("--torque is the torque input's waveform: give --input torque"));
            }
            let torques = crate::gait_arg::parse_torques(&self.torque, shapes)?;
            for (i, shape) in shapes.iter().enumerate() {
                let g = torques.iter().find(|g| &g.shape == shape);
                torqued[i] = g.is_some();
                signals.push(match g {
                    Some(g) => twistcar_verify::gait_signal(g, 0.0, amplitude, self.omega),
                    None => InputSignal::constant(0.0),
                });
            }
            signal = signals.remove(0);
        }
        if let Some(h) = &self.harmonics {
            match &mut signal.shape {
                Shape::Harmonics { terms } => terms.extend(parse_harmonics(h)?),
                Shape::Triangle { .. } | Shape::Square { .. } => {
                    return Err(CliError::usage("--harmonics applies to --waveform sine only"));
                }
            }
        }
        let options =
            IntegratorOptions { rtol: self.rtol, atol: self.atol, max_steps: self.step_limit(), ..Default::default() };
        // The first shape's signal, then the others': from their gaits, or held at 0.
        let others = if signals.is_empty() { vec![InputSignal::constant(0.0); shapes.len() - 1] } else { signals };
        Ok((std::iter::once(signal).chain(others).collect(), torqued, options))
    }
}

impl SimulateArgs {
    /// `--max-steps`, or its default from the window's input periods (measured on this machine:
    /// the shipped runs take 100-700 steps per period at rtol 1e-12, the triangle wave the most).
    fn step_limit(&self) -> usize {
        let periods = self.omega * self.t_end / std::f64::consts::TAU;
        self.max_steps.unwrap_or(200_000 + (2_000.0 * periods.max(0.0)).min(1e9) as usize)
    }
}

/// `twistcar simulate`.
pub fn simulate(args: &SimulateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if let Some(model) = &args.model {
        return crate::simulate_model::simulate_model(args, model, out);
    }
    let run = run_builtin(args, args.format == SeriesFormat::Json)?;
    let text = match args.format {
        SeriesFormat::Csv => output::samples_csv(&run.samples),
        SeriesFormat::Json => output::simulation_json(&run.samples, &run.summary(), &run.spec) + "\n",
    };
    emit(&args.out, &text, out)
}

/// The built-in vehicle's simulation as `simulate` runs it, before it is written.
pub(crate) struct BuiltinRun {
    /// The samples at the output times.
    pub samples: Vec<Sample>,
    /// The samples of the summary's uniform grid (empty unless asked for).
    uniform: Vec<Sample>,
    stats: Stats,
    spec: SimulationSpec,
}

impl BuiltinRun {
    /// The JSON output's summary, over the uniform grid.
    fn summary(&self) -> Summary {
        Summary::of(&self.uniform, self.stats)
    }

    /// The JSON document `simulate --format json` writes, without its samples.
    pub(crate) fn document_without_samples(&self) -> String {
        let doc = serde_json::json!({ "spec": self.spec, "summary": self.summary() });
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    }
}

/// Runs the built-in vehicle's `simulate` up to its samples; `with_summary` adds the summary's
/// uniform grid.
pub(crate) fn run_builtin(args: &SimulateArgs, with_summary: bool) -> Result<BuiltinRun, CliError> {
    let spec = args.spec()?;
    let (output_times, summary_times) = args.sample_times(spec.t_end)?;
    let mut lists: Vec<&[f64]> = vec![&output_times];
    if with_summary {
        lists.push(&summary_times);
    }
    let mut progress = Progress::new();
    let run = simulate_samples(&spec, &lists, &mut |f| progress.update("simulating", f))
        .map_err(|e| CliError::failed(e.to_string()));
    progress.finish();
    let run = run?;
    for list in &run.samples {
        if list.iter().any(|s| s.values().iter().any(|v| !v.is_finite())) {
            return Err(CliError::failed("the simulation produced non-finite values"));
        }
        check_residual(list, &spec.options)?;
    }
    let mut lists = run.samples.into_iter();
    let samples = lists.next().unwrap_or_default();
    let uniform = lists.next().unwrap_or_default();
    Ok(BuiltinRun { samples, uniform, stats: run.stats, spec })
}

impl SimulateArgs {
    /// The output times (--at-times, or the uniform grid of spacing --dt) and the uniform grid
    /// of at least 1001 points a JSON summary is taken over.
    pub(crate) fn sample_times(&self, t_end: f64) -> Result<(Vec<f64>, Vec<f64>), CliError> {
        let times = match &self.at_times {
            Some(text) => {
                let ts = parse_list("at-times", text)?;
                if let Some(t) = ts.iter().find(|t| !(0.0..=t_end).contains(*t)) {
                    return Err(CliError::usage(format!(
                        "--at-times: {} is outside [0, t-end = {}]",
                        crate::number_text(*t),
                        crate::number_text(t_end)
                    )));
                }
                Some(ts)
            }
            None => None,
        };
        // --at-times replaces the output grid: --dt then only sets the summary's grid, so a
        // spacing that does not fit t-end falls back to 1001 points there.
        let n_grid = match (&times, grid_size(t_end, self.dt)) {
            (_, Ok(n)) => n,
            (Some(_), Err(_)) => 1001,
            (None, Err(e)) => return Err(e),
        };
        // (t_end · i) / (n − 1) can round one ulp past t_end at i = n − 1: clamped, never outside.
        let uniform = |n: usize| (0..n).map(|i| (t_end * i as f64 / (n - 1) as f64).min(t_end)).collect::<Vec<f64>>();
        Ok((times.unwrap_or_else(|| uniform(n_grid)), uniform(n_grid.max(1001))))
    }
}

/// Most rows of the uniform output grid (about 150 MB of CSV).
const MAX_GRID: usize = 1_000_001;

/// Samples of the uniform grid of spacing `dt` over [0, t_end]; refuses a spacing that does
/// not divide t_end or gives more than [`MAX_GRID`] rows, rather than silently using another.
fn grid_size(t_end: f64, dt: f64) -> Result<usize, CliError> {
    let steps = t_end / dt;
    if steps.is_nan() || steps + 1.0 > MAX_GRID as f64 {
        return Err(CliError::usage(format!(
            "--dt {} gives {:.0} samples over t-end = {}: at most {MAX_GRID} (need dt >= {:e}), \
             or sample chosen times with --at-times",
            crate::number_text(dt),
            steps + 1.0,
            crate::number_text(t_end),
            t_end / (MAX_GRID - 1) as f64
        )));
    }
    let n = steps.round();
    if n < 1.0 || (steps - n).abs() > 1e-9 * steps.max(1.0) {
        return Err(CliError::usage(format!(
            "--dt {} does not divide t-end = {} (t-end/dt = {}): the grid would not have spacing dt; \
             choose dt = t-end/N",
            crate::number_text(dt),
            crate::number_text(t_end),
            crate::number_text(steps)
        )));
    }
    Ok(n as usize + 1)
}

/// A run whose constraint drift exceeds what its tolerances promise is not a result: refuse it.
fn check_residual(samples: &[Sample], options: &IntegratorOptions) -> Result<(), CliError> {
    let speed = samples.iter().flat_map(|s| [s.xdot, s.ydot, s.thetadot, s.phidot]).fold(1.0f64, |m, v| m.max(v.abs()));
    let worst = samples.iter().max_by(|a, b| a.constraint_residual.total_cmp(&b.constraint_residual));
    check_drift(worst.map(|s| (s.t, s.constraint_residual)), speed, options.rtol, options.atol)
}

/// Refuses a run whose largest constraint residual (`worst`: time, residual) exceeds 1e3 x what
/// the tolerances promise at its largest speed (at least 1).
pub(crate) fn check_drift(worst: Option<(f64, f64)>, speed: f64, rtol: f64, atol: f64) -> Result<(), CliError> {
    let promised = 1e3 * (rtol * speed.max(1.0)).max(atol);
    match worst {
        Some((t, residual)) if residual > promised => Err(CliError::failed(format!(
            "the run drifted off its constraints: residual {residual:e} at t = {} exceeds 1e3 x the tolerances ({promised:e}); \
             the integration cannot be trusted here (extreme inputs or a near-singular configuration?)",
            crate::number_text(t)
        ))),
        _ => Ok(()),
    }
}

/// Writes to the file (through twistcar_files: atomically over a regular file, in place on a
/// device, never over an input) or to `out`.
pub(crate) fn emit(path: &Option<PathBuf>, text: &str, out: &mut dyn Write) -> Result<(), CliError> {
    match path {
        Some(p) => twistcar_files::write(p, text.as_bytes()).map_err(CliError::write),
        None => out.write_all(text.as_bytes()).map_err(|e| CliError::failed(format!("cannot write output: {e}"))),
    }
}

/// `twistcar figures`.
pub fn figures(args: &FiguresArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut progress = Progress::new();
    let mut tick = |what: &str, f: f64| progress.update(what, f);
    let files = twistcar_figures::paper_figures(&args.out, &mut tick)
        .and_then(|mut files| {
            files.extend(twistcar_figures::series_figures(&args.out, &mut tick)?);
            Ok(files)
        })
        .map_err(CliError::figure);
    progress.finish();
    let mut text = String::new();
    for f in files? {
        text.push_str(&format!("{}  {}\n", f.path.display(), f.description));
    }
    text.push_str(&format!("CSV data beside each plot in {}\n", args.out.display()));
    text.push_str(
        "units: Figs. 2-4 are the paper's dimensional simulations (m = 30 kg, l1 = l2 = 0.5 m, l3 = 0.2 m, inputs at \
         omega = 1 rad/s: times in s, lengths in m, speeds in m/s, torques in N*m); Figs. 5-8 are in the expansions' \
         nondimensional variables (times in 1/omega, lengths in l = l1 + l2, speeds in l*omega, angles in rad, the \
         torque in units of m l^2 omega^2): with l = 1 m and omega = 1 rad/s, times, lengths and speeds agree in \
         value\n",
    );
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

/// `--offset`: a number, or an operating angle's name (in radians).
fn offset_value(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) => Ok(v),
        Err(_) => twistcar_perturb::OperatingAngle::parse(text)
            .map(twistcar_perturb::OperatingAngle::radians)
            .map_err(|e| format!("not a number, nor an angle: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, speed: f64, residual: f64) -> Sample {
        let mut s = Sample {
            t,
            x: 0.0,
            y: 0.0,
            theta: 0.0,
            phi: 0.0,
            xdot: speed,
            ydot: 0.0,
            thetadot: 0.0,
            phidot: 0.0,
            vx: speed,
            vy: 0.0,
            tau: 0.0,
            constraint_residual: residual,
        };
        s.ydot = -speed / 2.0;
        s
    }

    #[test]
    fn drift_beyond_the_tolerances_fails_the_run() {
        let opts = IntegratorOptions::default();
        // Default tolerances 1e-12: the promise is 1e-9 at unit speed, 1e-7 at speed 100.
        assert!(check_residual(&[sample(0.0, 1.0, 3e-12), sample(1.0, 1.0, 5e-10)], &opts).is_ok());
        assert!(check_residual(&[sample(0.0, 100.0, 5e-8)], &opts).is_ok());
        let e = check_residual(&[sample(0.0, 1.0, 1e-12), sample(2.5, 1.0, 0.02)], &opts).unwrap_err();
        assert!(e.message.contains("residual 2e-2 at t = 2.5") && e.code == 1, "{}", e.message);
        assert!(check_residual(&[sample(0.0, 1e5, 5e-3)], &opts).is_err());
    }

    #[test]
    fn grids_that_are_not_what_dt_says_are_refused() {
        assert_eq!(grid_size(20.0, 0.05).unwrap(), 401);
        assert_eq!(grid_size(2.0, 2e-6).unwrap(), MAX_GRID);
        assert!(grid_size(2.0, 1.9e-7).unwrap_err().message.contains("at most 1000001"));
        assert!(grid_size(2.0, 1e-300).is_err());
        assert!(grid_size(1.0, 0.3).unwrap_err().message.contains("does not divide"));
        assert!(grid_size(1.0, 5.0).is_err());
    }
}
