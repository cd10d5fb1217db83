//! The general reduction ([`GeneralReduction`]) as text, LaTeX, Markdown and JSON.

use crate::general::{momentum_name, GeneralReduction};
use crate::shape::ShapeFunction;
use twistcar_algebra::rational_function_latex;

/// (name, function) rows: the body velocities, then each momentum's rate, then the pivots.
fn rows(r: &GeneralReduction) -> Vec<(String, &ShapeFunction)> {
    let mut out: Vec<(String, &ShapeFunction)> =
        ["vx", "vy", "thetadot"].iter().zip(&r.body).map(|(n, f)| (n.to_string(), f)).collect();
    for (v, f) in r.free.iter().zip(&r.rates) {
        out.push((format!("{}dot", momentum_name(v)), f));
    }
    out.push(("pivots".into(), &r.pivots));
    out
}

/// LaTeX of a row name: v_x, v_y, θ̇, ṗ_{v_x}, …
fn tex(name: &str) -> String {
    match (name, name.strip_prefix("p_").and_then(|p| p.strip_suffix("dot"))) {
        (_, Some(v)) => format!("\\dot{{p}}_{{{}}}", twistcar_algebra::latex_variable(v)),
        ("vx", _) => "v_x".into(),
        ("vy", _) => "v_y".into(),
        ("thetadot", _) => "\\dot{\\theta}".into(),
        ("pivots", _) => "\\text{pivots}".into(),
        (other, _) => twistcar_algebra::latex_variable(other),
    }
}

fn header(r: &GeneralReduction) -> String {
    let others = if r.others.is_empty() {
        "the other shapes at 0".to_string()
    } else {
        let moving: Vec<String> = r
            .others
            .iter()
            .map(|(s, [c, si, rate, acceleration])| {
                format!("{s} as {c} = cos({s}), {si} = sin({s}), {rate}, {acceleration}")
            })
            .collect();
        format!("moving too: {}", moving.join("; "))
    };
    format!(
        "Reduced equations of {} (general reduction), driven shape {} as phi: cos_phi = cos({s}), sin_phi = sin({s}), \
         phidot, phiddot its rate and acceleration; {others}; momentum variables {}",
        r.model_name,
        r.shape,
        r.free.iter().map(|v| momentum_name(v)).collect::<Vec<_>>().join(", "),
        s = r.shape
    )
}

/// Plain text, one `name = expression` per line.
pub fn general_text(r: &GeneralReduction) -> String {
    let mut out = format!("# {}\n", header(r));
    for (n, f) in rows(r) {
        out.push_str(&format!("{n} = {f}\n"));
    }
    out
}

/// LaTeX `align*` environment.
pub fn general_latex(r: &GeneralReduction) -> String {
    let mut out = String::from("\\begin{align*}\n");
    for (n, f) in rows(r) {
        out.push_str(&format!("{} &= {} \\\\\n", tex(&n), rational_function_latex(f.rf())));
    }
    out.push_str("\\end{align*}\n");
    out
}

/// A Markdown table with LaTeX cells.
pub fn general_markdown(r: &GeneralReduction) -> String {
    let mut out = format!("{}\n\n| function | expression |\n|---|---|\n", header(r));
    for (n, f) in rows(r) {
        out.push_str(&format!("| ${}$ | ${}$ |\n", tex(&n), rational_function_latex(f.rf())));
    }
    out
}

/// JSON: `{"model", "reduction": "general", "shape", "momenta", "body", "rates", "pivots"}`.
pub fn general_json(r: &GeneralReduction) -> serde_json::Value {
    let body: serde_json::Map<String, serde_json::Value> = ["vx", "vy", "thetadot"]
        .iter()
        .zip(&r.body)
        .map(|(n, f)| (n.to_string(), serde_json::Value::String(f.to_string())))
        .collect();
    let rates: serde_json::Map<String, serde_json::Value> = r
        .free
        .iter()
        .zip(&r.rates)
        .map(|(v, f)| (momentum_name(v), serde_json::Value::String(f.to_string())))
        .collect();
    let mut variables = serde_json::json!({"cos_phi": format!("cos({})", r.shape), "sin_phi": format!("sin({})", r.shape), "phidot": format!("d{}/dt", r.shape), "phiddot": format!("d2{}/dt2", r.shape)});
    for (s, [c, si, rate, acceleration]) in &r.others {
        variables[c] = serde_json::json!(format!("cos({s})"));
        variables[si] = serde_json::json!(format!("sin({s})"));
        variables[rate] = serde_json::json!(format!("d{s}/dt"));
        variables[acceleration] = serde_json::json!(format!("d2{s}/dt2"));
    }
    serde_json::json!({
        "model": r.model_name,
        "reduction": "general",
        "shape": r.shape,
        "variables": variables,
        "momenta": r.free.iter().map(|v| momentum_name(v)).collect::<Vec<_>>(),
        "body": body,
        "rates": rates,
        "pivots": r.pivots.to_string(),
    })
}
