//! `--gait`: read against the model's shapes, and the model it implies (the twistcar's file
//! when no `--model` is given, so that the gait goes through the general reduction).

use crate::CliError;
use twistcar_perturb::Gait;

/// The gait `text` for a model with these shapes, or a one-line `--gait` error.
pub(crate) fn parse_gait(text: &str, shapes: &[String]) -> Result<Gait, CliError> {
    Gait::parse(text, shapes).map_err(|e| CliError::usage(format!("--gait: {e}")))
}

/// The gaits of repeated `--gait` flags for a model with these shapes: at most one per shape.
pub(crate) fn parse_gaits(texts: &[String], shapes: &[String]) -> Result<Vec<Gait>, CliError> {
    let mut gaits: Vec<Gait> = Vec::new();
    for text in texts {
        let g = parse_gait(text, shapes)?;
        if gaits.iter().any(|h| h.shape == g.shape) {
            return Err(CliError::usage(format!("--gait: two gaits for {}: give one per shape", g.shape)));
        }
        gaits.push(g);
    }
    Ok(gaits)
}

/// The repeated `--torque` flags: torque waveforms in the `--gait` syntax, at most one per shape.
pub(crate) fn parse_torques(texts: &[String], shapes: &[String]) -> Result<Vec<Gait>, CliError> {
    let mut torques: Vec<Gait> = Vec::new();
    for text in texts {
        let g = Gait::parse(text, shapes).map_err(|e| CliError::usage(format!("--torque: {e}")))?;
        if torques.iter().any(|h| h.shape == g.shape) {
            return Err(CliError::usage(format!("--torque: two torques on {}: give one per shape", g.shape)));
        }
        torques.push(g);
    }
    Ok(torques)
}

/// The repeated `--gait` and `--torque` flags read against the loaded model (none without one):
/// the shapes' gaits and the torques' waveforms.
pub(crate) fn shape_inputs(
    model: Option<&twistcar_model::ModelFile>,
    gaits: &[String],
    torques: &[String],
) -> Result<(Vec<Gait>, Vec<Gait>), CliError> {
    match model {
        Some(m) => Ok((parse_gaits(gaits, &m.shapes)?, parse_torques(torques, &m.shapes)?)),
        None => Ok((Vec::new(), Vec::new())),
    }
}

/// The single gait of the first shape, where that is all that is given (the single-shape path).
pub(crate) fn first_shape_gait<'a>(gaits: &'a [Gait], shapes: &[String]) -> Option<&'a Gait> {
    match gaits {
        [g] if g.shape == shapes[0] => Some(g),
        _ => None,
    }
}

/// The model to load: `--model`'s, else the twistcar's file where a gait is given, else none
/// (the built-in twistcar).
pub(crate) fn model_for(model: Option<&str>, gait_given: bool) -> Option<&str> {
    model.or(gait_given.then_some("twistcar"))
}
