//! The report of a comparison: every error measured, the fitted slopes against the predicted
//! ones, long-time checks, and its text/JSON forms.

use serde::Serialize;

/// One error measurement.
#[derive(Clone, Debug, Serialize)]
pub struct ErrorRow {
    /// The parameter point's label.
    pub point: String,
    /// The order N of the series.
    pub order: usize,
    /// The input amplitude ε.
    pub eps: f64,
    /// max |v_x series − simulation| over the window.
    pub error_vx: f64,
    /// max |θ series − simulation| over the window.
    pub error_theta: f64,
}

/// Fitted against predicted scaling for one (point, order, quantity).
#[derive(Clone, Debug, Serialize)]
pub struct SlopeFit {
    /// The parameter point's label.
    pub point: String,
    /// The order N of the series.
    pub order: usize,
    /// "vx" or "theta".
    pub quantity: &'static str,
    /// First omitted order with a nonzero coefficient at this point.
    pub predicted: usize,
    /// Least-squares slope of log error vs log ε, over the ε where the error is above the
    /// integration's accuracy; `None` when fewer than two such ε remain.
    pub fitted: Option<f64>,
    /// How many ε entered the fit.
    pub points_fitted: usize,
    /// |fitted − predicted| ≤ tolerance; false when nothing could be fitted (nothing shown).
    pub agrees: bool,
}

/// The whole comparison.
#[derive(Clone, Debug, Serialize)]
pub struct VerifyReport {
    /// The model file's name, for a model other than the default vehicle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// "angle" or "torque".
    pub input: &'static str,
    /// "full" or "steady" for the torque input.
    pub mode: Option<&'static str>,
    /// φ0: "0", "pi", or another operating angle as `--phi0` reads it (e.g. "atan2(4, 3)").
    pub configuration: String,
    /// End of the comparison window [0, t_end].
    pub t_end: f64,
    /// The amplitudes simulated.
    pub eps: Vec<f64>,
    /// The orders N checked.
    pub orders: Vec<usize>,
    /// Errors below this are at the integrator's accuracy and are not fitted.
    pub accuracy_floor: f64,
    /// Every error measured.
    pub rows: Vec<ErrorRow>,
    /// The fitted slopes against the predicted ones.
    pub fits: Vec<SlopeFit>,
    /// Why some orders vanish (derived from the series).
    pub vanishing_orders: Vec<String>,
    /// Anything else the reader needs to trust the window (e.g. why it was cut).
    pub notes: Vec<String>,
    /// The averaged slow dynamics against long runs (torque input about φ0 = 0); empty otherwise.
    pub long_time: Vec<LongTimeCheck>,
}

/// One long-time prediction of the averaged dynamics against a long integration.
#[derive(Clone, Debug, Serialize)]
pub struct LongTimeCheck {
    /// What is compared, with the run's parameters.
    pub what: String,
    /// The averaged dynamics' prediction.
    pub predicted: f64,
    /// What the long integration gives.
    pub measured: f64,
    /// |measured − predicted| allowed.
    pub tolerance: f64,
    /// Whether |measured − predicted| ≤ tolerance.
    pub agrees: bool,
}

impl LongTimeCheck {
    /// A check of `measured` against `predicted` within `tolerance` (a non-finite measurement never agrees).
    pub fn new(what: String, predicted: f64, measured: f64, tolerance: f64) -> Self {
        let agrees = measured.is_finite() && (measured - predicted).abs() <= tolerance;
        Self { what, predicted, measured, tolerance, agrees }
    }
}

impl VerifyReport {
    /// " of <model>" for a model file's report, else nothing (the default vehicle's titles stay).
    fn model_title(&self) -> String {
        self.model.as_ref().map(|m| format!(" of {m}")).unwrap_or_default()
    }

    /// Whether every fitted slope and long-time check agrees with its prediction.
    pub fn all_agree(&self) -> bool {
        self.fits.iter().all(|f| f.agrees) && self.long_time.iter().all(|c| c.agrees)
    }

    /// A Markdown report: slope table, then the error table.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# Series vs integration{} ({} input, phi0 = {}, t in [0, {}])\n\nErrors are max |series - simulation| over the window; slopes are fitted on the eps with error > {:e} (the integration's accuracy).\n\n",
            self.model_title(),
            self.input,
            self.configuration,
            self.t_end,
            self.accuracy_floor
        );
        for v in self.vanishing_orders.iter().chain(&self.notes) {
            out.push_str(&format!("- {v}\n"));
        }
        out.push_str("\n| point | N | quantity | predicted slope | fitted slope | eps fitted | agrees |\n|---|---|---|---|---|---|---|\n");
        for f in &self.fits {
            let fitted = f.fitted.map_or("below accuracy".to_string(), |s| format!("{s:.2}"));
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                f.point,
                f.order,
                f.quantity,
                f.predicted,
                fitted,
                f.points_fitted,
                if f.agrees { "yes" } else { "NO" }
            ));
        }
        if !self.long_time.is_empty() {
            out.push_str("\n| long-time check | predicted | measured | tolerance | agrees |\n|---|---|---|---|---|\n");
            for c in &self.long_time {
                out.push_str(&format!(
                    "| {} | {:.4} | {:.4} | {} | {} |\n",
                    c.what.replace('|', "\\|"),
                    c.predicted,
                    c.measured,
                    c.tolerance,
                    if c.agrees { "yes" } else { "NO" }
                ));
            }
        }
        out.push_str("\n| point | N | eps | error vx | error theta |\n|---|---|---|---|---|\n");
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {} | {} | {:.3e} | {:.3e} |\n",
                r.point, r.order, r.eps, r.error_vx, r.error_theta
            ));
        }
        out
    }

    /// Plain text (the same tables, fixed-width).
    pub fn text(&self) -> String {
        let mut out = format!(
            "series vs integration{}, {} input, phi0 = {}, t in [0, {}]\n",
            self.model_title(),
            self.input,
            self.configuration,
            self.t_end
        );
        let width = self.fits.iter().map(|f| f.point.len()).max().unwrap_or(0).max(32);
        for v in self.vanishing_orders.iter().chain(&self.notes) {
            out.push_str(&format!("  {v}\n"));
        }
        if !self.fits.is_empty() {
            out.push_str(&format!(
                "  predicted, fitted: slopes of log max|series through eps^N - simulation| against log eps (the order \
                 of the first term the series leaves out, and the least-squares fit over the amplitudes checked); \
                 agrees: within {}\n",
                crate::compare::SLOPE_TOLERANCE
            ));
        }
        out.push_str(&format!(
            "{:<width$} {:>2} {:>6} {:>9} {:>14} {:>6}\n",
            "point", "N", "qty", "predicted", "fitted", "agrees"
        ));
        for f in &self.fits {
            let fitted = f.fitted.map_or("below-accuracy".to_string(), |s| format!("{s:.2}"));
            out.push_str(&format!(
                "{:<width$} {:>2} {:>6} {:>9} {:>14} {:>6}\n",
                f.point,
                f.order,
                f.quantity,
                f.predicted,
                fitted,
                if f.agrees { "yes" } else { "NO" }
            ));
        }
        for c in &self.long_time {
            out.push_str(&format!(
                "long time: {}: predicted {:.4}, measured {:.4} (tolerance {}) {}\n",
                c.what,
                c.predicted,
                c.measured,
                c.tolerance,
                if c.agrees { "yes" } else { "NO" }
            ));
        }
        out
    }
}
