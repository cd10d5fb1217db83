//! `twistcar average --model M`: the averaged slow dynamics of a model's forward momentum under
//! the torque τ = ε sin t on its first shape, d vbar/dt = ε² a(vbar) (+ ε⁴ a4(vbar)), for models
//! whose constraints leave one momentum variable; a(vbar) is the mean forward acceleration (the
//! secular t term of v_x) of the steady series from vx0 = vbar, in the model's own names.

use crate::expand_cmd::TableFormat;
use crate::CliError;
use std::collections::HashMap;
use twistcar_algebra::{rational_function_latex, Polynomial, RationalFunction};
use twistcar_model::ModelFile;
use twistcar_perturb::{mean_rate, Input, Problem, Solution, TorqueMode, VX0};

/// The mean speed's name in the output.
const VBAR: &str = "vbar";

/// The report of `average --model`.
pub(crate) fn average_model(model: ModelFile, at: Option<&str>, format: TableFormat) -> Result<String, CliError> {
    let mut problem = Problem::new(model, Input::Torque, 2);
    problem.mode = TorqueMode::Steady;
    let params: Vec<&str> = problem.model.parameters.iter().map(String::as_str).collect();
    if let Some(text) = at {
        problem.point = Some(crate::point::model_point("at", text, &params, &problem.model)?);
    }
    // The speed stays symbolic: a(vbar) is a function of it.
    let whole = problem.point.as_ref().is_some_and(|p| params.iter().all(|n| p.contains_key(*n)));
    let mut orders = vec![2];
    if whole {
        orders.push(4);
    }
    let mut rates: Vec<RationalFunction> = Vec::new();
    let mut momenta = Vec::new();
    for order in orders {
        problem.order = order;
        let e = crate::problem_arg::expand_problem(&problem)?;
        if let Solution::General(g) = &e.solution {
            if g.momenta.len() != 1 {
                return Err(CliError::usage(format!(
                    "--model {}: its constraints leave {} momentum variables ({}): the averaged dynamics of one \
                     forward speed needs one",
                    problem.model.name,
                    g.momenta.len(),
                    g.momenta.join(", ")
                )));
            }
            momenta = g.momenta.clone();
        }
        let vx = e.vx();
        let point = e.point.clone().unwrap_or_default();
        let k = rates.len() * 2 + 2;
        let a = mean_rate(vx, k).partial_eval(&point).map_err(|err| CliError::usage(format!("--at: {err}")))?;
        rates.push(renamed(&a));
    }
    let name = &problem.model.name;
    let shape = &problem.model.shapes[0];
    Ok(match format {
        TableFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&serde_json::json!({
                "model": name,
                "input": "torque",
                "shape": shape,
                "momenta": momenta,
                "variable": VBAR,
                "at": problem.point.as_ref().map(|p| p.iter().map(|(k, v)| (k.clone(), v.to_string())).collect::<std::collections::BTreeMap<_, _>>()),
                "a_v": rates[0].to_string(),
                "a_v4": rates.get(1).map(|r| r.to_string()),
            }))
            .unwrap_or_default()
        ),
        TableFormat::Latex | TableFormat::Markdown => {
            let mut l = String::from("\\begin{align*}\n");
            l.push_str(&format!("a(\\bar v) &= {} \\\\\n", rational_function_latex(&rates[0])));
            if let Some(a4) = rates.get(1) {
                l.push_str(&format!("a_4(\\bar v) &= {} \\\\\n", rational_function_latex(a4)));
            }
            l.push_str("\\end{align*}\n");
            if format == TableFormat::Markdown {
                format!("$$\n{l}$$\n")
            } else {
                l
            }
        }
        TableFormat::Text => {
            let mut t = format!(
                "# {name}, torque tau = eps*sin(t) on {shape} about 0: averaged forward speed {VBAR} (the mean of vx, \
                 its one momentum variable {}), from the steady series started at vx0 = {VBAR}\n",
                momenta.join(", ")
            );
            t.push_str(&format!("d {VBAR}/dt = eps^2 a({VBAR}), a = {}\n", rates[0]));
            match rates.get(1) {
                Some(a4) => t.push_str(&format!("     next correction: + eps^4 a4({VBAR}), a4 = {a4}\n")),
                None => t.push_str("     (give --at with every parameter for the eps^4 correction)\n"),
            }
            t
        }
    })
}

/// `r` with the speed vx0 written vbar.
fn renamed(r: &RationalFunction) -> RationalFunction {
    let map: HashMap<String, String> = [(VX0.to_string(), VBAR.to_string())].into_iter().collect();
    let (n, d): (Polynomial, Polynomial) = (r.numer().rename(&map), r.denom().rename(&map));
    RationalFunction::new(n, d).unwrap_or_else(|_| r.clone())
}
