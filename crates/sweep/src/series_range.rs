//! Where a series stops describing the motion: its own error estimate, the last order's term
//! against the series' terms, taken at each point's far corner of the (ε, t) grid.
//!
//! A truncated series Σ_{k ≤ N} ε^k c_k(t) is a polynomial of degree N in ε, so its terms at an
//! amplitude ε are recovered exactly (up to rounding) from its values at N + 1 amplitudes
//! λ_j ε, the λ_j Chebyshev nodes in [−1, 1] (Björck–Pereyra: divided differences, then the
//! monomial form). No source needs to expose its orders.

use crate::source::PointEvaluator;
pub use twistcar_numeric::SERIES_RANGE_TOLERANCE;

/// The worst place a swept series was found out of range.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeExcess {
    /// The series' order N.
    pub order: usize,
    /// The point's values (in the grid's axis order).
    pub point: Vec<f64>,
    /// The amplitude and time of the estimate (the grid's largest |ε| and t).
    pub eps: f64,
    /// See `eps`.
    pub t: f64,
    /// Which quantity (index among the source's values).
    pub quantity: usize,
    /// |ε^N c_N(t)| / Σ_k |ε^k c_k(t)| there.
    pub fraction: f64,
}

/// The terms ε^k c_k(t), k = 0..=order, of each quantity of `f` at (eps, t), recovered from
/// `f`'s values at order + 1 amplitudes in [−|eps|, |eps|].
pub fn series_terms(f: &PointEvaluator, order: usize, eps: f64, t: f64) -> Vec<Vec<f64>> {
    let n = order + 1;
    let nodes: Vec<f64> = (0..n).map(|j| (std::f64::consts::PI * (2 * j + 1) as f64 / (2 * n) as f64).cos()).collect();
    let values: Vec<Vec<f64>> = nodes.iter().map(|&l| f(l * eps, t)).collect();
    let quantities = values.first().map_or(0, Vec::len);
    (0..quantities)
        .map(|q| {
            let mut c: Vec<f64> = values.iter().map(|v| v[q]).collect();
            // Newton's divided differences, then Newton's form to the monomial one in λ.
            for k in 1..n {
                for i in (k..n).rev() {
                    c[i] = (c[i] - c[i - 1]) / (nodes[i] - nodes[i - k]);
                }
            }
            for k in (0..n.saturating_sub(1)).rev() {
                for i in k..n - 1 {
                    c[i] -= nodes[k] * c[i + 1];
                }
            }
            c
        })
        .collect()
}

/// For each quantity of `f`, |its order-N term| / Σ_k |its terms| at (eps, t) (0 where every
/// term is 0). Orders below 2 have no estimate (the first order is the input's own).
pub fn last_term_fractions(f: &PointEvaluator, order: usize, eps: f64, t: f64) -> Vec<f64> {
    if order < 2 {
        return Vec::new();
    }
    series_terms(f, order, eps, t).iter().map(|terms| twistcar_numeric::last_term_fraction(terms)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_terms_of_a_polynomial_in_eps_are_recovered() {
        // 1 + eps t - 3 eps^2 + eps^4 t^2 at eps = 0.1, t = 5.
        let f: PointEvaluator = Box::new(|e, t| vec![1.0 + e * t - 3.0 * e * e + e.powi(4) * t * t, e.sin()]);
        let terms = series_terms(&f, 4, 0.1, 5.0);
        let want = [1.0, 0.5, -0.03, 0.0, 0.0025];
        for (a, b) in terms[0].iter().zip(want) {
            assert!((a - b).abs() < 1e-14, "{:?}", terms[0]);
        }
        let fractions = last_term_fractions(&f, 4, 0.1, 5.0);
        assert!((fractions[0] - 0.0025 / 1.5325).abs() < 1e-14);
        // Where the secular term has grown past the rest, the estimate says so.
        let far = last_term_fractions(&f, 4, 0.1, 1e6)[0];
        assert!(far > 0.99, "{far}");
        assert!(last_term_fractions(&f, 1, 0.1, 5.0).is_empty());
    }
}
