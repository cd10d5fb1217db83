//! `--model NAME|PATH`: a shipped model by name, or a model file (a regular file of bounded size).

use crate::CliError;
use twistcar_model::{reduce, ModelFile, ReducedEquations, MAX_MODEL_FILE};

/// The models compiled into the binary.
pub(crate) const SHIPPED: [(&str, &str); 5] = [
    ("twistcar", include_str!("../../../models/twistcar.toml")),
    ("twistcar-inertia", include_str!("../../../models/twistcar-inertia.toml")),
    ("twistcar-dissipative", include_str!("../../../models/twistcar-dissipative.toml")),
    ("sleigh-oscillator", include_str!("../../../models/sleigh-oscillator.toml")),
    ("snakeboard", include_str!("../../../models/snakeboard.toml")),
];

/// Loads and checks a shipped model or a file.
pub(crate) fn load_model(arg: &str) -> Result<ModelFile, CliError> {
    let text = match SHIPPED.iter().find(|(name, _)| *name == arg) {
        Some((_, text)) => text.to_string(),
        None => {
            let path = std::path::Path::new(arg);
            let meta = std::fs::metadata(path).map_err(|e| {
                let names: Vec<&str> = SHIPPED.iter().map(|(n, _)| *n).collect();
                CliError::usage(format!(
                    "--model {arg}: not a shipped model ({}) nor a readable file: {e}",
                    names.join(", ")
                ))
            })?;
            if !meta.is_file() || meta.len() > MAX_MODEL_FILE as u64 {
                return Err(CliError::usage(format!(
                    "--model {arg}: not a regular file of at most {MAX_MODEL_FILE} bytes"
                )));
            }
            std::fs::read_to_string(path).map_err(|e| CliError::usage(format!("--model {arg}: {e}")))?
        }
    };
    ModelFile::parse(arg, &text).map_err(|e| CliError::usage(e.to_string()))
}

/// The reduced equations of a loaded model.
pub(crate) fn reduced(model: &ModelFile) -> Result<ReducedEquations, CliError> {
    let body = model.to_body_frame().map_err(|e| CliError::usage(e.to_string()))?;
    reduce(&body).map_err(|e| CliError::failed(format!("{}: {e}", model.name)))
}
