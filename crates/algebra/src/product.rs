//! The product kernel of both polynomial types: Σ_i Σ_j (a_i b_j) x^(e_i + e_j), the operation
//! the expansions spend most of their time in (adding fractions multiplies numerators by
//! denominators).
//!
//! Shortcuts, all exact. Where the product's exponent box is small against the work (large
//! operands in a few variables, as the expansions' numerators are), products are summed in a
//! flat array over the box ([`ExponentBox`]): no hashing and no sort. Otherwise monomials of up
//! to 8 variables whose exponent sums fit min(⌊64/n⌋, 32) bits are packed into one `u64` (lex
//! order is integer order, [`Packing`]) and summed in a hash map. The sums themselves: where
//! every coefficient fits in an `i64` and no output coefficient (a sum of at most min(|a|, |b|)
//! products) can leave `i128`, in `i128`; on the flat array, where one operand's coefficients are `i64`s, in
//! fixed-width integers of a few limbs ([`Wide`]) sized by the same bound; else in `BigInt`s.
//! The first two avoid a big-integer allocation per product. The hash maps key on packed
//! monomials with `rustc-hash`'s Fx hash: the keys are our own, so the default hasher's
//! resistance to chosen keys buys nothing and costs a SipHash round per product.

use crate::exponent_box::{ExponentBox, MAX_BOX_VARS};
use crate::packed_monomial::{largest_exponent, Packing};
use crate::poly::{product_exponents, Exponents};
use crate::sliced_product::SlicePlan;
use crate::wide::{magnitude_limbs, Scratch, Wide};
use num_bigint::{BigInt, Sign};
use num_traits::{ToPrimitive, Zero};
use rustc_hash::FxHashMap;
use std::collections::hash_map::Entry;

/// One operand's terms: exponents (over the shared variables) and integer coefficients.
pub(crate) type Terms<'a> = [(&'a Exponents, &'a BigInt)];

/// The product's terms over the same `n` variables, in descending lex order, zeros dropped.
pub(crate) fn product_terms(n: usize, a: &Terms<'_>, b: &Terms<'_>) -> Vec<(Exponents, BigInt)> {
    if let Some(grid) = DenseGrid::fitting(n, a, b) {
        return grid.product(a, b);
    }
    let largest = |t: &Terms<'_>| largest_exponent(t.iter().map(|(e, _)| *e));
    if let Some(packing) = Packing::for_sum(n, largest(a), largest(b)) {
        let kb: Vec<u64> = b.iter().map(|(e, _)| packing.pack(e)).collect();
        let ka: Vec<u64> = a.iter().map(|(e, _)| packing.pack(e)).collect();
        if let Some(plan) = SlicePlan::choose(packing, n, &ka, &kb) {
            return sliced(&plan, &ka, &kb, a, b).into_iter().map(|(k, c)| (packing.unpack(k), c)).collect();
        }
        let capacity = expected_terms(a, b);
        let mut packed: Vec<(u64, BigInt)> = match small_coefficients(a, b) {
            Some((sa, sb)) => {
                let mut acc: FxHashMap<u64, i128> = FxHashMap::default();
                acc.reserve(capacity);
                for (ka, ca) in ka.iter().zip(&sa) {
                    for (k2, cb) in kb.iter().zip(&sb) {
                        *acc.entry(ka + k2).or_insert(0) += i128::from(*ca) * i128::from(*cb);
                    }
                }
                acc.into_iter().filter(|(_, c)| *c != 0).map(|(k, c)| (k, BigInt::from(c))).collect()
            }
            None => {
                let mut acc: FxHashMap<u64, BigInt> = FxHashMap::default();
                acc.reserve(capacity);
                for (ka, (_, ca)) in ka.iter().zip(a) {
                    for (k2, (_, cb)) in kb.iter().zip(b) {
                        let p = *ca * *cb;
                        match acc.entry(ka + k2) {
                            Entry::Occupied(mut o) => *o.get_mut() += p,
                            Entry::Vacant(v) => {
                                v.insert(p);
                            }
                        }
                    }
                }
                acc.into_iter().filter(|(_, c)| !c.is_zero()).collect()
            }
        };
        packed.sort_unstable_by_key(|x| std::cmp::Reverse(x.0));
        return packed.into_iter().map(|(k, c)| (packing.unpack(k), c)).collect();
    }
    let mut acc: FxHashMap<Exponents, BigInt> = FxHashMap::default();
    acc.reserve(expected_terms(a, b));
    for (ea, ca) in a {
        for (eb, cb) in b {
            let p = *ca * *cb;
            match acc.entry(product_exponents(ea, eb)) {
                Entry::Occupied(mut o) => *o.get_mut() += p,
                Entry::Vacant(v) => {
                    v.insert(p);
                }
            }
        }
    }
    let mut terms: Vec<(Exponents, BigInt)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
    terms.sort_unstable_by(|x, y| y.0.cmp(&x.0));
    terms
}

/// Room to reserve for the product's distinct monomials: at most |a|·|b|, and no more than
/// 4(|a| + |b|) ahead of need (the map grows past that where it must). Where the exponent box
/// is small against |a|·|b| the dense grid takes the product instead; a sparse product of two
/// 20,000-term numerators in five variables has far fewer than the 4·10^8 distinct terms that
/// reserving |a|·|b| allocated — 7.6 GB, which ended the sleigh's symbolic order 5.
fn expected_terms(a: &Terms<'_>, b: &Terms<'_>) -> usize {
    a.len().saturating_mul(b.len()).min(4 * (a.len() + b.len()))
}

/// The product over its exponent box ([`ExponentBox`]), where the box is small against the
/// work: each operand's terms numbered from its own corner, so that a product's number is the
/// sum of its factors' numbers.
struct DenseGrid {
    grid: ExponentBox,
    n: usize,
    /// Each operand's least exponents.
    corners: [[u32; MAX_BOX_VARS]; 2],
}

impl DenseGrid {
    fn fitting(n: usize, a: &Terms<'_>, b: &Terms<'_>) -> Option<Self> {
        if n == 0 || n > MAX_BOX_VARS || a.is_empty() || b.is_empty() {
            return None;
        }
        let work = a.len().checked_mul(b.len())?;
        if work < 64 {
            return None;
        }
        let (la, ha) = ExponentBox::bounds(n, a.iter().map(|(e, _)| *e));
        let (lb, hb) = ExponentBox::bounds(n, b.iter().map(|(e, _)| *e));
        let (mut low, mut high) = ([0u32; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
        for i in 0..n {
            low[i] = la[i].checked_add(lb[i])?;
            high[i] = ha[i].checked_add(hb[i])?;
        }
        // At most a few entries per product to zero and scan.
        Some(Self { grid: ExponentBox::new(n, low, high, 4 * work)?, n, corners: [la, lb] })
    }

    /// Numbers of an operand's terms, counted from that operand's own corner.
    fn offsets(&self, t: &Terms<'_>, corner: &[u32; MAX_BOX_VARS]) -> Vec<usize> {
        t.iter().map(|(e, _)| self.grid.offset_from(&corner[..self.n], e)).collect()
    }

    fn exponents(&self, index: usize) -> Exponents {
        self.grid.exponents(index)
    }

    fn product(&self, a: &Terms<'_>, b: &Terms<'_>) -> Vec<(Exponents, BigInt)> {
        let (oa, ob) = (self.offsets(a, &self.corners[0]), self.offsets(b, &self.corners[1]));
        let (sa, sb) = (machine_integers(a), machine_integers(b));
        let fixed_width = match (sa, sb) {
            (Some(sa), Some(sb)) if sums_fit_i128(&sa, &sb) => {
                return i128::with_zeros_left_zero(self.grid.volume(), |acc| {
                    for (ia, ca) in oa.iter().zip(&sa) {
                        let ca = i128::from(*ca);
                        for (ib, cb) in ob.iter().zip(&sb) {
                            acc[ia + ib] += ca * i128::from(*cb);
                        }
                    }
                    self.drain(acc, oa.len().max(ob.len()), BigInt::from)
                });
            }
            (Some(sa), _) => self.wide_product(&sa, &oa, b, &ob),
            (None, Some(sb)) => self.wide_product(&sb, &ob, a, &oa),
            (None, None) => None,
        };
        // Neither operand of machine integers: big-integer sums.
        fixed_width.unwrap_or_else(|| {
            let mut acc: Vec<BigInt> = vec![BigInt::zero(); self.grid.volume()];
            for (ia, (_, ca)) in oa.iter().zip(a) {
                for (ib, (_, cb)) in ob.iter().zip(b) {
                    acc[ia + ib] += *ca * *cb;
                }
            }
            acc.into_iter()
                .enumerate()
                .rev()
                .filter(|(_, c)| !c.is_zero())
                .map(|(k, c)| (self.exponents(k), c))
                .collect()
        })
    }

    /// The product in fixed-width accumulators ([`Wide`]) of an operand with `i64` coefficients
    /// `s` (numbered `os`) and another `w` (numbered `ow`), where every sum fits in at most 8
    /// limbs; None otherwise.
    fn wide_product(&self, s: &[i64], os: &[usize], w: &Terms<'_>, ow: &[usize]) -> Option<Vec<(Exponents, BigInt)>> {
        match sum_limbs(s, w) {
            0..=2 => self.wide::<2>(s, os, w, ow),
            3 => self.wide::<3>(s, os, w, ow),
            4 => self.wide::<4>(s, os, w, ow),
            5 => self.wide::<5>(s, os, w, ow),
            6 => self.wide::<6>(s, os, w, ow),
            7 | 8 => self.wide::<8>(s, os, w, ow),
            _ => None,
        }
    }

    fn wide<const L: usize>(
        &self,
        s: &[i64],
        os: &[usize],
        w: &Terms<'_>,
        ow: &[usize],
    ) -> Option<Vec<(Exponents, BigInt)>>
    where
        Wide<L>: Scratch,
    {
        let limbs: Vec<([u64; L], bool)> =
            w.iter().map(|(_, c)| Some((magnitude_limbs::<L>(c)?, c.sign() == Sign::Minus))).collect::<Option<_>>()?;
        Some(Wide::<L>::with_zeros_left_zero(self.grid.volume(), |acc| {
            for (is, cs) in os.iter().zip(s) {
                let (m, s_negative) = (cs.unsigned_abs(), *cs < 0);
                for (iw, (cw, w_negative)) in ow.iter().zip(&limbs) {
                    acc[is + iw].mul_add(m, cw, s_negative != *w_negative);
                }
            }
            self.drain(acc, os.len().max(ow.len()), Wide::to_bigint)
        }))
    }

    /// The nonzero sums as terms in descending order, each entry left zero behind it (the
    /// thread's scratch then needs no second pass to clear); room for `at_least` terms taken at
    /// once (a product has at least as many as its larger operand, but for cancellations).
    fn drain<T: Copy + Default + PartialEq>(
        &self,
        acc: &mut [T],
        at_least: usize,
        big: impl Fn(T) -> BigInt,
    ) -> Vec<(Exponents, BigInt)> {
        let zero = T::default();
        let mut terms = Vec::with_capacity(at_least);
        for (k, c) in acc.iter_mut().enumerate().rev() {
            if *c != zero {
                terms.push((self.exponents(k), big(std::mem::replace(c, zero))));
            }
        }
        terms
    }
}

/// Limbs enough for every sum of products of `s`'s and `w`'s coefficients (a sum of at most
/// min(|s|, |w|) of them): |sum| < max|s| · max|w| · min(|s|, |w|), that many bits and a sign.
fn sum_limbs(s: &[i64], w: &Terms<'_>) -> u64 {
    let s_bits = s.iter().map(|c| 64 - c.unsigned_abs().leading_zeros() as u64).max().unwrap_or(0);
    let w_bits = w.iter().map(|(_, c)| c.bits()).max().unwrap_or(0);
    let count_bits = 64 - (s.len().min(w.len()) as u64).leading_zeros() as u64;
    (s_bits + w_bits + count_bits + 1).div_ceil(64)
}

/// A sparse product summed slice by slice ([`SlicePlan`]): in `i128` where the coefficients
/// allow, in fixed-width integers where one operand's are `i64`s, else in `BigInt`s.
fn sliced(plan: &SlicePlan, ka: &[u64], kb: &[u64], a: &Terms<'_>, b: &Terms<'_>) -> Vec<(u64, BigInt)> {
    let (sa, sb) = (machine_integers(a), machine_integers(b));
    let fixed_width = match (sa, sb) {
        (Some(sa), Some(sb)) if sums_fit_i128(&sa, &sb) => {
            let sums = plan.sum(ka, kb, 0i128, |s, i, j| *s += i128::from(sa[i]) * i128::from(sb[j]), |s| *s == 0);
            return sums.into_iter().map(|(k, c)| (k, BigInt::from(c))).collect();
        }
        (Some(sa), _) => sliced_wide(plan, ka, kb, &sa, b, false),
        (None, Some(sb)) => sliced_wide(plan, ka, kb, &sb, a, true),
        (None, None) => None,
    };
    fixed_width.unwrap_or_else(|| plan.sum(ka, kb, BigInt::zero(), |s, i, j| *s += a[i].1 * b[j].1, |s| s.is_zero()))
}

/// [`sliced`] in [`Wide`] sums: `s` the `i64` operand's coefficients, `w` the other's; `s_is_b`
/// says which side s is (the plan's sums name a's term first). None past 8 limbs.
fn sliced_wide(
    plan: &SlicePlan,
    ka: &[u64],
    kb: &[u64],
    s: &[i64],
    w: &Terms<'_>,
    s_is_b: bool,
) -> Option<Vec<(u64, BigInt)>> {
    fn sums<const L: usize>(
        plan: &SlicePlan,
        (ka, kb): (&[u64], &[u64]),
        s: &[i64],
        w: &Terms<'_>,
        s_is_b: bool,
    ) -> Option<Vec<(u64, BigInt)>> {
        let limbs: Vec<([u64; L], bool)> =
            w.iter().map(|(_, c)| Some((magnitude_limbs::<L>(c)?, c.sign() == Sign::Minus))).collect::<Option<_>>()?;
        let add = |acc: &mut Wide<L>, i: usize, j: usize| {
            let (is, iw) = if s_is_b { (j, i) } else { (i, j) };
            let (cw, w_negative) = &limbs[iw];
            acc.mul_add(s[is].unsigned_abs(), cw, (s[is] < 0) != *w_negative);
        };
        let sums = plan.sum(ka, kb, Wide::<L>::ZERO, add, |c| c.is_zero());
        Some(sums.into_iter().map(|(k, c)| (k, c.to_bigint())).collect())
    }
    let keys = (ka, kb);
    match sum_limbs(s, w) {
        0..=2 => sums::<2>(plan, keys, s, w, s_is_b),
        3 => sums::<3>(plan, keys, s, w, s_is_b),
        4 => sums::<4>(plan, keys, s, w, s_is_b),
        5 => sums::<5>(plan, keys, s, w, s_is_b),
        6 => sums::<6>(plan, keys, s, w, s_is_b),
        7 | 8 => sums::<8>(plan, keys, s, w, s_is_b),
        _ => None,
    }
}

/// The coefficients as `i64`s, if each fits and no sum of min(|a|, |b|) products of them can
/// leave `i128`.
fn small_coefficients(a: &Terms<'_>, b: &Terms<'_>) -> Option<(Vec<i64>, Vec<i64>)> {
    let (sa, sb) = (machine_integers(a)?, machine_integers(b)?);
    sums_fit_i128(&sa, &sb).then_some((sa, sb))
}

/// An operand's coefficients as `i64`s, if each fits.
fn machine_integers(t: &Terms<'_>) -> Option<Vec<i64>> {
    t.iter().map(|(_, c)| c.to_i64()).collect()
}

/// Whether no sum of min(|a|, |b|) products of these coefficients can leave `i128`.
fn sums_fit_i128(sa: &[i64], sb: &[i64]) -> bool {
    let largest = |s: &[i64]| s.iter().map(|c| c.unsigned_abs()).max().unwrap_or(0) as u128;
    let terms = sa.len().min(sb.len()) as u128;
    largest(sa).checked_mul(largest(sb)).and_then(|p| p.checked_mul(terms)).is_some_and(|bound| bound < (1u128 << 127))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms(list: &[(Vec<u32>, i128)]) -> Vec<(Exponents, BigInt)> {
        list.iter().map(|(e, c)| (e.as_slice().into(), BigInt::from(*c))).collect()
    }

    /// The schoolbook product with nothing packed and big integers throughout.
    fn reference(a: &[(Exponents, BigInt)], b: &[(Exponents, BigInt)]) -> Vec<(Exponents, BigInt)> {
        let mut acc: std::collections::BTreeMap<Exponents, BigInt> = Default::default();
        for (ea, ca) in a {
            for (eb, cb) in b {
                *acc.entry(product_exponents(ea, eb)).or_default() += ca * cb;
            }
        }
        acc.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect()
    }

    #[test]
    fn every_path_is_the_schoolbook_product() {
        let refs = |t: &[(Exponents, BigInt)]| -> Vec<(Exponents, BigInt)> { t.to_vec() };
        let cases = [
            // small coefficients, packed: the i128 path (and cancellation to zero)
            (terms(&[(vec![1, 0], 3), (vec![0, 1], -2)]), terms(&[(vec![1, 0], 3), (vec![0, 1], 2)])),
            // coefficients at the edge of i64: products near 2^126, still exact
            (
                terms(&[(vec![2], i64::MAX as i128), (vec![0], i64::MIN as i128)]),
                terms(&[(vec![1], i64::MAX as i128), (vec![0], -1)]),
            ),
            // a coefficient beyond i64: the big-integer packed path
            (terms(&[(vec![1, 1], 1 << 70), (vec![0, 0], 5)]), terms(&[(vec![1, 0], -(1 << 65)), (vec![0, 2], 7)])),
            // five variables: packed in 12-bit fields
            (
                terms(&[(vec![1, 0, 0, 0, 2], 4), (vec![0, 0, 0, 1, 0], -1)]),
                terms(&[(vec![0, 1, 0, 0, 1], 9), (vec![0, 0, 0, 1, 0], 1)]),
            ),
            // five variables whose exponents sum past 2^12: nothing packed
            (
                terms(&[(vec![3000, 0, 0, 0, 2], 4), (vec![0, 0, 0, 1, 0], -1)]),
                terms(&[(vec![1500, 1, 0, 0, 1], 9), (vec![0, 0, 0, 1, 0], 1)]),
            ),
            // nine variables: nothing packed
            (
                terms(&[(vec![1, 0, 0, 0, 2, 0, 0, 0, 1], 4), (vec![0, 0, 0, 1, 0, 0, 3, 0, 0], -1)]),
                terms(&[(vec![0, 1, 0, 0, 1, 0, 0, 2, 0], 9), (vec![0, 0, 0, 1, 0, 0, 0, 0, 0], 1)]),
            ),
            // one variable, exponents past 2^16 when summed: packed in a 32-bit field
            (terms(&[(vec![40000], 2)]), terms(&[(vec![40000], 3), (vec![0], 1)])),
        ];
        for (a, b) in cases {
            let (ra, rb) = (refs(&a), refs(&b));
            let ta: Vec<(&Exponents, &BigInt)> = ra.iter().map(|(e, c)| (e, c)).collect();
            let tb: Vec<(&Exponents, &BigInt)> = rb.iter().map(|(e, c)| (e, c)).collect();
            assert_eq!(product_terms(a[0].0.len(), &ta, &tb), reference(&a, &b), "{a:?} * {b:?}");
        }
    }

    /// Products of dense operands (every coefficient size and accumulator) and of sparse ones:
    /// the dense grid takes the first, the hash map the second, and each is the schoolbook product.
    #[test]
    fn the_dense_grid_and_the_hash_map_agree_with_the_schoolbook_product() {
        let dense = |scale: i128| {
            let mut list = Vec::new();
            for i in 0..6u32 {
                for j in 0..6u32 {
                    list.push((vec![i + 2, j, 1], scale * (i128::from(i) - 2 * i128::from(j) + 1)));
                }
            }
            terms(&list)
        };
        let sparse = terms(&[(vec![0, 0, 0], 1), (vec![50, 0, 3], -4), (vec![0, 60, 0], 9), (vec![7, 7, 70], 2)]);
        // i128 sums; small times large (fixed-width sums, both ways round); large times large.
        let pairs = [
            (dense(1), dense(-3), true),
            (dense(1), dense(1 << 100), true),
            (dense(1 << 100), dense(7), true),
            (dense(1 << 80), dense(1 << 90), true),
            (sparse.clone(), sparse, false),
        ];
        for (a, b, grid) in pairs {
            let ta: Vec<(&Exponents, &BigInt)> = a.iter().map(|(e, c)| (e, c)).collect();
            let tb: Vec<(&Exponents, &BigInt)> = b.iter().map(|(e, c)| (e, c)).collect();
            assert_eq!(DenseGrid::fitting(3, &ta, &tb).is_some(), grid);
            assert_eq!(product_terms(3, &ta, &tb), reference(&a, &b));
        }
    }

    /// Sparse products large enough to be summed slice by slice, in each kind of sum (i128,
    /// fixed width either way round, big integers): the schoolbook product.
    #[test]
    fn sliced_sums_are_the_schoolbook_product() {
        let sparse = |count: u32, seed: u32, scale: i128| {
            let list: Vec<(Vec<u32>, i128)> = (0..count)
                .map(|t| {
                    let e =
                        vec![(t * 7 + seed) % 6, 40 * ((t * 3 + seed) % 7), 50 * ((t * 11) % 5), (t + seed) % 9, t % 4];
                    (e, scale * (i128::from(t % 17) - 8))
                })
                .collect();
            let mut merged: std::collections::BTreeMap<Exponents, BigInt> = Default::default();
            for (e, c) in &list {
                *merged.entry(e.as_slice().into()).or_default() += BigInt::from(*c);
            }
            merged.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect::<Vec<_>>()
        };
        for (sa, sb) in [(1, 1), (1, 1 << 100), (1 << 100, 3), (1 << 90, 1 << 100)] {
            let (a, b) = (sparse(300, 1, sa), sparse(200, 2, sb));
            let ta: Vec<(&Exponents, &BigInt)> = a.iter().map(|(e, c)| (e, c)).collect();
            let tb: Vec<(&Exponents, &BigInt)> = b.iter().map(|(e, c)| (e, c)).collect();
            assert!(DenseGrid::fitting(5, &ta, &tb).is_none(), "sparse");
            let packing = Packing::for_sum(5, 300, 300).expect("fits");
            let keys = |t: &Terms<'_>| t.iter().map(|(e, _)| packing.pack(e)).collect::<Vec<u64>>();
            assert!(SlicePlan::choose(packing, 5, &keys(&ta), &keys(&tb)).is_some(), "split");
            assert_eq!(product_terms(5, &ta, &tb), reference(&a, &b), "coefficients {sa} and {sb}");
        }
    }

    /// Five and six variables (the sleigh's and the inertia twistcar's symbols): dense operands
    /// take the grid, and the product is the schoolbook one.
    #[test]
    fn the_dense_grid_serves_five_and_six_variables() {
        for n in [5usize, 6] {
            let mut list = Vec::new();
            for i in 0..3u32 {
                for j in 0..3u32 {
                    for k in 0..3u32 {
                        let mut e = vec![i, j, k, (i + j) % 2, 1];
                        e.resize(n, k % 2);
                        list.push((e, i128::from(i * 9 + j * 3 + k) - 13));
                    }
                }
            }
            let a = terms(&list);
            let ta: Vec<(&Exponents, &BigInt)> = a.iter().map(|(e, c)| (e, c)).collect();
            assert!(DenseGrid::fitting(n, &ta, &ta).is_some(), "{n} variables");
            let mut sorted = a.clone();
            sorted.sort_by(|x, y| y.0.cmp(&x.0));
            assert_eq!(product_terms(n, &ta, &ta), reference(&sorted, &sorted));
        }
    }

    proptest::proptest! {
        #[test]
        fn random_products_are_the_schoolbook_product(
            vars in 1usize..10,
            a in proptest::collection::vec((proptest::collection::vec(0u32..5, 9), -1i128 << 90..1i128 << 90, 0u32..3), 1..12),
            b in proptest::collection::vec((proptest::collection::vec(0u32..5, 9), -1i128 << 90..1i128 << 90, 0u32..3), 1..12),
        ) {
            // Coefficients of three sizes: small, near i64, beyond it (the shift picks one).
            let make = |t: &[(Vec<u32>, i128, u32)]| -> Vec<(Exponents, BigInt)> {
                let mut out: std::collections::BTreeMap<Exponents, BigInt> = Default::default();
                for (e, c, size) in t {
                    let c = match size { 0 => c >> 80, 1 => c >> 27, _ => *c };
                    *out.entry(e[..vars].into()).or_default() += BigInt::from(c);
                }
                out.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect()
            };
            let (a, b) = (make(&a), make(&b));
            let ta: Vec<(&Exponents, &BigInt)> = a.iter().map(|(e, c)| (e, c)).collect();
            let tb: Vec<(&Exponents, &BigInt)> = b.iter().map(|(e, c)| (e, c)).collect();
            proptest::prop_assert_eq!(product_terms(vars, &ta, &tb), reference(&a, &b));
        }
    }
}
