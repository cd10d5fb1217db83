//! `twistcar analyze --model M`: a model's mean motion by order — the mean forward acceleration
//! (the secular t-coefficient of v_x at each even order) and the steady mean forward speed (the
//! constant term of the steady v_x, which is what a vehicle with damping settles to).

use crate::expand_cmd::{Phi0, TableFormat};
use crate::model_arg::load_model;
use crate::CliError;
use std::collections::HashMap;
use twistcar_algebra::{rational_function_latex, PoissonKey, Rational, RationalFunction, Trig};
use twistcar_perturb::{mean_rate, Input, Problem, Route, Series};

/// The constant term of an order's coefficient (its mean over a period, for a series without
/// secular or decaying terms).
fn constant_term(vx: &Series, k: usize) -> RationalFunction {
    vx.coeff(k).coefficient(&PoissonKey::new(0, 0, Trig::Cos))
}

fn value_at(r: &RationalFunction, at: &Option<HashMap<String, Rational>>) -> Result<RationalFunction, CliError> {
    match at {
        None => Ok(r.clone()),
        Some(p) => r.partial_eval(p).map_err(|e| CliError::usage(format!("--at: {e}"))),
    }
}

/// The report of `analyze --model`.
pub(crate) fn analyze_model(
    model_arg: &str,
    order: usize,
    at_text: Option<&str>,
    format: TableFormat,
) -> Result<String, CliError> {
    let mut problem = Problem::new(load_model(model_arg)?, Input::Angle, order.max(2));
    let paper = problem.route() == Route::Paper;
    if let Some(text) = at_text {
        let names = problem.accepted_names();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        problem.point = Some(crate::point::model_point("at", text, &names, &problem.model)?);
    }
    let order = problem.order;
    let model = &problem.model;
    let mut text = format!(
        "# {}: mean motion under {} = {{0, pi}} + eps*sin(t), by order (from {})\n",
        model.name,
        model.shapes[0],
        if paper { "the paper's reduction, speed v0" } else { "the general reduction, initial speed vx0" }
    );
    let mut latex = String::from("\\begin{align*}\n");
    let mut configs = Vec::new();
    for phi0 in [Phi0::ZERO, Phi0::PI] {
        let mut about = problem.clone();
        about.operating_angle = phi0.into();
        let e = crate::problem_arg::expand_problem(&about)?;
        let vx = e.vx();
        let at = &e.point;
        let name = if phi0 == Phi0::ZERO { "0" } else { "pi" };
        text.push_str(&format!("== {} = {name}\n", model.shapes[0]));
        let mut accel = Vec::new();
        let mut speed_terms = Vec::new();
        for k in (2..=order).step_by(2) {
            let a = value_at(&mean_rate(vx, k), at)?;
            let c = value_at(&constant_term(vx, k), at)?;
            text.push_str(&format!("mean forward acceleration, eps^{k} coefficient: {a}\n"));
            text.push_str(&format!(
                "constant term of v_x, eps^{k} coefficient (the steady mean speed where the acceleration is 0): {c}\n"
            ));
            latex.push_str(&format!("a^{{({name})}}_{{{k}}} &= {} \\\\\n", rational_function_latex(&a)));
            latex.push_str(&format!("\\bar v^{{({name})}}_{{{k}}} &= {} \\\\\n", rational_function_latex(&c)));
            accel.push(serde_json::json!({"eps": k, "coeff": a.to_string()}));
            speed_terms.push(serde_json::json!({"eps": k, "coeff": c.to_string()}));
        }
        configs.push(serde_json::json!({
            "phi0": name,
            "mean_forward_acceleration": accel,
            "mean_forward_speed_constant_term": speed_terms,
        }));
    }
    latex.push_str("\\end{align*}\n");
    Ok(match format {
        TableFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&serde_json::json!({
                "model": model.name,
                "input": "angle",
                "order": order,
                "at": problem.point.as_ref().map(|p| p.iter().map(|(k, v)| (k.clone(), v.to_string())).collect::<std::collections::BTreeMap<_, _>>()),
                "configurations": configs,
            }))
            .unwrap_or_default()
        ),
        TableFormat::Latex => latex,
        TableFormat::Text | TableFormat::Markdown => text,
    })
}
