//! `--gait`: read against the model's shapes, and the model it implies (the twistcar's file
//! when no `--model` is given, so that the gait goes through the general reduction).

use crate::CliError;
use twistcar_perturb::Gait;

/// The gaits of repeated `--gait` flags for a model with these shapes: at most one per shape.
/// `@PATH` reads them from a file, one `SHAPE = G(t)` per line.
pub(crate) fn parse_gaits(texts: &[String], shapes: &[String]) -> Result<Vec<Gait>, CliError> {
    parse_waveforms("gait", texts, shapes, &|shape| format!("two gaits for {shape}"))
}

/// The repeated `--torque` flags: torque waveforms in the `--gait` syntax, at most one per shape
/// (`@PATH` as for `--gait`).
pub(crate) fn parse_torques(texts: &[String], shapes: &[String]) -> Result<Vec<Gait>, CliError> {
    parse_waveforms("torque", texts, shapes, &|shape| format!("two torques on {shape}"))
}

/// Largest file of gaits or torques read (a line per shape; far above any real one).
const MAX_WAVEFORM_FILE: u64 = 1 << 20;

/// The waveforms of a repeated `--FLAG`, each `SHAPE = G(t)` or `@PATH` (a file of them, one per
/// line, `#` starting a comment), at most one per shape (`twice` says which was given twice).
fn parse_waveforms(
    flag: &str,
    texts: &[String],
    shapes: &[String],
    twice: &dyn Fn(&str) -> String,
) -> Result<Vec<Gait>, CliError> {
    // Each waveform with where it came from: a file's path and line, for its errors.
    let mut lines: Vec<(String, Option<String>)> = Vec::new();
    for text in texts {
        match text.trim().strip_prefix('@') {
            Some(path) => {
                let content = twistcar_files::read_input(std::path::Path::new(path), MAX_WAVEFORM_FILE)
                    .map_err(|e| CliError::usage(format!("--{flag} @{path}: cannot read {e}")))?;
                let before = lines.len();
                for (k, l) in content.lines().enumerate() {
                    let l = l.split('#').next().unwrap_or("").trim();
                    if !l.is_empty() {
                        lines.push((l.to_string(), Some(format!("{path}:{}", k + 1))));
                    }
                }
                if lines.len() == before {
                    return Err(CliError::usage(format!(
                        "--{flag} @{path}: the file holds no {flag} (one 'SHAPE = G(t)' per line)"
                    )));
                }
            }
            None => lines.push((text.clone(), None)),
        }
    }
    let mut out: Vec<Gait> = Vec::new();
    for (line, place) in &lines {
        let at = place.as_ref().map_or(String::new(), |p| format!(" {p}:"));
        let g = Gait::parse(line, shapes).map_err(|e| CliError::usage(format!("--{flag}:{at} {e}")))?;
        if out.iter().any(|h| h.shape == g.shape) {
            return Err(CliError::usage(format!("--{flag}:{at} {}: give one per shape", twice(&g.shape))));
        }
        out.push(g);
    }
    Ok(out)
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

/// The model to load: `--model`'s, else the twistcar's file where a gait is given, else none
/// (the built-in twistcar).
pub(crate) fn model_for(model: Option<&str>, gait_given: bool) -> Option<&str> {
    model.or(gait_given.then_some("twistcar"))
}
