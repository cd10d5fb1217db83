//! Exact division of sparse polynomials over packed monomials by a heap of the divisor's
//! streams (Monagan and Pearce's divisor heap): the quotient's terms come out in descending
//! order, each the dividend's term there less the products q_i·b_j that land on it, divided by
//! b's leading coefficient.
//!
//! For every non-leading term b_j of the divisor, the products q_0·b_j, q_1·b_j, … descend, so
//! a max-heap of one cursor per b_j (at most |b| − 1 entries, in cache) names the next monomial
//! to settle, and the dividend is read once in order. The remainder is never held: dividing a
//! numerator of a million terms by a factor of a hundred kept the whole remainder in an ordered
//! map before (a third of the sleigh's symbolic order 5), with a cache miss per product.

use crate::dense_division::{div_exact_small, fixed_width_limbs};
use crate::packed_monomial::Packing;
use crate::wide::{bits, magnitude_limbs, signed_bigint, Wide};
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{ToPrimitive, Zero};
use std::collections::binary_heap::PeekMut;
use std::collections::BinaryHeap;

/// a / b over keys packed by `packing` (n fields), each operand's terms in descending key order,
/// b non-empty; Some(quotient, keys descending) where b divides a exactly, None otherwise.
/// `packing` must fit the sums of a's and b's largest exponents: quotient keys are kept at
/// most a's largest exponent in every field (as an exact quotient's are), so no sum carries.
/// Where b's coefficients are machine integers the sums are kept in fixed-width integers
/// ([`Wide`], sized as the dense division sizes them), else in `BigInt`s.
pub(crate) fn heap_quotient(
    packing: Packing,
    n: usize,
    a: &[(u64, &BigInt)],
    b: &[(u64, &BigInt)],
) -> Option<Vec<(u64, BigInt)>> {
    let Some(small) = b.iter().map(|(_, c)| c.to_i64()).collect::<Option<Vec<i64>>>() else {
        return divide(packing, n, a, b, &Big { a, b }).ok();
    };
    let (q_bits, limbs) = fixed_width_limbs(a.iter().map(|(_, c)| c.bits()).max().unwrap_or(0), &small);
    let fixed = match limbs {
        0..=2 => fixed::<2>(packing, n, a, b, &small, q_bits),
        3 => fixed::<3>(packing, n, a, b, &small, q_bits),
        4 => fixed::<4>(packing, n, a, b, &small, q_bits),
        5 => fixed::<5>(packing, n, a, b, &small, q_bits),
        6 => fixed::<6>(packing, n, a, b, &small, q_bits),
        7 | 8 => fixed::<8>(packing, n, a, b, &small, q_bits),
        _ => Err(Stop::TooWide),
    };
    match fixed {
        Ok(q) => Some(q),
        Err(Stop::NotExact) => None,
        Err(Stop::TooWide) => divide(packing, n, a, b, &Big { a, b }).ok(),
    }
}

fn fixed<const L: usize>(
    packing: Packing,
    n: usize,
    a: &[(u64, &BigInt)],
    b: &[(u64, &BigInt)],
    small: &[i64],
    q_bits: u64,
) -> Result<Vec<(u64, BigInt)>, Stop> {
    let dividend = a
        .iter()
        .map(|(_, c)| Some(Wide::<L>::from_sign_magnitude(c.sign() == Sign::Minus, magnitude_limbs::<L>(c)?)))
        .collect::<Option<Vec<_>>>()
        .ok_or(Stop::TooWide)?;
    let q = divide(packing, n, a, b, &Fixed { dividend, small, q_bits })?;
    Ok(q.into_iter().map(|(k, (negative, m))| (k, signed_bigint(negative, m))).collect())
}

/// Why a division stopped: b does not divide a, or a quotient coefficient outgrew the width.
enum Stop {
    NotExact,
    TooWide,
}

/// The arithmetic of one kind of coefficient: a sum per monomial settled, and quotient terms.
trait Arithmetic {
    type Sum;
    type Quotient;
    /// The sum at a monomial: a's coefficient `i` there, or zero.
    fn start(&self, i: Option<usize>) -> Self::Sum;
    /// sum ← sum − q·b_j.
    fn subtract(&self, sum: &mut Self::Sum, q: &Self::Quotient, j: usize);
    fn is_zero(&self, sum: &Self::Sum) -> bool;
    /// sum / b's leading coefficient.
    fn divide(&self, sum: Self::Sum) -> Result<Self::Quotient, Stop>;
}

/// The divisor heap, over any coefficient arithmetic.
fn divide<A: Arithmetic>(
    packing: Packing,
    n: usize,
    a: &[(u64, &BigInt)],
    b: &[(u64, &BigInt)],
    arithmetic: &A,
) -> Result<Vec<(u64, A::Quotient)>, Stop> {
    let Some(&(lead_key, _)) = b.first() else { return Err(Stop::NotExact) };
    let largest: Vec<u64> = (0..n).map(|i| a.iter().map(|(k, _)| packing.field(*k, i)).max().unwrap_or(0)).collect();
    let divides = |k: u64| (0..n).all(|i| packing.field(k, i) >= packing.field(lead_key, i));
    let within = |k: u64| (0..n).all(|i| packing.field(k, i) <= largest[i]);
    let mut q: Vec<(u64, A::Quotient)> = Vec::new();
    // Cursor of stream j (the products q_i · b_j): the next i. Streams caught up with q wait.
    let mut next = vec![0usize; b.len()];
    let mut waiting: Vec<usize> = (1..b.len()).collect();
    let mut heap: BinaryHeap<(u64, usize)> = BinaryHeap::with_capacity(b.len());
    let mut from_a = 0;
    loop {
        let a_key = a.get(from_a).map(|t| t.0);
        let Some(m) = a_key.max(heap.peek().map(|t| t.0)) else { break };
        let mut sum = arithmetic.start((a_key == Some(m)).then_some(from_a));
        if a_key == Some(m) {
            from_a += 1;
        }
        while let Some(mut top) = heap.peek_mut() {
            let (key, j) = *top;
            if key != m {
                break;
            }
            arithmetic.subtract(&mut sum, &q[next[j]].1, j);
            next[j] += 1;
            // The stream's next product replaces it at the top: one sift instead of a pop's and
            // a push's.
            match q.get(next[j]) {
                Some((qk, _)) => *top = (qk + b[j].0, j),
                None => {
                    PeekMut::pop(top);
                    waiting.push(j);
                }
            }
        }
        if arithmetic.is_zero(&sum) {
            continue;
        }
        // Fieldwise no borrow (checked first); a quotient past a's degrees cannot be exact.
        if !divides(m) || !within(m - lead_key) {
            return Err(Stop::NotExact);
        }
        let qk = m - lead_key;
        let qc = arithmetic.divide(sum)?;
        for j in waiting.drain(..) {
            heap.push((qk + b[j].0, j));
        }
        q.push((qk, qc));
    }
    Ok(q)
}

/// `BigInt` sums.
struct Big<'t> {
    a: &'t [(u64, &'t BigInt)],
    b: &'t [(u64, &'t BigInt)],
}

impl Arithmetic for Big<'_> {
    type Sum = BigInt;
    type Quotient = BigInt;
    fn start(&self, i: Option<usize>) -> BigInt {
        i.map_or_else(BigInt::zero, |i| self.a[i].1.clone())
    }
    fn subtract(&self, sum: &mut BigInt, q: &BigInt, j: usize) {
        *sum -= q * self.b[j].1;
    }
    fn is_zero(&self, sum: &BigInt) -> bool {
        sum.is_zero()
    }
    fn divide(&self, sum: BigInt) -> Result<BigInt, Stop> {
        let (qc, rem) = sum.div_rem(self.b[0].1);
        if rem.is_zero() {
            Ok(qc)
        } else {
            Err(Stop::NotExact)
        }
    }
}

/// Sums in L limbs, b's coefficients machine integers, quotient coefficients below 2^q_bits
/// (as sign and magnitude); no allocation per product.
struct Fixed<'s, const L: usize> {
    dividend: Vec<Wide<L>>,
    small: &'s [i64],
    q_bits: u64,
}

impl<const L: usize> Arithmetic for Fixed<'_, L> {
    type Sum = Wide<L>;
    type Quotient = (bool, [u64; L]);
    fn start(&self, i: Option<usize>) -> Wide<L> {
        i.map_or(Wide::ZERO, |i| self.dividend[i])
    }
    fn subtract(&self, sum: &mut Wide<L>, (negative, m): &(bool, [u64; L]), j: usize) {
        // −q·b_j: a subtraction when q·b_j is positive.
        let c = self.small[j];
        sum.mul_add(c.unsigned_abs(), m, *negative == (c < 0));
    }
    fn is_zero(&self, sum: &Wide<L>) -> bool {
        sum.is_zero()
    }
    fn divide(&self, sum: Wide<L>) -> Result<(bool, [u64; L]), Stop> {
        let (negative, m) = sum.sign_magnitude();
        let lead = self.small[0];
        let q = div_exact_small(m, lead.unsigned_abs()).ok_or(Stop::NotExact)?;
        if bits(&q) >= self.q_bits {
            return Err(Stop::TooWide);
        }
        Ok((negative != (lead < 0), q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms(packing: Packing, list: &[(&[u32], i64)]) -> Vec<(u64, BigInt)> {
        let mut t: Vec<(u64, BigInt)> = list.iter().map(|(e, c)| (packing.pack(e), BigInt::from(*c))).collect();
        t.sort_by_key(|x| std::cmp::Reverse(x.0));
        t
    }

    fn product(a: &[(u64, BigInt)], b: &[(u64, BigInt)]) -> Vec<(u64, BigInt)> {
        let mut acc: std::collections::BTreeMap<u64, BigInt> = Default::default();
        for (ka, ca) in a {
            for (kb, cb) in b {
                *acc.entry(ka + kb).or_default() += ca * cb;
            }
        }
        acc.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect()
    }

    fn refs(t: &[(u64, BigInt)]) -> Vec<(u64, &BigInt)> {
        t.iter().map(|(k, c)| (*k, c)).collect()
    }

    #[test]
    fn a_product_divided_by_a_factor_gives_the_other_back() {
        let packing = Packing::fitting(3, 30).expect("fits");
        let q =
            terms(packing, &[(&[3, 1, 0], 7), (&[2, 0, 2], -5), (&[1, 1, 1], 3), (&[0, 0, 4], 1), (&[0, 0, 0], -9)]);
        // b's lead is not largest in every variable: the streams' products overtake each other.
        let b = terms(packing, &[(&[1, 0, 0], 2), (&[0, 3, 0], -1), (&[0, 0, 2], 4), (&[0, 0, 0], 1)]);
        let a = product(&q, &b);
        assert_eq!(heap_quotient(packing, 3, &refs(&a), &refs(&b)), Some(q.clone()));
        // One coefficient changed: not divisible.
        let mut off = a.clone();
        off[3].1 += 1;
        assert_eq!(heap_quotient(packing, 3, &refs(&off), &refs(&b)), None);
        // A leading coefficient that does not divide the result's.
        let b2 = terms(packing, &[(&[1, 0, 0], 3), (&[0, 0, 0], 1)]);
        assert_eq!(heap_quotient(packing, 3, &refs(&a), &refs(&b2)), None);
        // Zero divided: zero.
        assert_eq!(heap_quotient(packing, 3, &[], &refs(&b)), Some(vec![]));
    }

    /// A divisor beyond machine integers takes the `BigInt` sums; quotient coefficients past the
    /// fixed width's bound stop the fixed-width division, which the `BigInt` one then does.
    #[test]
    fn big_divisors_and_wide_quotients_take_big_integers() {
        let packing = Packing::fitting(2, 30).expect("fits");
        let big = |t: &[(u64, BigInt)], scale: &BigInt| -> Vec<(u64, BigInt)> {
            t.iter().map(|(k, c)| (*k, c * scale)).collect()
        };
        let q = terms(packing, &[(&[2, 1], 3), (&[1, 1], -7), (&[0, 2], 5)]);
        let b = terms(packing, &[(&[1, 0], 1), (&[0, 1], -2), (&[0, 0], 9)]);
        let huge = BigInt::from(1u8) << 70;
        let b_big = big(&b, &huge);
        let a = product(&q, &b_big);
        assert_eq!(heap_quotient(packing, 2, &refs(&a), &refs(&b_big)), Some(q.clone()));
        let a = product(&q, &b);
        let small: Vec<i64> = b.iter().map(|(_, c)| c.to_i64().expect("small")).collect();
        assert!(matches!(fixed::<2>(packing, 2, &refs(&a), &refs(&b), &small, 2), Err(Stop::TooWide)), "|7| ≥ 2^2");
        assert_eq!(fixed::<2>(packing, 2, &refs(&a), &refs(&b), &small, 8).ok(), Some(q.clone()));
        assert_eq!(divide(packing, 2, &refs(&a), &refs(&b), &Big { a: &refs(&a), b: &refs(&b) }).ok(), Some(q));
    }

    proptest::proptest! {
        #[test]
        fn random_products_divide_exactly(
            qs in proptest::collection::vec((proptest::collection::vec(0u32..4, 3), -50i64..50), 1..15),
            bs in proptest::collection::vec((proptest::collection::vec(0u32..4, 3), -50i64..50), 1..8),
            bump in 0usize..40,
        ) {
            let packing = Packing::fitting(3, 20).expect("fits");
            let make = |list: &[(Vec<u32>, i64)]| -> Vec<(u64, BigInt)> {
                let mut acc: std::collections::BTreeMap<u64, BigInt> = Default::default();
                for (e, c) in list {
                    *acc.entry(packing.pack(e)).or_default() += BigInt::from(*c);
                }
                acc.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect()
            };
            let (q, b) = (make(&qs), make(&bs));
            proptest::prop_assume!(!b.is_empty());
            let a = product(&q, &b);
            proptest::prop_assert_eq!(heap_quotient(packing, 3, &refs(&a), &refs(&b)), Some(q.clone()));
            // a + x^e for a monomial: b divides it only if b is a unit times a monomial dividing it.
            if b.len() > 1 && !a.is_empty() {
                let mut off = a.clone();
                let i = bump % off.len();
                off[i].1 += 1;
                off.retain(|t| !t.1.is_zero());
                proptest::prop_assert_eq!(heap_quotient(packing, 3, &refs(&off), &refs(&b)), None);
            }
        }
    }
}
