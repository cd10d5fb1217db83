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
//! them). The threads that [`crate::parallel`] starts for the computation join its base (one
//! registry of integers behind a lock, touched only when an integer is new to a thread; each
//! thread keeps its own copy and powers), so numbers cross between them; a number must not
//! outlive its base or reach a thread outside it (an operation on a thread without a base
//! panics rather than read another's).

use crate::intpoly::big_gcd;
use crate::ring::{Field, Rational, Ring};
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use rustc_hash::FxHashMap as HashMap;
use smallvec::SmallVec;
use std::cell::RefCell;
use std::sync::{Arc, Mutex, MutexGuard};

/// A denominator's (factor, exponent) pairs, sorted by factor: held inline (an expansion's
/// denominators have a handful of factors), so that the merges of sums and products, which
/// are most of the bookkeeping, allocate nothing.
type Exponents = SmallVec<[(u32, u32); 8]>;

/// One computation's registered integers (each > 1, numbered in the order registered), shared
/// by its threads, and whether a value without a place here (a coefficient that is not a
/// number) was met.
#[derive(Default)]
struct Registry {
    factors: Vec<BigInt>,
    ids: HashMap<BigInt, u32>,
    spoiled: bool,
}

/// A registry shared by the threads of one computation.
type SharedRegistry = Arc<Mutex<Registry>>;

fn lock(registry: &SharedRegistry) -> MutexGuard<'_, Registry> {
    // A panic elsewhere leaves the integers as they were: appended to, never changed.
    registry.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A thread's view of its computation's registry: the integers registered so far (a prefix of
/// the registry's, caught up with when an integer or a number is new here), their powers as
/// computed, and each denominator met with its exponents over them.
struct Base {
    shared: SharedRegistry,
    factors: Vec<BigInt>,
    ids: HashMap<BigInt, u32>,
    /// powers[i][k − 1] = factor(i)^k.
    powers: Vec<Vec<BigInt>>,
    /// words[i][k − 1] = factor(i)^k, for the powers that fit in a machine word.
    words: Vec<Vec<u64>>,
    /// Each integer made a denominator, as exponents over the factors.
    split: HashMap<BigInt, Exponents>,
}

/// The primes that denominators are split over by trial division first: the factorials and
/// powers of 2 of Taylor series and integrals, and the small parts of determinants, become
/// powers of a few factors, so that a sum's common denominator is near the least one.
const SMALL_PRIMES: [u32; 25] =
    [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97];

/// The most factors a denominator has for [`FactoredNumber::to_rational`] to reduce by them.
const FEW_FACTORS: usize = 12;

/// Whether f is one of [`SMALL_PRIMES`] (a prime: tidy leaves it only where it does not divide).
fn is_small_prime(f: &BigInt) -> bool {
    f.to_u32().is_some_and(|f| SMALL_PRIMES.binary_search(&f).is_ok())
}

impl Base {
    fn new(shared: SharedRegistry) -> Self {
        Self {
            shared,
            factors: Vec::new(),
            ids: HashMap::default(),
            powers: Vec::new(),
            words: Vec::new(),
            split: HashMap::default(),
        }
    }

    /// n's number, registered where no thread of the computation has registered it.
    fn id(&mut self, n: &BigInt) -> u32 {
        if let Some(&i) = self.ids.get(n) {
            return i;
        }
        let shared = Arc::clone(&self.shared);
        let mut registry = lock(&shared);
        let i = match registry.ids.get(n) {
            Some(&i) => i,
            None => {
                let i = registry.factors.len() as u32;
                registry.factors.push(n.clone());
                registry.ids.insert(n.clone(), i);
                i
            }
        };
        self.catch_up(&registry);
        i
    }

    /// Makes factor i known here (registered by another thread of the computation).
    fn know(&mut self, i: u32) {
        if (i as usize) >= self.factors.len() {
            let shared = Arc::clone(&self.shared);
            let registry = lock(&shared);
            self.catch_up(&registry);
        }
    }

    /// Copies the integers registered since this thread last looked.
    fn catch_up(&mut self, registry: &Registry) {
        for n in &registry.factors[self.factors.len()..] {
            self.add_factor(n);
        }
    }

    fn add_factor(&mut self, n: &BigInt) {
        let i = self.factors.len() as u32;
        self.factors.push(n.clone());
        self.powers.push(vec![n.clone()]);
        let mut words = Vec::new();
        if let Some(f) = n.to_u64() {
            let mut p = f;
            loop {
                words.push(p);
                match p.checked_mul(f) {
                    Some(next) => p = next,
                    None => break,
                }
            }
        }
        self.words.push(words);
        self.ids.insert(n.clone(), i);
    }

    /// n > 1 as exponents over the factors: its small primes split off, then the registered
    /// factors that divide what is left, the rest registered as one factor.
    fn exponents(&mut self, n: &BigInt) -> Exponents {
        if let Some(e) = self.split.get(n) {
            return e.clone();
        }
        let mut rest = n.clone();
        let mut out = Exponents::new();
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
        self.know(i);
        let powers = &mut self.powers[i as usize];
        while powers.len() < k as usize {
            let next = &powers[powers.len() - 1] * &powers[0];
            powers.push(next);
        }
        &powers[k as usize - 1]
    }

    /// n · Π factor(i)^k over `powers` (i, k), k > 0.
    fn times(&mut self, n: &BigInt, powers: &[(u32, u32)]) -> BigInt {
        let mut out = n.clone();
        self.raise(&mut out, &[], powers);
        out
    }

    /// n ← n · Π factor(i)^(e − f) over `target`'s (i, e), f the exponent of i in `own` (0
    /// where it has none; each e at least f): a numerator raised from `own` to `target`.
    /// Powers that fit in a word are gathered into one word first, so that the small primes
    /// of a denominator cost one pass over n together, not one each.
    fn raise(&mut self, n: &mut BigInt, own: &[(u32, u32)], target: &[(u32, u32)]) {
        let mut word: u64 = 1;
        let mut own = own.iter().peekable();
        for &(i, e) in target {
            let have = match own.peek() {
                Some(&&(j, f)) if j == i => {
                    own.next();
                    f
                }
                _ => 0,
            };
            if e <= have {
                continue;
            }
            let k = e - have;
            self.know(i);
            match self.words[i as usize].get(k as usize - 1) {
                Some(&p) => match word.checked_mul(p) {
                    Some(w) => word = w,
                    // Full: the gathered word goes in, this power starts the next.
                    None => {
                        *n *= word;
                        word = p;
                    }
                },
                None => *n *= self.power(i, k),
            }
        }
        if word != 1 {
            *n *= word;
        }
    }

    /// The exponents `den` left after cancelling from n every factor that divides it (as often
    /// as it does, at most its exponent).
    fn cancel(&mut self, n: &mut BigInt, den: &[(u32, u32)]) -> Exponents {
        let mut out = Exponents::new();
        for &(i, e) in den {
            self.know(i);
            let left = if n.is_zero() { 0 } else { self.cancel_factor(n, i, e) };
            if left > 0 {
                out.push((i, left));
            }
        }
        out
    }

    /// Cancels factor i from n ≠ 0 as often as it divides it, at most e times; the exponent
    /// left. 2 by a shift; a factor below 2^32 by its largest power below 2^32 at a time: one
    /// remainder pass (no allocation) gives, in the remainder word, how often the factor
    /// divides up to that power, then one division by that power — where a pass per factor
    /// was a third of a run in Q(√D), with 2 cancelled a hundred times over.
    fn cancel_factor(&self, n: &mut BigInt, i: u32, mut e: u32) -> u32 {
        let (f, words) = (&self.factors[i as usize], &self.words[i as usize]);
        if words.first() == Some(&2) {
            let j = n.trailing_zeros().map_or(0, |z| z.min(u64::from(e)) as u32);
            *n >>= j;
            return e - j;
        }
        let below = words.partition_point(|&p| p < 1 << 32);
        if below == 0 {
            while e > 0 {
                let (q, r) = n.div_rem(f);
                if !r.is_zero() {
                    break;
                }
                *n = q;
                e -= 1;
            }
            return e;
        }
        while e > 0 {
            let k = below.min(e as usize);
            let r = (n.magnitude() % words[k - 1] as u32).to_u64().unwrap_or(0);
            // f^j divides n (j ≤ k) exactly where it divides r ≡ n mod f^k.
            let j = if r == 0 { k } else { words[..k].iter().take_while(|&&p| r.is_multiple_of(p)).count() };
            if j > 0 {
                *n = std::mem::take(n) / words[j - 1] as u32;
                e -= j as u32;
            }
            if j < k {
                break;
            }
        }
        e
    }

    /// Whether the registered integer i shares no divisor with n.
    fn coprime(&mut self, i: u32, n: &BigInt) -> bool {
        self.know(i);
        let f = &self.factors[i as usize];
        big_gcd(&(n % f), f).is_one()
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
        Self::join(SharedBase(SharedRegistry::default()))
    }

    /// This thread joins `base`'s computation until the guard drops.
    fn join(base: SharedBase) -> Self {
        Self { previous: BASE.with(|b| b.replace(Some(Box::new(Base::new(base.0))))) }
    }

    /// Marks the running computation unusable here: it met a value that is not a number.
    pub fn spoil() {
        with_base(|b| lock(&b.shared).spoiled = true);
    }

    /// Whether [`NumberBase::spoil`] was called since [`NumberBase::enter`] (on any of the
    /// computation's threads).
    pub fn spoiled(&self) -> bool {
        with_base(|b| lock(&b.shared).spoiled)
    }
}

/// The running thread's computation, for a thread started to work on it.
pub(crate) struct SharedBase(SharedRegistry);

impl SharedBase {
    /// The running thread's, where it has a base.
    pub(crate) fn of_this_thread() -> Option<Self> {
        BASE.with(|b| b.borrow().as_deref().map(|base| Self(Arc::clone(&base.shared))))
    }

    /// Joins it on the running thread until the guard drops.
    pub(crate) fn enter(self) -> NumberBase {
        NumberBase::join(self)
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
    den: Exponents,
}

impl FactoredNumber {
    fn make(num: BigInt, den: Exponents) -> Self {
        if num.is_zero() {
            return Self { num, den: Exponents::new() };
        }
        Self { num, den }
    }

    /// The numerator over `den` (each exponent at least this number's).
    fn raised(&self, den: &[(u32, u32)]) -> BigInt {
        let mut out = self.num.clone();
        with_base(|b| b.raise(&mut out, &self.den, den));
        out
    }

    /// The same number with every registered integer that divides the numerator cancelled.
    pub fn tidy(&self) -> Self {
        if self.den.is_empty() {
            return self.clone();
        }
        let mut num = self.num.clone();
        let den = with_base(|b| b.cancel(&mut num, &self.den));
        Self::make(num, den)
    }

    /// The number in lowest terms. Over a few factors by them: tidied, it is there unless a
    /// registered integer left in the denominator (one above the small primes, which may be
    /// composite) shares a divisor with the numerator — checked factor by factor, each a pass
    /// over the numerator, where one GCD of the whole numerator and denominator took a tenth
    /// of the sleigh's order 12 at a point. Over many (Q(√D)'s products bring dozens) one GCD.
    pub fn to_rational(&self) -> Rational {
        if self.den.is_empty() {
            return Rational::from_integer(self.num.clone());
        }
        if self.den.len() > FEW_FACTORS {
            let den = with_base(|b| b.times(&BigInt::one(), &self.den));
            let g = big_gcd(&self.num, &den);
            return Rational::new_raw(&self.num / &g, den / g);
        }
        let t = self.tidy();
        let (den, lowest) = with_base(|b| {
            let lowest = t.den.iter().all(|&(i, _)| {
                b.know(i);
                is_small_prime(&b.factors[i as usize]) || b.coprime(i, &t.num)
            });
            (b.times(&BigInt::one(), &t.den), lowest)
        });
        if lowest {
            return Rational::new_raw(t.num, den);
        }
        let g = big_gcd(&t.num, &den);
        Rational::new_raw(&t.num / &g, den / g)
    }
}

/// The exponents of a sum's (`both` = max) or a product's (`both` = +) denominator.
fn merge(a: &[(u32, u32)], b: &[(u32, u32)], both: impl Fn(u32, u32) -> u32) -> Exponents {
    let mut out = Exponents::with_capacity(a.len() + b.len());
    let (mut x, mut y) = (0, 0);
    while x < a.len() && y < b.len() {
        let ((i, e), (j, f)) = (a[x], b[y]);
        if i == j {
            out.push((i, both(e, f)));
            x += 1;
            y += 1;
        } else if i < j {
            out.push((i, e));
            x += 1;
        } else {
            out.push((j, f));
            y += 1;
        }
    }
    out.extend_from_slice(&a[x..]);
    out.extend_from_slice(&b[y..]);
    out
}

/// Whether every exponent of `b` is at most `a`'s (a sum over `a` needs no other factor).
fn covers(a: &[(u32, u32)], b: &[(u32, u32)]) -> bool {
    let mut x = 0;
    for &(j, f) in b {
        while x < a.len() && a[x].0 < j {
            x += 1;
        }
        if x == a.len() || a[x].0 != j || a[x].1 < f {
            return false;
        }
    }
    true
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
        Self { num: BigInt::zero(), den: Exponents::new() }
    }
    fn one() -> Self {
        Self { num: BigInt::one(), den: Exponents::new() }
    }
    fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        if q.denom().is_one() {
            return Self::make(q.numer().clone(), Exponents::new());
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
        let raised = (self.den != other.den).then(|| {
            with_base(|b| {
                if !covers(&self.den, &other.den) {
                    let den = merge(&self.den, &other.den, u32::max);
                    b.raise(&mut self.num, &self.den, &den);
                    self.den = den;
                }
                let mut raised = other.num.clone();
                b.raise(&mut raised, &other.den, &self.den);
                raised
            })
        });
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
    /// The numerator times q's, the denominator's exponents plus q's: no product of two
    /// numbers (a scaling by ½ per key of every product of series).
    fn scale(&self, q: &Rational) -> Self {
        if self.is_zero() || q.numer().is_zero() {
            return Self::zero();
        }
        let num = if q.numer().is_one() { self.num.clone() } else { &self.num * q.numer() };
        if q.denom().is_one() {
            return Self::make(num, self.den.clone());
        }
        let den = with_base(|b| b.exponents(q.denom()));
        Self::make(num, merge(&self.den, &den, |e, f| e + f))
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
            return Some(Self::make(num, Exponents::new()));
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
            // A scaling is the product by the rational's number.
            prop_assert_eq!(x.scale(&c).to_rational(), &a * &c);
            prop_assert_eq!(x.scale(&c), x.mul(&z));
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

    fn power_product() -> impl Strategy<Value = (i64, [u32; 4])> {
        ((-50i64..50).prop_filter("nonzero", |n| *n != 0), [0u32..40, 0u32..12, 0u32..4, 0u32..3])
    }

    proptest! {
        // n · 2^a 3^b 10403^c 101^d over 2^a' 3^b' 10403^c' (10403 = 101 · 103, registered
        // whole): tidy cancels each factor exactly as often as the numerator allows, and
        // to_rational is the number in lowest terms over few factors and over many (the
        // composite 10403 against a numerator divisible by 101 needs the GCD).
        #[test]
        fn tidy_and_to_rational_cancel_all_they_can(
            (n, up) in power_product(), down in [0u32..45, 0u32..14, 0u32..4], many in any::<bool>()
        ) {
            let _base = NumberBase::enter();
            let big = |b: i64, e: u32| BigInt::from(b).pow(e);
            let num = BigInt::from(n) * big(2, up[0]) * big(3, up[1]) * big(10403, up[2]) * big(101, up[3]);
            let mut den = big(2, down[0]) * big(3, down[1]) * big(10403, down[2]);
            if many {
                // More factors than the route by factors takes.
                for p in [5i64, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47] {
                    den *= p;
                }
            }
            let q = Rational::new(num.clone(), den.clone());
            let x = FactoredNumber::from_rational(&Rational::new_raw(num.clone(), den.clone()));
            // Numerator and denominator compared (a Ratio's equality is its value's).
            let parts = |r: Rational| (r.numer().clone(), r.denom().clone());
            prop_assert_eq!(parts(x.to_rational()), parts(q.clone()));
            let t = x.tidy();
            prop_assert_eq!(parts(t.to_rational()), parts(q));
            // What is left divides nothing more: each factor's remainder is nonzero.
            let left: Vec<BigInt> = with_base(|b| t.den.iter().map(|&(i, _)| b.factors[i as usize].clone()).collect());
            for f in left {
                prop_assert!(!(&t.num % &f).is_zero(), "{} still divides {}", f, t.num);
            }
        }
    }

    /// A thread that joins the base registers integers the starting thread has never seen; its
    /// numbers are then read there (the integers caught up with), and its spoiling is seen.
    #[test]
    fn numbers_cross_the_threads_of_their_computation() {
        let base = NumberBase::enter();
        let f = |n: i64, d: i64| FactoredNumber::from_rational(&rational(n, d));
        let here = f(1, 6);
        let shared = SharedBase::of_this_thread().expect("a base on this thread");
        let there = std::thread::scope(|scope| {
            scope
                .spawn(move || {
                    let _joined = shared.enter();
                    // 107209 and 10403 are new to the computation: registered by this thread.
                    let x = f(5, 107209).add(&f(2, 10403)).mul(&here);
                    NumberBase::spoil();
                    x
                })
                .join()
                .unwrap()
        });
        assert_eq!(there.to_rational(), (rational(5, 107209) + rational(2, 10403)) * rational(1, 6));
        assert_eq!(there.add(&f(1, 107209)).to_rational(), there.to_rational() + rational(1, 107209));
        assert!(base.spoiled(), "spoiled on the other thread");
        // A thread of its own (no base joined) has none.
        assert!(std::thread::spawn(|| SharedBase::of_this_thread().is_none()).join().unwrap());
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
