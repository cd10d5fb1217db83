//! `twistcar gait`: the gait of H harmonics that maximizes the mean forward motion at order ε²
//! for a given effort, from the exact ε² quadratic form (perturb), averaged over the gait's start
//! phase, and a symmetric eigenproblem (numeric).

use crate::expand_cmd::InputKind;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::{rational, rational_to_f64, Rational, Trig};
use twistcar_perturb::{gait_quadratic_form, gait_quadratic_form_shapes, torque_quadratic_form, MeanMeasure};

/// What the best gait's effort is, in words (the JSON's `effort`).
pub(crate) const EFFORT: &str = "mean squared shape rate <(ds/dt)^2> over a period, in units of that of eps*sin(t): \
     sum over harmonics n of n^2 (a_n^2 + b_n^2) for g = sum a_n sin(nt) + b_n cos(nt)";

/// The effort with several shapes driven (the JSON's `effort` then).
pub(crate) const EFFORT_SHAPES: &str =
    "mean squared shape rate averaged over the k driven shapes, (1/k) sum_i <(ds_i/dt)^2>, \
     in units of that of every shape at eps*sin(t): (1/k) sum over shapes and harmonics n of n^2 (a_n^2 + b_n^2); \
     the reference gait is every shape at eps*sin(t)";

/// The effort of a torque waveform (the JSON's `effort` with `--input torque`).
pub(crate) const EFFORT_TORQUE: &str = "mean squared torque <tau^2> over a period, in units of that of eps*sin(t): \
     sum over harmonics n of (a_n^2 + b_n^2) for tau = eps*g, g = sum a_n sin(nt) + b_n cos(nt) (a motor's copper loss \
     goes with the current squared, so with tau^2)";

/// The effort of torque waveforms on several shapes.
pub(crate) const EFFORT_TORQUES: &str =
    "mean squared torque averaged over the k shapes, (1/k) sum_i <tau_i^2>, in units of that of every shape at \
     eps*sin(t): (1/k) sum over shapes and harmonics n of (a_n^2 + b_n^2); the reference is eps*sin(t) on every shape";

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum GaitFormat {
    /// A summary for people.
    Text,
    /// The contract of issue 11 (effort, gait, mean motion of the best gait and of the sine, gain).
    Json,
}

/// What `gait` maximizes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Objective {
    /// The mean forward motion at eps^2 that fits the vehicle: the mean velocity of a principally
    /// kinematic vehicle, the settled speed of a damped one, else the mean acceleration; per unit
    /// of the effort.
    Forward,
    /// The mean turning rate (counterclockwise, eps^2), per unit of the effort.
    Turning,
    /// The displacement per period, i.e. the mean velocity: the forward measure of a kinematic or
    /// damped vehicle (refused for one that accelerates: its displacement per period grows).
    Displacement,
    /// The mean forward motion per mean squared torque the gait needs, sum over the shapes of
    /// <tau^2> (both at eps^2): the gait with the most motion for a motor's copper loss.
    Efficiency,
}

/// The effort of `--objective efficiency` (the JSON's `effort` then).
pub(crate) const EFFORT_MEAN_SQUARED_TORQUE: &str = "mean squared torque the gait needs, sum over the driven shapes \
     of <tau^2> over a period, at order eps^2 (from the expansion's tau: the torques that move each shape as the gait \
     says)";

/// Flags of `twistcar gait`.
#[derive(Args, Debug)]
pub struct GaitArgs {
    /// The vehicle: a shipped model or a model file (docs/models.md) [default: twistcar].
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// Harmonics of the gaits searched: g = sum over n <= H of a_n sin(nt) + b_n cos(nt). A model
    /// with several shapes is searched over all of them together (each its own g).
    #[arg(long, default_value_t = 3, value_parser = crate::whole_number)]
    harmonics: usize,
    /// What the waveform drives: the shape angle (s = s0 + eps*g) or the torque (tau = eps*g; on
    /// every shape of a model with several, averaged over them; its effort the mean squared torque,
    /// docs/gaits.md).
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// The parameter point NAME=VALUE,... (every parameter, and vx0) [default: the file's
    /// [defaults], from rest: vx0=0].
    #[arg(long, value_name = "NAME=VALUE,...")]
    at: Option<String>,
    #[command(flatten)]
    angle: crate::s0_arg::ExactAngleArgs,
    /// Also derive the eps^4 part of the mean forward motion as an exact quartic form in the gait's
    /// Fourier coefficients (one-shape models, --harmonics 1 to 4): where the eps^2 form is a tie,
    /// it tells the gaits apart. JSON: `form_eps4`.
    #[arg(long)]
    eps4: bool,
    /// Draw the reported gait (with --eps4, the one its eps^4 part picks where eps^2 ties) beside
    /// eps*sin(t) over one period, as SVG.
    #[arg(long, value_name = "PATH")]
    svg: Option<std::path::PathBuf>,
    /// What to maximize: forward (the class's mean forward motion per effort), turning (the
    /// mean turning rate), displacement (the mean velocity; kinematic and damped vehicles), or
    /// efficiency (the mean forward motion per mean squared torque <tau^2> the gait needs).
    #[arg(long, value_enum, default_value_t = Objective::Forward)]
    objective: Objective,
    /// Also search the best gait at this finite amplitude eps (angle input): over one period T
    /// = 2 pi at the same effort, a principally kinematic vehicle's mean velocity x(T)/T, an
    /// undamped one's mean acceleration (vx(T) - vx(0))/T from its base state (damped vehicles
    /// are refused). From the eps^2 optimum, with the order --order series at the gait as the
    /// model (or --search simulation), the full model's simulation as the judge: both
    /// objectives, for the eps^2 optimum and the one found, and the lowest order whose
    /// prediction is within 1 % of the simulation. JSON: `finite_amplitude`.
    #[arg(long, value_name = "EPS")]
    amplitude: Option<f64>,
    /// With --amplitude: the series order the search's model is expanded to (2 to 8).
    #[arg(long, default_value_t = 4, value_parser = crate::whole_number)]
    order: usize,
    /// With --amplitude: what the search climbs, the series at the gait or the simulation.
    #[arg(long, value_enum, default_value_t = crate::gait_finite::Search::Series)]
    search: crate::gait_finite::Search,
    /// With --amplitude: at most this many evaluations of the objective.
    #[arg(long, default_value_t = 200, value_parser = crate::whole_number)]
    evaluations: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = GaitFormat::Text)]
    format: GaitFormat,
}

/// The point: the file's defaults and vx0 = 0 (no speed for a kinematic vehicle), overridden
/// by --at.
pub(crate) fn point(
    model: &twistcar_model::ModelFile,
    at: Option<&str>,
) -> Result<HashMap<String, Rational>, CliError> {
    let mut p: HashMap<String, Rational> = model.defaults.clone().into_iter().collect();
    // A principally kinematic vehicle has no speed of its own to start from.
    let speed = (!twistcar_perturb::is_kinematic(model)).then_some(twistcar_perturb::VX0);
    if let Some(v) = speed {
        p.insert(v.to_string(), rational(0, 1));
    }
    if let Some(text) = at {
        let names: Vec<&str> = model.parameters.iter().map(String::as_str).chain(speed).collect();
        p.extend(crate::point::model_point("at", text, &names, model)?);
    }
    if let Some(missing) = model.parameters.iter().find(|n| !p.contains_key(*n)) {
        return Err(CliError::usage(format!(
            "--at: no value for {missing} ({} has no default for it), e.g. --at {missing}=1/5",
            model.name
        )));
    }
    Ok(p)
}

/// `a*sin(t) + b*cos(2*t)` with 6 significant digits, in the `--gait` syntax.
fn gait_text(basis: &[(u32, Trig)], x: &[f64]) -> String {
    let size = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut out = String::new();
    for ((n, trig), v) in basis.iter().zip(x) {
        if v.abs() <= 1e-12 * size {
            continue;
        }
        let f = if *trig == Trig::Sin { "sin" } else { "cos" };
        let arg = if *n == 1 { "t".to_string() } else { format!("{n}*t") };
        let magnitude = format!("{:.6}", v.abs());
        let sign = if out.is_empty() {
            if *v < 0.0 {
                "-"
            } else {
                ""
            }
        } else if *v < 0.0 {
            " - "
        } else {
            " + "
        };
        out.push_str(&format!("{sign}{magnitude}*{f}({arg})"));
    }
    out
}

/// `twistcar gait`.
pub fn gait(args: &GaitArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(1..=8).contains(&args.harmonics) {
        return Err(CliError::usage(format!(
            "--harmonics {} is out of range: need 1 <= harmonics <= 8",
            args.harmonics
        )));
    }
    if let Some(eps) = args.amplitude {
        if !(eps.is_finite() && eps > 0.0 && eps <= 1.0) {
            return Err(CliError::usage(format!(
                "--amplitude {} is out of range: need 0 < amplitude <= 1 (rad)",
                crate::number_text(eps)
            )));
        }
        if !(2..=8).contains(&args.order) {
            return Err(CliError::usage(format!("--order {} is out of range: need 2 <= order <= 8", args.order)));
        }
        if !(10..=5000).contains(&args.evaluations) {
            return Err(CliError::usage(format!(
                "--evaluations {} is out of range: need 10 <= evaluations <= 5000",
                args.evaluations
            )));
        }
    }
    let model = crate::model_arg::load_model(args.model.as_deref().unwrap_or("twistcar"))?;
    if let Some(path) = &args.svg {
        twistcar_files::refuse_if_input(path).map_err(CliError::write)?;
    }
    let torque = args.input == InputKind::Torque;
    if torque {
        // Every shape carries a torque of the waveform sought.
        model.check_torque_determined(&model.shapes).map_err(|m| CliError::usage(format!("{}: {m}", model.name)))?;
    }
    if torque && model.shapes.len() > 1 && args.eps4 {
        return Err(CliError::usage(format!(
            "--eps4 with --input torque: the quartic form of torques is derived for one-shape models ({} has \
             several shapes)",
            model.name
        )));
    }
    // What finishes in seconds here: torque order 4 costs more per expansion (23 s at H = 3).
    let quartic_harmonics = match (model.shapes.len() > 1, torque) {
        (true, _) => 2,
        (false, true) => 3,
        (false, false) => twistcar_perturb::MAX_QUARTIC_HARMONICS as usize,
    };
    if args.eps4 && args.objective != Objective::Forward {
        return Err(CliError::usage(format!(
            "--eps4 with --objective {}: the quartic form is of the forward motion (--objective forward)",
            objective_name(args.objective)
        )));
    }
    if torque && args.objective == Objective::Efficiency {
        return Err(CliError::usage(
            "--objective efficiency with --input torque: under torque input the effort is already the mean squared \
             torque <tau^2> (--objective forward)",
        ));
    }
    if args.eps4 && args.harmonics > quartic_harmonics {
        return Err(CliError::usage(format!(
            "--eps4: the quartic form is derived for --harmonics 1 to {quartic_harmonics} here (it needs (d+3)!/(4!(d-1)!) \
             expansions for d basis gaits: 35 at d = 4, 165 at d = 6, 330 at d = 8, 2H per shape)"
        )));
    }
    let point = point(&model, args.at.as_deref())?;
    let config = args.angle.angle(&model.shapes)?;
    let several = model.shapes.len() > 1;
    let raw = if torque && several {
        let moving = twistcar_model::reduce_general_moving(&model).map_err(|e| CliError::usage(e.to_string()))?;
        twistcar_perturb::torque_quadratic_form_shapes(
            &moving,
            config,
            &model.shapes,
            args.harmonics as u32,
            Some(&point),
        )
    } else if torque {
        let reduction = twistcar_model::reduce_general(&model).map_err(|e| CliError::usage(e.to_string()))?;
        torque_quadratic_form(&reduction, config, args.harmonics as u32, Some(&point))
    } else if several {
        let moving = twistcar_model::reduce_general_moving(&model).map_err(|e| CliError::usage(e.to_string()))?;
        gait_quadratic_form_shapes(&moving, config, &model.shapes, args.harmonics as u32, Some(&point))
    } else {
        let reduction = twistcar_model::reduce_general(&model).map_err(|e| CliError::usage(e.to_string()))?;
        gait_quadratic_form(&reduction, config, args.harmonics as u32, Some(&point))
    }
    .map_err(|e| CliError::usage(format!("{}: {e}", model.name)))?;
    let k = model.shapes.len() as f64;
    // The gait's own mean motion, wherever its cycle starts (see `phase_averaged`).
    let start_dependent = !raw.is_phase_invariant();
    let form = raw.phase_averaged();
    if args.objective == Objective::Displacement && form.measure == MeanMeasure::Acceleration {
        return Err(CliError::usage(format!(
            "--objective displacement: {} accelerates at eps^2 (nothing damps its forward motion), so its displacement \
             per period grows without bound; --objective forward maximizes the mean acceleration",
            model.name
        )));
    }
    let numbers = |m: &Vec<Vec<twistcar_algebra::RationalFunction>>| -> Vec<Vec<f64>> {
        m.iter()
            .map(|row| row.iter().map(|r| r.as_constant().map_or(f64::NAN, |c| rational_to_f64(&c))).collect())
            .collect()
    };
    let q: Vec<Vec<f64>> = numbers(if args.objective == Objective::Turning { &form.turning } else { &form.forward });
    // The effort's own quadratic form: <(ds/dt)^2> weighs harmonic n by n^2, <tau^2> all alike.
    let weights: Vec<f64> =
        form.basis.iter().map(|(n, _)| if torque { 1.0 / k } else { f64::from(n * n) / k }).collect();
    let torque_form = numbers(&form.torque_effort);
    let best = match args.objective {
        Objective::Efficiency => twistcar_numeric::maximize_ratio(&q, &torque_form).map_err(|e| {
            CliError::usage(format!(
                "--objective efficiency: {}: the mean squared torque is 0 for some gait at eps^2 ({e}), so the motion per \
                 torque is unbounded; --objective forward measures it per unit of the shape rate instead",
                model.name
            ))
        })?,
        _ => twistcar_numeric::maximize_quadratic(&q, &weights).map_err(|e| CliError::failed(e.to_string()))?,
    };
    // The reference: every shape at eps sin t (effort 1).
    let reference = reference_of(&form.basis);
    let quadratic = |m: &[Vec<f64>], x: &[f64]| -> f64 {
        (0..x.len()).map(|i| (0..x.len()).map(|j| x[i] * m[i][j] * x[j]).sum::<f64>()).sum()
    };
    let sine: f64 = match args.objective {
        Objective::Efficiency => quadratic(&q, &reference) / quadratic(&torque_form, &reference),
        _ => quadratic(&q, &reference),
    };
    // Where the maximum is attained on a family that holds the sine, the sine is the answer.
    let sine_is_best = (best.value - sine).abs() <= 1e-9 * best.value.abs().max(f64::MIN_POSITIVE);
    let x = if sine_is_best { reference } else { best.argument.clone() };
    let texts = shape_texts(&model, &form, &x);
    let effort = match (torque, several) {
        _ if args.objective == Objective::Efficiency => EFFORT_MEAN_SQUARED_TORQUE,
        (true, false) => EFFORT_TORQUE,
        (true, true) => EFFORT_TORQUES,
        (false, true) => EFFORT_SHAPES,
        (false, false) => EFFORT,
    };
    // The eps^4 form, and its values for the reference and the reported gait.
    let quartic = if args.eps4 {
        let h = args.harmonics as u32;
        let mut progress = crate::progress::Progress::new();
        let mut tick =
            |k: usize, n: usize| progress.update(&format!("eps^4 form: expansion {}/{n}", k + 1), k as f64 / n as f64);
        let q = if torque {
            let reduction = twistcar_model::reduce_general(&model).map_err(|e| CliError::usage(e.to_string()))?;
            twistcar_perturb::torque_quartic_form(&reduction, config, h, &point, &mut tick)
        } else if several {
            let moving = twistcar_model::reduce_general_moving(&model).map_err(|e| CliError::usage(e.to_string()))?;
            twistcar_perturb::gait_quartic_form_shapes(&moving, config, &model.shapes, h, &point, &mut tick)
        } else {
            let reduction = twistcar_model::reduce_general(&model).map_err(|e| CliError::usage(e.to_string()))?;
            twistcar_perturb::gait_quartic_form(&reduction, config, h, &point, &mut tick)
        };
        progress.finish();
        let q = q.map_err(|e| CliError::usage(format!("{}: {e}", model.name)))?;
        let value = |x: &[f64]| q.value_f64(x);
        let (at_sine, at_best) = (value(&reference_of(&form.basis)), value(&x));
        // Where the eps^2 maximum is a whole family, the eps^4 part picks one of it.
        let tie = (best.multiplicity > 1).then(|| {
            let mut y = twistcar_numeric::maximize_on_family(&best.family, &value);
            let largest = y.iter().copied().fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            if largest < 0.0 {
                y.iter_mut().for_each(|v| *v = -*v);
            }
            let v = value(&y);
            // Where the sine attains it too, the sine is the answer (as for the eps^2 tie).
            if (v - at_sine).abs() <= 1e-9 * v.abs().max(f64::MIN_POSITIVE) {
                y = reference_of(&form.basis);
            }
            (shape_texts(&model, &form, &y), v, y)
        });
        Some((q, at_sine, at_best, tie))
    } else {
        None
    };
    let finite = match args.amplitude {
        None => None,
        Some(eps) => {
            if torque || form.measure == MeanMeasure::Speed || args.eps4 {
                let why = if form.measure == MeanMeasure::Speed {
                    format!("{} is damped (its settled speed is not a one-period measure)", model.name)
                } else if torque {
                    "drop --input torque".to_string()
                } else {
                    "drop --eps4".to_string()
                };
                return Err(CliError::usage(format!(
                    "--amplitude: the finite-amplitude search is derived under angle input for kinematic vehicles \
                     (their mean velocity over a period) and undamped ones (their mean acceleration): {why}"
                )));
            }
            if !matches!(args.objective, Objective::Forward | Objective::Displacement) {
                return Err(CliError::usage(format!(
                    "--amplitude with --objective {}: the finite-amplitude search maximizes the mean forward motion \
                     (--objective forward)",
                    objective_name(args.objective)
                )));
            }
            let vx0 = point.get(twistcar_perturb::VX0).map_or(0.0, rational_to_f64);
            let moving = twistcar_model::reduce_general_moving(&model).map_err(|e| CliError::usage(e.to_string()))?;
            let search = crate::gait_finite::FiniteAmplitude {
                model: &model,
                moving: &moving,
                point: &point,
                s0: config,
                basis: &form.basis,
                shapes: &form.basis_shapes,
                weights: &weights,
                eps,
                order: args.order,
                measure: form.measure,
                vx0,
            };
            let mut progress = crate::progress::Progress::new();
            let budget = args.evaluations;
            let found = search.optimize(&x, args.search, budget, &mut |k| {
                progress.update(&format!("amplitude {eps}: evaluation {k}/{budget}"), k as f64 / budget as f64)
            });
            progress.finish();
            let found = found?;
            let texts = shape_texts(&model, &form, &found.best.x);
            Some((found, texts))
        }
    };
    // The reported gait's own value: the reference's, exactly, where it attains the maximum.
    let best_value = if sine_is_best { sine } else { best.value };
    let gain = (sine > 0.0).then(|| best_value / sine);
    let what = match form.measure {
        MeanMeasure::Acceleration => "acceleration",
        MeanMeasure::Speed => "speed",
        MeanMeasure::Velocity => "velocity",
    };
    let at_json: serde_json::Map<String, serde_json::Value> = {
        let mut keys: Vec<&String> = point.keys().collect();
        keys.sort();
        keys.into_iter().map(|k| (k.clone(), serde_json::Value::String(point[k].to_string()))).collect()
    };
    if let Some(path) = &args.svg {
        let drawn: Vec<f64> = match quartic.as_ref().and_then(|(_, _, _, tie)| tie.as_ref()) {
            Some((_, _, y)) => y.clone(),
            None => x.clone(),
        };
        let label = if quartic.as_ref().is_some_and(|(_, _, _, tie)| tie.is_some()) {
            "best gait (ε⁴ tie-break)"
        } else if torque {
            "best torque waveform (ε²)"
        } else {
            "best gait (ε²)"
        };
        waveform_svg(path, &model, &form, &drawn, label, args.harmonics, torque)?;
    }
    let body = match args.format {
        GaitFormat::Json => {
            let mut doc = serde_json::json!({
                "model": model.name,
                "at": at_json,
                "phi0": config.to_string(),
                "input": if torque { "torque" } else { "angle" },
                "harmonics": args.harmonics,
                "effort": effort,
                "gait": serde_json::Value::Object(texts.iter().map(|(s, t)| (s.clone(), serde_json::json!(t))).collect()),
            });
            let key = match args.objective {
                Objective::Forward | Objective::Displacement => format!("mean_{what}_eps2"),
                Objective::Turning => "mean_turning_rate_eps2".to_string(),
                Objective::Efficiency => format!("mean_{what}_per_mean_squared_torque"),
            };
            doc[&key] = serde_json::json!(best_value);
            doc[format!("sine_{key}")] = serde_json::json!(sine);
            if args.objective != Objective::Forward {
                doc["objective"] = serde_json::json!(objective_name(args.objective));
                // The reported gait's forward and turning means and its mean squared torque.
                doc["best_gait"] = serde_json::json!({
                    format!("mean_{what}_eps2"): quadratic(&numbers(&form.forward), &x),
                    "mean_turning_rate_eps2": quadratic(&numbers(&form.turning), &x),
                    "mean_squared_torque_eps2": quadratic(&torque_form, &x),
                });
            }
            doc["gain"] = serde_json::json!(gain);
            doc["maximizers"] = serde_json::json!(best.multiplicity);
            doc["start_phase_dependent"] = serde_json::json!(start_dependent);
            if let Some((q, at_sine, at_best, tie)) = &quartic {
                doc["form_eps4"] = serde_json::json!({
                    "measure": q.measure.name(),
                    "basis": form.basis_names(),
                    "terms": q.terms.iter().map(|(a, c)| serde_json::json!({"exponents": a, "coeff": c.to_string()})).collect::<Vec<_>>(),
                    "sine": at_sine,
                    "best_gait": at_best,
                });
                if let Some((text, v, _)) = tie {
                    doc["form_eps4"]["tie_break"] = serde_json::json!({
                        "gait": serde_json::Value::Object(text.iter().map(|(s, t)| (s.clone(), serde_json::json!(t))).collect()),
                        "value": v,
                        "gain_over_sine": (*at_sine != 0.0).then(|| v / at_sine),
                    });
                }
            }
            if let Some((found, texts)) = &finite {
                let judged = |j: &crate::gait_finite::Judged| {
                    serde_json::json!({
                        "predicted_by_order": j.predicted.iter().enumerate().map(|(i, p)| (format!("{}", i + 2), serde_json::json!(p))).collect::<serde_json::Map<_, _>>(),
                        "simulated": j.simulated,
                        "agreement_order": j.agreement_order(),
                    })
                };
                doc["finite_amplitude"] = serde_json::json!({
                    "amplitude": args.amplitude,
                    "order": args.order,
                    "search": match args.search { crate::gait_finite::Search::Series => "series", crate::gait_finite::Search::Simulation => "simulation" },
                    "objective": if form.measure == MeanMeasure::Velocity {
                        "mean velocity x(T)/T over one period T = 2 pi, in the frame the vehicle starts in, at effort 1"
                    } else {
                        "mean acceleration (vx(T) - vx(0))/T over the first period T = 2 pi from the base state, at effort 1"
                    },
                    "agreement_tolerance": crate::gait_finite::AGREEMENT,
                    "eps2_optimum": judged(&found.start),
                    "best_gait": serde_json::Value::Object(texts.iter().map(|(s, t)| (s.clone(), serde_json::json!(t))).collect()),
                    "best": judged(&found.best),
                    "gain_over_eps2_optimum_simulated": found.best.simulated / found.start.simulated,
                    "evaluations": found.evaluations,
                    "converged": found.converged,
                });
            }
            doc["form"] = serde_json::json!({
                "measure": raw.measure.name(),
                "basis": raw.basis_names(),
                "forward": raw.forward.iter().map(|r| r.iter().map(|c| c.to_string()).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "turning": raw.turning.iter().map(|r| r.iter().map(|c| c.to_string()).collect::<Vec<_>>()).collect::<Vec<_>>(),
            });
            format!("{}\n", serde_json::to_string_pretty(&doc).map_err(|e| CliError::failed(e.to_string()))?)
        }
        GaitFormat::Text => {
            let driven: Vec<String> = model
                .shapes
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let g = if several { format!("g_{s}") } else { "g".to_string() };
                    if torque {
                        format!("torque on {s} = eps*{g}(t) about {s} = {config}")
                    } else {
                        format!("{s} = {} + eps*{g}(t)", if i == 0 { config.to_string() } else { "0".into() })
                    }
                })
                .collect();
            let mut t = format!(
                "# {}: the best {} of {} harmonics for {}, at {}\n# effort: {effort}\n",
                model.name,
                if torque { "torque waveform" } else { "gait" },
                args.harmonics,
                driven.join(", "),
                at_json.iter().map(|(k, v)| format!("{k}={}", v.as_str().unwrap_or(""))).collect::<Vec<_>>().join(",")
            );
            // Where a whole family ties, the one named is one of many (the note below says which family).
            let label = match (torque, best.multiplicity > 1) {
                (false, false) => "best gait: ",
                (true, false) => "best torque:",
                (false, true) => "one best gait of a tied family:",
                (true, true) => "one best torque of a tied family:",
            };
            for (shape, text) in &texts {
                t.push_str(&format!("{label} {shape} = {text}\n"));
            }
            let measured = match args.objective {
                Objective::Forward | Objective::Displacement => format!("mean forward {what} / eps^2"),
                Objective::Turning => "mean turning rate / eps^2".to_string(),
                Objective::Efficiency => format!("mean forward {what} / mean squared torque"),
            };
            t.push_str(&format!(
                "{measured}{}: best {:.6e}, sine {:.6e}",
                if start_dependent { " (averaged over start phases)" } else { "" },
                best_value,
                sine
            ));
            match gain {
                Some(g) => t.push_str(&format!(", gain {g:.6}\n")),
                None if args.objective == Objective::Turning => {
                    t.push_str(" (the sine does not turn it: no gain to state)\n")
                }
                None => t.push_str(" (the sine does not propel forward: no gain to state)\n"),
            }
            if start_dependent {
                t.push_str(
                    "note: the raw eps^2 mean depends on where in its cycle the gait starts (a neutral momentum keeps \
                     the start's kick); the best gait maximizes the mean over start phases\n",
                );
            }
            if let Some((_, at_sine, at_best, tie)) = &quartic {
                t.push_str(&format!(
                    "eps^4 part (exact quartic form in --format json): mean forward {what} / eps^4 of the sine {at_sine:.6e}, \
                     of the best gait above {at_best:.6e}\n"
                ));
                if let Some((text, v, _)) = tie {
                    t.push_str(&format!(
                        "eps^4 tie-break: among the gaits of that maximal eps^2 motion, {} has the largest eps^4 \
                         part, {v:.6e}{}\n",
                        text.iter().map(|(s, t)| format!("{s} = {t}")).collect::<Vec<_>>().join(", "),
                        if *at_sine != 0.0 { format!(" ({:.4}x the sine's)", v / at_sine) } else { String::new() }
                    ));
                }
            }
            if let Some((found, texts)) = &finite {
                let eps = args.amplitude.unwrap_or(0.0);
                let line = |name: &str, j: &crate::gait_finite::Judged| {
                    format!(
                        "{name}: mean {what} predicted {} (orders 2..{}), simulated {:.6e}; {}\n",
                        j.predicted.iter().map(|p| format!("{p:.6e}")).collect::<Vec<_>>().join(", "),
                        args.order,
                        j.simulated,
                        match j.agreement_order() {
                            Some(n) => format!("the series agree within 1 % from order {n}"),
                            None => format!("no order up to {} agrees within 1 %", args.order),
                        }
                    )
                };
                t.push_str(&format!(
                    "at amplitude eps = {eps} (effort 1; the search climbed the {}, {} evaluations{}):\n",
                    match args.search {
                        crate::gait_finite::Search::Series => format!("order-{} series", args.order),
                        crate::gait_finite::Search::Simulation => "simulation".to_string(),
                    },
                    found.evaluations,
                    if found.converged { "" } else { ", budget reached" }
                ));
                t.push_str(&line("  the eps^2 optimum", &found.start));
                for (shape, text) in texts {
                    t.push_str(&format!("  best gait at this amplitude: {shape} = {text}\n"));
                }
                t.push_str(&line("  it", &found.best));
                t.push_str(&format!(
                    "  simulated gain over the eps^2 optimum: {:.6}\n",
                    found.best.simulated / found.start.simulated
                ));
            }
            if best.multiplicity > 1 {
                t.push_str(&format!(
                    "note: the maximum is attained on a {}-dimensional family of {}{}\n",
                    best.multiplicity,
                    if torque { "waveforms" } else { "gaits" },
                    if sine_is_best { ", the sine among them" } else { "" }
                ));
            }
            t
        }
    };
    out.write_all(body.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

/// The objective as `--objective` names it.
fn objective_name(o: Objective) -> &'static str {
    match o {
        Objective::Forward => "forward",
        Objective::Turning => "turning",
        Objective::Displacement => "displacement",
        Objective::Efficiency => "efficiency",
    }
}

/// Each driven shape's part of the gait `x` over the form's basis, in the `--gait` syntax.
fn shape_texts(
    model: &twistcar_model::ModelFile,
    form: &twistcar_perturb::GaitQuadraticForm,
    x: &[f64],
) -> Vec<(String, String)> {
    model
        .shapes
        .iter()
        .filter_map(|shape| {
            let idx: Vec<usize> = (0..form.basis.len()).filter(|&i| form.basis_shapes[i] == *shape).collect();
            if idx.is_empty() {
                return None;
            }
            let basis: Vec<(u32, Trig)> = idx.iter().map(|&i| form.basis[i]).collect();
            let xs: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
            let t = gait_text(&basis, &xs);
            Some((shape.clone(), if t.is_empty() { "0".to_string() } else { t }))
        })
        .collect()
}

/// Every shape at sin t: 1 on each (1, sin) basis gait, 0 elsewhere.
fn reference_of(basis: &[(u32, Trig)]) -> Vec<f64> {
    basis.iter().map(|b| if *b == (1, Trig::Sin) { 1.0 } else { 0.0 }).collect()
}

/// The gait (or torque waveform) `x` over the form's basis, each entry driving its shape, and ε sin t
/// over one period, one curve per driven shape, as SVG.
fn waveform_svg(
    path: &std::path::Path,
    model: &twistcar_model::ModelFile,
    form: &twistcar_perturb::GaitQuadraticForm,
    x: &[f64],
    label: &str,
    harmonics: usize,
    torque: bool,
) -> Result<(), CliError> {
    use twistcar_figures::{LinePlot, LineStyle, Series};
    let (basis, shapes) = (&form.basis, &form.basis_shapes);
    let ts: Vec<f64> = (0..=400).map(|k| k as f64 * std::f64::consts::TAU / 400.0).collect();
    let value = |shape: &str, t: f64| -> f64 {
        basis
            .iter()
            .zip(x)
            .zip(shapes)
            .filter(|(_, s)| s.as_str() == shape)
            .map(|((&(n, trig), c), _)| {
                let a = f64::from(n) * t;
                c * if trig == Trig::Sin { a.sin() } else { a.cos() }
            })
            .sum()
    };
    let mut series = Vec::new();
    for shape in &model.shapes {
        if !shapes.contains(shape) {
            continue;
        }
        let name = if model.shapes.len() > 1 {
            format!("{label}: {}", twistcar_figures::symbol(shape))
        } else {
            label.to_string()
        };
        series.push(Series::solid(name, ts.iter().map(|&t| (t, value(shape, t))).collect()).with_width(3));
    }
    series.push(
        Series::solid(
            if torque { "τ = ε sin t (the reference, same effort)" } else { "ε sin t (the reference, same effort)" },
            ts.iter().map(|&t| (t, t.sin())).collect(),
        )
        .with_style(LineStyle::Dashed),
    );
    let plot = LinePlot {
        title: if torque {
            format!("{}: the best torque waveform of {harmonics} harmonics at equal effort ⟨τ²⟩", model.name)
        } else {
            format!("{}: the best gait of {harmonics} harmonics at equal effort ⟨ṡ²⟩", model.name)
        },
        x_label: "t  [1/ω]".into(),
        y_label: if torque {
            "τ/ε  [torque per unit ε]".into()
        } else {
            "(s − s₀)/ε  [rad per unit ε]".into()
        },
        series,
        ..Default::default()
    };
    plot.write_svg(path, 800, 420).map_err(CliError::figure)
}
