//! The coefficient traits every series in this crate is generic over.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::fmt::Debug;

/// Exact rationals, the numbers of this crate.
pub type Rational = BigRational;

/// `p/q` as a [`Rational`].
///
/// ```
/// use twistcar_algebra::rational;
/// assert_eq!(rational(2, 4), rational(1, 2));
/// ```
pub fn rational(p: i64, q: i64) -> Rational {
    Rational::new(BigInt::from(p), BigInt::from(q))
}

/// A commutative ring with a unit that contains the rationals (so it can be scaled by them).
///
/// Operations take references: coefficients are big, and most of them are shared.
pub trait Ring: Clone + Debug + PartialEq {
    /// The additive unit.
    fn zero() -> Self;
    /// The multiplicative unit.
    fn one() -> Self;
    /// Whether this is exactly zero.
    fn is_zero(&self) -> bool;
    /// The image of a rational number.
    fn from_rational(q: &Rational) -> Self;
    /// self + other.
    fn add(&self, other: &Self) -> Self;
    /// self + other in the representation's reduced form where it has one (by default `add`):
    /// sums of many fractions take their cancellations as they appear, instead of in one large
    /// numerator at the end.
    fn add_reduced(&self, other: &Self) -> Self {
        self.add(other)
    }
    /// Each pair's [`Ring::add_reduced`], in order: one level of a pairwise sum, which a
    /// representation may spread over the cores (by default one pair after another).
    fn add_reduced_pairs(pairs: Vec<(Self, Self)>) -> Vec<Self> {
        pairs.iter().map(|(a, b)| a.add_reduced(b)).collect()
    }
    /// Σ of the items by pairwise (tree) addition, each partial sum reduced
    /// ([`Ring::add_reduced_pairs`]): for fractions with different denominators the partial sums
    /// then stay small for longer than in a left-to-right fold, and cancel as they form. By
    /// default the items pair in the order given; a representation that sees its denominators
    /// overrides it to pair the closest ones first.
    fn sum_reduced(items: Vec<Self>) -> Self {
        let mut level = items;
        while level.len() > 1 {
            let mut pairs = Vec::with_capacity(level.len() / 2);
            let mut it = level.into_iter();
            let mut odd = None;
            while let Some(a) = it.next() {
                match it.next() {
                    Some(b) => pairs.push((a, b)),
                    None => odd = Some(a),
                }
            }
            level = Self::add_reduced_pairs(pairs);
            level.extend(odd);
        }
        level.pop().unwrap_or_else(Self::zero)
    }
    /// Whether sums of many items are worth gathering for [`Ring::sum_all`] rather than added as
    /// they come (by default not: for numbers the gathering costs more than it saves).
    const SUMS_TOGETHER: bool = false;
    /// self ← self + other, or self − other where `negate`: by default a new sum; a
    /// representation whose sums can reuse self's storage (a running sum's numerator, where
    /// `other` needs no larger denominator) overrides it.
    fn add_in_place(&mut self, other: &Self, negate: bool) {
        *self = if negate { self.sub(other) } else { self.add(other) };
    }
    /// Σ of the items (by default added left to right). A representation whose sums take a
    /// common denominator overrides it to take that denominator once for all the items, where
    /// pairwise additions raise the growing partial sum again at every new factor.
    fn sum_all(items: Vec<Self>) -> Self {
        let mut items = items.into_iter();
        let first = items.next().unwrap_or_else(Self::zero);
        items.fold(first, |mut acc, x| {
            acc.add_in_place(&x, false);
            acc
        })
    }
    /// Each group's [`Ring::sum_all`], in order (by default one after another): a representation
    /// whose large sums take long may spread the groups over the cores.
    fn sum_each(groups: Vec<Vec<Self>>) -> Vec<Self> {
        groups.into_iter().map(Self::sum_all).collect()
    }
    /// Σ aᵢ · bᵢ over the pairs: by default the products summed by [`Ring::sum_all`]; a
    /// representation whose products are themselves sums (a series') overrides it to add every
    /// product's parts to one sum.
    fn sum_of_products(pairs: &[(&Self, &Self)]) -> Self {
        Self::sum_all(pairs.iter().map(|(a, b)| a.mul(b)).collect())
    }
    /// self − other.
    fn sub(&self, other: &Self) -> Self;
    /// self · other.
    fn mul(&self, other: &Self) -> Self;
    /// −self.
    fn neg(&self) -> Self;
    /// self · q for a rational q.
    fn scale(&self, q: &Rational) -> Self {
        self.mul(&Self::from_rational(q))
    }
    /// self^n.
    fn pow(&self, n: u32) -> Self {
        let mut acc = Self::one();
        let mut base = self.clone();
        let mut n = n;
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.mul(&base);
            }
            n >>= 1;
            if n > 0 {
                base = base.mul(&base);
            }
        }
        acc
    }
}

/// A ring in which some elements have inverses (all nonzero ones, for a field).
pub trait Field: Ring {
    /// 1/self, or `None` where it does not exist (zero, or not a unit).
    fn inv(&self) -> Option<Self>;
    /// self / other, or `None` where `other` has no inverse.
    fn div(&self, other: &Self) -> Option<Self> {
        other.inv().map(|i| self.mul(&i))
    }
}

/// Conversion of a coefficient to a float (for plotting and generated code checks).
pub trait ToF64 {
    /// The nearest f64, or NaN where the value has none.
    fn to_f64(&self) -> f64;
}

impl Ring for Rational {
    fn zero() -> Self {
        Zero::zero()
    }
    fn one() -> Self {
        One::one()
    }
    fn is_zero(&self) -> bool {
        Zero::is_zero(self)
    }
    fn from_rational(q: &Rational) -> Self {
        q.clone()
    }
    fn add(&self, o: &Self) -> Self {
        self + o
    }
    fn sub(&self, o: &Self) -> Self {
        self - o
    }
    fn mul(&self, o: &Self) -> Self {
        self * o
    }
    fn neg(&self) -> Self {
        -self
    }
    fn scale(&self, q: &Rational) -> Self {
        self * q
    }
}

impl Field for Rational {
    fn inv(&self) -> Option<Self> {
        (!Zero::is_zero(self)).then(|| self.recip())
    }
}

impl ToF64 for Rational {
    fn to_f64(&self) -> f64 {
        rational_to_f64(self)
    }
}

/// The f64 nearest to a rational, also when numerator and denominator overflow f64.
pub fn rational_to_f64(q: &Rational) -> f64 {
    if let (Some(n), Some(d)) = (q.numer().to_f64(), q.denom().to_f64()) {
        if n.is_finite() && d.is_finite() && n.abs() < 9.007e15 && d < 9.007e15 {
            return n / d;
        }
    }
    // Scale to keep 64 significant bits of the quotient.
    let nb = q.numer().bits() as i64;
    let db = q.denom().bits() as i64;
    let shift = 64 - (nb - db);
    let (num, den) = if shift >= 0 {
        (q.numer().abs() << (shift as usize), q.denom().clone())
    } else {
        (q.numer().abs(), q.denom() << ((-shift) as usize))
    };
    let quot = (num / den).to_f64().unwrap_or(f64::NAN);
    let v = quot * 2f64.powi(-(shift as i32));
    if q.is_negative() {
        -v
    } else {
        v
    }
}

impl Ring for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
    fn from_rational(q: &Rational) -> Self {
        rational_to_f64(q)
    }
    fn add(&self, o: &Self) -> Self {
        self + o
    }
    fn sub(&self, o: &Self) -> Self {
        self - o
    }
    fn mul(&self, o: &Self) -> Self {
        self * o
    }
    fn neg(&self) -> Self {
        -self
    }
}

impl Field for f64 {
    fn inv(&self) -> Option<Self> {
        (*self != 0.0).then(|| 1.0 / self)
    }
}

impl ToF64 for f64 {
    fn to_f64(&self) -> f64 {
        *self
    }
}
