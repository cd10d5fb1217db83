//! The grid: one axis per swept quantity, its rows the Cartesian product.

use std::fmt;

/// Most rows one sweep may produce (a 10⁸-row sweep is 6 GB of CSV: say so before starting).
pub const MAX_ROWS: usize = 100_000_000;

/// The values of one swept quantity: a list, or a range kept as its ends and count (so that
/// `0:1:1000000000000` costs nothing before the grid's size is checked).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis(Values);

#[derive(Clone, Debug, PartialEq)]
enum Values {
    List(Vec<f64>),
    Range { start: f64, end: f64, n: usize },
}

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
        Self(Values::List(values))
    }

    /// `n` evenly spaced values from `start` to `end` inclusive (n = 1: `start`).
    pub fn range(start: f64, end: f64, n: usize) -> Result<Self, AxisError> {
        if n == 0 {
            return Err(AxisError("a range needs at least one value".into()));
        }
        if !(start.is_finite() && end.is_finite()) {
            return Err(AxisError(format!("range {start}:{end} is not finite")));
        }
        Ok(Self(Values::Range { start, end, n }))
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
            [single] => Ok(Self::list(single.split(',').map(number).collect::<Result<_, _>>()?)),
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

    /// Value `i` (`i < len()`). A range's is (1 − f) start + f end with f = i/(n − 1): both
    /// ends exact, whatever the rounding in between.
    pub fn value(&self, i: usize) -> f64 {
        match &self.0 {
            Values::List(v) => v[i],
            Values::Range { start, n: 1, .. } => *start,
            Values::Range { start, end, n } => {
                let f = i as f64 / (n - 1) as f64;
                (1.0 - f) * start + f * end
            }
        }
    }

    /// The values in order.
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.value(i))
    }

    /// How many.
    pub fn len(&self) -> usize {
        match &self.0 {
            Values::List(v) => v.len(),
            Values::Range { n, .. } => *n,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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
    /// How many parameter points (α, β, v0) there are.
    pub fn point_count(&self) -> usize {
        self.alpha.len().saturating_mul(self.beta.len()).saturating_mul(self.v0.len())
    }

    /// Parameter point `i` (`i < point_count()`), α slowest.
    pub fn point(&self, i: usize) -> [f64; 3] {
        let (nb, nv) = (self.beta.len(), self.v0.len());
        [self.alpha.value(i / (nb * nv)), self.beta.value(i / nv % nb), self.v0.value(i % nv)]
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
        // The size first: the domain checks below read every value.
        if self.rows() > MAX_ROWS {
            return Err(AxisError(format!("{} rows is more than the {MAX_ROWS} one sweep may write", self.rows())));
        }
        if let Some(a) = self.alpha.iter().find(|&a| !(a > 0.0 && a < 1.0)) {
            return Err(AxisError(format!("alpha = {a} is outside 0 < alpha < 1")));
        }
        if let Some(b) = self.beta.iter().find(|&b| !(b > 0.0 && b <= 1.0)) {
            return Err(AxisError(format!("beta = {b} is outside 0 < beta <= 1")));
        }
        if let Some(t) = self.t.iter().find(|t| !(0.0..=1e6).contains(t)) {
            return Err(AxisError(format!("t = {t} is outside 0 <= t <= 1e6")));
        }
        if let Some(e) = self.eps.iter().find(|&e| e.abs() > 10.0) {
            return Err(AxisError(format!("eps = {e} is outside |eps| <= 10 (the series are in small eps)")));
        }
        if let Some(v) = self.v0.iter().find(|&v| v.abs() > 1e6) {
            return Err(AxisError(format!("v0 = {v} is outside |v0| <= 1e6")));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_refuse_what_is_not_a_grid() {
        let values = |text: &str| Axis::parse(text).unwrap().iter().collect::<Vec<f64>>();
        assert_eq!(values("0.1"), [0.1]);
        assert_eq!(values("0.1, 0.3"), [0.1, 0.3]);
        assert_eq!(values("0:1:5"), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(values("0.3:0.7:1"), [0.3]);
        for bad in ["", "a", "0:1", "0:1:x", "0:1:0", "inf", "1:2:3:4", "nan"] {
            assert!(Axis::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_huge_range_is_refused_by_the_grid_before_anything_is_formed() {
        let one = || Axis::list(vec![0.5]);
        let grid = Grid {
            alpha: Axis::parse("0.1:0.5:1000000000000").unwrap(),
            beta: one(),
            v0: one(),
            eps: one(),
            t: Axis::parse("0:1:2").unwrap(),
        };
        assert_eq!(grid.rows(), 2_000_000_000_000);
        let e = grid.check().unwrap_err().to_string();
        assert!(e.contains("2000000000000 rows is more than"), "{e}");
        // Points are read by index, alpha slowest.
        let g = Grid {
            alpha: Axis::parse("0.1:0.3:3").unwrap(),
            beta: Axis::list(vec![0.5, 0.7]),
            v0: one(),
            eps: one(),
            t: one(),
        };
        let points: Vec<[f64; 3]> = (0..g.point_count()).map(|i| g.point(i)).collect();
        assert_eq!(points.len(), 6);
        assert_eq!(points[3], [g.alpha.value(1), 0.7, 0.5]);
        assert_eq!(points[5], [0.3, 0.7, 0.5]);
    }
}
