//! `--model NAME|PATH`: a shipped model by name, or a model file (a regular file of bounded size).

use crate::CliError;
use twistcar_model::{reduce, ModelFile, ReducedEquations, MAX_MODEL_FILE};

/// Loads and checks a shipped model (by name) or a model file (by path), as `--model` does.
pub fn load_model(arg: &str) -> Result<ModelFile, CliError> {
    let text = match twistcar_shipped::text(arg) {
        Some(text) => text.to_string(),
        None => {
            use twistcar_files::FileError;
            twistcar_files::read_input(std::path::Path::new(arg), MAX_MODEL_FILE as u64).map_err(|e| match e {
                FileError::NotRegular(_) | FileError::TooLarge { .. } => {
                    CliError::usage(format!("--model {arg}: not a regular file of at most {MAX_MODEL_FILE} bytes"))
                }
                e => {
                    let names: Vec<&str> = twistcar_shipped::names().collect();
                    CliError::usage(format!(
                        "--model {arg}: not a shipped model ({}) nor a readable file: {e}",
                        names.join(", ")
                    ))
                }
            })?
        }
    };
    ModelFile::parse(arg, &text).map_err(|e| CliError::usage(e.to_string()))
}

/// The reduced equations of a loaded model.
pub(crate) fn reduced(model: &ModelFile) -> Result<ReducedEquations, CliError> {
    let body = model.to_body_frame().map_err(|e| CliError::usage(e.to_string()))?;
    reduce(&body).map_err(|e| CliError::failed(format!("{}: {e}", model.name)))
}
