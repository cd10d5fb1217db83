//! Polynomials with integer coefficients: the numerators of [`crate::FactoredFraction`], so that
//! sums and products never normalize a rational.

use crate::fixed_gcd::FixedGcd;
use crate::packed_monomial::{descending_by, largest_exponent, Packing};
use crate::poly::{embed_terms, merge_terms, Exponents, Polynomial};
use crate::ring::Rational;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use rustc_hash::FxHashMap;
use std::borrow::Cow;
use std::cmp::Reverse;
use std::collections::BTreeMap;
use std::sync::Arc;

/// c · k, without a multiplication when k = ±1.
pub(crate) fn times(c: &BigInt, k: &BigInt) -> BigInt {
    if k.is_one() {
        c.clone()
    } else if (-k).is_one() {
        -c
    } else {
        c * k
    }
}

/// From this many terms on, a dividend is divided in parts on the idle cores where the divisor
/// lacks a variable ([`IntPolynomial::div_exact`]): the sleigh's order 5 divides numerators of
/// two million terms, seconds each on one core.
const SPLIT_DIVIDEND_TERMS: usize = 1 << 16;

/// Σ c · x^e with c ∈ ℤ, terms in descending lex order over sorted `vars`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct IntPolynomial {
    pub vars: Arc<Vec<String>>,
    pub terms: Vec<(Exponents, BigInt)>,
}

impl IntPolynomial {
    pub fn zero() -> Self {
        Self { vars: Arc::new(vec![]), terms: vec![] }
    }
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// (content, integer polynomial) of a rational polynomial.
    pub fn from_polynomial(p: &Polynomial) -> (Rational, Self) {
        if p.is_zero() {
            return (Rational::zero(), Self::zero());
        }
        let (c, prim) = p.rational_primitive();
        let terms = prim.terms.iter().map(|(e, q)| (e.clone(), q.numer().clone())).collect();
        (c, Self { vars: prim.vars.clone(), terms })
    }
    /// content · self as a rational polynomial.
    pub fn to_polynomial(&self, content: &Rational) -> Polynomial {
        // n/d in lowest terms, so c·n/d is c/g · n over d/g with g = gcd(c, d), taken in machine
        // words (fixed_gcd.rs) rather than by num-rational's product.
        // An integer content needs no normalization.
        let fixed = (!content.is_integer()).then(|| FixedGcd::new(content.denom()));
        Polynomial::from_parts(
            self.vars.clone(),
            self.terms
                .iter()
                .map(|(e, c)| {
                    let v = match &fixed {
                        None => Rational::from_integer(times(c, content.numer())),
                        Some(fixed) => {
                            let g = fixed.gcd(c);
                            if g.is_one() {
                                Rational::new_raw(times(c, content.numer()), content.denom().clone())
                            } else {
                                Rational::new_raw(times(&(c / &g), content.numer()), content.denom() / &g)
                            }
                        }
                    };
                    (e.clone(), v)
                })
                .collect(),
        )
    }
    fn embed(&self, vars: &Arc<Vec<String>>) -> Self {
        if Arc::ptr_eq(&self.vars, vars) || *self.vars == **vars {
            return Self { vars: vars.clone(), terms: self.terms.clone() };
        }
        let terms = embed_terms(&self.vars, &self.terms, vars);
        Self { vars: vars.clone(), terms }
    }
    /// Both operands over one variable list, borrowing where they already agree.
    fn unify<'a>(a: &'a Self, b: &'a Self) -> (Cow<'a, Self>, Cow<'a, Self>) {
        if Arc::ptr_eq(&a.vars, &b.vars) || *a.vars == *b.vars {
            return (Cow::Borrowed(a), Cow::Borrowed(b));
        }
        let mut vars: Vec<String> = a.vars.iter().chain(b.vars.iter()).cloned().collect();
        vars.sort();
        vars.dedup();
        let vars = Arc::new(vars);
        let a2 = if *a.vars == *vars { Cow::Borrowed(a) } else { Cow::Owned(a.embed(&vars)) };
        let b2 = if *b.vars == *vars { Cow::Borrowed(b) } else { Cow::Owned(b.embed(&vars)) };
        (a2, b2)
    }
    /// ka · a + kb · b.
    pub fn lincomb(ka: &BigInt, a: &Self, kb: &BigInt, b: &Self) -> Self {
        if a.is_zero() {
            return b.scale(kb);
        }
        if b.is_zero() {
            return a.scale(ka);
        }
        let (a, b) = Self::unify(a, b);
        let out = merge_terms(
            &a.terms,
            &b.terms,
            |x| times(x, ka),
            |y| times(y, kb),
            |x, y| times(x, ka) + times(y, kb),
            |c| c.is_zero(),
        );
        Self { vars: a.vars.clone(), terms: out }
    }
    /// Σ kᵢ · pᵢ, merged pairwise in a balanced tree: every term is scaled once and then moved
    /// up about log₂(n) levels, where adding one part after another copies the growing sum n
    /// times.
    pub fn sum_scaled(parts: &[(BigInt, &Self)]) -> Self {
        let mut level: Vec<Self> = parts
            .chunks(2)
            .map(|pair| match pair {
                [(ka, a), (kb, b)] => Self::lincomb(ka, a, kb, b),
                [(k, a)] => a.scale(k),
                _ => unreachable!("chunks of two"),
            })
            .collect();
        // The upper levels own their operands: their terms are moved, not copied.
        while level.len() > 1 {
            let mut parts = level.into_iter();
            level = Vec::with_capacity(parts.len() / 2 + 1);
            while let Some(a) = parts.next() {
                level.push(match parts.next() {
                    Some(b) => Self::sum_owned(a, b),
                    None => a,
                });
            }
        }
        level.pop().unwrap_or_else(Self::zero)
    }
    /// a + b, both consumed: their terms moved into the sum, coefficients of one monomial added
    /// in place (where [`Self::lincomb`] copies every term).
    fn sum_owned(a: Self, b: Self) -> Self {
        if a.is_zero() {
            return b;
        }
        if b.is_zero() {
            return a;
        }
        let (a, b) = if Arc::ptr_eq(&a.vars, &b.vars) || *a.vars == *b.vars {
            (a, b)
        } else {
            let (x, y) = Self::unify(&a, &b);
            (x.into_owned(), y.into_owned())
        };
        let vars = a.vars.clone();
        let mut out = Vec::with_capacity(a.terms.len() + b.terms.len());
        let (mut left, mut right) = (a.terms.into_iter().peekable(), b.terms.into_iter().peekable());
        loop {
            let ord = match (left.peek(), right.peek()) {
                (Some(x), Some(y)) => x.0.cmp(&y.0),
                (Some(_), None) => {
                    out.extend(left);
                    break;
                }
                (None, Some(_)) => {
                    out.extend(right);
                    break;
                }
                (None, None) => break,
            };
            match ord {
                std::cmp::Ordering::Greater => out.extend(left.next()),
                std::cmp::Ordering::Less => out.extend(right.next()),
                std::cmp::Ordering::Equal => {
                    let ((e, mut c), (_, d)) = (left.next().expect("peeked"), right.next().expect("peeked"));
                    c += d;
                    if !c.is_zero() {
                        out.push((e, c));
                    }
                }
            }
        }
        Self { vars, terms: out }
    }
    pub fn scale(&self, k: &BigInt) -> Self {
        if k.is_one() {
            return self.clone();
        }
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), c * k)).collect() }
    }
    pub fn mul(&self, o: &Self) -> Self {
        if self.is_zero() || o.is_zero() {
            return Self::zero();
        }
        let (a, b) = Self::unify(self, o);
        // A monomial times a polynomial: each term shifted and scaled, the order kept (the
        // general product would pack, sum and sort a million terms to multiply by a number).
        for (one, other) in [(&b, &a), (&a, &b)] {
            if let [(e, c)] = one.terms.as_slice() {
                let shifted = other.terms.iter().map(|(f, d)| {
                    let exponents: Exponents = if e.iter().all(|x| *x == 0) {
                        f.clone()
                    } else {
                        e.iter().zip(f).map(|(x, y)| x + y).collect()
                    };
                    (exponents, c * d)
                });
                return Self { vars: a.vars.clone(), terms: shifted.collect() };
            }
        }
        let ta: Vec<(&Exponents, &BigInt)> = a.terms.iter().map(|(e, c)| (e, c)).collect();
        let tb: Vec<(&Exponents, &BigInt)> = b.terms.iter().map(|(e, c)| (e, c)).collect();
        Self { vars: a.vars.clone(), terms: crate::product::product_terms(a.vars.len(), &ta, &tb) }
    }
    /// gcd of the coefficients (positive), 0 for zero.
    pub fn content(&self) -> BigInt {
        let mut g = BigInt::zero();
        for (_, c) in &self.terms {
            g = big_gcd(&g, c);
            if g.is_one() {
                break;
            }
        }
        g
    }
    pub fn div_scalar(&self, k: &BigInt) -> Self {
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), c / k)).collect() }
    }
    /// self / d over ℤ for a primitive d (then ℚ- and ℤ-divisibility agree), or None.
    /// [`Self::div_exact`] with monomials packed into one `u64` ([`Packing`], as
    /// [`crate::product`] packs them), so the remainder's ordered map compares and stores
    /// machine words. None: not this case.
    #[allow(clippy::type_complexity)]
    fn div_exact_packed(a: &Self, b: &Self, n: usize) -> Option<Option<Vec<(Exponents, BigInt)>>> {
        let largest = |p: &Self| largest_exponent(p.terms.iter().map(|(e, _)| e));
        let packing = Packing::for_sum(n, largest(a), largest(b))?;
        fn packed(packing: Packing, p: &IntPolynomial) -> Vec<(u64, &BigInt)> {
            let mut t: Vec<(u64, &BigInt)> = p.terms.iter().map(|(e, c)| (packing.pack(e), c)).collect();
            if !descending_by(&t, |x| x.0) {
                t.sort_unstable_by_key(|x| Reverse(x.0));
            }
            t
        }
        let (a, b) = (packed(packing, a), packed(packing, b));
        let q = match Self::split_field(packing, n, &a, &b) {
            Some(field) => Self::quotient_by_parts(packing, n, field, &a, &b),
            None => crate::heap_division::heap_quotient(packing, n, &a, &b),
        };
        Some(q.map(|q| q.into_iter().map(|(k, c)| (packing.unpack(k), c)).collect()))
    }

    /// A field (variable) that the divisor b lacks and in which a large dividend a has several
    /// exponents, where a core is idle to share the parts: then b divides a exactly iff it
    /// divides each of a's parts of one exponent there, and the parts are independent.
    fn split_field(packing: Packing, n: usize, a: &[(u64, &BigInt)], b: &[(u64, &BigInt)]) -> Option<usize> {
        if a.len() < SPLIT_DIVIDEND_TERMS || crate::parallel::idle_cores() == 0 {
            return None;
        }
        // One flag per exponent where they are small (no sort of the dividend's fields).
        let distinct = |i: usize| {
            let largest = a.iter().map(|(k, _)| packing.field(*k, i)).max().unwrap_or(0);
            if largest >= 1 << 16 {
                let mut seen: Vec<u64> = a.iter().map(|(k, _)| packing.field(*k, i)).collect();
                seen.sort_unstable();
                seen.dedup();
                return seen.len();
            }
            let mut seen = vec![false; largest as usize + 1];
            a.iter().filter(|(k, _)| !std::mem::replace(&mut seen[packing.field(*k, i) as usize], true)).count()
        };
        (0..n)
            .filter(|&i| b.iter().all(|(k, _)| packing.field(*k, i) == 0))
            .map(|i| (distinct(i), i))
            .filter(|&(parts, _)| parts > 1)
            .max()
            .map(|(_, i)| i)
    }

    /// [`crate::heap_division::heap_quotient`] of each part of a with one exponent in `field`
    /// (which b lacks), on the idle cores; the quotient's terms descending.
    fn quotient_by_parts(
        packing: Packing,
        n: usize,
        field: usize,
        a: &[(u64, &BigInt)],
        b: &[(u64, &BigInt)],
    ) -> Option<Vec<(u64, BigInt)>> {
        let mut parts: BTreeMap<u64, Vec<(u64, &BigInt)>> = BTreeMap::new();
        for &(k, c) in a {
            // Each part keeps a's descending order.
            parts.entry(packing.field(k, field)).or_default().push((k, c));
        }
        let parts: Vec<Vec<(u64, &BigInt)>> = parts.into_values().collect();
        let quotients =
            crate::parallel::map_on_all_cores(&parts, |part| crate::heap_division::heap_quotient(packing, n, part, b));
        let mut q: Vec<(u64, BigInt)> = quotients.into_iter().collect::<Option<Vec<_>>>()?.concat();
        q.sort_unstable_by_key(|t| Reverse(t.0));
        Some(q)
    }
    pub fn div_exact(&self, d: &Self) -> Option<Self> {
        if d.is_zero() {
            return None;
        }
        if self.is_zero() {
            return Some(Self::zero());
        }
        let (a, b) = Self::unify(self, d);
        let n = a.vars.len();
        if let [(be, bc)] = b.terms.as_slice() {
            // A monomial divides termwise (the order is kept).
            let mut q = Vec::with_capacity(a.terms.len());
            for (e, c) in &a.terms {
                let (qc, rem) = c.div_rem(bc);
                if !rem.is_zero() || (0..n).any(|i| e[i] < be[i]) {
                    return None;
                }
                q.push(((0..n).map(|i| e[i] - be[i]).collect(), qc));
            }
            return Some(Self { vars: a.vars.clone(), terms: q });
        }
        if let Some(q) = crate::dense_division::dense_quotient(&a.terms, &b.terms, n) {
            return q.map(|terms| Self { vars: a.vars.clone(), terms });
        }
        if let Some(q) = Self::div_exact_packed(&a, &b, n) {
            return q.map(|terms| Self { vars: a.vars.clone(), terms });
        }
        let (lb_e, lb_c) = (&b.terms[0].0, &b.terms[0].1);
        let mut r: BTreeMap<Reverse<Exponents>, BigInt> =
            a.terms.iter().map(|(e, c)| (Reverse(e.clone()), c.clone())).collect();
        let mut q = Vec::new();
        while let Some((Reverse(le), lc)) = r.pop_first() {
            if (0..n).any(|k| le[k] < lb_e[k]) {
                return None;
            }
            let (qc, rem) = lc.div_rem(lb_c);
            if !rem.is_zero() {
                return None;
            }
            let qe: Exponents = (0..n).map(|k| le[k] - lb_e[k]).collect();
            for (eb, cb) in b.terms.iter().skip(1) {
                let e: Exponents = (0..n).map(|k| qe[k] + eb[k]).collect();
                let slot = r.entry(Reverse(e.clone())).or_insert_with(BigInt::zero);
                *slot -= &qc * cb;
                if slot.is_zero() {
                    r.remove(&Reverse(e));
                }
            }
            q.push((qe, qc));
        }
        Some(Self { vars: a.vars.clone(), terms: q })
    }
    /// Whether self vanishes with `var` = p/q: Σ c p^e q^(d−e) per group of other exponents.
    pub fn vanishes_at(&self, var: &str, r: &Rational) -> bool {
        let Some(i) = self.vars.iter().position(|v| v == var) else { return self.is_zero() };
        if r.is_zero() {
            // At var = 0 only the terms free of var are left, and distinct terms do not cancel
            // (the sleigh's factor vx0 is tried at every tidy: a tenth of its symbolic run).
            return self.terms.iter().all(|(e, _)| e[i] > 0);
        }
        let deg = self.terms.iter().map(|(e, _)| e[i]).max().unwrap_or(0) as usize;
        let (p, q) = (r.numer().clone(), r.denom().clone());
        let mut pp = vec![BigInt::one()];
        let mut qp = vec![BigInt::one()];
        for k in 1..=deg {
            pp.push(&pp[k - 1] * &p);
            qp.push(&qp[k - 1] * &q);
        }
        let mut sums: FxHashMap<Exponents, BigInt> = FxHashMap::default();
        for (e, c) in &self.terms {
            let mut key = e.clone();
            key[i] = 0;
            let k = e[i] as usize;
            *sums.entry(key).or_insert_with(BigInt::zero) += c * &pp[k] * &qp[deg - k];
        }
        sums.values().all(|v| v.is_zero())
    }

    /// The polynomial itself if all its coefficients are integers.
    pub fn from_integer_polynomial(p: &Polynomial) -> Option<Self> {
        let terms = p
            .terms
            .iter()
            .map(|(e, c)| c.is_integer().then(|| (e.clone(), c.numer().clone())))
            .collect::<Option<_>>()?;
        Some(Self { vars: p.vars.clone(), terms })
    }
    pub fn is_constant(&self) -> bool {
        self.terms.iter().all(|(e, _)| e.iter().all(|x| *x == 0))
    }
    /// The constant `c` over the same variables.
    pub fn constant_like(&self, c: BigInt) -> Self {
        Self { vars: self.vars.clone(), terms: vec![(smallvec::smallvec![0; self.vars.len()], c)] }
    }
    pub fn max_norm(&self) -> BigInt {
        self.terms.iter().map(|(_, c)| c.abs()).max().unwrap_or_else(BigInt::zero)
    }
    /// Coefficient of the lex-leading term (the polynomial must be nonzero).
    pub fn leading(&self) -> &BigInt {
        &self.terms[0].1
    }
    fn from_map(vars: Arc<Vec<String>>, map: BTreeMap<Reverse<Exponents>, BigInt>) -> Self {
        Self { vars, terms: map.into_iter().filter(|(_, c)| !c.is_zero()).map(|(Reverse(e), c)| (e, c)).collect() }
    }
    /// Variable `i` set to ξ.
    pub fn eval_var(&self, i: usize, xi: &BigInt) -> Self {
        let deg = self.terms.iter().map(|(e, _)| e[i]).max().unwrap_or(0) as usize;
        let mut powers = vec![BigInt::one()];
        for k in 1..=deg {
            let next = &powers[k - 1] * xi;
            powers.push(next);
        }
        let mut map: BTreeMap<Reverse<Exponents>, BigInt> = BTreeMap::new();
        for (e, c) in &self.terms {
            let mut ne = e.clone();
            ne[i] = 0;
            *map.entry(Reverse(ne)).or_insert_with(BigInt::zero) += c * &powers[e[i] as usize];
        }
        Self::from_map(self.vars.clone(), map)
    }
    /// Rebuilds variable `i` from the ξ-adic digits (symmetric residues) of every coefficient,
    /// with a positive leading coefficient.
    pub fn interpolate(&self, i: usize, xi: &BigInt) -> Self {
        let mut map: BTreeMap<Reverse<Exponents>, BigInt> = BTreeMap::new();
        for (e, c) in &self.terms {
            let mut n = c.clone();
            let mut k = 0u32;
            while !n.is_zero() {
                let r = n.mod_floor(xi);
                let d = if &r * 2 > *xi { r - xi } else { r };
                n = (&n - &d) / xi;
                if !d.is_zero() {
                    let mut ne = e.clone();
                    ne[i] = k;
                    map.insert(Reverse(ne), d);
                }
                k += 1;
            }
        }
        let out = Self::from_map(self.vars.clone(), map);
        if out.terms.first().is_some_and(|(_, c)| c.is_negative()) {
            out.scale(&-BigInt::one())
        } else {
            out
        }
    }
}

/// a / g for a g that divides a, without a division when g = ±1.
pub(crate) fn divided_exactly(a: &BigInt, g: &BigInt) -> BigInt {
    if g.is_one() {
        a.clone()
    } else if (-g).is_one() {
        -a
    } else {
        a / g
    }
}

/// gcd of all `values` (non-negative; 0 when none is nonzero). It starts from the value of
/// fewest bits, so every other value enters by one remainder by a small divisor, and in machine
/// words once the gcd fits one: a polynomial's content is decided by its smallest coefficients,
/// where a running gcd from the first (num-bigint's binary algorithm) paid for the largest.
pub(crate) fn gcd_of_all<'a>(values: impl Iterator<Item = &'a BigInt> + Clone) -> BigInt {
    let Some(smallest) = values.clone().filter(|v| !v.is_zero()).min_by_key(|v| v.bits()) else {
        return BigInt::zero();
    };
    let mut g = smallest.abs();
    let mut values = values;
    let mut word = g.to_u64();
    while word.is_none() {
        let Some(v) = values.next() else {
            return g;
        };
        let r = v % &g;
        if !r.is_zero() {
            g = big_gcd(&g, &r);
            word = g.to_u64();
        }
    }
    let Some(mut w) = word else {
        return g;
    };
    for v in values {
        if w == 1 {
            break;
        }
        w = w.gcd(&remainder_by_word(v, w));
    }
    BigInt::from(w)
}

/// |v| mod w (w > 0), over v's digits from the most significant.
fn remainder_by_word(v: &BigInt, w: u64) -> u64 {
    v.magnitude().iter_u64_digits().rev().fold(0u64, |r, d| ((((r as u128) << 64) | d as u128) % w as u128) as u64)
}

/// lcm of all `values` (positive; 1 for none): the denominators of a polynomial's coefficients,
/// mostly 1 or equal to the lcm so far.
pub(crate) fn lcm_of_all<'a>(values: impl Iterator<Item = &'a BigInt>) -> BigInt {
    let mut l = BigInt::one();
    for d in values {
        if d.is_one() || *d == l {
            continue;
        }
        if let (Some(a), Some(b)) = (l.to_u64(), d.magnitude().to_u64()) {
            // One word each: the lcm fits two.
            let g = a.gcd(&b);
            if g != b {
                l = BigInt::from(u128::from(a / g) * u128::from(b));
            }
            continue;
        }
        let g = big_gcd(&l, d);
        if g != d.abs() {
            l = (&l / g * d).abs();
        }
    }
    l
}

/// gcd of two integers by Lehmer's algorithm (Knuth, TAOCP 4.5.2, Algorithm L): the quotient
/// sequence is simulated on the leading 62 bits in machine words, and the big operands are
/// updated once per simulated run by a 2×2 cofactor matrix, instead of once per quotient (as
/// Euclid does) or per bit (as num-bigint's binary gcd does). For the thousand-bit values the
/// heuristic GCD evaluates at, this is what its time goes to.
pub fn big_gcd(a: &BigInt, b: &BigInt) -> BigInt {
    use num_traits::{Signed, ToPrimitive};
    let (mut x, mut y) = (a.abs(), b.abs());
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    while !y.is_zero() {
        if let (Some(p), Some(q)) = (x.to_u128(), y.to_u128()) {
            let (mut p, mut q) = (p, q);
            while q != 0 {
                (p, q) = (q, p % q);
            }
            return BigInt::from(p);
        }
        let shift = x.bits().saturating_sub(62);
        let mut xh = (&x >> shift).to_i128().expect("62 bits");
        let mut yh = (&y >> shift).to_i128().expect("62 bits");
        let (mut ca, mut cb, mut cc, mut cd) = (1i128, 0i128, 0i128, 1i128);
        loop {
            if yh + cc == 0 || yh + cd == 0 {
                break;
            }
            let q = (xh + ca) / (yh + cc);
            if q != (xh + cb) / (yh + cd) {
                break;
            }
            (ca, cc) = (cc, ca - q * cc);
            (cb, cd) = (cd, cb - q * cd);
            (xh, yh) = (yh, xh - q * yh);
        }
        if cb == 0 {
            let r = &x % &y;
            x = y;
            y = r;
        } else {
            let nx = &x * BigInt::from(ca) + &y * BigInt::from(cb);
            let ny = &x * BigInt::from(cc) + &y * BigInt::from(cd);
            x = nx;
            y = ny;
        }
    }
    x
}

#[cfg(test)]
mod gcd_tests {
    use super::big_gcd;
    use num_bigint::BigInt;
    use num_integer::Integer;

    #[test]
    fn lehmer_agrees_with_the_binary_gcd() {
        let mut state: u64 = 12345;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            state
        };
        for round in 0..300 {
            let words = 1 + round % 40;
            let mut big = |n: usize| (0..n).fold(BigInt::from(0), |acc, _| (acc << 64) + BigInt::from(next()));
            let g = big(1 + round % 5);
            let a = big(words) * &g;
            let b = if round % 7 == 0 { -big(words / 2 + 1) * &g } else { big(words + round % 3) * &g };
            assert_eq!(big_gcd(&a, &b), a.gcd(&b), "round {round}");
        }
        assert_eq!(big_gcd(&BigInt::from(0), &BigInt::from(-6)), BigInt::from(6));
        assert_eq!(big_gcd(&BigInt::from(0), &BigInt::from(0)), BigInt::from(0));
    }

    /// The gcd and lcm of many values agree with folds of num-integer's, with common factors of
    /// one word and of several (so both the big-integer phase and the machine-word one run).
    #[test]
    fn gcd_and_lcm_of_all_agree_with_folds() {
        use super::{gcd_of_all, lcm_of_all};
        use num_traits::{Signed, Zero};
        let mut state: u64 = 777;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            state >> 1
        };
        for round in 0..200 {
            let common_words = round % 3;
            let mut g = BigInt::from(1 + next() % 12);
            for _ in 0..common_words {
                g = (g << 64) + BigInt::from(next());
            }
            let values: Vec<BigInt> = (0..1 + round % 9)
                .map(|k| {
                    let words = 1 + (k + round) % 4;
                    let v = (0..words).fold(BigInt::from(0), |acc, _| (acc << 60) + BigInt::from(next() % (1 << 60)));
                    let v = if k % 3 == 1 { -v * &g } else { v * &g };
                    if round % 11 == 0 && k == 0 {
                        BigInt::from(0)
                    } else {
                        v
                    }
                })
                .collect();
            let want = values.iter().fold(BigInt::from(0), |acc, v| acc.gcd(v));
            assert_eq!(gcd_of_all(values.iter()), want, "gcd, round {round}");
            let denominators: Vec<BigInt> =
                values.iter().filter(|v| !v.is_zero()).map(|v| (v % BigInt::from(1000)).abs() + 1).collect();
            let want = denominators.iter().fold(BigInt::from(1), |acc, d| acc.lcm(d));
            assert_eq!(lcm_of_all(denominators.iter()), want, "lcm, round {round}");
        }
        // Pairwise gcds larger than the whole one: every value counts, in any order.
        for g in [BigInt::from(1), BigInt::from(7) << 130] {
            for order in [[6, 10, 15], [10, 15, 6], [15, 6, 10], [-10, 6, -15]] {
                let values: Vec<BigInt> = order.iter().map(|v| BigInt::from(*v) * &g).collect();
                assert_eq!(gcd_of_all(values.iter()), g, "{order:?}");
                assert_eq!(
                    lcm_of_all(values.iter().map(|v| v.abs()).collect::<Vec<_>>().iter()),
                    BigInt::from(30) * &g
                );
            }
        }
        assert_eq!(gcd_of_all(std::iter::empty()), BigInt::from(0));
        assert_eq!(lcm_of_all(std::iter::empty()), BigInt::from(1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Packed terms by reference, as the divisions take them.
    fn by_ref(p: &[(u64, BigInt)]) -> Vec<(u64, &BigInt)> {
        p.iter().map(|(k, c)| (*k, c)).collect()
    }

    /// A polynomial in a, b, c from (exponents, coefficient) pairs, like terms summed.
    fn poly3(items: &[([u32; 3], i64)]) -> IntPolynomial {
        let mut acc: BTreeMap<Exponents, BigInt> = BTreeMap::new();
        for (e, c) in items {
            *acc.entry(Exponents::from_slice(e)).or_default() += BigInt::from(*c);
        }
        let vars = Arc::new(["a", "b", "c"].map(String::from).to_vec());
        IntPolynomial { vars, terms: acc.into_iter().rev().filter(|(_, c)| !c.is_zero()).collect() }
    }

    proptest! {
        /// Vanishing at a variable's zero (read off the exponents) and at other rationals (summed)
        /// agree with evaluating the polynomial there.
        #[test]
        fn vanishing_is_evaluation_to_zero(
            items in prop::collection::vec(((0u32..3, 0u32..3, 0u32..3), -3i64..=3), 0..6),
            num in -2i64..=2,
        ) {
            let p = poly3(&items.iter().map(|((a, b, c), k)| ([*a, *b, *c], *k)).collect::<Vec<_>>());
            let r = Rational::new(num.into(), 2.into());
            // Zero at b = r for every a, c: the polynomial in a, c with b = r has no terms.
            let mut left: BTreeMap<(u32, u32), Rational> = BTreeMap::new();
            for (e, c) in &p.terms {
                *left.entry((e[0], e[2])).or_default() += Rational::from_integer(c.clone()) * r.pow(e[1] as i32);
            }
            prop_assert_eq!(p.vanishes_at("b", &r), left.values().all(|v| v.is_zero()));
        }

        /// The dense division takes large dividends and agrees with the ordered-map division
        /// (an independent implementation) on multiples and on multiples plus a perturbation,
        /// which may or may not leave them divisible.
        #[test]
        fn dense_division_is_the_ordered_map_division(
            q in prop::collection::vec(-3i64..=3, 125),
            d in prop::collection::vec(((0u32..3, 0u32..3, 0u32..3), 1i64..=5, any::<bool>()), 2..4),
            nudge in ((0u32..7, 0u32..7, 0u32..7), -2i64..=2),
            wide in any::<bool>(),
        ) {
            let q = poly3(&q.iter().enumerate().map(|(k, c)| ([k as u32 / 25, (k as u32 / 5) % 5, k as u32 % 5], *c)).collect::<Vec<_>>());
            // Quotient coefficients of about 2^100: the fixed-width remainder takes three limbs.
            let scale = if wide { (BigInt::one() << 100) + 7 } else { BigInt::one() };
            let q = IntPolynomial { vars: q.vars.clone(), terms: q.terms.iter().map(|(e, c)| (e.clone(), c * &scale)).collect() };
            let d = poly3(&d.iter().map(|((x, y, z), c, neg)| ([*x, *y, *z], if *neg { -c } else { *c })).collect::<Vec<_>>());
            prop_assume!(q.terms.len() >= 64 && d.terms.len() >= 2);
            let a = q.mul(&d);
            let ((x, y, z), c) = nudge;
            let nudged = IntPolynomial::lincomb(&BigInt::one(), &a, &BigInt::one(), &poly3(&[([x, y, z], c)]));
            for (dividend, exact) in [(&a, true), (&nudged, false)] {
                let dense = crate::dense_division::dense_quotient(&dividend.terms, &d.terms, 3);
                prop_assert!(dense.is_some() || dividend.terms.len() < 64);
                let Some(dense) = dense else { continue };
                let ordered = IntPolynomial::div_exact_packed(dividend, &d, 3).expect("packs");
                prop_assert_eq!(&dense, &ordered);
                if exact {
                    prop_assert_eq!(dense, Some(q.terms.clone()));
                }
            }
        }

        /// Division in parts of one exponent of a variable the divisor lacks (as large
        /// dividends are divided on two cores) agrees with the whole division, exact or not.
        #[test]
        fn division_by_parts_is_the_whole_division(
            q in prop::collection::vec(((0u32..4, 0u32..4, 0u32..4), -9i64..=9), 1..40),
            d in prop::collection::vec(((0u32..3, 0u32..3), 1i64..=5, any::<bool>()), 2..4),
            nudge in ((0u32..7, 0u32..7, 0u32..7), -2i64..=2),
        ) {
            let q = poly3(&q.iter().map(|((x, y, z), c)| ([*x, *y, *z], *c)).collect::<Vec<_>>());
            // The divisor in a and c only: b is the variable to split by.
            let d = poly3(&d.iter().map(|((x, z), c, neg)| ([*x, 0, *z], if *neg { -c } else { *c })).collect::<Vec<_>>());
            prop_assume!(d.terms.len() >= 2 && !q.is_zero());
            let a = q.mul(&d);
            let ((x, y, z), c) = nudge;
            let nudged = IntPolynomial::lincomb(&BigInt::one(), &a, &BigInt::one(), &poly3(&[([x, y, z], c)]));
            for dividend in [&a, &nudged] {
                let largest = |p: &IntPolynomial| largest_exponent(p.terms.iter().map(|(e, _)| e));
                let packing = Packing::for_sum(3, largest(dividend), largest(&d)).expect("packs");
                let pack = |p: &IntPolynomial| -> Vec<(u64, BigInt)> { p.terms.iter().map(|(e, c)| (packing.pack(e), c.clone())).collect() };
                let (pa, pb) = (pack(dividend), pack(&d));
                let (ra, rb) = (by_ref(&pa), by_ref(&pb));
                let whole = crate::heap_division::heap_quotient(packing, 3, &ra, &rb);
                prop_assert_eq!(IntPolynomial::quotient_by_parts(packing, 3, 1, &ra, &rb), whole.clone());
                if std::ptr::eq(dividend, &a) {
                    prop_assert_eq!(whole, Some(pack(&q)));
                }
            }
        }

        /// A monomial times a polynomial (termwise, the order kept) is the general product.
        #[test]
        fn monomial_products_are_general_products(
            p in prop::collection::vec(((0u32..4, 0u32..4, 0u32..4), -9i64..=9), 1..30),
            m in ((0u32..3, 0u32..3, 0u32..3), -5i64..=5),
        ) {
            let p = poly3(&p.iter().map(|((x, y, z), c)| ([*x, *y, *z], *c)).collect::<Vec<_>>());
            let ((x, y, z), c) = m;
            let m = poly3(&[([x, y, z], c)]);
            prop_assume!(!p.is_zero() && !m.is_zero());
            let general = |a: &IntPolynomial, b: &IntPolynomial| {
                let ta: Vec<(&Exponents, &BigInt)> = a.terms.iter().map(|(e, c)| (e, c)).collect();
                let tb: Vec<(&Exponents, &BigInt)> = b.terms.iter().map(|(e, c)| (e, c)).collect();
                crate::product::product_terms(3, &ta, &tb)
            };
            prop_assert_eq!(&p.mul(&m).terms, &general(&p, &m));
            prop_assert_eq!(&m.mul(&p).terms, &general(&m, &p));
        }

        /// The one-word-denominator path gives the coefficients in lowest terms, as the rational
        /// product does (equality and hashing rely on it).
        #[test]
        fn to_polynomial_is_the_rational_product(
            coeffs in prop::collection::vec(-1_000_000i64..=1_000_000, 1..6),
            big in any::<bool>(),
            n in -50i64..=50,
            d in 1i64..=720,
        ) {
            prop_assume!(n != 0 && coeffs.iter().all(|c| *c != 0));
            let scale = if big { BigInt::from(10).pow(30) } else { BigInt::one() };
            let vars = Arc::new(vec!["x".to_string()]);
            let terms: Vec<(Exponents, BigInt)> = coeffs
                .iter()
                .enumerate()
                .map(|(k, c)| (Exponents::from_slice(&[(coeffs.len() - k) as u32]), BigInt::from(*c) * &scale))
                .collect();
            let p = IntPolynomial { vars: vars.clone(), terms: terms.clone() };
            let content = Rational::new(BigInt::from(n), BigInt::from(d));
            let got = p.to_polynomial(&content);
            for ((_, want), (_, c)) in terms.iter().zip(&got.terms) {
                let want = Rational::from_integer(want.clone()) * &content;
                prop_assert_eq!(c.numer(), want.numer());
                prop_assert_eq!(c.denom(), want.denom());
            }
        }
    }
}
