//! gcd(c, d) for many integers c and one fixed positive d: the cancellation of a polynomial's
//! content denominator into each of its coefficients (`IntPolynomial::to_polynomial`).
//!
//! d is split once into pairwise coprime parts: words, each a product of whole powers of primes
//! below [`TRIAL_PRIMES_BELOW`], and the rest (large primes, and powers too big for a word). Then gcd(c, d) is the product of gcd(c mod m, m) over the word
//! parts, each one pass over c's digits in machine integers, times a big gcd with the rest. At a
//! parameter point the contents' denominators are products of small primes (factorials,
//! harmonics, the point's denominators), hundreds of digits long at high orders, and
//! num-rational's product reduced every term by a binary big-integer gcd: 18% of the symbolic
//! angle expansion's order 28 (`perf`, docs/performance-history.md).

use crate::intpoly::big_gcd;
use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_traits::{One, ToPrimitive, Zero};

/// Primes below this are divided out of a many-word d.
pub(crate) const TRIAL_PRIMES_BELOW: u64 = 1 << 12;

/// The word parts and the rest of one fixed positive integer.
pub(crate) struct FixedGcd {
    words: Vec<u64>,
    rest: Option<BigInt>,
}

impl FixedGcd {
    /// Splits a positive d.
    pub(crate) fn new(d: &BigInt) -> Self {
        if let Some(w) = d.to_u64() {
            return Self { words: vec![w], rest: None };
        }
        let mut rest = d.magnitude().clone();
        let mut big_powers = BigUint::one();
        let mut words = Vec::new();
        let mut word: u64 = 1;
        for &p in small_primes() {
            if rest.is_one() {
                break;
            }
            // The whole power of p goes into one part, so that the parts stay coprime.
            let mut power = BigUint::one();
            while (&rest % p).is_zero() {
                rest /= p;
                power *= p;
            }
            match power.to_u64() {
                Some(1) => {}
                Some(q) => match word.checked_mul(q) {
                    Some(w) => word = w,
                    None => {
                        words.push(word);
                        word = q;
                    }
                },
                None => big_powers *= power,
            }
        }
        if word != 1 {
            words.push(word);
        }
        let rest = rest * big_powers;
        let rest = if rest.is_one() { None } else { Some(BigInt::from(rest)) };
        Self { words, rest }
    }

    /// gcd(c, d), positive.
    pub(crate) fn gcd(&self, c: &BigInt) -> BigInt {
        let mut g = BigUint::one();
        for &m in &self.words {
            let r = rem_word(c.magnitude(), m);
            let part = if r == 0 { m } else { r.gcd(&m) };
            if part != 1 {
                g *= part;
            }
        }
        let g = BigInt::from(g);
        match &self.rest {
            Some(rest) => g * big_gcd(c, rest),
            None => g,
        }
    }
}

/// |c| mod m, from the most significant digit down.
fn rem_word(c: &BigUint, m: u64) -> u64 {
    c.iter_u64_digits().rev().fold(0u128, |r, digit| ((r << 64) | u128::from(digit)) % u128::from(m)) as u64
}

/// The primes below [`TRIAL_PRIMES_BELOW`], by a sieve computed once.
fn small_primes() -> &'static [u64] {
    static PRIMES: std::sync::OnceLock<Vec<u64>> = std::sync::OnceLock::new();
    PRIMES.get_or_init(|| {
        let n = TRIAL_PRIMES_BELOW as usize;
        let mut composite = vec![false; n];
        let mut primes = Vec::new();
        for i in 2..n {
            if !composite[i] {
                primes.push(i as u64);
                for j in (i * i..n).step_by(i) {
                    composite[j] = true;
                }
            }
        }
        primes
    })
}

#[cfg(test)]
mod tests {
    use super::FixedGcd;
    use num_bigint::BigInt;
    use num_integer::Integer;
    use proptest::prelude::*;

    fn big(digits: &[u64]) -> BigInt {
        digits.iter().fold(BigInt::from(0), |acc, &d| (acc << 64) + BigInt::from(d))
    }

    proptest! {
        // d from small primes' powers (some past a word), a large part, or both; c sharing some
        // of them, of either sign, zero among them.
        #[test]
        fn gcds_equal_num_integers(
            powers in prop::collection::vec((0usize..12, 0u32..80), 0..8),
            large in prop::collection::vec(any::<u64>(), 0..3),
            shared in prop::collection::vec((0usize..12, 0u32..90), 0..6),
            other in prop::collection::vec(any::<u64>(), 0..4),
            negative in any::<bool>(),
        ) {
            let primes = [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 4001, 4093, 65537];
            let product = |ps: &[(usize, u32)]| {
                ps.iter().fold(BigInt::from(1), |acc, &(i, e)| acc * BigInt::from(primes[i]).pow(e))
            };
            let d = product(&powers) * (big(&large) | BigInt::from(1));
            let c = product(&shared) * big(&other);
            let c = if negative { -c } else { c };
            let fixed = FixedGcd::new(&d);
            prop_assert_eq!(fixed.gcd(&c), c.gcd(&d));
        }
    }

    #[test]
    fn one_word_and_many_words() {
        // 3^30 and 5^20 in two words, 2^70 (past a word) and 1000003 (past the trial primes) in
        // the rest.
        let d = BigInt::from(2).pow(70) * BigInt::from(3).pow(30) * BigInt::from(5).pow(20) * 1_000_003;
        let fixed = FixedGcd::new(&d);
        assert_eq!(fixed.words, [3u64.pow(30), 5u64.pow(20)]);
        assert_eq!(fixed.rest, Some(BigInt::from(2).pow(70) * 1_000_003));
        let c = BigInt::from(2).pow(65) * BigInt::from(3).pow(7) * BigInt::from(1_000_003) * 5;
        assert_eq!(fixed.gcd(&c), BigInt::from(2).pow(65) * BigInt::from(3).pow(7) * 5 * 1_000_003);
        assert_eq!(FixedGcd::new(&BigInt::from(12)).gcd(&BigInt::from(-18)), BigInt::from(6));
        assert_eq!(FixedGcd::new(&d).gcd(&BigInt::from(0)), d);
    }
}
