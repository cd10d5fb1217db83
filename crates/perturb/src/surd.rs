//! Numbers p + q·√D (p, q rational, D a rational that is not a square): the field Q(√D) a full
//! expansion at a parameter point computes in where its transient rates are irrational — the
//! roots (tr ± √D)/2 of a 2×2 block's characteristic polynomial lie in it, and so then does every
//! coefficient of the series.
//!
//! D belongs to the computation, not to each number: it is set for the running thread by
//! [`SurdField::enter`] (as a prime is for [`twistcar_algebra::ModP`]), so the expansion runs on
//! one thread. Leaving the field, a number becomes the rational function p + q·sqrtD in the
//! symbol [`SQRT_D`], which the outputs print and name (`sqrtD = sqrt(D)`); a coefficient that
//! is not a number (a parameter left symbolic) has no image here and marks the run unusable
//! ([`SurdField::spoiled`]).

use crate::series::ExpansionCoeff;
use num_bigint::BigInt;
use num_traits::One;
use std::cell::{Cell, RefCell};
use twistcar_algebra::{FactoredNumber, Field, Polynomial, Rational, RationalFunction, Ring, ToF64};

/// The symbol √D is written as in the series leaving the field.
pub const SQRT_D: &str = "sqrtD";

thread_local! {
    // Boxed: a Python extension's thread-local block must stay small.
    static FIELD: RefCell<Option<Box<Radicand>>> = const { RefCell::new(None) };
    static SPOILED: Cell<bool> = const { Cell::new(false) };
}

/// D.
#[derive(Clone, Debug)]
struct Radicand {
    d: Rational,
}

fn radicand() -> Radicand {
    FIELD.with(|f| f.borrow().as_deref().cloned()).unwrap_or_else(|| Radicand { d: <Rational as Ring>::zero() })
}

/// The running thread's field Q(√D), while the guard lives.
pub struct SurdField {
    previous: Option<Box<Radicand>>,
}

impl SurdField {
    /// Computes in Q(√d) on this thread until the guard drops; `None` where d is a rational
    /// square (then Q(√d) is Q: nothing to adjoin) or 0.
    pub fn enter(d: &Rational) -> Option<Self> {
        if Ring::is_zero(d) || rational_sqrt(d).is_some() {
            return None;
        }
        SPOILED.with(|s| s.set(false));
        let field = Radicand { d: d.clone() };
        let previous = FIELD.with(|s| s.replace(Some(Box::new(field))));
        Some(Self { previous })
    }

    /// Whether a value without an image in Q(√D) was met since [`SurdField::enter`].
    pub fn spoiled(&self) -> bool {
        SPOILED.with(Cell::get)
    }
}

impl Drop for SurdField {
    fn drop(&mut self) {
        let previous = self.previous.take();
        FIELD.with(|s| *s.borrow_mut() = previous);
    }
}

/// The rational square root of q, where q is the square of a rational.
pub fn rational_sqrt(q: &Rational) -> Option<Rational> {
    if *q < <Rational as Ring>::zero() {
        return None;
    }
    let (n, d) = (q.numer().sqrt(), q.denom().sqrt());
    (&n * &n == *q.numer() && &d * &d == *q.denom()).then(|| Rational::new(n, d))
}

/// A rational within 2^−`bits` of √d (d ≥ 0), relative to max(1, √d): for evaluating series in
/// Q(√D) in floating point through code that takes exact points (`bits` ≥ 64 makes the
/// difference invisible in f64).
pub fn sqrt_within(d: &Rational, bits: u32) -> Rational {
    let scale = BigInt::one() << bits;
    // √(n/m) = √(n m) / m; floor(√(n m s²)) / (m s) is within 1/(m s) ≤ 2^−bits of it.
    let root = (d.numer() * d.denom() * &scale * &scale).sqrt();
    Rational::new(root, d.denom() * scale)
}

/// p + q·√D, D the running thread's ([`SurdField::enter`]): p and q exact numbers over the
/// running computation's base of denominator integers ([`FactoredNumber`], entered with
/// [`twistcar_algebra::NumberBase::enter`]), so that no operation takes a GCD (one of three integers per operation
/// was most of a run in Q(√D) before).
#[derive(Clone, Debug, PartialEq)]
pub struct Surd {
    p: FactoredNumber,
    q: FactoredNumber,
}

impl Surd {
    /// √D itself.
    pub fn root() -> Self {
        Self { p: FactoredNumber::zero(), q: FactoredNumber::one() }
    }

    /// A rational number.
    pub fn rational(p: Rational) -> Self {
        Self { p: FactoredNumber::from_rational(&p), q: FactoredNumber::zero() }
    }

    /// Its rational part p.
    pub fn rational_part(&self) -> Rational {
        self.p.to_rational()
    }

    /// Its coefficient q of √D.
    pub fn root_part(&self) -> Rational {
        self.q.to_rational()
    }

    /// Its conjugate p − q·√D.
    pub fn conjugate(&self) -> Self {
        Self { p: self.p.clone(), q: self.q.neg() }
    }

    /// Its value, √D as the nearest double (D > 0), or NaN where D < 0.
    pub fn value(&self) -> f64 {
        let f = twistcar_algebra::rational_to_f64;
        if self.q.is_zero() {
            return f(&self.rational_part());
        }
        f(&self.rational_part()) + f(&self.root_part()) * f(&sqrt_within(&radicand().d, 120))
    }

    /// D as a number of the running base.
    fn d() -> FactoredNumber {
        FactoredNumber::from_rational(&radicand().d)
    }
}

fn spoil() -> Surd {
    SPOILED.with(|s| s.set(true));
    Surd::zero()
}

impl Ring for Surd {
    fn zero() -> Self {
        Self { p: FactoredNumber::zero(), q: FactoredNumber::zero() }
    }
    fn one() -> Self {
        Self { p: FactoredNumber::one(), q: FactoredNumber::zero() }
    }
    fn is_zero(&self) -> bool {
        self.p.is_zero() && self.q.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::rational(q.clone())
    }
    fn add(&self, o: &Self) -> Self {
        Self { p: self.p.add(&o.p), q: self.q.add(&o.q) }
    }
    fn sub(&self, o: &Self) -> Self {
        Self { p: self.p.sub(&o.p), q: self.q.sub(&o.q) }
    }
    fn mul(&self, o: &Self) -> Self {
        if self.q.is_zero() && o.q.is_zero() {
            return Self { p: self.p.mul(&o.p), q: FactoredNumber::zero() };
        }
        // (p + q√D)(p' + q'√D) = pp' + qq'D + (pq' + qp')√D.
        let p = self.p.mul(&o.p).add(&self.q.mul(&o.q).mul(&Self::d()));
        let q = self.p.mul(&o.q).add(&self.q.mul(&o.p));
        Self { p, q }
    }
    fn neg(&self) -> Self {
        Self { p: self.p.neg(), q: self.q.neg() }
    }
    fn scale(&self, r: &Rational) -> Self {
        let r = FactoredNumber::from_rational(r);
        Self { p: self.p.mul(&r), q: self.q.mul(&r) }
    }
}

impl Field for Surd {
    fn inv(&self) -> Option<Self> {
        // 1/(p + q√D) = (p − q√D)/(p² − q²D); the norm is 0 only at 0, D being no square.
        let norm = self.p.mul(&self.p).sub(&self.q.mul(&self.q).mul(&Self::d()));
        let inv = norm.inv()?;
        Some(Self { p: self.p.mul(&inv), q: self.q.neg().mul(&inv) })
    }
}

impl ToF64 for Surd {
    fn to_f64(&self) -> f64 {
        self.value()
    }
}

impl ExpansionCoeff for Surd {
    const PARALLEL: bool = false;
    fn from_polynomial(p: Polynomial) -> Self {
        p.as_constant().map_or_else(spoil, Self::rational)
    }
    fn from_rational_function(r: &RationalFunction) -> Self {
        r.as_constant().map_or_else(spoil, Self::rational)
    }
    fn to_rational_function(&self) -> RationalFunction {
        let p = RationalFunction::constant(self.rational_part());
        if self.q.is_zero() {
            return p;
        }
        let root = RationalFunction::var(SQRT_D);
        &p + &(&root * &RationalFunction::constant(self.root_part()))
    }
    fn sqrt(&self) -> Option<Self> {
        // √x for rational x: rational, or a rational multiple of √D.
        if !self.q.is_zero() {
            return None;
        }
        let x = self.rational_part();
        if let Some(r) = rational_sqrt(&x) {
            return Some(Self::rational(r));
        }
        let field = radicand();
        if Ring::is_zero(&field.d) {
            return None;
        }
        // √x = s √D with s = √(x/D).
        rational_sqrt(&(x / field.d)).map(|s| Self::root().scale(&s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use twistcar_algebra::rational;

    /// p + q√D.
    fn surd(p: Rational, q: Rational) -> Surd {
        Surd::rational(p).add(&Surd::root().scale(&q))
    }

    fn parts() -> impl Strategy<Value = (Rational, Rational)> {
        (-20i64..20, 1i64..9, -20i64..20, 1i64..9).prop_map(|(a, b, c, d)| (rational(a, b), rational(c, d)))
    }

    proptest! {
        #[test]
        fn the_field_laws_hold_in_q_sqrt_d(x in parts(), y in parts(), z in parts(), d in 0usize..3) {
            // An integer, a fraction, a fraction whose numerator and denominator share no square.
            let d = [rational(5, 1), rational(8, 3), rational(1164681, 850084)][d].clone();
            let (_field, _base) = (SurdField::enter(&d).unwrap(), twistcar_algebra::NumberBase::enter());
            let (x, y, z) = (surd(x.0, x.1), surd(y.0, y.1), surd(z.0, z.1));
            prop_assert_eq!(x.mul(&y.add(&z)), x.mul(&y).add(&x.mul(&z)));
            prop_assert_eq!(x.mul(&y).mul(&z), x.mul(&y.mul(&z)));
            prop_assert_eq!(x.mul(&y), y.mul(&x));
            prop_assert_eq!(x.sub(&y).add(&y), x.clone());
            if !x.is_zero() {
                prop_assert_eq!(x.mul(&x.inv().unwrap()), Surd::one());
            }
            // Conjugation is a field automorphism; the parts read back; the value is p + q sqrt(D).
            prop_assert_eq!(x.mul(&y).conjugate(), x.conjugate().mul(&y.conjugate()));
            prop_assert_eq!(surd(x.rational_part(), x.root_part()), x.clone());
            let f = twistcar_algebra::rational_to_f64;
            let expected = f(&x.rational_part()) + f(&x.root_part()) * f(&d).sqrt();
            prop_assert!((x.value() - expected).abs() < 1e-9);
        }
    }

    #[test]
    fn square_roots_are_found_in_the_field() {
        let (_field, _base) = (SurdField::enter(&rational(8, 3)).unwrap(), twistcar_algebra::NumberBase::enter());
        // Q(sqrt(8/3)) = Q(sqrt(6)): sqrt(6) = 3/2 sqrt(8/3).
        let six = Surd::rational(rational(6, 1));
        let root = six.sqrt().unwrap();
        assert_eq!(root.mul(&root), six);
        assert_eq!((root.rational_part(), root.root_part()), (rational(0, 1), rational(3, 2)));
        assert_eq!(Surd::root().mul(&Surd::root()), Surd::rational(rational(8, 3)));
        assert_eq!(Surd::rational(rational(9, 4)).sqrt(), Some(Surd::rational(rational(3, 2))));
        assert_eq!(Surd::rational(rational(2, 1)).sqrt(), None, "sqrt(2) is not in Q(sqrt(6))");
        assert!(SurdField::enter(&rational(9, 4)).is_none(), "a square adjoins nothing");
        let near = sqrt_within(&rational(1164681, 850084), 80);
        let f = twistcar_algebra::rational_to_f64(&near);
        assert!((f - (1164681f64 / 850084f64).sqrt()).abs() <= 2.0 * f64::EPSILON * f, "{f}");
        assert!(near.clone() * near < rational(1164681, 850084), "from below");
    }

    #[test]
    fn leaving_the_field_writes_the_symbol_and_a_parameter_spoils_the_run() {
        let (field, _base) = (SurdField::enter(&rational(5, 1)).unwrap(), twistcar_algebra::NumberBase::enter());
        let x = surd(rational(1, 2), rational(-3, 4));
        assert_eq!(x.to_rational_function().to_string(), "1/2 - 3/4*sqrtD");
        assert!(!field.spoiled());
        let _ = Surd::from_rational_function(&RationalFunction::var("alpha"));
        assert!(field.spoiled());
        drop(field);
        assert!(Ring::is_zero(&radicand().d), "the guard restores the thread's field");
    }
}
