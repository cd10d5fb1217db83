//! The one place the CLI turns flags into an expansion [`Problem`], plans it, checks its order
//! and expands it with progress; and the one mapping of the engine's errors to exit codes.

use crate::expand_cmd::{check_order, ExpandAngle, InputKind, ModeArg};
use crate::progress::Progress;
use crate::CliError;
use twistcar_perturb::{Expansion, InitialValues, Input, Problem, ProblemError, Route, VX0};

/// The flags that say what is expanded (as `expand` takes them).
pub(crate) struct ProblemFlags<'a> {
    /// `--model` (the shipped twistcar file by default).
    pub model: Option<&'a str>,
    pub input: InputKind,
    pub mode: ModeArg,
    pub operating_angle: ExpandAngle,
    /// `--s0` as given (its shape is checked against the model's first).
    pub s0: Option<&'a crate::s0_arg::NamedAngle>,
    pub order: usize,
    pub at: Option<&'a str>,
    pub gait: &'a [String],
    pub torque: &'a [String],
    pub initial: Option<&'a str>,
}

/// A problem built from flags, with the `--initial` texts as given (for the header).
pub(crate) struct BuiltProblem {
    pub problem: Problem,
    pub initial_texts: Vec<(String, String)>,
}

/// Builds the problem the flags describe, its point checked against the model's names and
/// domains.
pub(crate) fn build_problem(flags: &ProblemFlags<'_>) -> Result<BuiltProblem, CliError> {
    let (initial, initial_texts) = match flags.initial {
        Some(text) => crate::point::parse_initial(text)?,
        None => (InitialValues::none(), Vec::new()),
    };
    let model = crate::model_arg::load_model(flags.model.unwrap_or("twistcar"))?;
    crate::s0_arg::check_shape(flags.s0, &model.shapes)?;
    if flags.input == InputKind::Torque && !flags.gait.is_empty() {
        return Err(CliError::usage(
            "--gait is a shape motion: it applies to --input angle (--torque gives a torque's)",
        ));
    }
    if flags.input != InputKind::Torque && !flags.torque.is_empty() {
        return Err(CliError::usage("--torque is the torque input's waveform: give --input torque"));
    }
    let (gaits, torques) = crate::gait_arg::shape_inputs(Some(&model), flags.gait, flags.torque)?;
    let input = match flags.input {
        InputKind::Angle => Input::Angle,
        InputKind::Torque => Input::Torque,
    };
    let mut problem = Problem::new(model, input, flags.order);
    problem.waveforms = if input == Input::Angle { gaits } else { torques };
    problem.operating_angle = flags.operating_angle;
    problem.mode = flags.mode.torque_mode();
    problem.initial = initial;
    if input == Input::Angle && flags.mode != ModeArg::Steady && problem.route() == Route::Paper {
        return Err(CliError::usage(
            "--mode applies to --input torque, and to models with damping (the twistcar's angle input has no transient)",
        ));
    }
    if let Some(text) = flags.at {
        let names_speed = text.split(',').any(|entry| entry.split('=').next().map(str::trim) == Some(VX0));
        if names_speed && twistcar_perturb::is_kinematic(&problem.model) {
            return Err(CliError::usage(format!(
                "--at vx0: {} is principally kinematic (its constraints fix the body velocity from the shape rates): \
                 its motion starts with the velocity its gait gives, so there is no vx0 to set; leave it out",
                problem.model.name
            )));
        }
        let names = problem.accepted_names();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        problem.point = Some(crate::point::model_point("at", text, &names, &problem.model)?);
    }
    Ok(BuiltProblem { problem, initial_texts })
}

/// Plans the problem, checks its order against what finishes here, and expands it with progress
/// on a terminal.
pub(crate) fn expand_problem(problem: &Problem) -> Result<Expansion, CliError> {
    let plan = problem.plan().map_err(problem_error)?;
    check_order(plan.kind(), problem.order)?;
    let mut progress = Progress::new();
    let e = plan.expand(&mut |k, n| progress.update(&format!("order {k}/{n}"), k as f64 / n as f64));
    progress.finish();
    e.map_err(problem_error)
}

/// The engine's refusal or failure as the CLI reports it: what the request cannot have is bad
/// usage (exit 2), a computation that failed is exit 1.
pub(crate) fn problem_error(e: ProblemError) -> CliError {
    match e {
        ProblemError::Point(m) => CliError::usage(format!("--at: {m}")),
        ProblemError::TooLarge(m) => CliError::usage(m),
        ProblemError::Undetermined { .. } => CliError::usage(e.to_string()),
        ProblemError::Model(_) | ProblemError::GeneralReduction(_) | ProblemError::General { .. } => {
            CliError::usage(e.to_string())
        }
        ProblemError::Torque(twistcar_perturb::ExpansionError::Unsupported(m)) => CliError::usage(m),
        ProblemError::Torque(twistcar_perturb::ExpansionError::IrrationalRates) => CliError::usage(e.to_string()),
        ProblemError::Reduction { .. } | ProblemError::Angle(_) | ProblemError::Torque(_) => {
            CliError::failed(e.to_string())
        }
    }
}
