//! Heuristic GCD (Char, Geddes, Gonnet 1989) of integer polynomials.
//!
//! Evaluate the first variable at a large integer ξ, take the GCD of the images recursively
//! (integers at the bottom), and read the GCD back from its ξ-adic digits (symmetric residues).
//! A candidate is accepted only if it divides both inputs exactly over ℤ, so a result is always
//! right; after a few unlucky ξ the caller falls back to the PRS algorithm.
//!
//! The images have huge integer coefficients, so this works on integer polynomials
//! ([`IntPolynomial`]): `BigRational` arithmetic would re-normalize every product against
//! denominator 1.

use crate::intpoly::IntPolynomial;
use crate::poly::Polynomial;
use crate::ring::Rational;
use num_bigint::BigInt;
use num_traits::Signed;

const TRIES: usize = 6;

/// GCD of two nonzero integer polynomials (as [`Polynomial`]s with integer coefficients), or
/// `None` if the heuristic gave up or an input is not integral.
pub(crate) fn heu_gcd(f: &Polynomial, g: &Polynomial) -> Option<(Polynomial, Polynomial, Polynomial)> {
    let (f, g) = Polynomial::unify(f, g);
    let (fi, gi) = (IntPolynomial::from_integer_polynomial(&f)?, IntPolynomial::from_integer_polynomial(&g)?);
    let (h, cf, cg) = heu(&fi, &gi, 0)?;
    let one = Rational::from_integer(1.into());
    Some((h.to_polynomial(&one), cf.to_polynomial(&one), cg.to_polynomial(&one)))
}

/// The recursion over variables `level..`; both operands share one variable list.
fn heu(f: &IntPolynomial, g: &IntPolynomial, level: usize) -> Option<(IntPolynomial, IntPolynomial, IntPolynomial)> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    let common = crate::intpoly::big_gcd(&f.content(), &g.content());
    if f.is_constant() || g.is_constant() || level >= f.vars.len() {
        let h = f.constant_like(common.clone());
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
                    return Some((h.scale(&common), qf, qg));
                }
                // The cofactors' images can succeed where the GCD's did not.
                let cf = cff.interpolate(level, &xi);
                if let Some(h) = f.div_exact(&cf) {
                    if let Some(qg) = g.div_exact(&h) {
                        return Some((h.scale(&common), cf, qg));
                    }
                }
                let cg = cfg.interpolate(level, &xi);
                if let Some(h) = g.div_exact(&cg) {
                    if let Some(qf) = f.div_exact(&h) {
                        return Some((h.scale(&common), qf, cg));
                    }
                }
            }
        }
        // ξ ← ⌊73794 ξ · ξ^(1/4) / 27011⌋, the published growth rule.
        xi = BigInt::from(73794) * &xi * xi.sqrt().sqrt() / BigInt::from(27011);
    }
    None
}
