//! Arithmetic modulo a word-sized prime, and rational numbers rebuilt from their images.
//!
//! At a parameter point every coefficient of an expansion is one rational number, and the
//! expansion only adds, multiplies and divides them. Run over ℤ/p for several primes p near 2⁶²
//! ([`ModP`], machine-word products in `u128`), the same algorithm gives the coefficients' images;
//! the Chinese remainder theorem and rational reconstruction ([`ImageBasis`]) rebuild them,
//! and one further prime checks the result. FLINT computes at points the same way (its
//! `fmpq_poly` multi-modular routines); the big-rational arithmetic this replaces normalizes a
//! fraction of 100-digit integers at every operation.
//!
//! [`ModP`] takes its prime from its thread: a computation runs inside [`with_prime`], which
//! sets it (and its Montgomery constants) for the calling thread only, so that images for
//! different primes run on different threads at once; the computation must not hand [`ModP`]
//! work to other threads. An image is unusable when it divided by an element ≡ 0 mod p or met a
//! coefficient that is not a number: [`with_prime`] returns `None` for it.

use crate::ring::{Field, Rational, Ring};
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cell::{Cell, RefCell};
use std::sync::OnceLock;

/// 1/d in Montgomery form is tabulated for d = 1 … `SMALL` (the halves and harmonics of
/// products and integrals), so that scaling by them costs one product.
const SMALL: usize = 256;

/// The prime of this thread's running computation (0 outside one) and its Montgomery constants.
#[derive(Clone, Copy)]
struct Context {
    p: u64,
    /// −p⁻¹ mod 2⁶⁴.
    neg_p_inv: u64,
    /// R mod p and R² mod p for R = 2⁶⁴.
    r: u64,
    r2: u64,
}

thread_local! {
    static CONTEXT: Cell<Context> = const { Cell::new(Context { p: 0, neg_p_inv: 0, r: 0, r2: 0 }) };
    // On the heap: a Python extension's thread-local block must stay small (glibc gives a
    // dlopen'ed library's static TLS only what is left over, about 1.6 KB).
    static SMALL_INV: RefCell<Vec<u64>> = const { RefCell::new(Vec::new()) };
    /// Set when the running image is unusable.
    static SPOILED: Cell<bool> = const { Cell::new(false) };
}

#[inline]
fn context() -> Context {
    CONTEXT.with(Cell::get)
}

fn prime() -> u64 {
    context().p
}

fn spoil() {
    SPOILED.with(|s| s.set(true));
}

/// t · R⁻¹ mod p for t < p·R (Montgomery's REDC): products without a division.
#[inline]
fn redc(t: u128) -> u64 {
    redc_in(t, context())
}

#[inline]
fn redc_in(t: u128, c: Context) -> u64 {
    let p = c.p;
    let m = (t as u64).wrapping_mul(c.neg_p_inv);
    let u = ((t + m as u128 * p as u128) >> 64) as u64;
    if u >= p {
        u - p
    } else {
        u
    }
}

/// a⁻¹ for a ≢ 0 in Montgomery form, by Fermat (a^(p−2)) with Montgomery products.
fn inv_montgomery(a: u64) -> u64 {
    let c = context();
    let (mut base, mut e, mut acc) = (a, c.p - 2, c.r);
    while e > 0 {
        if e & 1 == 1 {
            acc = redc_in(acc as u128 * base as u128, c);
        }
        base = redc_in(base as u128 * base as u128, c);
        e >>= 1;
    }
    acc
}

/// x (in [0, p)) in Montgomery form x·R mod p.
#[inline]
fn to_montgomery(x: u64) -> u64 {
    let c = context();
    redc_in(x as u128 * c.r2 as u128, c)
}

/// The context of the prime `p` (with 1/d for small d), set for this thread.
fn set_prime(p: u64) {
    // p⁻¹ mod 2⁶⁴ by Newton's iteration (each step doubles the correct low bits; p is odd).
    let mut inv = p;
    for _ in 0..5 {
        inv = inv.wrapping_mul(2u64.wrapping_sub(p.wrapping_mul(inv)));
    }
    let r = ((1u128 << 64) % p as u128) as u64;
    CONTEXT.with(|c| c.set(Context { p, neg_p_inv: inv.wrapping_neg(), r, r2: mul_mod(r, r, p) }));
    let table: Vec<u64> =
        (0..=SMALL as u64).map(|d| if d == 0 { 0 } else { to_montgomery(inv_mod(d % p, p)) }).collect();
    SMALL_INV.with(|t| *t.borrow_mut() = table);
}

/// Runs `f` with [`ModP`] modulo the prime `p` on this thread (restoring what was set before);
/// `None` when its image is unusable.
pub fn with_prime<R>(p: u64, f: impl FnOnce() -> R) -> Option<R> {
    let (saved, saved_small, saved_spoiled) = (context(), SMALL_INV.with(|t| t.take()), SPOILED.with(Cell::get));
    set_prime(p);
    SPOILED.with(|s| s.set(false));
    let r = f();
    let spoiled = SPOILED.with(Cell::get);
    CONTEXT.with(|c| c.set(saved));
    SMALL_INV.with(|t| *t.borrow_mut() = saved_small);
    SPOILED.with(|s| s.set(saved_spoiled));
    (!spoiled).then_some(r)
}

/// An element of ℤ/p for the running computation's prime p, held in Montgomery form (x·2⁶⁴
/// mod p: equality and zero are those of the residue).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModP(u64);

impl ModP {
    /// The residue in [0, p).
    pub fn residue(self) -> u64 {
        redc(self.0 as u128)
    }

    /// The element with residue `x` (< p).
    fn of_residue(x: u64) -> Self {
        Self(to_montgomery(x))
    }

    fn of_bigint(n: &BigInt, p: u64) -> u64 {
        // Horner over the 64-bit digits, most significant first: no allocation.
        let r = n.iter_u64_digits().rev().fold(0u64, |r, d| (((r as u128) << 64 | d as u128) % p as u128) as u64);
        if n.sign() == Sign::Minus && r != 0 {
            p - r
        } else {
            r
        }
    }

    /// The images of `values` modulo the running computation's prime, with one inversion for
    /// all their denominators (Montgomery's trick); `None` where a denominator is ≡ 0.
    pub fn images(values: &[&Rational]) -> Option<Vec<ModP>> {
        let p = prime();
        let dens: Vec<u64> = values.iter().map(|q| Self::of_bigint(q.denom(), p)).collect();
        // prefix[i] = d_0 ⋯ d_(i−1).
        let mut prefix = Vec::with_capacity(dens.len() + 1);
        prefix.push(1 % p);
        for &d in &dens {
            if d == 0 {
                spoil();
                return None;
            }
            prefix.push(mul_mod(*prefix.last().unwrap_or(&1), d, p));
        }
        let mut inv = inv_mod(*prefix.last().unwrap_or(&1), p);
        let mut out = vec![ModP(0); values.len()];
        for i in (0..values.len()).rev() {
            // inv = (d_0 ⋯ d_i)⁻¹, so d_i⁻¹ = inv · prefix[i].
            let d_inv = mul_mod(inv, prefix[i], p);
            inv = mul_mod(inv, dens[i], p);
            out[i] = ModP::of_residue(mul_mod(Self::of_bigint(values[i].numer(), p), d_inv, p));
        }
        Some(out)
    }
}

fn mul_mod(a: u64, b: u64, p: u64) -> u64 {
    ((a as u128 * b as u128) % p as u128) as u64
}

fn pow_mod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut acc = 1 % p;
    while e > 0 {
        if e & 1 == 1 {
            acc = mul_mod(acc, a, p);
        }
        a = mul_mod(a, a, p);
        e >>= 1;
    }
    acc
}

/// a⁻¹ mod p for a ≢ 0 (Fermat: p is prime).
fn inv_mod(a: u64, p: u64) -> u64 {
    pow_mod(a, p - 2, p)
}

impl Ring for ModP {
    fn zero() -> Self {
        Self(0)
    }
    fn one() -> Self {
        Self(context().r)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0
    }
    fn from_rational(q: &Rational) -> Self {
        let p = prime();
        if let (Some(n), Some(d)) = (q.numer().to_i64(), q.denom().to_usize()) {
            if (1..=SMALL).contains(&d) {
                // n/d with d small: one product with the tabulated 1/d.
                let n = if n < 0 { p - (n.unsigned_abs() % p) } else { n as u64 % p };
                let inv = SMALL_INV.with(|t| t.borrow().get(d).copied().unwrap_or(0));
                return Self(redc(to_montgomery(n) as u128 * inv as u128));
            }
        }
        let d = Self::of_bigint(q.denom(), p);
        if d == 0 {
            spoil();
            return Self(0);
        }
        Self::of_residue(Self::of_bigint(q.numer(), p)).mul(&Self(inv_montgomery(to_montgomery(d))))
    }
    fn add(&self, o: &Self) -> Self {
        let p = prime();
        let s = self.0 + o.0;
        Self(if s >= p { s - p } else { s })
    }
    fn sub(&self, o: &Self) -> Self {
        let p = prime();
        Self(if self.0 >= o.0 { self.0 - o.0 } else { self.0 + p - o.0 })
    }
    fn mul(&self, o: &Self) -> Self {
        Self(redc(self.0 as u128 * o.0 as u128))
    }
    fn neg(&self) -> Self {
        Self(if self.0 == 0 { 0 } else { prime() - self.0 })
    }
}

impl Field for ModP {
    fn inv(&self) -> Option<Self> {
        if self.0 == 0 {
            // Zero mod p need not be zero: the image is unusable, the exact run decides.
            spoil();
            return None;
        }
        Some(Self(inv_montgomery(self.0)))
    }
}

/// Marks the running image unusable (a caller met what has no image: a coefficient that is not
/// a number).
pub fn spoil_image() {
    spoil();
}

/// Deterministic Miller–Rabin for 64-bit integers (these bases decide every n < 2⁶⁴).
fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for p in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        if n.is_multiple_of(p) {
            return n == p;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d.is_multiple_of(2) {
        d /= 2;
        s += 1;
    }
    'bases: for a in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        let mut x = pow_mod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul_mod(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// The primes below 2⁶², largest first: as many as a computation may use.
pub fn word_primes() -> &'static [u64] {
    static PRIMES: OnceLock<Vec<u64>> = OnceLock::new();
    PRIMES.get_or_init(|| {
        let mut out = Vec::with_capacity(MAX_PRIMES);
        let mut n = (1u64 << 62) - 1;
        while out.len() < MAX_PRIMES {
            if is_prime(n) {
                out.push(n);
            }
            n -= 2;
        }
        out
    })
}

/// How many primes a reconstruction may use: 256 × 62 bits rebuild a numerator and denominator
/// of about 2,300 digits each.
pub const MAX_PRIMES: usize = 256;

/// The primes a reconstruction uses and what rebuilding a number from its images needs: Garner's
/// constants for the Chinese remainder theorem, the modulus M and the bound √(M/2) of rational
/// reconstruction. A number's images are a slice of residues, one per prime in order.
#[derive(Clone, Debug)]
pub struct ImageBasis {
    primes: Vec<u64>,
    /// (p_0 ⋯ p_(i−1))⁻¹ mod p_i.
    garner: Vec<u64>,
    modulus: BigInt,
    bound: BigInt,
}

impl Default for ImageBasis {
    fn default() -> Self {
        Self { primes: Vec::new(), garner: Vec::new(), modulus: BigInt::one(), bound: BigInt::zero() }
    }
}

impl ImageBasis {
    /// The primes used so far.
    pub fn primes(&self) -> &[u64] {
        &self.primes
    }

    /// Adds the prime `p` (not among those already added).
    pub fn push(&mut self, p: u64) {
        let prefix = self.primes.iter().fold(1 % p, |acc, &q| mul_mod(acc, q % p, p));
        self.garner.push(inv_mod(prefix, p));
        self.primes.push(p);
        self.modulus *= BigInt::from(p);
        self.bound = (&self.modulus >> 1u32).sqrt();
    }

    /// The integer in [0, M) with these residues (Garner's mixed radix: word arithmetic, then
    /// one multiplication by a word per prime).
    fn combine(&self, residues: &[u64]) -> BigInt {
        let mut digits: Vec<u64> = Vec::with_capacity(self.primes.len());
        for (i, (&p, &r)) in self.primes.iter().zip(residues).enumerate() {
            // v_0 + v_1 p_0 + … + v_(i−1) p_0 ⋯ p_(i−2), mod p_i, by Horner.
            let mut sum = 0u64;
            for j in (0..i).rev() {
                sum = (mul_mod(sum, self.primes[j] % p, p) + digits[j] % p) % p;
            }
            let diff = if r >= sum { r - sum } else { r + p - sum };
            digits.push(mul_mod(diff, self.garner[i], p));
        }
        let mut x = BigInt::zero();
        for i in (0..digits.len()).rev() {
            x = x * BigInt::from(self.primes[i]) + BigInt::from(digits[i]);
        }
        x
    }

    /// The rational number n/d with |n|, d ≤ √(M/2) whose images are `residues` (Wang's rational
    /// reconstruction), if there is one: unique where it exists.
    pub fn rational(&self, residues: &[u64]) -> Option<Rational> {
        let x = self.combine(residues);
        if x.is_zero() {
            return Some(<Rational as Zero>::zero());
        }
        let (r, t) = half_extended_gcd(self.modulus.clone(), x, &self.bound);
        if t.is_zero() || t.abs() > self.bound || !crate::intpoly::big_gcd(&r, &t).is_one() {
            return None;
        }
        let (n, d) = if t.sign() == Sign::Minus { (-r, -t) } else { (r, t) };
        Some(Rational::new_raw(n, d))
    }

    /// Whether the rational `q` has image `r` modulo `p`.
    pub fn agrees(q: &Rational, r: u64, p: u64) -> bool {
        let d = ModP::of_bigint(q.denom(), p);
        d != 0 && mul_mod(ModP::of_bigint(q.numer(), p), inv_mod(d, p), p) == r
    }
}

/// The first remainder r_i ≤ `bound` of Euclid's algorithm on (a, b), a > b ≥ 0, with its
/// cofactor t_i (r_i ≡ t_i b mod a). Far above the bound the quotients come from the leading
/// 63 bits (Lehmer: one multiprecision update per word of quotients, Knuth's condition keeps them
/// exact); near it, one division per step.
fn half_extended_gcd(a: BigInt, b: BigInt, bound: &BigInt) -> (BigInt, BigInt) {
    let (mut r0, mut r1) = (a, b);
    let (mut t0, mut t1) = (BigInt::zero(), BigInt::one());
    let stop_bits = bound.bits() + 66;
    while r1.bits() > stop_bits {
        let shift = r0.bits() - 63;
        let (x, y) = ((&r0 >> shift).to_i128().unwrap_or(0), (&r1 >> shift).to_i128().unwrap_or(0));
        let (mut x, mut y) = (x, y);
        let (mut ca, mut cb, mut cc, mut cd) = (1i128, 0i128, 0i128, 1i128);
        while y + cc != 0 && y + cd != 0 {
            let q = (x + ca) / (y + cc);
            if q != (x + cb) / (y + cd) {
                break;
            }
            (ca, cc) = (cc, ca - q * cc);
            (cb, cd) = (cd, cb - q * cd);
            (x, y) = (y, x - q * y);
        }
        if cb == 0 {
            // No quotient was certain: one full step.
            euclid_step(&mut r0, &mut r1, &mut t0, &mut t1);
        } else {
            let (ba, bb, bc, bd) = (BigInt::from(ca), BigInt::from(cb), BigInt::from(cc), BigInt::from(cd));
            (r0, r1) = (&ba * &r0 + &bb * &r1, &bc * &r0 + &bd * &r1);
            (t0, t1) = (&ba * &t0 + &bb * &t1, &bc * &t0 + &bd * &t1);
        }
    }
    while r1 > *bound {
        euclid_step(&mut r0, &mut r1, &mut t0, &mut t1);
    }
    (r1, t1)
}

/// One step of the extended Euclidean algorithm: (r0, r1) → (r1, r0 mod r1), the cofactors alike.
fn euclid_step(r0: &mut BigInt, r1: &mut BigInt, t0: &mut BigInt, t1: &mut BigInt) {
    let (q, r) = r0.div_rem(r1);
    *r0 = std::mem::replace(r1, r);
    let t = &*t0 - &q * &*t1;
    *t0 = std::mem::replace(t1, t);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ring::rational;

    #[test]
    fn the_word_primes_are_prime_and_distinct() {
        let ps = word_primes();
        assert_eq!(ps.len(), MAX_PRIMES);
        assert!(ps.windows(2).all(|w| w[0] > w[1]));
        // Trial division of the first one by every odd number up to 2^31 would take seconds:
        // check Miller-Rabin against known values instead.
        assert_eq!(ps[0], 4611686018427387847, "the largest prime below 2^62");
        assert!(!is_prime((1 << 62) - 1) && is_prime(1_000_000_007) && !is_prime(1_000_000_007 * 3));
    }

    #[test]
    fn arithmetic_mod_p_is_the_image_of_rational_arithmetic() {
        let p = word_primes()[3];
        let (a, b) = (rational(-355, 113), rational(22, 7));
        let image = |q: &Rational| with_prime(p, || ModP::from_rational(q)).unwrap();
        let ops = with_prime(p, || {
            let (x, y) = (ModP::from_rational(&a), ModP::from_rational(&b));
            [x.add(&y), x.sub(&y), x.mul(&y), x.div(&y).unwrap(), x.neg()]
        })
        .unwrap();
        let want = [&a + &b, &a - &b, &a * &b, &a / &b, -a.clone()];
        for (got, want) in ops.iter().zip(&want) {
            assert_eq!(*got, image(want));
        }
        let batch = with_prime(p, || ModP::images(&want.iter().collect::<Vec<_>>())).flatten().unwrap();
        assert_eq!(batch, want.iter().map(image).collect::<Vec<_>>());
        // Each thread has its own prime: an image computed on another thread at once agrees.
        let (here, there) = crate::join(|| image(&a), || with_prime(p, || ModP::from_rational(&a)).unwrap());
        assert_eq!(here, there);
        let q = word_primes()[4];
        let (inner, outer) =
            with_prime(q, || (with_prime(p, || ModP::from_rational(&a)), ModP::from_rational(&a))).unwrap();
        assert_eq!(inner, Some(here));
        assert_eq!(outer, with_prime(q, || ModP::from_rational(&a)).unwrap(), "the outer prime is restored after");
        // Dividing by an image of zero spoils the run.
        assert!(with_prime(p, || ModP::zero().inv()).is_none());
        assert!(with_prime(p, || ModP::from_rational(&Rational::new(1.into(), BigInt::from(p)))).is_none());
    }

    #[test]
    fn rationals_are_rebuilt_from_enough_images_and_not_from_too_few() {
        let q: Rational = "-123456789012345678901234567890/98765432109876543211".parse().unwrap();
        let image = |p: u64| {
            let d = ModP::of_bigint(q.denom(), p);
            mul_mod(ModP::of_bigint(q.numer(), p), inv_mod(d, p), p)
        };
        let mut basis = ImageBasis::default();
        let mut residues = Vec::new();
        let mut first = None;
        for (k, &p) in word_primes().iter().enumerate() {
            basis.push(p);
            residues.push(image(p));
            if basis.rational(&residues).as_ref() == Some(&q) {
                first = Some(k + 1);
                break;
            }
        }
        // 97 + 67 bits of numerator and denominator need a modulus past 2^165: three primes.
        assert_eq!(first, Some(3));
        assert!(ImageBasis::agrees(&q, image(word_primes()[10]), word_primes()[10]));
        assert!(!ImageBasis::agrees(&(&q + rational(1, 1)), image(word_primes()[10]), word_primes()[10]));
    }

    #[test]
    fn lehmers_steps_stop_where_euclids_do() {
        // Plain Euclid against the word-accelerated one, on moduli of 2 to 40 primes.
        let plain = |a: BigInt, b: BigInt, bound: &BigInt| {
            let (mut r0, mut r1, mut t0, mut t1) = (a, b, BigInt::zero(), BigInt::one());
            while r1 > *bound {
                let (q, r) = r0.div_rem(&r1);
                r0 = std::mem::replace(&mut r1, r);
                let t = &t0 - &q * &t1;
                t0 = std::mem::replace(&mut t1, t);
            }
            (r1, t1)
        };
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for k in 2..40 {
            let mut basis = ImageBasis::default();
            let residues: Vec<u64> = word_primes()[..k]
                .iter()
                .map(|&p| {
                    basis.push(p);
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    x % p
                })
                .collect();
            let b = basis.combine(&residues);
            assert!(b < basis.modulus && b >= BigInt::zero());
            for (&p, &r) in word_primes().iter().zip(&residues) {
                assert_eq!(ModP::of_bigint(&b, p), r, "CRT at {k} primes");
            }
            let want = plain(basis.modulus.clone(), b.clone(), &basis.bound);
            assert_eq!(half_extended_gcd(basis.modulus.clone(), b, &basis.bound), want, "{k} primes");
        }
    }
}
