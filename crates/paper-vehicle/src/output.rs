//! The paper vehicle's runs as CSV and as the JSON contract of `twistcar simulate` (the
//! same cells and keys as a matrix vehicle's, `twistcar_numeric::output`).

use crate::simulation::{Sample, Summary};
use serde::Serialize;
use std::fmt::Write;
use twistcar_numeric::output::csv_number;

/// The samples as CSV with a header row ([`Sample::COLUMNS`]); full f64 precision.
pub fn samples_csv(samples: &[Sample]) -> String {
    let mut out = Sample::COLUMNS.join(",");
    out.push('\n');
    for s in samples {
        let row: Vec<String> = s.values().iter().map(|v| csv_number(*v)).collect();
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

/// `{"samples": [...], "summary": {...}}`, the JSON contract other tools read.
pub fn simulation_json(samples: &[Sample], summary: &Summary, spec: &impl Serialize) -> String {
    #[derive(Serialize)]
    struct Doc<'a, S: Serialize> {
        spec: &'a S,
        samples: &'a [Sample],
        summary: &'a Summary,
    }
    serde_json::to_string_pretty(&Doc { spec, samples, summary }).expect("samples are finite")
}
