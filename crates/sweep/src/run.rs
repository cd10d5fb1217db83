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
            Self::Domain { point: [a, b, v], message } => write!(f, "at alpha={a}, beta={b}, v0={v}: {message}"),
            Self::Simulation { run: [a, b, v, e], message } => {
                write!(f, "simulation at alpha={a}, beta={b}, v0={v}, eps={e}: {message}")
            }
        }
    }
}

impl std::error::Error for SweepError {}

/// Rows held in memory at once: a sweep is evaluated and written in blocks of about this many.
const BLOCK_ROWS: usize = 1 << 20;

/// Evaluates `source` on every row of `grid` on all cores, rows in grid order (α slowest, t
/// fastest), into memory. `progress(done, total)` is called as work units finish (parameter
/// points for a series, runs for simulations), from any thread.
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
    let mut all = Collect(Vec::with_capacity(grid.rows()));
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
    let done = AtomicUsize::new(0);
    let points = grid.points();
    let (eps, times) = (grid.eps.values(), grid.t.values());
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
    match source {
        Source::Series(solution) => {
            let total = points.len();
            let per_point = eps.len() * times.len();
            for batch in points.chunks((block_rows / per_point).max(1)) {
                let blocks: Vec<Vec<Row>> = batch
                    .par_iter()
                    .map(|&p| {
                        let f = solution.at(p).map_err(|message| SweepError::Domain { point: p, message })?;
                        let mut out = Vec::with_capacity(per_point);
                        for &e in eps {
                            for &t in times {
                                out.push(row(p, e, t, f(e, t)));
                            }
                        }
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                        Ok(out)
                    })
                    .collect::<Result<_, SweepError>>()?;
                writer.rows(&blocks.concat()).map_err(output)?;
            }
        }
        Source::Simulation { input, options } => {
            let t_end = times.iter().copied().fold(0.0, f64::max);
            if t_end <= 0.0 {
                return Err(SweepError::Grid("a simulation needs some t > 0".into()));
            }
            let runs: Vec<([f64; 3], f64)> = points.iter().flat_map(|&p| eps.iter().map(move |&e| (p, e))).collect();
            let total = runs.len();
            for batch in runs.chunks((block_rows / times.len()).max(1)) {
                let blocks: Vec<Vec<Row>> = batch
                    .par_iter()
                    .map(|&(p, e)| {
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
                            simulate_samples(&spec, &[times], &mut |_| {}).map_err(|err| fail(err.to_string()))?;
                        let out = run.samples[0]
                            .iter()
                            .zip(times)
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
        // 8 rows per point, 20 rows per block: 2 points (16 rows) per block, 8 points.
        assert_eq!(blocks.0, vec![16, 16, 16, 16]);
        assert!(blocks.2, "finished");
        assert_eq!(blocks.1, whole);
        // Grid order: alpha slowest, t fastest.
        assert_eq!((whole[0].alpha, whole[0].beta, whole[0].eps, whole[0].t), (0.1, 0.5, 0.1, 0.0));
        assert_eq!((whole[1].t, whole[4].eps, whole[8].beta, whole[16].alpha), (1.0, 0.2, 0.7, 0.2));
    }
}
