//! The steady torque expansion with symbolic α, β, v0 at orders 2–6, and the full one (with the
//! transients) at orders 2–3, beside the reduction it starts from (baseline in the same run).
//! `benches/sympy_torque.py` times the steady expansion in SymPy.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::model::{reduce, BodyFrameModel};
use twistcar::perturb::{expand_torque, Configuration, TorqueMode};

fn torque(c: &mut Criterion) {
    let r = reduce(&BodyFrameModel::twistcar()).unwrap();
    let mut g = c.benchmark_group("torque");
    g.sample_size(10);
    g.bench_function("baseline_reduce_table1", |b| b.iter(|| black_box(reduce(&BodyFrameModel::twistcar()).unwrap())));
    let run = |mode: TorqueMode, n: usize| expand_torque(&r, Configuration::Twistcar, mode, n, &mut |_, _| {}).unwrap();
    for n in [2usize, 3, 4, 5, 6] {
        g.bench_function(format!("steady_tc_order{n}"), |b| b.iter(|| black_box(run(TorqueMode::Steady, n))));
    }
    for n in [2usize, 3] {
        g.bench_function(format!("full_tc_order{n}"), |b| b.iter(|| black_box(run(TorqueMode::Full, n))));
    }
    g.finish();
}

criterion_group!(benches, torque);
criterion_main!(benches);
