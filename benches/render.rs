//! What a user of `twistcar expand` waits for beyond the expansion: the printing. Each CLI
//! run (through `twistcar::cli::run`, output to memory) is measured beside the expansion it
//! prints, in the same run, with every remembered factorization forgotten before each sample,
//! so the figures are those of a fresh process (docs/performance.md).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::algebra::clear_display_factors;
use twistcar::model::reduce;
use twistcar::perturb::{expand_angle, expand_torque, Configuration, TorqueMode};

fn cli(args: &[&str]) -> Vec<u8> {
    clear_display_factors();
    let mut out = Vec::new();
    twistcar::cli::run(std::iter::once("twistcar").chain(args.iter().copied()), &mut out).expect("the command runs");
    out
}

fn render(c: &mut Criterion) {
    let r = reduce(&twistcar::shipped::twistcar()).unwrap();
    let mut g = c.benchmark_group("render");
    g.sample_size(10);
    g.bench_function("expansion_angle_order12", |b| {
        b.iter(|| black_box(expand_angle(&r, Configuration::Zero, 12, &mut |_, _| {}).unwrap()))
    });
    for format in ["json", "text", "latex", "markdown"] {
        g.bench_function(format!("cli_angle_order12_{format}"), |b| {
            b.iter(|| black_box(cli(&["expand", "--order", "12", "--format", format])))
        });
    }
    g.bench_function("expansion_torque_steady_order4", |b| {
        b.iter(|| black_box(expand_torque(&r, Configuration::Zero, TorqueMode::Steady, 4, &mut |_, _| {}).unwrap()))
    });
    g.bench_function("cli_torque_steady_order4_json", |b| {
        b.iter(|| black_box(cli(&["expand", "--input", "torque", "--order", "4", "--format", "json"])))
    });
    g.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
