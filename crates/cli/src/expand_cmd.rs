//! `twistcar reduce` and `twistcar expand`.

use crate::progress::Progress;
use crate::simplify_cmd::parse_point;
use crate::CliError;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::{rational_function_latex, EpsSeries, PoissonSeries, Rational, RationalFunction, Ring};
use twistcar_model::{reduce, table_json, table_latex, table_markdown, table_text, BodyFrameModel, ReducedEquations};
use twistcar_perturb::{
    at_point, expand_angle, series_latex, series_terms, series_text, AngleExpansion, Configuration,
};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum TableFormat {
    Text,
    Latex,
    Markdown,
    Json,
}

/// Flags of `twistcar reduce`.
#[derive(Args, Debug)]
pub struct ReduceArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum InputKind {
    /// φ(t) = φ0 + ε sin t.
    Angle,
    /// τ(t) = ε sin t (not yet available).
    Torque,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Phi0 {
    /// Twistcar configuration, φ0 = 0 (σ = 1).
    #[value(name = "0")]
    Zero,
    /// Roller-racer configuration, φ0 = π (σ = −1).
    #[value(name = "pi")]
    Pi,
}

/// Flags of `twistcar expand`.
#[derive(Args, Debug)]
pub struct ExpandArgs {
    /// Which input is expanded.
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// Nominal steering angle.
    #[arg(long, value_enum, default_value_t = Phi0::Zero)]
    phi0: Phi0,
    /// Keep every term through ε^ORDER (1..=40).
    #[arg(long, default_value_t = 4)]
    order: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
    /// Evaluate the coefficients exactly at a parameter point, e.g. alpha=1/5,beta=1/2,v0=3.
    #[arg(long, value_name = "alpha=P/Q,beta=P/Q,v0=P/Q")]
    at: Option<String>,
}

fn write(out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}

pub(crate) fn reduced_twistcar() -> Result<ReducedEquations, CliError> {
    reduce(&BodyFrameModel::twistcar()).map_err(|e| CliError::failed(e.to_string()))
}

/// `twistcar reduce`.
pub fn reduce_cmd(args: &ReduceArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let r = reduced_twistcar()?;
    let text = match args.format {
        TableFormat::Text => table_text(&r),
        TableFormat::Latex => table_latex(&r),
        TableFormat::Markdown => table_markdown(&r),
        TableFormat::Json => format!("{}\n", serde_json::to_string_pretty(&table_json(&r)).expect("json")),
    };
    write(out, &text)
}

fn configuration(p: Phi0) -> Configuration {
    match p {
        Phi0::Zero => Configuration::Twistcar,
        Phi0::Pi => Configuration::RollerRacer,
    }
}

/// Computes the angle expansion with progress on a terminal.
pub(crate) fn angle_expansion(phi0: Phi0, order: usize) -> Result<AngleExpansion, CliError> {
    if !(1..=40).contains(&order) {
        return Err(CliError::usage(format!("--order {order} is out of range: need 1 <= order <= 40")));
    }
    let r = reduced_twistcar()?;
    let mut progress = Progress::new();
    let e = expand_angle(&r, configuration(phi0), order, &mut |k, n| {
        progress.update(&format!("order {k}/{n}"), k as f64 / n as f64)
    })
    .map_err(|e| CliError::failed(e.to_string()));
    progress.finish();
    e
}

/// Either symbolic coefficients or their exact values at a point.
enum Evaluated {
    Symbolic(Vec<(&'static str, EpsSeries<PoissonSeries<RationalFunction>>)>),
    AtPoint(Vec<(&'static str, EpsSeries<PoissonSeries<Rational>>)>),
}

fn evaluate(e: &AngleExpansion, at: &Option<HashMap<String, Rational>>) -> Result<Evaluated, CliError> {
    match at {
        None => Ok(Evaluated::Symbolic(e.quantities().into_iter().map(|(n, s)| (n, s.clone())).collect())),
        Some(point) => {
            let mut out = Vec::new();
            for (n, s) in e.quantities() {
                let v = at_point(s, point).map_err(|err| match err {
                    twistcar_algebra::AlgebraError::MissingValue { variable } => CliError::usage(format!(
                        "--at: no value for {variable} (give alpha, beta and v0, e.g. alpha=1/5,beta=1/2,v0=1)"
                    )),
                    other => CliError::usage(format!("--at: {other}")),
                })?;
                out.push((n, v));
            }
            Ok(Evaluated::AtPoint(out))
        }
    }
}

/// `twistcar expand`.
pub fn expand_cmd(args: &ExpandArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if args.input == InputKind::Torque {
        return Err(CliError::failed(
            "--input torque is not implemented yet (the torque expansion is a separate issue)",
        ));
    }
    let at = args.at.as_deref().map(|a| parse_point("at", a)).transpose()?;
    let e = angle_expansion(args.phi0, args.order)?;
    let values = evaluate(&e, &at)?;
    let rat_latex = |q: &Rational| rational_function_latex(&RationalFunction::constant(q.clone()));
    let text = match args.format {
        TableFormat::Json => {
            let mut series = serde_json::Map::new();
            match &values {
                Evaluated::Symbolic(list) => {
                    for (n, s) in list {
                        series.insert(n.to_string(), terms_json(s, |c| c.to_string()));
                    }
                }
                Evaluated::AtPoint(list) => {
                    for (n, s) in list {
                        series.insert(n.to_string(), terms_json(s, |c| c.to_string()));
                    }
                }
            }
            let at_json = at.as_ref().map(|p| {
                let mut keys: Vec<&String> = p.keys().collect();
                keys.sort();
                serde_json::Value::Object(
                    keys.into_iter().map(|k| (k.clone(), serde_json::Value::String(p[k].to_string()))).collect(),
                )
            });
            let doc = serde_json::json!({
                "input": "angle",
                "phi0": e.configuration.phi0_name(),
                "order": e.order,
                "at": at_json,
                "series": series,
            });
            format!("{}\n", serde_json::to_string_pretty(&doc).expect("json"))
        }
        TableFormat::Text => {
            let mut t = format!(
                "# twistcar, steering angle phi = {} + eps*sin(t), through eps^{}; x[k] is the coefficient of eps^k\n",
                e.configuration.phi0_name(),
                e.order
            );
            match &values {
                Evaluated::Symbolic(list) => list.iter().for_each(|(n, s)| t.push_str(&series_text(n, s))),
                Evaluated::AtPoint(list) => list.iter().for_each(|(n, s)| t.push_str(&series_text(n, s))),
            }
            t
        }
        TableFormat::Latex | TableFormat::Markdown => {
            let mut t = String::from("\\begin{align*}\n");
            match &values {
                Evaluated::Symbolic(list) => {
                    list.iter().for_each(|(n, s)| t.push_str(&series_latex(n, s, &|c| rational_function_latex(c))))
                }
                Evaluated::AtPoint(list) => list.iter().for_each(|(n, s)| t.push_str(&series_latex(n, s, &rat_latex))),
            }
            t.push_str("\\end{align*}\n");
            if args.format == TableFormat::Markdown {
                t = format!("$$\n{t}$$\n");
            }
            t
        }
    };
    write(out, &text)
}

fn terms_json<C: Ring>(s: &EpsSeries<PoissonSeries<C>>, coeff: impl Fn(&C) -> String) -> serde_json::Value {
    serde_json::Value::Array(
        series_terms(s)
            .into_iter()
            .map(|t| serde_json::json!({"eps": t.eps, "t": t.t, "harmonic": t.harmonic, "trig": t.trig, "coeff": coeff(&t.coeff)}))
            .collect(),
    )
}
