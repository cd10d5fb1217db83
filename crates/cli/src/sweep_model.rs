//! `twistcar sweep --model M`: a model's motion over a grid of its own parameters and initial
//! speed (named axes), amplitudes and times; at each point the engine's exact expansion there,
//! evaluated in floating point at every (eps, t).

use crate::expand_cmd::{check_order, InputKind, ModeArg, Phi0};
use crate::CliError;
use std::collections::HashMap;
use twistcar_algebra::{Rational, RationalFunction};
use twistcar_perturb::{at_point, Input, Problem, Route, Solution, TorqueMode};
use twistcar_sweep::{Axis, Grid, PointEvaluator, PointSource, RunSource, SourceError};

/// The flags of a model sweep.
pub(crate) struct ModelSweepFlags<'a> {
    pub model: &'a str,
    pub axes: &'a [String],
    pub input: InputKind,
    pub mode: Option<ModeArg>,
    pub phi0: Phi0,
    /// `--s0 SHAPE=ANGLE`, where given instead of `--phi0`.
    pub s0: Option<&'a crate::s0_arg::NamedAngle>,
    pub order: usize,
    pub eps: &'a str,
    pub t: &'a str,
    /// Simulate instead, with these tolerances (rtol, atol).
    pub simulate: Option<(f64, f64)>,
}

/// What evaluates a point of the grid: its series, or its simulations.
pub(crate) enum ModelSource {
    /// The exact expansion at each point through eps^order, evaluated at every (eps, t).
    Series(Box<PointSource<'static>>, usize),
    /// The generic simulation of the model file at each point and eps, sampled at every t.
    Simulation(Box<RunSource<'static>>),
}

impl ModelSource {
    /// As the sweep crate runs it.
    pub(crate) fn source(&self) -> twistcar_sweep::Source<'_> {
        match self {
            Self::Series(f, order) => twistcar_sweep::Source::Truncated { at: &**f, order: *order },
            Self::Simulation(f) => twistcar_sweep::Source::Simulation(&**f),
        }
    }
}

/// The grid, what evaluates it, the columns and the JSON's description of a model sweep.
pub(crate) fn prepare(flags: &ModelSweepFlags<'_>) -> Result<(Grid, ModelSource, Vec<String>, String), CliError> {
    let model = crate::model_arg::load_model(flags.model)?;
    let input = if flags.input == InputKind::Torque { Input::Torque } else { Input::Angle };
    if input == Input::Angle && flags.mode.is_some() && model.to_body_frame().is_ok() {
        return Err(CliError::usage("--mode applies to --input torque, and to models with damping"));
    }
    let mut problem = Problem::new(model, input, flags.order);
    let angle = crate::s0_arg::exact_operating_angle(flags.phi0, flags.s0, &problem.model.shapes)?;
    problem.operating_angle = angle.into();
    // The rows are the motion from the point's base state (as a simulation's would be): the
    // full series unless --mode steady asks for the transient-free one.
    problem.mode = flags.mode.map_or(TorqueMode::Full, ModeArg::torque_mode);
    let speed = problem.speed_name().to_string();
    // The parameters and the speed (none for a kinematic vehicle: its gait sets its velocity).
    let names: Vec<String> = problem.point_names();
    // Each name's axis: as given, else the model's default (the speed 1).
    let mut given: HashMap<String, Axis> = HashMap::new();
    for entry in flags.axes {
        let (name, values) = entry.split_once('=').ok_or_else(|| {
            CliError::usage(format!("--axis '{entry}': give NAME=VALUES, e.g. {}=0.1:0.5:5", names[0]))
        })?;
        let name = name.trim();
        if !names.iter().any(|n| n == name) {
            return Err(CliError::usage(format!("--axis {name}: not one of {}", names.join(", "))));
        }
        let axis = Axis::parse(values).map_err(|e| CliError::usage(format!("--axis {name}: {e}")))?;
        if given.insert(name.to_string(), axis).is_some() {
            return Err(CliError::usage(format!("--axis {name} is given twice")));
        }
    }
    let mut axes = Vec::new();
    for n in &names {
        let axis = match (given.remove(n), problem.model.defaults.get(n)) {
            (Some(a), _) => a,
            (None, Some(q)) => Axis::list(vec![twistcar_algebra::rational_to_f64(q)]),
            (None, None) if *n == speed => Axis::list(vec![1.0]),
            (None, None) => {
                return Err(CliError::usage(format!(
                    "{} has no default for {n}: give --axis {n}=VALUES",
                    problem.model.name
                )))
            }
        };
        axes.push((n.clone(), axis));
    }
    let grid = Grid {
        axes,
        eps: Axis::parse(flags.eps).map_err(|e| CliError::usage(format!("--eps: {e}")))?,
        t: Axis::parse(flags.t).map_err(|e| CliError::usage(format!("--t: {e}")))?,
    };
    grid.check().map_err(|e| CliError::usage(e.to_string()))?;
    // Every axis inside its parameter's domain: a domain is an interval, so its extremes decide.
    for (name, axis) in &grid.axes {
        let (lo, hi) = axis.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
        for x in [lo, hi] {
            let point = exact_point(std::slice::from_ref(name), &[x]).map_err(CliError::usage)?;
            twistcar_model::check_point(&problem.model.domains, &point)
                .map_err(|e| CliError::usage(format!("--axis {name}: {e}")))?;
        }
    }
    // The order's limits, and the columns, from the first point (every point takes the same route).
    let first = exact_point(&names, &grid.point(0)).map_err(CliError::usage)?;
    problem.point = Some(first);
    let plan = problem.plan().map_err(crate::problem_arg::problem_error)?;
    check_order(plan.kind(), problem.order)?;
    let shape = match plan.route() {
        Route::Paper => "phi".to_string(),
        Route::General => problem.model.shapes[0].clone(),
    };
    let quantities = vec!["vx".to_string(), "vy".into(), "theta".into(), shape.clone()];
    let columns = grid.columns(&quantities);
    let what = format!(
        "{} input about {} = {}",
        if input == Input::Torque { "torque" } else { "angle" },
        problem.model.shapes[0],
        angle
    );
    if let Some((rtol, atol)) = flags.simulate {
        let description = format!(
            "simulation: {} ({what}), started where its series through eps^{} start, the entries as written evaluated \
             in floating point, rtol = {rtol:e}, atol = {atol:e}",
            problem.model.name, problem.order
        );
        let options = twistcar_numeric::IntegratorOptions { rtol, atol, ..Default::default() };
        let run = move |values: &[f64], eps: f64, times: &[f64]| -> Result<Vec<Vec<f64>>, SourceError> {
            let point = exact_point(&names, values)?;
            twistcar_model::check_point(&problem.model.domains, &point)?;
            let point =
                twistcar_verify::ModelPoint { values: names.iter().map(|n| (n.clone(), point[n].clone())).collect() };
            let samples = twistcar_verify::simulate_model(&problem, &point, eps, times, options.clone())?;
            Ok(samples.into_iter().map(Vec::from).collect())
        };
        return Ok((grid, ModelSource::Simulation(Box::new(run)), columns, description));
    }
    let description = format!(
        "series: {} expanded exactly at each point through eps^{} ({what}), evaluated in floating point",
        problem.model.name, problem.order,
    );
    let order = problem.order;
    let source = ModelSource::Series(
        Box::new(move |values: &[f64]| {
            let mut at = problem.clone();
            let point = exact_point(&names, values)?;
            twistcar_model::check_point(&at.model.domains, &point)?;
            at.point = Some(point);
            let e = at.plan().and_then(|p| p.expand(&mut |_, _| {}))?;
            // Complex rates: the series in real forms.
            if let Some(forms) = e.real_forms()? {
                let real = |name: &str| -> Result<_, String> {
                    forms.quantity(name).cloned().ok_or(format!("no series {name}"))
                };
                let series = [real("vx")?, real("vy")?, real("theta")?, real(&shape)?];
                let (rates, omega) = (forms.rates.collapsed_rates(), forms.rates.omega());
                return Ok(Box::new(move |eps: f64, t: f64| {
                    series.iter().map(|s| s.eval_f64(order, eps, t, &rates, omega)).collect()
                }) as PointEvaluator);
            }
            let e = e.in_floating_point()?;
            let used = e.point.clone().unwrap_or_default();
            let exact = |name: &str| -> Result<_, String> {
                let (_, s) = e.quantities().into_iter().find(|(n, _)| n == name).ok_or(format!("no series {name}"))?;
                at_point(s, &used).map_err(|err| err.to_string())
            };
            let series = [exact("vx")?, exact("vy")?, exact("theta")?, exact(&shape)?];
            let mu = rates_at(&e, &used)?;
            Ok(Box::new(move |eps: f64, t: f64| {
                series
                    .iter()
                    .map(|s| {
                        let mut power = 1.0;
                        let mut sum = 0.0;
                        for c in s.coefficients() {
                            sum += power * c.eval_f64_with_rates(t, &mu);
                            power *= eps;
                        }
                        sum
                    })
                    .collect()
            }) as PointEvaluator)
        }),
        order,
    );
    Ok((grid, source, columns, description))
}

/// The exact values of a grid point: each number read back from its shortest decimal text (0.1
/// is 1/10, not the double nearest it), so that the expansion's constants stay small.
fn exact_point(names: &[String], values: &[f64]) -> Result<HashMap<String, Rational>, String> {
    names
        .iter()
        .zip(values)
        .map(|(n, &x)| decimal_rational(x).map(|q| (n.clone(), q)).ok_or(format!("{n} = {x} is not a finite number")))
        .collect()
}

/// `x` as the rational its shortest decimal text denotes.
fn decimal_rational(x: f64) -> Option<Rational> {
    if !x.is_finite() {
        return None;
    }
    // Display prints the shortest text that reads back to x, without an exponent.
    format!("{x}").parse::<twistcar_algebra::RationalFunction>().ok()?.as_constant()
}

/// The basis rates of the series' exponential factors at the point (0 where they have none).
fn rates_at(e: &twistcar_perturb::Expansion, point: &HashMap<String, Rational>) -> Result<Vec<f64>, String> {
    let rates: &[RationalFunction] = match (&e.solution, e.basis_rates()) {
        (Solution::Torque(t), _) if t.mode == TorqueMode::Full => &t.linearization.eigenvalues,
        (_, Some(mu)) => mu,
        _ => &[],
    };
    rates
        .iter()
        .map(|m| Ok(twistcar_algebra::rational_to_f64(&m.eval_rational(point).map_err(|err| err.to_string())?)))
        .collect()
}
