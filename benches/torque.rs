//! The steady torque expansion with symbolic α, β, v0 at orders 2–6, and the full one (with the
//! transients) at orders 2–3, the full one at one parameter point (exact constants) at orders
//! 3, 5, 8, beside the reduction it starts from (baseline in the same run).
//! `benches/sympy_torque.py` times the steady expansion in SymPy.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::algebra::rational;
use twistcar::model::reduce;
use twistcar::perturb::{expand_torque, expand_torque_at, Configuration, TorqueMode};

fn torque(c: &mut Criterion) {
    let r = reduce(&twistcar::shipped::twistcar()).unwrap();
    let mut g = c.benchmark_group("torque");
    g.sample_size(10);
    g.bench_function("baseline_reduce_table1", |b| {
        let m = twistcar::shipped::twistcar();
        b.iter(|| black_box(reduce(&m).unwrap()))
    });
    let run = |mode: TorqueMode, n: usize| expand_torque(&r, Configuration::Zero, mode, n, &mut |_, _| {}).unwrap();
    for n in [2usize, 3, 4, 5, 6] {
        g.bench_function(format!("steady_tc_order{n}"), |b| b.iter(|| black_box(run(TorqueMode::Steady, n))));
    }
    for n in [2usize, 3] {
        g.bench_function(format!("full_tc_order{n}"), |b| b.iter(|| black_box(run(TorqueMode::Full, n))));
    }
    let point = [("alpha", rational(1, 5)), ("beta", rational(1, 2)), ("v0", rational(1, 1))]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    let at = |n: usize| expand_torque_at(&r, Configuration::Zero, TorqueMode::Full, n, &point, &mut |_, _| {}).unwrap();
    for n in [3usize, 5, 8] {
        g.bench_function(format!("full_tc_at_point_order{n}"), |b| b.iter(|| black_box(at(n))));
    }
    g.finish();
}

criterion_group!(benches, torque);
criterion_main!(benches);
