//! The forced linear problem every order of a general expansion solves: ż = A z + r(t),
//! z(0) = 0, A constant, r a Poisson series (terms t^j e^{μt} cos/sin(nt)).
//!
//! A is put in block-triangular form by permuting its variables (the strongly connected
//! components of "ż_i depends on z_j"), so that each block is solved after the blocks it depends
//! on. A block of one variable is the scalar ẏ = λ y + f; a block of two is diagonalized (or put
//! in Jordan form where its eigenvalues coincide) with its eigenvalues from the exact square root
//! of the discriminant. Each distinct nonzero eigenvalue becomes a basis rate of the Poisson keys
//! (μ1, μ2, … in the order the blocks are solved). The square root is the coefficient field's
//! ([`crate::ExpansionCoeff::sqrt`]): over Q(√D) ([`crate::Surd`]) a block with discriminant D
//! diagonalizes where over the rationals it does not. Larger irreducible blocks, eigenvalues
//! outside the field (complex ones, here) and more distinct nonzero eigenvalues than a key carries
//! ([`twistcar_algebra::MAX_RATES`]) are refused with the reason.

use crate::series::{solve_linear_on_cores, tidy_terms, ExpansionCoeff};
use std::fmt;
use twistcar_algebra::{rational, PoissonKey, PoissonSeries, Rate, Ring, Trig, MAX_RATES};

/// Why a linearization cannot be solved in closed form here: the reason, and where a 2×2
/// block's eigenvalues are irrational with a discriminant that is a number (at a parameter
/// point), that number — the field Q(√D) ([`crate::Surd`]) holds them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LinearFlowError(pub String, pub Option<Box<twistcar_algebra::Rational>>);

impl LinearFlowError {
    fn new(reason: String) -> Self {
        Self(reason, None)
    }
}

impl fmt::Display for LinearFlowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LinearFlowError {}

/// One irreducible block of the permuted matrix.
#[derive(Clone, Debug)]
enum Block<C> {
    /// ż_i = λ z_i + (earlier blocks) + r_i.
    One { i: usize, lambda: C, rate: Rate },
    /// (z_i, z_j) = S y with ẏ = diag(λ) y (or the Jordan form) + S⁻¹ f.
    Two { i: usize, j: usize, b: [[C; 2]; 2], lambda: C, lambda2: C, rates: [Rate; 2], jordan: bool },
}

/// ż = A z + r, z(0) = 0, solved exactly for a fixed A.
#[derive(Clone, Debug)]
pub struct LinearFlow<C> {
    a: Vec<Vec<C>>,
    blocks: Vec<Block<C>>,
    mu: Vec<C>,
}

impl<C: ExpansionCoeff> LinearFlow<C> {
    /// Prepares the solution for A (square); `names` name the variables in refusals.
    pub fn new(a: Vec<Vec<C>>, names: &[String]) -> Result<Self, LinearFlowError> {
        let n = a.len();
        // reach[i][j]: ż_i depends on z_j through a chain of nonzero entries.
        let mut reach: Vec<Vec<bool>> = (0..n).map(|i| (0..n).map(|j| !a[i][j].is_zero()).collect()).collect();
        for k in 0..n {
            let through_k = reach[k].clone();
            for row in reach.iter_mut().filter(|row| row[k]) {
                for (r, &via) in row.iter_mut().zip(&through_k) {
                    *r |= via;
                }
            }
        }
        let mut seen = vec![false; n];
        let mut components: Vec<Vec<usize>> = Vec::new();
        for i in 0..n {
            if seen[i] {
                continue;
            }
            let c: Vec<usize> = (0..n).filter(|&j| j == i || (reach[i][j] && reach[j][i])).collect();
            for &j in &c {
                seen[j] = true;
            }
            components.push(c);
        }
        // A component depends on another only if it reaches strictly more: fewer first.
        let closure = |c: &[usize]| (0..n).filter(|&j| c.contains(&j) || c.iter().any(|&i| reach[i][j])).count();
        components.sort_by_key(|c| closure(c));
        let mut mu: Vec<C> = Vec::new();
        let mut rate_of = |l: &C| -> Result<Rate, LinearFlowError> {
            if l.is_zero() {
                return Ok(Rate::ZERO);
            }
            let k = match mu.iter().position(|m| m.sub(l).is_zero()) {
                Some(k) => k,
                None => {
                    mu.push(l.clone());
                    mu.len() - 1
                }
            };
            Rate::basis(k).ok_or_else(|| {
                LinearFlowError::new(format!(
                    "the linearization has more than {MAX_RATES} distinct nonzero eigenvalues (transient rates)"
                ))
            })
        };
        let mut blocks = Vec::new();
        for c in components {
            match c[..] {
                [i] => {
                    let lambda = a[i][i].clone();
                    let rate = rate_of(&lambda)?;
                    blocks.push(Block::One { i, lambda, rate });
                }
                [i, j] => {
                    let b = [[a[i][i].clone(), a[i][j].clone()], [a[j][i].clone(), a[j][j].clone()]];
                    let trace = b[0][0].add(&b[1][1]);
                    let diff = b[0][0].sub(&b[1][1]);
                    let disc = diff.mul(&diff).add(&b[0][1].mul(&b[1][0]).scale(&rational(4, 1)));
                    let root = disc.sqrt().ok_or_else(|| {
                        let number = disc.to_rational_function().as_constant();
                        LinearFlowError(
                            format!(
                                "the eigenvalues of the linearization's ({}, {}) block are not rational{}",
                                names[i],
                                names[j],
                                match &number {
                                    Some(q) if *q < rational(0, 1) => " (they are complex: an oscillating transient)",
                                    _ => "",
                                }
                            ),
                            number.map(Box::new),
                        )
                    })?;
                    let half = rational(1, 2);
                    let lambda = trace.add(&root).scale(&half);
                    let lambda2 = trace.sub(&root).scale(&half);
                    let rates = [rate_of(&lambda)?, rate_of(&lambda2)?];
                    let jordan = root.is_zero();
                    blocks.push(Block::Two { i, j, b, lambda, lambda2, rates, jordan });
                }
                _ => {
                    let list: Vec<&str> = c.iter().map(|&k| names[k].as_str()).collect();
                    return Err(LinearFlowError::new(format!(
                        "the linearization couples {} irreducibly: its characteristic polynomial there has degree {} \
                         (eigenvalues of blocks larger than 2x2 are not found)",
                        list.join(", "),
                        list.len()
                    )));
                }
            }
        }
        Ok(Self { a, blocks, mu })
    }

    /// The basis rates μ1, μ2, … of the exp(μt) factors: the distinct nonzero eigenvalues, in
    /// the order their blocks are solved (none when every eigenvalue is 0).
    pub fn rates(&self) -> &[C] {
        &self.mu
    }

    /// The eigenvalues, one per variable (with multiplicity).
    pub fn eigenvalues(&self) -> Vec<C> {
        let mut out = Vec::new();
        for b in &self.blocks {
            match b {
                Block::One { lambda, .. } => out.push(lambda.clone()),
                Block::Two { lambda, lambda2, .. } => out.extend([lambda.clone(), lambda2.clone()]),
            }
        }
        out
    }

    /// z with ż = A z + r and z(0) = 0.
    pub fn solve(&self, r: &[PoissonSeries<C>]) -> Vec<PoissonSeries<C>> {
        let n = self.a.len();
        let mut z: Vec<Option<PoissonSeries<C>>> = vec![None; n];
        // The forcing of z_i: r_i and the variables of the blocks already solved.
        let forcing = |i: usize, z: &[Option<PoissonSeries<C>>]| -> PoissonSeries<C> {
            let mut f = r[i].clone();
            for (j, zj) in z.iter().enumerate() {
                if let Some(zj) = zj {
                    if !self.a[i][j].is_zero() {
                        f = f.add(&zj.mul_coefficient(&self.a[i][j]));
                    }
                }
            }
            f
        };
        for block in &self.blocks {
            match block {
                Block::One { i, lambda, rate } => {
                    let f = forcing(*i, &z);
                    z[*i] = Some(self.scalar(&f, lambda, *rate));
                }
                Block::Two { i, j, b, lambda, lambda2, rates, jordan } => {
                    let (fi, fj) = (forcing(*i, &z), forcing(*j, &z));
                    // Eigenvectors (b01, λ − b00); in the Jordan case e2 = (0, 1), (B − λ) e2 = e1.
                    let s0 = lambda.sub(&b[0][0]);
                    let b01 = &b[0][1];
                    let (zi, zj) = if *jordan {
                        // f = y1 e1 + y2 e2: y1 = fi / b01, y2 = fj − y1 s0.
                        let inv = b01.inv().expect("an irreducible 2x2 block has b01 != 0");
                        let g1 = fi.mul_coefficient(&inv);
                        let g2 = fj.sub(&g1.mul_coefficient(&s0));
                        let y2 = self.scalar(&g2, lambda, rates[0]);
                        let y1 = self.scalar(&g1.add(&y2), lambda, rates[0]);
                        (y1.mul_coefficient(b01), y1.mul_coefficient(&s0).add(&y2))
                    } else {
                        // S = [[b01, b01], [s0, s1]], det S = b01 (s1 − s0).
                        let s1 = lambda2.sub(&b[0][0]);
                        let det_inv = b01.mul(&s1.sub(&s0)).inv().expect("distinct eigenvalues, b01 != 0");
                        let g1 = fi.mul_coefficient(&s1).sub(&fj.mul_coefficient(b01)).mul_coefficient(&det_inv);
                        let g2 = fj.mul_coefficient(b01).sub(&fi.mul_coefficient(&s0)).mul_coefficient(&det_inv);
                        let y1 = self.scalar(&g1, lambda, rates[0]);
                        let y2 = self.scalar(&g2, lambda2, rates[1]);
                        (y1.add(&y2).mul_coefficient(b01), y1.mul_coefficient(&s0).add(&y2.mul_coefficient(&s1)))
                    };
                    z[*i] = Some(zi);
                    z[*j] = Some(zj);
                }
            }
        }
        z.into_iter().map(|c| tidy_terms(&c.unwrap_or_else(PoissonSeries::zero))).collect()
    }

    /// z with ż = A z + r and z(0) = `start`: z = start + w, ẇ = A w + (r + A start), w(0) = 0.
    pub fn solve_from(&self, r: &[PoissonSeries<C>], start: &[C]) -> Vec<PoissonSeries<C>> {
        if start.iter().all(|c| c.is_zero()) {
            return self.solve(r);
        }
        let forced: Vec<PoissonSeries<C>> = r
            .iter()
            .zip(&self.a)
            .map(|(ri, row)| {
                let push = row.iter().zip(start).fold(C::zero(), |acc, (a, c)| acc.add(&a.mul(c)));
                ri.add(&PoissonSeries::constant(push))
            })
            .collect();
        self.solve(&forced)
            .into_iter()
            .zip(start)
            .map(|(w, c)| tidy_terms(&w.add(&PoissonSeries::constant(c.clone()))))
            .collect()
    }

    /// ẏ = λ y + f with y(0) = 0: the particular solution less its start times e^{λt}.
    fn scalar(&self, f: &PoissonSeries<C>, lambda: &C, rate: Rate) -> PoissonSeries<C> {
        let y = solve_linear_on_cores(f, lambda, &self.mu);
        let start = y.at_zero();
        y.sub(&PoissonSeries::term(PoissonKey::with_rate(0, 0, Trig::Cos, rate), start))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::RationalFunction;

    fn q(n: i64, d: i64) -> RationalFunction {
        RationalFunction::from_rational(&rational(n, d))
    }

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("z{i}")).collect()
    }

    /// ż − A z − r, which must vanish, with the rates' values.
    fn residual(
        flow: &LinearFlow<RationalFunction>,
        a: &[Vec<RationalFunction>],
        r: &[PoissonSeries<RationalFunction>],
        z: &[PoissonSeries<RationalFunction>],
    ) -> Vec<PoissonSeries<RationalFunction>> {
        (0..a.len())
            .map(|i| {
                let mut acc = z[i].derivative_with_rates(flow.rates()).sub(&r[i]);
                for j in 0..a.len() {
                    acc = acc.sub(&z[j].mul_coefficient(&a[i][j]));
                }
                acc
            })
            .collect()
    }

    fn check(a: Vec<Vec<RationalFunction>>, r: Vec<PoissonSeries<RationalFunction>>) -> LinearFlow<RationalFunction> {
        let flow = LinearFlow::new(a.clone(), &names(a.len())).unwrap();
        let z = flow.solve(&r);
        for (i, e) in residual(&flow, &a, &r, &z).iter().enumerate() {
            assert!(e.is_zero(), "row {i}: {e}");
        }
        for zi in &z {
            assert!(zi.at_zero().is_zero());
        }
        flow
    }

    #[test]
    fn triangular_with_a_neutral_direction_and_a_decaying_one() {
        // ż0 = z1 + sin t, ż1 = −2 z1 + 1: z0 grows like t, z1 decays to 1/2.
        let a = vec![vec![q(0, 1), q(1, 1)], vec![q(0, 1), q(-2, 1)]];
        let flow = check(a, vec![PoissonSeries::sin(1), PoissonSeries::one()]);
        assert_eq!(flow.eigenvalues(), vec![q(-2, 1), q(0, 1)]);
    }

    #[test]
    fn two_by_two_blocks_distinct_and_repeated() {
        // [[0, 1], [-2, -3]]: eigenvalues −1, −2.
        let a = vec![vec![q(0, 1), q(1, 1)], vec![q(-2, 1), q(-3, 1)]];
        let mut forcing = PoissonSeries::sin(1);
        forcing = forcing.add(&PoissonSeries::t_power(1));
        let flow = check(a, vec![forcing.clone(), PoissonSeries::cos(2)]);
        let e = flow.eigenvalues();
        assert!(e.len() == 2 && e.contains(&q(-1, 1)) && e.contains(&q(-2, 1)), "{e:?}");
        // [[0, 1], [-1, -2]]: −1 twice (Jordan).
        let a = vec![vec![q(0, 1), q(1, 1)], vec![q(-1, 1), q(-2, 1)]];
        check(a, vec![forcing, PoissonSeries::one()]);
        // A nilpotent chain with resonant constant forcing: secular terms.
        let z = q(0, 1);
        let a = vec![
            vec![z.clone(), z.clone(), q(1, 1)],
            vec![z.clone(), z.clone(), q(1, 1)],
            vec![z.clone(), z.clone(), z],
        ];
        check(a, vec![PoissonSeries::zero(), PoissonSeries::sin(1), PoissonSeries::one()]);
    }

    #[test]
    fn a_given_start_is_taken_and_the_equation_still_holds() {
        // The 2x2 block with eigenvalues -1, -2, and the triangular one with a neutral direction.
        for a in [
            vec![vec![q(0, 1), q(1, 1)], vec![q(-2, 1), q(-3, 1)]],
            vec![vec![q(0, 1), q(1, 1)], vec![q(0, 1), q(-2, 1)]],
        ] {
            let flow = LinearFlow::new(a.clone(), &names(2)).unwrap();
            let r = vec![PoissonSeries::sin(1), PoissonSeries::one()];
            let start = [q(1, 3), q(-5, 2)];
            let z = flow.solve_from(&r, &start);
            for (i, e) in residual(&flow, &a, &r, &z).iter().enumerate() {
                assert!(e.is_zero(), "row {i}: {e}");
            }
            for (zi, c) in z.iter().zip(&start) {
                assert_eq!(&zi.at_zero(), c);
            }
            // A zero start is the plain solve, term for term.
            assert_eq!(flow.solve_from(&r, &[q(0, 1), q(0, 1)]), flow.solve(&r));
        }
    }

    #[test]
    fn refusals_say_why() {
        // Rotation: complex eigenvalues.
        let a = vec![vec![q(0, 1), q(1, 1)], vec![q(-1, 1), q(0, 1)]];
        let e = LinearFlow::new(a, &names(2)).unwrap_err();
        assert!(e.0.contains("complex"), "{e}");
        // A 3-cycle.
        let z = q(0, 1);
        let o = q(1, 1);
        let a =
            vec![vec![z.clone(), o.clone(), z.clone()], vec![z.clone(), z.clone(), o.clone()], vec![o, z.clone(), z]];
        let e = LinearFlow::new(a, &names(3)).unwrap_err();
        assert!(e.0.contains("z0, z1, z2") && e.0.contains("degree 3"), "{e}");
        // More distinct nonzero rates than a key carries.
        let n = MAX_RATES + 1;
        let diagonal = |n: usize| -> Vec<Vec<RationalFunction>> {
            (0..n).map(|i| (0..n).map(|j| if i == j { q(-(i as i64) - 1, 1) } else { q(0, 1) }).collect()).collect()
        };
        let e = LinearFlow::new(diagonal(n), &names(n)).unwrap_err();
        assert!(e.0.contains(&format!("more than {MAX_RATES} distinct")), "{e}");
        // As many as it carries are solved.
        LinearFlow::new(diagonal(MAX_RATES), &names(MAX_RATES)).unwrap();
    }

    #[test]
    fn three_distinct_rates_coupled_and_repeated() {
        // A decoupled rate -1, the 2x2 block [[0, 1], [-6, -5]] (rates -2, -3) forced by z0, and
        // a fourth variable decaying at -2 again (the same basis rate): three basis rates.
        let z = q(0, 1);
        let a = vec![
            vec![q(-1, 1), z.clone(), z.clone(), z.clone()],
            vec![q(1, 1), z.clone(), q(1, 1), z.clone()],
            vec![z.clone(), q(-6, 1), q(-5, 1), z.clone()],
            vec![z.clone(), q(1, 1), z.clone(), q(-2, 1)],
        ];
        let r = vec![PoissonSeries::one(), PoissonSeries::sin(1), PoissonSeries::t_power(1), PoissonSeries::cos(2)];
        let flow = check(a, r);
        let mut rates = flow.rates().to_vec();
        rates.sort_by_key(|x| x.as_constant());
        assert_eq!(rates, vec![q(-3, 1), q(-2, 1), q(-1, 1)]);
    }
}
