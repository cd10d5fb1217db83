//! The steering-angle expansion with symbolic α, β, v0 at orders 4, 8, 12, 16 (and 24), beside the
//! reduction it starts from (baseline in the same run). `benches/sympy_expansion.py` times the
//! same expansion in SymPy.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::model::{reduce, BodyFrameModel};
use twistcar::perturb::{expand_angle, Configuration};

fn expansion(c: &mut Criterion) {
    let r = reduce(&BodyFrameModel::twistcar()).unwrap();
    let mut g = c.benchmark_group("expansion");
    g.sample_size(10);
    g.bench_function("baseline_reduce_table1", |b| b.iter(|| black_box(reduce(&BodyFrameModel::twistcar()).unwrap())));
    for n in [4usize, 8, 12, 16] {
        for config in [Configuration::Twistcar, Configuration::RollerRacer] {
            let name = format!("angle_{}_order{n}", if config == Configuration::Twistcar { "tc" } else { "rr" });
            g.bench_function(&name, |b| b.iter(|| black_box(expand_angle(&r, config, n, &mut |_, _| {}).unwrap())));
        }
    }
    // Order 24 once per configuration is already ~9 s a sample.
    let name = "angle_tc_order24";
    g.bench_function(name, |b| {
        b.iter(|| black_box(expand_angle(&r, Configuration::Twistcar, 24, &mut |_, _| {}).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, expansion);
criterion_main!(benches);
