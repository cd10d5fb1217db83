//! A function of the shape under a gait, kept as an ε-series whose coefficients are sums of
//! scalars times rational trig polynomials: f(φ, φ̇, φ̈) under φ = φ0 + ε g(t) has ε^k
//! coefficient Σ c · g^m ġ^i g̈^j (m + i + j = k), one scalar c (a Taylor coefficient of f's part
//! in φ̇^i φ̈^j) per monomial, while its Poisson series has a term per harmonic, each a rational
//! multiple of those few scalars.
//!
//! Multiplying such a function by a series w the expansion computes (the speed v, its square)
//! takes c · (s · w) for each piece (c, s): s · w only scales w's coefficients by rationals, and
//! each of its terms is then multiplied by c once, where the product of the summed series
//! multiplied every harmonic's coefficient by every term of w and summed those products.

use crate::series::SeriesOver;
use twistcar_algebra::{EpsSeries, PoissonSeries, Rational, Ring};

/// The ε^k coefficients as pieces (scalar, rational trig polynomial), through ε^order.
#[derive(Clone, Debug)]
pub(crate) struct GaitSeries<C> {
    pieces: Vec<Vec<(C, PoissonSeries<Rational>)>>,
    order: usize,
}

impl<C: Ring> GaitSeries<C> {
    /// Zero through ε^order.
    pub(crate) fn zero(order: usize) -> Self {
        Self { pieces: vec![Vec::new(); order + 1], order }
    }

    /// Adds c · s to the ε^k coefficient (k ≤ order).
    pub(crate) fn push(&mut self, k: usize, c: C, s: PoissonSeries<Rational>) {
        self.pieces[k].push((c, s));
    }

    /// The ε^k coefficient as one Poisson series (its pieces summed in order).
    pub(crate) fn coeff(&self, k: usize) -> PoissonSeries<C> {
        let mut out = PoissonSeries::zero();
        for (c, s) in self.pieces.get(k).into_iter().flatten() {
            out = out.add(&s.map(|q| c.scale(q)));
        }
        out
    }

    /// The series with its coefficients summed.
    pub(crate) fn to_series(&self) -> SeriesOver<C> {
        EpsSeries::new((0..=self.order).map(|k| self.coeff(k)).collect(), self.order)
    }

    /// The parts of the ε^k coefficient of self · w from self's orders i ≥ `from`, where
    /// `w(j)` is w's ε^j coefficient: c · (s · w(k − i)) per piece (c, s) of order i.
    pub(crate) fn product_parts<'a>(
        &self,
        k: usize,
        from: usize,
        w: impl Fn(usize) -> Option<&'a PoissonSeries<C>>,
    ) -> Vec<PoissonSeries<C>>
    where
        C: 'a,
    {
        Self::parts_all(&[self], k, from, w).pop().expect("one function")
    }

    /// [`GaitSeries::product_parts`] of each function, each s · w(k − i) formed once for all
    /// the functions whose pieces share that trig polynomial s.
    fn parts_all<'a>(
        functions: &[&Self],
        k: usize,
        from: usize,
        w: impl Fn(usize) -> Option<&'a PoissonSeries<C>>,
    ) -> Vec<Vec<PoissonSeries<C>>>
    where
        C: 'a,
    {
        let mut parts: Vec<Vec<PoissonSeries<C>>> = vec![Vec::new(); functions.len()];
        for i in from..=k {
            let Some(wj) = w(k - i).filter(|wj| !wj.is_zero()) else { continue };
            let mut scaled: Vec<(&PoissonSeries<Rational>, PoissonSeries<C>)> = Vec::new();
            for (f, function) in functions.iter().enumerate() {
                for (c, s) in function.pieces.get(i).into_iter().flatten().filter(|(c, _)| !c.is_zero()) {
                    let at = scaled.iter().position(|(t, _)| *t == s).unwrap_or_else(|| {
                        scaled.push((s, wj.scaled_by(s)));
                        scaled.len() - 1
                    });
                    parts[f].push(scaled[at].1.map(|x| x.mul(c)));
                }
            }
        }
        parts
    }

    /// The lowest order with a piece of nonzero scalar (None: zero).
    pub(crate) fn valuation(&self) -> Option<usize> {
        self.pieces.iter().position(|order| order.iter().any(|(c, _)| !c.is_zero()))
    }

    /// self · v, through self's order and as far as v's reaches (v through ε^m gives the product
    /// through ε^(m + self's valuation)).
    pub(crate) fn mul(&self, v: &SeriesOver<C>) -> SeriesOver<C> {
        Self::mul_all(&[self], v).pop().expect("one product")
    }

    /// The products of several functions with one series v, each as [`GaitSeries::mul`]: a trig
    /// polynomial that pieces of several functions share (functions of φ alone all have sin^m t)
    /// scales each of v's coefficients once for all of them.
    pub(crate) fn mul_all(functions: &[&Self], v: &SeriesOver<C>) -> Vec<SeriesOver<C>> {
        let orders: Vec<usize> =
            functions.iter().map(|f| f.order.min(v.order().saturating_add(f.valuation().unwrap_or(0)))).collect();
        let mut coefficients: Vec<Vec<PoissonSeries<C>>> = vec![Vec::new(); functions.len()];
        for k in 0..=orders.iter().copied().max().unwrap_or(0) {
            // Only the functions whose product reaches ε^k.
            let reaching: Vec<usize> = (0..functions.len()).filter(|&f| k <= orders[f]).collect();
            let these: Vec<&Self> = reaching.iter().map(|&f| functions[f]).collect();
            let parts = Self::parts_all(&these, k, 0, |j| v.coefficients().get(j));
            for (f, p) in reaching.into_iter().zip(parts) {
                coefficients[f].push(PoissonSeries::sum_all(p));
            }
        }
        coefficients.into_iter().zip(orders).map(|(c, order)| EpsSeries::new(c, order)).collect()
    }

    /// Every scalar, in a fixed order (that of [`GaitSeries::with_scalars`]).
    pub(crate) fn scalars(&self) -> impl Iterator<Item = &C> {
        self.pieces.iter().flatten().map(|(c, _)| c)
    }

    /// The same pieces with their scalars taken from `next` in [`GaitSeries::scalars`]' order
    /// (a missing one is zero).
    pub(crate) fn with_scalars<D: Ring>(&self, next: &mut impl Iterator<Item = D>) -> GaitSeries<D> {
        let pieces = self
            .pieces
            .iter()
            .map(|order| order.iter().map(|(_, s)| (next.next().unwrap_or_else(D::zero), s.clone())).collect())
            .collect();
        GaitSeries { pieces, order: self.order }
    }
}

#[cfg(test)]
mod tests {
    use super::GaitSeries;
    use crate::series::{gait_input_series, gait_series, SeriesOver};
    use crate::OperatingAngle;
    use twistcar_algebra::{EpsSeries, FactoredFraction, PoissonKey, PoissonSeries, Rational, Ring, Trig};
    use twistcar_model::ShapeFunction;

    fn rational(n: i64, d: i64) -> Rational {
        Rational::new(n.into(), d.into())
    }

    /// A series with a symbolic coefficient at every order from 1 on, and a t term.
    fn speed(order: usize) -> SeriesOver<FactoredFraction> {
        let c = |text: String| FactoredFraction::from_rational_function(&text.parse().unwrap());
        let coefficients = (0..=order)
            .map(|k| {
                let a = PoissonSeries::term(PoissonKey::new(0, k as u32 % 3, Trig::Cos), c(format!("v0 + {k}*alpha")));
                a.add(&PoissonSeries::term(PoissonKey::new(1, 1, Trig::Sin), c(format!("beta/(1 - alpha)^{k}"))))
            })
            .collect();
        EpsSeries::new(coefficients, order)
    }

    /// A function of φ, φ̇ and φ̈ (several pieces per order) about an angle that is not
    /// straight, under a gait of two harmonics: its pieces sum to the series of the function,
    /// and multiply as that series does, with v given through a lower order as far as the
    /// lowest order of the function allows; mapping the scalars back changes nothing.
    #[test]
    fn pieces_multiply_as_their_sum_does() {
        let f = ShapeFunction::parse("(alpha*sin_phi + phidot*cos_phi^2 - beta*phiddot*phidot)/(2 + beta*cos_phi)")
            .unwrap();
        let f = f.mul(&ShapeFunction::parse("phidot").unwrap());
        let s0 = OperatingAngle::atan2(&rational(4, 1), &rational(3, 1)).unwrap();
        let gait = PoissonSeries::sin(1).add(&PoissonSeries::<Rational>::cos(2).scale(&rational(1, 3)));
        let n = 6;
        let pieces: GaitSeries<FactoredFraction> = gait_series(&f, s0, n, &gait).unwrap();
        let summed = gait_input_series::<FactoredFraction>(&f, s0, n, &gait).unwrap();
        assert!(pieces.to_series().sub(&summed).coefficients().iter().all(Ring::is_zero));
        assert_eq!(pieces.valuation(), Some(1));
        assert!((0..=n).any(|k| pieces.pieces[k].len() > 1), "several pieces at some order");
        let v = speed(n);
        let zero = |s: &SeriesOver<FactoredFraction>| s.coefficients().iter().all(Ring::is_zero);
        let product = pieces.mul(&v);
        assert_eq!(product.order(), n);
        assert!(!zero(&product) && zero(&product.sub(&summed.mul(&v))));
        let short = pieces.mul(&v.truncate(n - 1));
        assert_eq!(short.order(), n, "v through ε^(n−1) gives the product through ε^n");
        assert!(zero(&short.sub(&summed.mul(&v))));
        let again = pieces.with_scalars(&mut pieces.scalars().cloned().collect::<Vec<_>>().into_iter());
        assert!(zero(&again.mul(&v).sub(&product)));
        // Together with a function of φ alone (sharing the trig polynomials sin^m t of some
        // pieces, and starting at ε⁰): each product as alone.
        let g = ShapeFunction::parse("(1 + alpha*cos_phi)/(3 - sin_phi)").unwrap();
        let g: GaitSeries<FactoredFraction> = gait_series(&g, s0, n - 1, &gait).unwrap();
        for w in [v.clone(), v.truncate(n - 2)] {
            let both = GaitSeries::mul_all(&[&pieces, &g], &w);
            let alone = [pieces.mul(&w), g.mul(&w)];
            for (x, y) in both.iter().zip(&alone) {
                assert_eq!(x.order(), y.order());
                assert!(!zero(x) && zero(&x.sub(y)));
            }
            assert!(zero(&both[1].sub(&g.to_series().mul(&w))));
        }
    }
}
