//! `twistcar simulate --model M`: a model file's vehicle through the generic simulator
//! (nondimensional; the input acts on the first shape, the others stay at 0).

use crate::model_arg::load_model;
use crate::point::parse_point;
use crate::progress::Progress;
use crate::simulate_cmd::{check_drift, emit, InputKind, SeriesFormat, SimulateArgs};
use crate::CliError;
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use twistcar_algebra::{Rational, ToF64};
use twistcar_numeric::{
    output, simulate_matrix_vehicle, InputSignal, MatrixRunSpec, MatrixSample, MatrixVehicle, ShapeDrive, ShapeInput,
    Stats,
};
use twistcar_verify::FileVehicle;

/// What the JSON output echoes of the run.
#[derive(Serialize)]
struct ModelRunEcho<'a> {
    model: &'a str,
    parameters: BTreeMap<String, f64>,
    input: &'static str,
    /// The first shape's signal (its torque, or its angle).
    signal: &'a InputSignal,
    shape: &'a str,
    /// Every shape's drive, in the model's order.
    shapes: Vec<ShapeEcho<'a>>,
    vx_initial: f64,
    t_end: f64,
}

/// One shape's drive in the JSON echo.
#[derive(Serialize)]
struct ShapeEcho<'a> {
    name: &'a str,
    /// `angle` (prescribed), `torque`, or `held` (under torque input, a shape without one).
    drive: &'static str,
    signal: &'a InputSignal,
}

/// Flags of the built-in dimensional vehicle, which a model does not have.
fn refuse_twistcar_flags(args: &SimulateArgs) -> Result<(), CliError> {
    let nominal = twistcar_paper_vehicle::Vehicle::NOMINAL;
    let set = [
        ("m", args.m != nominal.m),
        ("l1", args.l1 != nominal.l1),
        ("l2", args.l2 != nominal.l2),
        ("l3", args.l3 != nominal.l3),
        ("xdot0", args.xdot0 != 0.0),
        ("x0", args.x0 != 0.0),
        ("y0", args.y0 != 0.0),
        ("theta0", args.theta0 != 0.0),
    ];
    match set.iter().find(|(_, changed)| *changed) {
        Some((flag, _)) => Err(CliError::usage(format!(
            "--{flag} is a flag of the built-in dimensional twistcar; with --model the vehicle is the file's \
             (parameters with --param, initial speed with --vx0; the pose starts at 0)"
        ))),
        None => Ok(()),
    }
}

/// The model's parameter values: those given (by --at or --param) over the file's [defaults];
/// every parameter needs one.
fn parameters(
    model: &twistcar_model::ModelFile,
    given: HashMap<String, Rational>,
    flag: &str,
) -> Result<HashMap<String, Rational>, CliError> {
    let names: Vec<&str> = model.parameters.iter().map(String::as_str).collect();
    let mut values: HashMap<String, Rational> = model.defaults.clone().into_iter().collect();
    values.extend(given);
    if let Some(missing) = names.iter().find(|n| !values.contains_key(**n)) {
        return Err(CliError::usage(format!(
            "--{flag}: no value for {missing} ({} has no default for it), e.g. --{flag} {missing}=1/5",
            model.name
        )));
    }
    Ok(values)
}

/// `twistcar simulate --model M`.
pub(crate) fn simulate_model(args: &SimulateArgs, model_arg: &str, out: &mut dyn Write) -> Result<(), CliError> {
    let run = run_model(args, model_arg, args.format == SeriesFormat::Json)?;
    let text = match args.format {
        SeriesFormat::Csv => output::matrix_samples_csv(&run.columns, &run.samples),
        SeriesFormat::Json => {
            output::matrix_simulation_json(&run.columns, &run.samples, &run.uniform, run.stats, &run.echo()) + "\n"
        }
    };
    emit(&args.out, &text, out)
}

/// A model's simulation as `simulate --model` runs it, before it is written.
pub(crate) struct ModelRun {
    /// The samples' column names ([`MatrixSample::columns`]).
    pub columns: Vec<String>,
    /// The samples at the output times.
    pub samples: Vec<MatrixSample>,
    /// The samples of the summary's uniform grid (empty unless asked for).
    pub uniform: Vec<MatrixSample>,
    /// The integrator's counts.
    pub stats: Stats,
    model: twistcar_model::ModelFile,
    values: HashMap<String, Rational>,
    input: InputKind,
    signals: Vec<InputSignal>,
    torqued: Vec<bool>,
    vx_initial: f64,
    t_end: f64,
}

impl ModelRun {
    /// What the JSON output echoes of the run.
    fn echo(&self) -> ModelRunEcho<'_> {
        ModelRunEcho {
            model: &self.model.name,
            parameters: self.values.iter().map(|(n, q)| (n.clone(), q.to_f64())).collect(),
            input: match self.input {
                InputKind::Angle => "angle",
                InputKind::Torque => "torque",
            },
            signal: &self.signals[0],
            shape: &self.model.shapes[0],
            shapes: self
                .model
                .shapes
                .iter()
                .zip(&self.signals)
                .zip(&self.torqued)
                .map(|((name, signal), &torqued)| ShapeEcho {
                    name,
                    drive: match (self.input, torqued) {
                        (InputKind::Angle, _) => "angle",
                        (InputKind::Torque, true) => "torque",
                        (InputKind::Torque, false) => "held",
                    },
                    signal,
                })
                .collect(),
            vx_initial: self.vx_initial,
            t_end: self.t_end,
        }
    }

    /// The JSON document `simulate --model M --format json` writes, without its samples.
    pub(crate) fn document_without_samples(&self) -> String {
        let summary = output::matrix_simulation_summary(&self.columns, &self.samples, &self.uniform, self.stats);
        let doc = serde_json::json!({ "spec": self.echo(), "summary": summary });
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    }
}

/// Runs `simulate --model M` up to its samples; `with_summary` adds the summary's uniform grid.
pub(crate) fn run_model(args: &SimulateArgs, model_arg: &str, with_summary: bool) -> Result<ModelRun, CliError> {
    refuse_twistcar_flags(args)?;
    let model = load_model(model_arg)?;
    // --at names the parameters and vx0; --param and --vx0 are its aliases (clap refuses both).
    let names: Vec<&str> = model.parameters.iter().map(String::as_str).collect();
    let (given, vx_at) = match (&args.at, &args.param) {
        (Some(text), _) => {
            let with_speed: Vec<&str> = names.iter().copied().chain([twistcar_perturb::VX0]).collect();
            let mut point = crate::point::model_point("at", text, &with_speed, &model)?;
            let vx0 = point.remove(twistcar_perturb::VX0).map(|q| q.to_f64());
            (point, vx0)
        }
        (None, Some(text)) => (crate::point::model_point("param", text, &names, &model)?, None),
        (None, None) => (HashMap::new(), None),
    };
    let values = parameters(&model, given, if args.at.is_some() { "at" } else { "param" })?;
    let vehicle = FileVehicle::new(&model, &values).map_err(|e| CliError::usage(e.to_string()))?;
    let (signals, torqued, options) = args.input_and_options(&model.shapes)?;
    let k = vehicle.shape_count();
    let velocity_names = model.velocity_names();
    let mut velocities_initial = Vec::new();
    if let Some(text) = &args.initial {
        let allowed: Vec<&str> = velocity_names[1..].iter().map(String::as_str).collect();
        for (name, q) in parse_point("initial", text, &allowed)? {
            let i = velocity_names.iter().position(|v| *v == name).unwrap_or(0);
            if args.input == InputKind::Angle && i >= 3 {
                return Err(CliError::usage(format!(
                    "--initial {name}: with angle input the shape rates come from the input"
                )));
            }
            velocities_initial.push((i, q.to_f64()));
        }
    }
    let input = match args.input {
        InputKind::Angle => {
            if args.phi_initial.is_some() || args.phidot_initial.is_some() {
                return Err(CliError::usage("--phi-initial and --phidot-initial apply to --input torque only"));
            }
            ShapeInput::Angles(signals.clone())
        }
        InputKind::Torque => {
            let names: Vec<String> = (0..k).filter(|&l| torqued[l]).map(|l| model.shapes[l].clone()).collect();
            model.check_torque_determined(&names).map_err(|m| CliError::usage(format!("{}: {m}", model.name)))?;
            let mut shapes_initial = vec![0.0; k];
            shapes_initial[0] = args.phi_initial.unwrap_or(0.0);
            let mut rates_initial = vec![0.0; k];
            rates_initial[0] = args.phidot_initial.unwrap_or(0.0);
            for (i, x) in velocities_initial.iter().filter(|(i, _)| *i >= 3) {
                rates_initial[i - 3] = *x;
            }
            velocities_initial.retain(|(i, _)| *i < 3);
            // A held shape stays where it starts, at rest.
            if let Some(l) = (0..k).find(|&l| !torqued[l] && rates_initial[l] != 0.0) {
                let flag =
                    if l == 0 { "--phidot-initial".to_string() } else { format!("--initial {}dot", model.shapes[l]) };
                return Err(CliError::usage(format!(
                    "{flag}: {} carries no torque, so it is held (give it a --torque to let it move)",
                    model.shapes[l]
                )));
            }
            if torqued.iter().all(|&t| t) {
                ShapeInput::Torques { torques: signals.clone(), shapes_initial, rates_initial }
            } else {
                let drives = (0..k)
                    .map(|l| match torqued[l] {
                        true => ShapeDrive::Torque(signals[l].clone()),
                        false => ShapeDrive::Angle(InputSignal::constant(shapes_initial[l])),
                    })
                    .collect();
                ShapeInput::Mixed { drives, shapes_initial, rates_initial }
            }
        }
    };
    if (vx_at.is_some() || args.vx0.is_some()) && twistcar_perturb::is_kinematic(&model) {
        return Err(CliError::usage(format!(
            "{}: {} is principally kinematic (its constraints fix the body velocity from the shape rates): it \
             starts with the velocity its gait's initial rates give, so there is no vx0 to set; leave it out",
            if vx_at.is_some() { "--at vx0" } else { "--vx0" },
            model.name
        )));
    }
    let vx_initial = vx_at.or(args.vx0).unwrap_or(0.0);
    if !(vx_initial.is_finite() && vx_initial.abs() <= 1e6) {
        return Err(CliError::usage(format!(
            "{} {} is out of range: need |value| <= 1e6",
            if vx_at.is_some() { "--at vx0" } else { "--vx0" },
            crate::number_text(vx_initial)
        )));
    }
    let spec = MatrixRunSpec { input, vx_initial, velocities_initial, t_end: args.t_end, options: options.clone() };
    let (output_times, summary_times) = args.sample_times(args.t_end)?;
    let mut all = output_times.clone();
    if with_summary {
        all.extend(&summary_times);
    }
    let mut progress = Progress::new();
    let run = simulate_matrix_vehicle(&vehicle, &spec, &all, &mut |f| progress.update("simulating", f))
        .map_err(|e| CliError::failed(format!("{}: {e}", model.name)));
    progress.finish();
    let mut run = run?;
    let uniform = run.samples.split_off(output_times.len());
    check_residual(run.samples.iter().chain(&uniform), options.rtol, options.atol)?;
    Ok(ModelRun {
        columns: MatrixSample::columns(&vehicle),
        samples: run.samples,
        uniform,
        stats: run.stats,
        model,
        values,
        input: args.input,
        signals,
        torqued,
        vx_initial,
        t_end: args.t_end,
    })
}

/// As for the built-in vehicle: non-finite values are never printed, and a run that drifted off
/// its constraints is refused ([`check_drift`]).
fn check_residual<'a>(samples: impl Iterator<Item = &'a MatrixSample>, rtol: f64, atol: f64) -> Result<(), CliError> {
    let mut worst: Option<&MatrixSample> = None;
    let mut speed = 1.0f64;
    for s in samples {
        if s.values().iter().any(|v| !v.is_finite()) {
            return Err(CliError::failed(format!(
                "the simulation produced non-finite values at t = {}",
                crate::number_text(s.t)
            )));
        }
        speed = s.velocity.iter().fold(speed, |m, v| m.max(v.abs()));
        if worst.is_none_or(|w| s.constraint_residual > w.constraint_residual) {
            worst = Some(s);
        }
    }
    check_drift(worst.map(|w| (w.t, w.constraint_residual)), speed, rtol, atol)
}
