//! The mass matrix must be positive semi-definite: a kinetic energy ½ vᵀ M v below zero for some
//! velocity is no vehicle. Checked exactly at the model's defaults, at two shapes, by every
//! principal minor (semi-definiteness needs all of them, not only the leading ones).

use crate::file::trig_names;
use std::collections::HashMap;
use twistcar_algebra::{rational, Field, Rational, RationalFunction, Ring};

/// Largest matrix whose 2^n − 1 principal minors are computed (n = 3 + shapes).
const MAX_SIZE: usize = 10;

/// A principal minor of the mass matrix that is negative at the defaults and a shape angle.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NotSemiDefinite {
    /// The shapes' angles, e.g. "phi = 0".
    at: String,
    /// The rows and columns of the minor, from 1.
    rows: Vec<usize>,
    /// Its value.
    minor: Rational,
}

impl std::fmt::Display for NotSemiDefinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rows: Vec<String> = self.rows.iter().map(usize::to_string).collect();
        write!(
            f,
            "is not positive semi-definite at the defaults and {}: the principal minor of rows and columns {} is {}, \
             so some motion would have negative kinetic energy",
            self.at,
            rows.join(", "),
            self.minor
        )
    }
}

/// `Err` naming the shape and the principal minor that is negative, at the defaults. A model
/// without a default for every parameter is not checked (no point is known to be physical).
pub(crate) fn check_positive_semidefinite(
    mass: &[Vec<RationalFunction>],
    parameters: &[String],
    shapes: &[String],
    defaults: &std::collections::BTreeMap<String, Rational>,
) -> Result<(), NotSemiDefinite> {
    let n = mass.len();
    if n > MAX_SIZE || parameters.iter().any(|p| !defaults.contains_key(p)) {
        return Ok(());
    }
    // Shape 0, and an angle with rational cosine and sine (3/5, 4/5), about 53 degrees.
    for (c, s, shown) in [(rational(1, 1), rational(0, 1), "0"), (rational(3, 5), rational(4, 5), "atan2(4, 3)")] {
        let mut point: HashMap<String, Rational> = defaults.clone().into_iter().collect();
        for sh in shapes {
            let (cn, sn) = trig_names(sh);
            point.insert(cn, c.clone());
            point.insert(sn, s.clone());
        }
        let Some(m) = mass
            .iter()
            .map(|row| row.iter().map(|e| e.eval_rational(&point).ok()).collect::<Option<Vec<_>>>())
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        for subset in 1u32..(1 << n) {
            let rows: Vec<usize> = (0..n).filter(|i| subset & (1 << i) != 0).collect();
            let minor = determinant(rows.iter().map(|&i| rows.iter().map(|&j| m[i][j].clone()).collect()).collect());
            if minor < rational(0, 1) {
                let at: Vec<String> = shapes.iter().map(|sh| format!("{sh} = {shown}")).collect();
                return Err(NotSemiDefinite { at: at.join(", "), rows: rows.iter().map(|i| i + 1).collect(), minor });
            }
        }
    }
    Ok(())
}

/// det of a square matrix over ℚ by elimination.
fn determinant(mut a: Vec<Vec<Rational>>) -> Rational {
    let n = a.len();
    let mut det = rational(1, 1);
    for c in 0..n {
        let Some(p) = (c..n).find(|&i| !a[i][c].is_zero()) else { return rational(0, 1) };
        if p != c {
            a.swap(p, c);
            det = det.neg();
        }
        det = det.mul(&a[c][c]);
        let inv = a[c][c].inv().unwrap_or_else(|| rational(0, 1));
        for i in c + 1..n {
            if !a[i][c].is_zero() {
                let f = a[i][c].mul(&inv);
                let pivot = a[c].clone();
                for (x, y) in a[i].iter_mut().zip(&pivot) {
                    *x = x.sub(&f.mul(y));
                }
            }
        }
    }
    det
}

#[cfg(test)]
mod tests {
    use super::{check_positive_semidefinite, determinant};
    use std::collections::BTreeMap;
    use twistcar_algebra::{rational, RationalFunction};

    #[test]
    fn determinants_and_minors() {
        let q = |v: &[[i64; 3]; 3]| v.iter().map(|r| r.iter().map(|&x| rational(x, 1)).collect()).collect();
        assert_eq!(determinant(q(&[[2, 1, 0], [1, 2, 0], [0, 0, 3]])), rational(9, 1));
        assert_eq!(determinant(q(&[[0, 1, 0], [1, 0, 0], [0, 0, 1]])), rational(-1, 1));
        let c = |x: i64| RationalFunction::constant(rational(x, 1));
        let none = BTreeMap::new();
        // diag(1, 0): semi-definite; [[0, 1], [1, 0]]: leading minors 0 and -1; diag(0, -1): only a
        // non-leading principal minor is negative.
        assert!(check_positive_semidefinite(&[vec![c(1), c(0)], vec![c(0), c(0)]], &[], &[], &none).is_ok());
        let e = check_positive_semidefinite(&[vec![c(0), c(1)], vec![c(1), c(0)]], &[], &[], &none).unwrap_err();
        assert_eq!((e.rows.clone(), e.minor.clone()), (vec![1, 2], rational(-1, 1)));
        assert!(e.to_string().contains("rows and columns 1, 2 is -1"), "{e}");
        let e = check_positive_semidefinite(&[vec![c(0), c(0)], vec![c(0), c(-1)]], &[], &[], &none).unwrap_err();
        assert_eq!(e.rows, vec![2]);
        assert!(e.to_string().contains("rows and columns 2 is -1"), "{e}");
    }
}
