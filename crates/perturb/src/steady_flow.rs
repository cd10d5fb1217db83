//! The transient-free solution of ż = A z + r(t), r a Poisson series without exponential factors,
//! found without A's eigenvalues: the solution that the series of `--mode steady` are made of.
//!
//! Space splits into A's generalized kernel N = ker A^d (the neutral directions: momenta a
//! torque can change for good, shapes without a restoring force) and R = range A^d, where A is
//! invertible; both are A-invariant and found by exact elimination. Each harmonic n ≠ 0 of the
//! forcing is solved in the whole space from (A² + n² I) P = n w + A u, Q = (A P − u)/n, t-powers
//! from the highest down (refused where A² + n² I is singular: i n is an eigenvalue, the forcing
//! resonates with an undamped oscillation). The plain polynomial part is solved in the basis of
//! N ⊕ R: on R by B_R⁻¹ from the highest power down (one polynomial solution), on N by Picard
//! iteration, exact after dim N + 1 steps since A is nilpotent there, its start fixed by the
//! convention below.
//!
//! The convention: the solution's neutral component at t = 0 is that of the given start
//! (0 from the base state). Every order is solved from the steady orders below it, so no
//! transient is ever formed, and a model with irrational or complex rates is served as well as
//! one with rational rates. It is the paper's steady convention (its v_k(0) = 0, v the neutral
//! speed), so the paper's route and this one give the same series.

use crate::exact_matrix::{
    add, column_space, identity, inverse, mat_mul, mat_vec, null_space, scale, sub, zeros, Matrix,
};
use crate::series::{tidy_terms, ExpansionCoeff};
use std::collections::BTreeMap;
use std::fmt;
use std::sync::Mutex;
use twistcar_algebra::{rational, PoissonKey, PoissonSeries, Ring, Trig};

/// Why the transient-free solution does not exist or was not found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SteadyFlowError {
    /// i n is an eigenvalue of A: the forcing's harmonic n resonates with an undamped mode.
    Resonance {
        /// The harmonic.
        harmonic: u32,
    },
    /// The forcing carries exponential factors (a caller's mistake: steady forcing has none).
    Exponential,
    /// Exact elimination found an inconsistency it should not (a bug, reported, never a panic).
    Internal(&'static str),
}

impl fmt::Display for SteadyFlowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SteadyFlowError::Resonance { harmonic } => write!(
                f,
                "the forcing's harmonic {harmonic} (frequency {harmonic} in units of the input's) resonates with an \
                 undamped oscillation of the linearization (i*{harmonic} is an eigenvalue): no transient-free \
                 solution exists"
            ),
            SteadyFlowError::Exponential => f.write_str("the steady forcing has exponential factors"),
            SteadyFlowError::Internal(what) => write!(f, "internal error in the steady solver: {what}"),
        }
    }
}

impl std::error::Error for SteadyFlowError {}

/// ż = A z + r solved in the class of Poisson series without exponentials.
#[derive(Debug)]
pub struct SteadyFlow<C> {
    a: Matrix<C>,
    /// Columns: a basis of N, then one of R.
    basis: Matrix<C>,
    /// Its inverse.
    basis_inv: Matrix<C>,
    /// dim N.
    neutral: usize,
    /// A on N in the basis (nilpotent).
    a_neutral: Matrix<C>,
    /// The inverse of A on R in the basis.
    a_range_inv: Matrix<C>,
    /// (A² + n² I)⁻¹ by harmonic, formed when first needed.
    harmonic_inverses: Mutex<BTreeMap<u32, Option<Matrix<C>>>>,
}

impl<C: ExpansionCoeff> SteadyFlow<C> {
    /// Prepares the solution for A (square).
    pub fn new(a: Matrix<C>) -> Result<Self, SteadyFlowError> {
        let d = a.len();
        let mut power = identity(d);
        for _ in 0..d.max(1) {
            power = mat_mul(&power, &a);
        }
        let kernel = null_space(&power);
        let range = column_space(&power);
        if kernel.len() + range.len() != d {
            return Err(SteadyFlowError::Internal("ker A^d and range A^d do not span the space"));
        }
        let neutral = kernel.len();
        let columns: Vec<Vec<C>> = kernel.into_iter().chain(range).collect();
        let basis: Matrix<C> = (0..d).map(|i| columns.iter().map(|c| c[i].clone()).collect()).collect();
        let basis_inv = inverse(&basis).ok_or(SteadyFlowError::Internal("the basis of N and R is singular"))?;
        let b = mat_mul(&mat_mul(&basis_inv, &a), &basis);
        let coupled = b
            .iter()
            .enumerate()
            .any(|(i, row)| row.iter().enumerate().any(|(j, x)| (i < neutral) != (j < neutral) && !x.is_zero()));
        if coupled {
            return Err(SteadyFlowError::Internal("N or R is not invariant"));
        }
        let block = |lo: usize, hi: usize| -> Matrix<C> { (lo..hi).map(|i| b[i][lo..hi].to_vec()).collect() };
        let a_neutral = block(0, neutral);
        let a_range_inv = inverse(&block(neutral, d)).ok_or(SteadyFlowError::Internal("A is singular on R"))?;
        Ok(Self {
            a,
            basis,
            basis_inv,
            neutral,
            a_neutral,
            a_range_inv,
            harmonic_inverses: Mutex::new(BTreeMap::new()),
        })
    }

    /// Whether A has a nonzero eigenvalue (a start off the steady solution would carry transients).
    pub fn has_transients(&self) -> bool {
        self.neutral < self.a.len()
    }

    /// The transient-free z with ż = A z + r whose neutral component at t = 0 is that of `start`.
    pub fn solve_from(&self, r: &[PoissonSeries<C>], start: &[C]) -> Result<Vec<PoissonSeries<C>>, SteadyFlowError> {
        let d = self.a.len();
        // The forcing by harmonic: (n, trig) -> t-power -> vector.
        let mut groups: BTreeMap<u32, BTreeMap<(u32, Trig), Vec<C>>> = BTreeMap::new();
        for (i, ri) in r.iter().enumerate() {
            for (k, c) in ri.terms() {
                if k.has_rate() {
                    return Err(SteadyFlowError::Exponential);
                }
                let entry =
                    groups.entry(k.harmonic).or_default().entry((k.t_power, k.trig)).or_insert_with(|| zeros(d));
                entry[i] = c.clone();
            }
        }
        let mut z: Vec<PoissonSeries<C>> = vec![PoissonSeries::zero(); d];
        let mut at_zero = zeros(d);
        let mut polynomial: BTreeMap<u32, Vec<C>> = BTreeMap::new();
        for (n, terms) in groups {
            if n == 0 {
                polynomial = terms.into_iter().map(|((m, _), v)| (m, v)).collect();
                continue;
            }
            let inv = self.harmonic_inverse(n)?;
            let top = terms.keys().map(|(m, _)| *m).max().unwrap_or(0);
            let coefficient = |m: u32, trig: Trig| terms.get(&(m, trig)).cloned().unwrap_or_else(|| zeros(d));
            let nn = C::from_rational(&rational(i64::from(n), 1));
            let n_inv = nn.inv().ok_or(SteadyFlowError::Internal("a harmonic is zero"))?;
            let (mut p_next, mut q_next) = (zeros(d), zeros(d));
            for m in (0..=top).rev() {
                let up = C::from_rational(&rational(i64::from(m) + 1, 1));
                let u = sub(&scale(&p_next, &up), &coefficient(m, Trig::Cos));
                let w = sub(&scale(&q_next, &up), &coefficient(m, Trig::Sin));
                let p = mat_vec(&inv, &add(&scale(&w, &nn), &mat_vec(&self.a, &u)));
                let q = scale(&sub(&mat_vec(&self.a, &p), &u), &n_inv);
                for i in 0..d {
                    z[i].add_term(PoissonKey::new(m, n, Trig::Cos), p[i].clone());
                    z[i].add_term(PoissonKey::new(m, n, Trig::Sin), q[i].clone());
                }
                if m == 0 {
                    at_zero = add(&at_zero, &p);
                }
                (p_next, q_next) = (p, q);
            }
        }
        // The polynomial part in the basis of N ⊕ R: y = S⁻¹ z, ẏ = B y + S⁻¹ f.
        let k = self.neutral;
        let top = polynomial.keys().copied().max().unwrap_or(0);
        let g: Vec<Vec<C>> =
            (0..=top).map(|m| polynomial.get(&m).map_or_else(|| zeros(d), |f| mat_vec(&self.basis_inv, f))).collect();
        let mut y: Vec<PoissonSeries<C>> = vec![PoissonSeries::zero(); d];
        // R: B_R Y_m = (m + 1) Y_{m+1} − g_m from the top down.
        let mut next = zeros(d - k);
        for m in (0..=top).rev() {
            let up = C::from_rational(&rational(i64::from(m) + 1, 1));
            let rhs = sub(&scale(&next, &up), &g[m as usize][k..]);
            let ym = mat_vec(&self.a_range_inv, &rhs);
            for (j, c) in ym.iter().enumerate() {
                y[k + j].add_term(PoissonKey::new(m, 0, Trig::Cos), c.clone());
            }
            next = ym;
        }
        // N: y_N(0) makes z's neutral component at 0 that of `start`; then Picard, exact after k + 1 steps.
        let mut z0 = at_zero;
        for (m, yi) in y.iter().enumerate().skip(k) {
            let c = yi.at_zero();
            for (zi, row) in z0.iter_mut().zip(&self.basis) {
                *zi = zi.add(&row[m].mul(&c));
            }
        }
        let y0: Vec<C> = mat_vec(&self.basis_inv, &sub(start, &z0))[..k].to_vec();
        let g_neutral: Vec<PoissonSeries<C>> = (0..k)
            .map(|i| {
                let mut s = PoissonSeries::zero();
                for (m, gm) in g.iter().enumerate() {
                    s.add_term(PoissonKey::new(m as u32, 0, Trig::Cos), gm[i].clone());
                }
                s
            })
            .collect();
        let constant = |c: &C| PoissonSeries::constant(c.clone());
        let mut yn: Vec<PoissonSeries<C>> = y0.iter().map(constant).collect();
        for _ in 0..=k {
            yn = (0..k)
                .map(|i| {
                    let mut rate = g_neutral[i].clone();
                    for (j, yj) in yn.iter().enumerate() {
                        if !self.a_neutral[i][j].is_zero() {
                            rate = rate.add(&yj.mul_coefficient(&self.a_neutral[i][j]));
                        }
                    }
                    constant(&y0[i]).add(&rate.integrate())
                })
                .collect();
        }
        for (i, s) in yn.into_iter().enumerate() {
            y[i] = s;
        }
        // z += S y.
        for (i, zi) in z.iter_mut().enumerate() {
            for (j, yj) in y.iter().enumerate() {
                if !self.basis[i][j].is_zero() && !yj.is_empty() {
                    *zi = zi.add(&yj.mul_coefficient(&self.basis[i][j]));
                }
            }
        }
        Ok(z.iter().map(tidy_terms).collect())
    }

    /// (A² + n² I)⁻¹, or the resonance.
    fn harmonic_inverse(&self, n: u32) -> Result<Matrix<C>, SteadyFlowError> {
        let mut cache = self.harmonic_inverses.lock().map_err(|_| SteadyFlowError::Internal("a poisoned cache"))?;
        let inv = cache.entry(n).or_insert_with(|| {
            let n2 = C::from_rational(&rational(i64::from(n) * i64::from(n), 1));
            let mut m = mat_mul(&self.a, &self.a);
            for (i, row) in m.iter_mut().enumerate() {
                row[i] = row[i].add(&n2);
            }
            inverse(&m)
        });
        inv.clone().ok_or(SteadyFlowError::Resonance { harmonic: n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::RationalFunction;

    fn q(n: i64, d: i64) -> RationalFunction {
        RationalFunction::from_rational(&rational(n, d))
    }

    /// ż − A z − r, which must vanish.
    fn residual(
        a: &[Vec<RationalFunction>],
        r: &[PoissonSeries<RationalFunction>],
        z: &[PoissonSeries<RationalFunction>],
    ) -> Vec<PoissonSeries<RationalFunction>> {
        (0..a.len())
            .map(|i| {
                let mut acc = z[i].derivative().sub(&r[i]);
                for j in 0..a.len() {
                    acc = acc.sub(&z[j].mul_coefficient(&a[i][j]));
                }
                acc
            })
            .collect()
    }

    #[test]
    fn solves_with_complex_rates_a_neutral_direction_and_secular_growth() {
        // z0 neutral, driven by z1; (z1, z2) a damped oscillator with complex rates -1/2 ± i·√3/2.
        let z = q(0, 1);
        let a = vec![
            vec![z.clone(), q(1, 1), z.clone()],
            vec![z.clone(), z.clone(), q(1, 1)],
            vec![z.clone(), q(-1, 1), q(-1, 1)],
        ];
        let r = vec![
            PoissonSeries::one(),
            PoissonSeries::sin(1).add(&PoissonSeries::t_power(1)),
            PoissonSeries::cos(2).mul(&PoissonSeries::t_power(1)),
        ];
        let flow = SteadyFlow::new(a.clone()).unwrap();
        assert!(flow.has_transients());
        let start = [q(2, 3), q(5, 1), q(-1, 1)];
        let sol = flow.solve_from(&r, &start).unwrap();
        for (i, e) in residual(&a, &r, &sol).iter().enumerate() {
            assert!(e.is_empty(), "row {i}: {e}");
        }
        // The neutral direction N = span(e0); R = {z0 = -z1 - z2 ...}: the component along N at 0
        // in the basis is start's. Here N's projector along R reads z0 + z1 + ... : check through
        // the flow's own basis.
        let at0: Vec<RationalFunction> = sol.iter().map(|s| s.at_zero()).collect();
        let y = mat_vec(&flow.basis_inv, &sub(&at0, &start));
        assert!(y[0].is_zero(), "{y:?}");
        // The constant forcing of the neutral z0 grows secularly.
        assert!(sol[0].terms().any(|(k, _)| k.t_power >= 1 && k.harmonic == 0));
    }

    #[test]
    fn an_undamped_oscillation_at_a_forcing_harmonic_is_refused() {
        let a = vec![vec![q(0, 1), q(1, 1)], vec![q(-4, 1), q(0, 1)]];
        let flow = SteadyFlow::new(a).unwrap();
        let e = flow.solve_from(&[PoissonSeries::zero(), PoissonSeries::sin(2)], &[q(0, 1), q(0, 1)]).unwrap_err();
        assert_eq!(e, SteadyFlowError::Resonance { harmonic: 2 });
        // Off resonance it is solved.
        assert!(flow.solve_from(&[PoissonSeries::zero(), PoissonSeries::sin(1)], &[q(0, 1), q(0, 1)]).is_ok());
    }

    #[test]
    fn a_nilpotent_matrix_takes_the_start_and_a_regular_one_the_unique_solution() {
        let z = q(0, 1);
        let nil = vec![vec![z.clone(), q(1, 1)], vec![z.clone(), z.clone()]];
        let flow = SteadyFlow::new(nil.clone()).unwrap();
        assert!(!flow.has_transients());
        let r = vec![PoissonSeries::cos(1), PoissonSeries::one()];
        let start = [q(1, 2), q(3, 1)];
        let sol = flow.solve_from(&r, &start).unwrap();
        assert!(residual(&nil, &r, &sol).iter().all(PoissonSeries::is_empty));
        assert_eq!(sol.iter().map(|s| s.at_zero()).collect::<Vec<_>>(), start.to_vec());
        // Invertible A: one Poisson-series solution, whatever the start.
        let reg = vec![vec![q(-1, 1), q(2, 1)], vec![z.clone(), q(-3, 1)]];
        let flow = SteadyFlow::new(reg.clone()).unwrap();
        let a = flow.solve_from(&r, &start).unwrap();
        let b = flow.solve_from(&r, &[z.clone(), z]).unwrap();
        assert_eq!(a, b);
        assert!(residual(&reg, &r, &a).iter().all(PoissonSeries::is_empty));
    }
}
