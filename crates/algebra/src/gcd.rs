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

use crate::poly::Polynomial;
use crate::ring::Rational;
use num_traits::{Signed, Zero};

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
    let coeffs = p.coefficients_in(x);
    let mut it = coeffs.iter().filter(|c| !c.is_zero());
    let Some(first) = it.next() else { return Polynomial::zero() };
    let mut g = first.rational_primitive().1;
    for c in it {
        if g.is_constant() {
            break;
        }
        g = gcd_nonzero(&g, &c.rational_primitive().1);
    }
    g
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
    let (c, f) = p.rational_primitive();
    if f.is_constant() {
        return (c, vec![]);
    }
    let mut out: Vec<(Polynomial, u32)> = Vec::new();
    square_free_into(&f, &mut out);
    // f and every factor are primitive with positive leading coefficients (Gauss's lemma), so
    // f is exactly the product and c is the whole unit.
    out.sort_by_key(|a| (a.0.total_degree(), a.0.to_string()));
    (c, merge_equal(out))
}

fn merge_equal(list: Vec<(Polynomial, u32)>) -> Vec<(Polynomial, u32)> {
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

fn square_free_into(f: &Polynomial, out: &mut Vec<(Polynomial, u32)>) {
    if f.is_constant() {
        return;
    }
    let x = f.variables()[0].clone();
    let (cont, pp) = content_and_primitive(f, &x);
    square_free_into(&cont, out);
    // Yun's algorithm in x on the primitive part.
    let dp = pp.derivative(&x);
    let a0 = gcd(&pp, &dp);
    let mut c = pp.div_exact(&a0).expect("gcd divides");
    let mut d = &dp.div_exact(&a0).expect("gcd divides") - &c.derivative(&x);
    let mut i = 1;
    while !c.is_constant() {
        let a = gcd(&c, &d);
        if !a.is_constant() {
            out.push((a.clone(), i));
        }
        c = c.div_exact(&a).expect("gcd divides");
        d = &d.div_exact(&a).expect("gcd divides") - &c.derivative(&x);
        i += 1;
    }
}

/// A factorization good for printing: square-free parts, monomial factors pulled out, and each
/// part split further by contents in each variable. Factors are normalized to have a positive
/// constant term where they have one (`1 - alpha` rather than `alpha - 1`), the sign moving to
/// the constant.
pub fn display_factors(p: &Polynomial) -> (Rational, Vec<(Polynomial, u32)>) {
    let (mut c, sf) = square_free(p);
    let mut out: Vec<(Polynomial, u32)> = Vec::new();
    for (q, e) in sf {
        for part in split_by_contents(&q) {
            out.push((part, e));
        }
    }
    for (q, e) in out.iter_mut() {
        // With a constant term, make it positive; without, make the first printed term (highest
        // total degree) positive.
        let k = q.constant_term();
        let k = if k.is_zero() {
            let top = q.total_degree();
            q.terms.iter().find(|(x, _)| x.iter().sum::<u32>() == top).map(|(_, c)| c.clone()).unwrap_or(k)
        } else {
            k
        };
        if k.is_negative() {
            *q = q.neg();
            if *e % 2 == 1 {
                c = -c;
            }
        }
    }
    out.sort_by(|a, b| {
        let key = |f: &Polynomial| (f.len() > 1, f.total_degree(), f.to_string());
        key(&a.0).cmp(&key(&b.0)).then(a.1.cmp(&b.1))
    });
    (c, merge_equal(out))
}

fn split_by_contents(q: &Polynomial) -> Vec<Polynomial> {
    if q.is_constant() {
        return vec![];
    }
    // Monomial factors (single variables) first.
    for v in q.variables() {
        let min = q.terms.iter().map(|(e, _)| e[q.vars.binary_search(v).unwrap()]).min().unwrap_or(0);
        if min > 0 {
            let x = Polynomial::var(v);
            let rest = q.div_exact(&x.pow(min)).expect("monomial divides");
            let mut out = vec![x; min as usize];
            out.extend(split_by_contents(&rest.rational_primitive().1));
            return out;
        }
    }
    for v in q.variables() {
        let (c, pp) = content_and_primitive(q, v);
        if !c.is_constant() {
            let mut out = split_by_contents(&c);
            out.extend(split_by_contents(&pp));
            return out;
        }
    }
    vec![q.rational_primitive().1]
}

#[cfg(test)]
mod tests {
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
}
