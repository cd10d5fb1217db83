//! Truncated power series in ε over any coefficient ring.

use crate::ratfun::AlgebraError;
use crate::ring::{Field, Rational, Ring};
use num_bigint::BigInt;

/// c₀ + c₁ ε + … + c_N ε^N + O(ε^(N+1)).
///
/// The truncation order N travels with the value: operations keep the smaller order of their
/// operands, and exact values (constants made by [`Ring::one`], [`EpsSeries::exact`]) have
/// order `usize::MAX`, so they never truncate anything.
///
/// ```
/// use twistcar_algebra::{EpsSeries, Rational, Ring, rational};
/// let x = EpsSeries::<Rational>::eps(6);
/// let (s, c) = (x.sin().unwrap(), x.cos().unwrap());
/// assert_eq!(s.mul(&s).add(&c.mul(&c)), EpsSeries::one().truncate(6));
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct EpsSeries<C> {
    /// Coefficients c₀…, without trailing zeros; at most order + 1 of them.
    coeffs: Vec<C>,
    order: usize,
}

impl<C: Ring> EpsSeries<C> {
    /// Σ `coeffs[k]` ε^k + O(ε^(order+1)); coefficients beyond the order are dropped.
    pub fn new(mut coeffs: Vec<C>, order: usize) -> Self {
        if coeffs.len() > order.saturating_add(1) {
            coeffs.truncate(order + 1);
        }
        while coeffs.last().is_some_and(Ring::is_zero) {
            coeffs.pop();
        }
        Self { coeffs, order }
    }
    /// An exact (untruncated) polynomial in ε.
    pub fn exact(coeffs: Vec<C>) -> Self {
        Self::new(coeffs, usize::MAX)
    }
    /// The constant c, exact.
    pub fn constant(c: C) -> Self {
        Self::exact(vec![c])
    }
    /// ε itself, truncated at `order`.
    pub fn eps(order: usize) -> Self {
        Self::new(vec![C::zero(), C::one()], order)
    }
    /// The truncation order N (`usize::MAX` when exact).
    pub fn order(&self) -> usize {
        self.order
    }
    /// The coefficient of ε^k (zero beyond the stored ones).
    pub fn coeff(&self, k: usize) -> C {
        self.coeffs.get(k).cloned().unwrap_or_else(C::zero)
    }
    /// The stored coefficients c₀, c₁, ….
    pub fn coefficients(&self) -> &[C] {
        &self.coeffs
    }
    /// The same series truncated at a lower order.
    pub fn truncate(&self, order: usize) -> Self {
        Self::new(self.coeffs.clone(), order.min(self.order))
    }
    /// Smallest k with c_k ≠ 0 (None for zero).
    pub fn valuation(&self) -> Option<usize> {
        self.coeffs.iter().position(|c| !c.is_zero())
    }
    /// Applies `f` to every coefficient.
    pub fn map<D: Ring>(&self, f: impl Fn(&C) -> D) -> EpsSeries<D> {
        EpsSeries::new(self.coeffs.iter().map(f).collect(), self.order)
    }
    /// The coefficient of ε^k in self · other, without the product's other coefficients
    /// ([`Ring::mul`] forms each of its coefficients so).
    pub fn product_coeff(&self, other: &Self, k: usize) -> C {
        Self::products_coeff(&[(self, other)], k)
    }
    /// The coefficient of ε^k in Σ aᵢ · bᵢ over the `pairs`, every product of coefficients
    /// summed together ([`Ring::sum_of_products`]).
    pub fn products_coeff(pairs: &[(&Self, &Self)], k: usize) -> C {
        let mut products = Vec::new();
        for (a, b) in pairs {
            if k > a.order.min(b.order) {
                continue;
            }
            for (i, x) in a.coeffs.iter().enumerate().take(k + 1) {
                match b.coeffs.get(k - i) {
                    Some(y) if !x.is_zero() && !y.is_zero() => products.push((x, y)),
                    _ => {}
                }
            }
        }
        C::sum_of_products(&products)
    }
    /// self · self, each product of two different coefficients formed once and doubled (half
    /// the products of [`Ring::mul`]).
    pub fn square(&self) -> Self {
        let two = Rational::from_integer(BigInt::from(2));
        let len = (2 * self.coeffs.len()).saturating_sub(1).min(self.order.saturating_add(1));
        let coefficient = |k: usize| {
            let mut products = Vec::new();
            for i in 0..=k / 2 {
                match (self.coeffs.get(i), self.coeffs.get(k - i)) {
                    (Some(x), Some(y)) if !x.is_zero() && !y.is_zero() => {
                        let p = x.mul(y);
                        products.push(if 2 * i == k { p } else { p.scale(&two) });
                    }
                    _ => {}
                }
            }
            C::sum_all(products)
        };
        Self::new((0..len).map(coefficient).collect(), self.order)
    }
    /// Multiplies every coefficient by `c`.
    pub fn mul_coefficient(&self, c: &C) -> Self {
        self.map(|x| x.mul(c))
    }
    /// d/dε (the order drops by one).
    pub fn derivative(&self) -> Self {
        let coeffs = self
            .coeffs
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, c)| c.scale(&Rational::from_integer(BigInt::from(k))))
            .collect();
        Self::new(coeffs, self.order.saturating_sub(1))
    }
    /// Σ c_k x^k for a value x in the coefficient ring (Horner).
    pub fn eval(&self, x: &C) -> C {
        self.coeffs.iter().rev().fold(C::zero(), |acc, c| acc.mul(x).add(c))
    }

    /// f(self) for f = Σ a_k x^k (a_k given as rationals), valid when self has no constant term.
    fn compose_taylor(&self, a: impl Fn(usize) -> Rational) -> Result<Self, AlgebraError> {
        if !self.coeff(0).is_zero() {
            return Err(AlgebraError::NonzeroConstantTerm);
        }
        let n = self.order;
        if n == usize::MAX && !self.coeffs.is_empty() {
            return Err(AlgebraError::InfiniteSeries);
        }
        let mut acc = Self::new(vec![C::from_rational(&a(0))], n);
        let mut power = Self::new(vec![C::one()], n);
        let v = self.valuation().unwrap_or(usize::MAX);
        let mut k: usize = 1;
        while v != usize::MAX && k.saturating_mul(v) <= n {
            power = power.mul(self);
            let ak = a(k);
            if ak != Rational::from_integer(0.into()) {
                acc = acc.add(&power.scale(&ak));
            }
            k += 1;
        }
        Ok(acc)
    }

    /// sin(self), for self without constant term.
    pub fn sin(&self) -> Result<Self, AlgebraError> {
        self.compose_taylor(|k| if k % 2 == 1 { sign(k / 2) / factorial(k) } else { Rational::from_integer(0.into()) })
    }
    /// cos(self), for self without constant term.
    pub fn cos(&self) -> Result<Self, AlgebraError> {
        self.compose_taylor(|k| if k % 2 == 0 { sign(k / 2) / factorial(k) } else { Rational::from_integer(0.into()) })
    }
    /// (cos(self), sin(self)) together, for self without constant term, by the recurrences of
    /// c' = −x' s and s' = x' c: k c_k = −Σ_{j=1}^{k} j x_j s_(k−j), k s_k = Σ j x_j c_(k−j),
    /// each coefficient one sum of products ([`Ring::sum_of_products`]), O(n²) products in all
    /// where the Taylor series of each take the powers of self (O(n³)).
    pub fn cos_sin(&self) -> Result<(Self, Self), AlgebraError> {
        if !self.coeff(0).is_zero() {
            return Err(AlgebraError::NonzeroConstantTerm);
        }
        let n = self.order;
        if n == usize::MAX && !self.coeffs.is_empty() {
            return Err(AlgebraError::InfiniteSeries);
        }
        // j x_j, for j ≥ 1 (x_0 is zero).
        let weighted: Vec<C> = self
            .coeffs
            .iter()
            .enumerate()
            .map(|(j, x)| if j <= 1 || x.is_zero() { x.clone() } else { x.scale(&Rational::from_integer(j.into())) })
            .collect();
        let (mut cos, mut sin) = (vec![C::one()], vec![C::zero()]);
        let last = if self.coeffs.is_empty() { 0 } else { n };
        for k in 1..=last {
            let sum = |other: &[C]| {
                let pairs: Vec<(&C, &C)> = (1..=k.min(weighted.len().saturating_sub(1)))
                    .filter(|&j| !weighted[j].is_zero() && !other[k - j].is_zero())
                    .map(|j| (&weighted[j], &other[k - j]))
                    .collect();
                C::sum_of_products(&pairs)
            };
            let (c, s) = (sum(&sin), sum(&cos));
            let k_inverse = Rational::new(1.into(), k.into());
            cos.push(c.scale(&-k_inverse.clone()));
            sin.push(s.scale(&k_inverse));
        }
        Ok((Self::new(cos, n), Self::new(sin, n)))
    }
    /// exp(self), for self without constant term.
    pub fn exp(&self) -> Result<Self, AlgebraError> {
        self.compose_taylor(|k| Rational::from_integer(1.into()) / factorial(k))
    }
    /// 1/(1 + self), for self without constant term.
    pub fn inv_one_plus(&self) -> Result<Self, AlgebraError> {
        self.compose_taylor(sign)
    }
    /// Σ a_k self^k for a truncated series a (composition a ∘ self), self without constant term.
    pub fn compose_into(&self, outer: &EpsSeries<C>) -> Result<Self, AlgebraError> {
        if !self.coeff(0).is_zero() {
            return Err(AlgebraError::NonzeroConstantTerm);
        }
        let n = self.order.min(outer.order);
        let mut acc = Self::new(vec![], n);
        for c in outer.coeffs.iter().rev() {
            acc = acc.mul(self).add(&Self::new(vec![c.clone()], n));
        }
        Ok(acc)
    }
}

fn sign(k: usize) -> Rational {
    Rational::from_integer(if k.is_multiple_of(2) { 1 } else { -1 }.into())
}

fn factorial(k: usize) -> Rational {
    Rational::from_integer((1..=k).fold(BigInt::from(1), |a, i| a * BigInt::from(i)))
}

impl<C: Field> EpsSeries<C> {
    /// 1/self when c₀ is invertible, by the recurrence b_k = −b₀ Σ_{i=1..k} a_i b_(k−i).
    pub fn inverse(&self) -> Option<Self> {
        let b0 = self.coeff(0).inv()?;
        let n = self.order;
        if n == usize::MAX && self.coeffs.len() > 1 {
            return None;
        }
        let mut b: Vec<C> = vec![b0.clone()];
        for k in 1..=n.min(usize::MAX - 1) {
            if n == usize::MAX {
                break;
            }
            let mut s = C::zero();
            for i in 1..=k.min(self.coeffs.len().saturating_sub(1)) {
                s = s.add(&self.coeffs[i].mul(&b[k - i]));
            }
            b.push(s.mul(&b0).neg());
        }
        Some(Self::new(b, n))
    }
}

impl<C: Ring> Ring for EpsSeries<C> {
    fn zero() -> Self {
        Self::exact(vec![])
    }
    fn one() -> Self {
        Self::exact(vec![C::one()])
    }
    fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::exact(vec![C::from_rational(q)])
    }
    fn add(&self, o: &Self) -> Self {
        let n = self.order.min(o.order);
        let len = self.coeffs.len().max(o.coeffs.len());
        let sum = |k: usize| match (self.coeffs.get(k), o.coeffs.get(k)) {
            (Some(a), Some(b)) => a.add(b),
            (Some(a), None) => a.clone(),
            (None, Some(b)) => b.clone(),
            (None, None) => C::zero(),
        };
        Self::new((0..len).map(sum).collect(), n)
    }
    fn sub(&self, o: &Self) -> Self {
        let n = self.order.min(o.order);
        let len = self.coeffs.len().max(o.coeffs.len());
        let difference = |k: usize| match (self.coeffs.get(k), o.coeffs.get(k)) {
            (Some(a), Some(b)) => a.sub(b),
            (Some(a), None) => a.clone(),
            (None, Some(b)) => b.neg(),
            (None, None) => C::zero(),
        };
        Self::new((0..len).map(difference).collect(), n)
    }
    fn neg(&self) -> Self {
        self.map(Ring::neg)
    }
    fn mul(&self, o: &Self) -> Self {
        let n = self.order.min(o.order);
        if self.coeffs.is_empty() || o.coeffs.is_empty() {
            return Self::new(vec![], n);
        }
        let len = (self.coeffs.len() + o.coeffs.len() - 1).min(n.saturating_add(1));
        // Coefficient by coefficient, each one's products summed together.
        let out = (0..len).map(|k| self.product_coeff(o, k)).collect();
        Self::new(out, n)
    }
    fn scale(&self, q: &Rational) -> Self {
        self.map(|c| c.scale(q))
    }
    /// Each order's coefficients summed together ([`Ring::sum_all`]).
    fn sum_all(items: Vec<Self>) -> Self {
        let order = items.iter().map(|x| x.order).min().unwrap_or(usize::MAX);
        let len = items.iter().map(|x| x.coeffs.len()).max().unwrap_or(0).min(order.saturating_add(1));
        let mut by_order: Vec<Vec<C>> = (0..len).map(|_| Vec::new()).collect();
        for item in items {
            for (k, c) in item.coeffs.into_iter().enumerate().take(len) {
                if !c.is_zero() {
                    by_order[k].push(c);
                }
            }
        }
        Self::new(by_order.into_iter().map(C::sum_all).collect(), order)
    }
}
