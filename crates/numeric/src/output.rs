//! Machine-readable output: CSV time series and the JSON contract of `twistcar simulate` for
//! any matrix vehicle, and the CSV cell every table of the project is written with.

use crate::fit::least_squares_slope;
use crate::integrator::Stats;
use crate::matrix_simulation::MatrixSample;
use serde::Serialize;
use std::fmt::Write;

/// A number in a message: as written for moderate magnitudes, in exponent form outside
/// [1e-4, 1e7) (`1e300`, not its 301 digits).
pub fn message_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A CSV cell: shortest round-trip exponent form, with −0 written as 0 (readers and people
/// take "-0e0" for a sign that carries meaning).
pub fn csv_number(v: f64) -> String {
    if v == 0.0 {
        "0e0".to_string()
    } else {
        format!("{v:e}")
    }
}

/// A matrix vehicle's samples as CSV under `columns` ([`MatrixSample::columns`]).
pub fn matrix_samples_csv(columns: &[String], samples: &[MatrixSample]) -> String {
    let mut out = columns.join(",");
    out.push('\n');
    for s in samples {
        let row: Vec<String> = s.values().iter().map(|v| csv_number(*v)).collect();
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

/// `{"spec": ..., "samples": [{column: value}], "summary": {...}}` for a matrix vehicle, with the
/// same summary keys for every vehicle (`<shape>_min`, `<shape>_max` for each shape); `uniform` are the
/// samples of a uniform grid the summary is taken over.
pub fn matrix_simulation_json(
    columns: &[String],
    samples: &[MatrixSample],
    uniform: &[MatrixSample],
    stats: Stats,
    spec: &impl Serialize,
) -> String {
    use serde_json::{json, Value};
    let row = |s: &MatrixSample| -> Value {
        Value::Object(columns.iter().cloned().zip(s.values().into_iter().map(Value::from)).collect())
    };
    let doc = json!({
        "spec": spec,
        "samples": samples.iter().map(row).collect::<Vec<_>>(),
        "summary": matrix_simulation_summary(columns, samples, uniform, stats),
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// The `summary` object of [`matrix_simulation_json`]: the mean forward acceleration, the
/// integrator's counts, the ranges of θ and of each shape over `uniform`, the displacement over
/// it, and the worst constraint residual over both lists.
pub fn matrix_simulation_summary(
    columns: &[String],
    samples: &[MatrixSample],
    uniform: &[MatrixSample],
    stats: Stats,
) -> serde_json::Value {
    use serde_json::{json, Map, Value};
    let ts: Vec<f64> = uniform.iter().map(|s| s.t).collect();
    let vx: Vec<f64> = uniform.iter().map(|s| s.velocity[0]).collect();
    let range = |f: &dyn Fn(&MatrixSample) -> f64| {
        uniform.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
    };
    let mut summary = Map::new();
    summary.insert("mean_forward_acceleration".into(), json!(least_squares_slope(&ts, &vx)));
    summary.insert("steps".into(), json!(stats.steps));
    summary.insert("rejected_steps".into(), json!(stats.rejected));
    summary.insert("rhs_evaluations".into(), json!(stats.rhs_evaluations));
    let (lo, hi) = range(&|s| s.pose[2]);
    summary.insert("theta_min".into(), json!(lo));
    summary.insert("theta_max".into(), json!(hi));
    let k = uniform.first().map_or(0, |s| s.shapes.len());
    for i in 0..k {
        let (lo, hi) = range(&|s| s.shapes[i]);
        let name = &columns[4 + i];
        summary.insert(format!("{name}_min"), json!(lo));
        summary.insert(format!("{name}_max"), json!(hi));
    }
    if let (Some(first), Some(last)) = (uniform.first(), uniform.last()) {
        summary.insert("displacement_x".into(), json!(last.pose[0] - first.pose[0]));
        summary.insert("displacement_y".into(), json!(last.pose[1] - first.pose[1]));
    }
    let worst = uniform.iter().chain(samples).map(|s| s.constraint_residual).fold(0.0, f64::max);
    summary.insert("max_constraint_residual".into(), json!(worst));
    Value::Object(summary)
}
