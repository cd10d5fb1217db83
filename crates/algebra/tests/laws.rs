//! Algebraic laws on random inputs (proptest).

use proptest::prelude::*;
use std::collections::HashMap;
use twistcar_algebra::*;

const VARS: [&str; 3] = ["alpha", "beta", "v0"];

fn small_rational() -> impl Strategy<Value = Rational> {
    (-6i64..=6, 1i64..=4).prop_map(|(p, q)| rational(p, q))
}

fn polynomial(max_terms: usize, max_exp: u32) -> impl Strategy<Value = Polynomial> {
    prop::collection::vec((prop::collection::vec(0..=max_exp, 3), small_rational()), 0..=max_terms).prop_map(|terms| {
        Polynomial::from_monomials(
            terms.into_iter().map(|(e, c)| (VARS.iter().copied().zip(e).collect::<Vec<(&str, u32)>>(), c)),
        )
    })
}

fn nonzero_polynomial(max_terms: usize, max_exp: u32) -> impl Strategy<Value = Polynomial> {
    polynomial(max_terms, max_exp).prop_filter("nonzero", |p| !p.is_zero())
}

fn rational_function() -> impl Strategy<Value = RationalFunction> {
    (polynomial(4, 2), nonzero_polynomial(3, 2)).prop_map(|(n, d)| RationalFunction::new(n, d).unwrap())
}

fn point() -> impl Strategy<Value = HashMap<String, Rational>> {
    prop::collection::vec((-9i64..=9, 1i64..=5), 3)
        .prop_map(|v| VARS.iter().zip(v).map(|(n, (p, q))| (n.to_string(), rational(p, q))).collect())
}

/// Normalized up to a unit: coprime integer coefficients, positive leading coefficient.
fn normalized(p: &Polynomial) -> Polynomial {
    p.rational_primitive().1
}

fn is_lowest_terms(r: &RationalFunction) -> bool {
    gcd(r.numer(), r.denom()).is_constant() && normalized(r.denom()) == *r.denom()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]

    #[test]
    fn polynomial_ring_axioms(a in polynomial(5, 3), b in polynomial(5, 3), c in polynomial(4, 3)) {
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        prop_assert_eq!(&a + &b, &b + &a);
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
        prop_assert!((&a - &a).is_zero());
        prop_assert_eq!(&a * &Polynomial::one(), a.clone());
    }

    #[test]
    fn equal_polynomials_hash_alike(a in polynomial(5, 3), b in polynomial(5, 3)) {
        // The same value reached two ways.
        use std::hash::{BuildHasher, RandomState};
        let h = RandomState::new();
        let twice = &(&a + &b) - &b;
        prop_assert_eq!(&twice, &a);
        prop_assert_eq!(h.hash_one(&twice), h.hash_one(&a));
        let zero = &b - &b;
        prop_assert_eq!(h.hash_one(&zero), h.hash_one(Polynomial::zero()));
    }

    /// p = u · f with f's coefficients coprime integers and its leading one positive, also for
    /// coefficients of several words and contents that do not fit one.
    #[test]
    fn rational_primitive_splits_off_the_content(
        a in nonzero_polynomial(6, 3),
        words in prop::collection::vec(any::<u64>(), 0..3),
        numer in 1i64..=12,
        denom in 1i64..=12,
        big in any::<bool>(),
    ) {
        use num_bigint::BigInt;
        use num_integer::Integer;
        use num_traits::{One, Signed, Zero};
        let mut g = BigInt::from(numer);
        for w in &words {
            g = (g << 64) + BigInt::from(*w);
        }
        let scale = if big { BigInt::one() + (BigInt::one() << 70) } else { BigInt::one() };
        let content = Rational::new(g, BigInt::from(denom));
        let p = Polynomial::from_monomials(a.terms().enumerate().map(|(k, (m, c))| {
            let c = c * &content;
            (m, if k % 2 == 0 { c * Rational::from_integer(scale.clone()) } else { c })
        }));
        let (u, f) = p.rational_primitive();
        prop_assert_eq!(f.scale(&u), p.clone());
        prop_assert!(f.terms().all(|(_, c)| c.is_integer()));
        let content = f.terms().fold(BigInt::zero(), |acc, (_, c)| acc.gcd(c.numer()));
        prop_assert!(content.is_one());
        prop_assert!(f.terms().next().is_some_and(|(_, c)| c.is_positive()));
    }

    #[test]
    fn exact_division_inverts_multiplication(a in polynomial(5, 3), b in nonzero_polynomial(4, 2)) {
        prop_assert_eq!((&a * &b).div_exact(&b), Some(a.clone()));
    }

    /// Integer operands divide over ℤ (monomials packed in a machine word); a remainder is seen.
    #[test]
    fn exact_integer_division_inverts_multiplication(a in nonzero_polynomial(6, 3), b in nonzero_polynomial(4, 2)) {
        let (a, b) = (normalized(&a), normalized(&b));
        let p = &a * &b;
        prop_assert_eq!(p.div_exact(&b), Some(a.clone()));
        if !b.is_constant() {
            prop_assert_eq!((&p + &Polynomial::one()).div_exact(&b), None);
        }
    }

    /// By ±(x − r): the integer Horner path (integer coefficients, integer r) and the rational one.
    #[test]
    fn exact_division_by_a_linear_factor(a in nonzero_polynomial(6, 3), r in -3i64..=3, negate in any::<bool>(), var in 0usize..3) {
        let x = Polynomial::var(VARS[var]);
        let d = &x - &Polynomial::from_int(r);
        let d = if negate { d.neg() } else { d };
        for a in [a.clone(), normalized(&a)] {
            let p = &a * &d;
            prop_assert_eq!(p.div_exact(&d), Some(a.clone()));
            // Not divisible: p + 1 is 1 at x = r.
            prop_assert_eq!((&p + &Polynomial::one()).div_exact(&d), None);
        }
    }

    #[test]
    fn gcd_is_multiplicative_up_to_a_unit(a in nonzero_polynomial(4, 2), b in nonzero_polynomial(4, 2), c in nonzero_polynomial(3, 2)) {
        let lhs = gcd(&(&a * &c), &(&b * &c));
        let rhs = normalized(&(&c * &gcd(&a, &b)));
        prop_assert_eq!(lhs, rhs);
    }

    #[test]
    fn gcd_divides_both_and_cofactors_are_coprime(a in nonzero_polynomial(4, 3), b in nonzero_polynomial(4, 3)) {
        let g = gcd(&a, &b);
        let (qa, qb) = (a.div_exact(&g), b.div_exact(&g));
        prop_assert!(qa.is_some() && qb.is_some());
        prop_assert!(gcd(&qa.unwrap(), &qb.unwrap()).is_constant());
    }

    #[test]
    fn square_free_parts_multiply_back(a in nonzero_polynomial(3, 2), b in nonzero_polynomial(3, 2)) {
        let p = &(&a * &a) * &b;
        let (c, f) = square_free(&p);
        let mut prod = Polynomial::constant(c);
        for (q, e) in &f {
            prod = &prod * &q.pow(*e);
        }
        prop_assert_eq!(prod, p);
        for (q, _) in &f {
            prop_assert!(gcd(q, &q.derivative(&q.variables()[0])).is_constant(), "{} is not square-free", q);
        }
    }

    #[test]
    fn rational_function_results_are_in_lowest_terms(a in rational_function(), b in rational_function()) {
        prop_assert!(is_lowest_terms(&a.add(&b)));
        prop_assert!(is_lowest_terms(&a.sub(&b)));
        prop_assert!(is_lowest_terms(&a.mul(&b)));
        if let Ok(q) = a.checked_div(&b) {
            prop_assert!(is_lowest_terms(&q));
            prop_assert_eq!(q.mul(&b), a.clone());
        }
    }

    #[test]
    fn rational_function_field_axioms(a in rational_function(), b in rational_function(), c in rational_function()) {
        prop_assert_eq!(a.add(&b).add(&c), a.add(&b.add(&c)));
        prop_assert_eq!(a.mul(&b.add(&c)), a.mul(&b).add(&a.mul(&c)));
        if let Some(i) = a.inv() {
            prop_assert_eq!(a.mul(&i), RationalFunction::one());
        }
    }

    #[test]
    fn evaluation_is_a_homomorphism(a in rational_function(), b in rational_function(), x in point()) {
        let (ea, eb) = (a.eval_rational(&x), b.eval_rational(&x));
        prop_assume!(ea.is_ok() && eb.is_ok());
        let (ea, eb) = (ea.unwrap(), eb.unwrap());
        let ok = |r: &RationalFunction| r.eval_rational(&x);
        // Where the result's reduced denominator still vanishes the identity has no value to test.
        if let Ok(v) = ok(&a.add(&b)) { prop_assert_eq!(v, &ea + &eb); }
        if let Ok(v) = ok(&a.mul(&b)) { prop_assert_eq!(v, &ea * &eb); }
        if !Ring::is_zero(&eb) {
            if let Ok(v) = ok(&a.checked_div(&b).unwrap()) { prop_assert_eq!(v, &ea / &eb); }
        }
    }

    #[test]
    fn parse_of_print_is_identity(a in rational_function()) {
        let text = a.to_string();
        let back: RationalFunction = text.parse().map_err(|e| TestCaseError::fail(format!("{text}: {e}")))?;
        prop_assert_eq!(back, a);
    }
}

fn poisson() -> impl Strategy<Value = PoissonSeries<Rational>> {
    prop::collection::vec((0u32..=2, 0u32..=4, any::<bool>(), small_rational()), 0..=6).prop_map(|terms| {
        let mut s = PoissonSeries::zero();
        for (j, n, sin, c) in terms {
            s.add_term(PoissonKey::new(j, n, if sin { Trig::Sin } else { Trig::Cos }), c);
        }
        s
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, .. ProptestConfig::default() })]

    #[test]
    fn poisson_product_agrees_with_float_evaluation(a in poisson(), b in poisson(), t in -6.0f64..6.0) {
        let p = a.mul(&b);
        let (x, y, z) = (a.eval_f64(t), b.eval_f64(t), p.eval_f64(t));
        prop_assert!((x * y - z).abs() <= 1e-9 * (1.0 + z.abs()), "{} * {} != {}", x, y, z);
    }

    #[test]
    fn derivative_of_integral_is_identity(a in poisson()) {
        prop_assert_eq!(a.integrate().derivative(), a);
    }

    #[test]
    fn integral_of_derivative_is_f_minus_f0(a in poisson()) {
        let f0 = PoissonSeries::constant(a.at_zero());
        prop_assert_eq!(a.derivative().integrate(), a.sub(&f0));
    }

    #[test]
    fn integral_vanishes_at_zero(a in poisson()) {
        prop_assert!(Ring::is_zero(&a.integrate().at_zero()));
    }
}

fn eps_series(constant: bool) -> impl Strategy<Value = EpsSeries<Rational>> {
    (prop::collection::vec(small_rational(), 1..=6), 1usize..=7).prop_map(move |(mut c, n)| {
        if !constant {
            c[0] = rational(0, 1);
        }
        EpsSeries::new(c, n)
    })
}

proptest! {
    #[test]
    fn series_times_inverse_is_one(s in eps_series(true)) {
        prop_assume!(!Ring::is_zero(&s.coeff(0)));
        let one = EpsSeries::one().truncate(s.order());
        prop_assert_eq!(s.mul(&s.inverse().unwrap()), one);
    }

    #[test]
    fn sin_squared_plus_cos_squared_is_one(s in eps_series(false)) {
        let (si, co) = (s.sin().unwrap(), s.cos().unwrap());
        prop_assert_eq!(si.mul(&si).add(&co.mul(&co)), EpsSeries::one().truncate(s.order()));
    }

    #[test]
    fn cos_and_sin_together_are_cos_and_sin(s in eps_series(false)) {
        prop_assert_eq!(s.cos_sin().unwrap(), (s.cos().unwrap(), s.sin().unwrap()));
    }

    #[test]
    fn exp_turns_sums_into_products(a in eps_series(false), b in eps_series(false)) {
        let lhs = a.add(&b).exp().unwrap();
        let rhs = a.exp().unwrap().mul(&b.exp().unwrap());
        prop_assert_eq!(lhs, rhs);
    }

    #[test]
    fn a_square_is_the_product_with_itself(a in prop::collection::vec(poisson(), 0..=5), n in 0usize..=6) {
        let s = EpsSeries::new(a, n);
        prop_assert_eq!(s.square(), s.mul(&s));
    }

    // One set of sums for all the products: the sum of the products, over rationals and over
    // numbers on a base of denominator integers (whose sums raise to common denominators).
    #[test]
    fn a_sum_of_products_is_the_sum_of_the_products(pairs in prop::collection::vec((poisson(), poisson()), 0..=4)) {
        let refs: Vec<(&PoissonSeries<Rational>, &PoissonSeries<Rational>)> = pairs.iter().map(|(a, b)| (a, b)).collect();
        let summed = pairs.iter().fold(PoissonSeries::zero(), |acc, (a, b)| acc.add(&a.mul(b)));
        prop_assert_eq!(PoissonSeries::sum_of_products(&refs), summed.clone());
        let _base = NumberBase::enter();
        let over = |p: &PoissonSeries<Rational>| p.map(FactoredNumber::from_rational);
        let numbers: Vec<_> = pairs.iter().map(|(a, b)| (over(a), over(b))).collect();
        let refs: Vec<_> = numbers.iter().map(|(a, b)| (a, b)).collect();
        prop_assert_eq!(PoissonSeries::sum_of_products(&refs).map(FactoredNumber::to_rational), summed);
    }

    #[test]
    fn scaling_by_a_rational_trig_polynomial_is_the_product(a in poisson(), b in poisson()) {
        let over = |p: &PoissonSeries<Rational>| p.map(FactoredFraction::from_rational);
        let scaled = over(&a).scaled_by(&b);
        prop_assert!(scaled.sub(&over(&a).mul(&over(&b))).is_zero());
        prop_assert_eq!(a.scaled_by(&b), a.mul(&b));
    }

    #[test]
    fn series_over_poisson_coefficients_multiply_like_functions(
        a in prop::collection::vec(poisson(), 1..=3), b in prop::collection::vec(poisson(), 1..=3),
        t in -3.0f64..3.0, e in -0.5f64..0.5)
    {
        let (sa, sb) = (EpsSeries::new(a, 4), EpsSeries::new(b, 4));
        let p = sa.mul(&sb);
        let ev = |s: &EpsSeries<PoissonSeries<Rational>>| {
            s.coefficients().iter().enumerate().map(|(k, c)| c.eval_f64(t) * e.powi(k as i32)).sum::<f64>()
        };
        // Truncation: compare with the product of the truncated evaluations minus orders > 4.
        let full: f64 = {
            let mut acc = 0.0;
            for (i, x) in sa.coefficients().iter().enumerate() {
                for (j, y) in sb.coefficients().iter().enumerate() {
                    if i + j <= 4 { acc += x.eval_f64(t) * y.eval_f64(t) * e.powi((i + j) as i32); }
                }
            }
            acc
        };
        prop_assert!((ev(&p) - full).abs() <= 1e-9 * (1.0 + full.abs()));
    }
}

/// Denominators built from factors such as 1 − α (negative leading term) as well as random ones.
fn factored_input() -> impl Strategy<Value = RationalFunction> {
    let linear = prop::sample::select(vec!["1 - alpha", "alpha", "beta - 2", "1 + v0", "alpha - beta", "3 - 2*beta"]);
    (rational_function(), prop::collection::vec((linear, 1u32..=3), 0..=2)).prop_map(|(r, fs)| {
        let den: RationalFunction = fs
            .iter()
            .fold(RationalFunction::one(), |acc, (f, e)| acc.mul(&f.parse::<RationalFunction>().unwrap().pow(*e)));
        r.checked_div(&den).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, .. ProptestConfig::default() })]

    /// FactoredFraction is a faithful representation: its operations agree with RationalFunction's.
    #[test]
    fn factored_fraction_agrees_with_rational_function(a in factored_input(), b in factored_input()) {
        let (fa, fb) = (FactoredFraction::from_rational_function(&a), FactoredFraction::from_rational_function(&b));
        prop_assert_eq!(fa.to_rational_function(), a.clone());
        prop_assert_eq!(fa.add(&fb).to_rational_function(), a.add(&b));
        prop_assert_eq!(fa.add_reduced(&fb).to_rational_function(), a.add(&b));
        prop_assert_eq!(fa.mul(&fb).to_rational_function(), a.mul(&b));
        if !a.is_zero() {
            prop_assert_eq!(fa.inv().unwrap().to_rational_function(), a.inv().unwrap());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// Summed together (one common denominator, equal denominators first) or pairwise (closest
    /// denominators first), fractions give their sum: some items repeated (equal denominators), some zero, some cancelling, and their
    /// negations (a sum that vanishes).
    #[test]
    fn fractions_summed_together_are_their_sum(
        items in prop::collection::vec(factored_input(), 0..=7),
        repeats in prop::collection::vec(0usize..8, 0..=3),
        cancel in any::<bool>(),
    ) {
        let mut all: Vec<RationalFunction> = items.clone();
        all.extend(repeats.iter().filter_map(|&i| items.get(i).cloned()));
        if cancel {
            all.extend(items.iter().map(RationalFunction::neg));
        }
        let sum = all.iter().fold(RationalFunction::zero(), |acc, x| acc.add(x));
        let fractions: Vec<FactoredFraction> = all.iter().map(FactoredFraction::from_rational_function).collect();
        prop_assert_eq!(FactoredFraction::sum_all(fractions.clone()).to_rational_function(), sum.clone());
        // Pairwise, closest denominators first.
        prop_assert_eq!(FactoredFraction::sum_reduced(fractions.clone()).to_rational_function(), sum.clone());
        // Groups of different sizes summed each (largest first), in their order.
        let groups: Vec<Vec<FactoredFraction>> = (0..=fractions.len()).map(|n| fractions[..n].to_vec()).collect();
        let each: Vec<RationalFunction> =
            FactoredFraction::sum_each(groups.clone()).iter().map(FactoredFraction::to_rational_function).collect();
        let expected: Vec<RationalFunction> =
            groups.into_iter().map(|g| FactoredFraction::sum_all(g).to_rational_function()).collect();
        prop_assert_eq!(each, expected);
        // Over series: each key's, each order's coefficients summed together.
        let series: Vec<PoissonSeries<FactoredFraction>> = fractions
            .iter()
            .enumerate()
            .map(|(i, f)| PoissonSeries::term(PoissonKey::new(0, i as u32 % 3, Trig::Cos), f.clone()))
            .collect();
        let by_key = PoissonSeries::sum_all(series.clone());
        let folded = series.iter().fold(PoissonSeries::zero(), |acc, x| acc.add(x));
        prop_assert!(by_key.sub(&folded).is_empty());
        let eps: Vec<EpsSeries<FactoredFraction>> =
            fractions.iter().enumerate().map(|(i, f)| EpsSeries::new(vec![f.clone(); i % 3 + 1], 1)).collect();
        let by_order = EpsSeries::sum_all(eps.clone());
        let folded = eps.iter().fold(EpsSeries::new(vec![], 1), |acc, x| acc.add(x));
        // The sum of no series is the exact zero; of series through ε¹, a series through ε¹.
        prop_assert_eq!(by_order.order(), if eps.is_empty() { usize::MAX } else { 1 });
        prop_assert!(by_order.sub(&folded).coefficients().is_empty());
    }
}

/// Summed together, large fractions (past the parallel threshold, raised on all cores) give
/// their pairwise sum.
#[test]
fn large_fractions_summed_together_are_their_sum() {
    let fraction = |shift: i64| -> FactoredFraction {
        let text =
            format!("(1 + alpha + 2*beta - v0)^25 / ((alpha + {shift})^{}*(beta - v0 + {shift}))", shift % 3 + 1);
        FactoredFraction::from_rational_function(&text.parse().expect("parses"))
    };
    let items: Vec<FactoredFraction> = (1..8).map(fraction).chain([fraction(2), fraction(5)]).collect();
    let pairwise = items.iter().fold(FactoredFraction::zero(), |acc, x| acc.add(x));
    assert_eq!(FactoredFraction::sum_all(items).to_rational_function(), pairwise.to_rational_function());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, .. ProptestConfig::default() })]

    /// solve_linear solves ẏ = λ y + r exactly, resonant groups (d = 0) included, with three
    /// basis rates (products of exponentials add their multiples).
    #[test]
    fn solve_linear_solves_the_equation(
        a in poisson(), b in poisson(), ra in prop::array::uniform3(-1i16..=2), rb in prop::array::uniform3(0i16..=2),
        lambda in small_rational(), mu in prop::array::uniform3(small_rational()), resonant in any::<bool>()
    ) {
        let e = |r: Rate| PoissonSeries::<Rational>::term(PoissonKey::with_rate(0, 0, Trig::Cos, r), rational(1, 1));
        let (ra, rb) = (Rate::from_multiples(&ra).unwrap(), Rate::from_multiples(&rb).unwrap());
        let r = a.mul(&e(ra)).add(&b.mul(&e(rb))).mul(&e(ra));
        // Optionally make λ equal to one of the present rates.
        let lambda = if resonant { rate_value(ra.plus(ra), &mu) } else { lambda };
        let y = r.solve_linear(&lambda, &mu);
        let residual = y.derivative_with_rates(&mu).sub(&y.scale(&lambda)).sub(&r);
        prop_assert!(residual.is_empty(), "residual {}", residual);
    }
}

/// A level of a pairwise sum whose numerators pass the parallel threshold (8 numerators of
/// 3,276 terms) gives each pair's sum, in order, as one pair after another does.
#[test]
fn large_pairs_summed_on_all_cores_are_each_pairs_sum() {
    let fraction = |shift: i64| -> FactoredFraction {
        let text = format!("(1 + alpha + 2*beta - v0)^25 / ((alpha + {shift})*(beta - v0 + {shift}))");
        FactoredFraction::from_rational_function(&text.parse().expect("parses"))
    };
    let pairs: Vec<(FactoredFraction, FactoredFraction)> =
        (0..4).map(|k| (fraction(k + 1), fraction(-k - 2))).collect();
    let serial: Vec<RationalFunction> = pairs.iter().map(|(a, b)| a.add_reduced(b).to_rational_function()).collect();
    let split: Vec<RationalFunction> =
        FactoredFraction::add_reduced_pairs(pairs).iter().map(FactoredFraction::to_rational_function).collect();
    assert_eq!(split, serial);
}

/// Large fractions (sums with numerators of thousands of terms), tidied all at once on all
/// cores, are each one tidied, in order.
#[test]
fn large_fractions_tidied_on_all_cores_are_each_tidied() {
    let fraction = |shift: i64| -> FactoredFraction {
        let text = format!("(1 + alpha + 2*beta - v0)^25 / ((alpha + {shift})*(beta - v0 + {shift}))");
        FactoredFraction::from_rational_function(&text.parse().expect("parses"))
    };
    let items: Vec<FactoredFraction> = (1..9).map(|k| fraction(k).add(&fraction(k + 1))).collect();
    let refs: Vec<&FactoredFraction> = items.iter().collect();
    let each: Vec<RationalFunction> = items.iter().map(|x| x.tidy().to_rational_function()).collect();
    let all: Vec<RationalFunction> =
        FactoredFraction::tidy_all(&refs).iter().map(FactoredFraction::to_rational_function).collect();
    assert_eq!(all, each);
}
