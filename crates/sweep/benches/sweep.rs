//! Sweep throughput (issue 12's targets): 10⁶ series evaluations, 10⁴ Fig. 2-sized simulations,
//! each on all cores against the same sweep on one thread (the baseline, in the same run).
//!
//! `cargo bench -p twistcar-sweep --bench sweep`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar_numeric::IntegratorOptions;
use twistcar_paper_vehicle::simulate_samples;
use twistcar_perturb::Configuration;
use twistcar_sweep::{sweep, Axis, Grid, PointEvaluator, Source, SourceError};

/// The grid over the twistcar's (α, β, v0).
fn grid(alpha: Axis, beta: Axis, v0: Axis, eps: Axis, t: Axis) -> Grid {
    Grid { axes: vec![("alpha".into(), alpha), ("beta".into(), beta), ("v0".into(), v0)], eps, t }
}

/// 100 α × 100 β × 10 ε × 10 t = 10⁶ evaluations of angle_tc (order 8).
fn series_grid() -> Grid {
    grid(
        Axis::range(0.05, 0.5, 100).unwrap(),
        Axis::range(0.2, 0.9, 100).unwrap(),
        Axis::list(vec![1.0]),
        Axis::range(0.05, 0.5, 10).unwrap(),
        Axis::range(0.0, 20.0, 10).unwrap(),
    )
}

/// 25 α × 20 β × 20 ε = 10⁴ runs of Fig. 2's size: t = 0…20, 201 samples, rtol = atol = 1e-10.
fn simulation_grid() -> Grid {
    grid(
        Axis::range(0.1, 0.5, 25).unwrap(),
        Axis::range(0.3, 0.8, 20).unwrap(),
        Axis::list(vec![0.5]),
        Axis::range(0.1, 0.6, 20).unwrap(),
        Axis::range(0.0, 20.0, 201).unwrap(),
    )
}

/// angle_tc's (v_x, v_y, θ, φ) at a point, as `twistcar sweep` evaluates it.
fn angle_tc(p: &[f64]) -> Result<PointEvaluator, SourceError> {
    twistcar_solutions::angle_tc::set_range_warnings(false);
    let c = twistcar_solutions::angle_tc::coefficients(p[0], p[1], p[2])?;
    Ok(Box::new(move |e, t| vec![c.vx(e, t), c.vy(e, t), c.theta(e, t), c.phi(e, t)]))
}

/// The dedicated simulator under φ = ε sin t, as `twistcar sweep --source simulation` runs it.
fn simulated(p: &[f64], eps: f64, times: &[f64]) -> Result<Vec<Vec<f64>>, SourceError> {
    let options = IntegratorOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() };
    let spec = twistcar_papercheck::angle_spec(Configuration::Zero, [p[0], p[1], p[2]], eps, 20.0, options);
    let run = simulate_samples(&spec, &[times], &mut |_| {})?;
    Ok(run.samples[0].iter().map(|s| vec![s.vx, s.vy, s.theta, s.phi]).collect())
}

fn one_thread<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(f)
}

fn bench(c: &mut Criterion) {
    let series = Source::Series(&angle_tc);
    let grid = series_grid();
    assert_eq!(grid.rows(), 1_000_000);
    let mut g = c.benchmark_group("sweep_series");
    g.sample_size(10);
    g.bench_function("baseline_one_thread_1e6_evaluations", |b| {
        b.iter(|| one_thread(|| black_box(sweep(&grid, series, &|_, _| {}).unwrap().len())))
    });
    g.bench_function("all_cores_1e6_evaluations", |b| {
        b.iter(|| black_box(sweep(&grid, series, &|_, _| {}).unwrap().len()))
    });
    g.finish();

    let simulation = Source::Simulation(&simulated);
    let grid = simulation_grid();
    assert_eq!(grid.rows() / 201, 10_000);
    let mut g = c.benchmark_group("sweep_simulation");
    g.sample_size(10);
    g.bench_function("baseline_one_thread_1e4_fig2_runs", |b| {
        b.iter(|| one_thread(|| black_box(sweep(&grid, simulation, &|_, _| {}).unwrap().len())))
    });
    g.bench_function("all_cores_1e4_fig2_runs", |b| {
        b.iter(|| black_box(sweep(&grid, simulation, &|_, _| {}).unwrap().len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
