//! Products and lcms of rationals reduced with the algebra's Lehmer gcd ([`big_gcd`]) instead of
//! num-integer's binary one, which `num_rational::Ratio`'s operators call on every result: for
//! the constants of an expansion at a parameter point (hundreds of digits at order 24) the binary
//! gcd was half the run (`perf`, docs/performance-history.md). The results are the same rationals in
//! lowest terms with a positive denominator, so nothing downstream can tell.

use crate::intpoly::big_gcd;
use crate::ring::Rational;
use num_bigint::BigInt;
use num_traits::{One, Zero};

/// a · b in lowest terms: (an/g1 · bn/g2) / (ad/g2 · bd/g1) with g1 = gcd(an, bd),
/// g2 = gcd(bn, ad), as num-rational does, with the faster gcd.
pub(crate) fn mul(a: &Rational, b: &Rational) -> Rational {
    if a.is_zero() || b.is_zero() {
        return Rational::zero();
    }
    let (an, ad, bn, bd) = (a.numer(), a.denom(), b.numer(), b.denom());
    let cancelled = |n: &BigInt, d: &BigInt| {
        let g = big_gcd(n, d);
        if g.is_one() {
            (n.clone(), d.clone())
        } else {
            (n / &g, d / &g)
        }
    };
    let (an, bd) = cancelled(an, bd);
    let (bn, ad) = cancelled(bn, ad);
    // Denominators stay positive (both factors are), and the parts are coprime.
    Rational::new_raw(an * bn, ad * bd)
}

/// lcm(a, b) of positive integers.
pub(crate) fn lcm(a: &BigInt, b: &BigInt) -> BigInt {
    if a == b || b.is_one() {
        return a.clone();
    }
    if a.is_one() {
        return b.clone();
    }
    a / big_gcd(a, b) * b
}

#[cfg(test)]
mod tests {
    use super::{lcm, mul};
    use crate::ring::Rational;
    use num_bigint::BigInt;
    use num_integer::Integer;
    use proptest::prelude::*;

    fn big(digits: &[u64], negative: bool) -> BigInt {
        let v = digits.iter().fold(BigInt::from(0), |acc, &d| (acc << 64) + BigInt::from(d));
        if negative {
            -v
        } else {
            v
        }
    }

    proptest! {
        // The same canonical rational as num-rational's operator, for multi-word parts with
        // shared factors (so that the cancellations matter).
        #[test]
        fn products_equal_num_rationals(
            a in prop::collection::vec(any::<u64>(), 1..8), b in prop::collection::vec(any::<u64>(), 1..8),
            c in prop::collection::vec(any::<u64>(), 1..8), d in prop::collection::vec(any::<u64>(), 1..8),
            shared in prop::collection::vec(any::<u64>(), 1..4), sa in any::<bool>(), sb in any::<bool>(),
        ) {
            let s = big(&shared, false) + 1;
            let (an, ad) = (big(&a, sa) * &s, big(&c, false) + 1);
            let (bn, bd) = (big(&b, sb), (big(&d, false) + 1) * &s);
            let (x, y) = (Rational::new(an, ad), Rational::new(bn, bd));
            let ours = mul(&x, &y);
            prop_assert_eq!(&ours, &(&x * &y));
            prop_assert!(ours.denom() > &BigInt::from(0));
            prop_assert!(ours.numer().gcd(ours.denom()) == BigInt::from(1) || ours.numer() == &BigInt::from(0));
        }

        #[test]
        fn lcms_equal_num_integers(a in prop::collection::vec(any::<u64>(), 1..6), b in prop::collection::vec(any::<u64>(), 1..6)) {
            let (x, y) = (big(&a, false) + 1, big(&b, false) + 1);
            prop_assert_eq!(lcm(&x, &y), x.lcm(&y));
        }
    }

    #[test]
    fn zero_and_one_are_handled() {
        let q = Rational::new(BigInt::from(-6), BigInt::from(35));
        assert_eq!(mul(&q, &Rational::from_integer(BigInt::from(0))), Rational::from_integer(BigInt::from(0)));
        assert_eq!(
            mul(&q, &Rational::new(BigInt::from(7), BigInt::from(-3))),
            Rational::new(BigInt::from(2), BigInt::from(5))
        );
        assert_eq!(lcm(&BigInt::from(1), &BigInt::from(12)), BigInt::from(12));
        assert_eq!(lcm(&BigInt::from(8), &BigInt::from(12)), BigInt::from(24));
    }
}
