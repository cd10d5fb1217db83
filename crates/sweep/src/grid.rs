//! The grid: one axis per swept quantity, its rows the Cartesian product.

use std::fmt;
use twistcar_numeric::output::message_number;

/// Most rows one sweep may produce (a 10⁸-row sweep is 6 GB of CSV: say so before starting).
pub const MAX_ROWS: usize = 100_000_000;

/// Most simulated time one sweep of simulations may integrate (runs × the largest t): about
/// 15 s of the default vehicle's runs and 100 s of a model file's on this 2-core machine
/// (docs/performance.md: 10⁴ runs to t = 20 in about 5 s; 400 sleigh runs to t = 20 in 1.6 s).
pub const MAX_SIMULATED_TIME: f64 = 5e5;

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

    /// The value of largest magnitude (0 for none), from a range's ends without forming it.
    pub fn largest_magnitude(&self) -> f64 {
        let pick = |a: f64, b: f64| if b.abs() > a.abs() { b } else { a };
        match &self.0 {
            Values::List(v) => v.iter().copied().fold(0.0, pick),
            Values::Range { start, end, .. } => pick(*start, *end),
        }
    }
}

/// Every combination of the named axes' values, then ε, then t (the first axis slowest): the
/// rows of a sweep. The axes are the caller's (a model's parameters and speed, say); their
/// domains too, since only the caller knows the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// (name, values) of each swept parameter (and speed), in column order.
    pub axes: Vec<(String, Axis)>,
    /// The input amplitude ε.
    pub eps: Axis,
    /// The times t ≥ 0.
    pub t: Axis,
}

impl Grid {
    /// How many points of the named axes there are.
    pub fn point_count(&self) -> usize {
        self.axes.iter().fold(1usize, |n, (_, a)| n.saturating_mul(a.len()))
    }

    /// Point `i` (`i < point_count()`), the first axis slowest.
    pub fn point(&self, mut i: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.axes.len()];
        for (slot, (_, axis)) in out.iter_mut().zip(&self.axes).rev() {
            *slot = axis.value(i % axis.len());
            i /= axis.len();
        }
        out
    }

    /// Rows the sweep produces.
    pub fn rows(&self) -> usize {
        self.point_count().saturating_mul(self.eps.len()).saturating_mul(self.t.len())
    }

    /// Checks what costs nothing to check: every axis nonempty, at most [`MAX_ROWS`] rows (before
    /// any check that reads every value).
    pub fn check_size(&self) -> Result<(), AxisError> {
        let named = self.axes.iter().map(|(n, a)| (n.as_str(), a));
        for (name, axis) in named.chain([("eps", &self.eps), ("t", &self.t)]) {
            if axis.is_empty() {
                return Err(AxisError(format!("{name}: no values")));
            }
        }
        if self.rows() > MAX_ROWS {
            return Err(AxisError(format!("{} rows is more than the {MAX_ROWS} one sweep may write", self.rows())));
        }
        Ok(())
    }

    /// [`Grid::check_size`], then the ranges every sweep has: 0 ≤ t ≤ 10⁶, |ε| ≤ 10.
    pub fn check(&self) -> Result<(), AxisError> {
        self.check_size()?;
        if let Some(t) = self.t.iter().find(|t| !(0.0..=1e6).contains(t)) {
            return Err(AxisError(format!("t = {} is outside 0 <= t <= 1e6", message_number(t))));
        }
        if let Some(e) = self.eps.iter().find(|&e| e.abs() > 10.0) {
            return Err(AxisError(format!(
                "eps = {} is outside |eps| <= 10 (the series are in small eps)",
                message_number(e)
            )));
        }
        Ok(())
    }

    /// For simulations of `points` of the grid's points (one run per point and ε, to the largest
    /// t; a shard's points, so that a grid cut into shards runs): at most [`MAX_SIMULATED_TIME`]
    /// of simulated time, before any run starts.
    pub fn check_simulated_time(&self, points: usize) -> Result<(), AxisError> {
        let runs = points.saturating_mul(self.eps.len());
        let t_max = self.t.iter().fold(0.0f64, f64::max);
        let total = runs as f64 * t_max;
        if total > MAX_SIMULATED_TIME {
            return Err(AxisError(format!(
                "{runs} simulation{} to t = {} integrate {} units of time, more than the {} one sweep may: give fewer \
                 points or amplitudes, or a shorter --t",
                if runs == 1 { "" } else { "s" },
                message_number(t_max),
                message_number(total),
                message_number(MAX_SIMULATED_TIME)
            )));
        }
        Ok(())
    }

    /// The columns: the axes' names, eps, t, then `quantities`.
    pub fn columns(&self, quantities: &[String]) -> Vec<String> {
        let fixed = self.axes.iter().map(|(n, _)| n.clone()).chain(["eps".to_string(), "t".to_string()]);
        fixed.chain(quantities.iter().cloned()).collect()
    }

    /// `name=value, ...` of a point, for messages.
    pub fn point_text(&self, p: &[f64]) -> String {
        self.axes.iter().zip(p).map(|((n, _), v)| format!("{n}={v}")).collect::<Vec<_>>().join(", ")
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
    fn simulations_are_bounded_by_their_simulated_time_per_shard() {
        let grid = Grid {
            axes: vec![("a".into(), Axis::parse("0.1:0.5:40").unwrap())],
            eps: Axis::list(vec![0.1]),
            t: Axis::parse("0:20000:3").unwrap(),
        };
        // 40 runs to t = 20000: 8e5 units, past the budget; half of them (one shard of two) is not.
        let e = grid.check_simulated_time(40).unwrap_err().to_string();
        assert!(
            e.starts_with("40 simulations to t = 20000 integrate 800000 units of time, more than the 500000"),
            "{e}"
        );
        assert!(grid.check_simulated_time(20).is_ok());
        assert!(grid.check_simulated_time(25).is_ok() && grid.check_simulated_time(26).is_err(), "the bound is 5e5");
    }

    #[test]
    fn a_huge_range_is_refused_by_the_grid_before_anything_is_formed() {
        let one = || Axis::list(vec![0.5]);
        let grid = Grid {
            axes: vec![("a".into(), Axis::parse("0.1:0.5:1000000000000").unwrap()), ("b".into(), one())],
            eps: one(),
            t: Axis::parse("0:1:2").unwrap(),
        };
        assert_eq!(grid.rows(), 2_000_000_000_000);
        let e = grid.check().unwrap_err().to_string();
        assert!(e.contains("2000000000000 rows is more than"), "{e}");
        // Points are read by index, the first axis slowest.
        let g = Grid {
            axes: vec![("a".into(), Axis::parse("0.1:0.3:3").unwrap()), ("b".into(), Axis::list(vec![0.5, 0.7]))],
            eps: one(),
            t: one(),
        };
        let points: Vec<Vec<f64>> = (0..g.point_count()).map(|i| g.point(i)).collect();
        assert_eq!(points.len(), 6);
        assert_eq!(points[3], [g.axes[0].1.value(1), 0.7]);
        assert_eq!(points[5], [0.3, 0.7]);
        assert_eq!(g.point_text(&points[5]), "a=0.3, b=0.7");
    }

    #[test]
    fn every_sweep_keeps_t_and_eps_in_range_and_no_axis_empty() {
        let grid = |eps: Vec<f64>, t: Vec<f64>| Grid {
            axes: vec![("a".into(), Axis::list(vec![1.0]))],
            eps: Axis::list(eps),
            t: Axis::list(t),
        };
        assert!(grid(vec![0.1], vec![0.0, 1e6]).check().is_ok());
        assert_eq!(grid(vec![0.1], vec![-1.0]).check().unwrap_err().0, "t = -1 is outside 0 <= t <= 1e6");
        assert!(grid(vec![11.0], vec![1.0]).check().unwrap_err().0.starts_with("eps = 11 is outside"));
        assert_eq!(grid(vec![], vec![1.0]).check_size().unwrap_err().0, "eps: no values");
    }
}
