//! The least-squares slope every measurement of a rate (mean acceleration, drift, error
//! scaling) is fitted with.

/// Slope of the least-squares line through (t_i, y_i).
pub fn least_squares_slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let tm = t.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut num, mut den) = (0.0, 0.0);
    for (a, b) in t.iter().zip(y) {
        num += (a - tm) * (b - ym);
        den += (a - tm) * (a - tm);
    }
    if den == 0.0 {
        0.0
    } else {
        num / den
    }
}
