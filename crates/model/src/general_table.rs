//! The general reduction ([`GeneralReduction`]) as text, LaTeX, Markdown and JSON.

use crate::general::{momentum_name, shape_names, GeneralReduction};
use crate::shape::ShapeFunction;
use crate::{COS, PHIDDOT, PHIDOT, SIN};
use std::collections::HashMap;
use twistcar_algebra::{rational_function_latex, RationalFunction};

/// The shapes' expression names as printed: the model's own (cos_psi, psidot, …) in place of the
/// reduction's internal ones (the driven shape's cos_phi, …; another shape's cos_phi#2, …), unless
/// an own name is already taken by another variable of the functions.
pub fn display_names(r: &GeneralReduction) -> HashMap<String, String> {
    let mut map: HashMap<String, String> = HashMap::new();
    for (internal, own) in [COS, SIN, PHIDOT, PHIDDOT].iter().zip(shape_names(&r.shape)) {
        map.insert(internal.to_string(), own);
    }
    for (shape, names) in &r.others {
        for (internal, own) in names.iter().zip(shape_names(shape)) {
            map.insert(internal.clone(), own);
        }
    }
    map.retain(|k, v| k != v);
    let mut used: Vec<String> =
        r.body.iter().chain(&r.rates).chain([&r.pivots]).flat_map(|f| f.rf().variables()).collect();
    used.extend(r.free.iter().map(|v| momentum_name(v)));
    if map.values().any(|own| used.contains(own) && !map.contains_key(own)) {
        return HashMap::new();
    }
    map
}

/// (name, function) rows: the body velocities, then each momentum's rate, then the pivots, in the
/// model's own shape names.
fn rows(r: &GeneralReduction) -> Vec<(String, RationalFunction)> {
    let names = display_names(r);
    let shown = |f: &ShapeFunction| -> RationalFunction {
        if names.is_empty() {
            return f.rf().clone();
        }
        let (n, d) = (f.rf().numer().rename(&names), f.rf().denom().rename(&names));
        RationalFunction::new(n, d).expect("a renamed nonzero denominator is nonzero")
    };
    let mut out: Vec<(String, RationalFunction)> =
        ["vx", "vy", "thetadot"].iter().zip(&r.body).map(|(n, f)| (n.to_string(), shown(f))).collect();
    for (v, f) in r.free.iter().zip(&r.rates) {
        out.push((format!("{}dot", momentum_name(v)), shown(f)));
    }
    out.push(("pivots".into(), shown(&r.pivots)));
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

/// A name as printed.
fn shown<'a>(names: &'a HashMap<String, String>, internal: &'a str) -> &'a str {
    names.get(internal).map_or(internal, String::as_str)
}

fn header(r: &GeneralReduction) -> String {
    let names = display_names(r);
    let others = if r.others.is_empty() {
        "the other shapes at 0".to_string()
    } else {
        let moving: Vec<String> = r
            .others
            .iter()
            .map(|(s, [c, si, rate, acceleration])| {
                let [c, si, rate, acceleration] = [c, si, rate, acceleration].map(|n| shown(&names, n));
                format!("{s} as {c} = cos({s}), {si} = sin({s}), {rate}, {acceleration}")
            })
            .collect();
        format!("moving too: {}", moving.join("; "))
    };
    let [c, si, rate, acceleration] = [COS, SIN, PHIDOT, PHIDDOT].map(|n| shown(&names, n));
    // The driven shape's names stand for it (the internal ones where its own are taken).
    let like = c.strip_prefix("cos_").unwrap_or(c);
    let momenta: Vec<String> = r.free.iter().map(|v| momentum_name(v)).collect();
    let examples: Vec<String> = r.free.iter().zip(&momenta).map(|(v, p)| format!("{v} = {p}")).collect();
    if r.is_kinematic() {
        return format!(
            "Reduced equations of {} (general reduction), driven shape {} as {like}: {c} = cos({s}), {si} = sin({s}), \
             {rate}, {acceleration} its rate and acceleration; {others}; no momentum variables\n\
             # principally kinematic: the constraints fix the body velocities (vx, vy, thetadot) from the shape \
             rates, so the lines below are its local connection A(s) (body velocity = -A(s) times the shape rates), \
             and `pivots` the product of the elimination's pivots: where it vanishes (a singular configuration) the \
             constraints do not fix the body velocities",
            r.model_name,
            r.shape,
            s = r.shape
        );
    }
    format!(
        "Reduced equations of {} (general reduction), driven shape {} as {like}: {c} = cos({s}), {si} = sin({s}), \
         {rate}, {acceleration} its rate and acceleration; {others}; momentum variables {}\n\
         # the momentum variables are the body velocities the constraints leave free ({}); each NAMEdot line is \
         its rate, and `pivots` the product of the elimination's pivots: where it vanishes the constraints do not \
         fix the body velocities",
        r.model_name,
        r.shape,
        momenta.join(", "),
        examples.join(", "),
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
        out.push_str(&format!("{} &= {} \\\\\n", tex(&n), rational_function_latex(&f)));
    }
    out.push_str("\\end{align*}\n");
    out
}

/// A Markdown table with LaTeX cells.
pub fn general_markdown(r: &GeneralReduction) -> String {
    // The header's second line is a paragraph of its own here (not a Markdown heading).
    let mut out = format!("{}\n\n| function | expression |\n|---|---|\n", header(r).replace("\n# ", "\n\n"));
    for (n, f) in rows(r) {
        out.push_str(&format!("| ${}$ | ${}$ |\n", tex(&n), rational_function_latex(&f)));
    }
    out
}

/// JSON: `{"model", "reduction": "general", "shape", "momenta", "body", "rates", "pivots"}`.
pub fn general_json(r: &GeneralReduction) -> serde_json::Value {
    let names = display_names(r);
    let rows = rows(r);
    let text = |name: &str| {
        let f = &rows.iter().find(|(n, _)| n == name).expect("a row of every function").1;
        serde_json::Value::String(f.to_string())
    };
    let body: serde_json::Map<String, serde_json::Value> =
        ["vx", "vy", "thetadot"].iter().map(|n| (n.to_string(), text(n))).collect();
    let rates: serde_json::Map<String, serde_json::Value> =
        r.free.iter().map(|v| (momentum_name(v), text(&format!("{}dot", momentum_name(v))))).collect();
    let mut variables = serde_json::Map::new();
    for (s, [c, si, rate, acceleration]) in r.shape_variables() {
        variables.insert(shown(&names, &c).to_string(), serde_json::json!(format!("cos({s})")));
        variables.insert(shown(&names, &si).to_string(), serde_json::json!(format!("sin({s})")));
        variables.insert(shown(&names, &rate).to_string(), serde_json::json!(format!("d{s}/dt")));
        variables.insert(shown(&names, &acceleration).to_string(), serde_json::json!(format!("d2{s}/dt2")));
    }
    serde_json::json!({
        "model": r.model_name,
        "reduction": "general",
        "shape": r.shape,
        "variables": variables,
        "momenta": r.free.iter().map(|v| momentum_name(v)).collect::<Vec<_>>(),
        "kinematic": r.is_kinematic(),
        "body": body,
        "rates": rates,
        "pivots": text("pivots"),
    })
}
