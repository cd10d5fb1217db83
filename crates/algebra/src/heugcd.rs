//! Heuristic GCD (Char, Geddes, Gonnet 1989) of integer polynomials.
//!
//! Evaluate the first variable at a large integer ξ, take the GCD of the images recursively
//! (integers at the bottom), and read the GCD back from its ξ-adic digits (symmetric residues).
//! A candidate is accepted only if it divides both inputs exactly over ℤ, so a result is always
//! right; after a few unlucky ξ the caller falls back to the PRS algorithm.
//!
//! The images have huge integer coefficients, so this works on its own integer polynomial type
//! ([`IntPoly`]): `BigRational` arithmetic would re-normalize every product against denominator 1.

use crate::poly::{Exponents, Polynomial};
use crate::ring::Rational;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};
use std::cmp::Reverse;
use std::collections::BTreeMap;
use std::sync::Arc;

const TRIES: usize = 6;

/// A polynomial with integer coefficients, terms in descending lex order, over `vars`.
#[derive(Clone, Debug, PartialEq)]
struct IntPoly {
    vars: Arc<Vec<String>>,
    terms: Vec<(Exponents, BigInt)>,
}

impl IntPoly {
    fn from_poly(p: &Polynomial) -> Option<Self> {
        let terms = p
            .terms
            .iter()
            .map(|(e, c)| c.is_integer().then(|| (e.clone(), c.numer().clone())))
            .collect::<Option<_>>()?;
        Some(Self { vars: p.vars.clone(), terms })
    }
    fn to_poly(&self) -> Polynomial {
        Polynomial::from_parts(
            self.vars.clone(),
            self.terms.iter().map(|(e, c)| (e.clone(), Rational::from_integer(c.clone()))).collect(),
        )
    }
    fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    fn is_constant(&self) -> bool {
        self.terms.iter().all(|(e, _)| e.iter().all(|x| *x == 0))
    }
    fn content(&self) -> BigInt {
        let mut g = BigInt::zero();
        for (_, c) in &self.terms {
            g = g.gcd(c);
            if g.is_one() {
                break;
            }
        }
        g
    }
    fn div_scalar(&self, k: &BigInt) -> Self {
        if k.is_one() {
            return self.clone();
        }
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), c / k)).collect() }
    }
    fn mul_scalar(&self, k: &BigInt) -> Self {
        Self { vars: self.vars.clone(), terms: self.terms.iter().map(|(e, c)| (e.clone(), c * k)).collect() }
    }
    fn max_norm(&self) -> BigInt {
        self.terms.iter().map(|(_, c)| c.abs()).max().unwrap_or_else(BigInt::zero)
    }
    fn leading(&self) -> &BigInt {
        &self.terms[0].1
    }
    fn normalized_sign(self) -> Self {
        if self.terms.first().is_some_and(|(_, c)| c.is_negative()) {
            Self { vars: self.vars, terms: self.terms.into_iter().map(|(e, c)| (e, -c)).collect() }
        } else {
            self
        }
    }
    fn from_map(vars: Arc<Vec<String>>, map: BTreeMap<Reverse<Exponents>, BigInt>) -> Self {
        Self { vars, terms: map.into_iter().filter(|(_, c)| !c.is_zero()).map(|(Reverse(e), c)| (e, c)).collect() }
    }
    /// Sets variable `i` to ξ.
    fn eval_var(&self, i: usize, xi: &BigInt) -> Self {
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
    /// Rebuilds variable `i` from the ξ-adic digits of every coefficient.
    fn interpolate(&self, i: usize, xi: &BigInt) -> Self {
        let mut map: BTreeMap<Reverse<Exponents>, BigInt> = BTreeMap::new();
        for (e, c) in &self.terms {
            let mut n = c.clone();
            let mut k = 0u32;
            while !n.is_zero() {
                let d = symmetric_mod(&n, xi);
                n = (&n - &d) / xi;
                if !d.is_zero() {
                    let mut ne = e.clone();
                    ne[i] = k;
                    map.insert(Reverse(ne), d);
                }
                k += 1;
            }
        }
        Self::from_map(self.vars.clone(), map).normalized_sign()
    }
    /// self / d if d divides self over ℤ.
    fn div_exact(&self, d: &IntPoly) -> Option<IntPoly> {
        if d.is_zero() {
            return None;
        }
        let n = self.vars.len();
        let (lb_e, lb_c) = (&d.terms[0].0, &d.terms[0].1);
        let mut r: BTreeMap<Reverse<Exponents>, BigInt> =
            self.terms.iter().map(|(e, c)| (Reverse(e.clone()), c.clone())).collect();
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
            for (eb, cb) in d.terms.iter().skip(1) {
                let e: Exponents = (0..n).map(|k| qe[k] + eb[k]).collect();
                let entry = r.entry(Reverse(e)).or_insert_with(BigInt::zero);
                *entry -= &qc * cb;
                if entry.is_zero() {
                    let key = Reverse((0..n).map(|k| qe[k] + eb[k]).collect());
                    r.remove(&key);
                }
            }
            q.push((qe, qc));
        }
        Some(IntPoly { vars: self.vars.clone(), terms: q })
    }
}

/// Symmetric residue of n modulo m: in (−m/2, m/2].
fn symmetric_mod(n: &BigInt, m: &BigInt) -> BigInt {
    let r = n.mod_floor(m);
    if &r * 2 > *m {
        r - m
    } else {
        r
    }
}

/// GCD of two nonzero integer polynomials (as [`Polynomial`]s with integer coefficients), or
/// `None` if the heuristic gave up or an input is not integral.
pub(crate) fn heu_gcd(f: &Polynomial, g: &Polynomial) -> Option<(Polynomial, Polynomial, Polynomial)> {
    let (f, g) = Polynomial::unify(f, g);
    let (fi, gi) = (IntPoly::from_poly(&f)?, IntPoly::from_poly(&g)?);
    let (h, cf, cg) = heu(&fi, &gi, 0)?;
    Some((h.to_poly(), cf.to_poly(), cg.to_poly()))
}

/// The recursion over variables `level..`; both operands share one variable list.
fn heu(f: &IntPoly, g: &IntPoly, level: usize) -> Option<(IntPoly, IntPoly, IntPoly)> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    let common = f.content().gcd(&g.content());
    if f.is_constant() || g.is_constant() || level >= f.vars.len() {
        let zero: Exponents = vec![0; f.vars.len()];
        let h = IntPoly { vars: f.vars.clone(), terms: vec![(zero, common.clone())] };
        return Some((h, f.div_scalar(&common), g.div_scalar(&common)));
    }
    // Skip variables that occur in neither operand.
    if f.terms.iter().chain(&g.terms).all(|(e, _)| e[level] == 0) {
        return heu(f, g, level + 1);
    }
    let (f, g) = (f.div_scalar(&common), g.div_scalar(&common));
    let (fnorm, gnorm) = (f.max_norm(), g.max_norm());
    let b = BigInt::from(2) * fnorm.clone().min(gnorm.clone()) + BigInt::from(29);
    let bound = BigInt::from(2) * (&fnorm / f.leading().abs()).min(&gnorm / g.leading().abs()) + 4;
    let mut xi = b.clone().min(BigInt::from(99) * b.sqrt()).max(bound);
    for _ in 0..TRIES {
        let (ff, gg) = (f.eval_var(level, &xi), g.eval_var(level, &xi));
        if !ff.is_zero() && !gg.is_zero() {
            if let Some((h, cff, cfg)) = heu(&ff, &gg, level + 1) {
                // The GCD's image, made primitive (Gauss: then ℚ- and ℤ-divisibility agree).
                let h = h.interpolate(level, &xi);
                let h = h.div_scalar(&h.content());
                if let (Some(qf), Some(qg)) = (f.div_exact(&h), g.div_exact(&h)) {
                    return Some((h.mul_scalar(&common), qf, qg));
                }
                // The cofactors' images can succeed where the GCD's did not.
                let cf = cff.interpolate(level, &xi);
                if let Some(h) = f.div_exact(&cf) {
                    if let Some(qg) = g.div_exact(&h) {
                        return Some((h.mul_scalar(&common), cf, qg));
                    }
                }
                let cg = cfg.interpolate(level, &xi);
                if let Some(h) = g.div_exact(&cg) {
                    if let Some(qf) = f.div_exact(&h) {
                        return Some((h.mul_scalar(&common), qf, cg));
                    }
                }
            }
        }
        // ξ ← ⌊73794 ξ · ξ^(1/4) / 27011⌋, the published growth rule.
        xi = BigInt::from(73794) * &xi * xi.sqrt().sqrt() / BigInt::from(27011);
    }
    None
}
