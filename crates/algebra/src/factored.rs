//! Rational functions whose denominators are products of powers of registered factors.
//!
//! In perturbation expansions every denominator is a product of a few known factors (such as
//! 1 − α, α, β), so sums need no GCD: raise both operands to common factor exponents and add
//! numerators. [`FactoredFraction`] does that over a process-wide factor base, with integer
//! numerators and one rational content, so that no operation normalizes a rational; it converts
//! to a canonical [`RationalFunction`] when the computation is done.

use crate::display::display_factors;
use crate::intpoly::IntPolynomial;
use crate::modular::Residues;
use crate::parallel::join;
use crate::poly::Polynomial;
use crate::raised_sum::{raised_sum, RaisedPart};
use crate::ratfun::RationalFunction;
use crate::ring::{Field, Rational, Ring, ToF64};
use num_bigint::BigInt;
use num_traits::One;
use rustc_hash::FxHashMap;
use std::sync::{Mutex, OnceLock, RwLock};

/// A registered factor: primitive integer polynomial, and the root if it is linear in one variable.
struct Factor {
    poly: Polynomial,
    int: IntPolynomial,
    root: Option<(String, Rational)>,
}

struct FactorBase {
    factors: Vec<Factor>,
    powers: FxHashMap<(usize, u32), IntPolynomial>,
    /// Whole denominators multiplied out, by their factor lists (a series' coefficients share a
    /// few: printing the sleigh's order 5 multiplied each one out again per coefficient).
    products: FxHashMap<Vec<(usize, u32)>, IntPolynomial>,
}

/// Terms of the denominators kept multiplied out, at most (about 64 MB; the map is emptied
/// when full): a count of entries would not bound them, one can have a hundred thousand terms.
const PRODUCT_TERMS_KEPT: usize = 1 << 20;

fn base() -> &'static RwLock<FactorBase> {
    static BASE: OnceLock<RwLock<FactorBase>> = OnceLock::new();
    BASE.get_or_init(|| {
        RwLock::new(FactorBase { factors: Vec::new(), powers: FxHashMap::default(), products: FxHashMap::default() })
    })
}

/// The id of a normalized factor, registering it if new.
fn factor_id(f: &Polynomial) -> usize {
    if let Some(i) = base().read().expect("lock").factors.iter().position(|g| g.poly == *f) {
        return i;
    }
    let mut b = base().write().expect("lock");
    if let Some(i) = b.factors.iter().position(|g| g.poly == *f) {
        return i;
    }
    // The integer form must be f itself: a primitive f with a negative leading term (1 − α) has
    // content −1, and dropping it would flip the sign of every odd power of the factor.
    let (c, int) = IntPolynomial::from_polynomial(f);
    let int = if c < Rational::from_integer(0.into()) { int.scale(&BigInt::from(-1)) } else { int };
    let root = f.variables().iter().find(|v| f.degree_in(v) == 1).and_then(|v| {
        let c = f.coefficients_in(v);
        match (c[1].as_constant(), c[0].as_constant()) {
            (Some(a), Some(b)) => Some((v.clone(), -b / a)),
            _ => None,
        }
    });
    crate::known_factors::register(f);
    b.factors.push(Factor { poly: f.clone(), int, root });
    b.factors.len() - 1
}

fn factor_power(i: usize, e: u32) -> IntPolynomial {
    if let Some(p) = base().read().expect("lock").powers.get(&(i, e)) {
        return p.clone();
    }
    let f = base().read().expect("lock").factors[i].int.clone();
    let mut p = f.clone();
    for _ in 1..e {
        p = p.mul(&f);
    }
    base().write().expect("lock").powers.insert((i, e), p.clone());
    p
}

/// From this many terms on, a numerator is raised by a factor's power one factor at a time.
const RAISED_STEP_BY_STEP_TERMS: usize = 1024;

/// p · Π f_i^(m_i) for registered factors i. A large p is multiplied by each factor m times
/// rather than by the power or by the whole product: the products coalesce, so a step's result
/// grows far less than the factor's size (the sleigh's order 5: 570,000 terms times a 20-term
/// factor's cube of 508 terms, 2.1 s, where three steps grow 1.3× each; a 17,000-term sum times
/// a cofactor of 54,000 terms, 3.7 s), and |p| · |f| per step is what the products cost.
/// Monomial factors and small p take the cached power in one product.
fn raised_by(p: IntPolynomial, powers: &[(usize, u32)]) -> IntPolynomial {
    if p.is_zero() {
        return p;
    }
    let factors: Vec<(usize, IntPolynomial, u32)> = {
        let b = base().read().expect("lock");
        powers.iter().filter(|(_, m)| *m > 0).map(|&(i, m)| (i, b.factors[i].int.clone(), m)).collect()
    };
    let mut order: Vec<&(usize, IntPolynomial, u32)> = factors.iter().collect();
    // The larger factors first, while the numerator is smallest.
    order.sort_by_key(|(_, f, _)| std::cmp::Reverse(f.terms.len()));
    let mut p = p;
    for &(i, ref f, m) in order {
        if f.terms.len() == 1 || p.terms.len() < RAISED_STEP_BY_STEP_TERMS {
            p = p.mul(&factor_power(i, m));
        } else {
            for _ in 0..m {
                p = p.mul(f);
            }
        }
    }
    p
}

/// Numerator terms (of a sum's operands, or of the fractions to tidy) from which work is spread
/// over the cores: a thread costs tens of microseconds, a product of 20,000 terms milliseconds.
const PARALLEL_TERMS: usize = 20_000;

/// f of each item, in order: on all cores ([`crate::parallel::map_on_all_cores`]) where the
/// sizes add up to [`PARALLEL_TERMS`] or more.
fn on_cores_if_large<T: Sync, R: Send>(items: &[T], size: impl Fn(&T) -> usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    if items.len() < 2 || items.iter().map(size).sum::<usize>() < PARALLEL_TERMS {
        return items.iter().map(f).collect();
    }
    crate::parallel::map_on_all_cores(items, f)
}

/// content · num / Π factor(i)^e, with (i, e) sorted by i and e > 0.
#[derive(Clone, Debug)]
pub struct FactoredFraction {
    content: Rational,
    num: IntPolynomial,
    den: Vec<(usize, u32)>,
    /// Set by [`FactoredFraction::tidy`]: no denominator factor divides the numerator.
    tidy: bool,
}

impl FactoredFraction {
    fn make(content: Rational, num: IntPolynomial, den: Vec<(usize, u32)>) -> Self {
        if num.is_zero() || Ring::is_zero(&content) {
            return <Self as Ring>::zero();
        }
        Self { content, num, den, tidy: false }
    }

    /// The same value with every denominator factor that divides the numerator cancelled, and
    /// the numerator's integer content moved into the rational content.
    pub fn tidy(&self) -> Self {
        if self.num.is_zero() || self.tidy {
            return self.clone();
        }
        let mut num = self.num.clone();
        let mut den = self.den.clone();
        // The numerator's residues, taken again only after a division changed it.
        let mut image = None;
        for slot in den.iter_mut() {
            let (i, mut e) = *slot;
            let (int, root) = {
                let b = base().read().expect("lock");
                (b.factors[i].int.clone(), b.factors[i].root.clone())
            };
            while e > 0 {
                // A root at 0 is read off the terms; any other by one value mod P first (the exact
                // substitution took 4 % of the sleigh's order 5 over numerators of millions of
                // terms); where that value is 0 the images and the division below decide.
                if let Some((v, r)) = &root {
                    let certainly_not_a_root = if r.is_zero() {
                        !num.vanishes_at(v, r)
                    } else {
                        crate::modular::certainly_nonzero_at(&num, v, r)
                    };
                    if certainly_not_a_root {
                        break;
                    }
                }
                let residues = image.get_or_insert_with(|| num.residues());
                if residues.as_ref().is_some_and(|p| crate::modular::certainly_not_divided(p, &int)) {
                    break;
                }
                match num.div_exact(&int) {
                    Some(q) => {
                        image = None;
                        num = q;
                        e -= 1;
                    }
                    None => break,
                }
            }
            slot.1 = e;
        }
        den.retain(|(_, e)| *e > 0);
        let g = num.content();
        let mut content = self.content.clone();
        if !g.is_one() {
            num = num.div_scalar(&g);
            content = crate::rational_ops::mul(&content, &Rational::from_integer(g));
        }
        let mut out = Self::make(content, num, den);
        out.tidy = true;
        out
    }

    /// Each one's [`Self::tidy`], in order (on all cores where the numerators are large).
    pub fn tidy_all(items: &[&Self]) -> Vec<Self> {
        on_cores_if_large(items, |x| x.num.terms.len(), |x| x.tidy())
    }

    /// A polynomial.
    pub fn from_polynomial(p: Polynomial) -> Self {
        let (c, num) = IntPolynomial::from_polynomial(&p);
        Self::make(c, num, vec![])
    }

    /// From a rational function: its denominator's factors join the base.
    pub fn from_rational_function(r: &RationalFunction) -> Self {
        let (c, fs) = display_factors(r.denom());
        let den: Vec<(usize, u32)> = fs.iter().map(|(f, e)| (factor_id(f), *e)).collect();
        let mut s = Self::from_polynomial(r.numer().clone());
        s.content /= c;
        s.den = merge(den);
        s.tidy()
    }

    /// Its value where it is a nonzero number (no denominator, a constant numerator).
    fn as_number(&self) -> Option<Rational> {
        match self.num.terms.as_slice() {
            [(e, c)] if self.den.is_empty() && e.iter().all(|x| *x == 0) => {
                Some(crate::rational_ops::mul(&self.content, &Rational::from_integer(c.clone())))
            }
            _ => None,
        }
    }

    fn den_int(&self) -> IntPolynomial {
        if self.den.len() < 2 {
            return self.den_multiplied();
        }
        if let Some(p) = base().read().expect("lock").products.get(&self.den) {
            return p.clone();
        }
        let p = self.den_multiplied();
        let mut b = base().write().expect("lock");
        if p.terms.len() <= PRODUCT_TERMS_KEPT {
            let kept: usize = b.products.values().map(|q| q.terms.len()).sum();
            if kept + p.terms.len() > PRODUCT_TERMS_KEPT {
                b.products.clear();
            }
            b.products.insert(self.den.clone(), p.clone());
        }
        p
    }

    fn den_multiplied(&self) -> IntPolynomial {
        let mut acc: Option<IntPolynomial> = None;
        for (i, e) in &self.den {
            let p = factor_power(*i, *e);
            acc = Some(match acc {
                None => p,
                Some(a) => a.mul(&p),
            });
        }
        acc.unwrap_or_else(|| IntPolynomial::from_polynomial(&Polynomial::one()).1)
    }

    /// The canonical rational function.
    pub fn to_rational_function(&self) -> RationalFunction {
        let t = self.tidy();
        let den = t.den_int().to_polynomial(&<Rational as Ring>::one());
        let num = t.num.to_polynomial(&t.content);
        // Factors linear in a variable with constant coefficients are irreducible; tidy found
        // none of them dividing the numerator, so numerator and denominator are coprime; and a
        // product of primitive factors is primitive (Gauss), so only the sign is left to fix.
        // Other factors: numerator and denominator are coprime exactly when the numerator is
        // coprime to each factor, and a GCD with one small factor is far cheaper than with the
        // whole denominator.
        let b = base().read().expect("lock");
        let others: Vec<Polynomial> = t
            .den
            .iter()
            .filter(|(i, _)| b.factors[*i].root.is_none())
            .map(|(i, _)| b.factors[*i].poly.clone())
            .collect();
        drop(b);
        // A univariate image mod a prime usually certifies coprimality in microseconds; the
        // exact GCD decides the rest.
        let image = t.num.residues();
        let coprime = |f: &Polynomial| {
            image
                .as_ref()
                .is_some_and(|a| crate::modular::certainly_coprime_to(a, &IntPolynomial::from_polynomial(f).1))
                || crate::gcd::gcd(&num, f).is_constant()
        };
        if others.iter().all(coprime) {
            if den.leading_coefficient() < <Rational as Ring>::zero() {
                return RationalFunction::from_normalized_parts(num.neg(), den.neg());
            }
            return RationalFunction::from_normalized_parts(num, den);
        }
        RationalFunction::new(num, den).expect("nonzero denominator")
    }
}

fn merge(mut den: Vec<(usize, u32)>) -> Vec<(usize, u32)> {
    den.sort();
    let mut out: Vec<(usize, u32)> = Vec::new();
    for (i, e) in den {
        match out.last_mut() {
            Some((j, f)) if *j == i => *f += e,
            _ => out.push((i, e)),
        }
    }
    out
}

/// Disjoint pairs of the items, closest denominators first (greedy): the distance of two is Σ
/// over the factors of |exponent difference| × the factor's number of terms, ties to the
/// smaller numerators. An odd item out is left.
fn closest_pairs(items: &[FactoredFraction]) -> Vec<(usize, usize)> {
    let size: FxHashMap<usize, usize> = {
        let b = base().read().expect("lock");
        items.iter().flat_map(|x| &x.den).map(|&(i, _)| (i, b.factors[i].int.terms.len())).collect()
    };
    let distance = |x: &FactoredFraction, y: &FactoredFraction| -> usize {
        let exp = |d: &[(usize, u32)], i: usize| d.iter().find(|(j, _)| *j == i).map_or(0, |(_, e)| *e);
        let mut all: Vec<usize> = x.den.iter().chain(&y.den).map(|(i, _)| *i).collect();
        all.sort();
        all.dedup();
        all.iter().map(|&i| exp(&x.den, i).abs_diff(exp(&y.den, i)) as usize * size[&i]).sum()
    };
    let mut candidates = Vec::with_capacity(items.len() * items.len() / 2);
    for a in 0..items.len() {
        for b in a + 1..items.len() {
            let terms = items[a].num.terms.len() + items[b].num.terms.len();
            candidates.push((distance(&items[a], &items[b]), terms, a, b));
        }
    }
    candidates.sort_unstable();
    let mut used = vec![false; items.len()];
    let mut pairs = Vec::with_capacity(items.len() / 2);
    for (_, _, a, b) in candidates {
        if !used[a] && !used[b] {
            used[a] = true;
            used[b] = true;
            pairs.push((a, b));
        }
    }
    pairs
}

impl PartialEq for FactoredFraction {
    fn eq(&self, other: &Self) -> bool {
        self.sub(other).is_zero()
    }
}

/// (a, b) integers with a/b = x (b > 0).
fn parts(x: &Rational) -> (BigInt, BigInt) {
    (x.numer().clone(), x.denom().clone())
}

impl FactoredFraction {
    /// Σ x.num · (content numerator · l / content denominator) · (the factors of `den` x's
    /// denominator lacks), the numerator of the items' sum over `den` and 1/l, in one dense
    /// raised sum (raised_sum.rs) where it fits; None otherwise.
    fn raised_over(items: &[&Self], den: &[(usize, u32)], l: &BigInt) -> Option<IntPolynomial> {
        let factors: Vec<IntPolynomial> = {
            let b = base().read().expect("lock");
            den.iter().map(|&(i, _)| b.factors[i].int.clone()).collect()
        };
        let parts: Vec<RaisedPart<'_>> = items
            .iter()
            .map(|x| {
                let exp = |i: usize| x.den.iter().find(|(j, _)| *j == i).map_or(0, |(_, e)| *e);
                RaisedPart {
                    poly: &x.num,
                    scale: x.content.numer() * (l / x.content.denom()),
                    missing: den
                        .iter()
                        .enumerate()
                        .filter(|(_, &(i, m))| m > exp(i))
                        .map(|(k, &(i, m))| (k, m - exp(i)))
                        .collect(),
                }
            })
            .collect();
        let refs: Vec<&IntPolynomial> = factors.iter().collect();
        raised_sum(&parts, &refs)
    }
}

impl Ring for FactoredFraction {
    fn zero() -> Self {
        Self { content: <Rational as Ring>::zero(), num: IntPolynomial::zero(), den: vec![], tidy: true }
    }
    fn one() -> Self {
        Self::from_polynomial(Polynomial::one())
    }
    fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn from_rational(q: &Rational) -> Self {
        Self::from_polynomial(Polynomial::constant(q.clone()))
    }
    fn add(&self, o: &Self) -> Self {
        if o.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return o.clone();
        }
        // ca·A + cb·B = (pa·(L/qa)·A + pb·(L/qb)·B) / L with L = lcm(qa, qb).
        let l = crate::rational_ops::lcm(self.content.denom(), o.content.denom());
        // Common factor exponents: the maximum of each factor's; each numerator times the
        // factors its denominator lacks (seconds each at the full series' order 5).
        let (a, b, den) = if self.den != o.den {
            let mut all: Vec<usize> = self.den.iter().chain(&o.den).map(|(i, _)| *i).collect();
            all.sort();
            all.dedup();
            let exp = |d: &[(usize, u32)], i: usize| d.iter().find(|(j, _)| *j == i).map_or(0, |(_, e)| *e);
            let den: Vec<(usize, u32)> = all.iter().map(|&i| (i, exp(&self.den, i).max(exp(&o.den, i)))).collect();
            if let Some(num) = Self::raised_over(&[self, o], &den, &l) {
                return Self::make(Rational::new_raw(BigInt::one(), l), num, den);
            }
            let cofactor = |x: &Self| {
                let missing: Vec<(usize, u32)> = den.iter().map(|&(i, m)| (i, m - exp(&x.den, i))).collect();
                raised_by(x.num.clone(), &missing)
            };
            // Two threads only where both sides multiply and neither is far the smaller: else
            // the large product, started while the other thread still held its core, would
            // run alone where its slices could take both cores (`sliced_product`).
            let raised = |x: &Self| den.iter().any(|&(i, m)| m > exp(&x.den, i));
            let (na, nb) = (self.num.terms.len(), o.num.terms.len());
            let (a, b) = if raised(self) && raised(o) && na + nb >= PARALLEL_TERMS && 8 * na.min(nb) >= na.max(nb) {
                join(|| cofactor(self), || cofactor(o))
            } else {
                (cofactor(self), cofactor(o))
            };
            (a, b, den)
        } else {
            (self.num.clone(), o.num.clone(), self.den.clone())
        };
        let ((pa, qa), (pb, qb)) = (parts(&self.content), parts(&o.content));
        let (ka, kb) = (&pa * (&l / &qa), &pb * (&l / &qb));
        let num = IntPolynomial::lincomb(&ka, &a, &kb, &b);
        // 1/L is in lowest terms with L > 0 (denominators are positive): no gcd to run (a
        // binary gcd of 1 and a long L costs a shift per bit).
        debug_assert!(l.sign() == num_bigint::Sign::Plus);
        Self::make(Rational::new_raw(BigInt::one(), l), num, den)
    }
    const SUMS_TOGETHER: bool = true;
    /// One common denominator for all the items (each factor at its largest exponent, the
    /// contents' least common multiple), the numerators raised to it and summed in one dense
    /// sum where it fits (raised_sum.rs); else items of equal denominators add first, and each
    /// such group's numerator is raised once, by the product of the factors it lacks. The result is
    /// the one the pairwise sum gives (the same numerator over the same denominator) whenever
    /// no partial sum of that vanishes.
    fn sum_all(items: Vec<Self>) -> Self {
        let mut items: Vec<Self> = items.into_iter().filter(|x| !x.is_zero()).collect();
        if items.len() <= 2 {
            let mut items = items.into_iter();
            let first = items.next().unwrap_or_else(Self::zero);
            return items.fold(first, |acc, x| acc.add(&x));
        }
        let mut den: Vec<(usize, u32)> = Vec::new();
        for x in &items {
            for &(i, e) in &x.den {
                match den.iter_mut().find(|(j, _)| *j == i) {
                    Some(slot) => slot.1 = slot.1.max(e),
                    None => den.push((i, e)),
                }
            }
        }
        den.sort();
        let l = items.iter().fold(BigInt::one(), |l, x| crate::rational_ops::lcm(&l, x.content.denom()));
        items.sort_by(|a, b| a.den.cmp(&b.den));
        let all: Vec<&Self> = items.iter().collect();
        if let Some(num) = Self::raised_over(&all, &den, &l) {
            return Self::make(Rational::new_raw(BigInt::one(), l), num, den);
        }
        let groups: Vec<&[Self]> = items.chunk_by(|a, b| a.den == b.den).collect();
        let raised = on_cores_if_large(
            &groups,
            |g| g.iter().map(|x| x.num.terms.len()).sum(),
            |group| {
                let scaled: Vec<(BigInt, &IntPolynomial)> =
                    group.iter().map(|x| (x.content.numer() * (&l / x.content.denom()), &x.num)).collect();
                let exp = |i: usize| group[0].den.iter().find(|(j, _)| *j == i).map_or(0, |(_, e)| *e);
                let missing: Vec<(usize, u32)> = den.iter().map(|&(i, m)| (i, m - exp(i))).collect();
                raised_by(IntPolynomial::sum_scaled(&scaled), &missing)
            },
        );
        let one = BigInt::one();
        let parts: Vec<(BigInt, &IntPolynomial)> = raised.iter().map(|p| (one.clone(), p)).collect();
        Self::make(Rational::new_raw(BigInt::one(), l), IntPolynomial::sum_scaled(&parts), den)
    }
    /// The groups' sums on the cores where they are large, the largest first (a series' keys'
    /// sums differ in size by orders of magnitude).
    fn sum_each(groups: Vec<Vec<Self>>) -> Vec<Self> {
        let sizes: Vec<usize> = groups.iter().map(|g| g.iter().map(|x| x.num.terms.len()).sum()).collect();
        let mut order: Vec<usize> = (0..groups.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(sizes[i]));
        let mut groups: Vec<Option<Vec<Self>>> = groups.into_iter().map(Some).collect();
        // Each group taken out of its slot by the thread that sums it.
        let largest_first: Vec<(usize, Mutex<Option<Vec<Self>>>)> =
            order.iter().map(|&i| (sizes[i], Mutex::new(groups[i].take()))).collect();
        let sums = on_cores_if_large(
            &largest_first,
            |(size, _)| *size,
            |(_, g)| Self::sum_all(g.lock().unwrap_or_else(|e| e.into_inner()).take().unwrap_or_default()),
        );
        let mut out: Vec<Option<Self>> = (0..order.len()).map(|_| None).collect();
        for (i, sum) in order.into_iter().zip(sums) {
            out[i] = Some(sum);
        }
        out.into_iter().flatten().collect()
    }
    /// The items tidied, then summed level by level, each level pairing first the items whose
    /// denominators differ least (each factor's exponent difference times its size): items that
    /// share a factor the total lacks meet before a common denominator spreads it over the other
    /// partial sums. (The sleigh's order-5 angle constant: pairs of 200,000-term numerators raised
    /// to one of a million terms, 50 s each, in the order the series' keys came.)
    fn sum_reduced(items: Vec<Self>) -> Self {
        let nonzero: Vec<&Self> = items.iter().filter(|x| !x.is_zero()).collect();
        let mut level = Self::tidy_all(&nonzero);
        drop(items);
        while level.len() > 1 {
            let pairs = closest_pairs(&level);
            let mut slots: Vec<Option<Self>> = level.into_iter().map(Some).collect();
            let pairs: Vec<(Self, Self)> =
                pairs.iter().filter_map(|&(a, b)| Some((slots[a].take()?, slots[b].take()?))).collect();
            level = Self::add_reduced_pairs(pairs);
            level.extend(slots.into_iter().flatten());
        }
        level.pop().unwrap_or_else(Self::zero)
    }
    fn add_reduced(&self, o: &Self) -> Self {
        self.add(o).tidy()
    }
    fn add_reduced_pairs(pairs: Vec<(Self, Self)>) -> Vec<Self> {
        on_cores_if_large(&pairs, |(a, b)| a.num.terms.len() + b.num.terms.len(), |(a, b)| a.add_reduced(b))
    }
    fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }
    fn mul(&self, o: &Self) -> Self {
        if self.is_zero() || o.is_zero() {
            return Self::zero();
        }
        // A number times a fraction: its content scaled, still tidy where it was (a product of
        // polynomials would copy the numerator and lose that).
        if let Some(k) = o.as_number() {
            return self.scale(&k);
        }
        if let Some(k) = self.as_number() {
            return o.scale(&k);
        }
        Self::make(
            crate::rational_ops::mul(&self.content, &o.content),
            self.num.mul(&o.num),
            merge(self.den.iter().chain(&o.den).copied().collect()),
        )
    }
    fn neg(&self) -> Self {
        Self { content: -&self.content, num: self.num.clone(), den: self.den.clone(), tidy: self.tidy }
    }
    fn scale(&self, q: &Rational) -> Self {
        if Ring::is_zero(q) {
            return Self::zero();
        }
        Self {
            content: crate::rational_ops::mul(&self.content, q),
            num: self.num.clone(),
            den: self.den.clone(),
            tidy: self.tidy,
        }
    }
}

impl Field for FactoredFraction {
    /// The numerator's factors join the base.
    fn inv(&self) -> Option<Self> {
        if self.num.is_zero() {
            return None;
        }
        let t = self.tidy();
        let numer = t.num.to_polynomial(&<Rational as Ring>::one());
        let (c, fs) = display_factors(&numer);
        let den: Vec<(usize, u32)> = fs.iter().map(|(f, e)| (factor_id(f), *e)).collect();
        let d = t.den_int();
        let content = (c * &t.content).recip();
        Some(Self::make(content, d, merge(den)).tidy())
    }
}

impl ToF64 for FactoredFraction {
    fn to_f64(&self) -> f64 {
        self.to_rational_function().to_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fraction(text: &str) -> FactoredFraction {
        FactoredFraction::from_rational_function(&text.parse().expect("parses"))
    }

    #[test]
    fn pairs_the_closest_denominators_first() {
        // 0 and 2 share (1 + a)^2, 1 and 3 share (b^2 + 4): they pair, whatever the order.
        let items = [
            fraction("1/(1 + a)^2"),
            fraction("a/(b^2 + 4)"),
            fraction("b/(1 + a)^2"),
            fraction("1/((b^2 + 4)*(1 + a))"),
            fraction("1/(b - 7)^3"),
        ];
        assert_eq!(closest_pairs(&items), vec![(0, 2), (1, 3)]);
        let sum = items.iter().fold(FactoredFraction::zero(), |acc, x| acc.add(x));
        assert_eq!(FactoredFraction::sum_reduced(items.to_vec()).to_rational_function(), sum.to_rational_function());
    }

    /// A number times a fraction (either side) is the product of the rational functions, and
    /// stays tidy; a polynomial that only looks small is not taken for a number.
    #[test]
    fn numbers_multiply_by_scaling() {
        let x = fraction("(a^2 - 3*b)/((1 + a)^2*(b^2 + 4))").tidy();
        for number in ["3/7", "-2", "5*a/a"] {
            let k = fraction(number);
            assert!(k.as_number().is_some(), "{number} is a number");
            let want = x.to_rational_function().mul(&k.to_rational_function());
            for product in [k.mul(&x), x.mul(&k)] {
                assert!(product.tidy, "{number}: still tidy");
                assert_eq!(product.to_rational_function(), want, "{number}");
            }
        }
        for not_a_number in ["a", "1/(1 + a)", "2*b^2"] {
            assert!(fraction(not_a_number).as_number().is_none(), "{not_a_number}");
        }
    }
}
