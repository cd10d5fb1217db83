//! Heuristic GCD (Char, Geddes, Gonnet 1989) of integer polynomials.
//!
//! Evaluate the first variable at a large integer ξ, take the GCD of the images recursively
//! (integers at the bottom), and read the GCD back from its ξ-adic digits (symmetric residues).
//! A candidate is accepted only if it divides both inputs exactly, so a result is always right;
//! after a few unlucky ξ the caller falls back to the PRS algorithm.

use crate::poly::Polynomial;
use crate::ring::Rational;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

const TRIES: usize = 6;

fn max_norm(p: &Polynomial) -> BigInt {
    p.terms.iter().map(|(_, c)| c.numer().abs()).max().unwrap_or_else(BigInt::zero)
}

fn int_content(p: &Polynomial) -> BigInt {
    p.terms.iter().fold(BigInt::zero(), |g, (_, c)| g.gcd(c.numer()))
}

fn scale_int(p: &Polynomial, k: &BigInt) -> Polynomial {
    p.scale(&Rational::from_integer(k.clone()))
}

fn div_int(p: &Polynomial, k: &BigInt) -> Polynomial {
    p.scale(&Rational::new(BigInt::one(), k.clone()))
}

/// f / d when d divides f in ℤ[x…] (exactly, with an integer quotient).
fn div_exact_int(f: &Polynomial, d: &Polynomial) -> Option<Polynomial> {
    let q = f.div_exact(d)?;
    q.terms.iter().all(|(_, c)| c.is_integer()).then_some(q)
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

/// Rebuilds Σ h_i x^i from the image h = h(ξ) by ξ-adic digits; sign normalized.
fn interpolate(h: &Polynomial, var: &str, xi: &BigInt) -> Polynomial {
    let mut digits: Vec<Polynomial> = Vec::new();
    let mut rest = h.clone();
    let mut guard = 0;
    while !rest.is_zero() {
        let g = Polynomial::from_parts(
            rest.vars.clone(),
            rest.terms
                .iter()
                .map(|(e, c)| (e.clone(), Rational::from_integer(symmetric_mod(c.numer(), xi))))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
        );
        rest = div_int(&(&rest - &g), xi);
        digits.push(g);
        guard += 1;
        if guard > 10_000 {
            break;
        }
    }
    let out = Polynomial::from_coefficients_in(var, &digits);
    if out.leading_coefficient().is_negative() {
        out.neg()
    } else {
        out
    }
}

/// GCD of integer polynomials with its cofactors, or `None` if the heuristic gave up.
pub(crate) fn heu_gcd(f: &Polynomial, g: &Polynomial) -> Option<(Polynomial, Polynomial, Polynomial)> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    let (fc, gc) = (int_content(f), int_content(g));
    let common = fc.gcd(&gc);
    if f.is_constant() || g.is_constant() {
        let h = Polynomial::constant(Rational::from_integer(common.clone()));
        return Some((h, div_int(f, &common), div_int(g, &common)));
    }
    let (f, g) = (div_int(f, &common), div_int(g, &common));
    let (f, g) = Polynomial::unify(&f, &g);
    let var = f.vars[0].clone();
    let (fnorm, gnorm) = (max_norm(&f), max_norm(&g));
    let b = BigInt::from(2) * fnorm.clone().min(gnorm.clone()) + BigInt::from(29);
    let lf = f.leading_coefficient().numer().abs();
    let lg = g.leading_coefficient().numer().abs();
    let mut xi = b.clone().min(BigInt::from(99) * b.sqrt()).max(BigInt::from(2) * (&fnorm / lf).min(&gnorm / lg) + 4);
    for _ in 0..TRIES {
        let point = Polynomial::constant(Rational::from_integer(xi.clone()));
        let (ff, gg) = (f.substitute(&var, &point), g.substitute(&var, &point));
        if !ff.is_zero() && !gg.is_zero() {
            if let Some((h, cff, cfg)) = heu_gcd(&ff, &gg) {
                // The GCD's image, made primitive: over ℤ and over ℚ divisibility agree (Gauss).
                let h = interpolate(&h, &var, &xi);
                let h = div_int(&h, &int_content(&h));
                if let (Some(qf), Some(qg)) = (f.div_exact(&h), g.div_exact(&h)) {
                    return Some((scale_int(&h, &common), qf, qg));
                }
                // The cofactors' images can succeed where the GCD's did not; these candidates are
                // not primitive, so their divisibility must hold over ℤ.
                let cf = interpolate(&cff, &var, &xi);
                if let Some(h) = div_exact_int(&f, &cf) {
                    if let Some(qg) = div_exact_int(&g, &h) {
                        return Some((scale_int(&h, &common), cf, qg));
                    }
                }
                let cg = interpolate(&cfg, &var, &xi);
                if let Some(h) = div_exact_int(&g, &cg) {
                    if let Some(qf) = div_exact_int(&f, &h) {
                        return Some((scale_int(&h, &common), qf, cg));
                    }
                }
            }
        }
        // ξ ← ⌊73794 ξ · ξ^(1/4) / 27011⌋, the published growth rule.
        xi = BigInt::from(73794) * &xi * xi.sqrt().sqrt() / BigInt::from(27011);
    }
    None
}
