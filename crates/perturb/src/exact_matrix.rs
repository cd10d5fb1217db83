//! Exact linear algebra over an expansion's coefficient field: vectors and matrices as `Vec`s,
//! reduced row echelon form by exact elimination (the first nonzero entry pivots), and what it
//! gives — null space, column space, inverse, one solution of a consistent system. Small
//! matrices (a model's momenta, a handful) whose entries are rational functions: no pivoting
//! strategy, no nalgebra (it needs a numeric scalar).

use crate::series::ExpansionCoeff;
use twistcar_algebra::Ring;

/// A matrix as its rows.
pub(crate) type Matrix<C> = Vec<Vec<C>>;

/// The zero vector of length d.
pub(crate) fn zeros<C: Ring>(d: usize) -> Vec<C> {
    vec![C::zero(); d]
}

/// The d × d identity.
pub(crate) fn identity<C: Ring>(d: usize) -> Matrix<C> {
    (0..d).map(|i| (0..d).map(|j| if i == j { C::one() } else { C::zero() }).collect()).collect()
}

/// a + b.
pub(crate) fn add<C: Ring>(a: &[C], b: &[C]) -> Vec<C> {
    a.iter().zip(b).map(|(x, y)| x.add(y)).collect()
}

/// a − b.
pub(crate) fn sub<C: Ring>(a: &[C], b: &[C]) -> Vec<C> {
    a.iter().zip(b).map(|(x, y)| x.sub(y)).collect()
}

/// a c.
pub(crate) fn scale<C: Ring>(a: &[C], c: &C) -> Vec<C> {
    a.iter().map(|x| x.mul(c)).collect()
}

/// m v, zero entries skipped (no product formed).
pub(crate) fn mat_vec<C: Ring>(m: &Matrix<C>, v: &[C]) -> Vec<C> {
    m.iter()
        .map(|row| {
            row.iter()
                .zip(v)
                .filter(|(a, b)| !a.is_zero() && !b.is_zero())
                .fold(C::zero(), |acc, (a, b)| acc.add(&a.mul(b)))
        })
        .collect()
}

/// a b.
pub(crate) fn mat_mul<C: Ring>(a: &Matrix<C>, b: &Matrix<C>) -> Matrix<C> {
    let cols = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..cols)
                .map(|j| {
                    row.iter()
                        .zip(b)
                        .filter(|(x, brow)| !x.is_zero() && !brow[j].is_zero())
                        .fold(C::zero(), |acc, (x, brow)| acc.add(&x.mul(&brow[j])))
                })
                .collect()
        })
        .collect()
}

/// Reduced row echelon form of `m` and its pivot columns (exact: the first nonzero entry pivots).
pub(crate) fn row_reduce<C: ExpansionCoeff>(m: &Matrix<C>) -> (Matrix<C>, Vec<usize>) {
    let mut r: Matrix<C> = m.clone();
    let rows = r.len();
    let cols = r.first().map_or(0, Vec::len);
    let mut pivots = Vec::new();
    let mut row = 0;
    for col in 0..cols {
        let Some(p) = (row..rows).find(|&i| !r[i][col].is_zero()) else { continue };
        r.swap(row, p);
        let Some(inv) = r[row][col].inv() else { continue };
        r[row] = r[row].iter().map(|x| x.mul(&inv).tidy()).collect();
        for i in 0..rows {
            if i != row && !r[i][col].is_zero() {
                let f = r[i][col].clone();
                let pivot_row = r[row].clone();
                r[i] = r[i].iter().zip(&pivot_row).map(|(x, y)| x.sub(&f.mul(y)).tidy()).collect();
            }
        }
        pivots.push(col);
        row += 1;
        if row == rows {
            break;
        }
    }
    (r, pivots)
}

/// A basis of {x : m x = 0}.
pub(crate) fn null_space<C: ExpansionCoeff>(m: &Matrix<C>) -> Vec<Vec<C>> {
    let cols = m.first().map_or(0, Vec::len);
    let (r, pivots) = row_reduce(m);
    (0..cols)
        .filter(|c| !pivots.contains(c))
        .map(|free| {
            let mut x = zeros(cols);
            x[free] = C::one();
            for (row, &p) in pivots.iter().enumerate() {
                x[p] = r[row][free].neg();
            }
            x
        })
        .collect()
}

/// A basis of m's column space: its pivot columns.
pub(crate) fn column_space<C: ExpansionCoeff>(m: &Matrix<C>) -> Vec<Vec<C>> {
    let (_, pivots) = row_reduce(m);
    pivots.iter().map(|&c| m.iter().map(|row| row[c].clone()).collect()).collect()
}

/// m⁻¹, or `None` where m is singular.
pub(crate) fn inverse<C: ExpansionCoeff>(m: &Matrix<C>) -> Option<Matrix<C>> {
    let d = m.len();
    let augmented: Matrix<C> =
        m.iter().zip(identity::<C>(d)).map(|(row, e)| row.iter().cloned().chain(e).collect()).collect();
    let (r, pivots) = row_reduce(&augmented);
    if pivots.len() < d || pivots[..d].iter().enumerate().any(|(i, &p)| p != i) {
        return None;
    }
    Some(r.into_iter().map(|row| row[d..].to_vec()).collect())
}

/// One solution x of m x = b (its free variables 0), or `None` where there is none.
pub(crate) fn solve_consistent<C: ExpansionCoeff>(m: &Matrix<C>, b: &[C]) -> Option<Vec<C>> {
    let cols = m.first().map_or(0, Vec::len);
    let augmented: Matrix<C> =
        m.iter().zip(b).map(|(row, bi)| row.iter().cloned().chain([bi.clone()]).collect()).collect();
    let (r, pivots) = row_reduce(&augmented);
    if pivots.contains(&cols) {
        return None;
    }
    let mut x = zeros(cols);
    for (row, &p) in pivots.iter().enumerate() {
        x[p] = r[row][cols].clone();
    }
    Some(x)
}

/// mᵀ.
pub(crate) fn transpose<C: Clone>(m: &Matrix<C>) -> Matrix<C> {
    let cols = m.first().map_or(0, Vec::len);
    (0..cols).map(|j| m.iter().map(|row| row[j].clone()).collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{rational, RationalFunction};

    fn q(n: i64) -> RationalFunction {
        RationalFunction::from_rational(&rational(n, 1))
    }

    #[test]
    fn solves_a_singular_consistent_system_and_refuses_an_inconsistent_one() {
        // [[1, 2], [2, 4]] x = (3, 6): x = (3, 0) with the free variable 0.
        let m = vec![vec![q(1), q(2)], vec![q(2), q(4)]];
        assert_eq!(solve_consistent(&m, &[q(3), q(6)]), Some(vec![q(3), q(0)]));
        assert_eq!(solve_consistent(&m, &[q(3), q(5)]), None);
        // A zero row and column (the sleigh's linearization diag(0, μ)): x = (0, 1/μ).
        let sleigh = vec![vec![q(0), q(0)], vec![q(0), q(5)]];
        assert_eq!(
            solve_consistent(&transpose(&sleigh), &[q(0), q(1)]),
            Some(vec![q(0), RationalFunction::from_rational(&rational(1, 5))])
        );
        assert_eq!(solve_consistent(&sleigh, &[q(1), q(0)]), None);
    }

    #[test]
    fn transposes() {
        let m = vec![vec![q(1), q(2), q(3)], vec![q(4), q(5), q(6)]];
        assert_eq!(transpose(&m), vec![vec![q(1), q(4)], vec![q(2), q(5)], vec![q(3), q(6)]]);
    }
}
