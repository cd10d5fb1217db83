//! Σ_g k_g · S_g · Π_j f_j^(d_gj): numerators raised to a common denominator by the factors each
//! lacks, scaled to a common content and summed — the heart of adding fractions over a factor
//! base ([`crate::FactoredFraction`]'s `add` and `sum_all`).
//!
//! Multiplying each S_g by its whole cofactor Π_j f_j^(d_gj) costs |S_g| · |cofactor| products,
//! and the cofactor of a dozen small factors has a thousand terms; yet in a few variables the
//! raised numerator has hardly more terms than S_g (the products coalesce). Here the sum stays
//! in a flat array over its exponent box ([`ExponentBox`]) of fixed-width integers ([`Wide`])
//! from start to end: each factor multiplies in place, one small factor at a time (|f| products
//! per term), and the parts share those multiplications in a Horner scheme — parts that lack a
//! factor to the same power are summed first and multiplied once. The torque expansion's order 8
//! spent a third of its time in the cofactor products, and more in converting each raised
//! numerator to big integers and merging them. Here no coefficient becomes a `BigInt` before
//! the end, where the exact sum is read out once.

use crate::exponent_box::{ExponentBox, MAX_BOX_VARS};
use crate::intpoly::IntPolynomial;
use crate::poly::{embed_terms, Exponents};
use crate::wide::{magnitude_limbs, Scratch, Wide};
use num_bigint::{BigInt, Sign};
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::borrow::Cow;
use std::sync::Arc;

/// One term of the sum: k · S · Π_j f_j^(d_j).
pub(crate) struct RaisedPart<'a> {
    /// S.
    pub poly: &'a IntPolynomial,
    /// k.
    pub scale: BigInt,
    /// The powers of factors it lacks, (j, d_j) with d_j > 0 and j an index into the factors
    /// of [`raised_sum`], each j at most once.
    pub missing: Vec<(usize, u32)>,
}

/// Σ k · S · Π_j f_j^(d_j) over the parts, exactly, where it fits a dense box
/// ([`ExponentBox::MAX_VOLUME`], and at most 8 entries per term of the parts, or 2,048) and 8
/// limbs, and every factor it raises by has machine-integer coefficients; None otherwise (the
/// caller multiplies and adds the usual way).
pub(crate) fn raised_sum<'a>(parts: &[RaisedPart<'a>], factors: &[&'a IntPolynomial]) -> Option<IntPolynomial> {
    let parts: Vec<&RaisedPart<'a>> = parts.iter().filter(|p| !p.poly.is_zero() && !p.scale.is_zero()).collect();
    let mut vars: Vec<String> = parts.iter().flat_map(|p| p.poly.vars.iter().cloned()).collect();
    for p in &parts {
        vars.extend(p.missing.iter().flat_map(|&(j, _)| factors[j].vars.iter().cloned()));
    }
    vars.sort();
    vars.dedup();
    let n = vars.len();
    let vars = Arc::new(vars);
    if n == 0 {
        // Numbers alone (or nothing).
        let mut total = BigInt::zero();
        for p in &parts {
            let mut c = &p.poly.terms[0].1 * &p.scale;
            for &(j, m) in &p.missing {
                c *= factors[j].terms.first().map_or_else(BigInt::zero, |(_, f)| f.clone()).pow(m);
            }
            total += c;
        }
        let terms = if total.is_zero() { vec![] } else { vec![(Exponents::new(), total)] };
        return Some(IntPolynomial { vars, terms });
    }
    if n > MAX_BOX_VARS {
        return None;
    }
    // Bounds first, over each polynomial's own variables (the box decides before anything is
    // copied: the sleigh's sums of millions of terms are too sparse for it).
    let bounds = |p: &IntPolynomial| -> ([u32; MAX_BOX_VARS], [u32; MAX_BOX_VARS]) {
        let (l, h) = ExponentBox::bounds(p.vars.len(), p.terms.iter().map(|(e, _)| e));
        let (mut low, mut high) = ([0u32; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
        for (i, v) in p.vars.iter().enumerate() {
            if let Ok(k) = vars.binary_search(v) {
                (low[k], high[k]) = (l[i], h[i]);
            }
        }
        (low, high)
    };
    let mut used: Vec<usize> = parts.iter().flat_map(|p| p.missing.iter().map(|&(j, _)| j)).collect();
    used.sort_unstable();
    used.dedup();
    // Each used factor's greatest exponents and the bits of its 1-norm.
    let mut factor_high = vec![[0u32; MAX_BOX_VARS]; factors.len()];
    let mut factor_norm_bits = vec![0u64; factors.len()];
    for &j in &used {
        factor_norm_bits[j] = factors[j].terms.iter().map(|(_, c)| c.abs()).sum::<BigInt>().bits();
        factor_high[j] = bounds(factors[j]).1;
    }
    // The box: every partial product of S by some of its factors lies between S's least
    // exponents and S's greatest plus all its factors' greatest.
    let (mut low, mut high) = ([u32::MAX; MAX_BOX_VARS], [0u32; MAX_BOX_VARS]);
    for p in &parts {
        let (l, mut h) = bounds(p.poly);
        for &(j, m) in &p.missing {
            for i in 0..n {
                h[i] = h[i].checked_add(factor_high[j][i].checked_mul(m)?)?;
            }
        }
        for i in 0..n {
            low[i] = low[i].min(l[i]);
            high[i] = high[i].max(h[i]);
        }
    }
    let entries: usize = parts.iter().map(|p| p.poly.terms.len()).sum();
    let grid = ExponentBox::new(n, low, high, 8 * entries.max(256))?;
    // |coefficient| ≤ Σ |k| ‖S‖_∞ Π_j ‖f_j‖_1^(d_j): that many bits, the count's and a sign.
    let bits = parts
        .iter()
        .map(|p| {
            let raised: u64 = p.missing.iter().map(|&(j, m)| factor_norm_bits[j] * u64::from(m)).sum();
            p.poly.terms.iter().map(|(_, c)| c.bits()).max().unwrap_or(0) + p.scale.bits() + raised
        })
        .max()
        .unwrap_or(0);
    let count_bits = 64 - u64::from((parts.len() as u64).leading_zeros());
    let limbs = (bits + count_bits + 1).div_ceil(64);
    if limbs > 8 {
        return None;
    }
    let over = |p: &'a IntPolynomial| -> Cow<'a, [(Exponents, BigInt)]> {
        if *p.vars == *vars {
            Cow::Borrowed(&p.terms)
        } else {
            Cow::Owned(embed_terms(&p.vars, &p.terms, &vars))
        }
    };
    let mut factor_terms: Vec<Vec<(Exponents, i64)>> = vec![Vec::new(); factors.len()];
    for &j in &used {
        factor_terms[j] =
            over(factors[j]).iter().map(|(e, c)| Some((e.clone(), c.to_i64()?))).collect::<Option<_>>()?;
    }
    let terms: Vec<Cow<'a, [(Exponents, BigInt)]>> = parts.iter().map(|p| over(p.poly)).collect();
    let zero = [0u32; MAX_BOX_VARS];
    let factor_shifts: Vec<Vec<(usize, i64)>> = factor_terms
        .iter()
        .map(|t| {
            let mut s: Vec<(usize, i64)> = t.iter().map(|(e, c)| (grid.offset_from(&zero[..n], e), *c)).collect();
            s.sort_unstable();
            s
        })
        .collect();
    let levels: Vec<Vec<u32>> = parts
        .iter()
        .map(|p| {
            let mut v = vec![0u32; factors.len()];
            for &(j, m) in &p.missing {
                v[j] += m;
            }
            v
        })
        .collect();
    let scales: Vec<&BigInt> = parts.iter().map(|p| &p.scale).collect();
    let layout = Layout { grid: &grid, factors: &factor_shifts, levels: &levels, terms: &terms, scales: &scales };
    let out = match limbs {
        0..=2 => layout.sum::<2>(),
        3 => layout.sum::<3>(),
        4 => layout.sum::<4>(),
        5 => layout.sum::<5>(),
        6 => layout.sum::<6>(),
        _ => layout.sum::<8>(),
    };
    Some(IntPolynomial { vars, terms: out })
}

/// The box, each factor's terms as shifts in it (ascending, with machine-integer coefficients),
/// each part's exponent of each factor, its terms and its scale.
struct Layout<'a> {
    grid: &'a ExponentBox,
    factors: &'a [Vec<(usize, i64)>],
    levels: &'a [Vec<u32>],
    terms: &'a [Cow<'a, [(Exponents, BigInt)]>],
    scales: &'a [&'a BigInt],
}

/// A flat array over the box and the range of its entries that may be nonzero.
struct Accumulator<const L: usize> {
    entries: Vec<Wide<L>>,
    /// `None` while every entry is zero; else the least and greatest index that may be nonzero.
    range: Option<(usize, usize)>,
}

impl<const L: usize> Accumulator<L>
where
    Wide<L>: Scratch,
{
    fn new(volume: usize) -> Self {
        Self { entries: Wide::<L>::take_zeros(volume), range: None }
    }

    /// Its entries back to the thread's pool (they must be zero).
    fn recycle(self) {
        debug_assert!(self.range.is_none());
        Wide::<L>::give_back(self.entries);
    }

    fn widen(&mut self, lo: usize, hi: usize) {
        self.range = Some(match self.range {
            None => (lo, hi),
            Some((a, b)) => (a.min(lo), b.max(hi)),
        });
    }

    /// self ← self · f, f's terms (shift, c) ascending by shift; in place, from the top down: an
    /// entry is read before anything lands on it (every shift is ≥ 0, and lower entries land
    /// only above themselves).
    fn multiply(&mut self, f: &[(usize, i64)]) {
        let Some((lo, hi)) = self.range else { return };
        let (Some(&(least, _)), Some(&(greatest, _))) = (f.first(), f.last()) else {
            self.entries[lo..=hi].fill(Wide::ZERO);
            self.range = None;
            return;
        };
        let (stay, moved) = match f.first() {
            Some(&(0, c)) => (Some(c), &f[1..]),
            _ => (None, f),
        };
        for k in (lo..=hi).rev() {
            let v = self.entries[k];
            if v.is_zero() {
                continue;
            }
            self.entries[k] = match stay {
                Some(c) => {
                    let mut x = Wide::ZERO;
                    x.add_multiple(c, &v);
                    x
                }
                None => Wide::ZERO,
            };
            for &(shift, c) in moved {
                self.entries[k + shift].add_multiple(c, &v);
            }
        }
        self.range = Some((lo + least, hi + greatest));
    }

    /// self ← self + other, other left zero.
    fn absorb(&mut self, other: &mut Self) {
        let Some((lo, hi)) = other.range.take() else { return };
        for k in lo..=hi {
            let v = std::mem::replace(&mut other.entries[k], Wide::ZERO);
            if !v.is_zero() {
                self.entries[k].add_multiple(1, &v);
            }
        }
        self.widen(lo, hi);
    }
}

impl Layout<'_> {
    fn sum<const L: usize>(&self) -> Vec<(Exponents, BigInt)>
    where
        Wide<L>: Scratch,
    {
        let mut pool = Vec::new();
        let mut out = Accumulator::<L>::new(self.grid.volume());
        let parts: Vec<usize> = (0..self.terms.len()).collect();
        let done = vec![false; self.factors.len()];
        self.raise_into(&parts, &done, &mut out, &mut pool);
        let mut result = Vec::with_capacity(self.terms.iter().map(|t| t.len()).max().unwrap_or(0));
        if let Some((lo, hi)) = out.range.take() {
            for k in (lo..=hi).rev() {
                let v = std::mem::replace(&mut out.entries[k], Wide::ZERO);
                if !v.is_zero() {
                    result.push((self.grid.exponents(k), v.to_bigint()));
                }
            }
        }
        out.recycle();
        for p in pool {
            p.recycle();
        }
        result
    }

    /// out ← out + k · S for a part, its terms placed in the box (they fit: the bits were
    /// bounded before the limbs were chosen).
    fn place<const L: usize>(&self, part: usize, out: &mut Accumulator<L>)
    where
        Wide<L>: Scratch,
    {
        let (low, k) = (self.grid.low(), self.scales[part]);
        let (k_negative, k_limbs) = (k.sign() == Sign::Minus, magnitude_limbs::<L>(k).unwrap_or([0; L]));
        let (mut lo, mut hi) = (usize::MAX, 0);
        for (e, c) in self.terms[part].iter() {
            let index = self.grid.offset_from(low, e);
            let m = magnitude_limbs::<L>(c).unwrap_or([0; L]);
            let negative = (c.sign() == Sign::Minus) != k_negative;
            let value = if k.is_one() { m } else { crate::wide::truncated_product(&m, &k_limbs) };
            out.entries[index].add_multiple(1, &Wide::from_sign_magnitude(negative, value));
            lo = lo.min(index);
            hi = hi.max(index);
        }
        if lo <= hi {
            out.widen(lo, hi);
        }
    }

    /// out ← out + Σ_{p ∈ parts} k_p S_p Π_{j not done} f_j^(d_pj). Horner in one factor at a
    /// time: the factor whose exponents over the parts take the fewest distinct values (one
    /// value: a power all of them lack, multiplied once into their sum), the parts of its highest
    /// exponent summed first and multiplied down to the next exponent's, and so on.
    fn raise_into<const L: usize>(
        &self,
        parts: &[usize],
        done: &[bool],
        out: &mut Accumulator<L>,
        pool: &mut Vec<Accumulator<L>>,
    ) where
        Wide<L>: Scratch,
    {
        let distinct = |j: usize| {
            let mut v: Vec<u32> = parts.iter().map(|&g| self.levels[g][j]).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let next = (0..self.factors.len())
            .filter(|&j| !done[j] && parts.iter().any(|&g| self.levels[g][j] > 0))
            .map(|j| (distinct(j), j))
            .min_by_key(|(v, j)| (v.len(), std::cmp::Reverse(v.last().copied()), *j));
        let Some((levels, j)) = next else {
            for &g in parts {
                self.place(g, out);
            }
            return;
        };
        let mut done = done.to_vec();
        done[j] = true;
        // The sum is formed in `out` itself where out is still zero, else apart and added.
        let mut acc = if out.range.is_none() {
            std::mem::replace(out, Accumulator { entries: Vec::new(), range: None })
        } else {
            pool.pop().unwrap_or_else(|| Accumulator::new(self.grid.volume()))
        };
        for (i, &level) in levels.iter().enumerate().rev() {
            let members: Vec<usize> = parts.iter().copied().filter(|&g| self.levels[g][j] == level).collect();
            self.raise_into(&members, &done, &mut acc, pool);
            let below = if i == 0 { 0 } else { levels[i - 1] };
            for _ in below..level {
                acc.multiply(&self.factors[j]);
            }
        }
        if out.entries.is_empty() {
            *out = acc;
        } else {
            out.absorb(&mut acc);
            pool.push(acc);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ratfun::RationalFunction;

    fn int(s: &str) -> IntPolynomial {
        let r: RationalFunction = s.parse().unwrap();
        let (c, i) = IntPolynomial::from_polynomial(r.numer());
        assert!(c.is_integer());
        i.scale(c.numer())
    }

    fn part<'a>(poly: &'a IntPolynomial, scale: i64, missing: &[(usize, u32)]) -> RaisedPart<'a> {
        RaisedPart { poly, scale: BigInt::from(scale), missing: missing.to_vec() }
    }

    /// The same sum by whole cofactors, the usual way.
    fn by_cofactors(parts: &[RaisedPart<'_>], factors: &[&IntPolynomial]) -> IntPolynomial {
        let mut sum = IntPolynomial::zero();
        for p in parts {
            let mut raised = p.poly.scale(&p.scale);
            for &(j, m) in &p.missing {
                for _ in 0..m {
                    raised = raised.mul(factors[j]);
                }
            }
            sum = IntPolynomial::lincomb(&BigInt::from(1), &sum, &BigInt::from(1), &raised);
        }
        sum
    }

    #[test]
    fn horner_sums_equal_the_cofactor_products() {
        let f = [int("1 - a"), int("a^2*c^2 - 2*a*c^2 + 9*b^2 + c^2"), int("b"), int("a + 3*b - 7")];
        let factors: Vec<&IntPolynomial> = f.iter().collect();
        let s = [
            int("3*a^4*b - 17*a*b^2*c + 5*c^3 - 2"),
            int("-a^3 + 11*b^2*c^2 + 4*a*c"),
            int("123456789*a*b*c + 987654321*b^3"),
            int("c^5 - a^5"),
        ];
        let parts = vec![
            part(&s[0], 1, &[(0, 3), (1, 2)]),
            part(&s[1], -6, &[(0, 3), (1, 1), (2, 1)]),
            part(&s[2], 1, &[(1, 2), (3, 2)]),
            part(&s[3], 35, &[]),
            part(&s[0], 2, &[(0, 3), (1, 2)]),
        ];
        assert_eq!(raised_sum(&parts, &factors), Some(by_cofactors(&parts, &factors)));
        // A part over fewer variables, and a sum that cancels to zero.
        let t = [int("a - 1"), int("1")];
        let cancel = vec![part(&t[0], 1, &[]), part(&t[1], 1, &[(0, 1)])];
        assert_eq!(raised_sum(&cancel, &factors).map(|p| p.is_zero()), Some(true));
    }

    fn small_poly() -> impl proptest::strategy::Strategy<Value = IntPolynomial> {
        use proptest::prelude::*;
        proptest::collection::vec(((0u32..4, 0u32..3, 0u32..3), -40i64..40), 1..6).prop_map(|terms| {
            let text: Vec<String> = terms.iter().map(|((a, b, c), k)| format!("({k})*a^{a}*b^{b}*c^{c}")).collect();
            int(&text.join(" + "))
        })
    }

    proptest::proptest! {
        /// Any parts, scales and missing powers of any factors (a factor may be a monomial, a
        /// number or zero): the sum by cofactors.
        #[test]
        fn any_raised_sum_is_the_cofactor_sum(
            factors in proptest::collection::vec(small_poly(), 1..3),
            parts in proptest::collection::vec(
                (small_poly(), -1000i64..1000, proptest::collection::vec((0usize..2, 1u32..3), 0..3)),
                1..6,
            ),
        ) {
            let refs: Vec<&IntPolynomial> = factors.iter().collect();
            let parts: Vec<RaisedPart<'_>> = parts
                .iter()
                .map(|(s, k, d)| {
                    let mut d: Vec<(usize, u32)> = d.iter().map(|&(j, m)| (j % factors.len(), m)).collect();
                    d.sort_unstable();
                    d.dedup_by_key(|x| x.0);
                    part(s, *k, &d)
                })
                .collect();
            // Degrees at most 3 + 2·2·3 in a and 2 + 2·2·2 in b and c: a box of 1,936 fits.
            let sum = raised_sum(&parts, &refs);
            // Compared as canonical polynomials: the cofactor sum may be over fewer variables.
            let one = crate::ring::Rational::from_integer(1.into());
            proptest::prop_assert_eq!(sum.map(|s| s.to_polynomial(&one)), Some(by_cofactors(&parts, &refs).to_polynomial(&one)));
        }
    }

    #[test]
    fn large_coefficients_scales_and_high_powers_are_exact() {
        let f = [int("1 - a"), int("a^2*c^2 - 2*a*c^2 + 25*a^2 + c^2")];
        let factors: Vec<&IntPolynomial> = f.iter().collect();
        let big = format!("{}*a*c - {}*c^2 + 1", "9".repeat(60), "7".repeat(45));
        let s = [int(&big), int("a^3*c - 5")];
        let scale: BigInt = format!("-{}", "8".repeat(70)).parse().unwrap();
        let parts = vec![
            part(&s[0], 1, &[(0, 7), (1, 5)]),
            RaisedPart { poly: &s[1], scale, missing: vec![(1, 9)] },
            part(&s[0], -3, &[(1, 2)]),
        ];
        assert_eq!(raised_sum(&parts, &factors), Some(by_cofactors(&parts, &factors)));
    }

    #[test]
    fn factors_past_machine_integers_are_left_to_the_caller() {
        let f = [int(&format!("{}*a + 1", "3".repeat(30)))];
        let factors: Vec<&IntPolynomial> = f.iter().collect();
        let s = int("a + 2");
        assert_eq!(raised_sum(&[part(&s, 1, &[(0, 1)])], &factors), None);
    }

    #[test]
    fn nothing_to_sum_is_zero() {
        let zero = IntPolynomial::zero();
        assert!(raised_sum(&[part(&zero, 1, &[])], &[]).is_some_and(|p| p.is_zero()));
    }
}
