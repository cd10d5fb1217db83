//! What a sweep evaluates, as the caller hands it: a series evaluated at every (ε, t) of a
//! point, or one run (a simulation) per point and amplitude, sampled at every t.

/// Why a source could not evaluate a point or a run: the source's own error, kept whole.
pub type SourceError = Box<dyn std::error::Error + Send + Sync>;

/// The quantities' values at (ε, t) for one point of the grid.
pub type PointEvaluator = Box<dyn Fn(f64, f64) -> Vec<f64> + Send + Sync>;

/// The evaluator of a point (its values in the order of [`crate::Grid::axes`]), formed once per
/// point (an expansion there, a generated module's coefficients).
pub type PointSource<'a> = dyn Fn(&[f64]) -> Result<PointEvaluator, SourceError> + Sync + 'a;

/// One run at a point and an amplitude ε: the quantities at each of the times given (in order).
pub type RunSource<'a> = dyn Fn(&[f64], f64, &[f64]) -> Result<Vec<Vec<f64>>, SourceError> + Sync + 'a;

/// What a sweep evaluates.
#[derive(Clone, Copy)]
pub enum Source<'a> {
    /// A closed form: each point's evaluator once, then every (ε, t); progress counts rows.
    Series(&'a PointSource<'a>),
    /// A series through ε^order, swept as [`Source::Series`], its range checked at each point's
    /// largest |ε| and t ([`crate::series_range`]): the worst place it is out of range is
    /// reported ([`crate::SweepReport`]) and handed to the writer.
    Truncated {
        /// Each point's evaluator.
        at: &'a PointSource<'a>,
        /// The series' order N (a polynomial of degree N in ε).
        order: usize,
    },
    /// A simulation per (point, ε), sampled at every t; progress counts runs.
    Simulation(&'a RunSource<'a>),
}
