//! A model's sweep: named axes over its own parameters and initial speed, then ε and t. What is
//! evaluated at a point is the caller's (an exact expansion at that point, say): this module
//! forms the grid by index, spreads the points over the cores and writes the rows in blocks.

use crate::grid::{Axis, AxisError, MAX_ROWS};
use crate::output::TableWriter;
use crate::run::SweepError;
use rayon::prelude::*;

/// The quantities' values at (ε, t) for one point of a model's grid.
pub type PointEvaluator = Box<dyn Fn(f64, f64) -> Vec<f64> + Send + Sync>;

/// The evaluator of a point (its values in the order of [`ModelGrid::axes`]); a message where
/// the point cannot be evaluated.
pub type PointSource<'a> = dyn Fn(&[f64]) -> Result<PointEvaluator, String> + Sync + 'a;

/// Rows held in memory at once.
const BLOCK_ROWS: usize = 1 << 20;

/// Every combination of the named axes' values, then ε, then t (the first axis slowest).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelGrid {
    /// (name, values) of each swept parameter (and speed), in column order.
    pub axes: Vec<(String, Axis)>,
    /// The input amplitude ε.
    pub eps: Axis,
    /// The times t ≥ 0.
    pub t: Axis,
}

impl ModelGrid {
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

    /// Checks sizes and ranges (every axis nonempty, at most [`MAX_ROWS`] rows, 0 ≤ t ≤ 10⁶,
    /// |ε| ≤ 10); the parameters' own domains are the caller's (it knows the model).
    pub fn check(&self) -> Result<(), AxisError> {
        let named = self.axes.iter().map(|(n, a)| (n.as_str(), a));
        for (name, axis) in named.chain([("eps", &self.eps), ("t", &self.t)]) {
            if axis.is_empty() {
                return Err(AxisError(format!("{name}: no values")));
            }
        }
        if self.rows() > MAX_ROWS {
            return Err(AxisError(format!("{} rows is more than the {MAX_ROWS} one sweep may write", self.rows())));
        }
        if let Some(t) = self.t.iter().find(|t| !(0.0..=1e6).contains(t)) {
            return Err(AxisError(format!("t = {t} is outside 0 <= t <= 1e6")));
        }
        if let Some(e) = self.eps.iter().find(|&e| e.abs() > 10.0) {
            return Err(AxisError(format!("eps = {e} is outside |eps| <= 10 (the series are in small eps)")));
        }
        Ok(())
    }

    /// The columns: the axes' names, eps, t, then `quantities`.
    pub fn columns(&self, quantities: &[String]) -> Vec<String> {
        let fixed = self.axes.iter().map(|(n, _)| n.clone()).chain(["eps".to_string(), "t".to_string()]);
        fixed.chain(quantities.iter().cloned()).collect()
    }
}

/// Evaluates `source` at every point of `grid` on all cores (each point once), then every (ε,
/// t), rows in grid order handed to `writer` block by block. `progress(done, total)` counts rows.
pub fn sweep_model_into(
    grid: &ModelGrid,
    source: &PointSource<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn TableWriter,
) -> Result<(), SweepError> {
    grid.check().map_err(|e| SweepError::Grid(e.0))?;
    let output = |e: std::io::Error| SweepError::Output(e.to_string());
    let (n_eps, n_t) = (grid.eps.len(), grid.t.len());
    let (total, per_point) = (grid.rows(), n_eps * n_t);
    let mut first = 0;
    while first < total {
        let end = (first + BLOCK_ROWS).min(total);
        let p0 = first / per_point;
        let evaluators = (p0..=(end - 1) / per_point)
            .into_par_iter()
            .map(|i| {
                let p = grid.point(i);
                let f =
                    source(&p).map_err(|message| SweepError::ModelPoint { point: point_text(grid, &p), message })?;
                Ok((p, f))
            })
            .collect::<Result<Vec<_>, SweepError>>()?;
        let rows: Vec<Vec<f64>> = (first..end)
            .into_par_iter()
            .map(|r| {
                let ((p, f), j) = (&evaluators[r / per_point - p0], r % per_point);
                let (e, t) = (grid.eps.value(j / n_t), grid.t.value(j % n_t));
                p.iter().copied().chain([e, t]).chain(f(e, t)).collect()
            })
            .collect();
        writer.rows(&rows).map_err(output)?;
        progress(end, total);
        first = end;
    }
    writer.finish().map_err(output)
}

/// `name=value,...` of a point, for messages.
fn point_text(grid: &ModelGrid, p: &[f64]) -> String {
    grid.axes.iter().zip(p).map(|((n, _), v)| format!("{n}={v}")).collect::<Vec<_>>().join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Collect(Vec<Vec<f64>>, bool);
    impl TableWriter for Collect {
        fn rows(&mut self, rows: &[Vec<f64>]) -> std::io::Result<()> {
            self.0.extend_from_slice(rows);
            Ok(())
        }
        fn finish(&mut self) -> std::io::Result<()> {
            self.1 = true;
            Ok(())
        }
    }

    #[test]
    fn rows_come_in_grid_order_with_the_points_values_first() {
        let grid = ModelGrid {
            axes: vec![("a".into(), Axis::list(vec![1.0, 2.0])), ("b".into(), Axis::range(0.0, 1.0, 3).unwrap())],
            eps: Axis::list(vec![0.1]),
            t: Axis::list(vec![0.0, 5.0]),
        };
        assert_eq!(grid.point_count(), 6);
        assert_eq!(grid.point(4), [2.0, 0.5]);
        let source = |p: &[f64]| -> Result<PointEvaluator, String> {
            let (a, b) = (p[0], p[1]);
            Ok(Box::new(move |e, t| vec![a + b + e + t]))
        };
        let mut out = Collect(Vec::new(), false);
        sweep_model_into(&grid, &source, &|_, _| {}, &mut out).unwrap();
        assert!(out.1);
        assert_eq!(out.0.len(), 12);
        assert_eq!(out.0[9], [2.0, 0.5, 0.1, 5.0, 7.6]);
        assert_eq!(grid.columns(&["q".into()]), ["a", "b", "eps", "t", "q"]);
        let refused = |p: &[f64]| -> Result<PointEvaluator, String> { Err(format!("no value at {}", p[0])) };
        let e = sweep_model_into(&grid, &refused, &|_, _| {}, &mut Collect(Vec::new(), false)).unwrap_err();
        assert_eq!(e.to_string(), "at a=1,b=0: no value at 1");
    }
}
