//! The default vehicle's sweep sources (`twistcar sweep` without --model): over the paper's
//! (alpha, beta, v0), the checked-in generated modules (twistcar-solutions) as closed forms, and
//! the dedicated simulator started as those series start. The sweep crate runs them as it runs
//! any source.

use twistcar_numeric::IntegratorOptions;
use twistcar_paper_vehicle::simulate_samples;
use twistcar_papercheck::{angle_spec, torque_spec, TorqueStart};
use twistcar_perturb::Configuration;
use twistcar_solutions::{angle_rr, angle_tc, torque_full_tc, torque_tc};
use twistcar_sweep::{Axis, AxisError, Grid, PointEvaluator, SourceError};

/// The columns after the grid's: the motion, then the steering angle's excursion.
pub(crate) const QUANTITIES: [&str; 4] = ["vx", "vy", "theta", "phi"];

/// A generated closed-form solution (a module of `twistcar-solutions`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Solution {
    /// `angle_tc`: φ = ε sin t, φ0 = 0, through ε⁸.
    AngleAtZero,
    /// `angle_rr`: φ = π + ε sin t, through ε⁸.
    AngleAtPi,
    /// `torque_tc`: τ = ε sin t about φ0 = 0, steady solution, through ε⁴.
    TorqueSteady,
    /// `torque_full_tc`: τ = ε sin t from rest at φ0 = 0, transients included, through ε³.
    TorqueFull,
}

impl Solution {
    /// The module's name.
    pub(crate) fn module(self) -> &'static str {
        match self {
            Self::AngleAtZero => "angle_tc",
            Self::AngleAtPi => "angle_rr",
            Self::TorqueSteady => "torque_tc",
            Self::TorqueFull => "torque_full_tc",
        }
    }

    /// The module's order (its series run through eps^order).
    pub(crate) fn order(self) -> usize {
        match self {
            Self::AngleAtZero => angle_tc::ORDER,
            Self::AngleAtPi => angle_rr::ORDER,
            Self::TorqueSteady => torque_tc::ORDER,
            Self::TorqueFull => torque_full_tc::ORDER,
        }
    }

    /// The module's coefficients at a point (alpha, beta, v0), as an evaluator of (v_x, v_y, θ,
    /// φ − φ0); the module's domain error where it is not defined.
    pub(crate) fn at(self, p: &[f64]) -> Result<PointEvaluator, SourceError> {
        let (a, b, v0) = (p[0], p[1], p[2]);
        macro_rules! evaluator {
            ($m:ident) => {{
                // The sweep checks the series' range itself, once for the grid and naming the
                // point (the module would warn at the first evaluation, without the point).
                $m::set_range_warnings(false);
                let c = $m::coefficients(a, b, v0)?;
                Box::new(move |eps: f64, t: f64| vec![c.vx(eps, t), c.vy(eps, t), c.theta(eps, t), c.phi(eps, t)])
                    as PointEvaluator
            }};
        }
        Ok(match self {
            Self::AngleAtZero => evaluator!(angle_tc),
            Self::AngleAtPi => evaluator!(angle_rr),
            Self::TorqueSteady => evaluator!(torque_tc),
            Self::TorqueFull => evaluator!(torque_full_tc),
        })
    }
}

/// The simulated input, as the series it is compared with start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SimulatedInput {
    /// φ = φ0 + ε sin t from the reduced speed v0.
    Angle(Configuration),
    /// τ = ε sin t from rest at φ0 with the reduced speed v0 (what the full torque series describe).
    Torque(Configuration),
}

/// One simulation at (alpha, beta, v0) and ε, sampled at `times`: (v_x, v_y, θ, φ − φ0).
pub(crate) fn simulate(
    input: SimulatedInput,
    options: &IntegratorOptions,
    p: &[f64],
    eps: f64,
    times: &[f64],
) -> Result<Vec<Vec<f64>>, SourceError> {
    let (a, b, v0) = (p[0], p[1], p[2]);
    let t_end = times.iter().copied().fold(0.0, f64::max);
    let (spec, phi0) = match input {
        SimulatedInput::Angle(c) => (angle_spec(c, [a, b, v0], eps, t_end, options.clone()), c.phi0()),
        SimulatedInput::Torque(c) => {
            (torque_spec(c, [a, b], eps, t_end, TorqueStart::from_rest(c, a, v0), options.clone()), c.phi0())
        }
    };
    let run = simulate_samples(&spec, &[times], &mut |_| {})?;
    Ok(run.samples[0].iter().map(|s| vec![s.vx, s.vy, s.theta, s.phi - phi0]).collect())
}

/// The grid over (alpha, beta, v0), checked against the paper's domain and the size limit in
/// the order a user fixes them: sizes first (the domain checks read every value), then 0 <
/// alpha < 1, 0 < beta <= 1, t and eps, |v0| <= 1e6.
pub(crate) fn grid(alpha: Axis, beta: Axis, v0: Axis, eps: Axis, t: Axis) -> Result<Grid, AxisError> {
    let grid = Grid { axes: vec![("alpha".into(), alpha), ("beta".into(), beta), ("v0".into(), v0)], eps, t };
    grid.check_size()?;
    let axis = |i: usize| &grid.axes[i].1;
    if let Some(a) = axis(0).iter().find(|&a| !(a > 0.0 && a < 1.0)) {
        return Err(AxisError(format!("alpha = {a} is outside 0 < alpha < 1")));
    }
    if let Some(b) = axis(1).iter().find(|&b| !(b > 0.0 && b <= 1.0)) {
        return Err(AxisError(format!("beta = {b} is outside 0 < beta <= 1")));
    }
    grid.check()?;
    if let Some(v) = axis(2).iter().find(|&v| v.abs() > 1e6) {
        return Err(AxisError(format!("v0 = {v} is outside |v0| <= 1e6")));
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_sweep::{sweep, Source};

    fn points() -> Grid {
        let list = |v: Vec<f64>| Axis::list(v);
        grid(list(vec![0.2, 0.3]), list(vec![0.5]), list(vec![0.5, 1.0]), list(vec![0.2, 0.1]), {
            Axis::range(0.0, 8.0, 9).unwrap()
        })
        .unwrap()
    }

    #[test]
    fn series_rows_are_the_generated_modules_values() {
        let g = points();
        let at = |p: &[f64]| Solution::AngleAtZero.at(p);
        let rows = sweep(&g, Source::Series(&at), &|_, _| {}).unwrap();
        assert_eq!(rows.len(), 2 * 2 * 2 * 9);
        for r in &rows {
            let c = angle_tc::coefficients(r[0], r[1], r[2]).unwrap();
            let (e, t) = (r[3], r[4]);
            assert_eq!(r[5..], [c.vx(e, t), c.vy(e, t), c.theta(e, t), c.phi(e, t)]);
        }
    }

    #[test]
    fn simulations_converge_to_the_series_at_their_order() {
        // Angle input, series through eps^8: the error of the series against the simulations
        // falls faster than eps^8 between eps = 0.2 and 0.1 (odd orders of v_x vanish).
        let options = IntegratorOptions { rtol: 1e-12, atol: 1e-14, ..Default::default() };
        let g = points();
        let at = |p: &[f64]| Solution::AngleAtZero.at(p);
        let run = |p: &[f64], e: f64, times: &[f64]| {
            simulate(SimulatedInput::Angle(Configuration::Zero), &options, p, e, times)
        };
        let series = sweep(&g, Source::Series(&at), &|_, _| {}).unwrap();
        let runs = sweep(&g, Source::Simulation(&run), &|_, _| {}).unwrap();
        let worst = |eps: f64| {
            series
                .iter()
                .zip(&runs)
                .filter(|(s, _)| s[3] == eps)
                .map(|(s, r)| {
                    assert_eq!(s[..5], r[..5], "the same grid point");
                    (s[5] - r[5]).abs().max((s[7] - r[7]).abs())
                })
                .fold(0.0, f64::max)
        };
        let (big, small) = (worst(0.2), worst(0.1));
        assert!(small < 1e-6, "{small}");
        assert!((big / small).log2() > 7.5, "errors {big} and {small}: slope {}", (big / small).log2());
    }

    #[test]
    fn the_papers_domain_is_checked_before_the_sweep_starts() {
        let one = || Axis::list(vec![0.5]);
        let e = grid(Axis::list(vec![1.5]), one(), one(), one(), one()).unwrap_err();
        assert_eq!(e.0, "alpha = 1.5 is outside 0 < alpha < 1");
        let e = grid(one(), Axis::list(vec![0.0]), one(), one(), one()).unwrap_err();
        assert_eq!(e.0, "beta = 0 is outside 0 < beta <= 1");
        let e = grid(one(), one(), Axis::list(vec![2e6]), one(), one()).unwrap_err();
        assert_eq!(e.0, "v0 = 2000000 is outside |v0| <= 1e6");
        // The size before any value is read.
        let huge = Axis::parse("0.1:0.5:1000000000000").unwrap();
        let e = grid(huge, Axis::list(vec![7.0]), one(), one(), one()).unwrap_err();
        assert!(e.0.contains("rows is more than"), "{}", e.0);
    }
}
