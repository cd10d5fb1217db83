//! The parallel run: parameter points (series) or simulations spread over the cores.

use crate::grid::Grid;
use crate::output::RowWriter;
use crate::source::{SimulatedInput, Source};
use rayon::prelude::*;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use twistcar_numeric::simulate_samples;
use twistcar_verify::{angle_spec, torque_spec, TorqueStart};

/// One row: where in the grid, and the motion there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// α.
    pub alpha: f64,
    /// β.
    pub beta: f64,
    /// v0.
    pub v0: f64,
    /// ε.
    pub eps: f64,
    /// t.
    pub t: f64,
    /// Body-frame forward speed of **p**.
    pub vx: f64,
    /// Body-frame lateral speed of **p**.
    pub vy: f64,
    /// Body angle θ.
    pub theta: f64,
    /// Steering angle φ − φ0.
    pub phi: f64,
}

/// Why a sweep stopped: a bad grid, or a point where the solution or the simulation fails.
#[derive(Clone, Debug, PartialEq)]
pub enum SweepError {
    /// The grid is not one this source can sweep.
    Grid(String),
    /// The generated solution is not defined at a point (a denominator factor vanishes).
    Domain {
        /// (α, β, v0).
        point: [f64; 3],
        /// The module's message.
        message: String,
    },
    /// A model's point could not be evaluated (named `name=value,...`).
    ModelPoint {
        /// The point.
        point: String,
        /// Why.
        message: String,
    },
    /// The rows could not be written.
    Output(String),
    /// A simulation failed.
    Simulation {
        /// (α, β, v0, ε).
        run: [f64; 4],
        /// The simulator's message.
        message: String,
    },
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Grid(m) => f.write_str(m),
            Self::Output(m) => write!(f, "cannot write the rows: {m}"),
            Self::ModelPoint { point, message } => write!(f, "at {point}: {message}"),
            Self::Domain { point: [a, b, v], message } => write!(f, "at alpha={a}, beta={b}, v0={v}: {message}"),
            Self::Simulation { run: [a, b, v, e], message } => {
                write!(f, "simulation at alpha={a}, beta={b}, v0={v}, eps={e}: {message}")
            }
        }
    }
}

impl std::error::Error for SweepError {}

/// Most times one simulation of a sweep is sampled at (as `simulate`'s largest grid).
pub const MAX_SIMULATED_TIMES: usize = 1_000_001;

/// Rows held in memory at once: a sweep is evaluated and written in blocks of about this many.
const BLOCK_ROWS: usize = 1 << 20;

/// Evaluates `source` on every row of `grid` on all cores, rows in grid order (α slowest, t
/// fastest), into memory. `progress(done, total)` is called as work units finish (rows for a
/// series, runs for simulations), from any thread.
pub fn sweep(source: &Source, grid: &Grid, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<Row>, SweepError> {
    struct Collect(Vec<Row>);
    impl RowWriter for Collect {
        fn rows(&mut self, rows: &[Row]) -> std::io::Result<()> {
            self.0.extend_from_slice(rows);
            Ok(())
        }
        fn finish(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let mut all = Collect(Vec::with_capacity(grid.rows().min(BLOCK_ROWS)));
    sweep_into(source, grid, progress, &mut all)?;
    Ok(all.0)
}

/// [`sweep`] handing the rows to `writer` block by block as they are computed (about
/// 10⁶ rows in memory at a time, whatever the grid's size), then finishing it.
pub fn sweep_into(
    source: &Source,
    grid: &Grid,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn RowWriter,
) -> Result<(), SweepError> {
    sweep_blocks(source, grid, progress, writer, BLOCK_ROWS)
}

/// [`sweep_into`] in blocks of about `block_rows` rows.
fn sweep_blocks(
    source: &Source,
    grid: &Grid,
    progress: &(dyn Fn(usize, usize) + Sync),
    writer: &mut dyn RowWriter,
    block_rows: usize,
) -> Result<(), SweepError> {
    grid.check().map_err(|e| SweepError::Grid(e.0))?;
    let output = |e: std::io::Error| SweepError::Output(e.to_string());
    let row = |[alpha, beta, v0]: [f64; 3], eps: f64, t: f64, [vx, vy, theta, phi]: [f64; 4]| Row {
        alpha,
        beta,
        v0,
        eps,
        t,
        vx,
        vy,
        theta,
        phi,
    };
    // Rows are read by index (point slowest, then eps, then t), so no axis, point list or block
    // larger than `block_rows` rows is ever formed.
    let (n_eps, n_t) = (grid.eps.len(), grid.t.len());
    match source {
        Source::Series(solution) => {
            let (total, per_point) = (grid.rows(), n_eps * n_t);
            let mut first = 0;
            while first < total {
                let end = (first + block_rows.max(1)).min(total);
                // Each point's coefficients once per block it touches.
                let p0 = first / per_point;
                let evaluators = (p0..=(end - 1) / per_point)
                    .into_par_iter()
                    .map(|i| {
                        let p = grid.point(i);
                        solution.at(p).map(|f| (p, f)).map_err(|message| SweepError::Domain { point: p, message })
                    })
                    .collect::<Result<Vec<_>, SweepError>>()?;
                let rows: Vec<Row> = (first..end)
                    .into_par_iter()
                    .map(|r| {
                        let ((p, f), j) = (&evaluators[r / per_point - p0], r % per_point);
                        let (e, t) = (grid.eps.value(j / n_t), grid.t.value(j % n_t));
                        row(*p, e, t, f(e, t))
                    })
                    .collect();
                writer.rows(&rows).map_err(output)?;
                progress(end, total);
                first = end;
            }
        }
        Source::Simulation { input, options } => {
            if n_t > MAX_SIMULATED_TIMES {
                return Err(SweepError::Grid(format!(
                    "t: {n_t} times per simulation is more than the {MAX_SIMULATED_TIMES} a sweep samples; use fewer"
                )));
            }
            let times: Vec<f64> = grid.t.iter().collect();
            let t_end = times.iter().copied().fold(0.0, f64::max);
            if t_end <= 0.0 {
                return Err(SweepError::Grid("a simulation needs some t > 0".into()));
            }
            let total = grid.point_count() * n_eps;
            let done = AtomicUsize::new(0);
            let per_block = (block_rows / n_t).max(1);
            for first in (0..total).step_by(per_block) {
                let blocks: Vec<Vec<Row>> = (first..(first + per_block).min(total))
                    .into_par_iter()
                    .map(|k| {
                        let (p, e) = (grid.point(k / n_eps), grid.eps.value(k % n_eps));
                        let [a, b, v0] = p;
                        let (spec, phi0) = match *input {
                            SimulatedInput::Angle(c) => (angle_spec(c, p, e, t_end, options.clone()), c.phi0()),
                            SimulatedInput::Torque(c) => (
                                torque_spec(c, [a, b], e, t_end, TorqueStart::from_rest(c, a, v0), options.clone()),
                                c.phi0(),
                            ),
                        };
                        let fail = |message: String| SweepError::Simulation { run: [a, b, v0, e], message };
                        let run =
                            simulate_samples(&spec, &[&times], &mut |_| {}).map_err(|err| fail(err.to_string()))?;
                        let out = run.samples[0]
                            .iter()
                            .zip(&times)
                            .map(|(s, &t)| row(p, e, t, [s.vx, s.vy, s.theta, s.phi - phi0]))
                            .collect();
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                        Ok(out)
                    })
                    .collect::<Result<_, SweepError>>()?;
                writer.rows(&blocks.concat()).map_err(output)?;
            }
        }
    }
    writer.finish().map_err(output)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Axis, Solution};

    struct Blocks(Vec<usize>, Vec<Row>, bool);
    impl RowWriter for Blocks {
        fn rows(&mut self, rows: &[Row]) -> std::io::Result<()> {
            self.0.push(rows.len());
            self.1.extend_from_slice(rows);
            Ok(())
        }
        fn finish(&mut self) -> std::io::Result<()> {
            self.2 = true;
            Ok(())
        }
    }

    #[test]
    fn blocks_keep_the_grid_order_and_bound_what_is_held() {
        let grid = Grid {
            alpha: Axis::range(0.1, 0.4, 4).unwrap(),
            beta: Axis::list(vec![0.5, 0.7]),
            v0: Axis::list(vec![1.0]),
            eps: Axis::list(vec![0.1, 0.2]),
            t: Axis::range(0.0, 3.0, 4).unwrap(),
        };
        let source = Source::Series(Solution::AngleTwistcar);
        let whole = sweep(&source, &grid, &|_, _| {}).unwrap();
        let mut blocks = Blocks(Vec::new(), Vec::new(), false);
        sweep_blocks(&source, &grid, &|_, _| {}, &mut blocks, 20).unwrap();
        // 64 rows in blocks of 20 (a point's 8 rows may straddle two blocks).
        assert_eq!(blocks.0, vec![20, 20, 20, 4]);
        assert!(blocks.2, "finished");
        assert_eq!(blocks.1, whole);
        // Grid order: alpha slowest, t fastest.
        assert_eq!((whole[0].alpha, whole[0].beta, whole[0].eps, whole[0].t), (0.1, 0.5, 0.1, 0.0));
        assert_eq!((whole[1].t, whole[4].eps, whole[8].beta, whole[16].alpha), (1.0, 0.2, 0.7, 0.2));
        // One point's rows larger than a block: still blocks of at most 20 rows, same rows.
        let long = Grid { t: Axis::range(0.0, 3.0, 50).unwrap(), ..grid };
        let mut blocks = Blocks(Vec::new(), Vec::new(), false);
        sweep_blocks(&source, &long, &|_, _| {}, &mut blocks, 20).unwrap();
        assert!(blocks.0.iter().all(|&n| n <= 20) && blocks.0.iter().sum::<usize>() == 800, "{:?}", blocks.0);
        assert_eq!(blocks.1, sweep(&source, &long, &|_, _| {}).unwrap());
    }
}
