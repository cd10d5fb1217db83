//! Table 1 as text, LaTeX, Markdown and JSON.

use crate::reduce::ReducedEquations;
use twistcar_algebra::rational_function_latex;

fn latex_name(n: &str) -> String {
    match n {
        "f_tau" => "f_\\tau".into(),
        "g_tau" => "g_\\tau".into(),
        "F" => "F(\\phi, \\dot\\phi)".into(),
        "G" => "G(\\phi, \\dot\\phi, \\ddot\\phi)".into(),
        other => {
            let (a, b) = other.split_once('_').unwrap_or((other, ""));
            format!("{a}_{{{b}}}")
        }
    }
}

/// Plain text, one `name = expression` per line (the algebra's syntax).
pub fn table_text(r: &ReducedEquations) -> String {
    let mut out =
        format!("# Reduced equations of the {} (derived), with cos_phi = cos(phi), sin_phi = sin(phi)\n", r.model_name);
    out.push_str(&format!("det = {}\n", r.determinant));
    for (i, w) in r.w_v.iter().enumerate() {
        out.push_str(&format!("w_v[{i}] = {w}\n"));
    }
    for (i, w) in r.w_u.iter().enumerate() {
        out.push_str(&format!("w_u[{i}] = {w}\n"));
    }
    for (n, f) in r.table() {
        out.push_str(&format!("{n} = {f}\n"));
    }
    out.push_str(&format!("v^2 coefficient after eliminating tau = {}\n", r.v_squared_after_elimination));
    out
}

/// LaTeX `align*` environment.
pub fn table_latex(r: &ReducedEquations) -> String {
    let mut out = String::from("\\begin{align*}\n");
    out.push_str(&format!("\\det &= {} \\\\\n", rational_function_latex(r.determinant.rf())));
    for (n, f) in r.table() {
        out.push_str(&format!("{} &= {} \\\\\n", latex_name(n), rational_function_latex(f.rf())));
    }
    out.push_str("\\end{align*}\n");
    out
}

/// A Markdown table with LaTeX cells.
pub fn table_markdown(r: &ReducedEquations) -> String {
    let mut out = String::from("| function | expression |\n|---|---|\n");
    out.push_str(&format!("| det | ${}$ |\n", rational_function_latex(r.determinant.rf())));
    for (n, f) in r.table() {
        out.push_str(&format!("| ${}$ | ${}$ |\n", latex_name(n), rational_function_latex(f.rf())));
    }
    out
}

/// JSON: `{"model", "variables", "determinant", "w_v", "w_u", "functions": {name: expr}}`.
pub fn table_json(r: &ReducedEquations) -> serde_json::Value {
    let functions: serde_json::Map<String, serde_json::Value> =
        r.table().into_iter().map(|(n, f)| (n.to_string(), serde_json::Value::String(f.to_string()))).collect();
    serde_json::json!({
        "model": r.model_name,
        "variables": {"cos_phi": "cos(phi)", "sin_phi": "sin(phi)", "phidot": "dphi/dt", "phiddot": "d2phi/dt2"},
        "determinant": r.determinant.to_string(),
        "w_v": r.w_v.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "w_u": r.w_u.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "v_squared_after_elimination": r.v_squared_after_elimination.to_string(),
        "functions": functions,
    })
}
