//! `twistcar simulate` and `twistcar figures`.

use crate::progress::Progress;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use twistcar_numeric::{
    output, simulate as run_simulation, Actuation, Harmonic, InputSignal, IntegratorOptions, Shape, SimulationSpec,
    Vehicle,
};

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
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum SeriesFormat {
    Csv,
    Json,
}

/// Flags of `twistcar simulate`. Defaults: the paper's Fig. 2 run (nominal vehicle, φ = 0.6 sin t).
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// What is prescribed: the steering angle or the steering torque.
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// Shape of the input.
    #[arg(long, value_enum, default_value_t = Waveform::Sine)]
    waveform: Waveform,
    /// Input amplitude A: rad for angle input (default 0.6), N·m for torque input (default 1).
    #[arg(long, allow_negative_numbers = true)]
    amplitude: Option<f64>,
    /// Input offset C: φ0 in angle mode (0 = twistcar, 3.14159… = roller racer), τ0 in torque mode.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    offset: f64,
    /// Input angular frequency ω (rad/s), > 0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    omega: f64,
    /// Input phase ψ (rad): input = C + A sin(ω t + ψ).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phase: f64,
    /// Extra harmonics added to a sine input, as AMPLITUDE:MULTIPLE:PHASE,... (frequency MULTIPLE·ω).
    #[arg(long, value_name = "A:N:PSI,...", allow_hyphen_values = true)]
    harmonics: Option<String>,
    /// Mass at p (kg), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.m, allow_negative_numbers = true)]
    m: f64,
    /// Rear axle to p (m), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l1, allow_negative_numbers = true)]
    l1: f64,
    /// p to steering joint (m), >= 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l2, allow_negative_numbers = true)]
    l2: f64,
    /// Steering link length (m), > 0.
    #[arg(long, default_value_t = Vehicle::NOMINAL.l3, allow_negative_numbers = true)]
    l3: f64,
    /// Initial steering angle φ(0) (rad), torque mode.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phi_initial: f64,
    /// Initial steering rate φ̇(0) (rad/s), torque mode.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phidot_initial: f64,
    /// Initial ẋ (m/s); ẏ(0) and θ̇(0) follow from the constraints.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    xdot0: f64,
    /// Initial x of p (m).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    x0: f64,
    /// Initial y of p (m).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    y0: f64,
    /// Initial body angle θ(0) (rad).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    theta0: f64,
    /// Final time (s), > 0.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    t_end: f64,
    /// Relative tolerance, in [1e-15, 1e-1].
    #[arg(long, default_value_t = 1e-12, allow_negative_numbers = true)]
    rtol: f64,
    /// Absolute tolerance, in (0, 1].
    #[arg(long, default_value_t = 1e-12, allow_negative_numbers = true)]
    atol: f64,
    /// Step limit of the integrator.
    #[arg(long, default_value_t = 5_000_000)]
    max_steps: usize,
    /// Output format: csv (time series) or json (samples and summary).
    #[arg(long, value_enum, default_value_t = SeriesFormat::Csv)]
    format: SeriesFormat,
    /// Sample at exactly these times (comma-separated, within [0, t-end]) instead of a uniform grid.
    #[arg(long, value_name = "T1,T2,...")]
    at_times: Option<String>,
    /// Spacing of the uniform output grid (s), > 0.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    dt: f64,
    /// Write to this file instead of stdout.
    #[arg(long, short)]
    out: Option<PathBuf>,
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
        Err(CliError::usage(format!("--{flag} {value} is out of range: {range}")))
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
        check("omega", self.omega, self.omega > 0.0, "need omega > 0 (rad/s)")?;
        check("t-end", self.t_end, self.t_end > 0.0, "need t-end > 0 (s)")?;
        check("rtol", self.rtol, (1e-15..=1e-1).contains(&self.rtol), "need 1e-15 <= rtol <= 0.1")?;
        check("atol", self.atol, self.atol > 0.0 && self.atol <= 1.0, "need 0 < atol <= 1")?;
        check("dt", self.dt, self.dt > 0.0, "need dt > 0 (s)")?;
        if self.max_steps == 0 {
            return Err(CliError::usage("--max-steps 0 is out of range: need max-steps >= 1"));
        }
        for (flag, v) in [
            ("offset", self.offset),
            ("phase", self.phase),
            ("phi-initial", self.phi_initial),
            ("phidot-initial", self.phidot_initial),
            ("xdot0", self.xdot0),
            ("x0", self.x0),
            ("y0", self.y0),
            ("theta0", self.theta0),
        ] {
            check(flag, v, true, "need a finite number")?;
        }
        let amplitude = self.amplitude.unwrap_or(match self.input {
            InputKind::Angle => 0.6,
            InputKind::Torque => 1.0,
        });
        check("amplitude", amplitude, true, "need a finite number")?;
        let mut signal = match self.waveform {
            Waveform::Sine => InputSignal::sine(self.offset, amplitude, self.omega, self.phase),
            Waveform::Triangle => InputSignal::triangle(self.offset, amplitude, self.omega, self.phase),
        };
        if let Some(h) = &self.harmonics {
            match &mut signal.shape {
                Shape::Harmonics { terms } => terms.extend(parse_harmonics(h)?),
                Shape::Triangle { .. } => {
                    return Err(CliError::usage("--harmonics applies to --waveform sine only"));
                }
            }
        }
        let actuation = match self.input {
            InputKind::Angle => Actuation::Angle { phi: signal },
            InputKind::Torque => {
                Actuation::Torque { tau: signal, phi_initial: self.phi_initial, phidot_initial: self.phidot_initial }
            }
        };
        Ok(SimulationSpec {
            vehicle: Vehicle { m: self.m, l1: self.l1, l2: self.l2, l3: self.l3 },
            actuation,
            initial_pose: [self.x0, self.y0, self.theta0],
            xdot_initial: self.xdot0,
            t_end: self.t_end,
            options: IntegratorOptions {
                rtol: self.rtol,
                atol: self.atol,
                max_steps: self.max_steps,
                ..Default::default()
            },
        })
    }
}

/// `twistcar simulate`.
pub fn simulate(args: &SimulateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let spec = args.spec()?;
    let times = match &args.at_times {
        Some(text) => {
            let ts = parse_list("at-times", text)?;
            if let Some(t) = ts.iter().find(|t| !(0.0..=spec.t_end).contains(*t)) {
                return Err(CliError::usage(format!("--at-times: {t} is outside [0, t-end = {}]", spec.t_end)));
            }
            Some(ts)
        }
        None => None,
    };
    let mut progress = Progress::new();
    let sim =
        run_simulation(&spec, &mut |f| progress.update("simulating", f)).map_err(|e| CliError::failed(e.to_string()));
    progress.finish();
    let sim = sim?;
    let n_grid = ((spec.t_end / args.dt).round() as usize + 1).clamp(2, 10_000_001);
    let samples = match &times {
        Some(ts) => sim.samples_at(ts).map_err(CliError::usage)?,
        None => sim.uniform_samples(n_grid),
    };
    if samples.iter().any(|s| s.values().iter().any(|v| !v.is_finite())) {
        return Err(CliError::failed("the simulation produced non-finite values"));
    }
    let text = match args.format {
        SeriesFormat::Csv => output::samples_csv(&samples),
        SeriesFormat::Json => {
            let summary = sim.summary(n_grid.max(1001));
            output::simulation_json(&samples, &summary, &spec) + "\n"
        }
    };
    emit(&args.out, &text, out)
}

/// Writes to the file (atomically: temporary file, then rename) or to `out`.
pub(crate) fn emit(path: &Option<PathBuf>, text: &str, out: &mut dyn Write) -> Result<(), CliError> {
    match path {
        Some(p) => {
            let tmp = p.with_extension("tmp~");
            std::fs::write(&tmp, text)
                .and_then(|_| std::fs::rename(&tmp, p))
                .map_err(|e| CliError::failed(format!("cannot write {}: {e}", p.display())))
        }
        None => out.write_all(text.as_bytes()).map_err(|e| CliError::failed(format!("cannot write output: {e}"))),
    }
}

/// `twistcar figures`.
pub fn figures(args: &FiguresArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut progress = Progress::new();
    let files = twistcar_figures::paper_figures(&args.out, &mut |what, f| progress.update(what, f));
    progress.finish();
    let mut files = files.map_err(|e| CliError::failed(e.to_string()))?;
    files.extend(fig5(&args.out, &mut progress)?);
    progress.finish();
    let mut text = String::new();
    for f in files {
        text.push_str(&format!("{}  {}\n", f.path.display(), f.description));
    }
    text.push_str(&format!("CSV data beside each plot in {}\n", args.out.display()));
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

/// Figs. 5a–c: series against simulation (the data comes from `twistcar-verify`).
fn fig5(dir: &std::path::Path, progress: &mut Progress) -> Result<Vec<twistcar_figures::FigureFile>, CliError> {
    use twistcar_figures::{write_csv, FigureFile, LinePlot, LineStyle, Series};
    let d = twistcar_verify::fig5_data(&mut |k, n| progress.update("fig5c sweep", k as f64 / n as f64))
        .map_err(CliError::failed)?;
    let fail = |e: twistcar_figures::FigureError| CliError::failed(e.to_string());
    let zip = |a: &[f64], b: &[f64]| a.iter().copied().zip(b.iter().copied()).collect::<Vec<_>>();
    let mut out = Vec::new();
    let plots = [
        (
            "fig5a_theta",
            "Fig. 5a  theta(t): simulation vs leading order, eps = 0.5, alpha = 0.2, beta = 0.5",
            "theta [rad]",
            &d.theta_simulated,
            &d.theta_series,
            "series through eps^3",
        ),
        (
            "fig5b_vx",
            "Fig. 5b  v_x(t): simulation vs leading order, eps = 0.5",
            "v_x",
            &d.vx_simulated,
            &d.vx_series,
            "series through eps^2",
        ),
    ];
    for (name, title, ylab, sim, ser, label) in plots {
        let path = dir.join(format!("{name}.svg"));
        LinePlot {
            title: title.into(),
            x_label: "t".into(),
            y_label: ylab.into(),
            series: vec![
                Series::solid("simulation", zip(&d.t, sim)),
                Series::solid(label, zip(&d.t, ser)).with_style(LineStyle::Dashed),
            ],
            ..Default::default()
        }
        .write_svg(&path, 800, 420)
        .map_err(fail)?;
        let rows: Vec<Vec<f64>> = d.t.iter().zip(sim.iter().zip(ser)).map(|(t, (a, b))| vec![*t, *a, *b]).collect();
        write_csv(&dir.join(format!("{name}.csv")), &["t", "simulation", "series"], &rows).map_err(fail)?;
        out.push(FigureFile {
            path,
            description: title.split("  ").next().unwrap_or(title).to_string() + ": series vs simulation",
        });
    }
    let lg = |v: &[f64]| {
        d.eps_sweep.iter().zip(v).map(|(e, a)| (e.log10(), a.abs().max(1e-300).log10())).collect::<Vec<_>>()
    };
    let path = dir.join("fig5c_mean_acceleration.svg");
    LinePlot {
        title: "Fig. 5c  mean forward acceleration vs eps (log-log)".into(),
        x_label: "log10 eps".into(),
        y_label: "log10 mean acceleration".into(),
        series: vec![
            Series::solid("simulation (least-squares slope of v_x)", lg(&d.mean_acceleration_simulated)),
            Series::solid("a2 eps^2", lg(&d.mean_acceleration_eps2)).with_style(LineStyle::Dashed),
            Series::solid("a2 eps^2 + a4 eps^4 + a6 eps^6", lg(&d.mean_acceleration_order6))
                .with_style(LineStyle::Dotted),
        ],
        ..Default::default()
    }
    .write_svg(&path, 800, 520)
    .map_err(fail)?;
    let rows: Vec<Vec<f64>> = (0..d.eps_sweep.len())
        .map(|i| {
            vec![
                d.eps_sweep[i],
                d.mean_acceleration_simulated[i],
                d.mean_acceleration_eps2[i],
                d.mean_acceleration_order6[i],
            ]
        })
        .collect();
    write_csv(&dir.join("fig5c_mean_acceleration.csv"), &["eps", "simulated", "eps2_law", "order6_law"], &rows)
        .map_err(fail)?;
    out.push(FigureFile {
        path,
        description: "Fig. 5c: mean acceleration, simulation vs eps^2 and order-6 laws".into(),
    });
    Ok(out)
}
