//! Rational numbers whose denominators are products of powers of registered integers: the
//! numbers of an expansion at a parameter point.
//!
//! There every coefficient is one rational number, and its denominator is made of a few integers
//! (the linearization's determinants at each harmonic, the small integers of integration) raised
//! to powers. As [`crate::FactoredFraction`] does for polynomials, a sum raises both operands to
//! common exponents and adds integer numerators: no GCD per operation, where a rational's
//! normalization (a GCD of 600-digit integers at every addition) was most of such a run. Each
//! new denominator is split over the primes below 100 and the integers registered before (what
//! is left is registered), so that a common denominator stays near the least one: registered
//! whole, 4, 24 and 720 beside 2 made every sum of their fractions carry spare factors. A
//! number is reduced once, when it leaves ([`FactoredNumber::to_rational`]), and on request
//! ([`FactoredNumber::tidy`]: the registered integers that divide the numerator cancelled).
//!
//! The integers belong to the computation: a base set for the running thread by
//! [`NumberBase::enter`] and dropped with its guard (so that a long sweep does not accumulate
//! them). A number must not outlive its base or cross threads (work over numbers stays on one
//! thread: an operation on a thread without a base panics rather than read another's).

use crate::intpoly::big_gcd;
use crate::ring::{Field, Rational, Ring};
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{One, Signed, Zero};
use rustc_hash::FxHashMap as HashMap;
use std::cell::RefCell;

/// The registered integers (each > 1), their powers as computed, each denominator met with
/// its exponents over them, and whether a value without a place here (a coefficient that is
/// not a number) was met.
#[derive(Default)]
struct Base {
    factors: Vec<BigInt>,
    ids: HashMap<BigInt, u32>,
    /// powers[i][k − 1] = factor(i)^k.
    powers: Vec<Vec<BigInt>>,
    /// Each integer made a denominator, as exponents over the factors.
    split: HashMap<BigInt, Vec<(u32, u32)>>,
    spoiled: bool,
}

/// The primes that denominators are split over by trial division first: the factorials and
/// powers of 2 of Taylor series and integrals, and the small parts of determinants, become
/// powers of a few factors, so that a sum's common denominator is near the least one.
const SMALL_PRIMES: [u32; 25] =
    [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97];

impl Base {
    fn id(&mut self, n: &BigInt) -> u32 {
        if let Some(&i) = self.ids.get(n) {
            return i;
        }
        let i = self.factors.len() as u32;
        self.factors.push(n.clone());
        self.powers.push(vec![n.clone()]);
        self.ids.insert(n.clone(), i);
        i
    }

    /// n > 1 as exponents over the factors: its small primes split off, then the registered
    /// factors that divide what is left, the rest registered as one factor.
    fn exponents(&mut self, n: &BigInt) -> Vec<(u32, u32)> {
        if let Some(e) = self.split.get(n) {
            return e.clone();
        }
        let mut rest = n.clone();
        let mut out: Vec<(u32, u32)> = Vec::new();
        let divide_out = |rest: &mut BigInt, f: &BigInt| -> u32 {
            let mut e = 0;
            loop {
                let (q, r) = rest.div_rem(f);
                if !r.is_zero() {
                    return e;
                }
                *rest = q;
                e += 1;
            }
        };
        for p in SMALL_PRIMES {
            let p = BigInt::from(p);
            let e = divide_out(&mut rest, &p);
            if e > 0 {
                out.push((self.id(&p), e));
            }
        }
        if !rest.is_one() {
            for i in 0..self.factors.len() {
                let f = self.factors[i].clone();
                if f > BigInt::from(SMALL_PRIMES[SMALL_PRIMES.len() - 1]) {
                    let e = divide_out(&mut rest, &f);
                    if e > 0 {
                        out.push((i as u32, e));
                    }
                }
            }
        }
        if !rest.is_one() {
            out.push((self.id(&rest), 1));
        }
        out.sort_unstable();
        self.split.insert(n.clone(), out.clone());
        out
    }

    /// factor(i)^k, k > 0.
    fn power(&mut self, i: u32, k: u32) -> &BigInt {
        let powers = &mut self.powers[i as usize];
        while powers.len() < k as usize {
            let next = &powers[powers.len() - 1] * &powers[0];
            powers.push(next);
        }
        &powers[k as usize - 1]
    }

    /// n · Π factor(i)^k over `powers` (i, k), k > 0.
    fn times(&mut self, n: &BigInt, powers: &[(u32, u32)]) -> BigInt {
        let Some((&(i, k), rest)) = powers.split_first() else {
            return n.clone();
        };
        let mut out = n * self.power(i, k);
        for &(i, k) in rest {
            out *= self.power(i, k);
        }
        out
    }
}

thread_local! {
    // Boxed: a Python extension's thread-local block must stay small.
    static BASE: RefCell<Option<Box<Base>>> = const { RefCell::new(None) };
}

/// # Panics
/// Outside a [`NumberBase::enter`] on this thread: a number handed to another thread would
/// otherwise read another base's integers (a wrong value, silently).
fn with_base<R>(f: impl FnOnce(&mut Base) -> R) -> R {
    BASE.with(|b| {
        let mut b = b.borrow_mut();
        let base = b.as_deref_mut();
        f(base.unwrap_or_else(|| panic!("a FactoredNumber used outside a NumberBase on this thread")))
    })
}

/// The running thread's base of denominator integers, while the guard lives.
pub struct NumberBase {
    previous: Option<Box<Base>>,
}

impl NumberBase {
    /// A fresh base for this thread until the guard drops (the one before is restored).
    pub fn enter() -> Self {
        Self { previous: BASE.with(|b| b.replace(Some(Box::default()))) }
    }

    /// Marks the running computation unusable here: it met a value that is not a number.
    pub fn spoil() {
        with_base(|b| b.spoiled = true);
    }

    /// Whether [`NumberBase::spoil`] was called since [`NumberBase::enter`].
    pub fn spoiled(&self) -> bool {
        with_base(|b| b.spoiled)
    }
}

impl Drop for NumberBase {
    fn drop(&mut self) {
        let previous = self.previous.take();
        BASE.with(|b| *b.borrow_mut() = previous);
    }
}

/// num / Π factor(i)^e over `den` (i, e): sorted by i, e > 0; zero is 0 with no factors.
#[derive(Clone, Debug)]
pub struct FactoredNumber {
    num: BigInt,
    den: Vec<(u32, u32)>,
}

impl FactoredNumber {
    fn make(num: BigInt, den: Vec<(u32, u32)>) -> Self {
        if num.is_zero() {
            return Self { num, den: Vec::new() };
        }
        Self { num, den }
    }

    /// The numerator over `den` (each exponent at least this number's).
    fn raised(&self, den: &[(u32, u32)]) -> BigInt {
        let missing = missing(&self.den, den);
        with_base(|b| b.times(&self.num, &missing))
    }

    /// The same number with every registered integer that divides the numerator cancelled.
    pub fn tidy(&self) -> Self {
        if self.den.is_empty() {
            return self.clone();
        }
        let factors: Vec<BigInt> =
            with_base(|b| self.den.iter().map(|&(i, _)| b.factors[i as usize].clone()).collect());
        let mut num = self.num.clone();
        let mut den = Vec::with_capacity(self.den.len());
        for (&(i, mut e), f) in self.den.iter().zip(&factors) {
            while e > 0 {
                let (q, r) = num.div_rem(f);
                if !r.is_zero() {
                    break;
                }
                num = q;
                e -= 1;
            }
            if e > 0 {
                den.push((i, e));
            }
        }
        Self::make(num, den)
    }

    /// The number in lowest terms.
    pub fn to_rational(&self) -> Rational {
        if self.den.is_empty() {
            return Rational::from_integer(self.num.clone());
        }
        let den = with_base(|b| b.times(&BigInt::one(), &self.den));
        let g = big_gcd(&self.num, &den);
        Rational::new_raw(&self.num / &g, den / g)
    }
}

/// The exponents raising `own` to `target` (each of `target`'s at least `own`'s).
fn missing(own: &[(u32, u32)], target: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut own = own.iter().peekable();
    for &(i, e) in target {
        let have = match own.peek() {
            Some(&&(j, f)) if j == i => {
                own.next();
                f
            }
            _ => 0,
        };
        if e > have {
            out.push((i, e - have));
        }
    }
    out
}

/// The exponents of a sum's (`both` = max) or a product's (`both` = +) denominator.
fn merge(a: &[(u32, u32)], b: &[(u32, u32)], both: impl Fn(u32, u32) -> u32) -> Vec<(u32, u32)> {
    let mut out = Vec::with_capacity(a.len().max(b.len()));
    let (mut x, mut y) = (a.iter().peekable(), b.iter().peekable());
    loop {
        match (x.peek(), y.peek()) {
            (Some(&&(i, e)), Some(&&(j, f))) => {
                if i == j {
                    out.push((i, both(e, f)));
                    x.next();
                    y.next();
                } else if i < j {
                    out.push((i, e));
                    x.next();
                } else {
                    out.push((j, f));
                    y.next();
                }
            }
            (Some(&&p), None) => {
                out.push(p);
                x.next();
            }
            (None, Some(&&p)) => {
                out.push(p);
                y.next();
            }
            (None, None) => return out,
        }
    }
}

impl PartialEq for FactoredNumber {
    fn eq(&self, other: &Self) -> bool {
        if self.den == other.den {
            return self.num == other.num;
        }
        let den = merge(&self.den, &other.den, u32::max);
        self.raised(&den) == other.raised(&den)
    }
}

impl Ring for FactoredNumber {
    fn zero() -> Self {
        Self { num: BigInt::zero(), den: Vec::new() }
    }
    fn one() -> Self {
        Self { num: BigInt::one(), den: Vec::new() }
    }
    fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        if q.denom().is_one() {
            return Self::make(q.numer().clone(), Vec::new());
        }
        let den = with_base(|b| b.exponents(q.denom()));
        Self::make(q.numer().clone(), den)
    }
    fn add(&self, other: &Self) -> Self {
        if self.is_zero() {
            return other.clone();
        }
        if other.is_zero() {
            return self.clone();
        }
        if self.den == other.den {
            return Self::make(&self.num + &other.num, self.den.clone());
        }
        let den = merge(&self.den, &other.den, u32::max);
        Self::make(self.raised(&den) + other.raised(&den), den)
    }
    fn sub(&self, other: &Self) -> Self {
        self.add(&other.neg())
    }
    /// In place: self's numerator raised only where `other` brings a factor self lacks, and
    /// `other`'s added to it without a copy of self's.
    fn add_in_place(&mut self, other: &Self, negate: bool) {
        if other.is_zero() {
            return;
        }
        if self.is_zero() {
            *self = if negate { other.neg() } else { other.clone() };
            return;
        }
        if self.den != other.den {
            let den = merge(&self.den, &other.den, u32::max);
            if den != self.den {
                self.num = self.raised(&den);
                self.den = den;
            }
        }
        let raised = (other.den != self.den).then(|| other.raised(&self.den));
        let addend = raised.as_ref().unwrap_or(&other.num);
        if negate {
            self.num -= addend;
        } else {
            self.num += addend;
        }
        if self.num.is_zero() {
            self.den.clear();
        }
    }
    fn mul(&self, other: &Self) -> Self {
        if self.is_zero() || other.is_zero() {
            return Self::zero();
        }
        Self::make(&self.num * &other.num, merge(&self.den, &other.den, |e, f| e + f))
    }
    fn neg(&self) -> Self {
        Self { num: -&self.num, den: self.den.clone() }
    }
}

impl Field for FactoredNumber {
    fn inv(&self) -> Option<Self> {
        if self.is_zero() {
            return None;
        }
        // The numerator becomes a denominator integer: cancelled first, so that it is small.
        let t = self.tidy();
        let magnitude = t.num.abs();
        let mut num = with_base(|b| b.times(&BigInt::one(), &t.den));
        if t.num.sign() == Sign::Minus {
            num = -num;
        }
        if magnitude.is_one() {
            return Some(Self::make(num, Vec::new()));
        }
        let den = with_base(|b| b.exponents(&magnitude));
        Some(Self::make(num, den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ring::rational;
    use proptest::prelude::*;

    fn number() -> impl Strategy<Value = Rational> {
        (-40i64..40, 1i64..30).prop_map(|(n, d)| rational(n, d))
    }

    proptest! {
        #[test]
        fn factored_numbers_compute_as_the_rationals_they_are(a in number(), b in number(), c in number()) {
            let _base = NumberBase::enter();
            let f = |q: &Rational| FactoredNumber::from_rational(q);
            let (x, y, z) = (f(&a), f(&b), f(&c));
            // Every operation's value is the rationals' (a sum of products, a quotient).
            let expr = x.mul(&y).add(&z.mul(&z)).sub(&y);
            prop_assert_eq!(expr.to_rational(), &a * &b + &c * &c - &b);
            prop_assert_eq!(expr.tidy().to_rational(), expr.to_rational());
            if !Ring::is_zero(&b) {
                let q = x.add(&z).div(&y).unwrap();
                prop_assert_eq!(q.to_rational(), (&a + &c) / &b);
                prop_assert_eq!(q.mul(&y), x.add(&z));
            }
            // Laws, with equality of values whatever the denominators' exponents.
            prop_assert_eq!(x.mul(&y.add(&z)), x.mul(&y).add(&x.mul(&z)));
            prop_assert_eq!(x.add(&y).add(&z), x.add(&y.add(&z)));
            prop_assert_eq!(x.sub(&x).is_zero(), true);
        }

        // A running sum added to in place: the value of the sums, whichever operand has the
        // larger denominator, and zero (with no denominator left) where it cancels.
        #[test]
        fn sums_in_place_are_sums(a in number(), b in number(), c in number()) {
            let _base = NumberBase::enter();
            let f = |q: &Rational| FactoredNumber::from_rational(q);
            let (x, y, z) = (f(&a), f(&b).mul(&f(&c)), f(&c));
            let mut acc = x.clone();
            acc.add_in_place(&y, false);
            prop_assert_eq!(acc.to_rational(), &a + &b * &c);
            acc.add_in_place(&z, true);
            prop_assert_eq!(acc.to_rational(), &a + &b * &c - &c);
            acc.add_in_place(&acc.clone(), true);
            prop_assert!(acc.is_zero() && acc.den.is_empty());
            let mut zero = FactoredNumber::zero();
            zero.add_in_place(&z, true);
            prop_assert_eq!(zero.to_rational(), -c);
        }
    }

    #[test]
    fn denominators_are_split_over_the_small_primes_and_the_factors_before() {
        let _base = NumberBase::enter();
        let factors = |q: Rational| -> Vec<(String, u32)> {
            let x = FactoredNumber::from_rational(&q);
            with_base(|b| x.den.iter().map(|&(i, e)| (b.factors[i as usize].to_string(), e)).collect())
        };
        let named = |pairs: &[(&str, u32)]| pairs.iter().map(|(f, e)| (f.to_string(), *e)).collect::<Vec<_>>();
        // 720 = 2^4 3^2 5, and 1/6! + 1/4! needs no factor the two do not share.
        assert_eq!(factors(rational(1, 720)), named(&[("2", 4), ("3", 2), ("5", 1)]));
        // 107209 is prime and above 100: registered whole, then found in 4 · 107209^2.
        assert_eq!(factors(rational(1, 107209)), named(&[("107209", 1)]));
        assert_eq!(factors(rational(3, 4 * 107209 * 107209)), named(&[("2", 2), ("107209", 2)]));
        let sum =
            FactoredNumber::from_rational(&rational(1, 720)).add(&FactoredNumber::from_rational(&rational(1, 24)));
        assert_eq!(sum.to_rational(), rational(31, 720));
        assert_eq!(with_base(|b| b.times(&BigInt::one(), &sum.den)), BigInt::from(720), "the least common denominator");
    }

    #[test]
    fn tidy_cancels_the_registered_integers_that_divide_the_numerator() {
        let _base = NumberBase::enter();
        // (1/36 + 1/36 + 1/36) · 6 = 18/(2^2 3^2): tidy cancels 2 once and 3 twice, leaving 1/2.
        let sixth = FactoredNumber::from_rational(&rational(1, 6));
        let sum = sixth
            .mul(&sixth)
            .add(&sixth.mul(&sixth))
            .add(&sixth.mul(&sixth))
            .mul(&FactoredNumber::from_rational(&rational(6, 1)));
        let tidied = sum.tidy();
        assert_eq!((tidied.num.clone(), tidied.den.len()), (BigInt::from(1), 1));
        assert_eq!(sum.num, BigInt::from(18), "no cancellation before tidy");
        assert_eq!(tidied.to_rational(), rational(1, 2));
        // The base is the guard's: a fresh one registers from scratch.
        drop(_base);
        let _again = NumberBase::enter();
        assert!(with_base(|b| b.factors.is_empty()));
    }
}
