//! A cheap certificate that two integer polynomials are coprime, by univariate images mod a
//! prime: what [`crate::FactoredFraction::to_rational_function`] asks of a huge numerator and
//! each small denominator factor, where a full GCD would cost seconds; and, from the same
//! arithmetic mod P, that a factor does not divide a numerator, or that a linear factor's root
//! is not one of the numerator's ([`certainly_nonzero_at`]), before any division is tried.
//!
//! Why an image proves it: let g = gcd(a, f) and x a variable of f. Set every other variable to
//! a value r and reduce mod a prime p. g(r) divides a(r) and f(r), and keeps its degree in x
//! when lc_x(f)(r) ≠ 0 mod p (lc_x(g) divides lc_x(f), and p is prime). So a constant gcd of the
//! images gives deg_x g = 0. If that holds for every variable of f, g (a divisor of f, so in
//! f's variables only) is constant. A nonconstant image gcd proves nothing: the caller falls
//! back to the exact GCD.

use crate::intpoly::IntPolynomial;
use crate::poly::Polynomial;
use num_bigint::{BigInt, Sign};
use std::cell::RefCell;

/// The Mersenne prime 2⁶¹ − 1.
const P: u64 = (1 << 61) - 1;

/// a·b mod P for a, b < P, by the Mersenne identity 2⁶¹ ≡ 1 (no 128-bit division).
fn mul(a: u64, b: u64) -> u64 {
    let x = a as u128 * b as u128;
    let r = (x as u64 & P) + (x >> 61) as u64;
    let r = (r & P) + (r >> 61);
    if r >= P {
        r - P
    } else {
        r
    }
}

fn sub(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + P - b
    }
}

fn pow(mut b: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, b);
        }
        b = mul(b, b);
        e >>= 1;
    }
    r
}

fn inv(a: u64) -> u64 {
    pow(a, P - 2)
}

/// c mod P, for any sign.
fn reduce(c: &BigInt) -> u64 {
    // Σ dᵢ 2⁶⁴ⁱ with 2⁶⁴ ≡ 8 (mod 2⁶¹ − 1), least significant digit first (no allocation).
    let mut r = 0u64;
    let mut place = 1u64;
    for d in c.iter_u64_digits() {
        r = (r + mul(d % P, place)) % P;
        place = mul(place, 8);
    }
    if c.sign() == Sign::Minus {
        sub(0, r)
    } else {
        r
    }
}

/// A polynomial's terms with their coefficients mod P, and the univariate images taken of it
/// so far: a numerator tested against each of its denominator's factors in turn is imaged once
/// per variable and point, not once per factor.
pub(crate) struct Image<'a> {
    vars: &'a [String],
    terms: Vec<(&'a [u32], u64)>,
    /// The latest few univariate images taken.
    taken: RefCell<Vec<TakenImage>>,
}

/// (the variable's index, every variable's value but its own, the image).
type TakenImage = (Option<usize>, Vec<u64>, Vec<u64>);

/// Univariate images an [`Image`] keeps.
const IMAGES_KEPT: usize = 8;

impl<'a> Image<'a> {
    fn new(vars: &'a [String], terms: Vec<(&'a [u32], u64)>) -> Self {
        Self { vars, terms, taken: RefCell::new(Vec::new()) }
    }
}

/// A polynomial seen through its coefficients mod P: integer or rational ones (a rational
/// whose denominator is 0 mod P has no residue, and then nothing is certified).
pub(crate) trait Residues {
    /// The terms mod P, or None where a coefficient has no residue.
    fn residues(&self) -> Option<Image<'_>>;
}

impl Residues for IntPolynomial {
    fn residues(&self) -> Option<Image<'_>> {
        Some(Image::new(&self.vars, self.terms.iter().map(|(e, c)| (e.as_slice(), reduce(c))).collect()))
    }
}

impl Residues for Polynomial {
    fn residues(&self) -> Option<Image<'_>> {
        // Coefficients mostly share their denominator: its inverse is computed once.
        let mut last_inverse = (1u64, 1u64);
        let terms = self
            .terms
            .iter()
            .map(|(e, c)| {
                let n = reduce(c.numer());
                match reduce(c.denom()) {
                    0 => None,
                    1 => Some((e.as_slice(), n)),
                    d => {
                        if last_inverse.0 != d {
                            last_inverse = (d, inv(d));
                        }
                        Some((e.as_slice(), mul(n, last_inverse.1)))
                    }
                }
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Image::new(&self.vars, terms))
    }
}

impl Image<'_> {
    fn degree_in(&self, i: usize) -> u32 {
        self.terms.iter().map(|(e, _)| e[i]).max().unwrap_or(0)
    }

    /// The univariate image (coefficients by degree) in the variable named `x`, every other
    /// variable set by `value`.
    fn univariate(&self, x: &str, value: &dyn Fn(&str) -> u64) -> Vec<u64> {
        let xi = self.vars.iter().position(|v| v == x);
        let point: Vec<u64> =
            (0..self.vars.len()).map(|j| if Some(j) == xi { 0 } else { value(&self.vars[j]) }).collect();
        let taken = self.taken.borrow().iter().find(|(i, p, _)| *i == xi && *p == point).map(|t| t.2.clone());
        if let Some(image) = taken {
            return image;
        }
        let image = self.univariate_at(xi, &point);
        let mut kept = self.taken.borrow_mut();
        if kept.len() == IMAGES_KEPT {
            kept.remove(0);
        }
        kept.push((xi, point, image.clone()));
        image
    }

    /// The univariate image in variable `xi` (None: a constant image), variable j at point[j].
    fn univariate_at(&self, xi: Option<usize>, point: &[u64]) -> Vec<u64> {
        let deg = xi.map_or(0, |i| self.degree_in(i)) as usize;
        let mut out = vec![0u64; deg + 1];
        // Each other variable's powers once, up to its degree (terms share them).
        let powers: Vec<Vec<u64>> = self
            .vars
            .iter()
            .enumerate()
            .map(|(j, _)| {
                if Some(j) == xi {
                    return Vec::new();
                }
                powers_to(point[j], self.degree_in(j))
            })
            .collect();
        for (e, c) in &self.terms {
            let mut term = *c;
            for (j, &k) in e.iter().enumerate() {
                if Some(j) != xi && k > 0 {
                    term = mul(term, powers[j][k as usize]);
                }
            }
            let d = xi.map_or(0, |i| e[i] as usize);
            out[d] = (out[d] + term) % P;
        }
        while out.len() > 1 && out.last() == Some(&0) {
            out.pop();
        }
        out
    }
}

/// 1, x, x², …, x^degree mod P.
fn powers_to(x: u64, degree: u32) -> Vec<u64> {
    let mut list = vec![1u64];
    for _ in 0..degree {
        list.push(mul(*list.last().expect("nonempty"), x));
    }
    list
}

/// A nonzero constant multiple of a mod b over GF(P), coefficients by degree (b trimmed and
/// nonzero), trimmed: fraction-free steps a ← b_lead·a − a_lead·xˢ·b, without the inverse of
/// b_lead (an exponentiation, which cost more than the steps). Its callers ask only whether it
/// is zero and for degrees of GCDs, which a constant factor does not change.
fn remainder(mut a: Vec<u64>, b: &[u64]) -> Vec<u64> {
    let b_lead = *b.last().expect("nonempty");
    trim(&mut a);
    while a.len() >= b.len() {
        let a_lead = *a.last().expect("nonempty");
        let shift = a.len() - b.len();
        for c in &mut a[..shift] {
            *c = mul(*c, b_lead);
        }
        for (i, &bi) in b.iter().enumerate() {
            a[shift + i] = sub(mul(a[shift + i], b_lead), mul(a_lead, bi));
        }
        trim(&mut a);
    }
    a
}

fn trim(v: &mut Vec<u64>) {
    while v.last() == Some(&0) {
        v.pop();
    }
}

/// Degree of gcd(a, b) over GF(P), both given by coefficients; None when both are zero.
fn gcd_degree(mut a: Vec<u64>, mut b: Vec<u64>) -> Option<usize> {
    trim(&mut a);
    trim(&mut b);
    while !b.is_empty() {
        let r = remainder(a, &b);
        a = std::mem::replace(&mut b, r);
    }
    a.len().checked_sub(1)
}

/// splitmix64: reproducible evaluation points.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) % P
}

/// The univariate images in x of each polynomial of `list`, every other variable of any of them
/// set to the next reproducible point of `state`.
fn images_in(list: &[&Image<'_>], x: &str, state: &mut u64) -> Vec<Vec<u64>> {
    images_in_fixing(list, x, state, None)
}

/// [`images_in`] with the variable `fixed.0`, where any polynomial has it, at `fixed.1`.
fn images_in_fixing(list: &[&Image<'_>], x: &str, state: &mut u64, fixed: Option<(&str, u64)>) -> Vec<Vec<u64>> {
    let mut values: Vec<(&String, u64)> = Vec::new();
    for v in list.iter().flat_map(|p| p.vars.iter()) {
        if v != x && !values.iter().any(|(n, _)| *n == v) {
            // The fixed variable draws its point too: the others get the points they would get
            // with the substitution made first.
            let drawn = next(state);
            let value = match fixed {
                Some((name, value)) if name == v.as_str() => value,
                _ => drawn,
            };
            values.push((v, value));
        }
    }
    let value = |v: &str| values.iter().find(|(n, _)| n.as_str() == v).map_or(0, |(_, r)| *r);
    list.iter().map(|p| p.univariate(x, &value)).collect()
}

/// a / b over GF(P) (b trimmed and nonzero) if b divides a, coefficients by degree.
fn quotient(mut a: Vec<u64>, b: &[u64]) -> Option<Vec<u64>> {
    trim(&mut a);
    if a.is_empty() {
        return Some(a);
    }
    let lead_inverse = inv(*b.last()?);
    let mut q = vec![0u64; (a.len() + 1).checked_sub(b.len())?];
    for k in (0..q.len()).rev() {
        let c = mul(a[k + b.len() - 1], lead_inverse);
        q[k] = c;
        for (i, &bi) in b.iter().enumerate() {
            a[k + i] = sub(a[k + i], mul(c, bi));
        }
    }
    a.iter().all(|&r| r == 0).then_some(q)
}

/// True only if gcd(a, f) is certainly constant (see the module docs); false means "not shown".
pub(crate) fn certainly_coprime(a: &dyn Residues, f: &dyn Residues) -> bool {
    a.residues().is_some_and(|a| coprime_images(&a, f, None))
}

/// True only if gcd(a with `var` set to `value`, f) is certainly constant, for an f free of
/// `var`: a's images with `var` at `value` are the images of that substitution, which is never
/// formed.
pub(crate) fn certainly_coprime_where(a: &dyn Residues, var: &str, value: u64, f: &dyn Residues) -> bool {
    a.residues().is_some_and(|a| coprime_images_fixing(&a, f, None, Some((var, value))))
}

/// [`certainly_coprime`] for a taken once ([`Residues::residues`]) and tested against many f.
pub(crate) fn certainly_coprime_to(a: &Image<'_>, f: &dyn Residues) -> bool {
    coprime_images(a, f, None)
}

/// True only if gcd(a/h, f/h) is certainly constant, for an h that divides a and f (which the
/// caller must know): the quotients' images are the images' quotients, so the large exact
/// divisions are never done. (In x, h's image keeps its degree and f's does, so f/h's image has
/// the degree of f/h, as the module docs ask.) An image h's image does not divide shows nothing.
pub(crate) fn certainly_coprime_quotients(a: &dyn Residues, f: &dyn Residues, h: &dyn Residues) -> bool {
    let (Some(a), Some(h)) = (a.residues(), h.residues()) else { return false };
    coprime_images(&a, f, Some(&h))
}

/// gcd(a, f) = 1 shown by images, of a/h and f/h where h is given.
fn coprime_images(a: &Image<'_>, f: &dyn Residues, h: Option<&Image<'_>>) -> bool {
    coprime_images_fixing(a, f, h, None)
}

/// [`coprime_images`] with one variable fixed ([`images_in_fixing`]).
fn coprime_images_fixing(a: &Image<'_>, f: &dyn Residues, h: Option<&Image<'_>>, fixed: Option<(&str, u64)>) -> bool {
    let Some(f) = f.residues() else { return false };
    if a.terms.is_empty() || f.terms.is_empty() {
        return false;
    }
    let h_degree = |v: &str| h.map_or(0, |h| h.vars.iter().position(|w| w == v).map_or(0, |i| h.degree_in(i)));
    // Each variable of f/h with the degrees of f and of h in it.
    let mut names: Vec<(&String, u32, u32)> = Vec::new();
    for (i, v) in f.vars.iter().enumerate() {
        let (deg_f, deg_h) = (f.degree_in(i), h_degree(v));
        if deg_h > deg_f {
            return false;
        }
        if deg_f > deg_h {
            names.push((v, deg_f, deg_h));
        }
    }
    if names.is_empty() {
        // f (or f/h) is a nonzero constant.
        return true;
    }
    let mut state = 0x2026_1216u64;
    'variables: for (x, deg_f, deg_h) in names {
        for _attempt in 0..3 {
            let mut images = match h {
                None => images_in_fixing(&[a, &f], x, &mut state, fixed),
                Some(h) => images_in_fixing(&[a, &f, h], x, &mut state, fixed),
            };
            let hi = if h.is_some() { images.pop() } else { None };
            let (fi, ai) = (images.pop().expect("two images"), images.pop().expect("two images"));
            if fi.len() - 1 != deg_f as usize {
                // The leading coefficient vanished at this point: try another.
                continue;
            }
            let (ai, fi) = match hi {
                None => (ai, fi),
                Some(hi) => {
                    if hi.len() - 1 != deg_h as usize {
                        continue;
                    }
                    let (Some(aq), Some(fq)) = (quotient(ai, &hi), quotient(fi, &hi)) else { return false };
                    (aq, fq)
                }
            };
            match gcd_degree(ai, fi) {
                Some(0) => continue 'variables,
                _ => return false,
            }
        }
        return false;
    }
    true
}

/// True only if q certainly does not divide p: for a variable x of q, every other variable set
/// to a reproducible point mod P, q's image keeps its degree in x and does not divide p's image.
/// (If q | p then p = q r with r's coefficients reducible mod P — q's image is not zero, so its
/// content is prime to P — and the images divide.) False means "not shown": divide to know.
pub(crate) fn certainly_not_divisible(p: &dyn Residues, q: &dyn Residues) -> bool {
    p.residues().is_some_and(|p| certainly_not_divided(&p, q))
}

/// [`certainly_not_divisible`] for p taken once ([`Residues::residues`]) and tested against
/// many q.
pub(crate) fn certainly_not_divided(p: &Image<'_>, q: &dyn Residues) -> bool {
    let Some(q) = q.residues() else { return false };
    let Some((x, deg_q)) = q.vars.iter().enumerate().map(|(i, v)| (v, q.degree_in(i))).find(|(_, d)| *d > 0) else {
        return false;
    };
    let (qi, pi) = {
        let mut images = images_in(&[p, &q], x, &mut 0x2026_1217u64);
        (images.pop().expect("two images"), images.pop().expect("two images"))
    };
    if qi.len() - 1 != deg_q as usize {
        return false;
    }
    !remainder(pi, &qi).is_empty()
}

/// True only if p certainly does not vanish where its variable `var` is r: p's value there,
/// every other variable at a reproducible point, is not 0 mod P (a polynomial whose image is
/// nonzero is nonzero). One pass over the terms in machine words, no image kept: the cheap
/// first test of a linear factor's root before any division. False means "not shown".
pub(crate) fn certainly_nonzero_at(p: &IntPolynomial, var: &str, r: &num_rational::BigRational) -> bool {
    let Some(xi) = p.vars.iter().position(|v| v == var) else { return !p.is_zero() };
    let denominator = reduce(r.denom());
    if denominator == 0 {
        return false;
    }
    let mut state = 0x2026_1225u64;
    let point: Vec<u64> = (0..p.vars.len())
        .map(|j| if j == xi { mul(reduce(r.numer()), inv(denominator)) } else { next(&mut state) })
        .collect();
    // Each variable's powers once, up to its degree (terms share them).
    let powers: Vec<Vec<u64>> =
        (0..p.vars.len()).map(|j| powers_to(point[j], p.terms.iter().map(|(e, _)| e[j]).max().unwrap_or(0))).collect();
    let mut value = 0u64;
    for (e, c) in &p.terms {
        let mut term = reduce(c);
        for (j, &k) in e.iter().enumerate() {
            if k > 0 {
                term = mul(term, powers[j][k as usize]);
            }
        }
        value = (value + term) % P;
    }
    value != 0
}

/// For each of `factors` in turn, an upper bound on its multiplicity in what is left of the
/// nonzero `p` once the factors before it are divided out as often as found, as trial division
/// in that order would find (known factors overlap: a product of two may follow them). The
/// bound is how often the factor's univariate image divides the image of what is left, in a
/// variable the factor has, every other variable at one reproducible point mod P (if q^m
/// divides p, the images divide: reduction is a ring map). None: not shown (a factor without
/// variables, a lost degree, a vanishing image), and the caller divides to know. An exact
/// division by the product of the found powers confirms the bounds.
pub(crate) fn image_multiplicities(p: &dyn Residues, factors: &[&dyn Residues]) -> Option<Vec<u32>> {
    let p = p.residues()?;
    let factors: Vec<Image<'_>> = factors.iter().map(|q| q.residues()).collect::<Option<_>>()?;
    let mut state = 0x2026_1218u64;
    let mut values: Vec<(&String, u64)> = Vec::new();
    for v in std::iter::once(&p).chain(&factors).flat_map(|q| q.vars.iter()) {
        if !values.iter().any(|(n, _)| *n == v) {
            values.push((v, next(&mut state)));
        }
    }
    let value = |v: &str| values.iter().find(|(n, _)| n.as_str() == v).map_or(0, |(_, r)| *r);
    // What is left of p, as its image in each of its variables.
    let names: Vec<&String> = (0..p.vars.len()).filter(|&i| p.degree_in(i) > 0).map(|i| &p.vars[i]).collect();
    let mut left: Vec<Vec<u64>> = names.iter().map(|x| p.univariate(x, &value)).collect();
    if left.iter().any(|image| image.iter().all(|&c| c == 0)) {
        return None;
    }
    let mut out = Vec::with_capacity(factors.len());
    for q in &factors {
        let degree = |x: &str| q.vars.iter().position(|v| v == x).map_or(0, |j| q.degree_in(j));
        let k = names.iter().position(|x| degree(x) > 0)?;
        let qk = q.univariate(names[k], &value);
        if qk.len() - 1 != degree(names[k]) as usize {
            return None;
        }
        let mut m = 0;
        while let Some(next) = quotient(left[k].clone(), &qk) {
            left[k] = next;
            m += 1;
        }
        for (j, x) in names.iter().enumerate().filter(|&(j, _)| j != k && m > 0) {
            let qj = q.univariate(x, &value);
            if qj.iter().all(|&c| c == 0) {
                return None;
            }
            for _ in 0..m {
                left[j] = quotient(std::mem::take(&mut left[j]), &qj)?;
            }
        }
        out.push(m);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ratfun::RationalFunction;

    fn int(text: &str) -> IntPolynomial {
        let r: RationalFunction = text.parse().expect("parses");
        IntPolynomial::from_polynomial(r.numer()).1
    }

    #[test]
    fn non_divisibility_is_shown_by_an_image() {
        let f = int("alpha^2*v0 + beta - 3");
        let g = int("alpha*beta - v0^2 + 1");
        let fg = f.mul(&g);
        assert!(!certainly_not_divisible(&fg, &f));
        assert!(!certainly_not_divisible(&fg, &g));
        assert!(certainly_not_divisible(&fg, &int("alpha + beta")));
        assert!(certainly_not_divisible(&f, &g));
    }

    /// A root's value mod P: never "nonzero" where p vanishes (multiples of the linear factor,
    /// coefficients past 64 bits among them), "nonzero" where it does not.
    #[test]
    fn a_value_mod_p_shows_a_polynomial_is_not_zero_at_a_root() {
        let q = |n: i64, d: i64| num_rational::BigRational::new(n.into(), d.into());
        let g_text = "alpha^2*v0 + 123456789012345678901234567890*beta^3 - 7";
        let g = int(g_text);
        for (factor, r) in [("2*beta - 3", q(3, 2)), ("5*v0 + 4", q(-4, 5)), ("alpha - 1", q(1, 1))] {
            let var = ["alpha", "beta", "v0"].into_iter().find(|v| factor.contains(v)).expect("a variable");
            let multiple = int(factor).mul(&g).mul(&g);
            assert!(multiple.vanishes_at(var, &r));
            assert!(!certainly_nonzero_at(&multiple, var, &r), "{factor}");
            assert!(!g.vanishes_at(var, &r));
            assert!(certainly_nonzero_at(&g, var, &r), "{factor}");
            // Not a root: off by one term.
            let off = int(&format!("({factor})*({g_text})^2 + alpha*beta*v0"));
            assert!(certainly_nonzero_at(&off, var, &r), "{factor}");
        }
        // A variable p lacks: p's own value decides; a denominator of P: nothing is shown.
        assert!(certainly_nonzero_at(&g, "gamma", &q(2, 3)));
        let p_itself = num_rational::BigRational::new(1.into(), BigInt::from(P));
        assert!(!certainly_nonzero_at(&g, "beta", &p_itself));
    }

    /// a with a variable fixed answers as the substitution formed first does.
    #[test]
    fn a_fixed_variable_answers_as_the_substitution_does() {
        let a = int("(alpha*v0 + beta)*(v0^2 + beta + alpha)");
        let i = a.vars.iter().position(|v| v == "v0").expect("v0");
        let at_1009 = a.eval_var(i, &BigInt::from(1009));
        let shared = int("alpha*1009 + beta");
        for f in [int("alpha + 3"), int("alpha*beta - 1"), shared.clone(), shared.mul(&int("beta + 2"))] {
            assert_eq!(certainly_coprime_where(&a, "v0", 1009, &f), certainly_coprime(&at_1009, &f));
        }
        // A factor the substitution shares is never certified; one it lacks is.
        assert!(!certainly_coprime_where(&a, "v0", 1009, &shared));
        assert!(certainly_coprime_where(&a, "v0", 1009, &int("alpha + 3")));
    }

    /// One image of p tested against many factors answers as fresh images do, imaging p once per
    /// variable and point.
    #[test]
    fn an_image_taken_once_serves_every_factor() {
        let (f, g) = (int("alpha^2*v0 + beta - 3"), int("alpha*beta - v0^2 + 1"));
        let fg = f.mul(&g);
        let image = fg.residues().expect("integer coefficients");
        let factors = [&f, &g, &int("alpha + beta"), &int("alpha*v0 - 2"), &int("alpha^3 - beta")];
        for q in factors {
            assert_eq!(certainly_not_divided(&image, q), certainly_not_divisible(&fg, q));
            assert_eq!(certainly_coprime_to(&image, q), certainly_coprime(&fg, q));
        }
        let taken = image.taken.borrow();
        // At most one per variable for each of the two point sequences (not-divided, coprime).
        assert!(!taken.is_empty() && taken.len() <= 2 * 3, "{} images for {} factors", taken.len(), factors.len());
        for (xi, point, kept) in taken.iter() {
            assert_eq!(kept, &image.univariate_at(*xi, point), "a kept image is the image");
        }
    }

    #[test]
    fn quotients_coprime_or_not_are_told_from_images() {
        let h = int("alpha*v0 - beta^2 + 2");
        let (f1, f2, g) = (int("alpha^2 + beta*v0 - 1"), int("beta^3 - alpha + v0"), int("alpha - beta + 3"));
        let h2 = h.mul(&h);
        assert!(certainly_coprime_quotients(&f1.mul(&h2), &f2.mul(&h), &h));
        assert!(!certainly_coprime_quotients(&f1.mul(&g).mul(&h), &f2.mul(&g).mul(&h), &h));
        // f2·h over h² is no polynomial: nothing is shown.
        assert!(!certainly_coprime_quotients(&f1.mul(&h2), &f2.mul(&h), &h2));
        // The plain certificate sees the common h.
        assert!(!certainly_coprime(&f1.mul(&h), &f2.mul(&h)));
    }

    #[test]
    fn reduces_big_and_negative_integers() {
        let big: BigInt = BigInt::from(P) * BigInt::from(P) * 7 + 5;
        assert_eq!(reduce(&big), 5);
        assert_eq!(reduce(&BigInt::from(-3)), P - 3);
        assert_eq!(reduce(&(BigInt::from(1u8) << 64)), 8);
    }

    #[test]
    fn certifies_coprime_pairs_and_never_a_common_factor() {
        let f = "1 + alpha^2*v0^2 - 2*alpha*v0^2 + v0^2";
        let coprime = ["alpha^3*beta - 7*v0 + 2", "beta^5 + alpha*v0^3 - 11", "3", "v0^2*beta + alpha"];
        for a in coprime {
            assert!(certainly_coprime(&int(a), &int(f)), "{a}");
        }
        // A shared factor (in some of f's variables, or all of them) must never be certified.
        let shared = [
            format!("({f})*(alpha - beta)"),
            format!("({f})^2*beta + ({f})*v0"),
            "(alpha - v0)*(beta + 2)".to_string(),
        ];
        let g = "(alpha - v0)*(1 + beta^2)";
        for a in &shared[..2] {
            assert!(!certainly_coprime(&int(a), &int(f)), "{a}");
        }
        assert!(!certainly_coprime(&int(&shared[2]), &int(g)));
        // A factor in a variable f's leading coefficient depends on: beta*alpha + 1 vs beta.
        assert!(!certainly_coprime(&int("beta*(alpha + 3)"), &int("beta*alpha^2 + beta")));
    }

    use crate::ring::rational;
    use proptest::prelude::*;

    fn polynomial() -> impl Strategy<Value = crate::poly::Polynomial> {
        prop::collection::vec((prop::collection::vec(0u32..=3, 3), -5i64..=5), 1..=5).prop_map(|terms| {
            crate::poly::Polynomial::from_monomials(terms.into_iter().map(|(e, c)| {
                (["alpha", "beta", "v0"].iter().copied().zip(e).collect::<Vec<(&str, u32)>>(), rational(c, 1))
            }))
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, .. ProptestConfig::default() })]

        /// Never certifies a pair with a common factor; whatever it certifies has a constant GCD.
        #[test]
        fn certificate_agrees_with_the_gcd(a in polynomial(), b in polynomial(), c in polynomial()) {
            let i = |p: &crate::poly::Polynomial| IntPolynomial::from_polynomial(p).1;
            if !c.is_constant() && !(&a * &c).is_zero() && !(&b * &c).is_zero() {
                prop_assert!(!certainly_coprime(&i(&(&a * &c)), &i(&(&b * &c))));
            }
            if !a.is_zero() && !b.is_zero() && certainly_coprime(&i(&a), &i(&b)) {
                prop_assert!(crate::gcd::gcd(&a, &b).is_constant());
            }
        }

        /// Never says "does not divide" of a multiple; and says it of most non-multiples.
        #[test]
        fn non_divisibility_is_never_claimed_of_a_multiple(a in polynomial(), c in polynomial()) {
            let product = &a * &c;
            if !product.is_zero() && !c.is_constant() {
                prop_assert!(!certainly_not_divisible(&product, &c));
                prop_assert!(!certainly_not_divisible(&IntPolynomial::from_polynomial(&product).1, &c));
            }
            if !c.is_constant() && certainly_not_divisible(&a, &c) {
                prop_assert!(a.div_exact(&c).is_none());
            }
        }
    }

    #[test]
    fn image_multiplicities_follow_trial_division_in_order() {
        let (a, b) = (int("alpha - beta"), int("alpha*v0^2 + beta^2 + 1"));
        let p = a.mul(&a).mul(&a).mul(&b).mul(&b).mul(&int("v0 + 3"));
        // After alpha - beta and the quadratic are divided out, their product divides no more; a
        // factor free of p's first variable still counts (in its own), one not dividing is 0.
        let (ab, c, d) = (a.mul(&b), int("v0 + 3"), int("beta + 7"));
        let list: [&dyn Residues; 5] = [&a, &b, &ab, &c, &d];
        assert_eq!(image_multiplicities(&p, &list), Some(vec![3, 2, 0, 1, 0]));
        // The product first: it takes one of each.
        let list: [&dyn Residues; 3] = [&ab, &a, &b];
        assert_eq!(image_multiplicities(&p, &list), Some(vec![2, 1, 0]));
        // Counted in alpha, (alpha + 1)(beta + 2) leaves no beta + 2 for the image in beta.
        let (h, k) = (int("(alpha + 1)*(beta + 2)"), int("beta + 2"));
        let list: [&dyn Residues; 2] = [&h, &k];
        assert_eq!(image_multiplicities(&h.mul(&int("alpha - beta")), &list), Some(vec![1, 0]));
        // A constant has no variable to count in.
        assert_eq!(image_multiplicities(&p, &[&int("3") as &dyn Residues]), None);
    }
}
