//! Simulator speed: one right-hand-side evaluation (a 6×6 constrained solve) beside a bare 6×6
//! LU solve as baseline, and one Fig. 2 run (t = 0…20, rtol 1e-10) beside the cost of its
//! right-hand-side evaluations alone.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use twistcar::numeric::IntegratorOptions;
use twistcar::paper_vehicle::{simulate, Coords, SimulationSpec, Vehicle};

fn rhs(c: &mut Criterion) {
    let v = Vehicle::NOMINAL;
    let q = Coords::new(0.1, 0.2, 0.3, 0.4);
    let qd = v.consistent_velocity(&q, 0.5, 0.3).unwrap();
    let mut g = c.benchmark_group("rhs");
    g.bench_function("baseline_lu6_solve", |b| {
        let a = nalgebra::Matrix6::<f64>::from_fn(|i, j| {
            1.0 / (1.0 + i as f64 + 2.0 * j as f64) + if i == j { 1.0 } else { 0.0 }
        });
        let r = nalgebra::Vector6::<f64>::repeat(1.0);
        b.iter(|| black_box(black_box(a).lu().solve(&black_box(r))))
    });
    g.bench_function("dynamics_angle", |b| b.iter(|| black_box(v.dynamics_angle(black_box(&q), black_box(&qd), 0.2))));
    g.bench_function("dynamics_torque", |b| {
        b.iter(|| black_box(v.dynamics_torque(black_box(&q), black_box(&qd), 0.2)))
    });
    g.finish();
}

fn fig2_run(c: &mut Criterion) {
    let mut spec = SimulationSpec::paper_fig2(20.0);
    spec.options = IntegratorOptions { rtol: 1e-10, atol: 1e-10, ..Default::default() };
    let run = simulate(&spec, &mut |_| {}).unwrap();
    let stats = run.trajectory.stats;
    eprintln!(
        "fig2 run t=0..20 rtol=1e-10: {} steps, {} rejected, {} rhs evaluations",
        stats.steps, stats.rejected, stats.rhs_evaluations
    );
    let mut g = c.benchmark_group("fig2_run");
    g.sample_size(30);
    let v = Vehicle::NOMINAL;
    let q = Coords::new(0.1, 0.2, 0.3, 0.4);
    let qd = v.consistent_velocity(&q, 0.5, 0.3).unwrap();
    let n = stats.rhs_evaluations;
    g.bench_function("baseline_rhs_evaluations_only", |b| {
        b.iter(|| {
            for _ in 0..n {
                black_box(v.dynamics_angle(black_box(&q), black_box(&qd), 0.2).unwrap());
            }
        })
    });
    g.bench_function("simulate", |b| b.iter(|| black_box(simulate(black_box(&spec), &mut |_| {}).unwrap())));
    g.finish();
}

criterion_group!(benches, rhs, fig2_run);
criterion_main!(benches);
