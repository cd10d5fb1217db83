//! `--gait`: read against the model's shapes, and the model it implies (the twistcar's file
//! when no `--model` is given, so that the gait goes through the general reduction).

use crate::CliError;
use twistcar_perturb::Gait;

/// The gait `text` for a model with these shapes, or a one-line `--gait` error.
pub(crate) fn parse_gait(text: &str, shapes: &[String]) -> Result<Gait, CliError> {
    Gait::parse(text, shapes).map_err(|e| CliError::usage(format!("--gait: {e}")))
}

/// The model to load: `--model`'s, else the twistcar's file where a gait is given, else none
/// (the built-in twistcar).
pub(crate) fn model_for<'a>(model: Option<&'a str>, gait: Option<&String>) -> Option<&'a str> {
    model.or(gait.map(|_| "twistcar"))
}
