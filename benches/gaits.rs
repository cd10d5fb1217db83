//! Gaits (issue 11): the ε² quadratic form of the twistcar for gaits of H harmonics, symbolic in
//! α, β and vx0 (target: H = 10 in ≤ 1 s), beside the one expansion it is made of many of (the
//! sine gait at order 2, same run) as the baseline.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::model::{reduce_general, ModelFile};
use twistcar::perturb::{expand_general_angle, gait_quadratic_form, Configuration};

const TWISTCAR: &str = include_str!("../models/twistcar.toml");

fn forms(c: &mut Criterion) {
    let r = reduce_general(&ModelFile::parse("twistcar", TWISTCAR).unwrap()).unwrap();
    let mut g = c.benchmark_group("gait_form");
    g.sample_size(10);
    g.bench_function("baseline_sine_expansion_order2_symbolic", |b| {
        b.iter(|| black_box(expand_general_angle(&r, Configuration::Zero, 2, &mut |_, _| {}).unwrap()))
    });
    for h in [1, 3, 10] {
        g.bench_function(format!("twistcar_symbolic_h{h}"), |b| {
            b.iter(|| black_box(gait_quadratic_form(&r, Configuration::Zero, black_box(h), None).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, forms);
criterion_main!(benches);
