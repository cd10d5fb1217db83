//! `twistcar simplify`: the algebra's calculator.

use crate::CliError;
use clap::{Args, ValueEnum};
use std::collections::HashMap;
use std::io::Write;
use twistcar_algebra::{display_factors, polynomial_text, rational_function_latex, Rational, RationalFunction};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum ExprFormat {
    /// The plain syntax (parses back to the same value).
    Text,
    /// LaTeX.
    Latex,
    /// A JSON object with the result, its parts and factors.
    Json,
}

/// Flags of `twistcar simplify`.
#[derive(Args, Debug)]
pub struct SimplifyArgs {
    /// A rational expression: numbers (2, 0.25, 3/4), names, + - * / ^ (integer powers), parentheses.
    /// Example: "(alpha^2-beta^2)/(alpha-beta)".
    expression: String,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ExprFormat::Text)]
    format: ExprFormat,
    /// Substitute exact values first, e.g. alpha=1/5,beta=1/2 (others stay symbolic).
    #[arg(long, value_name = "NAME=P/Q,...")]
    at: Option<String>,
}

/// Parses `name=p/q,name=p/q` into exact values.
pub(crate) fn parse_point(flag: &str, text: &str) -> Result<HashMap<String, Rational>, CliError> {
    let mut out = HashMap::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (name, value) = item
            .split_once('=')
            .ok_or_else(|| CliError::usage(format!("--{flag}: '{item}' must be NAME=VALUE, e.g. alpha=1/5")))?;
        let r: RationalFunction =
            value.parse().map_err(|e| CliError::usage(format!("--{flag}: value of {}: {e}", name.trim())))?;
        let q = r.as_constant().ok_or_else(|| {
            CliError::usage(format!("--{flag}: value of {} must be a number like 1/5, got '{value}'", name.trim()))
        })?;
        out.insert(name.trim().to_string(), q);
    }
    Ok(out)
}

fn factor_list(p: &twistcar_algebra::Polynomial) -> (String, Vec<serde_json::Value>) {
    let (c, fs) = display_factors(p);
    let list = fs.iter().map(|(f, e)| serde_json::json!({"factor": polynomial_text(f), "power": e})).collect();
    (c.to_string(), list)
}

/// `twistcar simplify`.
pub fn simplify(args: &SimplifyArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let parsed: RationalFunction =
        args.expression.parse().map_err(|e| CliError::usage(format!("{e} in \"{}\"", args.expression)))?;
    let value = match &args.at {
        Some(at) => parsed.partial_eval(&parse_point("at", at)?).map_err(|e| CliError::usage(e.to_string()))?,
        None => parsed,
    };
    let text = match args.format {
        ExprFormat::Text => format!("{value}\n"),
        ExprFormat::Latex => format!("{}\n", rational_function_latex(&value)),
        ExprFormat::Json => {
            let (nc, nf) = factor_list(value.numer());
            let (dc, df) = factor_list(value.denom());
            let doc = serde_json::json!({
                "input": args.expression,
                "result": value.to_string(),
                "latex": rational_function_latex(&value),
                "numerator": polynomial_text(value.numer()),
                "denominator": polynomial_text(value.denom()),
                "numerator_factors": {"constant": nc, "factors": nf},
                "denominator_factors": {"constant": dc, "factors": df},
                "variables": value.variables(),
            });
            format!("{}\n", serde_json::to_string_pretty(&doc).expect("json"))
        }
    };
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}
