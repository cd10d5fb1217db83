//! The integration constant of the body angle θ at one order, from the momenta's own equation.
//!
//! θ_k = y_k − y_k(0), y_k the particular solution of ẏ = θ̇_k (`solve_linear` with λ = 0). Summed
//! term by term, y_k(0) is a sum whose items cancel only in the total: the sleigh's order 5 had
//! items of 2.7 million terms for a constant of 200 000, five of the run's seven minutes. But
//! θ̇_k = e·p_k + r_k, with e = ∂θ̇/∂p at the base and r_k made of lower orders only, and the order-k
//! momenta solve ṗ_k = J p_k + g_k. Where Jᵀw = e has a solution, e·p_k = wᵀ(ṗ_k − g_k), and the
//! particular solution of a derivative ż is z less its resonant constant
//! (`PoissonSeries::resonant_constant`), so
//! y_k(0) = wᵀ(p_k(0) − p̄_k) + P(r_k − wᵀg_k)(0), p̄_k the resonant constants of p_k:
//! nothing of p_k but its start and those constants enters the sum.
//!
//! Owns that identity. Knows nothing of the model (e, J, the series are handed in) nor of how p_k
//! was solved, only that it starts at the given start.

use crate::exact_matrix::{solve_consistent, transpose};
use crate::series::{solve_linear_on_cores, ExpansionCoeff};
use twistcar_algebra::{PoissonSeries, Ring};

/// θ̇'s linear part e at the base and a w with Jᵀw = e.
pub(crate) struct AngleConstant<C> {
    linear: Vec<C>,
    weights: Vec<C>,
}

impl<C: ExpansionCoeff> AngleConstant<C> {
    /// For the linearization `jacobian` (J) and θ̇'s linear part `linear` (e); `None` where Jᵀw = e
    /// has no solution (the plain sum is then the only way).
    pub(crate) fn new(jacobian: &[Vec<C>], linear: Vec<C>) -> Option<Self> {
        let weights = solve_consistent(&transpose(&jacobian.to_vec()), &linear)?;
        Some(Self { linear, weights })
    }

    /// y(0), y the particular solution of ẏ = `thetadot` (the basis rates' values `mu`), for the
    /// same order's momenta `p`, which solve ṗ = J p + `forcing` from p(0) = `start`.
    pub(crate) fn at_zero(
        &self,
        thetadot: &PoissonSeries<C>,
        p: &[PoissonSeries<C>],
        forcing: &[PoissonSeries<C>],
        start: &[C],
        mu: &[C],
    ) -> C {
        // θ̇ − e·p − wᵀg one series at a time: gathering all first would bring every coefficient
        // of a key to one denominator before anything cancels.
        let mut rest = thetadot.clone();
        for (e, pj) in self.linear.iter().zip(p) {
            if !e.is_zero() {
                rest = rest.sub(&pj.mul_coefficient(e));
            }
        }
        for (w, gj) in self.weights.iter().zip(forcing) {
            if !w.is_zero() {
                rest = rest.sub(&gj.mul_coefficient(w));
            }
        }
        let mut value = solve_linear_on_cores(&rest, &C::zero(), mu).at_zero();
        for ((w, pj), s) in self.weights.iter().zip(p).zip(start) {
            if !w.is_zero() {
                value = value.add(&w.mul(&s.sub(&pj.resonant_constant(mu))));
            }
        }
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_flow::LinearFlow;
    use twistcar_algebra::{rational, Polynomial, RationalFunction};

    fn q(n: i64, d: i64) -> RationalFunction {
        RationalFunction::from_rational(&rational(n, d))
    }

    fn series(text: &str) -> PoissonSeries<RationalFunction> {
        let mut s = PoissonSeries::zero();
        for part in text.split('+') {
            let (c, what) = part.trim().split_once(' ').unwrap_or((part.trim(), "1"));
            let (n, d) = c.split_once('/').unwrap_or((c, "1"));
            let c = q(n.parse().unwrap(), d.parse().unwrap());
            let term = match what {
                "1" => PoissonSeries::one(),
                "t" => PoissonSeries::t_power(1),
                w if w.starts_with("cos") => PoissonSeries::cos(w[3..].parse().unwrap()),
                w => PoissonSeries::sin(w[3..].parse().unwrap()),
            };
            s = s.add(&term.mul_coefficient(&c));
        }
        s
    }

    /// A two-momentum system with a neutral direction, a decaying one (symbolic rate −a) and a
    /// coupling, started off the base: the constant from the identity equals the plain value.
    #[test]
    fn equals_the_particular_solutions_value_at_zero() {
        let a = RationalFunction::from_polynomial(Polynomial::var("a"));
        let jacobian = vec![vec![q(0, 1), q(1, 3)], vec![q(0, 1), a.neg()]];
        let names = ["p1".to_string(), "p2".to_string()];
        let flow = LinearFlow::new(jacobian.clone(), &names).unwrap();
        let mu = flow.rates().to_vec();
        let forcing = vec![series("1/2 cos1 + 3 sin2 + 1/5"), series("2 + -1 sin1 + 1/7 cos3 + 1 t")];
        let start = vec![q(2, 3), q(-1, 4)];
        let p = flow.solve_from(&forcing, &start);
        // θ̇ = e·p + r, r of lower orders (here any series); e ⊥ ker J = (1, 0), w = (−6, 0):
        // the neutral momentum's equation carries the constant.
        let linear = vec![q(0, 1), q(-2, 1)];
        let rest = series("1/3 cos1 + 5 sin3 + 1/9 + 2 t");
        let mut thetadot = rest.clone();
        for (e, pj) in linear.iter().zip(&p) {
            thetadot = thetadot.add(&pj.mul_coefficient(e));
        }
        let constant = AngleConstant::new(&jacobian, linear).unwrap();
        assert_eq!(constant.weights, vec![q(-6, 1), q(0, 1)]);
        let plain = thetadot.solve_linear(&RationalFunction::zero(), &mu).at_zero();
        assert!(!plain.is_zero());
        assert_eq!(constant.at_zero(&thetadot, &p, &forcing, &start, &mu), plain);
    }

    #[test]
    fn refuses_a_linear_part_outside_the_transposes_range() {
        // J = [[0, 0], [0, 1]]: Jᵀw = (1, 0) has no solution.
        let jacobian = vec![vec![q(0, 1), q(0, 1)], vec![q(0, 1), q(1, 1)]];
        assert!(AngleConstant::new(&jacobian, vec![q(1, 1), q(0, 1)]).is_none());
    }
}
