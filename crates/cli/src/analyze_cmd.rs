//! `twistcar analyze`: derived analysis of the steering-angle expansion.

use crate::expand_cmd::{angle_expansion, InputKind, Phi0, TableFormat};
use crate::CliError;
use clap::Args;
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::rational_function_latex;
use twistcar_perturb::{factor_signs, mean_rate, secular_terms, stationary, Stationary};

/// Flags of `twistcar analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Which input (only the steering angle so far).
    #[arg(long, value_enum, default_value_t = InputKind::Angle)]
    input: InputKind,
    /// Expansion order (the mean accelerations are given at every even order up to it).
    #[arg(long, default_value_t = 4, value_parser = crate::whole_number)]
    order: usize,
    /// Output format (markdown is treated as text).
    #[arg(long, value_enum, default_value_t = TableFormat::Text)]
    format: TableFormat,
    /// Analyze this model instead of the built-in twistcar (a shipped name or a model file): the mean
    /// forward acceleration and the steady mean forward speed at each even order, for both operating
    /// angles of its first shape.
    #[arg(long, value_name = "NAME|PATH")]
    model: Option<String>,
    /// With --model: a parameter point NAME=VALUE,... (every parameter, and v0 or vx0); needed where
    /// the base motion is singular symbolically (e.g. damping: expand from rest, vx0=0).
    #[arg(long, requires = "model")]
    at: Option<String>,
}

fn stationary_json(s: &Stationary) -> serde_json::Value {
    serde_json::json!({
        "variable": s.variable, "condition": s.condition, "degree": s.degree, "method": s.method,
        "solutions": s.solutions, "numeric": s.numeric, "domain": s.domain,
    })
}

/// `twistcar analyze`.
pub fn analyze(args: &AnalyzeArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if args.input == InputKind::Torque {
        return Err(CliError::failed(
            "--input torque is not implemented yet (the torque expansion is a separate issue)",
        ));
    }
    if let Some(m) = &args.model {
        let body = crate::analyze_model::analyze_model(m, args.order, args.at.as_deref(), args.format)?;
        return out.write_all(body.as_bytes()).map_err(|e| CliError::failed(e.to_string()));
    }
    let mut configs = Vec::new();
    let mut text = String::new();
    let mut latex = String::from("\\begin{align*}\n");
    for phi0 in [Phi0::ZERO, Phi0::PI] {
        let e = angle_expansion(phi0, args.order.max(3))?;
        let name = e.configuration.phi0_name();
        let label = if name == "0" { "twistcar (phi0 = 0)" } else { "roller racer (phi0 = pi)" };
        text.push_str(&format!("== {label}\n"));
        let mut accel = Vec::new();
        let mut accel_v = Vec::new();
        for k in (2..=e.order).step_by(2) {
            let a = mean_rate(&e.vx, k);
            let av = mean_rate(&e.v, k);
            text.push_str(&format!("mean forward acceleration, eps^{k} coefficient: {a}\n"));
            text.push_str(&format!("  (mean growth rate of v, eps^{k} coefficient: {av})\n"));
            latex.push_str(&format!("a^{{({name})}}_{{{k}}} &= {} \\\\\n", rational_function_latex(&a)));
            accel.push(serde_json::json!({"eps": k, "coeff": a.to_string()}));
            accel_v.push(serde_json::json!({"eps": k, "coeff": av.to_string()}));
        }
        let a2 = mean_rate(&e.vx, 2);
        let (c, signs) = factor_signs(&a2, &["alpha", "beta"], &HashMap::new());
        let changing: Vec<&str> = signs.iter().filter(|s| s.sign == 0).map(|s| s.factor.as_str()).collect();
        let total: i32 = c * signs.iter().map(|s| if s.power % 2 == 0 { 1 } else { s.sign }).product::<i32>();
        let verdict = if changing.is_empty() {
            format!("a2 {} 0 for all 0 < alpha < 1, 0 < beta < 1", if total > 0 { ">" } else { "<" })
        } else {
            let fixed: i32 =
                c * signs.iter().filter(|s| s.sign != 0 && s.power % 2 != 0).map(|s| s.sign).product::<i32>();
            format!(
                "the sign of a2 is {}the sign of {} on 0 < alpha, beta < 1: the direction reverses there",
                if fixed < 0 { "minus " } else { "" },
                changing.join(" * ")
            )
        };
        text.push_str(&format!("sign: {verdict}\n"));
        let sb = stationary(&a2, "beta", "alpha");
        let sa = stationary(&a2, "alpha", "beta");
        for s in [&sb, &sa] {
            let sols: Vec<String> = s
                .solutions
                .iter()
                .enumerate()
                .map(|(i, x)| match s.domain.get(i) {
                    Some(d) => format!("{x} ({d} 0 < {} < 1)", s.variable),
                    None => x.clone(),
                })
                .collect();
            text.push_str(&format!(
                "optimal {} (d a2/d {} = 0): condition {} = 0, {}: {}\n",
                s.variable,
                s.variable,
                s.condition,
                s.method,
                if sols.is_empty() { format!("{:?}", s.numeric) } else { sols.join(" or ") }
            ));
        }
        let secular: Vec<serde_json::Value> = secular_terms(&e.theta)
            .into_iter()
            .map(|(k, key, c)| {
                text.push_str(&format!(
                    "theta secular term: eps^{k} t^{} {}({} t) coefficient {c}\n",
                    key.t_power,
                    key.trig.name(),
                    key.harmonic
                ));
                serde_json::json!({"eps": k, "t": key.t_power, "harmonic": key.harmonic, "trig": key.trig.name(), "coeff": c.to_string()})
            })
            .collect();
        configs.push(serde_json::json!({
            "phi0": name,
            "mean_forward_acceleration": accel,
            "mean_growth_rate_of_v": accel_v,
            "sign": {
                "verdict": verdict,
                "constant": c,
                "factors": signs.iter().map(|s| serde_json::json!({"factor": s.factor, "power": s.power, "sign": s.sign})).collect::<Vec<_>>(),
            },
            "optimal_beta": stationary_json(&sb),
            "optimal_alpha": stationary_json(&sa),
            "theta_secular": secular,
        }));
    }
    latex.push_str("\\end{align*}\n");
    let body = match args.format {
        TableFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(
                &serde_json::json!({"input": "angle", "order": args.order.max(3), "configurations": configs})
            )
            .expect("json")
        ),
        TableFormat::Latex => latex,
        _ => text,
    };
    out.write_all(body.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}
