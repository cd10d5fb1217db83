//! The comparison itself, for any kind of point: series evaluated exactly at a point against
//! sampled simulations, maximum errors over the window, least-squares slopes, and which orders
//! vanish.

use crate::{ErrorRow, SlopeFit, VerifyError};
use twistcar_algebra::{EpsSeries, PoissonSeries, Rational, Ring};
use twistcar_perturb::RealSeries;

/// The series `s` through ε^`order` at (ε, t), with the basis rates of its exponential factors.
pub fn eval(s: &EpsSeries<PoissonSeries<Rational>>, order: usize, eps: f64, t: f64, rates: &[f64]) -> f64 {
    s.coefficients()
        .iter()
        .take(order + 1)
        .enumerate()
        .map(|(k, c)| c.eval_f64_with_rates(t, rates) * eps.powi(k as i32))
        .sum()
}

/// A series in ε with exact Poisson-series coefficients.
pub type Exact = EpsSeries<PoissonSeries<Rational>>;

/// How far a fitted slope may lie from the predicted order and still agree.
pub const SLOPE_TOLERANCE: f64 = 0.5;

/// One quantity's series at a point, ready for floating point.
#[derive(Clone, Debug)]
pub enum PointQuantity {
    /// Exact Poisson-series coefficients, with the basis rates of their exponential factors.
    Exact(Exact, Vec<f64>),
    /// Where the rates are complex: the real forms, with the collapsed basis rates and ω
    /// ([`twistcar_perturb::ComplexRates`]).
    Real(RealSeries, Vec<f64>, f64),
}

impl PointQuantity {
    /// The series through ε^`order` at (ε, t).
    pub fn value(&self, order: usize, eps: f64, t: f64) -> f64 {
        match self {
            Self::Exact(s, rates) => eval(s, order, eps, t, rates),
            Self::Real(s, rates, omega) => s.eval_f64(order, eps, t, rates, *omega),
        }
    }

    /// The ε^k coefficient at t.
    pub fn order_value(&self, k: usize, t: f64) -> f64 {
        match self {
            Self::Exact(s, rates) => s.coeff(k).eval_f64_with_rates(t, rates),
            Self::Real(s, rates, omega) => s.order_value(k, t, rates, *omega),
        }
    }

    /// Whether the ε^k coefficient vanishes identically.
    pub fn order_is_zero(&self, k: usize) -> bool {
        match self {
            Self::Exact(s, _) => s.coeff(k).is_zero(),
            Self::Real(s, _, _) => s.orders.get(k).is_none_or(Vec::is_empty),
        }
    }
}

/// The series of one parameter point: v_x and θ.
pub struct PointSeries {
    /// The forward speed v_x.
    pub vx: PointQuantity,
    /// The heading θ.
    pub theta: PointQuantity,
}

impl PointSeries {
    /// Exact series with the basis rates μ1, μ2, … of their exponential factors.
    pub fn exact(vx: Exact, theta: Exact, rates: Vec<f64>) -> Self {
        Self { vx: PointQuantity::Exact(vx, rates.clone()), theta: PointQuantity::Exact(theta, rates) }
    }
}

/// (v_x, θ) of a simulation at requested times.
pub type Track = Vec<(f64, f64)>;

/// How a point's simulation at an amplitude is sampled at given times.
pub type TrackFn<'a, P> = dyn Fn(&P, f64, &[f64]) -> Result<Track, VerifyError> + 'a;

/// Errors and fits for every point, order and ε: `series_at` gives a point's series,
/// `track_at` its simulation's (v_x, θ) at an amplitude and the window's times; errors at or
/// below `floor` (the integration's accuracy) are not fitted.
#[allow(clippy::too_many_arguments)]
pub fn compare<P>(
    points: &[P],
    label: &dyn Fn(&P) -> String,
    orders: &[usize],
    eps_list: &[f64],
    t_end: f64,
    floor: f64,
    series_at: &dyn Fn(&P) -> Result<PointSeries, VerifyError>,
    track_at: &TrackFn<'_, P>,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<(Vec<ErrorRow>, Vec<SlopeFit>), VerifyError> {
    let times: Vec<f64> = (0..=400).map(|i| t_end * i as f64 / 400.0).collect();
    let max_order = orders.iter().copied().max().unwrap_or(1);
    let mut rows = Vec::new();
    let mut fits = Vec::new();
    let total = points.len() * eps_list.len();
    let mut done = 0;
    for p in points {
        let ps = series_at(p)?;
        let sims: Vec<Track> = eps_list
            .iter()
            .map(|&eps| {
                let s = track_at(p, eps, &times);
                done += 1;
                progress(done, total);
                s
            })
            .collect::<Result<_, _>>()?;
        for &n in orders {
            let mut errs = (Vec::new(), Vec::new());
            for (sim, &eps) in sims.iter().zip(eps_list) {
                let (mut ex, mut et) = (0.0f64, 0.0f64);
                for (&t, &(vx, theta)) in times.iter().zip(sim) {
                    ex = ex.max((vx - ps.vx.value(n, eps, t)).abs());
                    et = et.max((theta - ps.theta.value(n, eps, t)).abs());
                }
                rows.push(ErrorRow { point: label(p), order: n, eps, error_vx: ex, error_theta: et });
                errs.0.push(ex);
                errs.1.push(et);
            }
            for (quantity, series, err) in [("vx", &ps.vx, &errs.0), ("theta", &ps.theta, &errs.1)] {
                let predicted = (n + 1..=max_order + 2).find(|k| !series.order_is_zero(*k)).unwrap_or(max_order + 3);
                let used: Vec<(f64, f64)> = eps_list
                    .iter()
                    .zip(err.iter())
                    .filter(|(_, e)| **e > floor)
                    .map(|(x, e)| (x.ln(), e.ln()))
                    .collect();
                let fitted = (used.len() >= 2).then(|| {
                    let (x, y): (Vec<f64>, Vec<f64>) = used.iter().copied().unzip();
                    twistcar_numeric::least_squares_slope(&x, &y)
                });
                // Nothing fitted is nothing shown: such a row never agrees.
                let agrees = fitted.is_some_and(|s| (s - predicted as f64).abs() <= SLOPE_TOLERANCE);
                fits.push(SlopeFit {
                    point: label(p),
                    order: n,
                    quantity,
                    predicted,
                    fitted,
                    points_fitted: used.len(),
                    agrees,
                });
            }
        }
    }
    Ok((rows, fits))
}

/// The orders at which v_x, θ vanish in every one of `series` (one pair, symbolic: "identically";
/// one pair per parameter point: "at every point checked"), and why.
pub fn vanishing(
    series: &[(&twistcar_perturb::Series, &twistcar_perturb::Series)],
    scope: &str,
    upto: usize,
    reason: &str,
) -> Vec<String> {
    let orders = |theta: bool| {
        let zero = |s: &(&twistcar_perturb::Series, &twistcar_perturb::Series), k| {
            if theta { s.1 } else { s.0 }.coeff(k).is_zero()
        };
        (0..=upto).filter(|&k| series.iter().all(|s| zero(s, k))).collect::<Vec<_>>()
    };
    vec![
        format!("vx vanishes {scope} at orders {:?}", orders(false)),
        format!("theta vanishes {scope} at orders {:?}", orders(true)),
        reason.to_string(),
    ]
}
