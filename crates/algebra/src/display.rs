//! The factorization the printers show: square-free parts, monomials pulled out, each part split
//! by its contents ([`display_factors`]), remembered per primitive part, and computed on all
//! cores ahead of printing by [`prepare_display_factors`].
//!
//! The form is fixed by the exact algorithm (snapshots and the paper-check compare printed
//! text); the shortcuts here (modular certificates, the cache) only ever skip work whose result
//! they have proved.

use crate::gcd::{content_and_primitive, merge_equal, square_free};
use crate::intpoly::IntPolynomial;
use crate::modular::certainly_coprime;
use crate::poly::Polynomial;
use crate::ratfun::RationalFunction;
use crate::ring::Rational;
use num_traits::{One, Signed, Zero};
use rustc_hash::FxHashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// A factorization good for printing: square-free parts, monomial factors pulled out, and each
/// part split further by contents in each variable. Factors are normalized to have a positive
/// constant term where they have one (`1 - alpha` rather than `alpha - 1`), the sign moving to
/// the constant.
pub fn display_factors(p: &Polynomial) -> (Rational, Vec<(Polynomial, u32)>) {
    let (k, factors) = &*shared_display_factors(p);
    (k.clone(), factors.clone())
}

type Factors = Arc<(Rational, Vec<(Polynomial, u32)>)>;

/// Remembered factorizations.
struct Cache {
    map: FxHashMap<Polynomial, Factors>,
    /// Terms of the keys, against the budget.
    terms: usize,
    /// Live [`PreparedDisplay`] guards: while any is, nothing is forgotten.
    sessions: usize,
}

fn cache() -> std::sync::MutexGuard<'static, Cache> {
    static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
    CACHE
        .get_or_init(|| Mutex::new(Cache { map: FxHashMap::default(), terms: 0, sessions: 0 }))
        .lock()
        .unwrap_or_else(|e| e.into_inner())
}

/// [`display_factors`] remembered: the printers ask for the same denominators over and over, and
/// [`prepare_display_factors`] computes numerators ahead on all cores.
pub(crate) fn shared_display_factors(p: &Polynomial) -> Factors {
    if let Some(found) = remembered(p) {
        return found;
    }
    // display_factors(u·f) = (u·k, F) where (k, F) = display_factors(f) for the primitive f, and
    // expansions print many multiples of one polynomial (cos and sin parts, harmonics).
    let (u, f) = p.primitive_part();
    if f.is_constant() {
        return Arc::new((u, vec![]));
    }
    if u.is_one() {
        // p is its own primitive part (and was not remembered).
        return factored_and_remembered(p);
    }
    let primitive = remembered(&f).unwrap_or_else(|| factored_and_remembered(&f));
    let found = Arc::new((u * &primitive.0, primitive.1.clone()));
    remember(p, &found);
    found
}

/// The display factors of a primitive `f`, its factors learned and itself remembered.
fn factored_and_remembered(f: &Polynomial) -> Factors {
    let found = Arc::new(display_factors_uncached(f));
    crate::known_factors::learn(found.1.iter().map(|(q, _)| q));
    remember(f, &found);
    found
}

fn remembered(p: &Polynomial) -> Option<Factors> {
    cache().map.get(p).cloned()
}

fn remember(p: &Polynomial, found: &Factors) {
    // Outside a prepared printing, a bounded memory of small polynomials (denominators).
    const CACHED_TERMS: usize = 4096;
    const CACHE_TERMS: usize = 1 << 20;
    let mut c = cache();
    if c.sessions == 0 {
        if p.len() > CACHED_TERMS {
            return;
        }
        if c.terms + p.len() > CACHE_TERMS {
            c.map.clear();
            c.terms = 0;
        }
    }
    c.terms += p.len();
    c.map.insert(p.clone(), found.clone());
}

/// Forgets every remembered factorization and the factors printing learned from them
/// (benchmarks measure the first printing).
pub fn clear_display_factors() {
    crate::known_factors::forget_learned();
    let mut c = cache();
    c.map.clear();
    c.terms = 0;
}

/// The display factorization of a primitive `p` (as [`Polynomial::rational_primitive`] leaves it).
fn display_factors_uncached(p: &Polynomial) -> (Rational, Vec<(Polynomial, u32)>) {
    if let Some((u, out)) = display_by_known_factors(p) {
        return normalized_display_factors(u, out);
    }
    let mut out: Vec<(Polynomial, u32)> = Vec::new();
    let (c, sf) = square_free(p);
    for (q, e) in sf {
        for part in split_by_contents(&q) {
            out.push((part, e));
        }
    }
    normalized_display_factors(c, out)
}

/// The display factorization (u, factors) of the primitive `f`, f = u · Π factorᵢ^eᵢ, where `f`
/// is a monomial times powers of known factors ([`crate::known_factors`]) times a rest, each
/// non-monomial part certified square-free with constant contents, all pairwise coprime. Then
/// the square-free part of multiplicity e is the monomials and parts of exponent e, and the
/// content splitting of that product separates parts by their variables: parts in the same
/// variables stay multiplied (their product's contents are constant), parts in different ones
/// are split (the content in a variable one lacks is that one). So the exact algorithm's result
/// is these groups; None: not shown, and the caller runs it.
fn display_by_known_factors(f: &Polynomial) -> Option<(Rational, Vec<(Polynomial, u32)>)> {
    if f.len() < 2 {
        return None;
    }
    let m = f.monomial_content();
    let rest = if m.is_constant() { f.clone() } else { f.div_exact(&m)? };
    // Most small polynomials are one display factor: certified, they need no search.
    let rest_certified = certainly_one_display_factor(&rest);
    let (mut parts, rest) = match rest_certified {
        true => (Vec::new(), rest),
        false => known_factor_powers(&rest)?,
    };
    if parts.is_empty() && !rest_certified {
        return None;
    }
    let found = parts.len();
    let (u, rest) = rest.primitive_part();
    if !rest.is_constant() {
        parts.push((rest.into_owned(), 1));
    }
    let certified = parts.iter().enumerate().all(|(i, (q, _))| {
        (i == found && rest_certified || certainly_one_display_factor(q))
            && parts[i + 1..].iter().all(|(r, _)| certainly_coprime(q, r))
    });
    if !certified {
        return None;
    }
    let mut out: Vec<(Polynomial, u32)> = m.variables().iter().map(|v| (Polynomial::var(v), m.degree_in(v))).collect();
    let mut groups: Vec<(Vec<&String>, u32, Polynomial)> = Vec::new();
    for (q, e) in &parts {
        let vars: Vec<&String> = q.variables().iter().filter(|v| q.degree_in(v) > 0).collect();
        match groups.iter_mut().find(|(w, g, _)| *w == vars && g == e) {
            Some(group) => group.2 = &group.2 * q,
            None => groups.push((vars, *e, q.clone())),
        }
    }
    out.extend(groups.into_iter().map(|(_, e, q)| (q, e)));
    Some((u, out))
}

/// The known factors ([`crate::known_factors`]) dividing `f` with their multiplicities, and the
/// quotient: the multiplicities are bounds from univariate images, confirmed by one exact
/// division by their product (a bound too high would leave a remainder). Trial divisions of a
/// large numerator by every candidate cost far more than its images. None: not shown.
fn known_factor_powers(f: &Polynomial) -> Option<(Vec<(Polynomial, u32)>, Polynomial)> {
    let known = crate::known_factors::known_factors();
    // A factor in a variable f lacks cannot divide it.
    let present: Vec<&String> = f.variables().iter().filter(|v| f.degree_in(v) > 0).collect();
    let candidates: Vec<&Polynomial> =
        known.iter().filter(|q| q.variables().iter().all(|v| q.degree_in(v) == 0 || present.contains(&v))).collect();
    let residues: Vec<&dyn crate::modular::Residues> = candidates.iter().map(|q| *q as _).collect();
    let bounds = crate::modular::image_multiplicities(f, &residues)?;
    let found: Vec<(Polynomial, u32)> =
        candidates.iter().zip(bounds).filter(|(_, m)| *m > 0).map(|(q, m)| ((*q).clone(), m)).collect();
    if found.is_empty() {
        return Some((found, f.clone()));
    }
    // In integers: the factors are primitive, and f is primitive, so its content is a unit.
    let int = |p: &Polynomial| IntPolynomial::from_polynomial(p);
    let mut product: Option<IntPolynomial> = None;
    for (q, m) in &found {
        let q = int(q).1;
        for _ in 0..*m {
            product = Some(match product {
                None => q.clone(),
                Some(p) => p.mul(&q),
            });
        }
    }
    let (content, f_int) = int(f);
    let quotient = f_int.div_exact(&product?)?;
    Some((found, quotient.to_polynomial(&content)))
}

/// True only if the primitive `f` is certainly its own whole display factorization: no monomial
/// factor, a constant content in every variable, and coprime to its derivative in its first
/// variable (so square-free in Yun's sense). The modular certificates (see [`crate::modular`])
/// cost a few univariate images where the exact GCDs of a large numerator cost milliseconds; a
/// "not shown" falls back to the exact path, so the printed factors never depend on it.
fn certainly_one_display_factor(f: &Polynomial) -> bool {
    let vars = f.variables();
    if f.len() < 2 || vars.is_empty() {
        return false;
    }
    for i in 0..vars.len() {
        if f.terms.iter().all(|(e, _)| e[i] > 0) {
            return false;
        }
    }
    if !contents_certainly_constant(f) {
        return false;
    }
    let df = f.derivative(&vars[0]);
    !df.is_zero() && certainly_coprime(f, &df)
}

/// True only if the content of `f` in each of its variables is certainly constant: some
/// coefficient is a constant, or the smallest is certified coprime to another, or to f with
/// the variable set to an integer (the content divides every coefficient, so it divides the
/// smallest and any integer combination of them, such as that value; the smallest few may share
/// a factor the content lacks, that combination rarely does).
fn contents_certainly_constant(f: &Polynomial) -> bool {
    f.variables().iter().enumerate().all(|(i, v)| {
        if some_coefficient_constant(f, i) {
            return true;
        }
        let mut coeffs: Vec<Polynomial> = f.coefficients_in(v).into_iter().filter(|c| !c.is_zero()).collect();
        coeffs.sort_by_key(Polynomial::len);
        if coeffs.len() < 2 {
            return false;
        }
        if coeffs[1..].iter().take(3).any(|other| certainly_coprime(other, &coeffs[0])) {
            return true;
        }
        // f at v = 1009 by its images mod P, never formed (formed in big integers it was a
        // quarter of printing's factoring in the torque's symbolic order 8).
        crate::modular::certainly_coprime_where(f, v, 1009, &coeffs[0])
    })
}

/// Whether a coefficient of `f` in its variable `i` is a constant, read off the exponents: the
/// coefficient of x_i^d is constant exactly when x_i^d itself is the only term of degree d in x_i.
fn some_coefficient_constant(f: &Polynomial, i: usize) -> bool {
    let degree = f.terms.iter().map(|(e, _)| e[i]).max().unwrap_or(0) as usize;
    // Per degree in x_i: (terms, whether x_i^d is one of them).
    let mut by_degree = vec![(0usize, false); degree + 1];
    for (e, _) in &f.terms {
        let slot = &mut by_degree[e[i] as usize];
        slot.0 += 1;
        slot.1 |= e.iter().enumerate().all(|(j, x)| j == i || *x == 0);
    }
    by_degree.iter().any(|&(terms, pure)| terms == 1 && pure)
}

/// Signs normalized (a positive constant term, else a positive first printed term), sorted.
fn normalized_display_factors(mut c: Rational, mut out: Vec<(Polynomial, u32)>) -> (Rational, Vec<(Polynomial, u32)>) {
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
    // The printed forms only where size and degree tie (printing a large factor costs).
    out.sort_by(|a, b| {
        let key = |f: &Polynomial| (f.len() > 1, f.total_degree());
        key(&a.0).cmp(&key(&b.0)).then_with(|| a.0.to_string().cmp(&b.0.to_string())).then(a.1.cmp(&b.1))
    });
    (c, merge_equal(out))
}

fn split_by_contents(q: &Polynomial) -> Vec<Polynomial> {
    split_by_contents_with(q, true)
}

/// The splitting; `certify` lets a certificate that every content is constant end it early (the
/// tests compare with it off).
fn split_by_contents_with(q: &Polynomial, certify: bool) -> Vec<Polynomial> {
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
            out.extend(split_by_contents_with(&rest.rational_primitive().1, certify));
            return out;
        }
    }
    if certify && contents_certainly_constant(q) {
        return vec![q.rational_primitive().1];
    }
    for v in q.variables() {
        let (c, pp) = content_and_primitive(q, v);
        if !c.is_constant() {
            let mut out = split_by_contents_with(&c, certify);
            out.extend(split_by_contents_with(&pp, certify));
            return out;
        }
    }
    vec![q.rational_primitive().1]
}

/// While alive, every factorization [`prepare_display_factors`] computed stays remembered; when
/// the last guard goes, the memory returns to its bounded size.
#[must_use = "the prepared factorizations are kept only while the guard lives"]
pub struct PreparedDisplay(());

impl Drop for PreparedDisplay {
    fn drop(&mut self) {
        let mut c = cache();
        c.sessions -= 1;
        if c.sessions == 0 {
            c.map.clear();
            c.terms = 0;
        }
    }
}

/// Computes the display factors of every numerator and denominator of `values` on all cores
/// and keeps them while the returned guard lives, so that printing the values meanwhile, in any
/// format, only formats: factoring is nearly all of a printer's work.
pub fn prepare_display_factors<'a>(values: impl IntoIterator<Item = &'a RationalFunction>) -> PreparedDisplay {
    cache().sessions += 1;
    let guard = PreparedDisplay(());
    // Each polynomial once (denominators repeat); monomials print without factoring.
    let mut seen = rustc_hash::FxHashSet::default();
    let (mut numerators, mut denominators) = (Vec::new(), Vec::new());
    for r in values {
        for (p, list) in [(r.numer(), &mut numerators), (r.denom(), &mut denominators)] {
            if p.len() > 1 && seen.insert(p) {
                list.push(p);
            }
        }
    }
    // Denominators smallest first (their factors, once known, make the larger ones cheap), then
    // numerators largest first; handed out one at a time, as the sizes differ by orders of
    // magnitude.
    denominators.sort_by_key(|p| p.len());
    numerators.sort_by_key(|p| std::cmp::Reverse(p.len()));
    let polys: Vec<&Polynomial> = denominators.into_iter().chain(numerators).collect();
    crate::parallel::map_on_all_cores(&polys, |p| {
        shared_display_factors(p);
    });
    guard
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ring::rational;
    use proptest::prelude::*;

    /// The display factors without certificates or memory.
    fn reference_display(p: &Polynomial) -> (Rational, Vec<(Polynomial, u32)>) {
        let (c, sf) = square_free(p);
        let out = sf
            .into_iter()
            .flat_map(|(q, e)| split_by_contents_with(&q, false).into_iter().map(move |f| (f, e)))
            .collect();
        normalized_display_factors(c, out)
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 60, .. ProptestConfig::default() })]

        /// Reading a constant coefficient off the exponents agrees with computing the
        /// coefficients, for products (whose coefficients rarely are constant) and sums.
        #[test]
        fn a_constant_coefficient_is_read_off_the_exponents(
            a in crate::gcd::tests::small_polynomial(),
            b in crate::gcd::tests::small_polynomial(),
            product in any::<bool>(),
        ) {
            let f = if product { &a * &b } else { &a + &b };
            for (i, v) in f.variables().iter().enumerate() {
                let want = f.coefficients_in(v).iter().any(|c| !c.is_zero() && c.is_constant());
                prop_assert_eq!(some_coefficient_constant(&f, i), want, "{} in {}", f, v);
            }
        }

        /// The printed factors of u·Π qᵢ^eᵢ, first asked and asked again (remembered, and as a
        /// multiple of a remembered one), are the reference's.
        #[test]
        fn display_factors_are_the_references(
            parts in prop::collection::vec((crate::gcd::tests::small_polynomial(), 1u32..=3), 1..=4),
            u in -7i64..=7,
        ) {
            let mut p = Polynomial::one();
            for (q, e) in &parts {
                p = &p * &q.pow(*e);
            }
            prop_assume!(!p.is_zero() && u != 0);
            let scaled = p.scale(&rational(u, 3));
            let want = reference_display(&p);
            prop_assert_eq!(display_factors(&p), want.clone());
            prop_assert_eq!(display_factors(&p), want.clone());
            let (k, f) = display_factors(&scaled);
            prop_assert_eq!((k, f), (want.0 * rational(u, 3), want.1));
        }

        /// A monomial times powers of factors printing knows already (in every variable, or
        /// free of one): the shortcut through the known factors gives the reference's factors,
        /// grouping the parts in the same variables as the content splitting does.
        #[test]
        fn known_factors_give_the_references_display(
            parts in prop::collection::vec((crate::gcd::tests::polynomial_free_of(0..6), 1u32..=3), 1..=4),
            monomial in prop::collection::vec(0u32..=2, 3),
        ) {
            let mut p = Polynomial::from_monomials([(vec![("alpha", monomial[0]), ("beta", monomial[1]), ("v0", monomial[2])], rational(1, 1))]);
            for (q, e) in &parts {
                p = &p * &q.pow(*e);
            }
            prop_assume!(!p.is_zero());
            let _guard = crate::known_factors::test_guard();
            crate::known_factors::learn(parts.iter().map(|(q, _)| q));
            let shortcut = display_by_known_factors(&p.rational_primitive().1);
            crate::known_factors::forget_learned();
            let want = reference_display(&p);
            if let Some((u, out)) = shortcut {
                prop_assert_eq!(normalized_display_factors(p.rational_primitive().0 * u, out), want);
            }
        }
    }

    /// The shortcut is taken where it should be: α β² (1 − β)² (α + β)(2 + α − β) times a large
    /// factor in all three variables, with 1 − β, α + β and 2 + α − β known, prints as the
    /// reference does: (α + β)(2 + α − β) as one factor, as the content in v0.
    #[test]
    fn known_factors_shortcut_is_taken() {
        let (a, b, v) = (Polynomial::var("alpha"), Polynomial::var("beta"), Polynomial::var("v0"));
        let one = Polynomial::one();
        let one_minus_beta = &one - &b;
        let a_plus_b = &a + &b;
        let two_a_minus_b = &(&a - &b) + &Polynomial::from_int(2);
        let big = &(&(&(&a * &a) * &v) + &(&(&b * &v) * &v)) + &(&(&a * &b) + &one);
        let p = &(&(&a * &b.pow(2)) * &one_minus_beta.pow(2)) * &(&(&a_plus_b * &two_a_minus_b) * &big);
        let _guard = crate::known_factors::test_guard();
        crate::known_factors::learn([&one_minus_beta, &a_plus_b, &two_a_minus_b]);
        let shortcut = display_by_known_factors(&p);
        crate::known_factors::forget_learned();
        let (u, out) = shortcut.expect("the known factors divide out and the rest is certified");
        let want = reference_display(&p);
        assert_eq!(want.1.len(), 5, "alpha, beta, 1 - beta, the product in alpha and beta, the large factor");
        assert_eq!(normalized_display_factors(u, out), want);
    }

    /// A denominator of an expansion: a large product of powers of known factors, one of them
    /// with a content certificate the smallest coefficients cannot give (they share v0²), and a
    /// known product of two others (larger, so tried after them, as trial division would). The
    /// shortcut finds them all without trial division and prints what the reference prints.
    #[test]
    fn products_of_known_factors_print_from_them() {
        let q = |t: &str| -> Polynomial { t.parse::<RationalFunction>().expect("parses").numer().clone() };
        let minus = q("alpha - beta");
        let plus = q("alpha + beta + 1");
        let quadratic = q("alpha^2*v0^2 - 2*alpha*v0^2 + beta^2 + v0^2");
        let quartic = q("alpha^4*v0^2 - 2*alpha^3*beta*v0^2 + alpha^2*beta^2*v0^2 - 2*alpha^3*v0^2 \
             + 4*alpha^2*beta*v0^2 - 2*alpha*beta^2*v0^2 + 4*alpha^2*beta^2 + alpha^2*v0^2 - 2*alpha*beta*v0^2 + beta^2*v0^2");
        assert!(certainly_one_display_factor(&quartic), "by f(v0 = 1009): its smallest coefficients share v0^2");
        let both = &minus * &plus;
        let p = &(&(&minus.pow(3) * &plus) * &quadratic.pow(2)) * &quartic.pow(2);
        assert!(p.len() >= crate::gcd::LARGE, "large: the old trial divisions gave up here");
        let _guard = crate::known_factors::test_guard();
        crate::known_factors::learn([&both, &minus, &plus, &quadratic, &quartic]);
        let shortcut = display_by_known_factors(&p);
        crate::known_factors::forget_learned();
        let (u, out) = shortcut.expect("the known factors divide out");
        assert_eq!(normalized_display_factors(u, out), reference_display(&p));
    }
}
