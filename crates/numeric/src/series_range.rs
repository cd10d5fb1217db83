//! Where a truncated series stops describing the motion: its own error estimate, the last
//! order's term against the sum of its terms' magnitudes. One definition for every place that
//! evaluates series in floating point (the sweep, the generated modules' warnings).

/// A series is out of its range where its last order's term is more than this fraction of the
/// sum of its terms' magnitudes (10 %: the next term is then of the same size as the error
/// the order promises to be small).
pub const SERIES_RANGE_TOLERANCE: f64 = 0.1;

/// |ε^N c_N| / Σ_{k ≤ N} |ε^k c_k| of the terms `terms[k]` = ε^k c_k(t) of one quantity, N the
/// last index; 0 where every term is 0 or their sum is not finite, and for fewer than three
/// terms (orders below 2 have no estimate: the first order is the input's own).
pub fn last_term_fraction(terms: &[f64]) -> f64 {
    let Some(last) = terms.last().filter(|_| terms.len() >= 3) else {
        return 0.0;
    };
    let total: f64 = terms.iter().map(|a| a.abs()).sum();
    if total > 0.0 && total.is_finite() {
        last.abs() / total
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fraction_is_the_last_terms_share_of_the_magnitudes() {
        assert_eq!(last_term_fraction(&[1.0, -0.5, 0.5]), 0.25);
        assert_eq!(last_term_fraction(&[0.0, 0.0, 0.0]), 0.0);
        assert_eq!(last_term_fraction(&[1.0, f64::INFINITY, 1.0]), 0.0);
        assert_eq!(last_term_fraction(&[1.0, 5.0]), 0.0);
    }
}
