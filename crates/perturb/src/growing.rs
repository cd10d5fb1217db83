//! Series that grow by one ε order per step of a perturbation recursion, kept from step to step
//! so that a step computes only what is new in it. At step k the unknowns' coefficients below
//! ε^k are known and the ε^k ones are still zero; for a series x without an ε⁰ part, the ε^j
//! coefficient of x^m (m ≥ 2) involves x's coefficients up to ε^(j−m+1) only, so every power's
//! coefficients below ε^k were final one step earlier, and only x itself changed below ε^k (in
//! its ε^(k−1) coefficient). Recomputing the powers in full at every step repeated every lower
//! order's products: 13–17 % of the torque recursion's instructions at order 4
//! (docs/performance-history.md).

use crate::series::{map_for, tidy_terms, ExpansionCoeff, SeriesOver};
use twistcar_algebra::{EpsSeries, PoissonSeries, Rational, Ring};

/// x⁰, x¹, …, x^k of a series x with x₀ = 0, through ε^k at step k.
pub(crate) struct GrowingPowers<C: ExpansionCoeff> {
    /// `powers[m][j]`: the ε^j coefficient of x^m, j ≤ k.
    powers: Vec<Vec<PoissonSeries<C>>>,
}

impl<C: ExpansionCoeff> GrowingPowers<C> {
    /// Step 0: x = 0, so x⁰ = 1 is the only power.
    pub fn new() -> Self {
        Self { powers: vec![vec![PoissonSeries::constant(C::one())]] }
    }

    /// Step k = `xs.len()`: x's coefficients x₀ = 0, x₁, …, x_{k−1} (x_k still taken as 0).
    /// The powers' new ε^k coefficients are independent of each other and form on all cores.
    pub fn advance(&mut self, xs: &[PoissonSeries<C>]) {
        let k = xs.len();
        debug_assert!(xs.first().is_some_and(|x0| x0.is_zero()), "x has an ε⁰ part");
        self.powers[0].push(PoissonSeries::zero());
        let x: Vec<PoissonSeries<C>> = xs.iter().cloned().chain([PoissonSeries::zero()]).collect();
        match self.powers.get_mut(1) {
            Some(x1) => *x1 = x,
            None => self.powers.push(x),
        }
        // x^k is new at this step: its coefficients below ε^k vanish, as x₀ = 0.
        if k >= 2 {
            self.powers.push(vec![PoissonSeries::zero(); k]);
        }
        let lower = &self.powers;
        let exponents: Vec<usize> = (2..=k).collect();
        let new = map_for::<C, _, _>(&exponents, |&m| {
            // (x^m)_k = Σ_{i=1}^{k−1} (x^{m−1})_{k−i} x_i, all factors from earlier steps; for
            // x² the sum is symmetric, so each product x_i x_{k−i} is formed once.
            let two = Rational::from_integer(2.into());
            let mut products = Vec::new();
            for (i, xi) in xs.iter().enumerate().skip(1) {
                let j = k - i;
                if m == 2 && j < i {
                    break;
                }
                let lower = &lower[m - 1][j];
                if !xi.is_zero() && !lower.is_zero() {
                    let product = lower.mul(xi);
                    products.push(if m == 2 && j != i { product.scale(&two) } else { product });
                }
            }
            tidy_terms(&PoissonSeries::sum_all(products))
        });
        for (m, c) in exponents.into_iter().zip(new) {
            self.powers[m].push(c);
        }
    }

    /// After the last step n: x's last coefficient x_n joins x¹ (no higher power involves it),
    /// and the powers x⁰…x^n through ε^n are returned.
    pub fn finish(mut self, xs: &[PoissonSeries<C>]) -> Vec<SeriesOver<C>> {
        let n = xs.len() - 1;
        if let (Some(x1), Some(xn)) = (self.powers.get_mut(1), xs.last()) {
            x1[n] = xn.clone();
        }
        self.powers.into_iter().map(|p| EpsSeries::new(p, n)).collect()
    }

    /// The ε^j coefficient of x^m at the current step (None past the powers kept).
    fn coefficient(&self, m: usize, j: usize) -> Option<&PoissonSeries<C>> {
        self.powers.get(m).and_then(|p| p.get(j))
    }
}

/// Σ a_m x^m for a model function's Taylor coefficients a in x, through ε^k at step k.
pub(crate) struct GrowingTaylor<C: ExpansionCoeff> {
    a: Vec<C>,
    coefficients: Vec<PoissonSeries<C>>,
}

impl<C: ExpansionCoeff> GrowingTaylor<C> {
    /// Step 0: x = 0, so the series is a₀.
    pub fn new(a: &[C]) -> Self {
        let a0 = a.first().cloned().unwrap_or_else(C::zero);
        Self { a: a.to_vec(), coefficients: vec![PoissonSeries::constant(a0)] }
    }

    /// Step k for every series in `all`, after `powers` advanced to it: a₁ x_{k−1} joins the
    /// ε^(k−1) coefficient, and the ε^k one is Σ_{m ≥ 2} a_m (x^m)_k. The series advance on all
    /// cores (the model's nine functions of x took 18 s one after the other at order 6).
    pub fn advance_all(all: &mut [&mut GrowingTaylor<C>], powers: &GrowingPowers<C>) {
        let updates = map_for::<C, _, _>(all, |t| t.next_coefficients(powers));
        for (t, (previous, new)) in all.iter_mut().zip(updates) {
            let k = t.coefficients.len();
            t.coefficients[k - 1] = previous;
            t.coefficients.push(new);
        }
    }

    /// The ε^(k−1) and ε^k coefficients at step k.
    fn next_coefficients(&self, powers: &GrowingPowers<C>) -> (PoissonSeries<C>, PoissonSeries<C>) {
        let k = self.coefficients.len();
        let mut previous = self.coefficients[k - 1].clone();
        if let (Some(a1), Some(x)) = (self.a.get(1).filter(|a1| !a1.is_zero()), powers.coefficient(1, k - 1)) {
            if !x.is_zero() {
                previous = previous.add(&x.mul_coefficient(a1));
            }
        }
        let mut terms = Vec::new();
        for (m, am) in self.a.iter().enumerate().skip(2) {
            match powers.coefficient(m, k) {
                Some(p) if !am.is_zero() && !p.is_zero() => terms.push(p.mul_coefficient(am)),
                _ => {}
            }
        }
        (previous, PoissonSeries::sum_all(terms))
    }

    /// The series through ε^k.
    pub fn series(&self) -> SeriesOver<C> {
        EpsSeries::new(self.coefficients.clone(), self.coefficients.len() - 1)
    }
}

/// v² for a series v with v₀ ≠ 0, through ε^k at step k.
pub(crate) struct GrowingSquare<C: ExpansionCoeff> {
    coefficients: Vec<PoissonSeries<C>>,
}

impl<C: ExpansionCoeff> GrowingSquare<C> {
    /// Step 0: v = v₀.
    pub fn new(v0: &PoissonSeries<C>) -> Self {
        Self { coefficients: vec![v0.mul(v0)] }
    }

    /// Step k = `vs.len()`: 2 v₀ v_{k−1} joins the ε^(k−1) coefficient, and the ε^k one is
    /// Σ_{i=1}^{k−1} v_i v_{k−i}.
    pub fn advance(&mut self, vs: &[PoissonSeries<C>]) {
        let k = vs.len();
        if k >= 2 {
            let cross = vs[0].mul(&vs[k - 1]);
            if !cross.is_zero() {
                self.coefficients[k - 1] = self.coefficients[k - 1].add(&cross).add(&cross);
            }
        }
        let products = (1..k).filter(|&i| !vs[i].is_zero() && !vs[k - i].is_zero()).map(|i| vs[i].mul(&vs[k - i]));
        self.coefficients.push(PoissonSeries::sum_all(products.collect()));
    }

    /// v² through ε^k.
    pub fn series(&self) -> SeriesOver<C> {
        EpsSeries::new(self.coefficients.clone(), self.coefficients.len() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use twistcar_algebra::{FactoredFraction, PoissonKey, RationalFunction, Trig};

    type P = PoissonSeries<FactoredFraction>;

    fn coefficient(text: &str) -> FactoredFraction {
        FactoredFraction::from_rational_function(&text.parse::<RationalFunction>().unwrap())
    }

    /// A Poisson series with symbolic coefficients, different at every order (and zero at
    /// some, as the torque series' ε-parity makes them).
    fn term(k: usize) -> P {
        if k % 3 == 2 {
            return P::zero();
        }
        let a = coefficient(&format!("(alpha + {k})/(beta + 1)"));
        let b = coefficient(&format!("{k}*alpha*beta - 1"));
        P::term(PoissonKey::new(0, k as u32 % 3, Trig::Sin), a).add(&P::term(PoissonKey::new(1, 1, Trig::Cos), b))
    }

    /// The full products, as the recursion computed them before.
    fn powers_in_full(xs: &[P], k: usize) -> Vec<SeriesOver<FactoredFraction>> {
        let x = EpsSeries::new(xs.to_vec(), k);
        let mut out = vec![EpsSeries::new(vec![P::constant(FactoredFraction::one())], k)];
        for m in 1..=k {
            out.push(out[m - 1].mul(&x));
        }
        out
    }

    fn same(a: &SeriesOver<FactoredFraction>, b: &SeriesOver<FactoredFraction>) -> bool {
        let canonical = |s: &SeriesOver<FactoredFraction>| crate::series::canonical(s);
        a.order() == b.order() && canonical(a) == canonical(b)
    }

    /// At every step the kept powers, Taylor series and square equal those formed in full from
    /// the coefficients known at that step, and after the last step the powers are x's.
    #[test]
    fn growing_series_equal_the_full_products_at_every_step() {
        let n = 6;
        let a: Vec<FactoredFraction> =
            (0..=n).map(|m| coefficient(&format!("{}/(alpha + {})", m as i64 - 2, m + 1))).collect();
        let mut xs = vec![P::zero()];
        let mut vs = vec![P::constant(coefficient("alpha + 2"))];
        let mut powers = GrowingPowers::new();
        let mut taylor = GrowingTaylor::new(&a);
        let mut square = GrowingSquare::new(&vs[0]);
        for k in 1..=n {
            powers.advance(&xs);
            GrowingTaylor::advance_all(&mut [&mut taylor], &powers);
            square.advance(&vs);
            let full = powers_in_full(&xs, k);
            for (m, p) in full.iter().enumerate() {
                let kept = EpsSeries::new((0..=k).map(|j| powers.coefficient(m, j).cloned().unwrap()).collect(), k);
                assert!(same(&kept, p), "x^{m} at step {k}");
            }
            let taylor_in_full = full
                .iter()
                .zip(&a)
                .fold(EpsSeries::new(vec![], k), |acc, (p, am)| acc.add(&p.mul_coefficient(&P::constant(am.clone()))));
            assert!(same(&taylor.series(), &taylor_in_full), "Σ a_m x^m at step {k}");
            let v = EpsSeries::new(vs.clone(), k);
            assert!(same(&square.series(), &v.mul(&v)), "v² at step {k}");
            xs.push(term(k));
            vs.push(term(k + 1));
        }
        let x = EpsSeries::new(xs.clone(), n);
        let last = powers.finish(&xs);
        assert_eq!(last.len(), n + 1);
        assert!(same(&last[1], &x) && same(&last[2], &x.mul(&x)), "the powers after the last step");
    }
}
