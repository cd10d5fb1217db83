//! Term-algebra speed on the sizes the expansions produce: polynomial products and GCDs in 3–4
//! variables of total degree 10–40, rational-function sums, and products of Poisson series with
//! hundreds of terms. `benches/sympy_baseline.py` times the same operations in SymPy.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::algebra::{gcd, rational, PoissonKey, PoissonSeries, Polynomial, Rational, RationalFunction, Ring, Trig};

fn p(s: &str) -> Polynomial {
    s.parse::<RationalFunction>().expect("valid").numer().clone()
}

/// The benchmark inputs; the same expressions appear in sympy_baseline.py.
pub struct Inputs {
    pub mul3: (Polynomial, Polynomial),
    pub mul4: (Polynomial, Polynomial),
    pub gcd3: (Polynomial, Polynomial),
    pub gcd4: (Polynomial, Polynomial),
    pub ratfun: (RationalFunction, RationalFunction),
}

fn inputs() -> Inputs {
    let f = p("(1 + alpha + beta + v0)^6");
    let g1 = p("(alpha - 2*beta + 3*v0 - 1)^4*(alpha*beta - v0 + 2)");
    let g2 = p("(beta + v0^2 - alpha + 5)^3*(alpha^2 + beta^2 + 1)");
    let f4 = p("(1 + alpha + beta + v0 + s)^5");
    let h1 = p("(alpha - beta + 2*s - 3)^5");
    let h2 = p("(v0 + s^2 - alpha*beta + 1)^3");
    Inputs {
        mul3: (p("(1 + alpha + 2*beta + 3*v0)^10"), p("(1 - alpha + beta - v0)^10")),
        mul4: (p("(1 + alpha + beta + v0 + s)^6"), p("(2 - alpha + beta - v0 + 3*s)^6")),
        gcd3: (&f * &g1, &f * &g2),
        gcd4: (&f4 * &h1, &f4 * &h2),
        ratfun: (
            "alpha*beta*(alpha + beta)/(2*(1 - alpha)^3*(alpha^2 + beta^2 + 1)) + v0/(alpha*beta^2)".parse().unwrap(),
            "(beta^2 + alpha)*(v0^2 + 1)/(4*(1 - alpha)^4*(beta^2 + 1)) - v0^2/((1 - alpha)*alpha^2)".parse().unwrap(),
        ),
    }
}

fn poisson(n: u32, seed: i64) -> PoissonSeries<Rational> {
    let mut s = PoissonSeries::zero();
    for j in 0..3 {
        for k in 0..n {
            let c = rational((k as i64 * 7 + j as i64 * 3 + seed) % 23 - 11, (k as i64 % 5) + 1);
            s.add_term(PoissonKey::new(j, k, Trig::Cos), c.clone());
            s.add_term(PoissonKey::new(j, k + 1, Trig::Sin), c * rational(1, 3));
        }
    }
    s
}

fn polynomials(c: &mut Criterion) {
    let i = inputs();
    eprintln!(
        "sizes: mul3 {}x{} terms, mul4 {}x{}, gcd3 {}/{} terms (deg {}), gcd4 {}/{} (deg {})",
        i.mul3.0.len(),
        i.mul3.1.len(),
        i.mul4.0.len(),
        i.mul4.1.len(),
        i.gcd3.0.len(),
        i.gcd3.1.len(),
        i.gcd3.0.total_degree(),
        i.gcd4.0.len(),
        i.gcd4.1.len(),
        i.gcd4.0.total_degree()
    );
    let mut g = c.benchmark_group("algebra");
    g.sample_size(20);
    g.bench_function("mul_3var_deg10x10", |b| b.iter(|| black_box(&i.mul3.0 * &i.mul3.1)));
    g.bench_function("mul_4var_deg6x6", |b| b.iter(|| black_box(&i.mul4.0 * &i.mul4.1)));
    g.bench_function("gcd_3var_deg11", |b| b.iter(|| black_box(gcd(&i.gcd3.0, &i.gcd3.1))));
    g.bench_function("gcd_4var_deg10", |b| b.iter(|| black_box(gcd(&i.gcd4.0, &i.gcd4.1))));
    g.bench_function("ratfun_add", |b| b.iter(|| black_box(i.ratfun.0.add(&i.ratfun.1))));
    g.bench_function("ratfun_mul", |b| b.iter(|| black_box(i.ratfun.0.mul(&i.ratfun.1))));
    let (a, bb) = (poisson(50, 1), poisson(50, 4));
    eprintln!("poisson sizes: {} x {} terms", a.len(), bb.len());
    g.bench_function("poisson_mul_300x300", |b| b.iter(|| black_box(a.mul(&bb))));
    g.finish();
}

criterion_group!(benches, polynomials);
criterion_main!(benches);
