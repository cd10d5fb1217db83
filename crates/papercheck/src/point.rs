//! Exact parameter points of the built-in twistcar's comparisons, and the default ones.

use serde::Serialize;
use std::collections::HashMap;
use twistcar_algebra::{rational, Rational};

/// A parameter point, exact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterPoint {
    /// α as (numerator, denominator).
    pub alpha: (i64, i64),
    /// β as (numerator, denominator).
    pub beta: (i64, i64),
    /// The reduced speed v0 as (numerator, denominator).
    pub v0: (i64, i64),
}

impl ParameterPoint {
    pub(crate) fn exact(&self) -> HashMap<String, Rational> {
        [
            ("alpha".to_string(), rational(self.alpha.0, self.alpha.1)),
            ("beta".to_string(), rational(self.beta.0, self.beta.1)),
            ("v0".to_string(), rational(self.v0.0, self.v0.1)),
        ]
        .into()
    }
    pub(crate) fn f(x: (i64, i64)) -> f64 {
        x.0 as f64 / x.1 as f64
    }
    /// `alpha=1/5,beta=1/2,v0=1/2`.
    pub fn label(&self) -> String {
        let s = |x: (i64, i64)| if x.1 == 1 { x.0.to_string() } else { format!("{}/{}", x.0, x.1) };
        format!("alpha={},beta={},v0={}", s(self.alpha), s(self.beta), s(self.v0))
    }
}

/// The three default points (the paper's α = 0.2, β = 0.5 among them).
pub fn default_points() -> Vec<ParameterPoint> {
    vec![
        ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (1, 2) },
        ParameterPoint { alpha: (3, 10), beta: (2, 5), v0: (1, 1) },
        ParameterPoint { alpha: (1, 2), beta: (1, 4), v0: (1, 5) },
    ]
}

/// The default points of the torque comparison (the forcing is 1/(αβ)² times the input).
pub fn default_torque_points() -> Vec<ParameterPoint> {
    vec![
        ParameterPoint { alpha: (1, 5), beta: (1, 2), v0: (1, 1) },
        ParameterPoint { alpha: (3, 10), beta: (2, 5), v0: (1, 2) },
    ]
}
