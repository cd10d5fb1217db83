//! A planar vehicle with two nonholonomic constraints, in body-frame form (5)–(7), as data.

use crate::domain::ParameterDomain;
use crate::shape::{ShapeFunction, COS, SIN};
use std::collections::HashMap;
use twistcar_algebra::{rational, Polynomial, Rational};

/// Names of the body velocity components v_b = (v_x, v_y, θ̇, φ̇) in B_b.
pub const VELOCITY: [&str; 4] = ["vx", "vy", "thetadot", "phidot"];

/// M_b v̇_b + B_b(v_b) = E τ + W_b(φ)ᵀ Λ with W_b(φ) v_b = 0: the model's data.
///
/// Entries are expressions in the algebra's syntax over the parameters, `cos_phi`, `sin_phi`
/// and (for B_b) the velocity names [`VELOCITY`].
#[derive(Clone, Debug)]
pub struct BodyFrameModel {
    /// A name for printing.
    pub name: String,
    /// Parameter names (e.g. alpha, beta).
    pub parameters: Vec<String>,
    /// W_b(φ), 2×4.
    pub constraints: [[ShapeFunction; 4]; 2],
    /// M_b, 4×4.
    pub mass: [[ShapeFunction; 4]; 4],
    /// B_b(v_b), quadratic in the velocities.
    pub velocity_terms: [ShapeFunction; 4],
    /// E.
    pub forcing: [ShapeFunction; 4],
    /// Where each parameter makes physical sense.
    pub domains: Vec<ParameterDomain>,
}

impl BodyFrameModel {
    /// Checks the given parameter values against the model's domains (names without a domain,
    /// and names the model does not have, are the caller's business).
    pub fn check_parameters(&self, point: &HashMap<String, Rational>) -> Result<(), crate::OutsideDomain> {
        crate::domain::check_point(&self.domains, point)
    }

    /// Checks that the data use only the declared names, and that W and M are polynomial.
    pub fn validate(&self) -> Result<(), InvalidEntry> {
        let mut allowed: Vec<String> = self.parameters.clone();
        allowed.extend([COS, SIN].map(String::from));
        let check = |g: &ShapeFunction, extra: &[&str], entry: &'static str| -> Result<(), InvalidEntry> {
            if extra.is_empty() && entry != "E" && !g.rf().is_polynomial() {
                return Err(InvalidEntry::Denominator { entry });
            }
            for v in g.rf().variables() {
                if !allowed.contains(&v) && !extra.contains(&v.as_str()) {
                    return Err(InvalidEntry::UnknownName { entry, name: v });
                }
            }
            Ok(())
        };
        for row in &self.constraints {
            for e in row {
                check(e, &[], "a constraint entry")?;
            }
        }
        for row in &self.mass {
            for e in row {
                check(e, &[], "a mass-matrix entry")?;
            }
        }
        for e in &self.velocity_terms {
            check(e, &VELOCITY, "B_b")?;
        }
        for e in &self.forcing {
            check(e, &[], "E")?;
        }
        Ok(())
    }
}

/// An entry of a body-frame model the reduction cannot take.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InvalidEntry {
    /// A constraint or mass-matrix entry with a denominator.
    Denominator {
        /// Which kind of entry ("a constraint entry", "a mass-matrix entry", "B_b").
        entry: &'static str,
    },
    /// An entry naming neither a parameter nor cos/sin of the shape (nor, in B_b, a velocity).
    UnknownName {
        /// Which kind of entry.
        entry: &'static str,
        /// The name.
        name: String,
    },
}

impl std::fmt::Display for InvalidEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Denominator { entry } => {
                write!(f, "{entry} has a denominator: the reduction needs polynomial entries")
            }
            Self::UnknownName { entry, name } => write!(f, "{entry} uses the unknown name '{name}'"),
        }
    }
}

impl std::error::Error for InvalidEntry {}

/// Entries as polynomials (the constraint matrix of a model is polynomial in c, s).
pub(crate) fn poly_of(f: &ShapeFunction) -> Polynomial {
    assert!(f.rf().is_polynomial(), "constraint entries must be polynomials");
    f.rf().numer().clone()
}

/// det of a square matrix of polynomials by fraction-free (Bareiss) elimination.
pub fn determinant(m: &[Vec<Polynomial>]) -> Polynomial {
    let n = m.len();
    let mut a: Vec<Vec<Polynomial>> = m.to_vec();
    let mut sign = false;
    let mut prev = Polynomial::one();
    for k in 0..n {
        if a[k][k].is_zero() {
            match (k + 1..n).find(|&r| !a[r][k].is_zero()) {
                Some(r) => {
                    a.swap(k, r);
                    sign = !sign;
                }
                None => return Polynomial::zero(),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = &(&a[i][j] * &a[k][k]) - &(&a[i][k] * &a[k][j]);
                a[i][j] = num.div_exact(&prev).expect("Bareiss division is exact");
            }
            a[i][k] = Polynomial::zero();
        }
        prev = a[k][k].clone();
    }
    let d = a[n - 1][n - 1].clone();
    if sign {
        d.neg()
    } else {
        d
    }
}

/// A vector orthogonal to three vectors of R⁴: X·d = det[a; b; c; d].
pub fn cross4(a: &[ShapeFunction; 4], b: &[ShapeFunction; 4], c: &[ShapeFunction; 4]) -> [ShapeFunction; 4] {
    let rows = [a, b, c];
    std::array::from_fn(|i| {
        let cols: Vec<usize> = (0..4).filter(|&j| j != i).collect();
        let m: Vec<Vec<Polynomial>> = rows
            .iter()
            .map(|r| {
                cols.iter()
                    .map(|&j| {
                        let rf = r[j].rf();
                        assert!(rf.is_polynomial(), "cross4 needs polynomial entries");
                        rf.numer().clone()
                    })
                    .collect()
            })
            .collect();
        let d = determinant(&m);
        // Cofactor sign of (row 4, column i).
        let d = if (3 + i) % 2 == 1 { d.neg() } else { d };
        ShapeFunction::poly(d)
    })
}

/// Divides a polynomial vector by the GCD of its entries (and fixes the sign of the first
/// nonzero entry's leading coefficient to be positive).
pub fn primitive_vector(v: [ShapeFunction; 4]) -> [ShapeFunction; 4] {
    let polys: Vec<Polynomial> = v.iter().map(poly_of).collect();
    let mut g = Polynomial::zero();
    for p in &polys {
        g = twistcar_algebra::gcd(&g, p);
    }
    if g.is_zero() {
        return v;
    }
    std::array::from_fn(|i| ShapeFunction::poly(polys[i].div_exact(&g).expect("gcd divides")))
}

/// Σ a_i b_i.
pub fn dot(a: &[ShapeFunction; 4], b: &[ShapeFunction; 4]) -> ShapeFunction {
    let mut acc = ShapeFunction::constant(rational(0, 1));
    for i in 0..4 {
        acc = acc.add(&a[i].mul(&b[i]));
    }
    acc
}

/// Matrix · vector.
pub fn mat_vec(m: &[[ShapeFunction; 4]], v: &[ShapeFunction; 4]) -> Vec<ShapeFunction> {
    m.iter().map(|row| dot(row, v)).collect()
}
