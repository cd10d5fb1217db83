//! The grid: one axis per swept quantity, its rows the Cartesian product.

use std::fmt;

/// Most rows one sweep may produce (a 10⁸-row sweep is 6 GB of CSV: say so before starting).
pub const MAX_ROWS: usize = 100_000_000;

/// The values of one swept quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis(Vec<f64>);

/// Why an axis or a grid cannot be swept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AxisError(pub String);

impl fmt::Display for AxisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for AxisError {}

impl Axis {
    /// Exactly these values.
    pub fn list(values: Vec<f64>) -> Self {
        Self(values)
    }

    /// `n` evenly spaced values from `start` to `end` inclusive (n = 1: `start`).
    pub fn range(start: f64, end: f64, n: usize) -> Result<Self, AxisError> {
        if n == 0 {
            return Err(AxisError("a range needs at least one value".into()));
        }
        if !(start.is_finite() && end.is_finite()) {
            return Err(AxisError(format!("range {start}:{end} is not finite")));
        }
        if n == 1 {
            return Ok(Self(vec![start]));
        }
        // (1 − f) start + f end: both ends exact, whatever the rounding in between.
        Ok(Self(
            (0..n)
                .map(|i| {
                    let f = i as f64 / (n - 1) as f64;
                    (1.0 - f) * start + f * end
                })
                .collect(),
        ))
    }

    /// Parses `0.1`, `0.1,0.2,0.5` or `START:END:N` (N values, both ends included).
    pub fn parse(text: &str) -> Result<Self, AxisError> {
        let number = |s: &str| -> Result<f64, AxisError> {
            let x: f64 = s.trim().parse().map_err(|_| AxisError(format!("'{}' is not a number", s.trim())))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(AxisError(format!("{x} is not finite")))
            }
        };
        let parts: Vec<&str> = text.split(':').collect();
        match parts[..] {
            [single] => Ok(Self(single.split(',').map(number).collect::<Result<_, _>>()?)),
            [a, b, n] => {
                let n: usize = n
                    .trim()
                    .parse()
                    .map_err(|_| AxisError(format!("'{}' is not a count of values (START:END:N)", n.trim())))?;
                Self::range(number(a)?, number(b)?, n)
            }
            _ => Err(AxisError(format!("'{text}': give a value, a list a,b,c or a range START:END:N"))),
        }
    }

    /// The values.
    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// The swept values: every combination of α, β, v0, ε and t.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// α = l3/l.
    pub alpha: Axis,
    /// β = l1/l.
    pub beta: Axis,
    /// The reduced speed v(0) = v0.
    pub v0: Axis,
    /// The input amplitude ε.
    pub eps: Axis,
    /// The times t (in units of 1/ω), ≥ 0.
    pub t: Axis,
}

impl Grid {
    /// The parameter points (α, β, v0), α slowest.
    pub fn points(&self) -> Vec<[f64; 3]> {
        let mut out = Vec::with_capacity(self.alpha.len() * self.beta.len() * self.v0.len());
        for &a in self.alpha.values() {
            for &b in self.beta.values() {
                for &v in self.v0.values() {
                    out.push([a, b, v]);
                }
            }
        }
        out
    }

    /// Rows the sweep produces.
    pub fn rows(&self) -> usize {
        [&self.alpha, &self.beta, &self.v0, &self.eps, &self.t].iter().fold(1usize, |n, a| n.saturating_mul(a.len()))
    }

    /// Checks the grid against the model's domain and the size limit: 0 < α < 1, 0 < β ≤ 1,
    /// t ≥ 0, every axis nonempty, at most [`MAX_ROWS`] rows.
    pub fn check(&self) -> Result<(), AxisError> {
        for (name, axis) in
            [("alpha", &self.alpha), ("beta", &self.beta), ("v0", &self.v0), ("eps", &self.eps), ("t", &self.t)]
        {
            if axis.is_empty() {
                return Err(AxisError(format!("{name}: no values")));
            }
        }
        if let Some(a) = self.alpha.values().iter().find(|a| !(**a > 0.0 && **a < 1.0)) {
            return Err(AxisError(format!("alpha = {a} is outside 0 < alpha < 1")));
        }
        if let Some(b) = self.beta.values().iter().find(|b| !(**b > 0.0 && **b <= 1.0)) {
            return Err(AxisError(format!("beta = {b} is outside 0 < beta <= 1")));
        }
        if let Some(t) = self.t.values().iter().find(|t| **t < 0.0 || **t > 1e6) {
            return Err(AxisError(format!("t = {t} is outside 0 <= t <= 1e6")));
        }
        if let Some(e) = self.eps.values().iter().find(|e| e.abs() > 10.0) {
            return Err(AxisError(format!("eps = {e} is outside |eps| <= 10 (the series are in small eps)")));
        }
        if let Some(v) = self.v0.values().iter().find(|v| v.abs() > 1e6) {
            return Err(AxisError(format!("v0 = {v} is outside |v0| <= 1e6")));
        }
        if self.rows() > MAX_ROWS {
            return Err(AxisError(format!("{} rows is more than the {MAX_ROWS} one sweep may write", self.rows())));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_refuse_what_is_not_a_grid() {
        assert_eq!(Axis::parse("0.1").unwrap().values(), &[0.1]);
        assert_eq!(Axis::parse("0.1, 0.3").unwrap().values(), &[0.1, 0.3]);
        assert_eq!(Axis::parse("0:1:5").unwrap().values(), &[0.0, 0.25, 0.5, 0.75, 1.0]);
        for bad in ["", "a", "0:1", "0:1:x", "0:1:0", "inf", "1:2:3:4", "nan"] {
            assert!(Axis::parse(bad).is_err(), "{bad}");
        }
    }
}
