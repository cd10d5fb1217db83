//! Sweep throughput (issue 12's targets): 10⁶ series evaluations, 10⁴ Fig. 2-sized simulations,
//! each on all cores against the same sweep on one thread (the baseline, in the same run).
//!
//! `cargo bench -p twistcar-sweep --bench sweep`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar_numeric::IntegratorOptions;
use twistcar_perturb::Configuration;
use twistcar_sweep::{sweep, Axis, Grid, SimulatedInput, Solution, Source};

/// 100 α × 100 β × 10 ε × 10 t = 10⁶ evaluations of angle_tc (order 8).
fn series_grid() -> Grid {
    Grid {
        alpha: Axis::range(0.05, 0.5, 100).unwrap(),
        beta: Axis::range(0.2, 0.9, 100).unwrap(),
        v0: Axis::list(vec![1.0]),
        eps: Axis::range(0.05, 0.5, 10).unwrap(),
        t: Axis::range(0.0, 20.0, 10).unwrap(),
    }
}

/// 25 α × 20 β × 20 ε = 10⁴ runs of Fig. 2's size: t = 0…20, 201 samples, rtol = atol = 1e-10.
fn simulation_grid() -> Grid {
    Grid {
        alpha: Axis::range(0.1, 0.5, 25).unwrap(),
        beta: Axis::range(0.3, 0.8, 20).unwrap(),
        v0: Axis::list(vec![0.5]),
        eps: Axis::range(0.1, 0.6, 20).unwrap(),
        t: Axis::range(0.0, 20.0, 201).unwrap(),
    }
}

fn one_thread<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(f)
}

fn bench(c: &mut Criterion) {
    let series = Source::Series(Solution::AngleTwistcar);
    let grid = series_grid();
    assert_eq!(grid.rows(), 1_000_000);
    let mut g = c.benchmark_group("sweep_series");
    g.sample_size(10);
    g.bench_function("baseline_one_thread_1e6_evaluations", |b| {
        b.iter(|| one_thread(|| black_box(sweep(&series, &grid, &|_, _| {}).unwrap().len())))
    });
    g.bench_function("all_cores_1e6_evaluations", |b| {
        b.iter(|| black_box(sweep(&series, &grid, &|_, _| {}).unwrap().len()))
    });
    g.finish();

    let simulation = Source::Simulation {
        input: SimulatedInput::Angle(Configuration::Twistcar),
        options: IntegratorOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() },
    };
    let grid = simulation_grid();
    assert_eq!(grid.rows() / 201, 10_000);
    let mut g = c.benchmark_group("sweep_simulation");
    g.sample_size(10);
    g.bench_function("baseline_one_thread_1e4_fig2_runs", |b| {
        b.iter(|| one_thread(|| black_box(sweep(&simulation, &grid, &|_, _| {}).unwrap().len())))
    });
    g.bench_function("all_cores_1e4_fig2_runs", |b| {
        b.iter(|| black_box(sweep(&simulation, &grid, &|_, _| {}).unwrap().len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
