//! Exact division with the remainder in a flat array over the dividend's exponent box
//! ([`ExponentBox`]), where the dividend fills much of it: the kernel of cancelling a known
//! factor from a large numerator (every addition of fractions ends in such divisions).
//!
//! If d | a, then in each variable a's least and greatest exponents are the quotient's plus
//! d's, so every term of q·d lies in a's box and the quotient's exponents in the box between; a
//! quotient term outside it shows that d does not divide. Numbers follow lex order, so the
//! leading term is the highest nonzero entry left.
//!
//! Where d's coefficients are machine integers (the factor base's are), the remainder is kept
//! in fixed-width integers ([`Wide`]) sized for quotient coefficients up to 2^32 times the
//! dividend's largest: every entry is then a's coefficient less at most |d| − 1 products, so
//! the width bounds it, and a quotient coefficient past the bound sends the division to
//! `BigInt`s instead. No allocation per update, which is what `BigInt` costs.

use crate::exponent_box::{ExponentBox, MAX_BOX_VARS};
use crate::intpoly::times;
use crate::poly::Exponents;
use crate::wide::{bits, magnitude_limbs, signed_bigint, Scratch, Wide};
use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_traits::{ToPrimitive, Zero};

/// The quotient's terms in descending lex order, or None if d does not divide a.
pub(crate) type Quotient = Option<Vec<(Exponents, BigInt)>>;

/// Bits by which a quotient coefficient may exceed the dividend's largest before the division
/// leaves fixed width.
const QUOTIENT_MARGIN_BITS: u64 = 32;

/// a / d over `n` variables (terms in descending lex order, d with at least two terms) if a is
/// large (64 terms or more) and fills enough of its box; None: not this case.
pub(crate) fn dense_quotient(a: &[(Exponents, BigInt)], d: &[(Exponents, BigInt)], n: usize) -> Option<Quotient> {
    dense_quotient_with_margin(a, d, n, QUOTIENT_MARGIN_BITS)
}

fn dense_quotient_with_margin(
    a: &[(Exponents, BigInt)],
    d: &[(Exponents, BigInt)],
    n: usize,
    margin: u64,
) -> Option<Quotient> {
    if n > MAX_BOX_VARS || a.len() < 64 {
        return None;
    }
    let (la, ha) = ExponentBox::bounds(n, a.iter().map(|(e, _)| e));
    // Polynomials bounded in total degree fill about a sixth of their box (in 3 variables).
    let grid = ExponentBox::new(n, la, ha, 8 * a.len())?;
    let (ld, hd) = ExponentBox::bounds(n, d.iter().map(|(e, _)| e));
    if (0..n).any(|i| la[i] < ld[i] || ha[i] < hd[i] || ha[i] - hd[i] < la[i] - ld[i]) {
        return Some(None);
    }
    let layout = Layout {
        grid: &grid,
        n,
        a_low: la,
        q_low: std::array::from_fn(|i| if i < n { la[i] - ld[i] } else { 0 }),
        q_high: std::array::from_fn(|i| if i < n { ha[i] - hd[i] } else { 0 }),
        lead: d[0].0.clone(),
        divisor: d.iter().map(|(e, _)| grid.offset_from(&ld[..n], e)).collect(),
    };
    if let Some(small) = d.iter().map(|(_, c)| c.to_i64()).collect::<Option<Vec<i64>>>() {
        let a_bits = a.iter().map(|(_, c)| c.bits()).max().unwrap_or(0);
        let (q_bits, limbs) = limbs_with_margin(a_bits, &small, margin);
        let volume = grid.volume();
        let fixed = match limbs {
            0..=2 => Wide::<2>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            3 => Wide::<3>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            4 => Wide::<4>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            5 => Wide::<5>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            6 => Wide::<6>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            7 | 8 => Wide::<8>::with_zeros(volume, |r| layout.wide(a, &small, q_bits, r)),
            _ => None,
        };
        if let Some(q) = fixed {
            return Some(q);
        }
    }
    Some(layout.big(a, d))
}

/// The quotient's bound 2^q_bits and the limbs that hold every remainder entry, for a dividend
/// whose largest coefficient has `a_bits` bits and a divisor of machine-integer coefficients:
/// (q_bits, limbs).
pub(crate) fn fixed_width_limbs(a_bits: u64, small: &[i64]) -> (u64, u64) {
    limbs_with_margin(a_bits, small, QUOTIENT_MARGIN_BITS)
}

fn limbs_with_margin(a_bits: u64, small: &[i64], margin: u64) -> (u64, u64) {
    let d_bits = small.iter().map(|c| 64 - u64::from(c.unsigned_abs().leading_zeros())).max().unwrap_or(0);
    let count_bits = 64 - u64::from((small.len() as u64).leading_zeros());
    // |entry| < 2^a_bits + (|d| − 1)·2^q_bits·2^d_bits < 2^(q_bits + d_bits + count_bits + 1),
    // and L limbs hold magnitudes below 2^(64L − 1).
    let q_bits = a_bits + margin;
    (q_bits, (q_bits + d_bits + count_bits + 2).div_ceil(64))
}

/// Where each term lives: a's box, the quotient's exponent range in it, d's terms numbered
/// from d's corner (the quotient term's number from the quotient's corner plus a divisor
/// term's is the product term's number in a's box).
struct Layout<'g> {
    grid: &'g ExponentBox,
    n: usize,
    a_low: [u32; MAX_BOX_VARS],
    q_low: [u32; MAX_BOX_VARS],
    q_high: [u32; MAX_BOX_VARS],
    lead: Exponents,
    divisor: Vec<usize>,
}

impl Layout<'_> {
    /// The quotient term's exponents for the remainder entry `index`, if in the quotient's box.
    fn quotient_exponents(&self, index: usize) -> Option<Exponents> {
        let e = self.grid.exponents(index);
        let n = self.n;
        let fits =
            (0..n).all(|i| e[i] >= self.lead[i] && (self.q_low[i]..=self.q_high[i]).contains(&(e[i] - self.lead[i])));
        fits.then(|| (0..n).map(|i| e[i] - self.lead[i]).collect())
    }

    /// The division in `BigInt`s.
    fn big(&self, a: &[(Exponents, BigInt)], d: &[(Exponents, BigInt)]) -> Quotient {
        let lead_c = &d[0].1;
        let mut r: Vec<BigInt> = vec![BigInt::zero(); self.grid.volume()];
        for (e, c) in a {
            r[self.grid.offset_from(&self.a_low[..self.n], e)] = c.clone();
        }
        let mut q = Vec::with_capacity(a.len());
        for index in (0..self.grid.volume()).rev() {
            if r[index].is_zero() {
                continue;
            }
            let qe = self.quotient_exponents(index)?;
            let (qc, rem) = std::mem::take(&mut r[index]).div_rem(lead_c);
            if !rem.is_zero() {
                return None;
            }
            let base = self.grid.offset_from(&self.q_low[..self.n], &qe);
            for (offset, (_, c)) in self.divisor[1..].iter().zip(&d[1..]) {
                r[base + offset] -= times(&qc, c);
            }
            q.push((qe, qc));
        }
        Some(q)
    }

    /// The division in L-limb integers, d's coefficients `small`, on the zeroed remainder `r`
    /// (one entry per box entry); None (outer) if a quotient coefficient reaches 2^q_bits, past
    /// what the width was sized for. `r` is left zero only where d divides a.
    fn wide<const L: usize>(
        &self,
        a: &[(Exponents, BigInt)],
        small: &[i64],
        q_bits: u64,
        r: &mut [Wide<L>],
    ) -> Option<Quotient> {
        for (e, c) in a {
            let m = magnitude_limbs::<L>(c)?;
            r[self.grid.offset_from(&self.a_low[..self.n], e)] = Wide::from_sign_magnitude(c.sign() == Sign::Minus, m);
        }
        let (lead_m, lead_negative) = (small[0].unsigned_abs(), small[0] < 0);
        let mut q = Vec::with_capacity(a.len());
        for index in (0..self.grid.volume()).rev() {
            if r[index].is_zero() {
                continue;
            }
            let Some(qe) = self.quotient_exponents(index) else { return Some(None) };
            let (negative, m) = std::mem::replace(&mut r[index], Wide::ZERO).sign_magnitude();
            let Some(qm) = div_exact_small(m, lead_m) else { return Some(None) };
            if bits(&qm) >= q_bits {
                return None;
            }
            let q_negative = negative != lead_negative;
            let base = self.grid.offset_from(&self.q_low[..self.n], &qe);
            for (offset, c) in self.divisor[1..].iter().zip(&small[1..]) {
                // r −= qc·c: a subtraction when qc·c is positive.
                r[base + offset].mul_add(c.unsigned_abs(), &qm, q_negative == (*c < 0));
            }
            q.push((qe, signed_bigint(q_negative, qm)));
        }
        Some(Some(q))
    }
}

/// m / k for a magnitude of L limbs (k ≠ 0), if k divides it.
pub(crate) fn div_exact_small<const L: usize>(m: [u64; L], k: u64) -> Option<[u64; L]> {
    if k == 1 {
        return Some(m);
    }
    let mut q = [0u64; L];
    let mut rem: u128 = 0;
    for i in (0..L).rev() {
        let cur = (rem << 64) | u128::from(m[i]);
        q[i] = (cur / u128::from(k)) as u64;
        rem = cur % u128::from(k);
    }
    (rem == 0).then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    type Terms = Vec<(Exponents, BigInt)>;

    /// Terms in x, largest exponent first.
    fn univariate(coefficients: &[BigInt]) -> Terms {
        let top = coefficients.len() - 1;
        coefficients
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.is_zero())
            .map(|(k, c)| (Exponents::from_slice(&[(top - k) as u32]), c.clone()))
            .collect()
    }

    /// (x − 1)·q with q's coefficients k(64 − k): q's largest (2^10) is 16 times a's (64 at most).
    fn growing_quotient() -> (Terms, Terms, Terms) {
        let q: Vec<BigInt> = (1..64i64).map(|k| BigInt::from(k * (64 - k))).collect();
        let mut a = vec![BigInt::zero(); q.len() + 1];
        for (k, c) in q.iter().enumerate() {
            a[k] += c;
            a[k + 1] -= c;
        }
        (univariate(&a), univariate(&[BigInt::from(1), BigInt::from(-1)]), univariate(&q))
    }

    /// Five variables (the sleigh's symbols): a dense dividend d·q is divided in its box, back
    /// to q, and d·q + 1 is found not divisible.
    #[test]
    fn five_variables_divide_in_the_box() {
        let mut q: Terms = Vec::new();
        for i in 0..3u32 {
            for j in 0..3u32 {
                for k in 0..3u32 {
                    q.push((
                        Exponents::from_slice(&[i, j, k, (i + k) % 2, 1]),
                        BigInt::from(i64::from(i * 9 + j * 3 + k) - 11),
                    ));
                }
            }
        }
        q.sort_by(|x, y| y.0.cmp(&x.0));
        q.retain(|(_, c)| !c.is_zero());
        let d: Terms = vec![
            (Exponents::from_slice(&[1, 0, 0, 0, 1]), BigInt::from(3)),
            (Exponents::from_slice(&[0, 0, 1, 0, 0]), BigInt::from(-2)),
            (Exponents::from_slice(&[0, 0, 0, 0, 0]), BigInt::from(1)),
        ];
        let (tq, td): (Vec<_>, Vec<_>) =
            (q.iter().map(|(e, c)| (e, c)).collect(), d.iter().map(|(e, c)| (e, c)).collect());
        let a = crate::product::product_terms(5, &tq, &td);
        assert_eq!(dense_quotient(&a, &d, 5), Some(Some(q)), "d divides d·q");
        let mut plus_one = a.clone();
        match plus_one.last_mut() {
            Some((e, c)) if e.iter().all(|x| *x == 0) => *c += 1,
            _ => plus_one.push((Exponents::from_slice(&[0, 0, 0, 0, 0]), BigInt::from(1))),
        }
        assert_eq!(dense_quotient(&plus_one, &d, 5), Some(None), "d does not divide d·q + 1");
    }

    #[test]
    fn a_quotient_past_the_margin_is_divided_in_big_integers() {
        let (a, d, q) = growing_quotient();
        let a_bits = a.iter().map(|(_, c)| c.bits()).max().unwrap();
        let q_bits = q.iter().map(|(_, c)| c.bits()).max().unwrap();
        assert!(q_bits > a_bits, "the quotient outgrows the dividend");
        // With no margin the fixed-width division stops at the first large quotient
        // coefficient and the big-integer one finishes it; with the default it never leaves.
        let grid = ExponentBox::new(1, [0; MAX_BOX_VARS], [63, 0, 0, 0, 0, 0, 0, 0], 8 * a.len()).unwrap();
        let layout = Layout {
            grid: &grid,
            n: 1,
            a_low: [0; MAX_BOX_VARS],
            q_low: [0; MAX_BOX_VARS],
            q_high: [62, 0, 0, 0, 0, 0, 0, 0],
            lead: Exponents::from_slice(&[1]),
            divisor: vec![1, 0],
        };
        let mut r = vec![Wide::<2>::ZERO; grid.volume()];
        assert!(layout.wide(&a, &[1, -1], a_bits, &mut r).is_none());
        let mut r = vec![Wide::<2>::ZERO; grid.volume()];
        assert_eq!(layout.wide(&a, &[1, -1], a_bits + 32, &mut r), Some(Some(q.clone())));
        assert!(r.iter().all(Wide::is_zero), "an exact division leaves the remainder zero");
        assert_eq!(dense_quotient_with_margin(&a, &d, 1, 0), Some(Some(q.clone())));
        assert_eq!(dense_quotient(&a, &d, 1), Some(Some(q)));
    }

    #[test]
    fn small_exact_division_of_limbs() {
        assert_eq!(div_exact_small([6, 0], 3), Some([2, 0]));
        assert_eq!(div_exact_small([0, 3], 3), Some([0, 1]));
        // 2^64 + 2 = 2·(2^63 + 1).
        assert_eq!(div_exact_small([2, 1], 2), Some([(1 << 63) + 1, 0]));
        assert_eq!(div_exact_small([7, 0], 2), None);
        assert_eq!(bits(&[0u64, 1]), 65);
        assert_eq!(bits(&[0u64, 0]), 0);
    }
}
