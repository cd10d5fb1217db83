//! The largest value of a quadratic form under a quadratic constraint: max xᵀQx subject to
//! xᵀ diag(e) x = 1 (e > 0), the generalized symmetric eigenproblem behind "the best gait for a
//! given effort". With y = diag(e)^{1/2} x it is the largest eigenvalue of
//! diag(e)^{-1/2} Q diag(e)^{-1/2}, solved by nalgebra's symmetric eigen-decomposition; for a
//! constraint xᵀTx = 1 of any positive definite T (a gait's mean squared torque), the same with
//! T's Cholesky factor ([`maximize_ratio`]).

use nalgebra::{DMatrix, SymmetricEigen};

/// The maximum of xᵀQx on xᵀ diag(e) x = 1.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstrainedMaximum {
    /// The largest value.
    pub value: f64,
    /// A maximizer, with xᵀ diag(e) x = 1 and its largest-magnitude entry positive.
    pub argument: Vec<f64>,
    /// How many independent maximizers there are (eigenvalues within 1e-9 relative of the
    /// largest): more than 1 means the maximum is attained on a whole subspace.
    pub multiplicity: usize,
    /// That subspace: `multiplicity` maximizers, each of effort 1, pairwise orthogonal in the
    /// effort's inner product (so Σ c_k f_k has effort |c|²).
    pub family: Vec<Vec<f64>>,
}

/// Why the maximum cannot be formed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QuadraticError(pub String);

impl std::fmt::Display for QuadraticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for QuadraticError {}

/// max xᵀQx subject to xᵀ diag(e) x = 1; Q is symmetrized ((Q + Qᵀ)/2).
///
/// ```
/// use twistcar_numeric::maximize_quadratic;
/// // max 3x² + y² on x² + 4y² = 1: at x = 1, value 3.
/// let m = maximize_quadratic(&[vec![3.0, 0.0], vec![0.0, 1.0]], &[1.0, 4.0]).unwrap();
/// assert!((m.value - 3.0).abs() < 1e-12 && (m.argument[0] - 1.0).abs() < 1e-12);
/// ```
pub fn maximize_quadratic(q: &[Vec<f64>], e: &[f64]) -> Result<ConstrainedMaximum, QuadraticError> {
    let n = e.len();
    if n == 0 || q.len() != n || q.iter().any(|row| row.len() != n) {
        return Err(QuadraticError(format!("need an n x n form and n weights (n = {n} weights)")));
    }
    if e.iter().any(|w| !(w.is_finite() && *w > 0.0)) || q.iter().flatten().any(|x| !x.is_finite()) {
        return Err(QuadraticError("the form and the weights must be finite, the weights positive".into()));
    }
    let scale: Vec<f64> = e.iter().map(|w| 1.0 / w.sqrt()).collect();
    let m = DMatrix::from_fn(n, n, |i, j| 0.5 * (q[i][j] + q[j][i]) * scale[i] * scale[j]);
    largest_of(m, &|y| (0..n).map(|i| y[i] * scale[i]).collect())
}

/// max xᵀQx subject to xᵀTx = 1 for a symmetric positive definite T (Q and T symmetrized):
/// with T = L Lᵀ (Cholesky) and y = Lᵀx, the largest eigenvalue of L⁻¹ Q L⁻ᵀ. An error where T
/// is not positive definite (a direction costs nothing: the ratio xᵀQx / xᵀTx is unbounded).
///
/// ```
/// use twistcar_numeric::maximize_ratio;
/// // max x² + 2xy on 2x² + 2xy + y² = 1.
/// let m = maximize_ratio(&[vec![1.0, 1.0], vec![1.0, 0.0]], &[vec![2.0, 1.0], vec![1.0, 1.0]]).unwrap();
/// let x = &m.argument;
/// assert!((2.0 * x[0] * x[0] + 2.0 * x[0] * x[1] + x[1] * x[1] - 1.0).abs() < 1e-12);
/// assert!((x[0] * x[0] + 2.0 * x[0] * x[1] - m.value).abs() < 1e-12);
/// ```
pub fn maximize_ratio(q: &[Vec<f64>], t: &[Vec<f64>]) -> Result<ConstrainedMaximum, QuadraticError> {
    let n = t.len();
    let square = |a: &[Vec<f64>]| a.len() == n && a.iter().all(|row| row.len() == n);
    if n == 0 || !square(q) || !square(t) {
        return Err(QuadraticError(format!("need two n x n forms (n = {n})")));
    }
    if q.iter().chain(t).flatten().any(|x| !x.is_finite()) {
        return Err(QuadraticError("the forms must be finite".into()));
    }
    let symmetric = |a: &[Vec<f64>]| DMatrix::from_fn(n, n, |i, j| 0.5 * (a[i][j] + a[j][i]));
    let size = t.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    let cholesky = nalgebra::Cholesky::new(symmetric(t))
        .filter(|c| c.l().diagonal().iter().all(|d| *d > 1e-12 * size.sqrt()))
        .ok_or_else(|| {
            QuadraticError("the constraint's form is not positive definite: some direction costs nothing".into())
        })?;
    let l = cholesky.l();
    let l_inv = l.clone().try_inverse().ok_or_else(|| QuadraticError("the constraint's form is singular".into()))?;
    // L⁻¹ Q L⁻ᵀ by hand: nalgebra's matrix product links matrixmultiply, whose 1 KB thread-local
    // buffer does not fit the static TLS a dlopen'ed library gets (the Python extension failed
    // to import).
    let qs = symmetric(q);
    let lq = DMatrix::from_fn(n, n, |i, j| (0..n).map(|k| l_inv[(i, k)] * qs[(k, j)]).sum::<f64>());
    let m = DMatrix::from_fn(n, n, |i, j| {
        let a: f64 = (0..n).map(|k| lq[(i, k)] * l_inv[(j, k)]).sum();
        let b: f64 = (0..n).map(|k| lq[(j, k)] * l_inv[(i, k)]).sum();
        0.5 * (a + b)
    });
    largest_of(m, &|y| (0..n).map(|i| (0..n).map(|k| l_inv[(k, i)] * y[k]).sum()).collect())
}

/// The largest eigenvalue of the symmetric `m`, its eigenvectors mapped back by `back` (y ↦ x).
fn largest_of(m: DMatrix<f64>, back: &dyn Fn(&[f64]) -> Vec<f64>) -> Result<ConstrainedMaximum, QuadraticError> {
    let n = m.nrows();
    let eigen = SymmetricEigen::new(m);
    let (top, &value) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .ok_or_else(|| QuadraticError("empty form".into()))?;
    let size = eigen.eigenvalues.iter().fold(0.0f64, |a, l| a.max(l.abs())).max(f64::MIN_POSITIVE);
    let tops: Vec<usize> = (0..n).filter(|&k| (value - eigen.eigenvalues[k]).abs() <= 1e-9 * size).collect();
    let multiplicity = tops.len();
    let column = |k: usize| -> Vec<f64> { eigen.eigenvectors.column(k).iter().copied().collect() };
    let family = tops.iter().map(|&k| back(&column(k))).collect();
    let mut argument: Vec<f64> = back(&column(top));
    let largest = argument.iter().copied().fold(0.0f64, |a, x| if x.abs() > a.abs() { x } else { a });
    if largest < 0.0 {
        argument.iter_mut().for_each(|x| *x = -*x);
    }
    Ok(ConstrainedMaximum { value, argument, multiplicity, family })
}

/// The point of a family of maximizers (see [`ConstrainedMaximum::family`]) where `objective`
/// is largest: Σ c_k f_k over |c| = 1, by a deterministic scan of the sphere of c refined by
/// gradient ascent along it (central differences). For breaking a tie of the quadratic form
/// with a smooth higher-order term (the ε⁴ part of a gait's mean motion).
pub fn maximize_on_family(family: &[Vec<f64>], objective: &dyn Fn(&[f64]) -> f64) -> Vec<f64> {
    let m = family.len();
    let n = family.first().map_or(0, Vec::len);
    let point =
        |c: &[f64]| -> Vec<f64> { (0..n).map(|i| c.iter().zip(family).map(|(ck, f)| ck * f[i]).sum()).collect() };
    let normalized = |mut c: Vec<f64>| -> Vec<f64> {
        let r = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        c.iter_mut().for_each(|x| *x /= r);
        c
    };
    let value = |c: &[f64]| objective(&point(c));
    // Scan: a reproducible spread of directions (splitmix64 Gaussians), the family's own vectors first.
    let mut state = 0x2026_1217u64;
    let mut uniform = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut best: Vec<f64> = (0..m).map(|k| if k == 0 { 1.0 } else { 0.0 }).collect();
    let mut best_value = value(&best);
    for trial in 0..(400 * m) {
        let c: Vec<f64> = if trial < m {
            (0..m).map(|k| if k == trial { 1.0 } else { 0.0 }).collect()
        } else {
            normalized(
                (0..m)
                    .map(|_| (-2.0 * uniform().max(1e-300).ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos())
                    .collect(),
            )
        };
        let v = value(&c);
        if v > best_value {
            (best, best_value) = (c, v);
        }
    }
    // Refine: steps along the projected gradient, halved whenever they do not improve.
    let mut step = 0.1;
    while step > 1e-12 {
        let h = 1e-6;
        let grad: Vec<f64> = (0..m)
            .map(|k| {
                let mut up = best.clone();
                let mut down = best.clone();
                up[k] += h;
                down[k] -= h;
                (value(&up) - value(&down)) / (2.0 * h)
            })
            .collect();
        let radial: f64 = grad.iter().zip(&best).map(|(g, c)| g * c).sum();
        let tangent: Vec<f64> = grad.iter().zip(&best).map(|(g, c)| g - radial * c).collect();
        let size = tangent.iter().map(|x| x * x).sum::<f64>().sqrt();
        if size < 1e-14 {
            break;
        }
        let trial = normalized(best.iter().zip(&tangent).map(|(c, t)| c + step * t / size).collect());
        let v = value(&trial);
        if v > best_value {
            (best, best_value) = (trial, v);
        } else {
            step /= 2.0;
        }
    }
    point(&best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tie_is_broken_by_the_objective_on_the_family() {
        // x² + y² + z² on x² + y² + 4z² = 1 is largest (1) on the circle z = 0; on it,
        // x⁴ + 3x²y² + y⁴ is largest where x² = y² = 1/2 (value 5/4).
        let m = maximize_quadratic(&[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]], &[1.0, 1.0, 4.0])
            .unwrap();
        assert_eq!((m.multiplicity, m.family.len()), (2, 2));
        let quartic = |x: &[f64]| x[0].powi(4) + 3.0 * x[0] * x[0] * x[1] * x[1] + x[1].powi(4);
        let x = maximize_on_family(&m.family, &quartic);
        assert!(x[2].abs() < 1e-12 && (x[0].abs() - 0.5f64.sqrt()).abs() < 1e-7, "{x:?}");
        assert!((quartic(&x) - 1.25).abs() < 1e-12);
    }

    #[test]
    fn the_maximum_satisfies_the_constraint_and_beats_every_other_direction() {
        let q = vec![vec![1.0, 0.8, 0.0], vec![0.8, 0.5, 0.2], vec![0.0, 0.2, -1.0]];
        let e = [1.0, 4.0, 9.0];
        let m = maximize_quadratic(&q, &e).unwrap();
        let form = |x: &[f64]| (0..3).map(|i| (0..3).map(|j| x[i] * q[i][j] * x[j]).sum::<f64>()).sum::<f64>();
        let effort = |x: &[f64]| x.iter().zip(&e).map(|(x, w)| w * x * x).sum::<f64>();
        assert!((effort(&m.argument) - 1.0).abs() < 1e-12);
        assert!((form(&m.argument) - m.value).abs() < 1e-12);
        assert_eq!(m.multiplicity, 1);
        // No direction on the constraint does better (a grid of directions).
        for k in 0..2000 {
            let (a, b) = (k as f64 * 0.37, k as f64 * 0.11);
            let x = [a.cos() * b.cos(), a.sin() * b.cos(), b.sin()];
            let s = effort(&x).sqrt();
            let x: Vec<f64> = x.iter().map(|v| v / s).collect();
            assert!(form(&x) <= m.value + 1e-12);
        }
    }

    #[test]
    fn a_general_constraint_is_the_weighted_one_in_its_own_coordinates() {
        // With T diagonal the ratio is the weighted maximum; with T = Aᵀ diag(e) A (A invertible)
        // it is the weighted maximum of the form transformed by A.
        let q = vec![vec![1.0, 0.8, 0.0], vec![0.8, 0.5, 0.2], vec![0.0, 0.2, -1.0]];
        let e = [1.0, 4.0, 9.0];
        let diagonal: Vec<Vec<f64>> =
            (0..3).map(|i| (0..3).map(|j| if i == j { e[i] } else { 0.0 }).collect()).collect();
        let (a, b) = (maximize_quadratic(&q, &e).unwrap(), maximize_ratio(&q, &diagonal).unwrap());
        assert!((a.value - b.value).abs() < 1e-12);
        let t = vec![vec![2.0, 1.0, 0.0], vec![1.0, 3.0, 1.0], vec![0.0, 1.0, 4.0]];
        let m = maximize_ratio(&q, &t).unwrap();
        let form =
            |f: &[Vec<f64>], x: &[f64]| (0..3).map(|i| (0..3).map(|j| x[i] * f[i][j] * x[j]).sum::<f64>()).sum::<f64>();
        assert!((form(&t, &m.argument) - 1.0).abs() < 1e-12);
        assert!((form(&q, &m.argument) - m.value).abs() < 1e-12);
        for k in 0..2000 {
            let (u, v) = (k as f64 * 0.37, k as f64 * 0.11);
            let x = [u.cos() * v.cos(), u.sin() * v.cos(), v.sin()];
            assert!(form(&q, &x) / form(&t, &x) <= m.value + 1e-12);
        }
        // A direction that costs nothing: refused.
        let singular = vec![vec![1.0, 0.0], vec![0.0, 0.0]];
        assert!(maximize_ratio(&[vec![1.0, 0.0], vec![0.0, 1.0]], &singular).is_err());
    }

    #[test]
    fn a_multiple_of_the_weights_is_maximal_everywhere_and_says_so() {
        let m = maximize_quadratic(&[vec![2.0, 0.0], vec![0.0, 8.0]], &[1.0, 4.0]).unwrap();
        assert_eq!(m.multiplicity, 2);
        assert!((m.value - 2.0).abs() < 1e-12);
        assert!(maximize_quadratic(&[vec![f64::NAN]], &[1.0]).is_err());
        assert!(maximize_quadratic(&[vec![1.0]], &[0.0]).is_err());
        assert!(maximize_quadratic(&[vec![1.0, 2.0]], &[1.0]).is_err());
    }
}
