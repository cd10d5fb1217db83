//! Greatest common divisors, contents and square-free factorization of multivariate polynomials.
//!
//! The GCD is the recursive primitive polynomial remainder sequence: pick a variable x shared by
//! both operands, split each into its content (the GCD of its coefficients in x, computed
//! recursively in the remaining variables) and primitive part, and run pseudo-division on the
//! primitive parts, making every remainder primitive so coefficients stay small. Variables that
//! occur in only one operand are removed first by taking contents, which keeps the recursion shallow.
//!
//! That PRS is the fallback: the heuristic GCD of [`crate::heugcd`] answers first, and is much
//! faster on the few-variable, small-coefficient inputs of perturbation expansions, where the
//! PRS suffers coefficient-degree swell.

use crate::modular::certainly_coprime;
use crate::poly::Polynomial;
use crate::ring::Rational;

/// The GCD, normalized: coprime integer coefficients and a positive leading coefficient;
/// gcd(0, 0) = 0 and gcd(p, 0) = normalized p.
///
/// ```
/// use twistcar_algebra::{gcd, Polynomial};
/// let (a, b) = (Polynomial::var("a"), Polynomial::var("b"));
/// let g = gcd(&(&(&a * &a) - &(&b * &b)), &(&(&a * &b) - &(&b * &b)));
/// assert_eq!(g, &a - &b);
/// ```
pub fn gcd(a: &Polynomial, b: &Polynomial) -> Polynomial {
    match (a.is_zero(), b.is_zero()) {
        (true, true) => Polynomial::zero(),
        (true, false) => b.rational_primitive().1,
        (false, true) => a.rational_primitive().1,
        _ => gcd_nonzero(&a.rational_primitive().1, &b.rational_primitive().1),
    }
}

/// GCD of two nonzero primitive polynomials: the heuristic GCD, or the PRS where it gives up.
fn gcd_nonzero(a: &Polynomial, b: &Polynomial) -> Polynomial {
    if a.is_constant() || b.is_constant() {
        return Polynomial::one();
    }
    if a == b {
        return a.clone();
    }
    // Most GCDs asked for are 1; a few univariate images mod a prime usually prove it.
    if certainly_coprime(a, b) {
        return Polynomial::one();
    }
    if let Some((h, _, _)) = crate::heugcd::heu_gcd(a, b) {
        return h.rational_primitive().1;
    }
    gcd_prs(a, b)
}

/// GCD of two nonzero primitive polynomials by the recursive primitive PRS.
pub(crate) fn gcd_prs(a: &Polynomial, b: &Polynomial) -> Polynomial {
    if a.is_constant() || b.is_constant() {
        return Polynomial::one();
    }
    if a == b {
        return a.clone();
    }
    // A common factor only involves shared variables: strip the others by taking contents.
    let mut a = a.clone();
    let mut b = b.clone();
    loop {
        let only_a = a.variables().iter().find(|v| b.degree_in(v) == 0).cloned();
        let only_b = b.variables().iter().find(|v| a.degree_in(v) == 0).cloned();
        match (only_a, only_b) {
            (Some(v), _) => a = content_in(&a, &v),
            (None, Some(v)) => b = content_in(&b, &v),
            (None, None) => break,
        }
        if a.is_constant() || b.is_constant() {
            return Polynomial::one();
        }
    }
    // Shared variable of smallest degree: the cheapest PRS.
    let x = a
        .variables()
        .iter()
        .min_by_key(|v| (a.degree_in(v).min(b.degree_in(v)), a.degree_in(v).max(b.degree_in(v))))
        .cloned()
        .expect("a non-constant polynomial has a variable");
    let (ca, pa) = content_and_primitive(&a, &x);
    let (cb, pb) = content_and_primitive(&b, &x);
    let c = gcd_nonzero(&ca, &cb);
    let g = primitive_prs_gcd(&pa, &pb, &x);
    (&c * &g).rational_primitive().1
}

/// The content of `p` with respect to `x`: the normalized GCD of its coefficients in x.
pub fn content_in(p: &Polynomial, x: &str) -> Polynomial {
    if p.is_zero() {
        return Polynomial::zero();
    }
    // gcd(m·a, m·b) = m·gcd(a, b): the monomial part first, by exponents alone (x^k never divides
    // a coefficient in x, so x's exponent is 0 there).
    let m = {
        let all = p.monomial_content();
        let xs = Polynomial::var(x).pow(all.degree_in(x));
        all.div_exact(&xs).expect("a power of x divides the monomial content")
    };
    let mut coeffs: Vec<Polynomial> = p
        .coefficients_in(x)
        .into_iter()
        .filter(|c| !c.is_zero())
        .map(|c| c.div_exact(&m).expect("the monomial content divides every coefficient"))
        .collect();
    // The GCD is the same in any order; from the smallest coefficient it stays small, a
    // certificate usually shows it is 1, and a small g usually divides the rest outright.
    coeffs.sort_by_key(Polynomial::len);
    let mut g = coeffs[0].rational_primitive().1;
    for c in &coeffs[1..] {
        if g.is_constant() {
            break;
        }
        if certainly_coprime(c, &g) {
            g = Polynomial::one();
            break;
        }
        if c.div_exact(&g).is_none() {
            g = gcd_nonzero(&g, &c.rational_primitive().1);
        }
    }
    if m.is_constant() {
        g
    } else {
        &m * &g
    }
}

/// (content in x, primitive part in x) with p = content · primitive part up to a rational unit;
/// the primitive part is normalized.
pub fn content_and_primitive(p: &Polynomial, x: &str) -> (Polynomial, Polynomial) {
    let c = content_in(p, x);
    if c.is_zero() {
        return (Polynomial::zero(), Polynomial::zero());
    }
    let pp = p.div_exact(&c).expect("the content divides").rational_primitive().1;
    (c, pp)
}

/// Pseudo-remainder of f by g in x, on coefficient vectors (index = power of x).
fn pseudo_remainder(f: &[Polynomial], g: &[Polynomial]) -> Vec<Polynomial> {
    let n = g.len() - 1;
    let lc = &g[n];
    let mut r: Vec<Polynomial> = f.to_vec();
    while r.len() > n {
        let k = r.len() - 1;
        let c = r[k].clone();
        r.pop();
        if c.is_zero() {
            continue;
        }
        // r ← lc · r − c · x^(k−n) · g, whose x^k term cancels.
        for ri in r.iter_mut() {
            if !ri.is_zero() {
                *ri = &*ri * lc;
            }
        }
        for (j, gj) in g.iter().enumerate().take(n) {
            if !gj.is_zero() {
                let idx = k - n + j;
                r[idx] = &r[idx] - &(&c * gj);
            }
        }
        while r.last().is_some_and(Polynomial::is_zero) {
            r.pop();
        }
    }
    r
}

/// GCD of two polynomials primitive in x, by the primitive PRS.
fn primitive_prs_gcd(a: &Polynomial, b: &Polynomial, x: &str) -> Polynomial {
    let (mut f, mut g) = if a.degree_in(x) >= b.degree_in(x) { (a.clone(), b.clone()) } else { (b.clone(), a.clone()) };
    loop {
        if g.degree_in(x) == 0 {
            return Polynomial::one();
        }
        let r = pseudo_remainder(&f.coefficients_in(x), &g.coefficients_in(x));
        if r.is_empty() {
            return g.rational_primitive().1;
        }
        let r = Polynomial::from_coefficients_in(x, &r);
        if r.degree_in(x) == 0 {
            return Polynomial::one();
        }
        f = g;
        g = content_and_primitive(&r, x).1;
    }
}

/// Square-free decomposition: p = c · Π fᵢ^eᵢ with the fᵢ square-free, pairwise coprime,
/// normalized (integer coefficients, positive leading coefficient), sorted deterministically.
///
/// ```
/// use twistcar_algebra::{square_free, Polynomial};
/// let a = Polynomial::var("alpha");
/// let p = (&Polynomial::one() - &a).pow(3).scale(&twistcar_algebra::rational(2, 1));
/// let (c, f) = square_free(&p);
/// assert_eq!((c, f), (twistcar_algebra::rational(-2, 1), vec![(&a - &Polynomial::one(), 3)]));
/// ```
pub fn square_free(p: &Polynomial) -> (Rational, Vec<(Polynomial, u32)>) {
    square_free_with(p, true)
}

/// [`square_free`]; `shortcuts` lets Yun's algorithm take the proved shortcuts of [`yun`] (the
/// tests compare with them off).
fn square_free_with(p: &Polynomial, shortcuts: bool) -> (Rational, Vec<(Polynomial, u32)>) {
    let (c, f) = p.rational_primitive();
    if f.is_constant() {
        return (c, vec![]);
    }
    let mut out: Vec<(Polynomial, u32)> = Vec::new();
    square_free_into(&f, &mut out, shortcuts);
    // f and every factor are primitive with positive leading coefficients (Gauss's lemma), so
    // f is exactly the product and c is the whole unit.
    out.sort_by_key(|a| (a.0.total_degree(), a.0.to_string()));
    (c, merge_equal(out))
}

pub(crate) fn merge_equal(list: Vec<(Polynomial, u32)>) -> Vec<(Polynomial, u32)> {
    let mut out: Vec<(Polynomial, u32)> = Vec::new();
    for (q, e) in list {
        if let Some(slot) = out.iter_mut().find(|(r, _)| *r == q) {
            slot.1 += e;
        } else {
            out.push((q, e));
        }
    }
    out
}

fn square_free_into(f: &Polynomial, out: &mut Vec<(Polynomial, u32)>, shortcuts: bool) {
    if f.is_constant() {
        return;
    }
    let x = f.variables()[0].clone();
    let (cont, pp) = content_and_primitive(f, &x);
    square_free_into(&cont, out, shortcuts);
    out.extend(yun(&pp, &x, shortcuts));
}

/// Polynomials with at least this many terms are large enough for [`yun`]'s shortcuts.
pub(crate) const LARGE: usize = 64;

/// The square-free decomposition [(a₁, 1), (a₂, 2), …] (constant parts left out) of `pp`,
/// primitive in x and normalized: aᵢ is the product of the irreducible factors of multiplicity i.
fn yun(pp: &Polynomial, x: &str, shortcuts: bool) -> Vec<(Polynomial, u32)> {
    if pp.is_constant() {
        return vec![];
    }
    let dp = pp.derivative(x);
    if let Some(h) = shortcuts.then(|| repeated_part_from_contents(pp, x, &dp)).flatten() {
        // h = gcd(pp, pp') = Π a_i^(i−1), small: its own decomposition [(b_j, j)] gives
        // a_(j+1) = b_j, and a₁ = pp / (h · Π b_j).
        let parts = yun(&h, x, shortcuts);
        let mut radical = h.clone();
        for (b, _) in &parts {
            radical = &radical * b;
        }
        let a1 = pp.div_exact(&radical).expect("h times its radical divides pp").rational_primitive().1;
        let mut out = Vec::with_capacity(parts.len() + 1);
        if !a1.is_constant() {
            out.push((a1, 1));
        }
        out.extend(parts.into_iter().map(|(b, j)| (b, j + 1)));
        return out;
    }
    if let Some(parts) = shortcuts.then(|| yun_by_known_factors(pp, x)).flatten() {
        return parts;
    }
    let a0 = gcd(pp, &dp);
    if a0.is_constant() {
        // Square-free: Yun's loop below would give exactly pp (c = pp, d = 0).
        return vec![(pp.clone(), 1)];
    }
    let mut out = Vec::new();
    let mut c = pp.div_exact(&a0).expect("gcd divides");
    let mut d = &dp.div_exact(&a0).expect("gcd divides") - &c.derivative(x);
    let mut i = 1;
    while !c.is_constant() {
        let a = gcd(&c, &d);
        if !a.is_constant() {
            out.push((a.clone(), i));
        }
        c = c.div_exact(&a).expect("gcd divides");
        d = &d.div_exact(&a).expect("gcd divides") - &c.derivative(x);
        i += 1;
    }
    out
}

/// The decomposition of a large `pp` that is, up to a square-free rest, a product of powers of
/// known factors ([`crate::known_factors`]; the denominators of expansions are), proved by certificates: the
/// factors found are square-free and pairwise coprime and the rest is square-free and coprime
/// to them, so each irreducible factor's multiplicity is its factor's exponent. None: not shown.
fn yun_by_known_factors(pp: &Polynomial, x: &str) -> Option<Vec<(Polynomial, u32)>> {
    if pp.len() < LARGE {
        return None;
    }
    let mut rest = pp.clone();
    let mut found: Vec<(Polynomial, u32)> = Vec::new();
    // x itself is a factor a polynomial primitive in x may have (a monomial content in x).
    let known = crate::known_factors::known_factors();
    let candidates = std::iter::once(Polynomial::var(x)).chain(known.iter().cloned());
    for q in candidates {
        // A factor free of x cannot divide a polynomial primitive in x.
        if q.degree_in(x) == 0 {
            continue;
        }
        let mut m = 0;
        // A modular image rules most candidates out without the large division.
        while !crate::modular::certainly_not_divisible(&rest, &q) {
            let Some(r) = rest.div_exact(&q) else { break };
            rest = r;
            m += 1;
        }
        if m > 0 {
            found.push((q, m));
        }
    }
    if found.is_empty() || found.iter().all(|(_, m)| *m == 1) && rest.is_constant() {
        // Nothing repeated to find this way; the direct path is as cheap.
        return None;
    }
    let square_free = |q: &Polynomial| {
        let d = q.derivative(x);
        !d.is_zero() && crate::modular::certainly_coprime(q, &d)
    };
    let coprime = |a: &Polynomial, b: &Polynomial| crate::modular::certainly_coprime(a, b);
    let rest_ok = rest.is_constant() || (square_free(&rest) && found.iter().all(|(q, _)| coprime(&rest, q)));
    let found_ok =
        found.iter().enumerate().all(|(i, (q, _))| square_free(q) && found[i + 1..].iter().all(|(r, _)| coprime(q, r)));
    if !(rest_ok && found_ok) {
        return None;
    }
    let top = found.iter().map(|(_, m)| *m).max().unwrap_or(1);
    let mut out = Vec::new();
    for i in 1..=top {
        let mut a = if i == 1 && !rest.is_constant() { rest.clone() } else { Polynomial::one() };
        for (q, _) in found.iter().filter(|(_, m)| *m == i) {
            a = &a * q;
        }
        if !a.is_constant() {
            out.push((a.rational_primitive().1, i));
        }
    }
    Some(out)
}

/// gcd(pp, pp') for pp primitive in x, found from the contents of pp in its other variables
/// and proved: every repeated factor free of some variable v is a repeated factor of the (small)
/// content in v, so h = lcm over v of gcd(c_v, ∂c_v/∂x) is the GCD whenever pp/h and pp'/h are
/// certified coprime (gcd(pp, pp') = h · gcd(pp/h, pp'/h)). None: not shown (or h = 1), and
/// the caller computes the GCD of the large pair itself.
fn repeated_part_from_contents(pp: &Polynomial, x: &str, dp: &Polynomial) -> Option<Polynomial> {
    // Small inputs: the direct GCD is cheap.
    if pp.len() < LARGE || dp.is_zero() {
        return None;
    }
    let mut h = Polynomial::one();
    for v in pp.variables().iter().filter(|v| v.as_str() != x) {
        let c = content_in(pp, v);
        if c.degree_in(x) < 2 {
            continue;
        }
        let hv = gcd(&c, &c.derivative(x));
        if !hv.is_constant() {
            let common = gcd(&h, &hv);
            h = (&h * &hv).div_exact(&common).expect("the gcd divides the product").rational_primitive().1;
        }
    }
    if h.is_constant() {
        return None;
    }
    // h divides pp and pp' (each of its factors' exponents is at most the factor's exponent in
    // pp less one), so the certificate works on images of the quotients, never forming them.
    crate::modular::certainly_coprime_quotients(pp, dp, &h).then_some(h)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::ring::rational;

    /// The heuristic GCD and the PRS are independent algorithms: they must agree.
    #[test]
    fn heuristic_and_prs_gcd_agree() {
        let mut seed: u64 = 0x9E3779B97F4A7C15;
        let mut rnd = move |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        let vars = ["a", "b", "c"];
        let mut poly = |terms: u64, deg: u64| {
            let mut p = Polynomial::zero();
            for _ in 0..terms {
                let mut t = Polynomial::constant(rational(rnd(19) as i64 - 9, 1));
                for v in vars {
                    t = &t * &Polynomial::var(v).pow(rnd(deg + 1) as u32);
                }
                p = &p + &t;
            }
            p
        };
        for _ in 0..150 {
            let (x, y, z) = (poly(3, 2), poly(3, 2), poly(2, 2));
            if x.is_zero() || y.is_zero() || z.is_zero() {
                continue;
            }
            let (a, b) = ((&x * &z).rational_primitive().1, (&y * &z).rational_primitive().1);
            let prs = gcd_prs(&a, &b).rational_primitive().1;
            let heu = crate::heugcd::heu_gcd(&a, &b).map(|(h, _, _)| h.rational_primitive().1);
            if let Some(h) = heu {
                assert_eq!(h, prs, "gcd({a}, {b})");
            }
        }
    }

    use proptest::prelude::*;

    /// Up to four terms in alpha, beta, v0, often free of one of them (so that it shows in a
    /// content).
    pub(crate) fn small_polynomial() -> impl Strategy<Value = Polynomial> {
        polynomial_free_of(0usize..5)
    }

    /// The same, free of the variable `free` picks when it is below 3.
    pub(crate) fn polynomial_free_of(free: std::ops::Range<usize>) -> impl Strategy<Value = Polynomial> {
        (prop::collection::vec((prop::collection::vec(0u32..=2, 3), -4i64..=4), 2..=4), free).prop_map(
            |(terms, free)| {
                Polynomial::from_monomials(terms.into_iter().map(|(mut e, c)| {
                    if free < 3 {
                        e[free] = 0;
                    }
                    (["alpha", "beta", "v0"].iter().copied().zip(e).collect::<Vec<(&str, u32)>>(), rational(c, 1))
                }))
            },
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

        /// Products of powers, large enough (>= 64 terms) to take the shortcuts (contents,
        /// known factors, certificates), decompose exactly as Yun's algorithm alone does.
        #[test]
        fn shortcuts_give_yuns_decomposition(
            parts in prop::collection::vec((small_polynomial(), 1u32..=3), 2..=4),
            learn in any::<bool>(),
        ) {
            shortcuts_agree(&parts, learn)?;
        }

        /// Factors in every variable, known beforehand: no content shows them, so the known
        /// factors do.
        #[test]
        fn known_factors_give_yuns_decomposition(
            parts in prop::collection::vec((polynomial_free_of(3..4), 1u32..=3), 2..=4),
        ) {
            shortcuts_agree(&parts, true)?;
        }
    }

    fn shortcuts_agree(parts: &[(Polynomial, u32)], learn: bool) -> Result<(), TestCaseError> {
        let mut p = Polynomial::one();
        for (q, e) in parts {
            p = &p * &q.pow(*e);
        }
        if p.is_zero() {
            return Ok(());
        }
        let _guard = crate::known_factors::test_guard();
        if learn {
            crate::known_factors::learn(parts.iter().map(|(q, _)| q));
        }
        // Yun's algorithm alone (the GCD itself is tested against the PRS above) is the reference.
        let agree = square_free(&p) == square_free_with(&p, false);
        crate::known_factors::forget_learned();
        prop_assert!(agree, "{}", p);
        Ok(())
    }
}
