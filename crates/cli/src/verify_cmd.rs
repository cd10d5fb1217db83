//! `twistcar verify`: series against integration of the full model.

use crate::progress::Progress;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use twistcar_figures::{LinePlot, Series};
use twistcar_papercheck::{default_points, default_torque_points, torque_window, verify_angle, verify_torque};
use twistcar_perturb::{Configuration, TorqueMode};
use twistcar_verify::{ModelPoint, VerifyReport};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    Text,
    Markdown,
    Json,
}

/// A request the method does not take is bad usage (exit 2); anything else is a failure.
fn verify_failure(e: twistcar_verify::VerifyError) -> CliError {
    match e {
        twistcar_verify::VerifyError::Request(m) | twistcar_verify::VerifyError::Model(m) => CliError::usage(m),
        other => CliError::failed(other.to_string()),
    }
}

/// Flags of `twistcar verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// Check this model's series instead of the built-in twistcar's: a shipped model's name or a
    /// model file (docs/models.md), simulated through the generic path: angle or torque input on
    /// its first shape, or --gait on any of its shapes.
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// With --model: parameter points, ';'-separated, each NAME=VALUE,... naming every parameter and
    /// the speed: v0 for models of the paper's form (one shape, two constraints, no damping), else
    /// the initial forward speed vx0 [default: the file's [defaults] with v0 = 1/2 and v0 = 1; for
    /// the general reduction, from rest (vx0 = 0) at the defaults and at the defaults times 3/2].
    #[arg(long, value_name = "POINT;POINT...")]
    at: Option<String>,
    /// Angle input as a gait, the syntax of `expand --gait` ("phi = sin(t) + 1/3*sin(3*t)"): its
    /// series through the general reduction against the simulation under the same input (the
    /// twistcar's file unless --model is given; points name vx0). Repeat it to drive several
    /// shapes, one gait each (the others held at their operating angle).
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    gait: Vec<String>,
    /// With --input torque: a torque's waveform on a shape, tau = eps*g(t), in the --gait syntax
    /// [default: sin(t) on the first shape]. Repeat it for torques on several shapes, one each;
    /// shapes without one are held at their operating angle, in the series and the simulation.
    /// Through the general reduction (the twistcar's file unless --model is given).
    /// `@PATH` reads them from a file: one `SHAPE = G(t)` per line, `#` starting a comment.
    #[arg(long, value_name = "SHAPE = G(t)|@PATH")]
    torque: Vec<String>,
    /// Which input.
    #[arg(long, value_enum, default_value_t = crate::expand_cmd::InputKind::Angle)]
    input: crate::expand_cmd::InputKind,
    /// Torque input only: `full` checks the series with its transients from rest; `steady` checks the
    /// transient-free series, with the simulation started on the steady solution [default: full].
    #[arg(long, value_enum)]
    mode: Option<crate::expand_cmd::ModeArg>,
    #[arg(long, default_value = "0", value_parser = crate::expand_cmd::expand_angle_value, value_name = "ANGLE", allow_hyphen_values = true,
          help = crate::expand_cmd::EXPAND_PHI0_HELP)]
    phi0: crate::expand_cmd::ExpandAngle,
    #[arg(long, conflicts_with = "phi0", value_parser = crate::s0_arg::named_angle_value, value_name = "SHAPE=ANGLE",
          allow_hyphen_values = true, help = crate::s0_arg::S0_HELP)]
    s0: Option<crate::s0_arg::NamedAngle>,
    /// Orders N of the series to check, comma-separated (each 1..=20; torque 1..=8) [default: 1..8; torque and
    /// --model 1..6].
    #[arg(long, allow_hyphen_values = true)]
    orders: Option<String>,
    /// Amplitudes, comma-separated, each in [1e-6, 0.5], at least two distinct [default: 0.02,0.05,0.1,0.2,0.3; torque 0.0025..0.02].
    #[arg(long, allow_hyphen_values = true)]
    eps: Option<String>,
    /// End of the time window [0, T] [default: 10; torque 4 about phi0 = 0, and about the unstable phi0 = pi
    /// the T where e^(mu T) = 11 for the largest eigenvalue mu of (28), about 1].
    #[arg(long)]
    t_end: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ReportFormat::Text)]
    format: ReportFormat,
    /// Torque input about phi0 = 0: skip the long-run checks (the steady series after the transient
    /// from rest, (31) against the moving average of v's extrema to t = 400, the decay exponents to
    /// t = 3000; a few seconds).
    #[arg(long)]
    no_long_time: bool,
    /// Also write an SVG of log10(error of v_x) against log10(eps) for the first parameter point.
    #[arg(long)]
    svg: Option<PathBuf>,
}

fn list<T: std::str::FromStr>(flag: &str, text: &str) -> Result<Vec<T>, CliError> {
    text.split(',')
        .map(|s| {
            s.trim().parse::<T>().map_err(|_| CliError::usage(format!("--{flag}: '{}' is not a valid entry", s.trim())))
        })
        .collect()
}

/// `twistcar verify`.
pub fn verify(args: &VerifyArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let phi0 = crate::s0_arg::operating_angle(args.phi0, args.s0.as_ref());
    let torque = args.input == crate::expand_cmd::InputKind::Torque;
    if !torque && args.mode.is_some() {
        return Err(CliError::usage("--mode applies to --input torque only (the angle input has no transients)"));
    }
    let mode = args.mode.map_or(TorqueMode::Full, |m| m.torque_mode());
    // The torque input's forcing is 1/(alpha beta)^2 times the input, so its defaults are smaller.
    // A model's series may converge faster than the twistcar's, so that at N = 7, 8 the errors sink
    // below the integration's accuracy at the default amplitudes: N = 1..6 there.
    let orders_text = args.orders.clone().unwrap_or_else(|| {
        if torque || args.model.is_some() {
            "1,2,3,4,5,6".into()
        } else {
            "1,2,3,4,5,6,7,8".into()
        }
    });
    let eps_text = args.eps.clone().unwrap_or_else(|| {
        if torque {
            "0.0025,0.005,0.01,0.02".into()
        } else {
            "0.02,0.05,0.1,0.2,0.3".into()
        }
    });
    // Away from 0 and pi only a model file's general reduction expands (the twistcar's file by default).
    let straight = phi0.exact().configuration().filter(|_| phi0.is_straight());
    let (window, window_note) = match (torque, straight) {
        (true, Some(config)) => torque_window(config, &default_torque_points()).map_err(verify_failure)?,
        _ => (10.0, None),
    };
    // A window the user chose is theirs; past the default about an unstable phi0, say what to expect.
    let (t_end, note) = match args.t_end {
        Some(t) if t > window && window_note.is_some() => (
            t,
            Some(format!(
                "warning: T = {t} is past the default window T = {window:.4} of the unstable phi0: the omitted terms grow like e^(k mu t) and the slopes may not reach their orders"
            )),
        ),
        Some(t) => (t, None),
        None => (window, window_note),
    };
    let orders: Vec<usize> = list("orders", &orders_text)?;
    if torque {
        // Each series is expanded two orders further, at each point; past N = 8 the errors at
        // usable eps sink below the integration's accuracy and the expansion takes minutes.
        if let Some(n) = orders.iter().find(|n| !(1..=8).contains(*n)) {
            return Err(CliError::usage(format!("--orders: {n} is out of range for --input torque: need 1 <= N <= 8")));
        }
    }
    if let Some(n) = orders.iter().find(|n| !(1..=20).contains(*n)) {
        return Err(CliError::usage(format!("--orders: {n} is out of range: need 1 <= N <= 20")));
    }
    let eps: Vec<f64> = list("eps", &eps_text)?;
    if let Some(e) = eps.iter().find(|e| !(e.is_finite() && **e >= 1e-6 && **e <= 0.5)) {
        return Err(CliError::usage(format!(
            "--eps: {} is out of range: need 1e-6 <= eps <= 0.5 (below 1e-6 every error is under the integrator's accuracy)",
            crate::number_text(*e)
        )));
    }
    let mut distinct = eps.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    if distinct.len() < 2 {
        return Err(CliError::usage(format!(
            "--eps: need at least two distinct amplitudes to fit a slope, got {}",
            distinct.iter().map(|e| crate::number_text(*e)).collect::<Vec<_>>().join(", ")
        )));
    }
    if distinct.len() < eps.len() {
        return Err(CliError::usage("--eps: an amplitude is given twice"));
    }
    if !(t_end.is_finite() && (0.1..=1000.0).contains(&t_end)) {
        return Err(CliError::usage(format!(
            "--t-end {} is out of range: need 0.1 <= t-end <= 1000 (over shorter windows the errors are below the integrator's accuracy)",
            crate::number_text(t_end)
        )));
    }
    if !args.torque.is_empty() && !torque {
        return Err(CliError::usage("--torque is the torque input's waveform: give --input torque"));
    }
    if args.at.is_some() && args.model.is_none() && args.gait.is_empty() && args.torque.is_empty() && straight.is_some()
    {
        return Err(CliError::usage(
            "--at names points of a model: give --model (or --gait, or a --phi0 other than 0 and pi)",
        ));
    }
    if torque && !args.gait.is_empty() {
        return Err(CliError::usage("--gait is a shape motion: it applies to --input angle"));
    }
    let model = crate::gait_arg::model_for(
        args.model.as_deref(),
        !args.gait.is_empty() || !args.torque.is_empty() || straight.is_none(),
    )
    .map(crate::model_arg::load_model)
    .transpose()?;
    // The built-in twistcar's one shape is phi.
    let shapes = model.as_ref().map_or_else(|| vec!["phi".to_string()], |m| m.shapes.clone());
    crate::s0_arg::check_shape(args.s0.as_ref(), &shapes)?;
    let (gaits, torques) = crate::gait_arg::shape_inputs(model.as_ref(), &args.gait, &args.torque)?;
    // The inputs are read: refuse an --svg over one of them before the long work.
    if let Some(path) = &args.svg {
        twistcar_files::refuse_if_input(path).map_err(CliError::write)?;
    }
    // The model's problem: its order and point are set per point by the check. The paper's
    // reduction where it applies (its v0 in the points), else the general one (vx0).
    let problem = model.as_ref().map(|m| {
        let input = if torque { twistcar_perturb::Input::Torque } else { twistcar_perturb::Input::Angle };
        let mut p = twistcar_perturb::Problem::new(m.clone(), input, 1);
        p.waveforms = if torque { torques.clone() } else { gaits.clone() };
        p.operating_angle = phi0;
        // The angle input's series keep their transients too: the simulation starts at the base state.
        p.mode = mode;
        p
    });
    let reduced = match &problem {
        Some(p) if p.route() == twistcar_perturb::Route::Paper => Some(crate::model_arg::reduced(&p.model)?),
        // The model reduces (else a one-line refusal before any simulation).
        Some(p) => p.plan().map(|_| None).map_err(crate::problem_arg::problem_error)?,
        None => None,
    };
    let symbolic = phi0 == crate::expand_cmd::ExpandAngle::Symbolic;
    if symbolic && args.at.is_none() {
        return Err(CliError::usage(format!(
            "--phi0 symbolic: give --at with {} = tan(phi0/2) in each point, e.g. --at alpha=1/5,beta=1/2,vx0=1,{}=1/3",
            twistcar_perturb::HALF_ANGLE_TANGENT,
            twistcar_perturb::HALF_ANGLE_TANGENT
        )));
    }
    let model_points = match &model {
        Some(m) => Some(model_points(m, args.at.as_deref(), reduced.as_ref(), phi0.exact(), symbolic)?),
        None => None,
    };
    let mut progress = Progress::new();
    let mut tick = |d: usize, n: usize| progress.update(&format!("simulations {d}/{n}"), d as f64 / n as f64);
    let report = if let (Some(p), Some(points)) = (&problem, &model_points) {
        // A model's torque amplitudes default to what keeps its shape's excursion small (chosen
        // from the series), not the twistcar's.
        let eps: &[f64] = if torque && args.eps.is_none() { &[] } else { &eps };
        twistcar_verify::verify_model(p, points, &orders, eps, t_end, &mut tick)
    } else {
        let config = crate::expand_cmd::configuration(phi0.exact(), "the built-in twistcar is verified")?;
        if torque {
            verify_torque(config, mode, &default_torque_points(), &orders, &eps, t_end, &mut tick)
        } else {
            verify_angle(config, &default_points(), &orders, &eps, t_end, &mut tick)
        }
    };
    progress.finish();
    let mut report = report.map_err(verify_failure)?;
    report.notes.extend(note);
    if torque && straight == Some(Configuration::Zero) && !args.no_long_time && model.is_none() {
        progress.update("long-time runs of the averaged dynamics (t up to 3000)", 0.0);
        report.long_time = twistcar_papercheck::long_time_torque().map_err(verify_failure)?;
        progress.finish();
    }
    if let Some(path) = &args.svg {
        svg(&report, path)?;
    }
    let text = match args.format {
        ReportFormat::Text => report.text(),
        ReportFormat::Markdown => report.markdown(),
        ReportFormat::Json => format!("{}\n", serde_json::to_string_pretty(&report).expect("json")),
    };
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))?;
    if report.all_agree() {
        Ok(())
    } else {
        Err(CliError::failed("some fitted slopes disagree with the predicted order (see the report)"))
    }
}

/// `--at` of a model: ';'-separated points naming every parameter and the speed, or the file's
/// defaults at two speeds. `paper`: the paper's reduction expands the model (its speed v0, which
/// a point may give as the forward speed vx0, converted once about `s0`).
fn model_points(
    model: &twistcar_model::ModelFile,
    text: Option<&str>,
    paper: Option<&twistcar_model::ReducedEquations>,
    s0: twistcar_perturb::OperatingAngle,
    symbolic_angle: bool,
) -> Result<Vec<ModelPoint>, CliError> {
    let general = paper.is_none();
    let speed = if general { twistcar_perturb::VX0 } else { twistcar_perturb::V0 };
    let mut names: Vec<&str> = model.parameters.iter().map(String::as_str).collect();
    // A principally kinematic vehicle has no initial speed: its gait sets it.
    let kinematic = general && twistcar_perturb::is_kinematic(model);
    if !kinematic {
        names.push(speed);
    }
    if symbolic_angle {
        names.push(twistcar_perturb::HALF_ANGLE_TANGENT);
    }
    let accepted: Vec<&str> = names.iter().copied().chain(paper.map(|_| twistcar_perturb::VX0)).collect();
    let converted = |values: std::collections::HashMap<String, twistcar_algebra::Rational>| match paper {
        Some(r) => {
            let mut values = twistcar_perturb::with_reduced_speed(values, r, &model.shapes[0], s0)
                .map_err(crate::problem_arg::problem_error)?;
            values.remove(twistcar_perturb::VX0);
            Ok(values)
        }
        None => Ok(values),
    };
    let ordered =
        |values: std::collections::HashMap<String, twistcar_algebra::Rational>| -> Result<ModelPoint, CliError> {
            let mut out = Vec::new();
            for n in &names {
                let q = values.get(*n).ok_or_else(|| {
                    CliError::usage(format!(
                        "--at: a point has no value for {n} (each point names {})",
                        names.join(", ")
                    ))
                })?;
                out.push((n.to_string(), q.clone()));
            }
            Ok(ModelPoint { values: out })
        };
    match text {
        Some(t) => {
            t.split(';').map(|p| ordered(converted(crate::point::model_point("at", p, &accepted, model)?)?)).collect()
        }
        None => {
            // The paper's reduction: two speeds. The general one: from rest (where a sleigh's base
            // motion is neutral), at the defaults and at the defaults scaled by 3/2.
            let defaults: std::collections::HashMap<_, _> = model.defaults.clone().into_iter().collect();
            let scaled = defaults.iter().map(|(k, q)| (k.clone(), q * twistcar_algebra::rational(3, 2))).collect();
            let choices = if general {
                vec![(defaults.clone(), twistcar_algebra::rational(0, 1)), (scaled, twistcar_algebra::rational(0, 1))]
            } else {
                vec![
                    (defaults.clone(), twistcar_algebra::rational(1, 2)),
                    (defaults.clone(), twistcar_algebra::rational(1, 1)),
                ]
            };
            let mut points = Vec::new();
            for (mut values, speed_value) in choices {
                values.insert(speed.to_string(), speed_value);
                points.push(ordered(values).map_err(|_| {
                    CliError::usage(format!(
                        "{} has no [defaults] for every parameter: give the points with --at NAME=VALUE,...",
                        model.name
                    ))
                })?);
            }
            Ok(points)
        }
    }
}

/// The orders one curve of `verify --svg` stands for, and its (eps, error) points.
type OrderCurve = (Vec<usize>, Vec<(f64, f64)>);

fn svg(report: &VerifyReport, path: &std::path::Path) -> Result<(), CliError> {
    let first = report.rows.first().map(|r| r.point.clone()).unwrap_or_default();
    // Orders whose v_x series are the same (the terms between vanish: odd orders add nothing to
    // v_x about phi0 = 0) have the same errors: one curve, its legend naming every such order.
    let mut groups: Vec<OrderCurve> = Vec::new();
    for &n in &report.orders {
        let pts: Vec<(f64, f64)> = report
            .rows
            .iter()
            .filter(|r| r.point == first && r.order == n && r.error_vx > 0.0)
            .map(|r| (r.eps, r.error_vx))
            .collect();
        match groups.last_mut() {
            Some((orders, same)) if *same == pts => orders.push(n),
            _ => groups.push((vec![n], pts)),
        }
    }
    let series = groups
        .into_iter()
        .enumerate()
        .map(|(k, (orders, pts))| {
            let names: Vec<String> = orders.iter().map(ToString::to_string).collect();
            let label = match orders.len() {
                1 => format!("N = {}", names[0]),
                _ => format!("N = {} (the same v_x series)", names.join(", ")),
            };
            let line = Series::solid(label, pts);
            if k % 2 == 0 {
                line.with_width(3)
            } else {
                line.with_style(twistcar_figures::LineStyle::Dashed)
            }
        })
        .collect();
    let plot = LinePlot {
        title: format!(
            "error of v_x vs ε{}, φ0 = {}, {first}",
            report.model.as_ref().map(|m| format!(" ({m})")).unwrap_or_default(),
            if report.configuration == "pi" { "π" } else { "0" }
        ),
        x_label: "ε  [rad]".into(),
        y_label: format!("max |error of v_x| on [0, {}]  [l ω]", report.t_end),
        series,
        log_x: true,
        log_y: true,
        ..Default::default()
    };
    plot.write_svg(path, 800, 520).map_err(CliError::figure)
}
