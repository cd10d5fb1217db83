//! `twistcar paper-check`.

use crate::CliError;
use std::io::Write;

/// `twistcar paper-check`: prints the Markdown report (as committed in docs/paper-check.md).
pub fn paper_check(out: &mut dyn Write) -> Result<(), CliError> {
    let entries = twistcar_papercheck::parse_entries(twistcar_papercheck::SECTION_3_1)
        .map_err(|e| CliError::failed(e.to_string()))?;
    let outcomes = twistcar_papercheck::check(&entries).map_err(|e| CliError::failed(e.to_string()))?;
    let torque = twistcar_papercheck::parse_entries(twistcar_papercheck::SECTION_3_2)
        .map_err(|e| CliError::failed(e.to_string()))?;
    let torque = twistcar_papercheck::check_torque(&torque).map_err(|e| CliError::failed(e.to_string()))?;
    let text = twistcar_papercheck::markdown(&outcomes) + &twistcar_papercheck::markdown_torque(&torque);
    out.write_all(text.as_bytes()).map_err(|e| CliError::failed(e.to_string()))
}
