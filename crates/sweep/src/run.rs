//! The parallel run: points (series) or runs (simulations) spread over the cores, rows formed
//! by index and handed on in blocks.

use crate::grid::{AxisError, Grid};
use crate::output::TableWriter;
use crate::series_range::{last_term_fractions, RangeExcess, SERIES_RANGE_TOLERANCE};
use crate::source::{Source, SourceError};
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most times one simulation of a sweep is sampled at (as `simulate`'s largest grid).
pub const MAX_SIMULATED_TIMES: usize = 1_000_001;

/// Rows held in memory at once: a sweep is evaluated and written in blocks of about this many.
const BLOCK_ROWS: usize = 1 << 20;

/// Shard `index` of `count` (1-based, as `--shard K/N`): the points of the grid cut into `count`
/// contiguous runs of nearly equal size, each point's rows whole, so that the shards' rows in
/// order are the whole sweep's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which, 1 ≤ index ≤ count.
    pub index: usize,
    /// Of how many.
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const WHOLE: Self = Self { index: 1, count: 1 };

    /// Parses `K/N` (1 ≤ K ≤ N).
    pub fn parse(text: &str) -> Result<Self, AxisError> {
        let bad = || AxisError(format!("'{text}': give K/N with 1 <= K <= N, e.g. 3/8"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Whether this is the first shard (the one a CSV header belongs to).
    pub fn is_first(self) -> bool {
        self.index == 1
    }

    /// Its points among `points` (those of a grid): [⌊(K−1)P/N⌋, ⌊KP/N⌋).
    pub fn points(self, points: usize) -> std::ops::Range<usize> {
        let cut = |k: usize| ((k as u128 * points as u128) / self.count as u128) as usize;
        cut(self.index - 1)..cut(self.index)
    }
}

/// Why a sweep stopped: a bad grid, a point or run its source could not evaluate, or output
/// that could not be written.
#[derive(Debug)]
pub enum SweepError {
    /// The grid is not one this source can sweep.
    Grid(AxisError),
    /// The source could not evaluate a point (a denominator factor vanishes there, say).
    Point {
        /// The point, `name=value, ...`.
        point: String,
        /// The source's error.
        source: SourceError,
    },
    /// A run (a simulation) failed.
    Run {
        /// The point, `name=value, ...`.
        point: String,
        /// Its amplitude.
        eps: f64,
        /// The source's error.
        source: SourceError,
    },
    /// The rows could not be written.
    Output(std::io::Error),
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Grid(e) => write!(f, "{e}"),
            Self::Output(e) => write!(f, "cannot write the rows: {e}"),
            Self::Point { point, source } => write!(f, "at {point}: {source}"),
            Self::Run { point, eps, source } => write!(f, "simulation at {point}, eps={eps}: {source}"),
        }
    }
}

impl std::error::Error for SweepError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Grid(e) => Some(e),
            Self::Output(e) => Some(e),
            Self::Point { source, .. } | Self::Run { source, .. } => Some(source.as_ref()),
        }
    }
}

/// What a finished sweep found besides its rows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepReport {
    /// For a [`Source::Truncated`] series: the worst place it was out of its range (the last
    /// order's term more than [`SERIES_RANGE_TOLERANCE`] of its terms), if any.
    pub out_of_range: Option<RangeExcess>,
}

/// Evaluates `source` on every row of `grid` on all cores, rows in grid order (the first axis
/// slowest, t fastest), into memory. `progress(done, total)` is called as work units finish
/// (rows for a series, runs for simulations), from any thread.
pub fn sweep(
    grid: &Grid,
    source: Source<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Vec<f64>>, SweepError> {
    struct Collect(Vec<Vec<f64>>);
    impl TableWriter for Collect {
        fn rows(&mut self, rows: &[Vec<f64>]) -> std::io::Result<()> {
            self.0.extend_from_slice(rows);
            Ok(())
        }
        fn finish(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let mut all = Collect(Vec::with_capacity(grid.rows().min(BLOCK_ROWS)));
    sweep_into(grid, source, progress, &mut all)?;
    Ok(all.0)
}

/// [`sweep`] handing the rows to `writer` block by block as they are computed (about 10⁶ rows
/// in memory at a time, whatever the grid's size), then finishing it. Each row: the point's
/// values, ε, t, then what the source gives.
pub fn sweep_into(
    grid: &Grid,
    source: Source<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn TableWriter,
) -> Result<SweepReport, SweepError> {
    sweep_blocks(grid, Shard::WHOLE, source, progress, writer, BLOCK_ROWS)
}

/// [`sweep_into`] of one shard's rows only (its points' rows, in grid order).
pub fn sweep_shard_into(
    grid: &Grid,
    shard: Shard,
    source: Source<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn TableWriter,
) -> Result<SweepReport, SweepError> {
    sweep_blocks(grid, shard, source, progress, writer, BLOCK_ROWS)
}

/// [`sweep_shard_into`] in blocks of about `block_rows` rows.
fn sweep_blocks(
    grid: &Grid,
    shard: Shard,
    source: Source<'_>,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn TableWriter,
    block_rows: usize,
) -> Result<SweepReport, SweepError> {
    grid.check().map_err(SweepError::Grid)?;
    let points = shard.points(grid.point_count());
    if let Source::Simulation(_) = source {
        grid.check_simulated_time(points.len()).map_err(SweepError::Grid)?;
    }
    let output = SweepError::Output;
    // Rows are read by index (point slowest, then eps, then t), so no axis, point list or block
    // larger than `block_rows` rows is ever formed.
    let (n_eps, n_t) = (grid.eps.len(), grid.t.len());
    let row = |p: &[f64], e: f64, t: f64, values: &[f64]| -> Vec<f64> {
        p.iter().copied().chain([e, t]).chain(values.iter().copied()).collect()
    };
    let mut report = SweepReport::default();
    match source {
        Source::Series(at) | Source::Truncated { at, .. } => {
            let order = match source {
                Source::Truncated { order, .. } => Some(order),
                _ => None,
            };
            // Where the series are least likely to hold: the largest |eps| and t.
            let (far_eps, far_t) = (grid.eps.largest_magnitude(), grid.t.largest_magnitude());
            let per_point = n_eps * n_t;
            let (mut first, total) = (points.start * per_point, points.end * per_point);
            while first < total {
                let end = (first + block_rows.max(1)).min(total);
                // Each point's evaluator once per block it touches.
                let p0 = first / per_point;
                let evaluators = (p0..=(end - 1) / per_point)
                    .into_par_iter()
                    .map(|i| {
                        let p = grid.point(i);
                        let f = at(&p).map_err(|source| SweepError::Point { point: grid.point_text(&p), source })?;
                        Ok((p, f))
                    })
                    .collect::<Vec<_>>();
                let evaluators = first_error(evaluators)?;
                if let Some(order) = order {
                    let firsts = p0.max(first.div_ceil(per_point))..=(end - 1) / per_point;
                    let worst = evaluators[firsts.start() - p0..=firsts.end() - p0]
                        .par_iter()
                        .filter_map(|(p, f)| {
                            let fractions = last_term_fractions(f, order, far_eps, far_t);
                            let (quantity, fraction) =
                                fractions
                                    .into_iter()
                                    .enumerate()
                                    .fold((0, 0.0), |w, (q, x)| if x > w.1 { (q, x) } else { w });
                            (fraction > SERIES_RANGE_TOLERANCE).then(|| RangeExcess {
                                order,
                                point: p.clone(),
                                eps: far_eps,
                                t: far_t,
                                quantity,
                                fraction,
                            })
                        })
                        .reduce_with(|a, b| if b.fraction > a.fraction { b } else { a });
                    if let Some(w) = worst {
                        if report.out_of_range.as_ref().is_none_or(|r| w.fraction > r.fraction) {
                            report.out_of_range = Some(w);
                        }
                    }
                }
                let rows: Vec<Vec<f64>> = (first..end)
                    .into_par_iter()
                    .map(|r| {
                        let ((p, f), j) = (&evaluators[r / per_point - p0], r % per_point);
                        let (e, t) = (grid.eps.value(j / n_t), grid.t.value(j % n_t));
                        row(p, e, t, &f(e, t))
                    })
                    .collect();
                writer.rows(&rows).map_err(output)?;
                progress(end - points.start * per_point, total - points.start * per_point);
                first = end;
            }
        }
        Source::Simulation(run) => {
            if n_t > MAX_SIMULATED_TIMES {
                return Err(SweepError::Grid(AxisError(format!(
                    "t: {n_t} times per simulation is more than the {MAX_SIMULATED_TIMES} a sweep samples; use fewer"
                ))));
            }
            let times: Vec<f64> = grid.t.iter().collect();
            if times.iter().copied().fold(0.0, f64::max) <= 0.0 {
                return Err(SweepError::Grid(AxisError("a simulation needs some t > 0".into())));
            }
            let (runs, total) = (points.start * n_eps..points.end * n_eps, points.len() * n_eps);
            let done = AtomicUsize::new(0);
            let per_block = (block_rows / n_t).max(1);
            for first in runs.clone().step_by(per_block) {
                let blocks: Vec<Result<Vec<Vec<f64>>, SweepError>> = (first..(first + per_block).min(runs.end))
                    .into_par_iter()
                    .map(|k| {
                        let (p, e) = (grid.point(k / n_eps), grid.eps.value(k % n_eps));
                        let fail = |source: SourceError| SweepError::Run { point: grid.point_text(&p), eps: e, source };
                        let samples = run(&p, e, &times).map_err(fail)?;
                        if samples.len() != times.len() {
                            let n = samples.len();
                            return Err(fail(format!("{n} samples for {} times", times.len()).into()));
                        }
                        let out = samples.iter().zip(&times).map(|(s, &t)| row(&p, e, t, s)).collect();
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                        Ok(out)
                    })
                    .collect::<Vec<_>>();
                writer.rows(&first_error(blocks)?.concat()).map_err(output)?;
            }
        }
    }
    if let Some(excess) = &report.out_of_range {
        writer.out_of_range(excess).map_err(output)?;
    }
    writer.finish().map_err(output)?;
    Ok(report)
}

/// The values, or the error of the first failure in grid order (rayon's own collection into a
/// `Result` returns any one of them: the message would change from run to run).
fn first_error<T>(results: Vec<Result<T, SweepError>>) -> Result<Vec<T>, SweepError> {
    results.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::PointEvaluator;
    use crate::Axis;

    struct Blocks(Vec<usize>, Vec<Vec<f64>>, bool);
    impl TableWriter for Blocks {
        fn rows(&mut self, rows: &[Vec<f64>]) -> std::io::Result<()> {
            self.0.push(rows.len());
            self.1.extend_from_slice(rows);
            Ok(())
        }
        fn finish(&mut self) -> std::io::Result<()> {
            self.2 = true;
            Ok(())
        }
    }

    fn sum(p: &[f64]) -> Result<PointEvaluator, SourceError> {
        let s: f64 = p.iter().sum();
        Ok(Box::new(move |e, t| vec![s + e + t]))
    }

    #[test]
    fn rows_come_in_grid_order_with_the_points_values_first() {
        let grid = Grid {
            axes: vec![("a".into(), Axis::list(vec![1.0, 2.0])), ("b".into(), Axis::range(0.0, 1.0, 3).unwrap())],
            eps: Axis::list(vec![0.1]),
            t: Axis::list(vec![0.0, 5.0]),
        };
        assert_eq!(grid.point_count(), 6);
        assert_eq!(grid.point(4), [2.0, 0.5]);
        let mut out = Blocks(Vec::new(), Vec::new(), false);
        sweep_into(&grid, Source::Series(&sum), &|_, _| {}, &mut out).unwrap();
        assert!(out.2);
        assert_eq!(out.1.len(), 12);
        assert_eq!(out.1[9], [2.0, 0.5, 0.1, 5.0, 7.6]);
        assert_eq!(grid.columns(&["q".into()]), ["a", "b", "eps", "t", "q"]);
        let refused =
            |p: &[f64]| -> Result<PointEvaluator, SourceError> { Err(format!("no value at {}", p[0]).into()) };
        let e = sweep_into(&grid, Source::Series(&refused), &|_, _| {}, &mut Blocks(Vec::new(), Vec::new(), false))
            .unwrap_err();
        assert_eq!(e.to_string(), "at a=1, b=0: no value at 1");
        assert_eq!(std::error::Error::source(&e).map(|s| s.to_string()).as_deref(), Some("no value at 1"));
    }

    #[test]
    fn a_truncated_series_reports_where_it_leaves_its_range_and_json_records_it() {
        // x = 1 + eps t + (a eps t)^2 through eps^2: out of range where a eps t is large.
        let series = |p: &[f64]| -> Result<PointEvaluator, SourceError> {
            let a = p[0];
            Ok(Box::new(move |e, t| vec![1.0 + e * t + (a * e * t).powi(2)]))
        };
        let grid = |t_end: f64| Grid {
            axes: vec![("a".into(), Axis::list(vec![0.5, 3.0, 2.0]))],
            eps: Axis::list(vec![0.01, -0.1]),
            t: Axis::range(0.0, t_end, 3).unwrap(),
        };
        let truncated = Source::Truncated { at: &series, order: 2 };
        let mut out = Blocks(Vec::new(), Vec::new(), false);
        let report = sweep_blocks(&grid(100.0), Shard::WHOLE, truncated, &|_, _| {}, &mut out, 4).unwrap();
        let worst = report.out_of_range.expect("out of range at a = 3, eps = -0.1, t = 100");
        assert_eq!((worst.point.as_slice(), worst.eps, worst.t, worst.quantity), ([3.0].as_slice(), -0.1, 100.0, 0));
        assert!((worst.fraction - 900.0 / 911.0).abs() < 1e-12, "{}", worst.fraction);
        // The same rows as an unchecked series; in range on a short grid; no check for Series.
        assert_eq!(out.1, sweep(&grid(100.0), Source::Series(&series), &|_, _| {}).unwrap());
        let mut out = Blocks(Vec::new(), Vec::new(), false);
        assert_eq!(
            sweep_blocks(&grid(0.01), Shard::WHOLE, truncated, &|_, _| {}, &mut out, 4).unwrap().out_of_range,
            None
        );
        let mut out = Blocks(Vec::new(), Vec::new(), false);
        let unchecked = sweep_blocks(&grid(100.0), Shard::WHOLE, Source::Series(&series), &|_, _| {}, &mut out, 4);
        assert_eq!(unchecked.unwrap().out_of_range, None);
        // JSON: the field after the rows, names from the columns.
        let columns: Vec<String> = ["a", "eps", "t", "x"].map(String::from).to_vec();
        let mut text = Vec::new();
        let mut json = crate::TableJson::new(&mut text, "test", &columns).unwrap();
        sweep_blocks(&grid(100.0), Shard::WHOLE, truncated, &|_, _| {}, &mut json, 4).unwrap();
        let text = String::from_utf8(text).unwrap();
        let field = "], \"series_out_of_range\": {\"order\": 2, \"tolerance\": 0.1, \"at\": {\"a\": 3.0, \"eps\": -0.1, \"t\": 100.0}, \"quantity\": \"x\", \"last_term_fraction\": ";
        let (_, fraction) = text.split_once(field).unwrap_or_else(|| panic!("{text}"));
        let fraction: f64 = fraction.trim_end().trim_end_matches('}').parse().unwrap();
        assert!((fraction - 900.0 / 911.0).abs() < 1e-12 && text.ends_with("}}\n"), "{text}");
    }

    #[test]
    fn blocks_keep_the_grid_order_and_bound_what_is_held() {
        let grid = Grid {
            axes: vec![
                ("a".into(), Axis::range(0.1, 0.4, 4).unwrap()),
                ("b".into(), Axis::list(vec![0.5, 0.7])),
                ("c".into(), Axis::list(vec![1.0])),
            ],
            eps: Axis::list(vec![0.1, 0.2]),
            t: Axis::range(0.0, 3.0, 4).unwrap(),
        };
        let whole = sweep(&grid, Source::Series(&sum), &|_, _| {}).unwrap();
        let mut blocks = Blocks(Vec::new(), Vec::new(), false);
        sweep_blocks(&grid, Shard::WHOLE, Source::Series(&sum), &|_, _| {}, &mut blocks, 20).unwrap();
        // 64 rows in blocks of 20 (a point's 8 rows may straddle two blocks).
        assert_eq!(blocks.0, vec![20, 20, 20, 4]);
        assert!(blocks.2, "finished");
        assert_eq!(blocks.1, whole);
        // Grid order: the first axis slowest, t fastest.
        assert_eq!(whole[0][..5], [0.1, 0.5, 1.0, 0.1, 0.0]);
        assert_eq!((whole[1][4], whole[4][3], whole[8][1], whole[16][0]), (1.0, 0.2, 0.7, 0.2));
        // One point's rows larger than a block: still blocks of at most 20 rows, same rows.
        let long = Grid { t: Axis::range(0.0, 3.0, 50).unwrap(), ..grid };
        let mut blocks = Blocks(Vec::new(), Vec::new(), false);
        sweep_blocks(&long, Shard::WHOLE, Source::Series(&sum), &|_, _| {}, &mut blocks, 20).unwrap();
        assert!(blocks.0.iter().all(|&n| n <= 20) && blocks.0.iter().sum::<usize>() == 800, "{:?}", blocks.0);
        assert_eq!(blocks.1, sweep(&long, Source::Series(&sum), &|_, _| {}).unwrap());
    }

    #[test]
    fn shards_in_order_are_the_whole_sweep_for_either_source() {
        let grid = Grid {
            axes: vec![("a".into(), Axis::range(0.0, 1.0, 7).unwrap())],
            eps: Axis::list(vec![0.1, 0.2]),
            t: Axis::range(0.0, 2.0, 3).unwrap(),
        };
        let run = |p: &[f64], e: f64, times: &[f64]| -> Result<Vec<Vec<f64>>, SourceError> {
            Ok(times.iter().map(|t| vec![p[0] * e + t]).collect())
        };
        for source in [Source::Series(&sum), Source::Simulation(&run)] {
            let whole = sweep(&grid, source, &|_, _| {}).unwrap();
            for count in [1, 2, 3, 7, 10] {
                let mut parts = Vec::new();
                let mut sizes = Vec::new();
                for index in 1..=count {
                    let mut out = Blocks(Vec::new(), Vec::new(), false);
                    let shard = Shard { index, count };
                    sweep_blocks(&grid, shard, source, &|_, _| {}, &mut out, 4).unwrap();
                    sizes.push(shard.points(7).len());
                    parts.extend(out.1);
                }
                assert_eq!(parts, whole, "{count} shards");
                assert_eq!(sizes.iter().sum::<usize>(), 7);
                assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "{sizes:?}");
            }
        }
        assert_eq!(Shard::parse("3/8"), Ok(Shard { index: 3, count: 8 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn runs_are_sampled_at_every_time_and_a_short_run_is_an_error() {
        let grid = Grid {
            axes: vec![("a".into(), Axis::list(vec![1.0, 2.0]))],
            eps: Axis::list(vec![0.1, 0.2, 0.3]),
            t: Axis::range(0.0, 2.0, 3).unwrap(),
        };
        let run = |p: &[f64], e: f64, times: &[f64]| -> Result<Vec<Vec<f64>>, SourceError> {
            Ok(times.iter().map(|t| vec![p[0] * e * t]).collect())
        };
        let mut blocks = Blocks(Vec::new(), Vec::new(), false);
        let counted = AtomicUsize::new(0);
        let progress = |_: usize, total: usize| {
            assert_eq!(total, 6, "runs, not rows");
            counted.fetch_add(1, Ordering::Relaxed);
        };
        sweep_blocks(&grid, Shard::WHOLE, Source::Simulation(&run), &progress, &mut blocks, 7).unwrap();
        assert_eq!(counted.into_inner(), 6);
        // Two runs of three times per block of at most 7 rows.
        assert_eq!(blocks.0, vec![6, 6, 6]);
        assert_eq!(blocks.1[17], [2.0, 0.3, 2.0, 2.0 * 0.3 * 2.0]);
        let short = |_: &[f64], _: f64, _: &[f64]| -> Result<Vec<Vec<f64>>, SourceError> { Ok(vec![vec![0.0]]) };
        let e = sweep(&grid, Source::Simulation(&short), &|_, _| {}).unwrap_err();
        assert_eq!(e.to_string(), "simulation at a=1, eps=0.1: 1 samples for 3 times");
        let at_zero = Grid { t: Axis::list(vec![0.0]), ..grid };
        assert!(matches!(sweep(&at_zero, Source::Simulation(&run), &|_, _| {}), Err(SweepError::Grid(_))));
    }
}
